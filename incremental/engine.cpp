// SPDX-License-Identifier: Apache-2.0
// The incremental engine: batch validation against a shadow overlay, the
// dependency walk (frame subtrees -> instances -> parties whose geometry
// version moved), the per-spec broad phase (two DynamicBvh per spec, boxes
// chosen so that a test can hold only when they overlap), the narrow phase
// through EvaluateFact, the fact-store diff, bind and the sorted change set.
#include "incremental/engine.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <utility>

#include "core/spatial/test_catalogue.h"
#include "incremental/dynamic_bvh.h"
#include "incremental/fact_store.h"
#include "incremental/worker_pool.h"

namespace semap::incremental {
namespace {

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

std::string Num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// Broad-phase boxes are grown by this (relative to the coordinates) so that
// rounding in the geometry kinds (hull vertices vs body vertices, region
// corners) never drops a pair the exact test accepts.
constexpr double kBoxPad = 1e-7;

Aabb3 Pad(Aabb3 b) {
  const double s =
      kBoxPad * (1.0 + std::max(b.min.cwiseAbs().maxCoeff(),
                                b.max.cwiseAbs().maxCoeff()));
  b.min.array() -= s;
  b.max.array() += s;
  return b;
}

enum class Cull {
  kNone,         // every pair may hold
  kOverlap,      // topological tests: the operand boxes overlap
  kRange,        // subject box grown by the widest range
  kDirectional,  // object box covers the direction region
  kOn,           // object box is the slab above the top face
};

// The engine's broad phase from the catalogue's cull condition. The dynamic
// BVH answers overlap queries, so containment conditions are culled by the
// overlap they imply.
Cull CullOf(const RelationSpec& spec) {
  const std::optional<double> bound =
      HasHysteresisBound(spec) ? std::optional<double>(WidestBound(spec))
                               : std::nullopt;
  const CullCondition c = GetCullCondition(spec.test, spec.params, bound);
  if (c.relation == BoxRelation::kNone) return Cull::kNone;
  switch (c.target) {
    case TargetBox::kDirectional: return Cull::kDirectional;
    case TargetBox::kOn: return Cull::kOn;
    case TargetBox::kExtent: break;
  }
  return c.relation == BoxRelation::kOverlap && bound ? Cull::kRange
                                                      : Cull::kOverlap;
}

// A unit box, for checking that a spec's test is defined on its kinds.
const GeometrySet& ProbeGeometry() {
  static const GeometrySet kProbe = [] {
    Shape box;
    box.kind = ShapeKind::kBox;
    box.size = Vec3(1.0, 1.0, 1.0);
    return ComputeGeometrySet(
        std::make_shared<const TriangleMesh>(Tessellate(box)));
  }();
  return kProbe;
}

// kBadValue when the test throws on the spec's kinds (e.g. rcc8 on bodies).
std::optional<ErrorInfo> CheckEvaluable(const RelationSpec& spec,
                                        const std::string& location) {
  const GeometrySet& g = ProbeGeometry();
  const Operand s{&g, spec.subject.geometry, "probe"};
  const Operand o{&g, spec.object.geometry, "probe"};
  try {
    (void)EvaluateFact(spec, s, o, false);
    (void)EvaluateFact(spec, s, o, true);
  } catch (const Error& e) {
    return ErrorInfo{ErrorCode::kBadValue, location,
                     "relation " + Quote(spec.name) + ": test " +
                         ToString(spec.test) + " is not defined on subject " +
                         ToString(spec.subject.geometry) + " and object " +
                         ToString(spec.object.geometry) + " (" +
                         e.info().message + ")"};
  }
  return std::nullopt;
}

// ---- Engine state ----------------------------------------------------------

struct PartyRec {
  Party party;
  std::string name;
  FrameId frame;  // the party's frame (instance or link frame)
  BvhLeafId leaf;
  Aabb3 box;
  bool alive = false;
  bool unbounded = false;
  uint32_t dirty_epoch = 0;
  uint32_t seen = 0;
};

struct Side {
  std::vector<PartyRec> parties;
  std::vector<uint32_t> free;
  // Slots freed in the current batch: reused only from the next batch on,
  // so a slot names one party per batch (the undo journal relies on it).
  std::vector<uint32_t> freed;
  std::vector<uint32_t> unbounded;
  DynamicBvh bvh;
  // Instance slot -> this side's party slots of the instance.
  std::vector<std::vector<uint32_t>> by_instance;
  size_t num_live = 0;

  const std::vector<uint32_t>& of(uint32_t instance_slot) const {
    static const std::vector<uint32_t> kEmpty;
    return instance_slot < by_instance.size() ? by_instance[instance_slot]
                                              : kEmpty;
  }
};

struct SpecState {
  RelationSpecDesc desc;
  RelationSpec spec;
  Cull cull = Cull::kNone;
  bool is2d = false;
  bool fresh = false;  // added in the current batch
  Side subject;
  Side object;
  FactStore facts;
  std::vector<uint32_t> dirty_subjects;
  std::vector<uint32_t> dirty_objects;
  // Values watched (WatchValues): pairs re-tested and holding this batch.
  bool watch_values = false;
  std::vector<std::pair<uint32_t, uint32_t>> retested;
  // While a resumed engine grounds (Init): the facts that held at the
  // resume point, by "subject\0object", with the value last reported.
  std::unordered_map<std::string, std::optional<double>> resume;
};

struct InstRec {
  InstanceId id;
  bool alive = false;
  uint64_t whole_version = 0;
  std::vector<uint64_t> link_versions;  // multi-link instances
  uint32_t touched_epoch = 0;
  bool whole_dirty = false;
  std::vector<uint8_t> link_dirty;
};

// A change before netting and sorting.
struct PendingChange {
  ChangeLine line;
  SpecState* spec = nullptr;
  uint32_t s = 0;
  uint32_t o = 0;
  std::optional<double> old_reported;  // '-' lines
  std::string old_label;               // '-' lines
};

// What validation prepared for the apply step, parallel to the updates.
struct Prepared {
  std::vector<Transform> poses;             // pose and add updates
  std::vector<RelationSpec> specs;          // add_relation updates
};

// How to undo one change the batch made to the world, by names (ids of a
// removed and re-created instance change; names resolve against the world
// as the later changes of the batch, undone first, leave it).
struct WorldUndo {
  enum class Kind {
    kPose,     // frame `name` had X_PF `X`
    kJoints,   // instance `name` had `joints`
    kAdded,    // instance `name` was added
    kRemoved,  // instance `name` (model, parent, X, movable joints, and the
               // foreign frames below its own: `children`) was removed
    kParent,   // frame `name` hung below `parent` at X_PF `X`
    kDerived,  // instance `name` had derived class `parent` iff `member`
  };
  struct Child {
    std::string frame;
    std::string parent;  // one of the removed instance's own frames
    Transform X_PF;
  };
  Kind kind = Kind::kPose;
  std::string name;
  Transform X = Transform::Identity();
  std::string parent;
  ModelId model;
  JointValues joints;
  std::vector<Child> children;
  bool member = false;
  std::vector<std::string> derived;  // kRemoved: its derived classes
};

// A fact of a spec as it was before the batch first changed it; `old`
// empty: the fact did not exist.
struct FactUndo {
  SpecState* spec = nullptr;
  uint32_t s = 0;
  uint32_t o = 0;
  std::optional<FactData> old;
};

// A kernel failure with the pair it happened on (rethrown by TestPair).
class KernelFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string PoseText(const Transform& X) {
  std::ostringstream os;
  os.precision(17);
  const Vec3 p = X.translation();
  const Eigen::Quaterniond q(X.linear());
  os << "xyz [" << p.x() << ", " << p.y() << ", " << p.z() << "] quat ["
     << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]";
  return os.str();
}

// `update line 41`, `update lines 41-43`, `update 2`, `updates 1-3`.
std::string BatchLocation(const UpdateBatch& batch) {
  if (batch.updates.empty()) return "update batch";
  const int first = batch.updates.front().line;
  const int last = batch.updates.back().line;
  if (first > 0 && last > 0) {
    return first == last ? "update line " + std::to_string(first)
                         : "update lines " + std::to_string(first) + "-" +
                               std::to_string(last);
  }
  const size_t n = batch.updates.size();
  return n == 1 ? std::string("update 1") : "updates 1-" + std::to_string(n);
}

// ---- Shadow overlay for validation ---------------------------------------

// The frames a batch adds, removes or reparents, over the unchanged world.
class Overlay {
 public:
  static constexpr int kRootParent = -1;
  static constexpr int kWorldParent = -2;

  struct Node {
    std::string name;
    bool alive = true;
    FrameId world;              // valid for frames of the world
    int parent = kWorldParent;  // shadow index, kRootParent, kWorldParent
    bool is_root = false;
    bool is_instance = false;   // an instance frame
    bool is_link = false;       // a non-root link frame
    std::string owner;          // link frames: the instance's name
    ModelId model;              // instance frames
    std::vector<int> own;       // instance frames: own frames (self first)
  };

  explicit Overlay(const World& world) : world_(world) {}

  // The live node named `name`, if any.
  std::optional<int> Lookup(const std::string& name) {
    auto it = by_name_.find(name);
    if (it != by_name_.end()) {
      if (!nodes_[it->second].alive) return std::nullopt;
      return it->second;
    }
    const auto f = world_.frame_tree().Find(name);
    if (!f) return std::nullopt;
    return NodeOf(*f);
  }

  int NodeOf(FrameId f) {
    auto it = by_world_.find(f.index());
    if (it != by_world_.end()) return it->second;
    Node n;
    const FrameTree& tree = world_.frame_tree();
    n.name = tree.name(f);
    n.world = f;
    n.is_root = tree.is_root(f);
    if (auto owner = world_.instance_of(f)) {
      const Instance& inst = world_.instance(*owner);
      n.is_instance = inst.frame() == f;
      n.is_link = !n.is_instance;
      if (n.is_link) n.owner = inst.name();
      n.model = inst.model();
    }
    const int i = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(n));
    by_world_.emplace(f.index(), i);
    if (!by_name_.count(nodes_[i].name)) by_name_.emplace(nodes_[i].name, i);
    if (nodes_[i].is_instance) {
      const Instance& inst = world_.instance(*world_.instance_of(f));
      nodes_[i].own.push_back(i);
      for (FrameId lf : inst.link_frames()) {
        if (lf == f) continue;
        const int link = NodeOf(lf);  // may grow nodes_
        nodes_[i].own.push_back(link);
      }
    }
    return i;
  }

  int Parent(int i) {
    Node& n = nodes_[i];
    if (n.parent != kWorldParent) return n.parent;
    const FrameId p = world_.frame_tree().parent(n.world);
    if (!p.is_valid()) return kRootParent;
    return NodeOf(p);
  }

