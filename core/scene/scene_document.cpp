// SPDX-License-Identifier: Apache-2.0
// Reading scene text into the document tree: YAML (yaml-cpp's event parser)
// and JSON (nlohmann's SAX parser) both feed one builder that remembers
// source lines. The top-level members and the elements of the top-level
// `instances` array go to the decoder as soon as each is complete and are
// then dropped, so a million-instance JSON scene never exists as a DOM. Also
// owns the location and quoting helpers every stage's messages use, telling
// JSON from YAML, and reading a scene file from disk within its size limit.
#include "core/scene/scene_internal.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <unordered_map>
#include <utility>

#include <nlohmann/json.hpp>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

namespace semap::internal {

namespace {

namespace fs = std::filesystem;

// Containers deeper than this are refused (no scene needs more than ~10).
constexpr size_t kMaxDepth = 128;

// Counts nodes so that YAML aliases cannot expand without bound.
size_t CountNodes(const Node& n) {
  size_t count = 1;
  for (const Node& c : n.items) count += CountNodes(c);
  for (const Member& m : n.members) count += CountNodes(m.value);
  return count;
}

}  // namespace

const Node* Node::Find(std::string_view key) const {
  for (const Member& m : members) {
    if (m.key == key) return &m.value;
  }
  return nullptr;
}

// ---------------------------------------------------------------------------
// Locations and value text for messages.

std::string Location(const Context& ctx, int line, const Path* path) {
  std::string loc = ctx.name;
  if (line > 0) loc += ":" + std::to_string(line);
  if (path != nullptr) {
    std::string p = path->ToString();
    if (!p.empty()) loc += " " + p;
  }
  return loc;
}

[[noreturn]] void Fail(ErrorCode code, const Context& ctx, int line,
                       const Path& path, const std::string& message) {
  throw Error(code, Location(ctx, line, &path), message);
}

std::string FormatDouble(double v) {
  char buf[64];
  auto result = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, result.ptr);
}

std::string Quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Describe(const Node& n) {
  switch (n.kind) {
    case Node::Kind::kNull: return "null";
    case Node::Kind::kBool: return n.boolean ? "true" : "false";
    case Node::Kind::kInt: return std::to_string(n.integer);
    case Node::Kind::kFloat: return FormatDouble(n.number);
    case Node::Kind::kString: return "string " + Quote(n.text);
    case Node::Kind::kScalar: return Quote(n.text);
    case Node::Kind::kSeq:
      return "a sequence of " + std::to_string(n.items.size());
    case Node::Kind::kMap: return "a mapping";
  }
  return "?";
}

namespace {

// ---------------------------------------------------------------------------
// Building the tree from parser events.

class DocBuilder {
 public:
  // `instance_sink` receives each element of the top-level `instances`
  // array, `section_sink` each top-level member as soon as it is complete;
  // neither is kept in the tree (the root keeps only the keys).
  DocBuilder(const Context& ctx, InstanceSink instance_sink,
             SectionSink section_sink, size_t node_budget)
      : ctx_(ctx),
        sink_(std::move(instance_sink)),
        section_sink_(std::move(section_sink)),
        budget_(node_budget) {}

  bool expects_key() const {
    return !stack_.empty() && stack_.back().node.is_map() &&
           !stack_.back().has_key;
  }

  void Key(std::string key, int line) {
    Frame& top = stack_.back();
    for (const Member& m : top.node.members) {
      if (m.key == key) {
        throw Error(ErrorCode::kDuplicateName,
                    ctx_.name + ":" + std::to_string(line) + " " +
                        StackPath(key),
             "key " + Quote(key) + " appears twice in this mapping (first at " +
                 (m.line > 0 ? "line " + std::to_string(m.line)
                             : std::string("an earlier entry")) +
                 ")");
      }
    }
    top.key = std::move(key);
    top.key_line = line;
    top.has_key = true;
  }

