// SPDX-License-Identifier: Apache-2.0
// The incremental evaluator. Each internal relation keeps its current tuples
// plus, during a batch, the net tuples added and removed. Commit() walks the
// components in order; each one runs DRed: over-delete what lost a
// derivation (joins against old ∪ new), drop it, rederive the over-deleted
// facts that still have a derivation (one goal-directed query each), then
// insert semi-naively from the additions. Aggregates are maintained per group
// from their solution relation's delta. See docs/rules.md, "Incremental
// evaluation".
#include "rules/evaluator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "core/common/error.h"
#include "rules/program_internal.h"
#include "rules/tuple_store_internal.h"

namespace semap::rules {

using internal::AggKind;
using internal::Aggregate;
using internal::ArgOp;
using internal::CmpOp;
using internal::CompiledProgram;
using internal::Component;
using internal::IRule;
using internal::kMaxVars;
using internal::kNone;
using internal::Literal;
using internal::LitKind;
using internal::Operand;
using internal::Plan;
using internal::RelKind;
using internal::Step;
using internal::Tuple;
using internal::TupleStore;
using internal::Val;

namespace {

enum class Mode { kUnion, kNew };

// While `fresh` (the relation was empty when the batch began) every tuple of
// `cur` was added in this batch and none was removed, so `added` is `cur`
// itself and is not stored twice (the initial evaluation).
struct Rel {
  TupleStore cur, added, removed;
  bool dirty = false;
  bool fresh = true;
  const TupleStore& Added() const { return fresh ? cur : added; }
  bool Changed() const {
    return fresh ? !cur.empty() : !added.empty() || !removed.empty();
  }
};

struct AggGroup {
  int64_t count = 0;
  std::map<double, int> values;
};

struct AggState {
  std::unordered_map<Tuple, AggGroup, internal::TupleHash> groups;
  std::unordered_map<Tuple, Val, internal::TupleHash> old;  // changed groups
  std::vector<Tuple> changed;
  bool dirty = false;
};

struct Trigger {
  int rel_or_agg;
  int rule;
  int lit;
};

uint64_t PairKey(uint32_t s, uint32_t o) {
  return (static_cast<uint64_t>(s) << 32) | o;
}

}  // namespace

class Evaluator::Impl {
 public:
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  Impl(Impl&&) = delete;
  Impl& operator=(Impl&&) = delete;
  ~Impl() = default;

  explicit Impl(Program program)
      : program_(std::move(program)), p_(program_.compiled()) {
    for (const std::string& s : p_.symbols) Intern(s);
    rels_.resize(p_.rels.size());
    for (size_t i = 0; i < p_.rels.size(); ++i) {
      const auto& info = p_.rels[i];
      rels_[i].cur.Configure(info.arity, info.masks);
      rels_[i].removed.Configure(info.arity, info.masks);
      rels_[i].added.Configure(info.arity, {});
    }
    aggs_.resize(p_.aggs.size());
    for (size_t i = 0; i < p_.schema.relations.size(); ++i) {
      const std::string& name = p_.schema.relations[i];
      base_index_[name] = static_cast<int>(i);
    }
    base_facts_.resize(p_.schema.relations.size());
    base2_of_.assign(p_.schema.relations.size(), -1);
    base3_of_.assign(p_.schema.relations.size(), -1);
    for (const auto& [name, rel] : p_.base2)
      base2_of_[base_index_.at(name)] = rel;
    for (const auto& [name, rel] : p_.base3)
      base3_of_[base_index_.at(name)] = rel;
    int nc = static_cast<int>(p_.components.size());
    pos_lower_.resize(nc);
    neg_lower_.resize(nc);
    agg_lower_.resize(nc);
    pos_self_.resize(p_.rels.size());
    for (int c = 0; c < nc; ++c) {
      for (int ri : p_.components[c].rules) {
        const IRule& r = p_.rules[ri];
        for (size_t li = 0; li < r.body.size(); ++li) {
          const Literal& l = r.body[li];
          int lit = static_cast<int>(li);
          if (l.kind == LitKind::kPos) {
            if (p_.rels[l.rel].component == c) {
              pos_self_[l.rel].push_back({l.rel, ri, lit});
            } else {
              pos_lower_[c].push_back({l.rel, ri, lit});
            }
          } else if (l.kind == LitKind::kNeg) {
            neg_lower_[c].push_back({l.rel, ri, lit});
          } else if (l.kind == LitKind::kAgg) {
            agg_lower_[c].push_back({l.agg, ri, lit});
          }
        }
      }
    }
  }

  // ------------------------------------------------------------ symbols --
  Val Intern(const std::string& s) {
    auto it = sym_.find(s);
    if (it != sym_.end()) return internal::SymVal(it->second);
    uint32_t id = static_cast<uint32_t>(names_.size());
    names_.push_back(s);
    sym_.emplace(s, id);
    return internal::SymVal(id);
  }
  std::optional<Val> Find(const std::string& s) const {
    auto it = sym_.find(s);
    if (it == sym_.end()) return std::nullopt;
    return internal::SymVal(it->second);
  }
  const std::string& Name(Val v) const { return names_[internal::SymId(v)]; }

  std::string Show(Val v) const {
    if (internal::IsSym(v)) return Name(v);
    if (v == kNone) return "none";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", internal::NumOf(v));
    return buf;
  }

  Value ToValue(Val v) const {
    if (internal::IsSym(v)) return Name(v);
    if (v == kNone) return std::monostate{};
    return internal::NumOf(v);
  }

  // ------------------------------------------------------------- deltas --
  static void NetInsert(Rel& r, const Tuple& t) {
    if (r.cur.Insert(t)) {
      if (!r.fresh && !r.removed.Erase(t)) r.added.Insert(t);
      r.dirty = true;
    }
  }
  static void NetErase(Rel& r, const Tuple& t) {
    if (r.cur.Erase(t)) {
      if (!r.fresh && !r.added.Erase(t)) r.removed.Insert(t);
      r.dirty = true;
    }
  }

  // -------------------------------------------------------------- input --
  const std::vector<int>& ClassRelsOf(const std::string& base_class) {
    auto it = class_rels_.find(base_class);
    if (it != class_rels_.end()) return it->second;
    std::vector<int> v;
    for (const auto& [c, rel] : p_.class_base) {
      if (p_.IsSubclass(base_class, c)) v.push_back(rel);
    }
    return class_rels_[base_class] = v;
  }

  void AddInstance(const std::string& name, const std::string& base_class) {
    if (!p_.schema.taxonomy.count(base_class)) {
      throw Error(ErrorCode::kUnknownClass, name,
                  "instance `" + name + "` has class `" + base_class +
                      "`, which is not in the taxonomy");
    }
    Val x = Intern(name);
    if (instances_.count(x)) {
      throw Error(ErrorCode::kDuplicateName, name,
                  "instance `" + name + "` already exists");
    }
    instances_[x] = base_class;
    Tuple t;
    t[0] = x;
    for (int rel : ClassRelsOf(base_class)) NetInsert(rels_[rel], t);
  }