  // True when `ancestor` is `i` or above it.
  bool IsSelfOrAncestor(int ancestor, int i) {
    for (int k = i; k >= 0; k = Parent(k)) {
      if (k == ancestor) return true;
    }
    return false;
  }

  int Add(const std::string& name, int parent, ModelId model,
          bool is_instance, const std::string& owner = "") {
    Node n;
    n.name = name;
    n.parent = parent;
    n.is_instance = is_instance;
    n.is_link = !is_instance;
    n.owner = owner;
    n.model = model;
    const int i = static_cast<int>(nodes_.size());
    nodes_.push_back(std::move(n));
    by_name_[name] = i;
    return i;
  }

  void Remove(int instance_node) {
    std::vector<int> own = nodes_[instance_node].own;
    const int parent = Parent(instance_node);
    std::unordered_set<int> own_set(own.begin(), own.end());
    // Foreign children: world children of own world frames, and nodes whose
    // parent is an own frame.
    std::vector<int> candidates;
    for (int f : own) {
      if (nodes_[f].world.is_valid()) {
        for (FrameId c : world_.frame_tree().children(nodes_[f].world)) {
          candidates.push_back(NodeOf(c));
        }
      }
    }
    for (int i = 0; i < static_cast<int>(nodes_.size()); ++i) {
      candidates.push_back(i);
    }
    for (int c : candidates) {
      if (!nodes_[c].alive || own_set.count(c)) continue;
      if (own_set.count(Parent(c))) nodes_[c].parent = parent;
    }
    for (int f : own) {
      nodes_[f].alive = false;
    }
  }

  Node& node(int i) { return nodes_[i]; }

 private:
  const World& world_;
  std::vector<Node> nodes_;
  std::unordered_map<std::string, int> by_name_;
  std::unordered_map<uint32_t, int> by_world_;
};

bool HasLimits(const Joint& j) {
  return j.has_limits &&
         (j.type == JointType::kRevolute || j.type == JointType::kPrismatic);
}

// World::ValidateJoints, without the world.
void ValidateJoints(const Model& model, const JointValues& joints,
                    const std::string& location,
                    std::vector<ErrorInfo>* errors) {
  for (const auto& [name, value] : joints) {
    const std::optional<int> j = model.FindJoint(name);
    const std::string where = location + ", joint " + Quote(name);
    if (!j) {
      std::string known;
      for (const Joint& joint : model.joints) {
        if (joint.is_movable()) {
          known += (known.empty() ? "" : ", ") + Quote(joint.name);
        }
      }
      errors->push_back({ErrorCode::kUnknownJoint, where,
                         "model " + Quote(model.name) + " has no joint " +
                             Quote(name) + " (movable joints: " +
                             (known.empty() ? "none" : known) + ")"});
      continue;
    }
    const Joint& joint = model.joints[*j];
    if (!std::isfinite(value)) {
      errors->push_back({ErrorCode::kNotANumber, where,
                         "position " + Num(value) +
                             " is not a finite number"});
      continue;
    }
    if (!joint.is_movable()) {
      errors->push_back({ErrorCode::kBadValue, where,
                         "the joint is fixed and takes no position (got " +
                             Num(value) + ")"});
      continue;
    }
    if (HasLimits(joint) && (value < joint.lower || value > joint.upper)) {
      errors->push_back({ErrorCode::kBadValue, where,
                         "position " + Num(value) +
                             " is outside the limits [" + Num(joint.lower) +
                             ", " + Num(joint.upper) + "]"});
      continue;
    }
    if (auto ok = FrameTree::CheckTransform(
            joint.origin * Model::JointMotion(joint, value), where);
        !ok) {
      errors->push_back(ok.errors().front());
    }
  }
}

Expected<Transform> MakePose(const PoseValue& p, const std::string& location) {
  if (auto ok = CheckFinite(p.xyz.data(), 3, location + ", xyz"); !ok) {
    return ok.errors();
  }
  const Vec3 xyz(p.xyz[0], p.xyz[1], p.xyz[2]);
  if (!WithinCoordinateLimit(xyz)) {
    return ErrorInfo{ErrorCode::kTooLarge, location + ", xyz",
                     "position " + Num(xyz.x()) + ", " + Num(xyz.y()) + ", " +
                         Num(xyz.z()) + " is beyond the coordinate limit of "
                         "+-1e9 m"};
  }
  if (p.quat) {
    auto q = NormalizeQuaternion(*p.quat, location);
    if (!q) return q.errors();
    return MakeTransform(xyz, q->toRotationMatrix());
  }
  if (p.rpy) {
    if (auto ok = CheckFinite(p.rpy->data(), 3, location + ", rpy"); !ok) {
      return ok.errors();
    }
    return MakeTransformRpy(xyz, *p.rpy);
  }
  return MakeTransform(xyz, Mat3::Identity());
}

}  // namespace

// ---------------------------------------------------------------------------

class Engine::Impl {
 public:
  explicit Impl(World world) : world_(std::move(world)) {}

  void Init(const std::vector<RelationSpecDesc>& descs, const RoundHook& hook,
            const ResumePoint& resume = ResumePoint()) {
    std::unordered_set<std::string> names;
    for (const RelationSpecDesc& d : descs) {
      const std::string where = "relation " + Quote(d.name);
      if (!names.insert(d.name).second) {
        throw Error(ErrorCode::kDuplicateName, where,
                    "a relation named " + Quote(d.name) + " already exists");
      }
      RelationSpec spec = CompileSpec(d, world_);
      if (auto e = CheckEvaluable(spec, where)) throw Error(*e);
    }
    BeginBatch();
    for (InstanceId id : world_.instances()) CreateInstRec(id);
    for (const RelationSpecDesc& d : descs) {
      AddSpec(d, CompileSpec(d, world_));
    }
    SeedResume(resume);
    resuming_ = !resume.facts.empty() || resume.seq > 0;
    Reground();
    if (hook) RunRounds(hook);
    for (auto& st : specs_) st->resume.clear();
    resuming_ = false;
    seq_ = resume.seq;
    // The initial grounding emits nothing; InitialGrounding() lists it.
    pending_.clear();
    round_values_.clear();
    counters_.instances_touched = static_cast<int>(world_.num_instances());
  }

  // The resume point's facts, per spec: the pairs the grounding tests as
  // held (hysteresis) and the values they were last reported with.
  void SeedResume(const ResumePoint& resume) {
    for (const ChangeLine& f : resume.facts) {
      SpecState* st = nullptr;
      for (auto& s : specs_) {
        if (s->spec.name == f.rel) st = s.get();
      }
      if (st == nullptr) {
        throw Error(ErrorCode::kUnknownRelation, "resume point",
                    "a fact of relation " + Quote(f.rel) +
                        ", which is not among the specs");
      }
      st->resume.emplace(ResumeKey(f.subject, f.object), f.value);
    }
  }

  static std::string ResumeKey(const std::string& s, const std::string& o) {
    std::string key = s;
    key += '\0';
    key += o;
    return key;
  }

  // The resume point's entry for (s, o), or nullptr.
  const std::optional<double>* FindResume(const SpecState& st, uint32_t s,
                                          uint32_t o) const {
    if (st.resume.empty()) return nullptr;
    auto it = st.resume.find(
        ResumeKey(st.subject.parties[s].name, st.object.parties[o].name));
    return it == st.resume.end() ? nullptr : &it->second;
  }