  void Begin(Node::Kind kind, int line, uint64_t anchor = 0) {
    if (stack_.size() >= kMaxDepth) {
      throw Error(ErrorCode::kTooLarge, Location(ctx_, line, nullptr),
                  "containers nested deeper than " +
                      std::to_string(kMaxDepth) + " levels");
    }
    Frame f;
    f.node.kind = kind;
    f.node.line = line;
    f.anchor = anchor;
    // The top-level `instances` array streams its elements to the sink.
    f.stream = kind == Node::Kind::kSeq && stack_.size() == 1 &&
               stack_[0].node.is_map() && stack_[0].has_key &&
               stack_[0].key == "instances" && sink_ != nullptr;
    stack_.push_back(std::move(f));
  }

  void End() {
    Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (f.anchor != 0) anchors_[f.anchor] = f.node;
    Add(std::move(f.node), 0);
  }

  // A complete value (scalar or alias copy).
  void Value(Node&& n, uint64_t anchor = 0) {
    if (anchor != 0) anchors_[anchor] = n;
    Add(std::move(n), 0);
  }

  void Alias(uint64_t anchor, int line) {
    auto it = anchors_.find(anchor);
    if (it == anchors_.end()) {
      throw Error(ErrorCode::kParse, Location(ctx_, line, nullptr),
                  "alias to an unknown anchor");
    }
    Node copy = it->second;
    Add(std::move(copy), CountNodes(it->second));
  }

  bool done() const { return root_.has_value(); }
  Node TakeRoot() { return root_ ? std::move(*root_) : Node{}; }

 private:
  struct Frame {
    Node node;
    std::string key;
    int key_line = 0;
    bool has_key = false;
    bool stream = false;
    size_t streamed = 0;
    uint64_t anchor = 0;
  };

  // Element path of `last_key` in the innermost open mapping.
  std::string StackPath(const std::string& last_key) const {
    std::string out;
    for (size_t i = 0; i + 1 < stack_.size(); ++i) {
      const Frame& f = stack_[i];
      if (f.node.is_map()) {
        if (!out.empty()) out += ".";
        out += f.key;
      } else {
        const size_t index = f.stream ? f.streamed : f.node.items.size();
        out += '[';
        out += std::to_string(index);
        out += ']';
      }
    }
    if (!out.empty()) out += ".";
    return out + last_key;
  }

  void Add(Node&& n, size_t extra_nodes) {
    nodes_ += 1 + extra_nodes;
    if (nodes_ > budget_) {
      throw Error(ErrorCode::kTooLarge, Location(ctx_, n.line, nullptr),
                  "document expands to more than " + std::to_string(budget_) +
                      " nodes (aliases?)");
    }
    if (stack_.empty()) {
      root_ = std::move(n);
      return;
    }
    Frame& top = stack_.back();
    if (top.node.is_map()) {
      if (!top.has_key) {
        throw Error(ErrorCode::kParse, Location(ctx_, n.line, nullptr),
                    "mapping keys must be plain strings");
      }
      top.node.members.push_back(
          Member{std::move(top.key), top.key_line, std::move(n)});
      top.key.clear();
      top.has_key = false;
      if (stack_.size() == 1 && section_sink_ != nullptr) {
        Member& m = top.node.members.back();
        section_sink_(m);
        m.value = Node{};  // decoded; keep the key for duplicate checks
      }
    } else if (top.stream) {
      sink_(std::move(n), top.streamed++);
    } else {
      top.node.items.push_back(std::move(n));
    }
  }

  const Context& ctx_;
  InstanceSink sink_;
  SectionSink section_sink_;
  size_t budget_;
  size_t nodes_ = 0;
  std::vector<Frame> stack_;
  std::optional<Node> root_;
  std::unordered_map<uint64_t, Node> anchors_;
};

}  // namespace

// --- YAML front end --------------------------------------------------------

bool IsYamlNull(std::string_view s) {
  return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL";
}