  std::optional<std::string> BaseClass(const std::string& name) const {
    auto x = Find(name);
    auto it = x ? instances_.find(*x) : instances_.end();
    if (it == instances_.end()) return std::nullopt;
    return it->second;
  }

  void RemoveInstance(const std::string& name) {
    auto x = Find(name);
    auto it = x ? instances_.find(*x) : instances_.end();
    if (it == instances_.end()) {
      throw Error(ErrorCode::kUnknownInstance, name,
                  "instance `" + name + "` does not exist");
    }
    Tuple t;
    t[0] = *x;
    for (int rel : ClassRelsOf(it->second)) NetErase(rels_[rel], t);
    instances_.erase(it);
  }

  Val Encode(const Value& v, const BaseChange& c) {
    if (std::holds_alternative<double>(v)) {
      double d = std::get<double>(v);
      if (!std::isfinite(d)) {
        throw Error(ErrorCode::kNotANumber, c.rel,
                    "fact " + c.rel + "(" + c.subject + ", " + c.object +
                        ") has a value that is not finite");
      }
      return internal::NumVal(d);
    }
    if (std::holds_alternative<std::string>(v))
      return Intern(std::get<std::string>(v));
    return kNone;
  }

  void Apply(const BaseChange& c) {
    auto bi = base_index_.find(c.rel);
    if (bi == base_index_.end()) {
      throw Error(ErrorCode::kBadValue, c.rel,
                  "`" + c.rel + "` is not a relation of the schema");
    }
    Val value = c.op == BaseChange::kRemove ? kNone : Encode(c.value, c);
    Val s = Intern(c.subject), o = Intern(c.object);
    auto& facts = base_facts_[bi->second];
    uint64_t key = PairKey(internal::SymId(s), internal::SymId(o));
    auto it = facts.find(key);
    int r2 = base2_of_[bi->second], r3 = base3_of_[bi->second];
    Tuple t;
    t[0] = s;
    t[1] = o;
    if (c.op == BaseChange::kRemove) {
      if (it == facts.end()) return;
      if (r2 >= 0) NetErase(rels_[r2], t);
      if (r3 >= 0) {
        t[2] = it->second;
        NetErase(rels_[r3], t);
      }
      facts.erase(it);
      return;
    }
    if (it == facts.end()) {
      facts.emplace(key, value);
      if (r2 >= 0) NetInsert(rels_[r2], t);
      if (r3 >= 0) {
        t[2] = value;
        NetInsert(rels_[r3], t);
      }
      return;
    }
    if (it->second == value) return;
    // A value change touches only the rel(x, y, v) view.
    if (r3 >= 0) {
      t[2] = it->second;
      NetErase(rels_[r3], t);
      t[2] = value;
      NetInsert(rels_[r3], t);
    }
    it->second = value;
  }

  // --------------------------------------------------------------- joins --
  static bool Compare(Val a, CmpOp op, Val b, const Impl& self) {
    if (op == CmpOp::kEq) return a == b;
    if (op == CmpOp::kNe) return a != b;
    int c;
    if (internal::IsNum(a) && internal::IsNum(b)) {
      double x = internal::NumOf(a), y = internal::NumOf(b);
      c = x < y ? -1 : (x > y ? 1 : 0);
    } else if (internal::IsSym(a) && internal::IsSym(b)) {
      c = self.Name(a).compare(self.Name(b));
    } else {
      return false;
    }
    switch (op) {
      case CmpOp::kLt:
        return c < 0;
      case CmpOp::kLe:
        return c <= 0;
      case CmpOp::kGt:
        return c > 0;
      case CmpOp::kGe:
        return c >= 0;
      default:
        return false;
    }
  }

  static Val OperandValue(const Operand& o, const Val* vars) {
    return o.is_var ? vars[o.var] : o.value;
  }

  Val AggValue(int a, const Tuple& g) const {
    const Aggregate& agg = p_.aggs[a];
    auto it = aggs_[a].groups.find(g);
    if (agg.kind == AggKind::kCount) {
      return internal::NumVal(it == aggs_[a].groups.end()
                                  ? 0.0
                                  : static_cast<double>(it->second.count));
    }
    if (it == aggs_[a].groups.end() || it->second.values.empty()) return kNone;
    return internal::NumVal(agg.kind == AggKind::kMin
                                ? it->second.values.begin()->first
                                : it->second.values.rbegin()->first);
  }

  Tuple GroupKey(const Aggregate& agg, const Val* vars) const {
    Tuple g;
    for (int k = 0; k < agg.num_group; ++k) g[k] = vars[agg.group_vars[k]];
    return g;
  }

  template <class Emit>
  bool Run(const IRule& r, const Plan& p, size_t i, Val* vars, Mode mode,
           Emit& emit) const {
    if (i == p.steps.size()) return emit(vars);
    const Step& s = p.steps[i];
    const Literal& l = r.body[s.lit];
    switch (l.kind) {
      case LitKind::kPos: {
        Tuple key;
        for (size_t k = 0; k < s.args.size(); ++k) {
          const auto& a = s.args[k];
          if (a.op == ArgOp::kConst) key[static_cast<int>(k)] = a.value;
          if (a.op == ArgOp::kCheck) key[static_cast<int>(k)] = vars[a.var];
        }
        auto visit = [&](const Tuple& t) {
          for (size_t k = 0; k < s.args.size(); ++k) {
            const auto& a = s.args[k];
            if (a.op == ArgOp::kBind) {
              vars[a.var] = t[static_cast<int>(k)];
            } else if (a.op == ArgOp::kCheckLocal) {
              if (vars[a.var] != t[static_cast<int>(k)]) return false;
            }
          }
          return Run(r, p, i + 1, vars, mode, emit);
        };
        const Rel& rel = rels_[l.rel];
        if (rel.cur.ForEach(s.mask, key, visit)) return true;
        if (mode == Mode::kUnion && !rel.removed.empty() &&
            rel.removed.ForEach(s.mask, key, visit)) {
          return true;
        }
        return false;
      }
      case LitKind::kNeg: {
        if (mode == Mode::kUnion) return Run(r, p, i + 1, vars, mode, emit);
        Tuple key;
        for (size_t k = 0; k < s.args.size(); ++k) {
          const auto& a = s.args[k];
          if (a.op == ArgOp::kConst) key[static_cast<int>(k)] = a.value;
          if (a.op == ArgOp::kCheck) key[static_cast<int>(k)] = vars[a.var];
        }
        bool any = rels_[l.rel].cur.ForEach(s.mask, key,
                                            [](const Tuple&) { return true; });
        if (any) return false;
        return Run(r, p, i + 1, vars, mode, emit);
      }
      case LitKind::kCmp:
        if (!Compare(OperandValue(l.lhs, vars), l.op, OperandValue(l.rhs, vars),
                     *this)) {
          return false;
        }
        return Run(r, p, i + 1, vars, mode, emit);
      case LitKind::kAgg: {
        const Aggregate& agg = p_.aggs[l.agg];
        Tuple g = GroupKey(agg, vars);
        Val values[2];
        int n = 0;
        values[n++] = AggValue(l.agg, g);
        if (mode == Mode::kUnion) {
          const auto& st = aggs_[l.agg];
          if (!st.old.empty()) {
            auto it = st.old.find(g);
            if (it != st.old.end() && it->second != values[0])
              values[n++] = it->second;
          }
        }
        for (int k = 0; k < n; ++k) {
          Val v = values[k];
          if (v == kNone) continue;
          if (agg.result_var >= 0) {
            if (s.mask == 1) {
              vars[agg.result_var] = v;
            } else if (vars[agg.result_var] != v) {
              continue;
            }
          } else if (!Compare(v, agg.op, OperandValue(agg.threshold, vars),
                              *this)) {
            continue;
          }
          if (Run(r, p, i + 1, vars, mode, emit)) return true;
        }
        return false;
      }
    }
    return false;
  }