  // Every fact as a `+` line of batch `seq`, sorted (ChangeLineLess: all
  // are `+`, so by spec name, subject name, object name), with its current
  // value or (`reported`) the value last reported. Sorted as light keys
  // spec by spec, then built once in order: at 100 k objects there are
  // over a million lines.
  std::vector<ChangeLine> FactLines(uint64_t seq, bool reported) const {
    std::vector<const SpecState*> specs;
    for (const auto& st : specs_) specs.push_back(st.get());
    std::sort(specs.begin(), specs.end(), [](const SpecState* a, const SpecState* b) {
      return a->spec.name < b->spec.name;
    });
    size_t total = 0;
    for (const SpecState* st : specs) total += st->facts.size();
    std::vector<ChangeLine> out;
    out.reserve(total);
    struct Key {
      const std::string* subject;
      const std::string* object;
      const FactData* data;
    };
    std::vector<Key> keys;
    for (const SpecState* st : specs) {
      keys.clear();
      st->facts.ForEach([&](uint32_t s, uint32_t o, const FactData& d) {
        keys.push_back(Key{&st->subject.parties[s].name,
                           &st->object.parties[o].name, &d});
      });
      std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
        const int c = a.subject->compare(*b.subject);
        return c != 0 ? c < 0 : *a.object < *b.object;
      });
      for (const Key& k : keys) {
        ChangeLine& l = out.emplace_back();
        l.seq = seq;
        l.op = '+';
        l.rel = st->spec.name;
        l.subject = *k.subject;
        l.object = *k.object;
        l.value = reported ? k.data->reported : k.data->value;
        l.label = k.data->label;
      }
    }
    return out;
  }

  ResumePoint Checkpoint() const {
    return ResumePoint{seq_, FactLines(seq_, true)};
  }

  std::vector<RelationSpecDesc> spec_descs() const {
    std::vector<RelationSpecDesc> out;
    for (const auto& st : specs_) out.push_back(st->desc);
    return out;
  }

  // ---- Queries ----------------------------------------------------------

  const SpecState* Find(const std::string& name) const {
    for (const auto& s : specs_) {
      if (s->spec.name == name) return s.get();
    }
    return nullptr;
  }

  std::vector<PairFact> Facts(const std::string& name) const {
    std::vector<PairFact> out;
    const SpecState* st = Find(name);
    if (st == nullptr) return out;
    std::vector<std::tuple<const std::string*, const std::string*, PairFact>>
        rows;
    st->facts.ForEach([&](uint32_t s, uint32_t o, const FactData& d) {
      const PartyRec& S = st->subject.parties[s];
      const PartyRec& O = st->object.parties[o];
      rows.emplace_back(&S.name, &O.name,
                        PairFact{S.party, O.party, d.value, d.label});
    });
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
      const int c = std::get<0>(a)->compare(*std::get<0>(b));
      if (c != 0) return c < 0;
      return *std::get<1>(a) < *std::get<1>(b);
    });
    out.reserve(rows.size());
    for (auto& r : rows) out.push_back(std::move(std::get<2>(r)));
    return out;
  }

  ChangeSet InitialGrounding() const {
    ChangeSet cs;
    cs.seq = 0;
    cs.changes = FactLines(0, false);
    cs.counters = counters_;
    return cs;
  }

  // ---- Apply ------------------------------------------------------------

  // Validate, then mutate with an undo journal: the world changes are
  // journalled as their inverses and every fact as it was before the batch
  // first touched it. When anything throws after validation (a geometry
  // kernel, the round hook, an allocation), RollBack() restores the world
  // and the facts and rebuilds the derived state, and the batch is an
  // error: the world, the facts, seq and the pending state are as before.
  Expected<ChangeSet> Apply(const UpdateBatch& batch, const RoundHook& hook) {
    Expected<ChangeSet> cs = Prepare(batch, hook);
    if (cs) Commit();
    return cs;
  }

  // Apply up to the commit: the batch's changes are computed and the world
  // and facts changed, with the undo journal kept until Commit() or Abort().
  Expected<ChangeSet> Prepare(const UpdateBatch& batch, const RoundHook& hook) {
    SEMAP_DEMAND(!prepared_open_);
    std::vector<ErrorInfo> errors;
    Validate(batch, &errors);
    if (!errors.empty()) return errors;
    counters_before_ = counters_;
    std::string failure;
    try {
      ChangeSet cs = ApplyValidated(batch, hook);
      prepared_open_ = true;
      prepared_seq_ = cs.seq;
      return cs;
    } catch (const std::exception& e) {
      failure = e.what();
    } catch (...) {
      failure = "an exception that is not a std::exception";
    }
    RollBack();
    counters_ = counters_before_;
    return ErrorInfo{ErrorCode::kUnsupported, BatchLocation(batch),
                     "re-grounding failed, the batch was not applied (world, "
                     "facts and seq unchanged): " +
                         failure};
  }

  void Commit() {
    SEMAP_DEMAND(prepared_open_);
    prepared_open_ = false;
    CommitBatch();
    seq_ = prepared_seq_;
  }

  void Abort() {
    SEMAP_DEMAND(prepared_open_);
    prepared_open_ = false;
    RollBack();
    counters_ = counters_before_;
  }

  bool prepared() const { return prepared_open_; }

  void SetEvaluationHook(EvaluationHook hook) { hook_ = std::move(hook); }

  ChangeSet ApplyValidated(const UpdateBatch& batch, const RoundHook& hook) {
    BeginBatch();
    journal_ = true;
    specs_before_.clear();
    for (const auto& st : specs_) specs_before_.push_back(st.get());
    counters_.updates = static_cast<int>(batch.size());
    size_t pose_i = 0;
    size_t spec_i = 0;
    for (const Update& u : batch.updates) {
      std::visit([&](const auto& op) { ApplyOne(op, pose_i, spec_i); }, u.op);
    }
    Reground();
    if (hook) {
      RunRounds(hook);
    } else {
      round_values_ = TakeWatchedValues(seq_ + 1);
    }
    FinishChanges();
    ChangeSet cs;
    cs.seq = seq_ + 1;
    cs.changes.reserve(pending_.size());
    for (PendingChange& p : pending_) {
      p.line.seq = cs.seq;
      cs.changes.push_back(std::move(p.line));
    }
    cs.values = std::move(round_values_);
    round_values_.clear();
    std::sort(cs.values.begin(), cs.values.end(), ChangeLineLess);
    for (ChangeLine& l : cs.values) l.seq = cs.seq;
    cs.counters = counters_;
    pending_.clear();
    return cs;
  }

  // ---- Rounds of derived classes -----------------------------------------

  // Hands each round's lines and values to `hook` and applies the class
  // changes it returns, until it returns none.
  void RunRounds(const RoundHook& hook) {
    size_t from = 0;
    for (size_t round = 0;; ++round) {
      std::vector<ChangeLine> lines;
      lines.reserve(pending_.size() - from);
      for (size_t i = from; i < pending_.size(); ++i) {
        lines.push_back(pending_[i].line);
      }
      from = pending_.size();
      std::vector<ChangeLine> values = TakeWatchedValues(seq_ + 1);
      round_values_.insert(round_values_.end(), values.begin(), values.end());
      const std::vector<ClassChange> changes = hook(lines, values);
      if (changes.empty()) return;
      if (round >= kMaxRounds) {
        throw Error(ErrorCode::kInvalidState, "Engine::Apply",
                    "derived classes did not settle after " +
                        std::to_string(kMaxRounds) +
                        " rounds (a spec selects a class derived from its "
                        "own facts)");
      }
      Reclassify(changes);
    }
  }

  // One round: membership changes add or remove the instances' parties of
  // the specs selecting by class; then the new parties' pairs are tested.
  void Reclassify(const std::vector<ClassChange>& changes) {
    ++epoch_;
    bind_subjects_.clear();
    for (const ClassChange& c : changes) {
      const std::optional<InstanceId> id = world_.FindInstance(c.instance);
      if (!id) continue;  // removed in this batch
      Expected<bool> changed =
          world_.SetDerivedClass(*id, c.class_name, c.member);
      if (!changed) throw Error(changed.errors().front());
      if (!*changed) continue;
      if (journal_) {
        WorldUndo& u = world_undo_.emplace_back();
        u.kind = WorldUndo::Kind::kDerived;
        u.name = c.instance;
        u.parent = c.class_name;
        u.member = !c.member;
      }
      may_collide_ = true;
      for (auto& st : specs_) {
        UpdateMembership(*st, st->subject, st->spec.subject, *id);
        UpdateMembership(*st, st->object, st->spec.object, *id);
      }
    }
    GroundDirty();
    if (!bind_subjects_.empty()) Rebind();
  }

  void UpdateMembership(SpecState& st, Side& side, const Selector& sel,
                        InstanceId id) {
    if (sel.class_name.empty()) return;
    const bool has = !side.of(id.index()).empty();
    const bool matches = sel.Matches(world_, id);
    if (matches && !has) AddParties(st, side, sel, id);
    if (!matches && has) RemoveInstanceParties(st, side, id.index());
  }

  // The current values of watched facts whose value moved this batch (and
  // that still hold), sorted like a change set.
  std::vector<ChangeLine> TakeWatchedValues(uint64_t seq) {
    std::vector<ChangeLine> out;
    for (auto& st : specs_) {
      if (!st->watch_values) continue;
      std::sort(st->retested.begin(), st->retested.end());
      st->retested.erase(std::unique(st->retested.begin(), st->retested.end()),
                         st->retested.end());
      for (const auto& [s, o] : st->retested) {
        const FactData* f = st->facts.Find(s, o);
        if (f == nullptr) continue;
        ChangeLine l;
        l.seq = seq;
        l.op = '~';
        l.rel = st->spec.name;
        l.subject = st->subject.parties[s].name;
        l.object = st->object.parties[o].name;
        l.value = f->value;
        l.label = f->label;
        out.push_back(std::move(l));
      }
      st->retested.clear();
    }
    std::sort(out.begin(), out.end(), ChangeLineLess);
    return out;
  }

  bool WatchValues(const std::string& name) {
    for (auto& st : specs_) {
      if (st->spec.name == name) {
        st->watch_values = true;
        return true;
      }
    }
    return false;
  }

  const World& world() const { return world_; }
  uint64_t seq() const { return seq_; }
  const BatchCounters& counters() const { return counters_; }
  std::vector<std::string> spec_names() const {
    std::vector<std::string> out;
    for (const auto& s : specs_) out.push_back(s->spec.name);
    return out;
  }
  size_t num_facts() const {
    size_t n = 0;
    for (const auto& s : specs_) n += s->facts.size();
    return n;
  }

 private:
  // ---- Validation -------------------------------------------------------

  static std::string Where(const Update& u, size_t index) {
    return u.line > 0 ? "update line " + std::to_string(u.line)
                      : "update " + std::to_string(index + 1);
  }

  void Validate(const UpdateBatch& batch, std::vector<ErrorInfo>* errors) {
    prepared_.poses.clear();
    prepared_.specs.clear();
    Validator v(*this, errors);
    for (size_t i = 0; i < batch.updates.size(); ++i) {
      const Update& u = batch.updates[i];
      std::visit([&](const auto& op) { v.Check(op, Where(u, i)); }, u.op);
    }
  }

  // Checks the updates of one batch in order against a shadow overlay of
  // the world (the world itself while no update changed the frame tree),
  // one function per update kind, and fills prepared_ with the parsed
  // poses and compiled specs that Apply will use.
  class Validator {
   public:
    Validator(Impl& engine, std::vector<ErrorInfo>* errors)
        : e_(engine), overlay_(engine.world_), errors_(errors) {}

    void Check(const PoseUpdate& p, const std::string& at) {
      const std::string loc = at + ", frame " + Quote(p.frame);
      PreparePose(p.pose, loc);
      const FrameFacts f = Lookup(p.frame);
      if (!f.exists) {
        Fail(ErrorCode::kUnknownFrame, loc, "no frame named " + Quote(p.frame));
      } else if (f.is_root) {
        Fail(ErrorCode::kInvalidState, loc,
             "the root frame \"map\" cannot be moved");
      } else if (f.is_link) {
        Fail(ErrorCode::kInvalidState, loc,
             "frame " + Quote(p.frame) + " is a link frame of " +
                 Quote(f.owner) +
                 "; it follows its joint (send joint positions, or move the "
                 "instance frame)");
      }
    }

    // A GNSS fix: its map-frame pose (the scene's geodetic origin), then
    // the checks of a pose line, and the frame's parent must be `map`.
    void Check(const GnssUpdate& g, const std::string& at) {
      const std::string loc = at + ", gnss frame " + Quote(g.frame);
      const auto& origin = world().geodetic_origin();
      Expected<Transform> X =
          origin ? GnssPose(*origin, g.fix, loc)
                 : Expected<Transform>(ErrorInfo{
                       ErrorCode::kInvalidState, loc,
                       "the scene has no geodetic_origin, so a GNSS fix "
                       "cannot be placed in the map frame"});
      if (!X) errors_->insert(errors_->end(), X.errors().begin(), X.errors().end());
      e_.prepared_.poses.push_back(X ? *X : Transform::Identity());
      const FrameFacts f = Lookup(g.frame);
      if (!f.exists) {
        Fail(ErrorCode::kUnknownFrame, loc, "no frame named " + Quote(g.frame));
      } else if (f.is_root || f.is_link || !ParentIsRoot(g.frame)) {
        Fail(ErrorCode::kInvalidState, loc,
             "a GNSS fix places a frame whose parent is \"map\"; " +
                 Quote(g.frame) + " is not one");
      }
    }

    void Check(const JointsUpdate& j, const std::string& at) {
      const std::string loc = at + ", instance " + Quote(j.instance);
      std::optional<ModelId> model;
      if (!structural_) {
        if (auto id = world().FindInstance(j.instance)) {
          model = world().instance(*id).model();
        }
      } else if (auto n = overlay_.Lookup(j.instance);
                 n && overlay_.node(*n).is_instance) {
        model = overlay_.node(*n).model;
      }
      if (!model) {
        Fail(ErrorCode::kUnknownInstance, loc,
             "no instance named " + Quote(j.instance));
        return;
      }
      ValidateJoints(world().model(*model), j.positions, loc, errors_);
    }

    void Check(const AddUpdate& a, const std::string& at) {
      structural_ = true;
      const size_t before = errors_->size();
      const std::string loc = at + ", instance " + Quote(a.name);
      PreparePose(a.pose, loc + ", pose");
      const auto model = world().FindModel(a.model);
      if (!model) {
        Fail(ErrorCode::kUnknownModel, loc, "no model named " + Quote(a.model));
      }
      const auto parent = overlay_.Lookup(a.parent);
      if (!parent) {
        Fail(ErrorCode::kUnknownFrame, loc + ", parent",
             "no frame named " + Quote(a.parent));
      }
      CheckNewNames(a, model, loc);
      if (model) ValidateJoints(world().model(*model), a.joints, loc, errors_);
      if (errors_->size() == before) AddToOverlay(a, *model, *parent);
    }

    void Check(const RemoveUpdate& r, const std::string& at) {
      structural_ = true;
      const std::string loc = at + ", instance " + Quote(r.name);
      const auto n = overlay_.Lookup(r.name);
      if (!n || !overlay_.node(*n).is_instance) {
        Fail(ErrorCode::kUnknownInstance, loc, "no instance named " + Quote(r.name));
        return;
      }
      overlay_.Remove(*n);
    }

    void Check(const ReparentUpdate& rp, const std::string& at) {
      structural_ = true;
      const size_t before = errors_->size();
      const std::string loc = at + ", frame " + Quote(rp.frame);
      const auto f = overlay_.Lookup(rp.frame);
      const auto p = overlay_.Lookup(rp.parent);
      if (!f) {
        Fail(ErrorCode::kUnknownFrame, loc, "no frame named " + Quote(rp.frame));
      } else if (overlay_.node(*f).is_root) {
        Fail(ErrorCode::kInvalidState, loc,
             "the root frame \"map\" cannot be reparented");
      } else if (overlay_.node(*f).is_link) {
        Fail(ErrorCode::kInvalidState, loc,
             "frame " + Quote(rp.frame) + " is a link frame; it stays on its joint");
      }
      if (!p) {
        Fail(ErrorCode::kUnknownFrame, loc + ", parent",
             "no frame named " + Quote(rp.parent));
      }
      if (errors_->size() != before) return;
      if (overlay_.IsSelfOrAncestor(*f, *p)) {
        Fail(ErrorCode::kCycle, loc + ", parent",
             "new parent " + Quote(rp.parent) +
                 (*f == *p ? " is the frame itself"
                           : " is below " + Quote(rp.frame)) +
                 "; the frame tree would contain a cycle");
        return;
      }
      overlay_.node(*f).parent = *p;
    }

    void Check(const AddRelationUpdate& ar, const std::string& at) {
      const size_t before = errors_->size();
      const std::string loc = at + ", relation " + Quote(ar.spec.name);
      if (ar.spec.name.empty()) {
        Fail(ErrorCode::kBadValue, loc, "a relation name must not be empty");
      } else if (SpecExists(ar.spec.name)) {
        Fail(ErrorCode::kDuplicateName, loc,
             "a relation named " + Quote(ar.spec.name) + " already exists");
      }
      std::optional<RelationSpec> spec;
      try {
        spec = CompileSpec(ar.spec, world());
      } catch (const Error& e) {
        Fail(e.code(), loc, e.info().message);
      }
      if (spec) {
        if (auto e = CheckEvaluable(*spec, loc)) errors_->push_back(*e);
      }
      e_.prepared_.specs.push_back(spec ? *spec : RelationSpec());
      if (errors_->size() == before) added_specs_.push_back(ar.spec.name);
    }

    void Check(const RemoveRelationUpdate& rr, const std::string& at) {
      const std::string loc = at + ", relation " + Quote(rr.name);
      if (!SpecExists(rr.name)) {
        Fail(ErrorCode::kUnknownRelation, loc, "no relation named " + Quote(rr.name));
        return;
      }
      auto it = std::find(added_specs_.begin(), added_specs_.end(), rr.name);
      if (it != added_specs_.end()) {
        added_specs_.erase(it);
      } else {
        removed_specs_.push_back(rr.name);
      }
    }

   private:
    // What a pose update needs to know of a frame.
    struct FrameFacts {
      bool exists = false;
      bool is_root = false;
      bool is_link = false;
      std::string owner;  // link frames: the instance
    };

    const World& world() const { return e_.world_; }

    void Fail(ErrorCode code, const std::string& loc, std::string message) {
      errors_->push_back({code, loc, std::move(message)});
    }

    // The world's frame while the tree is unchanged (no overlay nodes for
    // plain pose batches), else the overlay's.
    FrameFacts Lookup(const std::string& name) {
      FrameFacts f;
      if (!structural_) {
        const auto id = world().frame_tree().Find(name);
        if (!id) return f;
        f.exists = true;
        f.is_root = world().frame_tree().is_root(*id);
        if (auto owner = world().instance_of(*id);
            owner && world().instance(*owner).frame() != *id) {
          f.is_link = true;
          f.owner = world().instance(*owner).name();
        }
        return f;
      }
      const auto n = overlay_.Lookup(name);
      if (!n) return f;
      const Overlay::Node& node = overlay_.node(*n);
      f.exists = true;
      f.is_root = node.is_root;
      f.is_link = node.is_link;
      f.owner = node.owner;
      return f;
    }

    // Whether the (existing) frame's parent is the root, in the overlay
    // when the batch changed the tree before this update.
    bool ParentIsRoot(const std::string& name) {
      const FrameTree& tree = world().frame_tree();
      if (!structural_) {
        const auto id = tree.Find(name);
        return id && !tree.is_root(*id) && tree.is_root(tree.parent(*id));
      }
      const auto n = overlay_.Lookup(name);
      if (!n) return false;
      const int parent = overlay_.Parent(*n);
      return parent >= 0 && overlay_.node(parent).is_root;
    }

    void PreparePose(const PoseValue& pose, const std::string& loc) {
      auto X = MakePose(pose, loc);
      if (!X) errors_->insert(errors_->end(), X.errors().begin(), X.errors().end());
      e_.prepared_.poses.push_back(X ? *X : Transform::Identity());
    }

    // The instance name and its link frame names are new frame names.
    void CheckNewNames(const AddUpdate& a, std::optional<ModelId> model,
                       const std::string& loc) {
      if (a.name.empty()) {
        Fail(ErrorCode::kBadValue, loc, "an instance name must not be empty");
        return;
      }
      if (overlay_.Lookup(a.name)) {
        Fail(ErrorCode::kDuplicateName, loc,
             "a frame named " + Quote(a.name) +
                 " already exists (instance names are frame names)");
      }
      if (!model) return;
      const Model& m = world().model(*model);
      for (size_t l = 0; l < m.links.size(); ++l) {
        if (static_cast<int>(l) == m.root_link) continue;
        const std::string ln = a.name + "/" + m.links[l].name;
        if (overlay_.Lookup(ln)) {
          Fail(ErrorCode::kDuplicateName, loc,
               "link frame " + Quote(ln) + " would clash with an existing frame");
        }
      }
    }

    void AddToOverlay(const AddUpdate& a, ModelId model, int parent) {
      const Model& m = world().model(model);
      const int self = overlay_.Add(a.name, parent, model, true);
      overlay_.node(self).own.push_back(self);
      if (m.links.size() <= 1) return;
      // Link frames hang below their parent links; for cycle checks the
      // instance frame as parent is enough (same subtree).
      for (size_t l = 0; l < m.links.size(); ++l) {
        if (static_cast<int>(l) == m.root_link) continue;
        const int ln = overlay_.Add(a.name + "/" + m.links[l].name, self, model,
                                    false, a.name);
        overlay_.node(self).own.push_back(ln);
      }
    }

    // Live specs, minus those removed, plus those added in the batch.
    bool SpecExists(const std::string& name) const {
      if (std::find(added_specs_.begin(), added_specs_.end(), name) !=
          added_specs_.end()) {
        return true;
      }
      return e_.Find(name) != nullptr &&
             std::find(removed_specs_.begin(), removed_specs_.end(), name) ==
                 removed_specs_.end();
    }

    Impl& e_;
    Overlay overlay_;
    std::vector<ErrorInfo>* errors_;
    bool structural_ = false;  // the overlay differs from the world
    std::vector<std::string> removed_specs_;
    std::vector<std::string> added_specs_;
  };

  // ---- Applying ---------------------------------------------------------

  void BeginBatch() {
    ++epoch_;
    counters_ = BatchCounters();
    touched_.clear();
    added_.clear();
    removed_.clear();
    pending_specs_.clear();
    removed_specs_.clear();
    bind_subjects_.clear();
    may_collide_ = false;
    round_values_.clear();
    pending_.clear();
    world_undo_.clear();
    world_pose_undo_.clear();
    fact_undo_.clear();
    graveyard_.clear();
  }

  // The batch stands: drop its undo journal and the removed specs.
  void CommitBatch() {
    journal_ = false;
    world_undo_.clear();
    world_pose_undo_.clear();
    fact_undo_.clear();
    graveyard_.clear();
  }

  // ---- Undo -------------------------------------------------------------

  void JournalFact(SpecState& st, uint32_t s, uint32_t o,
                   const FactData* old) {
    if (!journal_) return;
    FactUndo u;
    u.spec = &st;
    u.s = s;
    u.o = o;
    if (old != nullptr) u.old = *old;
    fact_undo_.push_back(std::move(u));
  }

  // The cached world poses of f's subtree before a change: undoing the
  // change recomputes them as X_WP * X_PF, which can differ in the last
  // bits from what a KeepPose::kWorld reparent kept.
  void JournalWorldPoses(FrameId f) {
    const FrameTree& tree = world_.frame_tree();
    for (FrameId g : tree.Subtree(f)) {
      world_pose_undo_.emplace_back(tree.name(g), tree.world_pose(g));
    }
  }

  // A new undo record for a change to the subtree of `f`, with the cached
  // world poses of that subtree.
  WorldUndo& JournalChange(WorldUndo::Kind kind, FrameId f) {
    JournalWorldPoses(f);
    WorldUndo& u = world_undo_.emplace_back();
    u.kind = kind;
    u.name = world_.frame_tree().name(f);
    return u;
  }

  void JournalPose(FrameId f) {
    if (!journal_) return;
    JournalChange(WorldUndo::Kind::kPose, f).X =
        world_.frame_tree().relative_pose(f);
  }

  void JournalParent(FrameId f) {
    if (!journal_) return;
    const FrameTree& tree = world_.frame_tree();
    WorldUndo& u = JournalChange(WorldUndo::Kind::kParent, f);
    u.parent = tree.name(tree.parent(f));
    u.X = tree.relative_pose(f);
  }

  void JournalJoints(InstanceId id, const JointValues& changing) {
    if (!journal_) return;
    const Instance& inst = world_.instance(id);
    const Model& m = world_.model(inst.model());
    WorldUndo& u = JournalChange(WorldUndo::Kind::kJoints, inst.frame());
    for (const auto& [name, value] : changing) {
      u.joints[name] = inst.joint_positions()[*m.FindJoint(name)];
    }
  }

  void JournalRemove(InstanceId id) {
    if (!journal_) return;
    const FrameTree& tree = world_.frame_tree();
    const Instance& inst = world_.instance(id);
    const Model& m = world_.model(inst.model());
    WorldUndo& u = JournalChange(WorldUndo::Kind::kRemoved, inst.frame());
    u.model = inst.model();
    u.parent = tree.name(tree.parent(inst.frame()));
    u.X = tree.relative_pose(inst.frame());
    for (size_t j = 0; j < m.joints.size(); ++j) {
      if (m.joints[j].is_movable()) {
        u.joints[m.joints[j].name] = inst.joint_positions()[j];
      }
    }
    std::vector<FrameId> own = inst.link_frames();
    if (own.empty()) own.push_back(inst.frame());
    for (FrameId f : own) {
      for (FrameId c : tree.children(f)) {
        if (std::find(own.begin(), own.end(), c) != own.end()) continue;
        u.children.push_back({tree.name(c), tree.name(f), tree.relative_pose(c)});
      }
    }
    for (int c : inst.derived_classes()) {
      u.derived.push_back(world_.taxonomy().name(c));
    }
  }

  FrameId FrameNamed(const std::string& name) const {
    const auto f = world_.frame_tree().Find(name);
    SEMAP_DEMAND(f.has_value());
    return *f;
  }

  InstanceId InstanceNamed(const std::string& name) const {
    const auto id = world_.FindInstance(name);
    SEMAP_DEMAND(id.has_value());
    return *id;
  }

  void Undo(const WorldUndo& u) {
    switch (u.kind) {
      case WorldUndo::Kind::kPose:
        SEMAP_DEMAND(world_.SetPose(FrameNamed(u.name), u.X).has_value());
        return;
      case WorldUndo::Kind::kJoints:
        SEMAP_DEMAND(world_.SetJointPositions(InstanceNamed(u.name), u.joints)
                         .has_value());
        return;
      case WorldUndo::Kind::kAdded:
        SEMAP_DEMAND(world_.RemoveInstance(InstanceNamed(u.name)).has_value());
        return;
      case WorldUndo::Kind::kRemoved: {
        SEMAP_DEMAND(world_.AddInstance(u.name, u.model, FrameNamed(u.parent),
                                        u.X, u.joints)
                         .has_value());
        for (const WorldUndo::Child& c : u.children) {
          const FrameId f = FrameNamed(c.frame);
          SEMAP_DEMAND(world_.Reparent(f, FrameNamed(c.parent),
                                       KeepPose::kRelative)
                           .has_value());
          SEMAP_DEMAND(world_.SetPose(f, c.X_PF).has_value());
        }
        for (const std::string& cls : u.derived) {
          SEMAP_DEMAND(world_.SetDerivedClass(InstanceNamed(u.name), cls, true)
                           .has_value());
        }
        return;
      }
      case WorldUndo::Kind::kDerived:
        SEMAP_DEMAND(
            world_.SetDerivedClass(InstanceNamed(u.name), u.parent, u.member)
                .has_value());
        return;
      case WorldUndo::Kind::kParent: {
        const FrameId f = FrameNamed(u.name);
        SEMAP_DEMAND(
            world_.Reparent(f, FrameNamed(u.parent), KeepPose::kRelative)
                .has_value());
        SEMAP_DEMAND(world_.SetPose(f, u.X).has_value());
        return;
      }
    }
  }

  // After a throw past validation: the world back through the journal
  // (newest change first), the facts of the specs that existed before the
  // batch back through theirs, and everything derived from the two (party
  // slots, boxes, BVHs, instance records) rebuilt from them. The geometry
  // of the restored world is bit-identical to the one before (the same
  // X_PF and joint positions); ids of instances the batch removed are new
  // and frame versions move on (caches keyed on them stay right).
  // O(world) — a failing batch is the exception.
  void RollBack() {
    journal_ = false;
    jobs_.clear();
    outcomes_.clear();
    erase_.clear();
    for (auto it = world_undo_.rbegin(); it != world_undo_.rend(); ++it) {
      Undo(*it);
    }
    // The cached world poses as they were (the first one journalled of a
    // frame is the one before the batch), parents before children.
    std::unordered_map<std::string, const Transform*> X_WF;
    for (auto it = world_pose_undo_.rbegin(); it != world_pose_undo_.rend();
         ++it) {
      X_WF[it->first] = &it->second;
    }
    const FrameTree& tree = world_.frame_tree();
    for (FrameId f : tree.Subtree(tree.root())) {
      const auto it = X_WF.find(tree.name(f));
      if (it != X_WF.end()) world_.RestoreWorldPose(f, *it->second);
    }
    struct Kept {
      SpecState* st;
      std::map<std::pair<std::string, std::string>, FactData> facts;
    };
    std::vector<Kept> kept;
    for (SpecState* st : specs_before_) {
      Kept k{st, {}};
      st->facts.ForEach([&](uint32_t s, uint32_t o, const FactData& d) {
        k.facts[{st->subject.parties[s].name, st->object.parties[o].name}] =
            d;
      });
      kept.push_back(std::move(k));
    }
    for (auto it = fact_undo_.rbegin(); it != fact_undo_.rend(); ++it) {
      for (Kept& k : kept) {
        if (k.st != it->spec) continue;
        std::pair<std::string, std::string> key{
            k.st->subject.parties[it->s].name,
            k.st->object.parties[it->o].name};
        if (it->old) {
          k.facts[std::move(key)] = *it->old;
        } else {
          k.facts.erase(key);
        }
      }
    }
    ++epoch_;
    insts_.clear();
    for (InstanceId id : world_.instances()) CreateInstRec(id);
    std::vector<std::unique_ptr<SpecState>> rebuilt;
    for (Kept& k : kept) {
      auto st = NewSpecState(k.st->desc, k.st->spec);
      st->watch_values = k.st->watch_values;
      st->fresh = false;
      for (uint32_t x : st->dirty_subjects) RefreshBox(*st, st->subject, x);
      for (uint32_t x : st->dirty_objects) RefreshBox(*st, st->object, x);
      st->dirty_subjects.clear();
      st->dirty_objects.clear();
      std::unordered_map<std::string, uint32_t> subjects;
      std::unordered_map<std::string, uint32_t> objects;
      for (uint32_t x = 0; x < st->subject.parties.size(); ++x) {
        subjects.emplace(st->subject.parties[x].name, x);
      }
      for (uint32_t x = 0; x < st->object.parties.size(); ++x) {
        objects.emplace(st->object.parties[x].name, x);
      }
      for (auto& [names, d] : k.facts) {
        const auto s = subjects.find(names.first);
        const auto o = objects.find(names.second);
        SEMAP_DEMAND(s != subjects.end() && o != objects.end());
        st->facts.Insert(s->second, o->second, std::move(d));
      }
      rebuilt.push_back(std::move(st));
    }
    specs_ = std::move(rebuilt);
    BeginBatch();
    specs_before_.clear();
  }

  // Marks the instances owning frames of the subtree of f as touched.
  void Touch(FrameId f) {
    for (FrameId g : world_.frame_tree().Subtree(f)) {
      ++counters_.frames_touched;
      const auto owner = world_.instance_of(g);
      if (!owner) continue;
      if (owner->index() >= insts_.size()) continue;  // added this batch
      InstRec& rec = insts_[owner->index()];
      if (!rec.alive || rec.id != *owner) continue;
      if (rec.touched_epoch == epoch_) continue;
      rec.touched_epoch = epoch_;
      touched_.push_back(*owner);
    }
  }

  // The next validated pose of the batch becomes `frame`'s X_PF.
  void ApplyPreparedPose(const std::string& frame, size_t& pose_i) {
    const FrameId f = *world_.frame_tree().Find(frame);
    JournalPose(f);
    auto ok = world_.SetPose(f, prepared_.poses[pose_i++]);
    SEMAP_DEMAND(ok.has_value());
    Touch(f);
  }

  void ApplyOne(const PoseUpdate& u, size_t& pose_i, size_t&) {
    ApplyPreparedPose(u.frame, pose_i);
  }

  // A fix without heading moves the frame's origin and keeps its
  // orientation as it is at this point of the batch.
  void ApplyOne(const GnssUpdate& u, size_t& pose_i, size_t&) {
    if (!u.fix.heading) {
      const FrameId f = *world_.frame_tree().Find(u.frame);
      prepared_.poses[pose_i].linear() =
          world_.frame_tree().relative_pose(f).linear();
    }
    ApplyPreparedPose(u.frame, pose_i);
  }

  void ApplyOne(const JointsUpdate& u, size_t&, size_t&) {
    const InstanceId id = *world_.FindInstance(u.instance);
    JournalJoints(id, u.positions);
    auto ok = world_.SetJointPositions(id, u.positions);
    SEMAP_DEMAND(ok.has_value());
    for (FrameId f : MovedLinkFrames(id, u.positions)) Touch(f);
  }

  // The child link frames of the joints in `positions` that no other of
  // them is above: walking their subtrees visits exactly the frames (links,
  // and instances attached to links) that the joints move, each once.
  std::vector<FrameId> MovedLinkFrames(InstanceId id,
                                       const JointValues& positions) const {
    const Instance& inst = world_.instance(id);
    const Model& model = world_.model(inst.model());
    const FrameTree& tree = world_.frame_tree();
    std::vector<FrameId> moved;
    for (const auto& [name, q] : positions) {
      const std::optional<int> j = model.FindJoint(name);
      if (!j) continue;
      moved.push_back(inst.link_frame(model.joints[*j].child_link));
    }
    std::vector<FrameId> tops;
    for (FrameId f : moved) {
      bool below_another = false;
      for (FrameId g : moved) {
        below_another = below_another || (g != f && tree.IsAncestor(g, f));
      }
      if (!below_another && std::find(tops.begin(), tops.end(), f) == tops.end()) {
        tops.push_back(f);
      }
    }
    return tops;
  }

  void ApplyOne(const AddUpdate& u, size_t& pose_i, size_t&) {
    const FrameId parent = *world_.frame_tree().Find(u.parent);
    auto id = world_.AddInstance(u.name, *world_.FindModel(u.model), parent,
                                 prepared_.poses[pose_i++], u.joints);
    SEMAP_DEMAND(id.has_value());
    if (journal_) {
      WorldUndo undo;
      undo.kind = WorldUndo::Kind::kAdded;
      undo.name = u.name;
      world_undo_.push_back(std::move(undo));
    }
    added_.push_back(*id);
  }

  void ApplyOne(const RemoveUpdate& u, size_t&, size_t&) {
    const InstanceId id = *world_.FindInstance(u.name);
    auto it = std::find(added_.begin(), added_.end(), id);
    if (it != added_.end()) {
      added_.erase(it);
    } else {
      removed_.push_back(id);
    }
    JournalRemove(id);
    auto ok = world_.RemoveInstance(id);
    SEMAP_DEMAND(ok.has_value());
  }

  void ApplyOne(const ReparentUpdate& u, size_t&, size_t&) {
    const FrameId f = *world_.frame_tree().Find(u.frame);
    const FrameId p = *world_.frame_tree().Find(u.parent);
    JournalParent(f);
    auto ok = world_.Reparent(f, p, u.keep);
    SEMAP_DEMAND(ok.has_value());
    if (u.keep == KeepPose::kRelative) Touch(f);
  }

  void ApplyOne(const AddRelationUpdate& u, size_t&, size_t& spec_i) {
    pending_specs_.push_back({u.spec, prepared_.specs[spec_i++]});
  }

  void ApplyOne(const RemoveRelationUpdate& u, size_t&, size_t&) {
    for (auto it = pending_specs_.begin(); it != pending_specs_.end(); ++it) {
      if (it->second.name == u.name) {
        pending_specs_.erase(it);
        return;
      }
    }
    removed_specs_.push_back(u.name);
  }

  // ---- Parties ----------------------------------------------------------

  InstRec& Rec(InstanceId id) {
    if (insts_.size() <= id.index()) insts_.resize(id.index() + 1);
    return insts_[id.index()];
  }

  void CreateInstRec(InstanceId id) {
    InstRec& rec = Rec(id);
    rec = InstRec();
    rec.id = id;
    rec.alive = true;
    const Instance& inst = world_.instance(id);
    rec.whole_version = world_.geometry_version(id);
    const auto& lf = inst.link_frames();
    rec.link_versions.resize(lf.size());
    rec.link_dirty.assign(lf.size(), 0);
    for (size_t l = 0; l < lf.size(); ++l) {
      rec.link_versions[l] = world_.frame_tree().world_version(lf[l]);
    }
  }

  uint32_t NewParty(SpecState& st, Side& side, const Party& p) {
    uint32_t slot;
    if (!side.free.empty()) {
      slot = side.free.back();
      side.free.pop_back();
    } else {
      slot = static_cast<uint32_t>(side.parties.size());
      side.parties.emplace_back();
    }
    PartyRec& rec = side.parties[slot];
    rec = PartyRec();
    rec.party = p;
    rec.name = PartyName(world_, p);
    const Instance& inst = world_.instance(p.instance);
    rec.frame = p.link < 0 ? inst.frame() : inst.link_frame(p.link);
    rec.alive = true;
    const uint32_t is = p.instance.index();
    if (side.by_instance.size() <= is) side.by_instance.resize(is + 1);
    side.by_instance[is].push_back(slot);
    ++side.num_live;
    MarkDirty(st, side, slot);
    return slot;
  }

  void MarkDirty(SpecState& st, Side& side, uint32_t slot) {
    PartyRec& rec = side.parties[slot];
    if (rec.dirty_epoch == epoch_) return;
    rec.dirty_epoch = epoch_;
    (&side == &st.subject ? st.dirty_subjects : st.dirty_objects)
        .push_back(slot);
  }

  void AddParties(SpecState& st, Side& side, const Selector& sel,
                  InstanceId id) {
    if (!sel.Matches(world_, id)) return;
    const Model& model = world_.model(world_.instance(id).model());
    if (!sel.per_link || model.links.size() == 1) {
      bool any = false;
      for (const Link& l : model.links) any = any || l.geometry.has_value();
      if (any) NewParty(st, side, Party{id, -1});
      return;
    }
    for (size_t l = 0; l < model.links.size(); ++l) {
      if (model.links[l].geometry) {
        NewParty(st, side, Party{id, static_cast<int>(l)});
      }
    }
  }

  void Emit(SpecState& st, char op, uint32_t s, uint32_t o,
            const FactData& d) {
    PendingChange p;
    p.line.op = op;
    p.line.rel = st.spec.name;
    p.line.subject = st.subject.parties[s].name;
    p.line.object = st.object.parties[o].name;
    p.spec = &st;
    p.s = s;
    p.o = o;
    if (op == '-') {
      p.old_reported = d.reported;
      p.old_label = d.label;
      ++counters_.facts_removed;
    } else {
      p.line.value = d.value;
      p.line.label = d.label;
      ++(op == '+' ? counters_.facts_added : counters_.facts_changed);
    }
    if (st.spec.bind) bind_subjects_.push_back(st.subject.parties[s].party);
    pending_.push_back(std::move(p));
  }

  void EraseFact(SpecState& st, uint32_t s, uint32_t o) {
    FactData* d = st.facts.Find(s, o);
    SEMAP_DEMAND(d != nullptr);
    JournalFact(st, s, o, d);
    Emit(st, '-', s, o, *d);
    st.facts.Erase(s, o);
  }

  void RemoveParty(SpecState& st, Side& side, uint32_t slot) {
    const bool subject = &side == &st.subject;
    scratch_ = subject ? st.facts.objects_of(slot) : st.facts.subjects_of(slot);
    for (uint32_t other : scratch_) {
      if (subject) {
        EraseFact(st, slot, other);
      } else {
        EraseFact(st, other, slot);
      }
    }
    PartyRec& rec = side.parties[slot];
    if (rec.leaf.is_valid()) side.bvh.Remove(rec.leaf);
    if (rec.unbounded) {
      auto it = std::find(side.unbounded.begin(), side.unbounded.end(), slot);
      *it = side.unbounded.back();
      side.unbounded.pop_back();
    }
    rec.alive = false;
    rec.leaf = BvhLeafId();
    rec.unbounded = false;
    side.freed.push_back(slot);
    --side.num_live;
  }

  void RemoveInstanceParties(SpecState& st, Side& side, uint32_t is) {
    if (is >= side.by_instance.size()) return;
    std::vector<uint32_t> slots = std::move(side.by_instance[is]);
    side.by_instance[is].clear();
    for (uint32_t slot : slots) RemoveParty(st, side, slot);
  }

  void AddSpec(const RelationSpecDesc& desc, RelationSpec spec) {
    specs_.push_back(NewSpecState(desc, std::move(spec)));
  }

  // A spec's state with a (dirty) party for every matching instance and no
  // facts.
  std::unique_ptr<SpecState> NewSpecState(const RelationSpecDesc& desc,
                                          RelationSpec spec) {
    auto st = std::make_unique<SpecState>();
    st->desc = desc;
    st->spec = std::move(spec);
    st->cull = CullOf(st->spec);
    st->is2d = Is2d(st->spec.subject.geometry);
    st->fresh = true;
    for (InstanceId id : world_.instances()) {
      AddParties(*st, st->subject, st->spec.subject, id);
      AddParties(*st, st->object, st->spec.object, id);
    }
    return st;
  }

  // ---- Broad phase boxes -------------------------------------------------

  // Sets rec.box and rec.unbounded for a party of `side`.
  void ComputeBox(const SpecState& st, bool subject, PartyRec& rec) {
    const Selector& sel = subject ? st.spec.subject : st.spec.object;
    const Operand op = MakeOperand(world_, rec.party, sel);
    const GeometrySet& g = *op.set;
    Aabb3 b = ExtentBox(g, sel.geometry);
    rec.unbounded = false;
    switch (st.cull) {
      case Cull::kNone:
      case Cull::kOverlap:
        break;
      case Cull::kRange:
        if (subject) {
          const double r = WidestBound(st.spec);
          b.min.array() -= r;
          b.max.array() += r;
        }
        break;
      case Cull::kDirectional:
        if (!subject) {
          const Obb3 region =
              DirectionalRegion(g, st.spec.test, st.spec.params);
          for (const Vec3& c : region.Corners()) b.Extend(c);
        }
        break;
      case Cull::kOn:
        if (subject) {
          b.Extend(g.aabb3);  // `on` reads the set's box, whatever the kind
        } else {
          // The subject's lowest point lies in the prism above the top
          // face, no higher than the top plus the widest gap: its box
          // meets the region's box.
          const Aabb3 region = OnRegion(
              g, st.spec.params, g.aabb3.max.z() + WidestBound(st.spec));
          if (!region.min.allFinite() || !region.max.allFinite()) {
            rec.unbounded = true;
          } else if (!region.is_empty()) {
            b = region;
          }
        }
        break;
    }
    b = Pad(b);
    if (st.is2d) {
      b.min.z() = 0.0;
      b.max.z() = 0.0;
    }
    rec.box = b;
  }

  void RefreshBox(SpecState& st, Side& side, uint32_t slot) {
    PartyRec& rec = side.parties[slot];
    if (st.cull == Cull::kNone) return;
    const bool was_unbounded = rec.unbounded;
    ComputeBox(st, &side == &st.subject, rec);
    if (rec.unbounded) {
      if (rec.leaf.is_valid()) {
        side.bvh.Remove(rec.leaf);
        rec.leaf = BvhLeafId();
      }
      if (!was_unbounded) side.unbounded.push_back(slot);
      return;
    }
    if (was_unbounded) {
      auto it = std::find(side.unbounded.begin(), side.unbounded.end(), slot);
      *it = side.unbounded.back();
      side.unbounded.pop_back();
    }
    if (rec.leaf.is_valid()) {
      side.bvh.Move(rec.leaf, rec.box);
    } else {
      rec.leaf = side.bvh.Insert(rec.box, slot);
    }
  }

  // ---- Narrow phase -----------------------------------------------------
  //
  // A pass (ProcessSubjects, ProcessObjects) collects the pairs to test as
  // jobs, evaluates them (on the worker pool when there are many), then
  // applies the outcomes in collection order: the same facts, lines and
  // first failure as testing one pair after the other.

  struct PairJob {
    uint32_t s, o;
    bool held;
  };

  // Jobs per evaluation round; a pass with more runs several rounds.
  static constexpr size_t kRoundJobs = 1 << 16;
  // Fewer jobs than this stay on the caller's thread.
  static constexpr size_t kParallelJobs = 256;

  void AddJob(SpecState& st, uint32_t s, uint32_t o) {
    ++counters_.narrow_phase_tests;
    const bool held =
        st.facts.Find(s, o) != nullptr || FindResume(st, s, o) != nullptr;
    jobs_.push_back(PairJob{s, o, held});
  }

  // Evaluates jobs_, applies the outcomes in order, then erases erase_; the
  // round is over either way (a throw rolls the batch back).
  void RunJobs(SpecState& st) {
    struct Clear {
      Impl& impl;
      ~Clear() {
        impl.jobs_.clear();
        impl.outcomes_.clear();
        impl.erase_.clear();
      }
    } clear{*this};
    outcomes_.resize(jobs_.size());
    if (!Parallel()) {
      for (size_t i = 0; i < jobs_.size(); ++i) {
        const PairJob& j = jobs_[i];
        outcomes_[i] = Evaluate(st, st.subject.parties[j.s],
                                st.object.parties[j.o], j.held);
      }
    } else {
      EvaluateInParallel(st);
    }
    for (size_t i = 0; i < jobs_.size(); ++i) {
      ApplyOutcome(st, jobs_[i].s, jobs_[i].o, std::move(outcomes_[i]));
    }
    for (const auto& [s, o] : erase_) EraseFact(st, s, o);
  }

  bool Parallel() const {
    return jobs_.size() >= kParallelJobs && !hook_ && pool().threads() > 1;
  }

  WorkerPool& pool() const {
    if (!pool_) pool_ = std::make_unique<WorkerPool>(threads_);
    return *pool_;
  }

  // The world's geometry caches and frame poses fill on first read: read
  // every operand once here, so that the threads only read.
  void EvaluateInParallel(const SpecState& st) {
    for (const PairJob& j : jobs_) {
      MakeOperand(world_, st.subject.parties[j.s].party, st.spec.subject);
      MakeOperand(world_, st.object.parties[j.o].party, st.spec.object);
    }
    counters_.parallel_tests += static_cast<int>(jobs_.size());
    std::vector<std::string> failures(jobs_.size());
    std::atomic<bool> failed{false};
    pool().ForEach(jobs_.size(), 64, [&](size_t begin, size_t end) {
      for (size_t i = begin; i < end; ++i) {
        const PairJob& j = jobs_[i];
        try {
          outcomes_[i] = EvaluatePair(st, st.subject.parties[j.s],
                                      st.object.parties[j.o], j.held);
        } catch (const std::exception& e) {
          failures[i] = e.what();
          if (failures[i].empty()) failures[i] = "unknown failure";
          failed.store(true, std::memory_order_relaxed);
        }
      }
    });
    if (!failed.load()) return;
    for (size_t i = 0; i < jobs_.size(); ++i) {
      if (failures[i].empty()) continue;
      const PairJob& j = jobs_[i];
      throw KernelFailure(FailureText(st, st.subject.parties[j.s],
                                      st.object.parties[j.o], j.held,
                                      failures[i]));
    }
  }

  void ApplyOutcome(SpecState& st, uint32_t s, uint32_t o, TestOutcome out) {
    FactData* f = st.facts.Find(s, o);
    const std::optional<double>* resumed =
        f == nullptr ? FindResume(st, s, o) : nullptr;
    if (!out.holds) {
      if (f != nullptr) EraseFact(st, s, o);
      return;
    }
    if (f == nullptr) {
      // A fact removed and re-added in one batch nets to `~` or nothing:
      // watchers get its value either way.
      if (st.watch_values) st.retested.emplace_back(s, o);
      FactData d{out.value, resumed != nullptr ? *resumed : out.value,
                 std::move(out.label)};
      JournalFact(st, s, o, nullptr);
      Emit(st, '+', s, o, d);
      st.facts.Insert(s, o, std::move(d));
      return;
    }
    if (st.watch_values && f->value != out.value) st.retested.emplace_back(s, o);
    const bool journalled = f->value != out.value || f->label != out.label;
    if (journalled) JournalFact(st, s, o, f);
    f->value = out.value;
    bool changed = false;
    if (f->label != out.label) {
      f->label = std::move(out.label);
      changed = true;
    }
    if (st.spec.threshold && f->value && f->reported &&
        *f->value != *f->reported &&
        std::abs(*f->value - *f->reported) >= *st.spec.threshold) {
      changed = true;
    }
    if (changed) {
      if (!journalled) JournalFact(st, s, o, f);
      f->reported = f->value;
      Emit(st, '~', s, o, *f);
    }
  }

  // EvaluateFact through the test seam; a throw names the pair, the kinds
  // and the world poses, so the case can be pasted into a test.
  TestOutcome Evaluate(const SpecState& st, const PartyRec& S,
                       const PartyRec& O, bool held) {
    try {
      if (hook_) hook_(st.spec, S.party, O.party);
      return EvaluatePair(st, S, O, held);
    } catch (const std::exception& e) {
      throw KernelFailure(FailureText(st, S, O, held, e.what()));
    }
  }

  // The fact rule on one pair (reads the world only once its caches hold
  // the pair's geometry, so the pool's threads may call it).
  TestOutcome EvaluatePair(const SpecState& st, const PartyRec& S,
                           const PartyRec& O, bool held) const {
    return EvaluateFact(st.spec, MakeOperand(world_, S.party, st.spec.subject),
                        MakeOperand(world_, O.party, st.spec.object), held);
  }

  std::string FailureText(const SpecState& st, const PartyRec& S,
                          const PartyRec& O, bool held,
                          const std::string& what) const {
    return "relation " + Quote(st.spec.name) + " (" + ToString(st.spec.test) +
           "), subject " + Quote(S.name) + " (" +
           ToString(st.spec.subject.geometry) + ", " +
           PoseText(world_.world_pose(S.party.instance)) + "), object " +
           Quote(O.name) + " (" + ToString(st.spec.object.geometry) + ", " +
           PoseText(world_.world_pose(O.party.instance)) + "), held " +
           (held ? "yes" : "no") + ": " + what;
  }

  void ProcessSubjects(SpecState& st) {
    Side& objects = st.object;
    for (uint32_t s : st.dirty_subjects) {
      const PartyRec& X = st.subject.parties[s];
      const uint32_t stamp = ++stamp_;
      candidates_.clear();
      if (st.cull == Cull::kNone) {
        for (uint32_t o = 0; o < objects.parties.size(); ++o) {
          if (objects.parties[o].alive) candidates_.push_back(o);
        }
      } else {
        ++counters_.bvh_queries;
        objects.bvh.Query(X.box,
                          [&](uint32_t o) { candidates_.push_back(o); });
        candidates_.insert(candidates_.end(), objects.unbounded.begin(),
                           objects.unbounded.end());
      }
      const InstanceId xi = X.party.instance;
      for (uint32_t o : candidates_) {
        PartyRec& O = objects.parties[o];
        O.seen = stamp;
        if (O.party.instance == xi) continue;
        ++counters_.candidate_pairs;
        AddJob(st, s, o);
      }
      for (uint32_t o : st.facts.objects_of(s)) {
        if (objects.parties[o].seen != stamp) erase_.emplace_back(s, o);
      }
      if (jobs_.size() >= kRoundJobs) RunJobs(st);
    }
    RunJobs(st);
  }

  void ProcessObjects(SpecState& st) {
    Side& subjects = st.subject;
    // Every live subject dirty (a fresh spec, the initial grounding): their
    // pass tested every pair already.
    size_t live_dirty = 0;
    for (uint32_t s : st.dirty_subjects) live_dirty += subjects.parties[s].alive;
    if (live_dirty == subjects.num_live) return;
    for (uint32_t o : st.dirty_objects) {
      const PartyRec& Y = st.object.parties[o];
      const uint32_t stamp = ++stamp_;
      candidates_.clear();
      auto add = [&](uint32_t s) {
        PartyRec& S = subjects.parties[s];
        if (S.seen == stamp) return;
        S.seen = stamp;
        candidates_.push_back(s);
      };
      if (st.cull == Cull::kNone || Y.unbounded) {
        for (uint32_t s = 0; s < subjects.parties.size(); ++s) {
          if (subjects.parties[s].alive) add(s);
        }
      } else {
        ++counters_.bvh_queries;
        subjects.bvh.Query(Y.box, add);
        for (uint32_t s : subjects.unbounded) add(s);
        for (uint32_t s : st.facts.subjects_of(o)) add(s);
      }
      const InstanceId yi = Y.party.instance;
      for (uint32_t s : candidates_) {
        const PartyRec& S = subjects.parties[s];
        if (S.dirty_epoch == epoch_ || S.party.instance == yi) continue;
        ++counters_.candidate_pairs;
        AddJob(st, s, o);
      }
      if (jobs_.size() >= kRoundJobs) RunJobs(st);
    }
    RunJobs(st);
  }

  // ---- Re-grounding -----------------------------------------------------

  void Reground() {
    // 1. Removed specs: their facts go (the states stay in graveyard_ until
    // the batch commits).
    for (const std::string& name : removed_specs_) {
      for (auto it = specs_.begin(); it != specs_.end(); ++it) {
        if ((*it)->spec.name != name) continue;
        SpecState& st = **it;
        st.facts.ForEach([&](uint32_t s, uint32_t o, const FactData& d) {
          Emit(st, '-', s, o, d);
        });
        graveyard_.push_back(std::move(*it));
        specs_.erase(it);
        may_collide_ = true;
        break;
      }
    }
    for (auto& st : specs_) st->fresh = false;
    // 2. Removed instances.
    for (InstanceId id : removed_) {
      InstRec& rec = Rec(id);
      if (!rec.alive || rec.id != id) continue;
      for (auto& st : specs_) {
        RemoveInstanceParties(*st, st->subject, id.index());
        RemoveInstanceParties(*st, st->object, id.index());
      }
      rec.alive = false;
      may_collide_ = true;
    }
    // 3. Added instances: records and parties of the existing specs.
    for (InstanceId id : added_) {
      if (!world_.contains(id)) continue;
      CreateInstRec(id);
      ++counters_.instances_touched;
      for (auto& st : specs_) {
        AddParties(*st, st->subject, st->spec.subject, id);
        AddParties(*st, st->object, st->spec.object, id);
      }
    }
    // 4. Added specs: every instance is a new party.
    for (auto& [desc, spec] : pending_specs_) {
      AddSpec(desc, std::move(spec));
    }
    // 5. Touched instances: parties whose geometry version moved.
    for (InstanceId id : touched_) {
      InstRec& rec = Rec(id);
      if (!rec.alive || rec.id != id || !world_.contains(id)) continue;
      ++counters_.instances_touched;
      const uint64_t v = world_.geometry_version(id);
      rec.whole_dirty = v != rec.whole_version;
      if (!rec.whole_dirty) continue;  // no frame of it moved
      rec.whole_version = v;
      const auto& lf = world_.instance(id).link_frames();
      for (size_t l = 0; l < lf.size(); ++l) {
        const uint64_t lv = world_.frame_tree().world_version(lf[l]);
        rec.link_dirty[l] = lv != rec.link_versions[l];
        rec.link_versions[l] = lv;
      }
      for (auto& st : specs_) {
        if (st->fresh) continue;
        for (Side* side : {&st->subject, &st->object}) {
          for (uint32_t slot : side->of(id.index())) {
            const PartyRec& p = side->parties[slot];
            if (p.party.link < 0 || rec.link_dirty[p.party.link]) {
              MarkDirty(*st, *side, slot);
            }
          }
        }
      }
    }
    // 6. Boxes, then the pairs of dirty parties.
    GroundDirty();
    // 7. bind.
    if (!bind_subjects_.empty()) Rebind();
  }

  // Refreshes the boxes of the dirty parties and tests their pairs.
  void GroundDirty() {
    for (auto& stp : specs_) {
      SpecState& st = *stp;
      for (uint32_t s : st.dirty_subjects) RefreshBox(st, st.subject, s);
      for (uint32_t o : st.dirty_objects) RefreshBox(st, st.object, o);
      counters_.parties_refreshed += static_cast<int>(
          st.dirty_subjects.size() + st.dirty_objects.size());
      ProcessSubjects(st);
      ProcessObjects(st);
      st.dirty_subjects.clear();
      st.dirty_objects.clear();
      st.fresh = false;
    }
  }

  // Nets out lines of one (rel, subject, object), sorts, and counts.
  void FinishChanges() {
    if (may_collide_ && !pending_.empty()) NetChanges();
    std::sort(pending_.begin(), pending_.end(),
              [](const PendingChange& a, const PendingChange& b) {
                return ChangeLineLess(a.line, b.line);
              });
    counters_.facts_added = counters_.facts_removed = 0;
    counters_.facts_changed = 0;
    for (const PendingChange& p : pending_) {
      ++(p.line.op == '+'   ? counters_.facts_added
         : p.line.op == '-' ? counters_.facts_removed
                            : counters_.facts_changed);
    }
    // Slots freed by this batch (all its rounds) become reusable.
    for (auto& st : specs_) {
      for (Side* side : {&st->subject, &st->object}) {
        side->free.insert(side->free.end(), side->freed.begin(),
                          side->freed.end());
        side->freed.clear();
      }
    }
  }

  // The lines of one (rel, subject, object) in emission order — a fact
  // removed and re-added (an instance or spec removed and re-added, a class
  // membership lost in one round and regained in the next), added and
  // removed — become the one line from its state before the batch to its
  // state after: `+`, `-`, `~` or nothing.
  void NetChanges() {
    auto key = [](const PendingChange& p) {
      return std::tie(p.line.rel, p.line.subject, p.line.object);
    };
    std::stable_sort(pending_.begin(), pending_.end(),
                     [&](const PendingChange& a, const PendingChange& b) {
                       return key(a) < key(b);
                     });
    std::vector<PendingChange> out;
    out.reserve(pending_.size());
    for (size_t i = 0; i < pending_.size();) {
      size_t j = i + 1;
      while (j < pending_.size() && key(pending_[j]) == key(pending_[i])) ++j;
      if (j == i + 1) {
        out.push_back(std::move(pending_[i]));
      } else if (std::optional<PendingChange> net =
                     NetOne(pending_[i], pending_[j - 1])) {
        out.push_back(std::move(*net));
      }
      i = j;
    }
    pending_ = std::move(out);
  }

  // The net line of a fact's first and last line in a batch, if any.
  std::optional<PendingChange> NetOne(PendingChange& first,
                                      PendingChange& last) {
    const bool before = first.line.op != '+';
    const bool after = last.line.op != '-';
    if (!before) {
      if (!after) return std::nullopt;
      last.line.op = '+';
      return std::move(last);
    }
    if (!after) return std::move(last);
    FactData* f = last.spec->facts.Find(last.s, last.o);
    SEMAP_DEMAND(f != nullptr);
    JournalFact(*last.spec, last.s, last.o, f);  // `reported` changes below
    last.line.value = f->value;
    last.line.label = f->label;
    if (first.line.op == '~') {  // a change was reported this batch
      last.line.op = '~';
      f->reported = f->value;
      return std::move(last);
    }
    // Removed, then added: a `~` when the label changed or the value moved
    // by the spec's threshold since it was last reported.
    const std::optional<double>& threshold = last.spec->spec.threshold;
    bool changed = f->label != first.old_label;
    if (threshold && f->value && first.old_reported &&
        *f->value != *first.old_reported &&
        std::abs(*f->value - *first.old_reported) >= *threshold) {
      changed = true;
    }
    if (!changed) {
      f->reported = first.old_reported;
      return std::nullopt;
    }
    last.line.op = '~';
    f->reported = f->value;
    return std::move(last);
  }

  void Rebind() {
    if (resuming_) {  // the resumed world is bound as it was
      bind_subjects_.clear();
      return;
    }
    std::sort(bind_subjects_.begin(), bind_subjects_.end());
    bind_subjects_.erase(
        std::unique(bind_subjects_.begin(), bind_subjects_.end()),
        bind_subjects_.end());
    const FrameTree& tree = world_.frame_tree();
    for (const Party& p : bind_subjects_) {
      if (p.link >= 0 || !world_.contains(p.instance)) continue;
      const FrameId self = world_.instance(p.instance).frame();
      FrameId target = tree.root();
      bool found = false;
      for (const auto& st : specs_) {
        if (!st->spec.bind) continue;
        const PartyRec* best = nullptr;
        for (uint32_t s : st->subject.of(p.instance.index())) {
          if (st->subject.parties[s].party.link >= 0) continue;
          for (uint32_t o : st->facts.objects_of(s)) {
            const PartyRec& O = st->object.parties[o];
            if (best == nullptr || O.name < best->name) best = &O;
          }
        }
        if (best != nullptr) {
          target = best->frame;
          found = true;
          break;
        }
      }
      (void)found;
      if (tree.parent(self) == target) continue;
      if (target == self || tree.IsAncestor(self, target)) continue;
      JournalParent(self);
      auto ok = world_.Reparent(self, target, KeepPose::kWorld);
      SEMAP_DEMAND(ok.has_value());
      ++counters_.rebinds;
    }
  }

  World world_;
  // A batch prepared and not yet committed or aborted (Engine::Prepare).
  bool prepared_open_ = false;
  // Init of a resumed engine: no `bind` reparents (the world has them).
  bool resuming_ = false;
  uint64_t prepared_seq_ = 0;
  BatchCounters counters_before_;
  std::vector<std::unique_ptr<SpecState>> specs_;
  std::vector<InstRec> insts_;
  static constexpr size_t kMaxRounds = 64;
  uint64_t seq_ = 0;
  bool may_collide_ = false;  // lines of one fact may need netting
  std::vector<ChangeLine> round_values_;
  uint32_t epoch_ = 0;
  uint32_t stamp_ = 0;
  BatchCounters counters_;
  Prepared prepared_;
  EvaluationHook hook_;

  // The undo journal of the batch being applied (Apply only).
  bool journal_ = false;
  std::vector<WorldUndo> world_undo_;
  std::vector<std::pair<std::string, Transform>> world_pose_undo_;
  std::vector<FactUndo> fact_undo_;
  std::vector<SpecState*> specs_before_;
  std::vector<std::unique_ptr<SpecState>> graveyard_;

  // Per batch.
  std::vector<InstanceId> touched_;
  std::vector<InstanceId> added_;
  std::vector<InstanceId> removed_;
  std::vector<std::pair<RelationSpecDesc, RelationSpec>> pending_specs_;
  std::vector<std::string> removed_specs_;
  std::vector<PendingChange> pending_;
  std::vector<Party> bind_subjects_;
  std::vector<uint32_t> candidates_;
  std::vector<uint32_t> scratch_;
  // The narrow phase's current round (RunJobs).
  std::vector<PairJob> jobs_;
  std::vector<TestOutcome> outcomes_;
  std::vector<std::pair<uint32_t, uint32_t>> erase_;
  int threads_ = WorkerPool::DefaultThreads();
  mutable std::unique_ptr<WorkerPool> pool_;  // made on first parallel pass
};