namespace {

class YamlEvents : public YAML::EventHandler {
 public:
  YamlEvents(DocBuilder& b, const Context& ctx) : b_(b), ctx_(ctx) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}

  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (b_.expects_key()) {
      throw Error(ErrorCode::kParse, Location(ctx_, mark.line + 1, nullptr),
                  "empty mapping key");
    }
    Node n;
    n.kind = Node::Kind::kNull;
    n.line = mark.line + 1;
    b_.Value(std::move(n), anchor);
  }

  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    b_.Alias(anchor, mark.line + 1);
  }

  void OnScalar(const YAML::Mark& mark, const std::string& tag,
                YAML::anchor_t anchor, const std::string& value) override {
    if (b_.expects_key()) {
      b_.Key(value, mark.line + 1);
      return;
    }
    Node n;
    n.kind = tag == "?" ? Node::Kind::kScalar : Node::Kind::kString;
    if (n.kind == Node::Kind::kScalar && IsYamlNull(value)) {
      n.kind = Node::Kind::kNull;
    }
    n.text = value;
    n.line = mark.line + 1;
    b_.Value(std::move(n), anchor);
  }

  void OnSequenceStart(const YAML::Mark& mark, const std::string&,
                       YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    CheckNotKey(mark);
    b_.Begin(Node::Kind::kSeq, mark.line + 1, anchor);
  }
  void OnSequenceEnd() override { b_.End(); }

  void OnMapStart(const YAML::Mark& mark, const std::string&,
                  YAML::anchor_t anchor, YAML::EmitterStyle::value) override {
    CheckNotKey(mark);
    b_.Begin(Node::Kind::kMap, mark.line + 1, anchor);
  }
  void OnMapEnd() override { b_.End(); }

 private:
  void CheckNotKey(const YAML::Mark& mark) {
    if (b_.expects_key()) {
      throw Error(ErrorCode::kParse, Location(ctx_, mark.line + 1, nullptr),
                  "mapping keys must be plain strings, not containers");
    }
  }
  DocBuilder& b_;
  const Context& ctx_;
};

// --- JSON front end --------------------------------------------------------

// Input iterator over the text that counts newlines as nlohmann's lexer reads
// them, so SAX events know their line.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator() = default;
  CountingIterator(const char* p, int* line) : p_(p), line_(line) {}

  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    if (*p_ == '\n') ++*line_;
    ++p_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_ = nullptr;
  int* line_ = nullptr;
};

class JsonEvents {
 public:
  using json = nlohmann::json;
  using number_integer_t = json::number_integer_t;
  using number_unsigned_t = json::number_unsigned_t;
  using number_float_t = json::number_float_t;
  using string_t = json::string_t;
  using binary_t = json::binary_t;

  JsonEvents(DocBuilder& b, const Context& ctx, const std::string& text,
             const int* line)
      : b_(b), ctx_(ctx), text_(text), line_(line) {}

