// SPDX-License-Identifier: Apache-2.0
// What the scene reader, decoder, link pass and writer share: the document
// tree that remembers source lines, element paths and locations for error
// messages, the reading context, the decoded scene with the lines the link
// pass reports, and the one entry point each stage offers the next
// (ReadDocument, DecodeScene, LinkScene). yaml-cpp and nlohmann stay in the
// .cpp files: scene_document.cpp, scene_decode.cpp, scene_link.cpp,
// scene_write.cpp and scene.cpp.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/error.h"
#include "core/scene/scene.h"

namespace semap::internal {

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

// Locations and value text for messages (scene_document.cpp).

std::string Location(const Context& ctx, int line, const Path* path);

[[noreturn]] void Fail(ErrorCode code, const Context& ctx, int line,
                       const Path& path, const std::string& message);

std::string FormatDouble(double v);
std::string Quote(std::string_view s);
std::string Describe(const Node& n);

// ---------------------------------------------------------------------------
// Reading (scene_document.cpp).

bool IsYamlNull(std::string_view s);

using InstanceSink = std::function<void(Node&&, size_t index)>;
using SectionSink = std::function<void(const Member&)>;

// Parses `text`, as JSON when `ctx.json` and as YAML otherwise, into the
// document tree. `instance_sink` receives each element of the top-level
// `instances` array, `section_sink` each top-level member as soon as it is
// complete; neither is kept in the tree, so the returned root keeps only the
// keys. Throws kParse, kTooLarge or kDuplicateName with the location.
Node ReadDocument(const std::string& text, const Context& ctx,
                  InstanceSink instance_sink, SectionSink section_sink);

bool LooksLikeJson(const std::string& text, const std::string& name);

std::string ReadFileChecked(const std::string& path, const SceneOptions& opt);

// ---------------------------------------------------------------------------
// Decoding (scene_decode.cpp).

// A plain YAML scalar as a number, including .inf and .nan; false when it is
// not one.
bool ParseYamlNumber(std::string_view s, double* out);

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

// Reads and decodes a whole document: each element's shape and values are
// checked, names and cross references are left to LinkScene.
Decoded DecodeScene(const std::string& text, const Context& ctx);

// ---------------------------------------------------------------------------
// Linking (scene_link.cpp).

// Checks every cross reference of a decoded scene, in four passes.
void LinkScene(const Context& ctx, Decoded& d);

}  // namespace semap::internal