  // Unifies the trigger literal (step 0 of `p`) with tuple `t` and runs the
  // rest.
  template <class Emit>
  bool RunTrigger(const IRule& r, const Plan& p, const Tuple& t, Mode mode,
                  Emit& emit) const {
    Val vars[kMaxVars];
    const Step& s = p.steps[0];
    const Literal& l = r.body[s.lit];
    if (l.kind == LitKind::kAgg) {
      const Aggregate& agg = p_.aggs[l.agg];
      for (int k = 0; k < agg.num_group; ++k) vars[agg.group_vars[k]] = t[k];
    } else {
      for (size_t k = 0; k < s.args.size(); ++k) {
        const auto& a = s.args[k];
        Val x = t[static_cast<int>(k)];
        switch (a.op) {
          case ArgOp::kConst:
            if (x != a.value) return false;
            break;
          case ArgOp::kBind:
            vars[a.var] = x;
            break;
          case ArgOp::kCheckLocal:
          case ArgOp::kCheck:
            if (vars[a.var] != x) return false;
            break;
          case ArgOp::kAnon:
            break;
        }
      }
    }
    return Run(r, p, 1, vars, mode, emit);
  }

  Tuple HeadTuple(const IRule& r, const Val* vars) const {
    Tuple h;
    for (size_t k = 0; k < r.head.size(); ++k) {
      h[static_cast<int>(k)] = OperandValue(r.head[k], vars);
    }
    return h;
  }

  // Binds the head of `r` to `t`; false if constants or repeats disagree.
  static bool BindHead(const IRule& r, const Tuple& t, Val* vars) {
    bool set[kMaxVars] = {};
    for (size_t k = 0; k < r.head.size(); ++k) {
      const Operand& o = r.head[k];
      Val x = t[static_cast<int>(k)];
      if (!o.is_var) {
        if (o.value != x) return false;
      } else if (set[o.var]) {
        if (vars[o.var] != x) return false;
      } else {
        vars[o.var] = x;
        set[o.var] = true;
      }
    }
    return true;
  }

  bool HasDerivation(int rel, const Tuple& t) const {
    for (int ri : p_.rels[rel].head_rules) {
      const IRule& r = p_.rules[ri];
      Val vars[kMaxVars];
      if (!BindHead(r, t, vars)) continue;
      auto stop = [](const Val*) { return true; };
      if (Run(r, r.head_plan, 0, vars, Mode::kNew, stop)) return true;
    }
    return false;
  }

  // ----------------------------------------------------------- commit --
  bool Dirty(const Component& c) const {
    for (int rel : c.input_rels) {
      if (rels_[rel].dirty) return true;
    }
    for (int a : c.input_aggs) {
      if (aggs_[a].dirty) return true;
    }
    return false;
  }

  void ProcessComponent(int cid) {
    const Component& c = p_.components[cid];
    std::vector<std::pair<int, Tuple>> found;
    std::vector<std::pair<int, Tuple>> work;

    // First evaluation: the component is empty and all of its input is new,
    // so each rule runs once from scratch instead of once per input literal.
    if (AllFresh(c)) {
      EvaluateFresh(c);
      return;
    }
    // 1. Over-delete: facts with a derivation (in old ∪ new) that uses a
    // removed tuple, a tuple added under a negation, or a changed group.
    auto flush_delete = [&]() {
      for (auto& [rel, h] : found) {
        Rel& R = rels_[rel];
        if (R.cur.Erase(h)) {
          R.removed.Insert(h);
          work.push_back({rel, h});
        }
      }
      found.clear();
    };
    auto for_triggers = [&](const std::vector<Trigger>& triggers,
                            bool from_removed, Mode mode, auto&& on_fact,
                            auto&& flush) {
      for (const Trigger& tr : triggers) {
        const Rel& in = rels_[tr.rel_or_agg];
        if (!in.dirty) continue;
        const TupleStore& src = from_removed ? in.removed : in.Added();
        if (src.empty()) continue;
        const IRule& r = p_.rules[tr.rule];
        auto emit = [&](const Val* vars) {
          on_fact(r.head_rel, HeadTuple(r, vars));
          return false;
        };
        src.ForAll([&](const Tuple& t) {
          RunTrigger(r, r.trigger_plans[tr.lit], t, mode, emit);
          return false;
        });
        flush();
      }
    };
    auto for_aggs = [&](Mode mode, auto&& on_fact, auto&& flush) {
      for (const Trigger& tr : agg_lower_[cid]) {
        const AggState& st = aggs_[tr.rel_or_agg];
        if (!st.dirty) continue;
        const IRule& r = p_.rules[tr.rule];
        auto emit = [&](const Val* vars) {
          on_fact(r.head_rel, HeadTuple(r, vars));
          return false;
        };
        for (const Tuple& g : st.changed)
          RunTrigger(r, r.trigger_plans[tr.lit], g, mode, emit);
        flush();
      }
    };
    auto on_delete = [&](int rel, const Tuple& h) {
      if (rels_[rel].cur.Contains(h)) found.push_back({rel, h});
    };
    for_triggers(pos_lower_[cid], true, Mode::kUnion, on_delete, flush_delete);
    for_triggers(neg_lower_[cid], false, Mode::kUnion, on_delete, flush_delete);
    for_aggs(Mode::kUnion, on_delete, flush_delete);
    for (size_t w = 0; w < work.size(); ++w) {
      int rel = work[w].first;
      Tuple t = work[w].second;
      for (const Trigger& tr : pos_self_[rel]) {
        const IRule& r = p_.rules[tr.rule];
        auto emit = [&](const Val* vars) {
          on_delete(r.head_rel, HeadTuple(r, vars));
          return false;
        };
        RunTrigger(r, r.trigger_plans[tr.lit], t, Mode::kUnion, emit);
      }
      flush_delete();
    }

    // 2. Rederive the over-deleted facts that still have a derivation.
    std::vector<std::pair<int, Tuple>> pending;
    for (const auto& [rel, t] : work) {
      if (HasDerivation(rel, t)) pending.push_back({rel, t});
    }

    // 3. Insert semi-naively.
    std::vector<std::pair<int, Tuple>> fresh;
    auto flush_insert = [&]() {
      for (auto& [rel, h] : pending) {
        Rel& R = rels_[rel];
        if (R.cur.Insert(h)) {
          if (!R.fresh && !R.removed.Erase(h)) R.added.Insert(h);
          fresh.push_back({rel, h});
        }
      }
      pending.clear();
    };
    auto on_insert = [&](int rel, const Tuple& h) {
      if (!rels_[rel].cur.Contains(h)) pending.push_back({rel, h});
    };
    flush_insert();
    for_triggers(pos_lower_[cid], false, Mode::kNew, on_insert, flush_insert);
    for_triggers(neg_lower_[cid], true, Mode::kNew, on_insert, flush_insert);
    for_aggs(Mode::kNew, on_insert, flush_insert);
    if (c.recursive) {
      for (size_t w = 0; w < fresh.size(); ++w) {
        int rel = fresh[w].first;
        Tuple t = fresh[w].second;
        for (const Trigger& tr : pos_self_[rel]) {
          const IRule& r = p_.rules[tr.rule];
          auto emit = [&](const Val* vars) {
            on_insert(r.head_rel, HeadTuple(r, vars));
            return false;
          };
          RunTrigger(r, r.trigger_plans[tr.lit], t, Mode::kNew, emit);
        }
        flush_insert();
      }
    }
    MarkChanged(c);
  }