// ---------------------------------------------------------------------------

Engine::Engine(World world, const std::vector<RelationSpecDesc>& specs)
    : impl_(std::make_unique<Impl>(std::move(world))) {
  impl_->Init(specs, RoundHook());
}

Engine::Engine(World world, const std::vector<RelationSpecDesc>& specs,
               const RoundHook& hook)
    : impl_(std::make_unique<Impl>(std::move(world))) {
  impl_->Init(specs, hook);
}

Engine::Engine(World world, const std::vector<RelationSpecDesc>& specs,
               const RoundHook& hook, const ResumePoint& resume)
    : impl_(std::make_unique<Impl>(std::move(world))) {
  impl_->Init(specs, hook, resume);
}

ResumePoint Engine::Checkpoint() const {
  SEMAP_DEMAND(!impl_->prepared());
  return impl_->Checkpoint();
}

std::vector<RelationSpecDesc> Engine::spec_descs() const {
  return impl_->spec_descs();
}

Engine::Engine(Engine&&) noexcept = default;
Engine& Engine::operator=(Engine&&) noexcept = default;
Engine::~Engine() = default;

ChangeSet Engine::InitialGrounding() const { return impl_->InitialGrounding(); }

Expected<ChangeSet> Engine::Apply(const UpdateBatch& batch,
                                  const RoundHook& hook) {
  return impl_->Apply(batch, hook);
}