  bool null() {
    b_.Value(Scalar(Node::Kind::kNull));
    return true;
  }
  bool boolean(bool v) {
    Node n = Scalar(Node::Kind::kBool);
    n.boolean = v;
    b_.Value(std::move(n));
    return true;
  }
  bool number_integer(number_integer_t v) {
    Node n = Scalar(Node::Kind::kInt);
    n.integer = v;
    n.number = static_cast<double>(v);
    b_.Value(std::move(n));
    return true;
  }
  bool number_unsigned(number_unsigned_t v) {
    if (v <= static_cast<number_unsigned_t>(
                 std::numeric_limits<int64_t>::max())) {
      return number_integer(static_cast<number_integer_t>(v));
    }
    return number_float(static_cast<double>(v), {});
  }
  bool number_float(number_float_t v, const string_t&) {
    Node n = Scalar(Node::Kind::kFloat);
    n.number = v;
    b_.Value(std::move(n));
    return true;
  }
  bool string(string_t& v) {
    Node n = Scalar(Node::Kind::kString);
    n.text = std::move(v);
    b_.Value(std::move(n));
    return true;
  }
  bool binary(binary_t&) { return false; }
  bool start_object(std::size_t) {
    b_.Begin(Node::Kind::kMap, *line_);
    return true;
  }
  bool key(string_t& k) {
    b_.Key(std::move(k), *line_);
    return true;
  }
  bool end_object() {
    b_.End();
    return true;
  }
  bool start_array(std::size_t) {
    b_.Begin(Node::Kind::kSeq, *line_);
    return true;
  }
  bool end_array() {
    b_.End();
    return true;
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) {
    const size_t end = std::min(position, text_.size());
    const int line =
        1 + static_cast<int>(std::count(text_.begin(),
                                        text_.begin() + end, '\n'));
    std::string what = ex.what();
    // nlohmann's text starts with "[json.exception.parse_error.101] ".
    if (auto p = what.find("] "); p != std::string::npos) {
      what = what.substr(p + 2);
    }
    throw Error(ErrorCode::kParse, Location(ctx_, line, nullptr),
                "JSON syntax error at byte " + std::to_string(position) +
                    " near '" + last_token + "': " + what);
  }

 private:
  Node Scalar(Node::Kind kind) const {
    Node n;
    n.kind = kind;
    n.line = *line_;
    return n;
  }
  DocBuilder& b_;
  const Context& ctx_;
  const std::string& text_;
  const int* line_;
};

}  // namespace

Node ReadDocument(const std::string& text, const Context& ctx,
                  InstanceSink instance_sink, SectionSink section_sink) {
  // Aliases may not expand a document far beyond its text.
  const size_t budget = 4 * text.size() + 4096;
  DocBuilder builder(ctx, std::move(instance_sink), std::move(section_sink),
                     budget);
  if (ctx.json) {
    int line = 1;
    const char* begin = text.data();
    JsonEvents events(builder, ctx, text, &line);
    nlohmann::json::sax_parse(CountingIterator(begin, &line),
                              CountingIterator(begin + text.size(), &line),
                              &events);
  } else {
    std::istringstream in(text);
    try {
      YAML::Parser parser(in);
      YamlEvents events(builder, ctx);
      parser.HandleNextDocument(events);
      YamlEvents more(builder, ctx);
      if (builder.done() && parser.HandleNextDocument(more)) {
        throw Error(ErrorCode::kParse, ctx.name,
                    "the file holds more than one YAML document");
      }
    } catch (const YAML::Exception& e) {
      throw Error(ErrorCode::kParse,
                  Location(ctx, e.mark.is_null() ? 0 : e.mark.line + 1, nullptr),
                  "YAML syntax error: " + e.msg);
    }
  }
  return builder.TakeRoot();
}

// ---------------------------------------------------------------------------
// Reading files.

bool LooksLikeJson(const std::string& text, const std::string& name) {
  for (char c : text) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') continue;
    if (c == '{') return true;
    break;
  }
  std::string ext = fs::path(name).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".json";
}

std::string ReadFileChecked(const std::string& path, const SceneOptions& opt) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw Error(ErrorCode::kFileNotFound, path,
                "scene file does not exist or is not a regular file");
  }
  const uint64_t size = fs::file_size(path, ec);
  if (ec) {
    throw Error(ErrorCode::kFileNotFound, path,
                "cannot read the size of the scene file: " + ec.message());
  }
  if (size > opt.max_file_bytes) {
    throw Error(ErrorCode::kTooLarge, path,
                "scene file has " + std::to_string(size) +
                    " bytes, more than the limit of " +
                    std::to_string(opt.max_file_bytes) +
                    " (SceneOptions::max_file_bytes)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kFileNotFound, path, "cannot open the file");
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) {
    throw Error(ErrorCode::kFileNotFound, path, "short read");
  }
  return text;
}

}  // namespace semap::internal
