// SPDX-License-Identifier: Apache-2.0
// Batch builders and the JSON-Lines update stream reader (nlohmann_json).
#include "incremental/update_batch.h"

#include <cmath>
#include <sstream>
#include <type_traits>
#include <utility>
#include <variant>

#include <nlohmann/json.hpp>

#include "core/query/spec_params.h"
#include "core/scene/scene.h"

namespace semap::incremental {
namespace {

using nlohmann::json;

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

std::string Describe(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// Collects errors for one line; every accessor reports and returns a
// default so that decoding goes on and finds every problem of the line.
class LineDecoder {
 public:
  explicit LineDecoder(std::string prefix) : prefix_(std::move(prefix)) {}

  std::vector<ErrorInfo>& errors() { return errors_; }

  void Fail(ErrorCode code, const std::string& path, std::string message) {
    errors_.push_back({code, path.empty() ? prefix_ : prefix_ + ", " + path,
                       std::move(message)});
  }

  bool ExpectObject(const json& v, const std::string& path) {
    if (v.is_object()) return true;
    Fail(ErrorCode::kBadValue, path,
         "expected an object, got " + Describe(v));
    return false;
  }

  void CheckKeys(const json& v, const std::string& path,
                 std::initializer_list<const char*> allowed) {
    CheckKeys(v, path, std::vector<std::string_view>(allowed.begin(), allowed.end()));
  }

  void CheckKeys(const json& v, const std::string& path,
                 const std::vector<std::string_view>& allowed) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      bool ok = false;
      for (std::string_view a : allowed) ok = ok || it.key() == a;
      if (!ok) {
        std::string list;
        for (std::string_view a : allowed) {
          list += (list.empty() ? "" : ", ") + std::string(a);
        }
        Fail(ErrorCode::kBadValue, Join(path, it.key()),
             "unknown key " + Quote(it.key()) + " (expected " + list + ")");
      }
    }
  }

  const json* Get(const json& v, const char* key) {
    auto it = v.find(key);
    return it == v.end() ? nullptr : &*it;
  }

  const json* Require(const json& v, const std::string& path,
                      const char* key) {
    const json* r = Get(v, key);
    if (r == nullptr) {
      Fail(ErrorCode::kMissingField, path,
           "missing required key " + Quote(key));
    }
    return r;
  }

  std::string String(const json& v, const std::string& path) {
    if (v.is_string() && !v.get_ref<const std::string&>().empty()) {
      return v.get<std::string>();
    }
    Fail(ErrorCode::kBadValue, path,
         "expected a non-empty string, got " + Describe(v));
    return {};
  }

  double Number(const json& v, const std::string& path) {
    if (v.is_number()) return v.get<double>();
    Fail(ErrorCode::kBadValue, path, "expected a number, got " + Describe(v));
    return 0.0;
  }

  double NonNegative(const json& v, const std::string& path) {
    const double d = Number(v, path);
    if (v.is_number() && !(std::isfinite(d) && d >= 0)) {
      Fail(std::isfinite(d) ? ErrorCode::kBadValue : ErrorCode::kNotANumber,
           path, "expected a finite number >= 0, got " + Describe(v));
    }
    return d;
  }

  double Positive(const json& v, const std::string& path) {
    const double d = Number(v, path);
    if (v.is_number() && !(std::isfinite(d) && d > 0)) {
      Fail(std::isfinite(d) ? ErrorCode::kBadValue : ErrorCode::kNotANumber,
           path, "expected a finite number > 0, got " + Describe(v));
    }
    return d;
  }

  bool Bool(const json& v, const std::string& path) {
    if (v.is_boolean()) return v.get<bool>();
    Fail(ErrorCode::kBadValue, path, "expected true or false, got " +
                                         Describe(v));
    return false;
  }

  template <size_t N>
  std::array<double, N> Numbers(const json& v, const std::string& path) {
    std::array<double, N> out{};
    if (!v.is_array() || v.size() != N) {
      Fail(ErrorCode::kBadValue, path,
           "expected an array of " + std::to_string(N) + " numbers, got " +
               Describe(v));
      return out;
    }
    for (size_t i = 0; i < N; ++i) {
      out[i] = Number(v[i], path + "[" + std::to_string(i) + "]");
    }
    return out;
  }

