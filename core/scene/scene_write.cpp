// SPDX-License-Identifier: Apache-2.0
// Writing a SceneDescription back as YAML or JSON: SceneWriter turns it into
// the document tree, one instance at a time, and YamlOut (yaml-cpp's
// emitter) or JsonOut prints it. Strings a reader would take for null, a
// bool or a number are quoted, and relative paths are written as absolute
// ones when the file goes to another folder, so that load -> write -> load
// gives the same description.
#include "core/scene/scene.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/scene/scene_internal.h"

namespace semap {

namespace {

namespace fs = std::filesystem;

using internal::FormatDouble;
using internal::IsYamlNull;
using internal::Member;
using internal::Node;
using internal::ParseYamlNumber;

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


Node Selector(const SelectorDesc& sel) {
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

// A relation spec as the scene file's `relations` entry.
Node RelationNode(const RelationSpecDesc& r) {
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

  // Calls out.Section(key, node) for the parts before and after instances and
  // out.Instance(node) for each instance.
  template <class Out>
  void Write(Out& out) const {
    out.Begin();
    out.Section("semap", Int(s_.version));
    if (s_.geodetic_origin) {
      Node o = Map(true);
      Put(o, "lat", Num(s_.geodetic_origin->lat));
      Put(o, "lon", Num(s_.geodetic_origin->lon));
      Put(o, "alt", Num(s_.geodetic_origin->alt));
      out.Section("geodetic_origin", std::move(o));
    }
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
      rules.items.push_back(Str(text));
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
  return ParseYamlNumber(s, &d);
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
  // One node on one line (its containers in flow style).
  std::string Line(const Node& n) {
    Emit(n, 0);
    return Take();
  }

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

}  // namespace

std::string SceneToYaml(const SceneDescription& scene) {
  YamlOut out;
  SceneWriter(scene, false).Write(out);
  return out.Take();
}

std::string RelationToJson(const RelationSpecDesc& relation) {
  Node n = RelationNode(relation);
  n.flow = true;
  return JsonOut().Line(n);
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