  // Marks the component's relations that changed in this batch (touched_)
  // and brings the aggregates over them up to date.
  void MarkChanged(const Component& c) {
    for (int rel : c.rels) {
      Rel& R = rels_[rel];
      R.dirty = R.Changed();
      if (R.dirty) touched_.push_back(rel);
      const auto& info = p_.rels[rel];
      if (info.kind == RelKind::kSol && R.dirty) UpdateAggregate(info.agg, R);
    }
  }

  bool AllFresh(const Component& c) const {
    for (int rel : c.rels) {
      if (!rels_[rel].fresh || !rels_[rel].cur.empty()) return false;
    }
    for (int rel : c.input_rels) {
      if (!rels_[rel].fresh) return false;
    }
    for (int a : c.input_aggs) {
      if (!rels_[p_.aggs[a].sol_rel].fresh) return false;
    }
    return true;
  }

  void EvaluateFresh(const Component& c) {
    std::vector<std::pair<int, Tuple>> pending, work;
    auto flush = [&]() {
      for (auto& [rel, h] : pending) {
        if (rels_[rel].cur.Insert(h)) work.push_back({rel, h});
      }
      pending.clear();
    };
    for (int ri : c.rules) {
      const IRule& r = p_.rules[ri];
      Val vars[kMaxVars];
      auto emit = [&](const Val* vs) {
        Tuple h = HeadTuple(r, vs);
        if (!rels_[r.head_rel].cur.Contains(h))
          pending.push_back({r.head_rel, h});
        return false;
      };
      Run(r, r.full_plan, 0, vars, Mode::kNew, emit);
      flush();
    }
    if (c.recursive) {
      for (size_t w = 0; w < work.size(); ++w) {
        int rel = work[w].first;
        Tuple t = work[w].second;
        for (const Trigger& tr : pos_self_[rel]) {
          const IRule& r = p_.rules[tr.rule];
          auto emit = [&](const Val* vs) {
            Tuple h = HeadTuple(r, vs);
            if (!rels_[r.head_rel].cur.Contains(h))
              pending.push_back({r.head_rel, h});
            return false;
          };
          RunTrigger(r, r.trigger_plans[tr.lit], t, Mode::kNew, emit);
        }
        flush();
      }
    }
    MarkChanged(c);
  }

  void UpdateAggregate(int a, const Rel& sol) {
    const Aggregate& agg = p_.aggs[a];
    AggState& st = aggs_[a];
    auto group_of = [&](const Tuple& t) {
      Tuple g;
      for (int k = 0; k < agg.num_group; ++k) g[k] = t[k];
      return g;
    };
    auto touch = [&](const Tuple& g) {
      if (!st.old.count(g)) st.old.emplace(g, AggValue(a, g));
    };
    sol.removed.ForAll([&](const Tuple& t) {
      Tuple g = group_of(t);
      touch(g);
      auto it = st.groups.find(g);
      SEMAP_DEMAND(it != st.groups.end());
      --it->second.count;
      if (agg.value_col >= 0 && internal::IsNum(t[agg.value_col])) {
        auto v = it->second.values.find(internal::NumOf(t[agg.value_col]));
        if (--v->second == 0) it->second.values.erase(v);
      }
      if (it->second.count == 0) st.groups.erase(it);
      return false;
    });
    sol.Added().ForAll([&](const Tuple& t) {
      Tuple g = group_of(t);
      touch(g);
      AggGroup& grp = st.groups[g];
      ++grp.count;
      if (agg.value_col >= 0 && internal::IsNum(t[agg.value_col])) {
        ++grp.values[internal::NumOf(t[agg.value_col])];
      }
      return false;
    });
    for (auto it = st.old.begin(); it != st.old.end();) {
      if (AggValue(a, it->first) == it->second) {
        it = st.old.erase(it);
      } else {
        st.changed.push_back(it->first);
        ++it;
      }
    }
    st.dirty = !st.changed.empty();
    if (st.dirty) touched_aggs_.push_back(a);
  }

  std::vector<DerivedChange> Commit() {
    for (size_t rel = 0; rel < rels_.size(); ++rel) {
      if (rels_[rel].dirty) touched_.push_back(static_cast<int>(rel));
    }
    for (size_t c = 0; c < p_.components.size(); ++c) {
      if (Dirty(p_.components[c])) ProcessComponent(static_cast<int>(c));
    }
    std::vector<DerivedChange> out;
    for (int rel : touched_) {
      const auto& info = p_.rels[rel];
      Rel& R = rels_[rel];
      if (info.kind == RelKind::kDerived && R.dirty) {
        auto add = [&](char op, const Tuple& t) {
          DerivedChange d;
          d.op = op;
          d.rel = info.name;
          d.subject = Show(t[0]);
          if (info.arity == 2) d.object = Show(t[1]);
          out.push_back(std::move(d));
          return false;
        };
        R.Added().ForAll([&](const Tuple& t) { return add('+', t); });
        R.removed.ForAll([&](const Tuple& t) { return add('-', t); });
      }
      R.added.Clear();
      R.removed.Clear();
      R.dirty = false;
      R.fresh = R.cur.empty();
    }
    touched_.clear();
    for (int a : touched_aggs_) {
      aggs_[a].changed.clear();
      aggs_[a].old.clear();
      aggs_[a].dirty = false;
    }
    touched_aggs_.clear();
    std::sort(out.begin(), out.end(),
              [](const DerivedChange& x, const DerivedChange& y) {
                return std::tie(x.op, x.rel, x.subject, x.object) <
                       std::tie(y.op, y.rel, y.subject, y.object);
              });
    return out;
  }