Expected<ChangeSet> Engine::Prepare(const UpdateBatch& batch,
                                    const RoundHook& hook) {
  return impl_->Prepare(batch, hook);
}

void Engine::Commit() { impl_->Commit(); }
void Engine::Abort() { impl_->Abort(); }
bool Engine::prepared() const { return impl_->prepared(); }

void Engine::SetEvaluationHookForTesting(EvaluationHook hook) {
  impl_->SetEvaluationHook(std::move(hook));
}

Expected<std::vector<PairFact>> Engine::Facts(const std::string& spec) const {
  if (impl_->Find(spec) == nullptr) {
    std::string known;
    for (const std::string& name : impl_->spec_names()) {
      known += (known.empty() ? "" : ", ") + Quote(name);
    }
    return ErrorInfo{ErrorCode::kUnknownRelation, "Engine::Facts",
                     "no relation named " + Quote(spec) +
                         (known.empty() ? std::string(" (there are none)")
                                        : " (relations: " + known + ")")};
  }
  return impl_->Facts(spec);
}

const RelationSpec* Engine::FindSpec(const std::string& name) const {
  const SpecState* st = impl_->Find(name);
  return st == nullptr ? nullptr : &st->spec;
}

bool Engine::WatchValues(const std::string& spec) {
  return impl_->WatchValues(spec);
}

std::vector<std::string> Engine::spec_names() const {
  return impl_->spec_names();
}

size_t Engine::num_facts() const { return impl_->num_facts(); }

const World& Engine::world() const { return impl_->world(); }
uint64_t Engine::seq() const { return impl_->seq(); }
const BatchCounters& Engine::last_counters() const {
  return impl_->counters();
}

}  // namespace semap::incremental
