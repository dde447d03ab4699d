// SPDX-License-Identifier: Apache-2.0
// Decoding the document tree into a SceneDescription: typed reading of nodes
// whose errors name file, line and element (Reader), and one function per
// element kind (SceneDecoder), fed each top-level section and each instance
// while the document is still being read. Decoding checks each element's
// shape and values and records the source lines the link pass reports.
#include "core/scene/scene_internal.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/query/spec_params.h"

namespace semap::internal {

namespace {

namespace fs = std::filesystem;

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

}  // namespace

// ---------------------------------------------------------------------------
// Typed reading of nodes.

bool ParseYamlNumber(std::string_view s, double* out) {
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

namespace {

class Reader {
 public:
  explicit Reader(const Context& ctx) : ctx_(ctx) {}

  const Context& ctx() const { return ctx_; }

  [[noreturn]] void Fail(ErrorCode code, const Node& n, const Path& p,
                         const std::string& msg) const {
    internal::Fail(code, ctx_, n.line, p, msg);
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
        internal::Fail(ErrorCode::kBadValue, ctx_,
                       m.line > 0 ? m.line : n.line, kp,
                       "unknown key " + Quote(m.key) + " (expected " +
                           list + ")");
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

 private:
  const Context& ctx_;
};

// ---------------------------------------------------------------------------
// Decoding: one function per element kind.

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
    } else if (m.key == "geodetic_origin") {
      DecodeGeodeticOrigin(v, p);
    } else {
      internal::Fail(ErrorCode::kBadValue, r_.ctx(),
                     m.line > 0 ? m.line : v.line, p,
                     "unknown key " + Quote(m.key) +
                         " (expected semap, taxonomy, models, instances, "
                         "relations, rules, geodetic_origin)");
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

  // `geodetic_origin: {lat, lon, alt}`: WGS84 degrees, metres (alt
  // defaults to 0).
  void DecodeGeodeticOrigin(const Node& n, const Path& p) {
    r_.ExpectMap(n, p);
    r_.CheckKeys(n, p, {"lat", "lon", "alt"});
    GeodeticOrigin o;
    o.lat = r_.Number(r_.Require(n, p, "lat"), p.Key("lat"));
    o.lon = r_.Number(r_.Require(n, p, "lon"), p.Key("lon"));
    if (const Node* v = Reader::Get(n, "alt")) o.alt = r_.Number(*v, p.Key("alt"));
    Expected<void> ok = CheckGeodetic(o.lat, o.lon, o.alt, "");
    if (!ok) r_.Fail(ok.errors().front().code, n, p, ok.errors().front().message);
    out_.scene.geodetic_origin = o;
  }

  void DecodeTaxonomy(const Node& n, const Path& p) {
    r_.ExpectMap(n, p);
    for (const Member& m : n.members) {
      const Path cp = p.Key(m.key);
      if (m.key.empty()) {
        internal::Fail(ErrorCode::kBadValue, r_.ctx(), m.line, cp,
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
      for (std::string_view part : SplitDottedKey(key)) {
        if (!v->is_map()) return nullptr;
        v = Reader::Get(*v, part);
        if (v == nullptr) return nullptr;
      }
      return v;
    }
    // Calls f with the Path of a key of at most two parts.
    template <class F>
    void WithPath(std::string_view key, F&& f) const {
      const std::vector<std::string_view> parts = SplitDottedKey(key);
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

  void DecodeRules(const Node& n, const Path& p) {
    r_.ExpectSeq(n, p);
    for (size_t i = 0; i < n.items.size(); ++i) {
      const Node& rule = n.items[i];
      const Path rp = p.Index(i);
      if (rule.kind != Node::Kind::kString && rule.kind != Node::Kind::kScalar) {
        r_.Fail(ErrorCode::kBadValue, rule, rp,
                "a rule must be a string such as \"Office(r) :- Room(r), "
                "object_in_room(d, r), DeskTable(d).\", got " +
                    Describe(rule));
      }
      if (rule.text.find_first_not_of(" \t\r\n") == std::string::npos) {
        r_.Fail(ErrorCode::kBadValue, rule, rp, "a rule must not be empty");
      }
      out_.scene.rules.push_back(rule.text);
      out_.scene.rule_lines.push_back(rule.line);
    }
  }

  Reader r_;
  Decoded& out_;
  std::unordered_map<std::string, TriangleMesh> mesh_cache_;
};

}  // namespace

Decoded DecodeScene(const std::string& text, const Context& ctx) {
  Decoded decoded;
  SceneDecoder decoder(ctx, decoded);
  Node root = ReadDocument(
      text, ctx,
      [&](Node&& n, size_t index) { decoder.DecodeInstance(n, index); },
      [&](const Member& m) { decoder.DecodeSection(m); });
  decoder.Finish(root);
  return decoded;
}

}  // namespace semap::internal