  // ------------------------------------------------------------ queries --
  bool IsA(const std::string& instance, const std::string& cls) const {
    auto x = Find(instance);
    if (!x) return false;
    auto it = instances_.find(*x);
    if (it != instances_.end() && p_.IsSubclass(it->second, cls)) return true;
    Tuple t;
    t[0] = *x;
    for (const auto& [name, rel] : p_.derived) {
      if (p_.rels[rel].arity == 1 && p_.IsSubclass(name, cls) &&
          rels_[rel].cur.Contains(t)) {
        return true;
      }
    }
    return false;
  }

  bool IsClassName(const std::string& pred) const {
    if (p_.schema.taxonomy.count(pred)) return true;
    auto d = p_.derived.find(pred);
    return d != p_.derived.end() && p_.rels[d->second].arity == 1;
  }

  std::optional<Val> BaseValue(const std::string& rel, const std::string& s,
                               const std::string& o) const {
    auto bi = base_index_.find(rel);
    auto sv = Find(s), ov = Find(o);
    if (bi == base_index_.end() || !sv || !ov) return std::nullopt;
    const auto& facts = base_facts_[bi->second];
    auto it = facts.find(PairKey(internal::SymId(*sv), internal::SymId(*ov)));
    if (it == facts.end()) return std::nullopt;
    return it->second;
  }

  bool Holds(const std::string& pred, const std::string& s,
             const std::string& o) const {
    if (IsClassName(pred)) return IsA(s, pred);
    auto d = p_.derived.find(pred);
    if (d != p_.derived.end()) {
      auto sv = Find(s), ov = Find(o);
      if (!sv || !ov) return false;
      Tuple t;
      t[0] = *sv;
      t[1] = *ov;
      return rels_[d->second].cur.Contains(t);
    }
    return BaseValue(pred, s, o).has_value();
  }

  std::vector<std::pair<std::string, std::string>> Facts(
      const std::string& pred) const {
    std::vector<std::pair<std::string, std::string>> out;
    auto d = p_.derived.find(pred);
    if (d == p_.derived.end()) return out;
    int arity = p_.rels[d->second].arity;
    rels_[d->second].cur.ForAll([&](const Tuple& t) {
      out.push_back({Show(t[0]), arity == 2 ? Show(t[1]) : std::string()});
      return false;
    });
    std::sort(out.begin(), out.end());
    return out;
  }

  std::vector<std::string> Members(const std::string& cls) const {
    std::set<std::string> out;
    for (const auto& [x, c] : instances_) {
      if (p_.IsSubclass(c, cls)) out.insert(Name(x));
    }
    for (const auto& [name, rel] : p_.derived) {
      if (p_.rels[rel].arity != 1 || !p_.IsSubclass(name, cls)) continue;
      rels_[rel].cur.ForAll([&](const Tuple& t) {
        out.insert(Show(t[0]));
        return false;
      });
    }
    return {out.begin(), out.end()};
  }

  size_t num_base_facts() const {
    size_t n = 0;
    for (const auto& f : base_facts_) n += f.size();
    return n;
  }

  Explanation Explain(const std::string& pred, const std::string& s,
                      const std::string& o) const;

  // Explanations: a well-founded derivation for each fact, found by ranking
  // the facts its possible derivations need (a least fixpoint over that
  // closure), so a recursive fact never explains itself.
  using FactKey = std::pair<int, Tuple>;
  struct FactLess {
    bool operator()(const FactKey& a, const FactKey& b) const {
      if (a.first != b.first) return a.first < b.first;
      return a.second.v < b.second.v;
    }
  };
  struct Candidate {
    int rule = -1;
    std::vector<Val> vars;
    std::vector<std::vector<FactKey>> deps;  // per literal: any one suffices
  };
  struct Proof {
    std::map<FactKey, std::vector<Candidate>, FactLess> candidates;
    std::map<FactKey, std::pair<int, int>, FactLess>
        rank;  // fact -> (rank, candidate)
    bool truncated = false;
  };
  std::vector<FactKey> Alternatives(const Literal& l, const Val* vars) const;
  void Prove(const FactKey& target, Proof* proof) const;
  const FactKey* Best(const std::vector<FactKey>& alternatives,
                      const Proof& proof) const;
  Explanation ExplainFact(const FactKey& f, const Proof& proof,
                          int depth) const;
  Explanation ExplainClass(const std::string& cls, Val x) const;
  Explanation ExplainBase(const std::string& rel, Val s, Val o) const;
  std::string AtomText(const Literal& l, const Val* vars) const;

