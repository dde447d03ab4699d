// SPDX-License-Identifier: Apache-2.0
// Scene files: YAML (yaml-cpp's event parser) and JSON (nlohmann's SAX
// parser) both feed one small document tree that remembers source lines; the
// elements of the top-level `instances` array are decoded as soon as each is
// complete and then dropped, so a million-instance JSON scene never exists as
// a DOM. Decoding checks each element's shape and values; a link pass then
// checks names and cross references. Write-back turns the description into
// the same tree, one instance at a time, and emits YAML or JSON from it.
#include "core/scene/scene.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <nlohmann/json.hpp>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "core/query/spec_params.h"

namespace semap {

std::optional<size_t> SceneDescription::FindModel(
    const std::string& name) const {
  for (size_t i = 0; i < models.size(); ++i) {
    if (models[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<size_t> SceneDescription::FindInstance(
    const std::string& name) const {
  for (size_t i = 0; i < instances.size(); ++i) {
    if (instances[i].name == name) return i;
  }
  return std::nullopt;
}

namespace {

namespace fs = std::filesystem;

// Containers deeper than this are refused (no scene needs more than ~10).
constexpr size_t kMaxDepth = 128;

// ---------------------------------------------------------------------------
// Document tree shared by the YAML and JSON readers and by the writers.

struct Member;

struct Node {
  enum class Kind : uint8_t {
    kNull,
    kBool,
    kInt,
    kFloat,
    kString,  // JSON string or quoted YAML scalar
    kScalar,  // plain YAML scalar: typed when read
    kSeq,
    kMap,
  };
  Kind kind = Kind::kNull;
  bool boolean = false;
  bool flow = false;  // writer hint: emit on one line
  int line = 0;       // 1-based; 0 when unknown
  int64_t integer = 0;
  double number = 0.0;
  std::string text;
  std::vector<Node> items;
  std::vector<Member> members;

  bool is_seq() const { return kind == Kind::kSeq; }
  bool is_map() const { return kind == Kind::kMap; }
  bool is_container() const { return is_seq() || is_map(); }
  const Node* Find(std::string_view key) const;
};

struct Member {
  std::string key;
  int line = 0;
  Node value;
};

const Node* Node::Find(std::string_view key) const {
  for (const Member& m : members) {
    if (m.key == key) return &m.value;
  }
  return nullptr;
}

// Counts nodes so that YAML aliases cannot expand without bound.
size_t CountNodes(const Node& n) {
  size_t count = 1;
  for (const Node& c : n.items) count += CountNodes(c);
  for (const Member& m : n.members) count += CountNodes(m.value);
  return count;
}

// ---------------------------------------------------------------------------
// Element paths and locations.

// A link in the chain from the document root to the element being read;
// formatted only when an error is reported.
struct Path {
  const Path* parent = nullptr;
  std::string_view key;
  size_t index = 0;
  bool is_index = false;

  Path Key(std::string_view k) const { return Path{this, k, 0, false}; }
  Path Index(size_t i) const { return Path{this, {}, i, true}; }

  std::string ToString() const {
    std::vector<const Path*> chain;
    for (const Path* p = this; p != nullptr; p = p->parent) chain.push_back(p);
    std::string out;
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const Path* p = *it;
      if (p->is_index) {
        out += '[';
        out += std::to_string(p->index);
        out += ']';
      } else if (!p->key.empty()) {
        if (!out.empty()) out += ".";
        out += p->key;
      }
    }
    return out;
  }
};

struct Context {
  std::string name;      // document name for messages
  std::string base_dir;  // for relative paths
  SceneOptions options;
  bool json = false;
};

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

// Another module's error, re-thrown with the scene location in front. Its
// own location follows `what` in the message, minus any prefix that repeats
// the scene location (Model::Finalize names Model::source).
[[noreturn]] void Relocate(const Error& e, const std::string& location,
                           const std::string& what) {
  std::string inner = e.info().location;
  if (inner.rfind(location, 0) == 0) inner = inner.substr(location.size());
  while (!inner.empty() && (inner[0] == ',' || inner[0] == ' ')) {
    inner.erase(0, 1);
  }
  std::string message = what;
  if (!inner.empty()) message += (message.empty() ? "" : ", ") + inner;
  if (!message.empty()) message += ": ";
  message += e.info().message;
  throw Error(e.code(), location, message);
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

// ---------------------------------------------------------------------------
// Building the tree from parser events.

class DocBuilder {
 public:
  using Sink = std::function<void(Node&&, size_t index)>;
  using SectionSink = std::function<void(const Member&)>;

  // `instance_sink` receives each element of the top-level `instances`
  // array, `section_sink` each top-level member as soon as it is complete;
  // neither is kept in the tree (the root keeps only the keys).
  DocBuilder(const Context& ctx, Sink instance_sink, SectionSink section_sink,
             size_t node_budget)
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
  Sink sink_;
  SectionSink section_sink_;
  size_t budget_;
  size_t nodes_ = 0;
  std::vector<Frame> stack_;
  std::optional<Node> root_;
  std::unordered_map<uint64_t, Node> anchors_;
};

// --- YAML front end --------------------------------------------------------

bool IsYamlNull(std::string_view s) {
  return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL";
}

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

// ---------------------------------------------------------------------------
// Typed reading of nodes.

class Reader {
 public:
  explicit Reader(const Context& ctx) : ctx_(ctx) {}

  const Context& ctx() const { return ctx_; }

  [[noreturn]] void Fail(ErrorCode code, const Node& n, const Path& p,
                         const std::string& msg) const {
    semap::Fail(code, ctx_, n.line, p, msg);
  }

  std::string Loc(const Node& n, const Path& p) const {
    return Location(ctx_, n.line, &p);
  }

  void ExpectMap(const Node& n, const Path& p) const {
    if (!n.is_map()) {
      Fail(ErrorCode::kBadValue, n, p, "expected a mapping, got " + Describe(n));
    }
  }

  // Sequence or null (an empty list).
  void ExpectSeq(const Node& n, const Path& p) const {
    if (!n.is_seq() && n.kind != Node::Kind::kNull) {
      Fail(ErrorCode::kBadValue, n, p,
           "expected a sequence, got " + Describe(n));
    }
  }

  // Rejects keys outside `allowed`.
  void CheckKeys(const Node& n, const Path& p,
                 std::initializer_list<std::string_view> allowed) const {
    CheckKeys(n, p, std::vector<std::string_view>(allowed));
  }

  void CheckKeys(const Node& n, const Path& p,
                 const std::vector<std::string_view>& allowed) const {
    ExpectMap(n, p);
    for (const Member& m : n.members) {
      if (std::find(allowed.begin(), allowed.end(), m.key) == allowed.end()) {
        std::string list;
        for (std::string_view a : allowed) {
          if (!list.empty()) list += ", ";
          list += a;
        }
        const Path kp = p.Key(m.key);
        semap::Fail(ErrorCode::kBadValue, ctx_, m.line > 0 ? m.line : n.line,
                    kp, "unknown key " + Quote(m.key) + " (expected " + list +
                            ")");
      }
    }
  }

  // A present, non-null member, or nullptr.
  static const Node* Get(const Node& map, std::string_view key) {
    const Node* v = map.Find(key);
    if (v == nullptr || v->kind == Node::Kind::kNull) return nullptr;
    return v;
  }

  const Node& Require(const Node& map, const Path& p,
                      std::string_view key) const {
    const Node* v = Get(map, key);
    if (v == nullptr) {
      Fail(ErrorCode::kMissingField, map, p,
           "required key " + Quote(key) + " is missing");
    }
    return *v;
  }

  std::string String(const Node& n, const Path& p) const {
    if (n.kind != Node::Kind::kString && n.kind != Node::Kind::kScalar) {
      Fail(ErrorCode::kBadValue, n, p, "expected a string, got " + Describe(n));
    }
    return n.text;
  }

  std::string Name(const Node& n, const Path& p) const {
    std::string s = String(n, p);
    if (s.empty()) Fail(ErrorCode::kBadValue, n, p, "name must not be empty");
    return s;
  }

  double Number(const Node& n, const Path& p) const {
    double v = 0.0;
    switch (n.kind) {
      case Node::Kind::kInt:
      case Node::Kind::kFloat:
        v = n.number;
        break;
      case Node::Kind::kScalar:
        if (!ParseYamlNumber(n.text, &v)) {
          Fail(ErrorCode::kBadValue, n, p,
               "expected a number, got " + Describe(n));
        }
        break;
      default:
        Fail(ErrorCode::kBadValue, n, p,
             "expected a number, got " + Describe(n));
    }
    if (!std::isfinite(v)) {
      Fail(ErrorCode::kNotANumber, n, p,
           "value " + (n.kind == Node::Kind::kScalar ? n.text : FormatDouble(v)) +
               " is not finite; a finite number is required");
    }
    return v;
  }

  double NonNegative(const Node& n, const Path& p) const {
    const double v = Number(n, p);
    if (v < 0.0) {
      Fail(ErrorCode::kBadValue, n, p,
           "must not be negative, got " + FormatDouble(v));
    }
    return v;
  }

  double Positive(const Node& n, const Path& p) const {
    const double v = Number(n, p);
    if (!(v > 0.0)) {
      Fail(ErrorCode::kBadValue, n, p,
           "must be positive, got " + FormatDouble(v));
    }
    return v;
  }

  int64_t Integer(const Node& n, const Path& p) const {
    if (n.kind == Node::Kind::kInt) return n.integer;
    if (n.kind == Node::Kind::kScalar) {
      std::string_view s = n.text;
      if (!s.empty() && s[0] == '+') s.remove_prefix(1);
      int64_t v = 0;
      auto r = std::from_chars(s.data(), s.data() + s.size(), v);
      if (r.ec == std::errc() && r.ptr == s.data() + s.size() && !s.empty()) {
        return v;
      }
    }
    Fail(ErrorCode::kBadValue, n, p, "expected an integer, got " + Describe(n));
  }

  bool Bool(const Node& n, const Path& p) const {
    if (n.kind == Node::Kind::kBool) return n.boolean;
    if (n.kind == Node::Kind::kScalar) {
      if (n.text == "true" || n.text == "True" || n.text == "TRUE") return true;
      if (n.text == "false" || n.text == "False" || n.text == "FALSE") {
        return false;
      }
    }
    Fail(ErrorCode::kBadValue, n, p,
         "expected true or false, got " + Describe(n));
  }

  template <size_t N>
  std::array<double, N> Array(const Node& n, const Path& p) const {
    if (!n.is_seq() || n.items.size() != N) {
      Fail(ErrorCode::kBadValue, n, p,
           "expected a list of " + std::to_string(N) + " numbers, got " +
               Describe(n));
    }
    std::array<double, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = Number(n.items[i], p.Index(i));
    return out;
  }

  Vec3 Vector3(const Node& n, const Path& p) const {
    const auto a = Array<3>(n, p);
    return Vec3(a[0], a[1], a[2]);
  }

  // One of `choices`, returned as its index.
  size_t Enum(const Node& n, const Path& p,
              std::initializer_list<std::string_view> choices) const {
    const std::string s = String(n, p);
    size_t i = 0;
    for (std::string_view c : choices) {
      if (s == c) return i;
      ++i;
    }
    std::string list;
    for (std::string_view c : choices) {
      if (!list.empty()) list += " | ";
      list += c;
    }
    Fail(ErrorCode::kBadValue, n, p,
         "unknown value " + Quote(s) + " (expected " + list + ")");
  }

  static bool ParseYamlNumber(std::string_view s, double* out) {
    if (s == ".nan" || s == ".NaN" || s == ".NAN") {
      *out = std::numeric_limits<double>::quiet_NaN();
      return true;
    }
    bool negative = false;
    std::string_view body = s;
    if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
      negative = body[0] == '-';
      body.remove_prefix(1);
    }
    if (body == ".inf" || body == ".Inf" || body == ".INF") {
      *out = negative ? -std::numeric_limits<double>::infinity()
                      : std::numeric_limits<double>::infinity();
      return true;
    }
    if (body.empty() || body[0] == '+' || body[0] == '-') return false;
    double v = 0.0;
    auto r = std::from_chars(body.data(), body.data() + body.size(), v);
    if (r.ptr != body.data() + body.size()) return false;
    if (r.ec == std::errc::result_out_of_range) {
      // Overflow: report as infinite rather than as garbage.
      v = std::numeric_limits<double>::infinity();
    } else if (r.ec != std::errc()) {
      return false;
    }
    *out = negative ? -v : v;
    return true;
  }

 private:
  const Context& ctx_;
};

// ---------------------------------------------------------------------------
// Decoding: one function per element kind.

// Per-instance source lines, kept for the link pass.
struct InstanceLines {
  int entry = 0;
  int model = 0;
  int parent = 0;
  int joints = 0;
};

struct Decoded {
  SceneDescription scene;
  std::vector<int> taxonomy_lines;
  std::vector<int> model_lines;
  std::vector<int> model_class_lines;
  std::vector<InstanceLines> instance_lines;
  std::vector<int> relation_lines;
  bool have_version = false;
};

Transform ReadOrigin(const Reader& r, const Node& n, const Path& p) {
  r.CheckKeys(n, p, {"xyz", "rpy"});
  Vec3 xyz = Vec3::Zero();
  std::array<double, 3> rpy{0.0, 0.0, 0.0};
  if (const Node* v = Reader::Get(n, "xyz")) xyz = r.Vector3(*v, p.Key("xyz"));
  if (const Node* v = Reader::Get(n, "rpy")) rpy = r.Array<3>(*v, p.Key("rpy"));
  return MakeTransformRpy(xyz, rpy);
}

class SceneDecoder {
 public:
  SceneDecoder(const Context& ctx, Decoded& out) : r_(ctx), out_(out) {}

  void DecodeInstance(const Node& n, size_t index) {
    const Path root;
    const Path list = root.Key("instances");
    const Path p = list.Index(index);
    if (index >= r_.ctx().options.max_instances) {
      r_.Fail(ErrorCode::kTooLarge, n, p,
              "more than " + std::to_string(r_.ctx().options.max_instances) +
                  " instances (SceneOptions::max_instances)");
    }
    r_.CheckKeys(n, p, {"name", "model", "parent", "pose", "joints"});
    InstanceDesc inst;
    InstanceLines lines;
    lines.entry = n.line;
    inst.name = r_.Name(r_.Require(n, p, "name"), p.Key("name"));
    const Node& model = r_.Require(n, p, "model");
    inst.model = r_.Name(model, p.Key("model"));
    lines.model = model.line;
    if (const Node* v = Reader::Get(n, "parent")) {
      inst.parent = r_.Name(*v, p.Key("parent"));
      lines.parent = v->line;
    }
    if (const Node* v = Reader::Get(n, "pose")) {
      DecodePose(*v, p.Key("pose"), &inst);
    }
    if (const Node* v = Reader::Get(n, "joints")) {
      const Path jp = p.Key("joints");
      r_.ExpectMap(*v, jp);
      lines.joints = v->line;
      for (const Member& m : v->members) {
        inst.joints[m.key] = r_.Number(m.value, jp.Key(m.key));
      }
    }
    out_.scene.instances.push_back(std::move(inst));
    out_.instance_lines.push_back(lines);
  }

  // One top-level member, as soon as the parser has completed it, so that
  // errors come in document order.
  void DecodeSection(const Member& m) {
    const Path root;
    const Path p = root.Key(m.key);
    const Node& v = m.value;
    if (m.key == "semap") {
      const int64_t version = r_.Integer(v, p);
      if (version != kSceneFormatVersion) {
        r_.Fail(ErrorCode::kUnsupported, v, p,
                "format version " + std::to_string(version) +
                    " is not supported (this reader knows version " +
                    std::to_string(kSceneFormatVersion) + ")");
      }
      out_.scene.version = static_cast<int>(version);
      out_.have_version = true;
    } else if (m.key == "taxonomy") {
      if (v.kind != Node::Kind::kNull) DecodeTaxonomy(v, p);
    } else if (m.key == "models") {
      if (v.kind != Node::Kind::kNull) DecodeModels(v, p);
    } else if (m.key == "instances") {
      // The elements were streamed to DecodeInstance already.
      r_.ExpectSeq(v, p);
      for (size_t k = 0; k < v.items.size(); ++k) DecodeInstance(v.items[k], k);
    } else if (m.key == "relations") {
      if (v.kind != Node::Kind::kNull) DecodeRelations(v, p);
    } else if (m.key == "rules") {
      if (v.kind != Node::Kind::kNull) DecodeRules(v, p);
    } else {
      semap::Fail(ErrorCode::kBadValue, r_.ctx(), m.line > 0 ? m.line : v.line,
                  p,
                  "unknown key " + Quote(m.key) +
                      " (expected semap, taxonomy, models, instances, "
                      "relations, rules)");
    }
  }

  // After the whole document: the checks that need all of it.
  void Finish(const Node& root) {
    const Path p;
    if (root.kind == Node::Kind::kNull) {
      r_.Fail(ErrorCode::kMissingField, root, p,
              "the document is empty; a scene needs at least `semap: 1`");
    }
    r_.ExpectMap(root, p);
    if (!out_.have_version) {
      r_.Fail(ErrorCode::kMissingField, root, p,
              "required key \"semap\" (format version) is missing");
    }
  }

 private:
  void DecodePose(const Node& n, const Path& p, InstanceDesc* inst) {
    r_.CheckKeys(n, p, {"xyz", "rpy", "quat"});
    Vec3 xyz = Vec3::Zero();
    if (const Node* v = Reader::Get(n, "xyz")) xyz = r_.Vector3(*v, p.Key("xyz"));
    const Node* rpy = Reader::Get(n, "rpy");
    const Node* quat = Reader::Get(n, "quat");
    if (rpy != nullptr && quat != nullptr) {
      r_.Fail(ErrorCode::kBadValue, n, p,
              "give either rpy or quat, not both");
    }
    if (quat != nullptr) {
      const Path qp = p.Key("quat");
      const auto q = r_.Array<4>(*quat, qp);
      auto unit = NormalizeQuaternion(q, r_.Loc(*quat, qp));
      if (!unit) throw Error(unit.errors().front());
      inst->pose = MakeTransform(xyz, unit->toRotationMatrix());
      inst->pose_form = PoseForm::kQuat;
    } else {
      std::array<double, 3> a{0.0, 0.0, 0.0};
      if (rpy != nullptr) a = r_.Array<3>(*rpy, p.Key("rpy"));
      inst->pose = MakeTransformRpy(xyz, a);
      inst->pose_form = PoseForm::kRpy;
    }
  }

  void DecodeTaxonomy(const Node& n, const Path& p) {
    r_.ExpectMap(n, p);
    for (const Member& m : n.members) {
      const Path cp = p.Key(m.key);
      if (m.key.empty()) {
        semap::Fail(ErrorCode::kBadValue, r_.ctx(), m.line, cp,
                    "class name must not be empty");
      }
      TaxonomyEntry e;
      e.class_name = m.key;
      if (m.value.kind != Node::Kind::kNull) e.parent = r_.String(m.value, cp);
      out_.scene.taxonomy.push_back(std::move(e));
      out_.taxonomy_lines.push_back(m.line > 0 ? m.line : m.value.line);
    }
  }

  void DecodeModels(const Node& n, const Path& p) {
    r_.ExpectSeq(n, p);
    std::unordered_map<std::string, size_t> seen;
    for (size_t i = 0; i < n.items.size(); ++i) {
      const Node& m = n.items[i];
      const Path mp = p.Index(i);
      r_.CheckKeys(m, mp, {"name", "class", "urdf", "links", "joints"});
      const Node* urdf = Reader::Get(m, "urdf");
      const Node* links = Reader::Get(m, "links");
      if (urdf != nullptr && (links != nullptr || Reader::Get(m, "joints"))) {
        r_.Fail(ErrorCode::kBadValue, m, mp,
                "a model has either `urdf` or `links`/`joints`, not both");
      }
      if (urdf == nullptr && links == nullptr) {
        r_.Fail(ErrorCode::kMissingField, m, mp,
                "a model needs `links` or `urdf`");
      }
      Model model;
      ModelSource source;
      if (urdf != nullptr) {
        model = DecodeUrdfModel(m, mp, *urdf, &source);
      } else {
        model = DecodeInlineModel(m, mp);
      }
      if (auto [it, inserted] = seen.emplace(model.name, i); !inserted) {
        r_.Fail(ErrorCode::kDuplicateName, m, mp,
                "model " + Quote(model.name) + " is already defined by " +
                    "models[" + std::to_string(it->second) + "]");
      }
      const Node* cls = Reader::Get(m, "class");
      out_.model_class_lines.push_back(cls != nullptr ? cls->line : m.line);
      out_.model_lines.push_back(m.line);
      out_.scene.models.push_back(std::move(model));
      out_.scene.model_sources.push_back(std::move(source));
    }
  }

  std::string Resolve(const std::string& path) const {
    fs::path fp(path);
    if (fp.is_absolute() || r_.ctx().base_dir.empty()) return path;
    return (fs::path(r_.ctx().base_dir) / fp).lexically_normal().string();
  }

  Model DecodeUrdfModel(const Node& m, const Path& mp, const Node& urdf,
                        ModelSource* source) {
    const Path up = mp.Key("urdf");
    source->urdf = r_.Name(urdf, up);
    source->resolved_urdf = Resolve(source->urdf);
    std::error_code ec;
    if (!fs::is_regular_file(source->resolved_urdf, ec)) {
      r_.Fail(ErrorCode::kFileNotFound, urdf, up,
              "URDF file " + Quote(source->resolved_urdf) + " does not exist");
    }
    Model model;
    try {
      model = ImportUrdf(source->resolved_urdf, r_.ctx().options.urdf);
    } catch (const Error& e) {
      Relocate(e, r_.Loc(urdf, up), "");
    }
    if (const Node* v = Reader::Get(m, "name")) {
      model.name = r_.Name(*v, mp.Key("name"));
    }
    if (const Node* v = Reader::Get(m, "class")) {
      model.class_name = r_.Name(*v, mp.Key("class"));
    }
    if (model.name.empty()) {
      r_.Fail(ErrorCode::kMissingField, m, mp,
              "the URDF has no robot name; give the model a `name`");
    }
    if (model.class_name.empty()) model.class_name = model.name;
    return model;
  }

  Model DecodeInlineModel(const Node& m, const Path& mp) {
    Model model;
    model.name = r_.Name(r_.Require(m, mp, "name"), mp.Key("name"));
    model.class_name = r_.Name(r_.Require(m, mp, "class"), mp.Key("class"));
    model.source = r_.Loc(m, mp);
    const Node& links = r_.Require(m, mp, "links");
    const Path lp = mp.Key("links");
    r_.ExpectSeq(links, lp);
    if (links.items.empty()) {
      r_.Fail(ErrorCode::kBadValue, links, lp, "a model needs at least one link");
    }
    std::unordered_map<std::string, int> link_index;
    for (size_t i = 0; i < links.items.size(); ++i) {
      const Node& l = links.items[i];
      const Path p = lp.Index(i);
      r_.CheckKeys(l, p, {"name", "geometry"});
      Link link;
      link.name = r_.Name(r_.Require(l, p, "name"), p.Key("name"));
      if (!link_index.emplace(link.name, static_cast<int>(i)).second) {
        r_.Fail(ErrorCode::kDuplicateName, l, p,
                "link " + Quote(link.name) + " is defined twice in model " +
                    Quote(model.name));
      }
      if (const Node* g = Reader::Get(l, "geometry")) {
        const Path gp = p.Key("geometry");
        r_.ExpectSeq(*g, gp);
        for (size_t k = 0; k < g->items.size(); ++k) {
          link.shapes.push_back(DecodeShape(g->items[k], gp.Index(k)));
        }
      }
      model.links.push_back(std::move(link));
    }
    if (const Node* joints = Reader::Get(m, "joints")) {
      const Path jp = mp.Key("joints");
      r_.ExpectSeq(*joints, jp);
      std::unordered_set<std::string> names;
      for (size_t i = 0; i < joints->items.size(); ++i) {
        Joint j = DecodeJoint(joints->items[i], jp.Index(i), link_index);
        if (!names.insert(j.name).second) {
          r_.Fail(ErrorCode::kDuplicateName, joints->items[i], jp.Index(i),
                  "joint " + Quote(j.name) + " is defined twice in model " +
                      Quote(model.name));
        }
        model.joints.push_back(std::move(j));
      }
    }
    try {
      model.Finalize();
    } catch (const Error& e) {
      Relocate(e, r_.Loc(m, mp), "model " + Quote(model.name));
    }
    return model;
  }

  Joint DecodeJoint(const Node& n, const Path& p,
                    const std::unordered_map<std::string, int>& links) {
    r_.CheckKeys(n, p,
                 {"name", "type", "parent", "child", "origin", "axis", "limits"});
    Joint j;
    j.name = r_.Name(r_.Require(n, p, "name"), p.Key("name"));
    const Path tp = p.Key("type");
    const size_t type = r_.Enum(r_.Require(n, p, "type"), tp,
                                {"fixed", "revolute", "continuous", "prismatic"});
    j.type = static_cast<JointType>(type);
    auto link = [&](std::string_view key) {
      const Node& v = r_.Require(n, p, key);
      const Path kp = p.Key(key);
      const std::string name = r_.Name(v, kp);
      auto it = links.find(name);
      if (it == links.end()) {
        r_.Fail(ErrorCode::kUnknownLink, v, kp,
                "joint " + Quote(j.name) + " names link " + Quote(name) +
                    ", which the model does not define");
      }
      return it->second;
    };
    j.parent_link = link("parent");
    j.child_link = link("child");
    if (const Node* v = Reader::Get(n, "origin")) {
      j.origin = ReadOrigin(r_, *v, p.Key("origin"));
    }
    if (const Node* v = Reader::Get(n, "axis")) {
      const Path ap = p.Key("axis");
      const Vec3 axis = r_.Vector3(*v, ap);
      if (axis.norm() < 1e-9) {
        r_.Fail(ErrorCode::kBadValue, *v, ap, "joint axis must not be zero");
      }
      j.axis = axis.normalized();
    }
    if (const Node* v = Reader::Get(n, "limits")) {
      const Path lp = p.Key("limits");
      r_.CheckKeys(*v, lp, {"lower", "upper"});
      j.lower = r_.Number(r_.Require(*v, lp, "lower"), lp.Key("lower"));
      j.upper = r_.Number(r_.Require(*v, lp, "upper"), lp.Key("upper"));
      if (j.lower > j.upper) {
        r_.Fail(ErrorCode::kBadValue, *v, lp,
                "lower limit " + FormatDouble(j.lower) +
                    " is above upper limit " + FormatDouble(j.upper));
      }
      j.has_limits = true;
    }
    return j;
  }

  Shape DecodeShape(const Node& n, const Path& p) {
    r_.CheckKeys(n, p, {"box", "cylinder", "sphere", "mesh", "polygon", "origin"});
    Shape s;
    int kinds = 0;
    for (const Member& m : n.members) kinds += m.key != "origin";
    if (kinds != 1) {
      r_.Fail(ErrorCode::kBadValue, n, p,
              "a geometry entry needs exactly one of box, cylinder, sphere, "
              "mesh, polygon; got " + std::to_string(kinds));
    }
    if (const Node* v = Reader::Get(n, "origin")) {
      s.origin = ReadOrigin(r_, *v, p.Key("origin"));
    }
    if (const Node* v = n.Find("box")) {
      const Path bp = p.Key("box");
      r_.CheckKeys(*v, bp, {"size"});
      const Node& size = r_.Require(*v, bp, "size");
      const Path sp = bp.Key("size");
      s.kind = ShapeKind::kBox;
      s.size = r_.Vector3(size, sp);
      for (int i = 0; i < 3; ++i) {
        if (!(s.size[i] > 0.0)) {
          r_.Fail(ErrorCode::kBadValue, size, sp,
                  "box sizes must be positive, got " + FormatDouble(s.size[i]));
        }
      }
    } else if (const Node* v = n.Find("cylinder")) {
      const Path cp = p.Key("cylinder");
      r_.CheckKeys(*v, cp, {"radius", "length"});
      s.kind = ShapeKind::kCylinder;
      s.radius = r_.Positive(r_.Require(*v, cp, "radius"), cp.Key("radius"));
      s.length = r_.Positive(r_.Require(*v, cp, "length"), cp.Key("length"));
    } else if (const Node* v = n.Find("sphere")) {
      const Path sp = p.Key("sphere");
      r_.CheckKeys(*v, sp, {"radius"});
      s.kind = ShapeKind::kSphere;
      s.radius = r_.Positive(r_.Require(*v, sp, "radius"), sp.Key("radius"));
    } else if (const Node* v = n.Find("mesh")) {
      DecodeMesh(*v, p.Key("mesh"), &s);
    } else if (const Node* v = n.Find("polygon")) {
      const Path pp = p.Key("polygon");
      r_.CheckKeys(*v, pp, {"points", "height"});
      s.kind = ShapeKind::kPolygon;
      const Node& pts = r_.Require(*v, pp, "points");
      const Path ptp = pp.Key("points");
      r_.ExpectSeq(pts, ptp);
      if (pts.items.size() < 3) {
        r_.Fail(ErrorCode::kBadValue, pts, ptp,
                "a polygon needs at least 3 points, got " +
                    std::to_string(pts.items.size()));
      }
      for (size_t i = 0; i < pts.items.size(); ++i) {
        const auto xy = r_.Array<2>(pts.items[i], ptp.Index(i));
        s.polygon.emplace_back(xy[0], xy[1]);
      }
      s.height = r_.Positive(r_.Require(*v, pp, "height"), pp.Key("height"));
    }
    return s;
  }

  void DecodeMesh(const Node& v, const Path& mp, Shape* s) {
    r_.CheckKeys(v, mp, {"file", "scale", "vertices", "triangles"});
    s->kind = ShapeKind::kMesh;
    if (const Node* sc = Reader::Get(v, "scale")) {
      const Path sp = mp.Key("scale");
      s->scale = r_.Vector3(*sc, sp);
      for (int i = 0; i < 3; ++i) {
        if (s->scale[i] == 0.0) {
          r_.Fail(ErrorCode::kBadValue, *sc, sp, "mesh scale must not be 0");
        }
      }
    }
    const Node* file = Reader::Get(v, "file");
    const Node* vertices = Reader::Get(v, "vertices");
    const Node* triangles = Reader::Get(v, "triangles");
    if (file != nullptr) {
      if (vertices != nullptr || triangles != nullptr) {
        r_.Fail(ErrorCode::kBadValue, v, mp,
                "a mesh has either `file` or `vertices`/`triangles`");
      }
      const Path fp = mp.Key("file");
      s->file = r_.Name(*file, fp);
      s->resolved_file = Resolve(s->file);
      auto it = mesh_cache_.find(s->resolved_file);
      if (it == mesh_cache_.end()) {
        std::error_code ec;
        if (!fs::is_regular_file(s->resolved_file, ec)) {
          r_.Fail(ErrorCode::kFileNotFound, *file, fp,
                  "mesh file " + Quote(s->resolved_file) + " does not exist");
        }
        TriangleMesh mesh;
        try {
          mesh = ReadMeshFile(s->resolved_file, r_.ctx().options.mesh_limits);
        } catch (const Error& e) {
          Relocate(e, r_.Loc(*file, fp), "");
        }
        it = mesh_cache_.emplace(s->resolved_file, std::move(mesh)).first;
      }
      s->mesh = it->second;
      return;
    }
    if (vertices == nullptr || triangles == nullptr) {
      r_.Fail(ErrorCode::kMissingField, v, mp,
              "a mesh needs `file`, or both `vertices` and `triangles`");
    }
    const Path vp = mp.Key("vertices");
    const Path tp = mp.Key("triangles");
    r_.ExpectSeq(*vertices, vp);
    r_.ExpectSeq(*triangles, tp);
    for (size_t i = 0; i < vertices->items.size(); ++i) {
      s->mesh.vertices.push_back(r_.Vector3(vertices->items[i], vp.Index(i)));
    }
    const size_t nv = s->mesh.vertices.size();
    for (size_t i = 0; i < triangles->items.size(); ++i) {
      const Node& t = triangles->items[i];
      const Path ti = tp.Index(i);
      if (!t.is_seq() || t.items.size() != 3) {
        r_.Fail(ErrorCode::kBadValue, t, ti,
                "expected 3 vertex indices, got " + Describe(t));
      }
      std::array<uint32_t, 3> tri{};
      for (size_t k = 0; k < 3; ++k) {
        const int64_t idx = r_.Integer(t.items[k], ti.Index(k));
        if (idx < 0 || static_cast<uint64_t>(idx) >= nv) {
          r_.Fail(ErrorCode::kBadMesh, t.items[k], ti.Index(k),
                  "vertex index " + std::to_string(idx) +
                      " is out of range (the mesh has " + std::to_string(nv) +
                      " vertices)");
        }
        tri[k] = static_cast<uint32_t>(idx);
      }
      s->mesh.triangles.push_back(tri);
    }
    if (s->mesh.triangles.empty()) {
      r_.Fail(ErrorCode::kBadMesh, *triangles, tp, "the mesh has no triangles");
    }
  }

  SelectorDesc DecodeSelector(const Node& n, const Path& p) {
    r_.CheckKeys(n, p, {"class", "names", "geometry"});
    SelectorDesc s;
    const Node* cls = Reader::Get(n, "class");
    const Node* names = Reader::Get(n, "names");
    if ((cls != nullptr) == (names != nullptr)) {
      r_.Fail(cls == nullptr ? ErrorCode::kMissingField : ErrorCode::kBadValue,
              n, p, "give exactly one of `class` or `names`");
    }
    if (cls != nullptr) s.class_name = r_.Name(*cls, p.Key("class"));
    if (names != nullptr) {
      const Path np = p.Key("names");
      r_.ExpectSeq(*names, np);
      if (names->items.empty()) {
        r_.Fail(ErrorCode::kBadValue, *names, np, "`names` must not be empty");
      }
      std::unordered_set<std::string> seen;
      for (size_t i = 0; i < names->items.size(); ++i) {
        std::string name = r_.Name(names->items[i], np.Index(i));
        if (!seen.insert(name).second) {
          r_.Fail(ErrorCode::kDuplicateName, names->items[i], np.Index(i),
                  "instance " + Quote(name) + " is listed twice");
        }
        s.names.push_back(std::move(name));
      }
    }
    if (const Node* g = Reader::Get(n, "geometry")) {
      const Path gp = p.Key("geometry");
      const std::string kind = r_.String(*g, gp);
      s.geometry = ParseGeometryKind(kind);
      if (!s.geometry) {
        r_.Fail(ErrorCode::kBadValue, *g, gp, UnknownKindMessage(kind));
      }
    }
    return s;
  }

  void DecodeRelations(const Node& n, const Path& p) {
    r_.ExpectSeq(n, p);
    std::unordered_map<std::string, size_t> seen;
    for (size_t i = 0; i < n.items.size(); ++i) {
      const Node& e = n.items[i];
      const Path rp = p.Index(i);
      r_.CheckKeys(e, rp, SpecKeys());
      RelationSpecDesc spec;
      spec.name = r_.Name(r_.Require(e, rp, "name"), rp.Key("name"));
      if (auto [it, ok] = seen.emplace(spec.name, i); !ok) {
        r_.Fail(ErrorCode::kDuplicateName, e, rp,
                "relation " + Quote(spec.name) + " is already defined by " +
                    "relations[" + std::to_string(it->second) + "]");
      }
      const Node& test = r_.Require(e, rp, "test");
      spec.test = r_.Name(test, rp.Key("test"));
      if (FindTest(spec.test) == nullptr) {
        r_.Fail(ErrorCode::kBadValue, test, rp.Key("test"),
                UnknownTestMessage(spec.test));
      }
      spec.subject = DecodeSelector(r_.Require(e, rp, "subject"),
                                    rp.Key("subject"));
      spec.object = DecodeSelector(r_.Require(e, rp, "object"),
                                   rp.Key("object"));
      DecodeParams(e, rp, &spec);
      out_.scene.relations.push_back(std::move(spec));
      out_.relation_lines.push_back(e.line);
    }
  }

  // One relation mapping as DecodeSpecParams reads it. Errors throw.
  class NodeParams final : public ParamSource {
   public:
    NodeParams(const Reader& r, const Node& e, const Path& path)
        : r_(r), e_(e), path_(path) {}
    bool Has(std::string_view key) const override { return At(key) != nullptr; }
    bool IsMap(std::string_view key) const override {
      const Node* v = At(key);
      return v != nullptr && v->is_map();
    }
    void CheckKeys(std::string_view key,
                   std::initializer_list<std::string_view> allowed) override {
      WithPath(key, [&](const Path& p) { r_.CheckKeys(*At(key), p, allowed); });
    }
    double Number(std::string_view key) override {
      double v = 0.0;
      WithPath(key, [&](const Path& p) { v = r_.Number(*At(key), p); });
      return v;
    }
    bool Bool(std::string_view key) override {
      bool v = false;
      WithPath(key, [&](const Path& p) { v = r_.Bool(*At(key), p); });
      return v;
    }
    std::string Text(std::string_view key) override {
      std::string v;
      WithPath(key, [&](const Path& p) { v = r_.String(*At(key), p); });
      return v;
    }
    void Fail(ErrorCode code, std::string_view key,
              const std::string& message) override {
      if (key.empty()) r_.Fail(code, e_, path_, message);
      WithPath(key, [&](const Path& p) { r_.Fail(code, *At(key), p, message); });
    }

   private:
    // The value at a dotted key (`hysteresis.enter`), or nullptr.
    const Node* At(std::string_view key) const {
      const Node* v = &e_;
      for (std::string_view part : Parts(key)) {
        if (!v->is_map()) return nullptr;
        v = Reader::Get(*v, part);
        if (v == nullptr) return nullptr;
      }
      return v;
    }
    static std::vector<std::string_view> Parts(std::string_view key) {
      std::vector<std::string_view> parts;
      size_t start = 0;
      while (true) {
        const size_t dot = key.find('.', start);
        parts.push_back(key.substr(start, dot - start));
        if (dot == std::string_view::npos) return parts;
        start = dot + 1;
      }
    }
    // Calls f with the Path of a key of at most two parts.
    template <class F>
    void WithPath(std::string_view key, F&& f) const {
      const std::vector<std::string_view> parts = Parts(key);
      const Path first = path_.Key(parts[0]);
      if (parts.size() == 1) {
        f(first);
      } else {
        f(first.Key(parts[1]));
      }
    }
    const Reader& r_;
    const Node& e_;
    const Path& path_;
  };

  void DecodeParams(const Node& e, const Path& rp, RelationSpecDesc* spec) {
    NodeParams params(r_, e, rp);
    DecodeSpecParams(params, spec);
  }

  // A YAML/JSON node as nlohmann JSON (for rules).
  nlohmann::ordered_json ToJson(const Node& n, const Path& p) const {
    using nlohmann::ordered_json;
    switch (n.kind) {
      case Node::Kind::kNull: return nullptr;
      case Node::Kind::kBool: return n.boolean;
      case Node::Kind::kInt: return n.integer;
      case Node::Kind::kFloat: return r_.Number(n, p);
      case Node::Kind::kString: return n.text;
      case Node::Kind::kScalar: {
        if (n.text == "true" || n.text == "True" || n.text == "TRUE") return true;
        if (n.text == "false" || n.text == "False" || n.text == "FALSE") {
          return false;
        }
        std::string_view s = n.text;
        if (!s.empty() && s[0] == '+') s.remove_prefix(1);
        int64_t i = 0;
        auto r = std::from_chars(s.data(), s.data() + s.size(), i);
        if (!s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size()) {
          return i;
        }
        double d = 0.0;
        if (Reader::ParseYamlNumber(n.text, &d)) return r_.Number(n, p);
        return n.text;
      }
      case Node::Kind::kSeq: {
        ordered_json a = ordered_json::array();
        for (size_t i = 0; i < n.items.size(); ++i) {
          a.push_back(ToJson(n.items[i], p.Index(i)));
        }
        return a;
      }
      case Node::Kind::kMap: {
        ordered_json o = ordered_json::object();
        for (const Member& m : n.members) o[m.key] = ToJson(m.value, p.Key(m.key));
        return o;
      }
    }
    return nullptr;
  }

  void DecodeRules(const Node& n, const Path& p) {
    r_.ExpectSeq(n, p);
    for (size_t i = 0; i < n.items.size(); ++i) {
      const Node& rule = n.items[i];
      const Path rp = p.Index(i);
      if (!rule.is_map()) {
        r_.Fail(ErrorCode::kBadValue, rule, rp,
                "a rule must be a mapping, got " + Describe(rule));
      }
      out_.scene.rules.push_back(ToJson(rule, rp).dump());
    }
  }

  Reader r_;
  Decoded& out_;
  std::unordered_map<std::string, TriangleMesh> mesh_cache_;
};

// ---------------------------------------------------------------------------
// Link pass: names and cross references.

// Pass 1, taxonomy: known parents, no cycles. Fills `classes` (class ->
// entry index).
void LinkTaxonomy(const Context& ctx, const Decoded& d,
                  std::unordered_map<std::string, size_t>& classes) {
  const SceneDescription& s = d.scene;
  const Path root;
  const Path tax = root.Key("taxonomy");
  for (size_t i = 0; i < s.taxonomy.size(); ++i) {
    classes.emplace(s.taxonomy[i].class_name, i);  // duplicates: builder
  }
  for (size_t i = 0; i < s.taxonomy.size(); ++i) {
    const TaxonomyEntry& e = s.taxonomy[i];
    const Path cp = tax.Key(e.class_name);
    if (!e.parent.empty() && !classes.count(e.parent)) {
      Fail(ErrorCode::kUnknownClass, ctx, d.taxonomy_lines[i], cp,
           "class " + Quote(e.class_name) + " has parent " + Quote(e.parent) +
               ", which the taxonomy does not define");
    }
  }
  for (size_t i = 0; i < s.taxonomy.size(); ++i) {
    // Walk up; a chain longer than the taxonomy is a cycle.
    size_t steps = 0;
    std::string c = s.taxonomy[i].class_name;
    while (true) {
      const std::string& parent = s.taxonomy[classes[c]].parent;
      if (parent.empty()) break;
      if (parent == s.taxonomy[i].class_name || ++steps > s.taxonomy.size()) {
        Fail(ErrorCode::kCycle, ctx, d.taxonomy_lines[i],
             tax.Key(s.taxonomy[i].class_name),
             "class " + Quote(s.taxonomy[i].class_name) +
                 " is its own ancestor");
      }
      c = parent;
    }
  }
}

// Pass 2, instances: unique names, known models and joints, positions
// within limits. Fills `instances` (name -> index).
void LinkInstances(const Context& ctx, const Decoded& d,
                   std::unordered_map<std::string_view, uint32_t>& instances) {
  const SceneDescription& s = d.scene;
  const Path root;
  instances.reserve(s.instances.size());
  std::unordered_map<std::string, size_t> models;
  for (size_t i = 0; i < s.models.size(); ++i) models.emplace(s.models[i].name, i);
  const Path ip = root.Key("instances");
  for (size_t i = 0; i < s.instances.size(); ++i) {
    const InstanceDesc& inst = s.instances[i];
    const InstanceLines& lines = d.instance_lines[i];
    const Path p = ip.Index(i);
    if (inst.name == kMapFrame) {
      Fail(ErrorCode::kDuplicateName, ctx, lines.entry, p.Key("name"),
           "instance name \"map\" is taken by the root frame");
    }
    auto [it, inserted] =
        instances.emplace(std::string_view(inst.name), static_cast<uint32_t>(i));
    if (!inserted) {
      Fail(ErrorCode::kDuplicateName, ctx, lines.entry, p.Key("name"),
           "instance " + Quote(inst.name) + " is already defined by instances[" +
               std::to_string(it->second) + "]");
    }
    auto m = models.find(inst.model);
    if (m == models.end()) {
      Fail(ErrorCode::kUnknownModel, ctx, lines.model, p.Key("model"),
           "instance " + Quote(inst.name) + " uses model " + Quote(inst.model) +
               ", which the scene does not define");
    }
    const Model& model = s.models[m->second];
    const Path jp = p.Key("joints");
    for (const auto& [joint_name, q] : inst.joints) {
      const auto j = model.FindJoint(joint_name);
      if (!j) {
        Fail(ErrorCode::kUnknownJoint, ctx, lines.joints, jp.Key(joint_name),
             "model " + Quote(model.name) + " has no joint " +
                 Quote(joint_name));
      }
      const Joint& joint = model.joints[*j];
      if (!joint.is_movable()) {
        Fail(ErrorCode::kBadValue, ctx, lines.joints, jp.Key(joint_name),
             "joint " + Quote(joint_name) + " of model " + Quote(model.name) +
                 " is fixed and takes no position");
      }
      if (joint.has_limits && (q < joint.lower || q > joint.upper)) {
        Fail(ErrorCode::kBadValue, ctx, lines.joints, jp.Key(joint_name),
             "position " + FormatDouble(q) + " of joint " + Quote(joint_name) +
                 " is outside its limits [" + FormatDouble(joint.lower) +
                 ", " + FormatDouble(joint.upper) + "]");
      }
    }
  }
}

// Pass 3, parents: the map or another instance, and no loops.
void LinkParents(const Context& ctx, const Decoded& d,
                 const std::unordered_map<std::string_view, uint32_t>& instances) {
  const SceneDescription& s = d.scene;
  const Path root;
  const Path ip = root.Key("instances");
  constexpr uint32_t kMap = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> parent(s.instances.size(), kMap);
  for (size_t i = 0; i < s.instances.size(); ++i) {
    const InstanceDesc& inst = s.instances[i];
    if (inst.parent == kMapFrame) continue;
    auto it = instances.find(inst.parent);
    const int line = d.instance_lines[i].parent > 0 ? d.instance_lines[i].parent
                                                    : d.instance_lines[i].entry;
    if (it == instances.end()) {
      Fail(ErrorCode::kUnknownFrame, ctx, line, ip.Index(i).Key("parent"),
           "parent frame " + Quote(inst.parent) + " of instance " +
               Quote(inst.name) + " is neither \"map\" nor an instance");
    }
    parent[i] = it->second;
  }
  // 0 = unvisited, 1 = on the current walk, 2 = reaches the map.
  std::vector<uint8_t> state(s.instances.size(), 0);
  std::vector<uint32_t> walk;
  for (size_t start = 0; start < s.instances.size(); ++start) {
    walk.clear();
    uint32_t v = static_cast<uint32_t>(start);
    while (v != kMap && state[v] == 0) {
      state[v] = 1;
      walk.push_back(v);
      v = parent[v];
    }
    if (v != kMap && state[v] == 1) {
      std::string chain;
      for (uint32_t k = v;;) {
        chain += s.instances[k].name + " -> ";
        k = parent[k];
        if (k == v) break;
      }
      chain += s.instances[v].name;
      const int line = d.instance_lines[v].parent > 0
                           ? d.instance_lines[v].parent
                           : d.instance_lines[v].entry;
      Fail(ErrorCode::kCycle, ctx, line, ip.Index(v).Key("parent"),
           "parent chain loops: " + chain);
    }
    for (uint32_t w : walk) state[w] = 2;
  }
}

// Pass 4, relations: the classes and instance names they select exist.
void LinkRelations(const Context& ctx, const Decoded& d,
                   const std::unordered_map<std::string, size_t>& classes,
                   const std::unordered_map<std::string_view, uint32_t>& instances) {
  const SceneDescription& s = d.scene;
  const Path root;
  std::unordered_set<std::string> model_classes;
  for (const Model& m : s.models) model_classes.insert(m.class_name);
  const Path rp = root.Key("relations");
  for (size_t i = 0; i < s.relations.size(); ++i) {
    const RelationSpecDesc& spec = s.relations[i];
    const Path p = rp.Index(i);
    const std::pair<const SelectorDesc*, std::string_view> sides[] = {
        {&spec.subject, "subject"}, {&spec.object, "object"}};
    for (const auto& [sel, key] : sides) {
      const Path sp = p.Key(key);
      if (sel->by_class() && !classes.count(sel->class_name) &&
          !model_classes.count(sel->class_name)) {
        Fail(ErrorCode::kUnknownClass, ctx, d.relation_lines[i],
             sp.Key("class"),
             "relation " + Quote(spec.name) + " names class " +
                 Quote(sel->class_name) +
                 ", which neither the taxonomy nor any model defines");
      }
      for (size_t k = 0; k < sel->names.size(); ++k) {
        if (!instances.count(sel->names[k])) {
          Fail(ErrorCode::kUnknownInstance, ctx, d.relation_lines[i],
               sp.Key("names").Index(k),
               "relation " + Quote(spec.name) + " names instance " +
                   Quote(sel->names[k]) + ", which the scene does not define");
        }
      }
    }
  }
}

// Checks every cross reference of a decoded scene, in four passes.
void LinkScene(const Context& ctx, Decoded& d) {
  std::unordered_map<std::string, size_t> classes;
  std::unordered_map<std::string_view, uint32_t> instances;
  LinkTaxonomy(ctx, d, classes);
  LinkInstances(ctx, d, instances);
  LinkParents(ctx, d, instances);
  LinkRelations(ctx, d, classes, instances);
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

SceneDescription Parse(const std::string& text, Context ctx) {
  ctx.json = LooksLikeJson(text, ctx.name);
  Decoded decoded;
  SceneDecoder decoder(ctx, decoded);
  // Aliases may not expand a document far beyond its text.
  const size_t budget = 4 * text.size() + 4096;
  DocBuilder builder(
      ctx, [&](Node&& n, size_t index) { decoder.DecodeInstance(n, index); },
      [&](const Member& m) { decoder.DecodeSection(m); }, budget);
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
  Node root = builder.TakeRoot();
  decoder.Finish(root);
  LinkScene(ctx, decoded);
  decoded.scene.source = ctx.name;
  decoded.scene.base_dir = ctx.base_dir;
  return std::move(decoded.scene);
}

// ---------------------------------------------------------------------------
// Writing.

Node Str(std::string s) {
  Node n;
  n.kind = Node::Kind::kString;
  n.text = std::move(s);
  return n;
}
Node Num(double v) {
  Node n;
  n.kind = Node::Kind::kFloat;
  n.number = v;
  return n;
}
Node Int(int64_t v) {
  Node n;
  n.kind = Node::Kind::kInt;
  n.integer = v;
  return n;
}
Node Bool(bool v) {
  Node n;
  n.kind = Node::Kind::kBool;
  n.boolean = v;
  return n;
}
Node Map(bool flow = false) {
  Node n;
  n.kind = Node::Kind::kMap;
  n.flow = flow;
  return n;
}
Node Seq(bool flow = false) {
  Node n;
  n.kind = Node::Kind::kSeq;
  n.flow = flow;
  return n;
}
void Put(Node& map, std::string key, Node value) {
  map.members.push_back(Member{std::move(key), 0, std::move(value)});
}
template <class V>
Node Numbers(const V& v, int n) {
  Node s = Seq(true);
  for (int i = 0; i < n; ++i) s.items.push_back(Num(v[i]));
  return s;
}

Node FromJson(const nlohmann::ordered_json& j) {
  if (j.is_null()) return Node{};
  if (j.is_boolean()) return Bool(j.get<bool>());
  if (j.is_number_integer()) return Int(j.get<int64_t>());
  if (j.is_number()) return Num(j.get<double>());
  if (j.is_string()) return Str(j.get<std::string>());
  if (j.is_array()) {
    Node s = Seq();
    for (const auto& e : j) s.items.push_back(FromJson(e));
    return s;
  }
  Node m = Map();
  for (const auto& el : j.items()) Put(m, el.key(), FromJson(el.value()));
  return m;
}

class SceneWriter {
 public:
  // `rebase`: write relative paths as absolute resolved ones.
  SceneWriter(const SceneDescription& s, bool rebase) : s_(s), rebase_(rebase) {}

  Node Origin(const Transform& X) const {
    Node o = Map(true);
    Put(o, "xyz", Numbers(X.translation(), 3));
    Put(o, "rpy", Numbers(RpyFromRotation(X.linear()), 3));
    return o;
  }

  std::string Ref(const std::string& written, const std::string& resolved) const {
    if (!rebase_ || fs::path(written).is_absolute() || resolved.empty()) {
      return written;
    }
    return fs::absolute(resolved).lexically_normal().string();
  }

  Node ShapeNode(const Shape& shape) const {
    Node g = Map();
    switch (shape.kind) {
      case ShapeKind::kBox: {
        Node b = Map(true);
        Put(b, "size", Numbers(shape.size, 3));
        Put(g, "box", std::move(b));
        break;
      }
      case ShapeKind::kCylinder: {
        Node c = Map(true);
        Put(c, "radius", Num(shape.radius));
        Put(c, "length", Num(shape.length));
        Put(g, "cylinder", std::move(c));
        break;
      }
      case ShapeKind::kSphere: {
        Node c = Map(true);
        Put(c, "radius", Num(shape.radius));
        Put(g, "sphere", std::move(c));
        break;
      }
      case ShapeKind::kMesh: {
        Node m = Map(!shape.file.empty());
        if (!shape.file.empty()) {
          Put(m, "file", Str(Ref(shape.file, shape.resolved_file)));
        } else {
          Node v = Seq();
          for (const Vec3& p : shape.mesh.vertices) v.items.push_back(Numbers(p, 3));
          Node t = Seq();
          for (const auto& tri : shape.mesh.triangles) {
            Node e = Seq(true);
            for (uint32_t k : tri) e.items.push_back(Int(k));
            t.items.push_back(std::move(e));
          }
          Put(m, "vertices", std::move(v));
          Put(m, "triangles", std::move(t));
        }
        if (shape.scale != Vec3::Ones()) Put(m, "scale", Numbers(shape.scale, 3));
        Put(g, "mesh", std::move(m));
        break;
      }
      case ShapeKind::kPolygon: {
        Node p = Map();
        Node pts = Seq(true);
        for (const Vec2& q : shape.polygon) pts.items.push_back(Numbers(q, 2));
        Put(p, "points", std::move(pts));
        Put(p, "height", Num(shape.height));
        Put(g, "polygon", std::move(p));
        break;
      }
    }
    if (shape.origin.matrix() != Transform::Identity().matrix()) {
      Put(g, "origin", Origin(shape.origin));
    }
    return g;
  }

  Node ModelNode(size_t i) const {
    const Model& model = s_.models[i];
    const ModelSource src =
        i < s_.model_sources.size() ? s_.model_sources[i] : ModelSource{};
    Node m = Map();
    Put(m, "name", Str(model.name));
    Put(m, "class", Str(model.class_name));
    if (src.is_urdf()) {
      Put(m, "urdf", Str(Ref(src.urdf, src.resolved_urdf)));
      return m;
    }
    Node links = Seq();
    for (const Link& link : model.links) {
      Node l = Map();
      Put(l, "name", Str(link.name));
      if (!link.shapes.empty()) {
        Node g = Seq();
        for (const auto& shape : link.shapes) g.items.push_back(ShapeNode(shape));
        Put(l, "geometry", std::move(g));
      }
      links.items.push_back(std::move(l));
    }
    Put(m, "links", std::move(links));
    if (!model.joints.empty()) {
      Node joints = Seq();
      for (const Joint& j : model.joints) {
        Node n = Map();
        Put(n, "name", Str(j.name));
        Put(n, "type", Str(ToString(j.type)));
        Put(n, "parent", Str(model.links[j.parent_link].name));
        Put(n, "child", Str(model.links[j.child_link].name));
        Put(n, "origin", Origin(j.origin));
        Put(n, "axis", Numbers(j.axis, 3));
        if (j.has_limits) {
          Node lim = Map(true);
          Put(lim, "lower", Num(j.lower));
          Put(lim, "upper", Num(j.upper));
          Put(n, "limits", std::move(lim));
        }
        joints.items.push_back(std::move(n));
      }
      Put(m, "joints", std::move(joints));
    }
    return m;
  }

  Node InstanceNode(const InstanceDesc& inst) const {
    Node n = Map(true);
    Put(n, "name", Str(inst.name));
    Put(n, "model", Str(inst.model));
    if (inst.parent != kMapFrame) Put(n, "parent", Str(inst.parent));
    Node pose = Map(true);
    Put(pose, "xyz", Numbers(inst.pose.translation(), 3));
    if (inst.pose_form == PoseForm::kQuat) {
      const Eigen::Quaterniond q(inst.pose.linear());
      const double xyzw[4] = {q.x(), q.y(), q.z(), q.w()};
      Put(pose, "quat", Numbers(xyzw, 4));
    } else {
      Put(pose, "rpy", Numbers(RpyFromRotation(inst.pose.linear()), 3));
    }
    Put(n, "pose", std::move(pose));
    if (!inst.joints.empty()) {
      Node j = Map(true);
      for (const auto& [name, q] : inst.joints) Put(j, name, Num(q));
      Put(n, "joints", std::move(j));
    }
    return n;
  }

  Node Selector(const SelectorDesc& sel) const {
    Node n = Map(true);
    if (sel.by_class()) {
      Put(n, "class", Str(sel.class_name));
    } else {
      Node names = Seq(true);
      for (const auto& s : sel.names) names.items.push_back(Str(s));
      Put(n, "names", std::move(names));
    }
    if (sel.geometry) Put(n, "geometry", Str(semap::ToString(*sel.geometry)));
    return n;
  }

  Node RelationNode(const RelationSpecDesc& r) const {
    Node n = Map();
    Put(n, "name", Str(r.name));
    Put(n, "test", Str(r.test));
    Put(n, "subject", Selector(r.subject));
    Put(n, "object", Selector(r.object));
    if (r.range) Put(n, "range", Num(*r.range));
    if (r.gap) Put(n, "gap", Num(*r.gap));
    if (r.mode) Put(n, "mode", Str(ToString(*r.mode)));
    if (r.model) Put(n, "model", Str(ToString(*r.model)));
    if (r.scale) Put(n, "scale", Num(*r.scale));
    if (r.hysteresis_enter || r.hysteresis_exit) {
      const double enter = r.hysteresis_enter.value_or(0.0);
      const double exit = r.hysteresis_exit.value_or(0.0);
      if (enter == exit) {
        Put(n, "hysteresis", Num(enter));
      } else {
        Node h = Map(true);
        Put(h, "enter", Num(enter));
        Put(h, "exit", Num(exit));
        Put(n, "hysteresis", std::move(h));
      }
    }
    if (r.threshold) Put(n, "threshold", Num(*r.threshold));
    if (r.per_link) Put(n, "per_link", Bool(*r.per_link));
    if (r.bind) Put(n, "bind", Bool(*r.bind));
    if (r.frame) Put(n, "frame", Str(ToString(*r.frame)));
    return n;
  }

  // Calls out.Section(key, node) for the parts before and after instances and
  // out.Instance(node) for each instance.
  template <class Out>
  void Write(Out& out) const {
    out.Begin();
    out.Section("semap", Int(s_.version));
    Node tax = Map();
    for (const auto& e : s_.taxonomy) {
      Put(tax, e.class_name, e.parent.empty() ? Node{} : Str(e.parent));
    }
    out.Section("taxonomy", std::move(tax));
    Node models = Seq();
    for (size_t i = 0; i < s_.models.size(); ++i) {
      models.items.push_back(ModelNode(i));
    }
    out.Section("models", std::move(models));
    out.BeginInstances(s_.instances.size());
    for (const auto& inst : s_.instances) out.Instance(InstanceNode(inst));
    out.EndInstances();
    Node rel = Seq();
    for (const auto& r : s_.relations) rel.items.push_back(RelationNode(r));
    out.Section("relations", std::move(rel));
    Node rules = Seq();
    for (const auto& text : s_.rules) {
      rules.items.push_back(FromJson(nlohmann::ordered_json::parse(text)));
    }
    out.Section("rules", std::move(rules));
    out.End();
  }

 private:
  const SceneDescription& s_;
  bool rebase_;
};

// Strings a YAML reader would take for null, a bool or a number get quotes.
bool NeedsYamlQuotes(const std::string& s) {
  if (IsYamlNull(s)) return true;
  static const char* kWords[] = {"true", "True", "TRUE", "false", "False",
                                 "FALSE", "yes", "Yes", "YES", "no", "No",
                                 "NO", "on", "On", "ON", "off", "Off", "OFF",
                                 "y", "Y", "n", "N"};
  for (const char* w : kWords) {
    if (s == w) return true;
  }
  double d = 0.0;
  return Reader::ParseYamlNumber(s, &d);
}

class YamlOut {
 public:
  YamlOut() {
    e_.SetIndent(2);
    e_.SetSeqFormat(YAML::Block);
  }

  void Begin() { e_ << YAML::BeginMap; }
  void End() { e_ << YAML::EndMap; }
  void Section(const std::string& key, const Node& n) {
    e_ << YAML::Key << key << YAML::Value;
    Emit(n, false);
  }
  void BeginInstances(size_t count) {
    e_ << YAML::Key << "instances" << YAML::Value;
    if (count == 0) e_ << YAML::Flow;  // []
    e_ << YAML::BeginSeq;
  }
  void Instance(const Node& n) { Emit(n, false); }
  void EndInstances() { e_ << YAML::EndSeq; }
  std::string Take() { return std::string(e_.c_str()) + "\n"; }

 private:
  void Emit(const Node& n, bool in_flow) {
    switch (n.kind) {
      case Node::Kind::kNull: e_ << YAML::Null; break;
      case Node::Kind::kBool: e_ << (n.boolean ? "true" : "false"); break;
      case Node::Kind::kInt: e_ << std::to_string(n.integer); break;
      case Node::Kind::kFloat: e_ << FormatDouble(n.number); break;
      case Node::Kind::kString:
      case Node::Kind::kScalar:
        if (NeedsYamlQuotes(n.text)) e_ << YAML::DoubleQuoted;
        e_ << n.text;
        break;
      case Node::Kind::kSeq: {
        const bool flow = in_flow || n.flow || n.items.empty();
        if (flow) e_ << YAML::Flow;
        e_ << YAML::BeginSeq;
        for (const Node& c : n.items) Emit(c, flow);
        e_ << YAML::EndSeq;
        break;
      }
      case Node::Kind::kMap: {
        const bool flow = in_flow || n.flow || n.members.empty();
        if (flow) e_ << YAML::Flow;
        e_ << YAML::BeginMap;
        for (const Member& m : n.members) {
          if (NeedsYamlQuotes(m.key)) {
            e_ << YAML::Key << YAML::DoubleQuoted << m.key;
          } else {
            e_ << YAML::Key << m.key;
          }
          e_ << YAML::Value;
          Emit(m.value, flow);
        }
        e_ << YAML::EndMap;
        break;
      }
    }
  }

  YAML::Emitter e_;
};

class JsonOut {
 public:
  void Begin() { out_ += "{\n"; }
  void End() { out_ += "\n}\n"; }
  void Section(const std::string& key, const Node& n) {
    Sep();
    out_ += "  " + JsonString(key) + ": ";
    Emit(n, 1);
  }
  void BeginInstances(size_t) {
    Sep();
    out_ += "  \"instances\": [";
    count_ = 0;
  }
  void Instance(const Node& n) {
    out_ += count_++ == 0 ? "\n    " : ",\n    ";
    Emit(n, 2);
  }
  void EndInstances() { out_ += count_ == 0 ? "]" : "\n  ]"; }
  std::string Take() { return std::move(out_); }

 private:
  void Sep() {
    if (sections_++ > 0) out_ += ",\n";
  }
  static std::string JsonString(const std::string& s) {
    return nlohmann::json(s).dump();
  }
  void Indent(int level) { out_.append(2 * static_cast<size_t>(level), ' '); }

  void Emit(const Node& n, int level) {
    switch (n.kind) {
      case Node::Kind::kNull: out_ += "null"; break;
      case Node::Kind::kBool: out_ += n.boolean ? "true" : "false"; break;
      case Node::Kind::kInt: out_ += std::to_string(n.integer); break;
      case Node::Kind::kFloat: out_ += FormatDouble(n.number); break;
      case Node::Kind::kString:
      case Node::Kind::kScalar: out_ += JsonString(n.text); break;
      case Node::Kind::kSeq:
      case Node::Kind::kMap: {
        const bool is_map = n.is_map();
        const size_t size = is_map ? n.members.size() : n.items.size();
        out_ += is_map ? '{' : '[';
        const bool flow = n.flow || size == 0 || (level >= 2 && Flat(n));
        for (size_t i = 0; i < size; ++i) {
          if (i > 0) out_ += flow ? ", " : ",";
          if (!flow) {
            out_ += '\n';
            Indent(level + 1);
          }
          if (is_map) {
            out_ += JsonString(n.members[i].key) + ": ";
            Emit(n.members[i].value, level + 1);
          } else {
            Emit(n.items[i], level + 1);
          }
        }
        if (!flow && size > 0) {
          out_ += '\n';
          Indent(level);
        }
        out_ += is_map ? '}' : ']';
        break;
      }
    }
  }

  // True when no child is a non-flow container.
  static bool Flat(const Node& n) {
    for (const Node& c : n.items) {
      if (c.is_container() && !c.flow) return false;
    }
    for (const Member& m : n.members) {
      if (m.value.is_container() && !m.value.flow) return false;
    }
    return true;
  }

  std::string out_;
  int sections_ = 0;
  size_t count_ = 0;
};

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

}  // namespace

SceneDescription LoadScene(const std::string& path,
                           const SceneOptions& options) {
  const std::string text = ReadFileChecked(path, options);
  std::string base = fs::path(path).parent_path().string();
  if (base.empty()) base = ".";
  return LoadSceneString(text, base, path, options);
}

SceneDescription LoadSceneString(const std::string& text,
                                 const std::string& base_dir,
                                 const std::string& name,
                                 const SceneOptions& options) {
  if (text.size() > options.max_file_bytes) {
    throw Error(ErrorCode::kTooLarge, name,
                "scene text has " + std::to_string(text.size()) +
                    " bytes, more than the limit of " +
                    std::to_string(options.max_file_bytes));
  }
  Context ctx;
  ctx.name = name;
  ctx.base_dir = base_dir;
  ctx.options = options;
  return Parse(text, std::move(ctx));
}

std::string SceneToYaml(const SceneDescription& scene) {
  YamlOut out;
  SceneWriter(scene, false).Write(out);
  return out.Take();
}

std::string SceneToJson(const SceneDescription& scene) {
  JsonOut out;
  SceneWriter(scene, false).Write(out);
  return out.Take();
}

void WriteScene(const SceneDescription& scene, const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  bool rebase = false;
  if (!scene.base_dir.empty()) {
    std::error_code ec;
    fs::path target = fs::path(path).parent_path();
    if (target.empty()) target = ".";
    const fs::path a = fs::weakly_canonical(fs::absolute(target), ec);
    const fs::path b = fs::weakly_canonical(fs::absolute(scene.base_dir), ec);
    rebase = a != b;
  }
  std::string text;
  if (ext == ".json") {
    JsonOut out;
    SceneWriter(scene, rebase).Write(out);
    text = out.Take();
  } else {
    YamlOut out;
    SceneWriter(scene, rebase).Write(out);
    text = out.Take();
  }
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) {
    throw Error(ErrorCode::kFileNotFound, path, "cannot open for writing");
  }
  f.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!f) throw Error(ErrorCode::kFileNotFound, path, "write failed");
}

}  // namespace semap