  int Enum(const json& v, const std::string& path,
           std::initializer_list<const char*> names) {
    if (v.is_string()) {
      int i = 0;
      for (const char* n : names) {
        if (v.get_ref<const std::string&>() == n) return i;
        ++i;
      }
    }
    std::string list;
    for (const char* n : names) list += (list.empty() ? "" : ", ") +
                                        std::string(n);
    Fail(ErrorCode::kBadValue, path,
         "expected one of " + list + ", got " + Describe(v));
    return 0;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  PoseValue Pose(const json& v, const std::string& path,
                 std::initializer_list<const char*> extra_keys = {}) {
    PoseValue pose;
    if (!ExpectObject(v, path)) return pose;
    std::vector<const char*> keys = {"xyz", "quat", "rpy"};
    keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
    for (auto it = v.begin(); it != v.end(); ++it) {
      bool ok = false;
      for (const char* k : keys) ok = ok || it.key() == k;
      if (!ok) {
        std::string list;
        for (const char* k : keys) list += (list.empty() ? "" : ", ") +
                                           std::string(k);
        Fail(ErrorCode::kBadValue, Join(path, it.key()),
             "unknown key " + Quote(it.key()) + " (expected " + list + ")");
      }
    }
    if (const json* xyz = Get(v, "xyz")) {
      pose.xyz = Numbers<3>(*xyz, Join(path, "xyz"));
    }
    const json* quat = Get(v, "quat");
    const json* rpy = Get(v, "rpy");
    if (quat != nullptr && rpy != nullptr) {
      Fail(ErrorCode::kBadValue, path, "give `quat` or `rpy`, not both");
    }
    if (quat != nullptr) pose.quat = Numbers<4>(*quat, Join(path, "quat"));
    if (rpy != nullptr) pose.rpy = Numbers<3>(*rpy, Join(path, "rpy"));
    return pose;
  }

  JointValues Joints(const json& v, const std::string& path) {
    JointValues q;
    if (!ExpectObject(v, path)) return q;
    for (auto it = v.begin(); it != v.end(); ++it) {
      q[it.key()] = Number(it.value(), Join(path, it.key()));
    }
    return q;
  }

  SelectorDesc Selector(const json& v, const std::string& path) {
    SelectorDesc s;
    if (!ExpectObject(v, path)) return s;
    CheckKeys(v, path, {"class", "names", "geometry"});
    const json* cls = Get(v, "class");
    const json* names = Get(v, "names");
    if ((cls != nullptr) == (names != nullptr)) {
      Fail(cls == nullptr ? ErrorCode::kMissingField : ErrorCode::kBadValue,
           path, "give exactly one of `class` or `names`");
    }
    if (cls != nullptr) s.class_name = String(*cls, Join(path, "class"));
    if (names != nullptr) {
      const std::string np = Join(path, "names");
      if (!names->is_array() || names->empty()) {
        Fail(ErrorCode::kBadValue, np,
             "expected a non-empty array of instance names, got " +
                 Describe(*names));
      } else {
        for (size_t i = 0; i < names->size(); ++i) {
          std::string n =
              String((*names)[i], np + "[" + std::to_string(i) + "]");
          for (const std::string& seen : s.names) {
            if (seen == n && !n.empty()) {
              Fail(ErrorCode::kDuplicateName,
                   np + "[" + std::to_string(i) + "]",
                   "instance " + Quote(n) + " is listed twice");
            }
          }
          s.names.push_back(std::move(n));
        }
      }
    }
    if (const json* g = Get(v, "geometry")) {
      const std::string kind = String(*g, Join(path, "geometry"));
      s.geometry = ParseGeometryKind(kind);
      if (!s.geometry && !kind.empty()) {
        Fail(ErrorCode::kBadValue, Join(path, "geometry"),
             UnknownKindMessage(kind));
      }
    }
    return s;
  }

  // One spec mapping of a batch line as DecodeSpecParams reads it.
  class JsonParams final : public ParamSource {
   public:
    JsonParams(LineDecoder& r, const json& e, std::string path)
        : r_(r), e_(e), path_(std::move(path)) {}
    bool Has(std::string_view key) const override { return At(key) != nullptr; }
    bool IsMap(std::string_view key) const override {
      const json* v = At(key);
      return v != nullptr && v->is_object();
    }
    void CheckKeys(std::string_view key,
                   std::initializer_list<std::string_view> allowed) override {
      r_.CheckKeys(*At(key), Path(key), std::vector<std::string_view>(allowed));
    }
    double Number(std::string_view key) override {
      const json& v = *At(key);
      const double d = r_.Number(v, Path(key));
      if (v.is_number() && !std::isfinite(d)) {
        r_.Fail(ErrorCode::kNotANumber, Path(key),
                "expected a finite number, got " + Describe(v));
      }
      return d;
    }
    bool Bool(std::string_view key) override {
      return r_.Bool(*At(key), Path(key));
    }
    std::string Text(std::string_view key) override {
      return r_.String(*At(key), Path(key));
    }
    void Fail(ErrorCode code, std::string_view key,
              const std::string& message) override {
      r_.Fail(code, key.empty() ? path_ : Path(key), message);
    }

   private:
    // The value at a dotted key, or nullptr.
    const json* At(std::string_view key) const {
      const json* v = &e_;
      for (std::string_view part : SplitDottedKey(key)) {
        if (!v->is_object()) return nullptr;
        auto it = v->find(std::string(part));
        if (it == v->end()) return nullptr;
        v = &*it;
      }
      return v;
    }
    std::string Path(std::string_view key) const {
      std::string out = path_;
      for (std::string_view part : SplitDottedKey(key)) {
        out = Join(out, std::string(part));
      }
      return out;
    }
    LineDecoder& r_;
    const json& e_;
    std::string path_;
  };

  RelationSpecDesc Relation(const json& e, const std::string& rp) {
    RelationSpecDesc spec;
    if (!ExpectObject(e, rp)) return spec;
    CheckKeys(e, rp, SpecKeys());
    if (const json* n = Require(e, rp, "name")) {
      spec.name = String(*n, Join(rp, "name"));
    }
    bool known_test = false;
    if (const json* t = Require(e, rp, "test")) {
      spec.test = String(*t, Join(rp, "test"));
      known_test = FindTest(spec.test) != nullptr;
      if (!spec.test.empty() && !known_test) {
        Fail(ErrorCode::kBadValue, Join(rp, "test"),
             UnknownTestMessage(spec.test));
      }
    }
    if (const json* s = Require(e, rp, "subject")) {
      spec.subject = Selector(*s, Join(rp, "subject"));
    }
    if (const json* o = Require(e, rp, "object")) {
      spec.object = Selector(*o, Join(rp, "object"));
    }
    if (known_test) {
      JsonParams params(*this, e, rp);
      DecodeSpecParams(params, &spec);
    }
    return spec;
  }

  // Decodes the update of one line; nothing on error.
  std::optional<UpdateOp> Op(const std::string& key, const json& v) {
    if (key == "pose") {
      PoseUpdate u;
      if (!ExpectObject(v, "pose")) return std::nullopt;
      if (const json* f = Require(v, "pose", "frame")) {
        u.frame = String(*f, "pose.frame");
      }
      u.pose = Pose(v, "pose", {"frame"});
      return u;
    }
    if (key == "gnss") {
      GnssUpdate u;
      if (!ExpectObject(v, "gnss")) return std::nullopt;
      CheckKeys(v, "gnss", {"frame", "lat", "lon", "alt", "heading"});
      if (const json* f = Require(v, "gnss", "frame")) {
        u.frame = String(*f, "gnss.frame");
      }
      if (const json* x = Require(v, "gnss", "lat")) u.fix.lat = Number(*x, "gnss.lat");
      if (const json* x = Require(v, "gnss", "lon")) u.fix.lon = Number(*x, "gnss.lon");
      if (const json* x = Get(v, "alt")) u.fix.alt = Number(*x, "gnss.alt");
      u.fix.heading.reset();
      if (const json* x = Get(v, "heading")) {
        u.fix.heading = Number(*x, "gnss.heading");
      }
      return u;
    }
    if (key == "joints") {
      JointsUpdate u;
      if (!ExpectObject(v, "joints")) return std::nullopt;
      CheckKeys(v, "joints", {"instance", "positions"});
      if (const json* i = Require(v, "joints", "instance")) {
        u.instance = String(*i, "joints.instance");
      }
      if (const json* p = Require(v, "joints", "positions")) {
        u.positions = Joints(*p, "joints.positions");
      }
      return u;
    }
    if (key == "add") {
      AddUpdate u;
      if (!ExpectObject(v, "add")) return std::nullopt;
      CheckKeys(v, "add", {"name", "model", "parent", "pose", "joints"});
      if (const json* n = Require(v, "add", "name")) {
        u.name = String(*n, "add.name");
      }
      if (const json* m = Require(v, "add", "model")) {
        u.model = String(*m, "add.model");
      }
      if (const json* p = Get(v, "parent")) u.parent = String(*p, "add.parent");
      if (const json* p = Get(v, "pose")) u.pose = Pose(*p, "add.pose");
      if (const json* j = Get(v, "joints")) u.joints = Joints(*j, "add.joints");
      return u;
    }
    if (key == "remove") {
      return RemoveUpdate{String(v, "remove")};
    }
    if (key == "reparent") {
      ReparentUpdate u;
      if (!ExpectObject(v, "reparent")) return std::nullopt;
      CheckKeys(v, "reparent", {"frame", "parent", "keep"});
      if (const json* f = Require(v, "reparent", "frame")) {
        u.frame = String(*f, "reparent.frame");
      }
      if (const json* p = Require(v, "reparent", "parent")) {
        u.parent = String(*p, "reparent.parent");
      }
      if (const json* k = Get(v, "keep")) {
        u.keep = Enum(*k, "reparent.keep", {"world", "relative"}) == 0
                     ? KeepPose::kWorld
                     : KeepPose::kRelative;
      }
      return u;
    }
    if (key == "add_relation") {
      return AddRelationUpdate{Relation(v, "add_relation")};
    }
    if (key == "remove_relation") {
      return RemoveRelationUpdate{String(v, "remove_relation")};
    }
    return std::nullopt;
  }

 private:
  std::string prefix_;
  std::vector<ErrorInfo> errors_;
};

constexpr const char* kUpdateKeys[] = {"pose",   "joints",       "add",
                                       "remove", "reparent",     "add_relation",
                                       "remove_relation", "gnss"};

struct ParsedLine {
  std::optional<Update> update;
  bool commit = false;
  bool has_commit_key = false;
};

Expected<ParsedLine> ParseLine(std::string_view text, int line_number) {
  const std::string prefix = "update line " + std::to_string(line_number);
  json v;
  try {
    v = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    return ErrorInfo{ErrorCode::kParse, prefix,
                     std::string("not valid JSON: ") + e.what()};
  }
  if (!v.is_object()) {
    return ErrorInfo{ErrorCode::kParse, prefix,
                     "expected one JSON object, got " + Describe(v)};
  }
  LineDecoder d(prefix);
  ParsedLine out;
  std::string update_key;
  for (auto it = v.begin(); it != v.end(); ++it) {
    const std::string& k = it.key();
    bool is_update = false;
    for (const char* u : kUpdateKeys) is_update = is_update || k == u;
    if (is_update) {
      if (!update_key.empty()) {
        d.Fail(ErrorCode::kBadValue, k,
               "a line holds one update; it already has " + Quote(update_key));
      } else {
        update_key = k;
      }
    } else if (k != "t" && k != "commit") {
      d.Fail(ErrorCode::kBadValue, k,
             "unknown key " + Quote(k) +
                 " (expected pose, joints, add, remove, reparent, "
                 "add_relation, remove_relation, gnss, t, commit)");
    }
  }
  std::optional<double> t;
  if (const json* tv = d.Get(v, "t")) {
    const double s = d.Number(*tv, "t");
    if (tv->is_number() && !std::isfinite(s)) {
      d.Fail(ErrorCode::kNotANumber, "t",
             "expected a finite number of seconds, got " + Describe(*tv));
    }
    t = s;
  }
  if (const json* c = d.Get(v, "commit")) {
    out.has_commit_key = true;
    out.commit = d.Bool(*c, "commit");
  }
  if (update_key.empty() && !out.has_commit_key) {
    d.Fail(ErrorCode::kMissingField, "",
           "the line holds no update (expected one of pose, joints, add, "
           "remove, reparent, add_relation, remove_relation)");
  }
  if (!update_key.empty()) {
    std::optional<UpdateOp> op = d.Op(update_key, v[update_key]);
    if (op) out.update = Update{std::move(*op), line_number, t};
  }
  if (!d.errors().empty()) return std::move(d.errors());
  return out;
}

}  // namespace

namespace {

json PoseJson(const PoseValue& pose) {
  json out = json::object();
  out["xyz"] = pose.xyz;
  if (pose.quat) out["quat"] = *pose.quat;
  if (pose.rpy) out["rpy"] = *pose.rpy;
  return out;
}

json PositionsJson(const JointValues& q) {
  json out = json::object();
  for (const auto& [name, value] : q) out[name] = value;
  return out;
}

// The line of one update, without `t` and `commit`.
json UpdateJson(const UpdateOp& op) {
  json line = json::object();
  std::visit(
      [&line](const auto& u) {
        using T = std::decay_t<decltype(u)>;
        if constexpr (std::is_same_v<T, PoseUpdate>) {
          json v = PoseJson(u.pose);
          v["frame"] = u.frame;
          line["pose"] = std::move(v);
        } else if constexpr (std::is_same_v<T, JointsUpdate>) {
          line["joints"] = {{"instance", u.instance},
                            {"positions", PositionsJson(u.positions)}};
        } else if constexpr (std::is_same_v<T, AddUpdate>) {
          json v = {{"name", u.name}, {"model", u.model}, {"parent", u.parent},
                    {"pose", PoseJson(u.pose)}};
          if (!u.joints.empty()) v["joints"] = PositionsJson(u.joints);
          line["add"] = std::move(v);
        } else if constexpr (std::is_same_v<T, RemoveUpdate>) {
          line["remove"] = u.name;
        } else if constexpr (std::is_same_v<T, ReparentUpdate>) {
          line["reparent"] = {
              {"frame", u.frame}, {"parent", u.parent},
              {"keep", u.keep == KeepPose::kWorld ? "world" : "relative"}};
        } else if constexpr (std::is_same_v<T, AddRelationUpdate>) {
          line["add_relation"] = json::parse(RelationToJson(u.spec));
        } else if constexpr (std::is_same_v<T, RemoveRelationUpdate>) {
          line["remove_relation"] = u.name;
        } else if constexpr (std::is_same_v<T, GnssUpdate>) {
          line["gnss"] = {{"frame", u.frame},
                          {"lat", u.fix.lat},
                          {"lon", u.fix.lon},
                          {"alt", u.fix.alt}};
          if (u.fix.heading) line["gnss"]["heading"] = *u.fix.heading;
        }
      },
      op);
  return line;
}

}  // namespace

std::string WriteUpdateLines(const UpdateBatch& batch) {
  if (batch.empty()) return "{\"commit\": true}\n";
  std::string out;
  for (size_t i = 0; i < batch.size(); ++i) {
    const Update& u = batch.updates[i];
    json line = UpdateJson(u.op);
    if (u.t) line["t"] = *u.t;
    if (i + 1 == batch.size()) line["commit"] = true;
    out += line.dump();
    out += '\n';
  }
  return out;
}

PoseValue PoseValue::FromTransform(const Transform& X) {
  PoseValue p;
  const Vec3 t = X.translation();
  p.xyz = {t.x(), t.y(), t.z()};
  const Eigen::Quaterniond q(X.linear());
  p.quat = std::array<double, 4>{q.x(), q.y(), q.z(), q.w()};
  return p;
}

UpdateBatch& UpdateBatch::Pose(const std::string& frame,
                               const Transform& X_PF) {
  return Pose(frame, PoseValue::FromTransform(X_PF));
}

UpdateBatch& UpdateBatch::Pose(const std::string& frame,
                               const PoseValue& pose) {
  updates.push_back({PoseUpdate{frame, pose}, 0, std::nullopt});
  return *this;
}

UpdateBatch& UpdateBatch::Gnss(const std::string& frame, const GnssFix& fix) {
  updates.push_back({GnssUpdate{frame, fix}, 0, std::nullopt});
  return *this;
}

UpdateBatch& UpdateBatch::Joints(const std::string& instance,
                                 const JointValues& q) {
  updates.push_back({JointsUpdate{instance, q}, 0, std::nullopt});
  return *this;
}

UpdateBatch& UpdateBatch::Add(const std::string& name,
                              const std::string& model,
                              const std::string& parent,
                              const Transform& X_PI,
                              const JointValues& joints) {
  updates.push_back(
      {AddUpdate{name, model, parent, PoseValue::FromTransform(X_PI), joints},
       0, std::nullopt});
  return *this;
}

UpdateBatch& UpdateBatch::Remove(const std::string& name) {
  updates.push_back({RemoveUpdate{name}, 0, std::nullopt});
  return *this;
}

UpdateBatch& UpdateBatch::Reparent(const std::string& frame,
                                   const std::string& parent, KeepPose keep) {
  updates.push_back({ReparentUpdate{frame, parent, keep}, 0, std::nullopt});
  return *this;
}

UpdateBatch& UpdateBatch::AddRelation(const RelationSpecDesc& spec) {
  updates.push_back({AddRelationUpdate{spec}, 0, std::nullopt});
  return *this;
}

UpdateBatch& UpdateBatch::RemoveRelation(const std::string& name) {
  updates.push_back({RemoveRelationUpdate{name}, 0, std::nullopt});
  return *this;
}

Expected<std::optional<UpdateBatch>> UpdateStreamReader::ReadLine(
    std::string_view line) {
  ++line_;
  bool blank = true;
  for (char c : line) {
    if (c != ' ' && c != '\t' && c != '\r' && c != '\n') blank = false;
  }
  if (blank) return std::optional<UpdateBatch>();
  Expected<ParsedLine> parsed = ParseLine(line, line_);
  if (!parsed) {
    open_ = false;
    pending_ = UpdateBatch();
    return parsed.errors();
  }
  ParsedLine& p = parsed.value();
  if (grouping_ == BatchGrouping::kEveryLine) {
    if (p.has_commit_key) {
      return ErrorInfo{ErrorCode::kBadValue,
                       "update line " + std::to_string(line_) + ", commit",
                       "`commit` is not used in a stream where every line "
                       "is its own batch"};
    }
    UpdateBatch b;
    b.updates.push_back(std::move(*p.update));
    return std::optional<UpdateBatch>(std::move(b));
  }
  if (!open_) {
    open_ = true;
    open_line_ = line_;
  }
  if (p.update) pending_.updates.push_back(std::move(*p.update));
  if (!p.commit) return std::optional<UpdateBatch>();
  open_ = false;
  UpdateBatch b = std::move(pending_);
  pending_ = UpdateBatch();
  return std::optional<UpdateBatch>(std::move(b));
}

Expected<void> UpdateStreamReader::Finish() {
  if (grouping_ == BatchGrouping::kCommit && open_) {
    return ErrorInfo{ErrorCode::kParse,
                     "update line " + std::to_string(open_line_),
                     "the batch opened here is not closed by a line with "
                     "\"commit\": true before the end of the stream"};
  }
  return {};
}

Expected<std::vector<UpdateBatch>> ParseUpdateStream(const std::string& text) {
  // Grouping: kCommit when some line has a `commit` key.
  BatchGrouping grouping = BatchGrouping::kEveryLine;
  {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
      if (line.find("\"commit\"") == std::string::npos) continue;
      json v = json::parse(line, nullptr, /*allow_exceptions=*/false);
      if (v.is_object() && v.contains("commit")) {
        grouping = BatchGrouping::kCommit;
        break;
      }
    }
  }
  UpdateStreamReader reader(grouping);
  std::vector<UpdateBatch> batches;
  std::vector<ErrorInfo> errors;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    auto r = reader.ReadLine(line);
    if (!r) {
      errors.insert(errors.end(), r.errors().begin(), r.errors().end());
    } else if (r.value()) {
      batches.push_back(std::move(*r.value()));
    }
  }
  if (auto f = reader.Finish(); !f) {
    errors.insert(errors.end(), f.errors().begin(), f.errors().end());
  }
  if (!errors.empty()) return errors;
  return batches;
}

Expected<RelationSpecDesc> ParseRelationJson(const std::string& json_text,
                                             const std::string& location) {
  json v;
  try {
    v = json::parse(json_text);
  } catch (const json::exception& e) {
    return ErrorInfo{ErrorCode::kParse, location,
                     std::string("not valid JSON: ") + e.what()};
  }
  LineDecoder d(location);
  RelationSpecDesc spec = d.Relation(v, "");
  if (!d.errors().empty()) return std::move(d.errors());
  return spec;
}

}  // namespace semap::incremental