  Program program_;
  const CompiledProgram& p_;
  std::unordered_map<std::string, uint32_t> sym_;
  std::vector<std::string> names_;
  std::vector<Rel> rels_;
  std::vector<AggState> aggs_;
  std::unordered_map<std::string, int> base_index_;
  std::vector<std::unordered_map<uint64_t, Val>> base_facts_;
  std::vector<int> base2_of_, base3_of_;
  std::unordered_map<Val, std::string> instances_;
  std::unordered_map<std::string, std::vector<int>> class_rels_;
  std::vector<std::vector<Trigger>> pos_lower_, neg_lower_, agg_lower_;
  std::vector<std::vector<Trigger>> pos_self_;
  std::vector<int> touched_, touched_aggs_;
};

// ---------------------------------------------------------------- explain --

std::string Evaluator::Impl::AtomText(const Literal& l, const Val* vars) const {
  const auto& info = p_.rels[l.rel];
  std::string out = (info.base.empty() ? info.name : info.base) + "(";
  for (size_t k = 0; k < l.terms.size(); ++k) {
    if (k) out += ", ";
    out += l.anon[k] ? std::string("_") : Show(OperandValue(l.terms[k], vars));
  }
  return out + ")";
}

Explanation Evaluator::Impl::ExplainBase(const std::string& rel, Val s,
                                         Val o) const {
  Explanation e;
  e.kind = Explanation::Kind::kBase;
  e.pred = rel;
  e.subject = Show(s);
  e.object = Show(o);
  auto v = BaseValue(rel, e.subject, e.object);
  e.holds = v.has_value();
  if (v) e.value = ToValue(*v);
  e.text = rel + "(" + e.subject + ", " + e.object + ")";
  if (v && *v != kNone) e.text += " = " + Show(*v);
  e.text += e.holds ? " (relation fact)" : ": no such relation fact";
  return e;
}

// The facts any one of which makes a positive literal hold under `vars`;
// empty when it holds without derived facts (relation facts, model class).
std::vector<Evaluator::Impl::FactKey> Evaluator::Impl::Alternatives(
    const Literal& l, const Val* vars) const {
  std::vector<FactKey> out;
  const auto& info = p_.rels[l.rel];
  Tuple t;
  uint8_t mask = 0;
  for (size_t k = 0; k < l.terms.size(); ++k) {
    if (l.anon[k]) continue;
    t[static_cast<int>(k)] = OperandValue(l.terms[k], vars);
    mask |= static_cast<uint8_t>(1u << k);
  }
  if (info.kind == RelKind::kIsa) {
    auto it = instances_.find(t[0]);
    if (it != instances_.end() && p_.IsSubclass(it->second, info.base))
      return out;
    for (const auto& [name, rel] : p_.derived) {
      if (p_.rels[rel].arity == 1 && p_.IsSubclass(name, info.base) &&
          rels_[rel].cur.Contains(t)) {
        out.push_back({rel, t});
      }
    }
  } else if (info.kind == RelKind::kDerived) {
    rels_[l.rel].cur.ForEach(mask, t, [&](const Tuple& m) {
      out.push_back({l.rel, m});
      return false;
    });
  }
  return out;
}

void Evaluator::Impl::Prove(const FactKey& target, Proof* proof) const {
  constexpr size_t kMaxFacts = 200000;
  std::vector<FactKey> queue{target};
  proof->candidates[target];
  for (size_t q = 0; q < queue.size(); ++q) {
    FactKey f = queue[q];
    std::vector<Candidate> cands;
    for (int ri : p_.rels[f.first].head_rules) {
      const IRule& r = p_.rules[ri];
      Val vars[kMaxVars];
      if (!BindHead(r, f.second, vars)) continue;
      auto collect = [&](const Val* vs) {
        Candidate c;
        c.rule = ri;
        c.vars.assign(vs, vs + r.num_vars);
        for (const Literal& l : r.body) {
          c.deps.push_back(l.kind == LitKind::kPos ? Alternatives(l, vs)
                                                   : std::vector<FactKey>{});
        }
        cands.push_back(std::move(c));
        return false;
      };
      Run(r, r.head_plan, 0, vars, Mode::kNew, collect);
    }
    for (const Candidate& c : cands) {
      for (const auto& alts : c.deps) {
        for (const FactKey& g : alts) {
          if (proof->candidates.count(g)) continue;
          if (proof->candidates.size() >= kMaxFacts) {
            proof->truncated = true;
            continue;
          }
          proof->candidates[g];
          queue.push_back(g);
        }
      }
    }
    proof->candidates[f] = std::move(cands);
  }
  // Least fixpoint: a fact gets rank k once one of its candidates has every
  // literal satisfied by facts of rank < k.
  for (int round = 1;; ++round) {
    std::vector<std::pair<FactKey, int>> now;
    for (const auto& [f, cands] : proof->candidates) {
      if (proof->rank.count(f)) continue;
      for (size_t ci = 0; ci < cands.size(); ++ci) {
        bool ok = true;
        for (const auto& alts : cands[ci].deps) {
          if (alts.empty()) continue;
          bool any = false;
          for (const FactKey& g : alts) {
            auto it = proof->rank.find(g);
            if (it != proof->rank.end() && it->second.first < round) {
              any = true;
              break;
            }
          }
          if (!any) {
            ok = false;
            break;
          }
        }
        if (ok) {
          now.push_back({f, static_cast<int>(ci)});
          break;
        }
      }
    }
    if (now.empty()) break;
    for (auto& [f, ci] : now) proof->rank[f] = {round, ci};
  }
}

const Evaluator::Impl::FactKey* Evaluator::Impl::Best(
    const std::vector<FactKey>& alternatives, const Proof& proof) const {
  const FactKey* best = nullptr;
  int best_rank = 0;
  for (const FactKey& g : alternatives) {
    auto it = proof.rank.find(g);
    if (it == proof.rank.end()) continue;
    if (!best || it->second.first < best_rank) {
      best = &g;
      best_rank = it->second.first;
    }
  }
  return best;
}

Explanation Evaluator::Impl::ExplainFact(const FactKey& f, const Proof& proof,
                                         int depth) const {
  const auto& info = p_.rels[f.first];
  const Tuple& t = f.second;
  Explanation e;
  e.kind = Explanation::Kind::kDerived;
  e.pred = info.name;
  e.subject = Show(t[0]);
  if (info.arity == 2) e.object = Show(t[1]);
  std::string fact =
      e.pred + "(" + e.subject + (info.arity == 2 ? ", " + e.object : "") + ")";
  auto rk = proof.rank.find(f);
  if (rk == proof.rank.end()) {
    e.holds = false;
    e.text = fact + (proof.truncated ? ": derivation too large to explain"
                                     : ": not derived");
    return e;
  }
  const Candidate& c = proof.candidates.at(f)[rk->second.second];
  const IRule& r = p_.rules[c.rule];
  const Val* vars = c.vars.data();
  e.holds = true;
  e.rule_index = r.user_rule;
  if (r.user_rule >= 0) {
    e.rule_text = p_.texts[r.user_rule].text;
    e.rule_location = p_.texts[r.user_rule].location;
  }
  e.text = fact + " by rule " + std::to_string(r.user_rule) + " (" +
           e.rule_location + ")";
  for (int v = 0; v < r.num_vars; ++v)
    e.bindings.push_back({r.var_names[v], Show(vars[v])});
  for (size_t li = 0; li < r.body.size(); ++li) {
    const Literal& l = r.body[li];
    Explanation ch;
    switch (l.kind) {
      case LitKind::kPos: {
        const auto& bi = p_.rels[l.rel];
        Tuple a;
        for (size_t k = 0; k < l.terms.size(); ++k) {
          a[static_cast<int>(k)] =
              l.anon[k] ? kNone : OperandValue(l.terms[k], vars);
        }
        if (bi.kind == RelKind::kBase2 || bi.kind == RelKind::kBase3) {
          if (l.anon[0] || l.anon[1]) {  // `rel(x, _)`: show one matching fact
            uint8_t mask = 0;
            for (size_t k = 0; k < l.anon.size(); ++k) {
              if (!l.anon[k]) mask |= static_cast<uint8_t>(1u << k);
            }
            rels_[l.rel].cur.ForEach(mask, a, [&](const Tuple& m) {
              a = m;
              return true;
            });
          }
          ch = ExplainBase(bi.base, a[0], a[1]);
        } else if (bi.kind == RelKind::kClassBase) {
          ch = ExplainClass(bi.base, a[0]);
        } else if (bi.kind == RelKind::kIsa) {
          const auto& alts = c.deps[li];
          const FactKey* g = alts.empty() ? nullptr : Best(alts, proof);
          if (!g) {
            ch = ExplainClass(bi.base, a[0]);
          } else {
            const std::string& d = p_.rels[g->first].name;
            ch.kind = Explanation::Kind::kClass;
            ch.holds = true;
            ch.pred = bi.base;
            ch.subject = Show(a[0]);
            ch.text = ch.subject + " is a " + bi.base + " (derived " + d +
                      (d == bi.base ? "" : ", " + d + " is-a " + bi.base) + ")";
            ch.children.push_back(depth < 256
                                      ? ExplainFact(*g, proof, depth + 1)
                                      : Explanation{});
          }
        } else {
          const FactKey* g = Best(c.deps[li], proof);
          ch = g && depth < 256 ? ExplainFact(*g, proof, depth + 1)
                                : Explanation{};
        }
        break;
      }
      case LitKind::kNeg:
        ch.kind = Explanation::Kind::kNegation;
        ch.holds = true;
        ch.text = "no " + AtomText(l, vars);
        break;
      case LitKind::kCmp:
        ch.kind = Explanation::Kind::kComparison;
        ch.holds = true;
        ch.text = Show(OperandValue(l.lhs, vars)) + " " +
                  internal::ToString(l.op) + " " +
                  Show(OperandValue(l.rhs, vars));
        break;
      case LitKind::kAgg: {
        const Aggregate& agg = p_.aggs[l.agg];
        Tuple g = GroupKey(agg, vars);
        Val v = AggValue(l.agg, g);
        ch.kind = Explanation::Kind::kAggregate;
        ch.holds = true;
        ch.value = ToValue(v);
        ch.text = agg.text + ": " + Show(v);
        uint8_t mask = static_cast<uint8_t>((1u << agg.num_group) - 1);
        rels_[agg.sol_rel].cur.ForEach(mask, g, [&](const Tuple& m) {
          std::string s;
          for (size_t k = 0; k < agg.member_cols.size(); ++k) {
            if (k) s += ", ";
            s += Show(m[agg.member_cols[k]]);
          }
          if (agg.value_col >= 0) s += " (" + Show(m[agg.value_col]) + ")";
          ch.members.push_back(s);
          return false;
        });
        std::sort(ch.members.begin(), ch.members.end());
        break;
      }
    }
    e.children.push_back(std::move(ch));
  }
  return e;
}

Explanation Evaluator::Impl::ExplainClass(const std::string& cls, Val x) const {
  Explanation e;
  e.kind = Explanation::Kind::kClass;
  e.pred = cls;
  e.subject = Show(x);
  auto it = instances_.find(x);
  if (it != instances_.end() && p_.IsSubclass(it->second, cls)) {
    e.holds = true;
    std::string chain;
    std::string cur = it->second;
    while (cur != cls) {
      const std::string& parent = p_.schema.taxonomy.at(cur);
      chain += ", " + cur + ": " + parent;
      cur = parent;
    }
    e.text = e.subject + " is a " + cls + " (model class " + it->second +
             chain + ")";
    return e;
  }
  Tuple t;
  t[0] = x;
  for (const auto& [name, rel] : p_.derived) {
    if (p_.rels[rel].arity != 1 || !p_.IsSubclass(name, cls) ||
        !rels_[rel].cur.Contains(t)) {
      continue;
    }
    Proof proof;
    Prove({rel, t}, &proof);
    e.holds = true;
    e.text = e.subject + " is a " + cls + " (derived " + name +
             (name == cls ? "" : ", " + name + " is-a " + cls) + ")";
    e.children.push_back(ExplainFact({rel, t}, proof, 0));
    return e;
  }
  e.holds = false;
  e.text = e.subject + " is not a " + cls;
  return e;
}

Explanation Evaluator::Impl::Explain(const std::string& pred,
                                     const std::string& s,
                                     const std::string& o) const {
  auto d = p_.derived.find(pred);
  auto sv = Find(s);
  auto ov = o.empty() ? std::optional<Val>(kNone) : Find(o);
  if (d == p_.derived.end()) {
    if (IsClassName(pred)) {
      if (!sv) {
        Explanation e;
        e.kind = Explanation::Kind::kClass;
        e.pred = pred;
        e.subject = s;
        e.text = s + " is not a " + pred;
        return e;
      }
      return ExplainClass(pred, *sv);
    }
    if (base_index_.count(pred) && sv && ov) return ExplainBase(pred, *sv, *ov);
    Explanation e;
    e.kind = Explanation::Kind::kBase;
    e.pred = pred;
    e.subject = s;
    e.object = o;
    e.text = pred + "(" + s + (o.empty() ? "" : ", " + o) + "): " +
             (base_index_.count(pred) ? "no such relation fact"
                                      : "unknown predicate");
    return e;
  }
  int rel = d->second;
  const auto& info = p_.rels[rel];
  if (info.arity == 1 && sv && IsA(s, pred)) {
    Tuple x;
    x[0] = *sv;
    // A derived class that holds by the model class (or a subclass) only.
    if (!rels_[rel].cur.Contains(x)) return ExplainClass(pred, *sv);
  }
  Tuple t;
  if (sv) t[0] = *sv;
  if (info.arity == 2 && ov) t[1] = *ov;
  if (sv && (info.arity == 1 || ov) && rels_[rel].cur.Contains(t)) {
    Proof proof;
    Prove({rel, t}, &proof);
    return ExplainFact({rel, t}, proof, 0);
  }
  // Not derived: per rule, the first literal (left to right under the head's
  // bindings) for which no binding survives.
  Explanation e;
  e.kind = Explanation::Kind::kNotDerived;
  e.holds = false;
  e.pred = pred;
  e.subject = s;
  e.object = o;
  std::string fact = pred + "(" + s + (info.arity == 2 ? ", " + o : "") + ")";
  e.text = fact + " does not hold";
  // Intern-free: names unknown to the evaluator match nothing.
  Val unknown = internal::SymVal(0xFFFFFFFFu);
  t[0] = sv ? *sv : unknown;
  if (info.arity == 2) t[1] = (ov && !o.empty()) ? *ov : unknown;
  for (int ri : info.head_rules) {
    const IRule& r = p_.rules[ri];
    Explanation c;
    c.kind = Explanation::Kind::kRuleFails;
    c.holds = false;
    c.rule_index = r.user_rule;
    c.rule_text = p_.texts[r.user_rule].text;
    c.rule_location = p_.texts[r.user_rule].location;
    Val vars[kMaxVars];
    if (!BindHead(r, t, vars)) {
      c.text = "rule " + std::to_string(r.user_rule) + " (" + c.rule_location +
               "): its head does not match";
      e.children.push_back(std::move(c));
      continue;
    }
    std::vector<bool> head_bound(r.num_vars, false);
    for (const Operand& h : r.head) {
      if (h.is_var) head_bound[h.var] = true;
    }
    // Partial bindings, literal by literal in source order; a filter waits
    // until its variables are bound.
    struct Partial {
      std::vector<Val> vars;
      std::vector<bool> bound;
    };
    std::vector<Partial> cur{
        {std::vector<Val>(vars, vars + r.num_vars), head_bound}};
    std::vector<int> waiting;
    int failed = -1;
    auto ready = [&](const Literal& l, const std::vector<bool>& b) {
      auto ok = [&](const Operand& x) { return !x.is_var || b[x.var]; };
      if (l.kind == LitKind::kCmp) return ok(l.lhs) && ok(l.rhs);
      if (l.kind == LitKind::kNeg) {
        for (size_t k = 0; k < l.terms.size(); ++k) {
          if (!l.anon[k] && !ok(l.terms[k])) return false;
        }
        return true;
      }
      if (l.kind == LitKind::kAgg) {
        const Aggregate& a = p_.aggs[l.agg];
        for (int v : a.group_vars) {
          if (!b[v]) return false;
        }
        return a.result_var >= 0 || ok(a.threshold);
      }
      return true;
    };
    auto apply = [&](int li) {
      const Literal& l = r.body[li];
      std::vector<Partial> next;
      for (Partial& pb : cur) {
        if (l.kind == LitKind::kPos) {
          Tuple key;
          uint8_t mask = 0;
          for (size_t k = 0; k < l.terms.size(); ++k) {
            const Operand& op = l.terms[k];
            if (l.anon[k] || (op.is_var && !pb.bound[op.var])) continue;
            key[static_cast<int>(k)] = op.is_var ? pb.vars[op.var] : op.value;
            mask |= static_cast<uint8_t>(1u << k);
          }
          rels_[l.rel].cur.ForEach(mask, key, [&](const Tuple& tu) {
            Partial q = pb;
            for (size_t k = 0; k < l.terms.size(); ++k) {
              if (l.anon[k]) continue;
              const Operand& op = l.terms[k];
              Val x = tu[static_cast<int>(k)];
              if (!op.is_var) {
                if (op.value != x) return false;
              } else if (q.bound[op.var]) {
                if (q.vars[op.var] != x) return false;
              } else {
                q.vars[op.var] = x;
                q.bound[op.var] = true;
              }
            }
            next.push_back(std::move(q));
            return false;
          });
        } else {
          // One-step plan for the filter with the partial binding.
          IRule single;
          Val vs[kMaxVars];
          std::copy(pb.vars.begin(), pb.vars.end(), vs);
          bool pass = false;
          if (l.kind == LitKind::kCmp) {
            pass = Compare(OperandValue(l.lhs, vs), l.op,
                           OperandValue(l.rhs, vs), *this);
          } else if (l.kind == LitKind::kNeg) {
            Tuple key;
            uint8_t mask = 0;
            for (size_t k = 0; k < l.terms.size(); ++k) {
              if (l.anon[k]) continue;
              key[static_cast<int>(k)] = OperandValue(l.terms[k], vs);
              mask |= static_cast<uint8_t>(1u << k);
            }
            pass = !rels_[l.rel].cur.ForEach(mask, key,
                                             [](const Tuple&) { return true; });
          } else {
            const Aggregate& a = p_.aggs[l.agg];
            Val v = AggValue(l.agg, GroupKey(a, vs));
            if (v != kNone) {
              if (a.result_var >= 0) {
                if (pb.bound[a.result_var]) {
                  pass = pb.vars[a.result_var] == v;
                } else {
                  pass = true;
                  pb.vars[a.result_var] = v;
                  pb.bound[a.result_var] = true;
                }
              } else {
                pass = Compare(v, a.op, OperandValue(a.threshold, vs), *this);
              }
            }
          }
          if (pass) next.push_back(pb);
        }
      }
      cur = std::move(next);
      if (cur.empty() && failed < 0) failed = li;
    };
    for (size_t li = 0; li < r.body.size() && failed < 0; ++li) {
      const Literal& l = r.body[li];
      if (l.kind != LitKind::kPos && !ready(l, cur.front().bound)) {
        waiting.push_back(static_cast<int>(li));
        continue;
      }
      apply(static_cast<int>(li));
      for (size_t wi = 0; wi < waiting.size() && failed < 0;) {
        if (ready(r.body[waiting[wi]], cur.front().bound)) {
          int w = waiting[wi];
          waiting.erase(waiting.begin() + static_cast<long>(wi));
          apply(w);
          wi = 0;
        } else {
          ++wi;
        }
      }
    }
    const auto& ast = p_.ast[r.user_rule];
    if (failed >= 0) {
      c.text = "rule " + std::to_string(r.user_rule) + " (" + c.rule_location +
               "): no binding survives `" +
               ast.body[r.body[failed].user_literal].text + "`";
    } else {
      c.text = "rule " + std::to_string(r.user_rule) + " (" + c.rule_location +
               "): every literal has bindings, but not all together";
    }
    e.children.push_back(std::move(c));
  }
  return e;
}

// --------------------------------------------------------------- Evaluator --

Evaluator::Evaluator(Program program)
    : impl_(std::make_unique<Impl>(std::move(program))) {}
Evaluator::Evaluator(Evaluator&&) noexcept = default;
Evaluator& Evaluator::operator=(Evaluator&&) noexcept = default;
Evaluator::~Evaluator() = default;

void Evaluator::AddInstance(const std::string& name,
                            const std::string& base_class) {
  impl_->AddInstance(name, base_class);
}
void Evaluator::RemoveInstance(const std::string& name) {
  impl_->RemoveInstance(name);
}
void Evaluator::Apply(const BaseChange& change) {
  impl_->Apply(change);
}
std::vector<DerivedChange> Evaluator::Commit() {
  return impl_->Commit();
}
bool Evaluator::Holds(const std::string& pred, const std::string& s,
                      const std::string& o) const {
  return impl_->Holds(pred, s, o);
}
std::optional<std::string> Evaluator::BaseClass(const std::string& instance) const {
  return impl_->BaseClass(instance);
}

bool Evaluator::IsA(const std::string& instance, const std::string& cls) const {
  return impl_->IsA(instance, cls);
}
std::vector<std::pair<std::string, std::string>> Evaluator::Facts(
    const std::string& derived_pred) const {
  return impl_->Facts(derived_pred);
}
std::vector<std::string> Evaluator::Members(const std::string& cls) const {
  return impl_->Members(cls);
}
Explanation Evaluator::Explain(const std::string& pred, const std::string& s,
                               const std::string& o) const {
  return impl_->Explain(pred, s, o);
}
const Program& Evaluator::program() const {
  return impl_->program_;
}
size_t Evaluator::num_base_facts() const {
  return impl_->num_base_facts();
}

}  // namespace semap::rules
