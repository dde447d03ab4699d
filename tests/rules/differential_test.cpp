// SPDX-License-Identifier: Apache-2.0
// The central test of the rule evaluator: random programs from a generator
// (recursion, negation, count thresholds and bindings, min/max, comparisons
// on values, constants, `_`, derived classes under taxonomy classes), random
// base facts over random instances, and random batches of changes (adds,
// removes, value changes, instance adds and removes). After every batch the
// evaluator's derived facts must equal those of a naive evaluator written
// here (nested loops to a fixpoint, layer by layer, over the generator's own
// rule structure; it shares no code with rules/), and Commit() must return
// exactly the difference between consecutive naive results.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "rules/evaluator.h"
#include "rules/program.h"

namespace semap::rules {
namespace {

// ------------------------------------------------------------ generator --

using V = std::variant<std::monostate, double, std::string>;

struct GTerm {
  enum K { kVar, kSym, kNum, kAnon } k = kVar;
  std::string s;
  double d = 0;
};
GTerm Var(std::string n) {
  return {GTerm::kVar, std::move(n), 0};
}
GTerm Sym(std::string n) {
  return {GTerm::kSym, std::move(n), 0};
}
GTerm Num(double d) {
  return {GTerm::kNum, "", d};
}
GTerm Anon() {
  return {GTerm::kAnon, "", 0};
}

struct GAtom {
  std::string pred;
  std::vector<GTerm> args;
};
struct GCmp {
  GTerm l;
  std::string op;
  GTerm r;
};
struct GAgg {
  std::string kind;  // count, min, max
  std::string vvar;
  std::vector<std::string> members;
  std::vector<GAtom> atoms;
  std::vector<GCmp> cmps;
  std::string result;  // bind form
  std::string op;      // compare form
  GTerm thr;
};
struct GLit {
  enum K { kPos, kNeg, kCmp, kAgg } k = kPos;
  GAtom atom;
  GCmp cmp;
  GAgg agg;
};
struct GRule {
  GAtom head;
  std::vector<GLit> body;
  int layer = 0;
};

std::string TermText(const GTerm& t) {
  switch (t.k) {
    case GTerm::kVar:
      return t.s;
    case GTerm::kSym:
      return "\"" + t.s + "\"";
    case GTerm::kAnon:
      return "_";
    case GTerm::kNum: {
      std::ostringstream o;
      o << t.d;
      return o.str();
    }
  }
  return "";
}
std::string AtomText(const GAtom& a) {
  std::string s = a.pred + "(";
  for (size_t i = 0; i < a.args.size(); ++i)
    s += (i ? ", " : "") + TermText(a.args[i]);
  return s + ")";
}
std::string CmpText(const GCmp& c) {
  return TermText(c.l) + " " + c.op + " " + TermText(c.r);
}
std::string RuleText_(const GRule& r) {
  std::string s = AtomText(r.head) + " :- ";
  for (size_t i = 0; i < r.body.size(); ++i) {
    if (i) s += ", ";
    const GLit& l = r.body[i];
    switch (l.k) {
      case GLit::kPos:
        s += AtomText(l.atom);
        break;
      case GLit::kNeg:
        s += "not " + AtomText(l.atom);
        break;
      case GLit::kCmp:
        s += CmpText(l.cmp);
        break;
      case GLit::kAgg: {
        const GAgg& a = l.agg;
        std::string in = a.kind + "(";
        if (!a.vvar.empty()) in += a.vvar + ", ";
        for (size_t k = 0; k < a.members.size(); ++k)
          in += (k ? ", " : "") + a.members[k];
        in += " : ";
        bool first = true;
        for (const GAtom& at : a.atoms) {
          in += (first ? "" : ", ") + AtomText(at);
          first = false;
        }
        for (const GCmp& c : a.cmps) {
          in += (first ? "" : ", ") + CmpText(c);
          first = false;
        }
        in += ")";
        if (!a.result.empty()) {
          s += a.result + " = " + in;
        } else {
          s += in + " " + a.op + " " + TermText(a.thr);
        }
        break;
      }
    }
  }
  return s + ".";
}

struct World {
  std::map<std::string, std::string> taxonomy = {
      {"A", ""}, {"B", "A"},  {"C", "A"}, {"D", "B"},
      {"E", ""}, {"P0", "B"}, {"P1", "A"}};
  std::vector<std::string> model_classes = {"A", "B",  "C", "D",
                                            "E", "P0", "P1"};
  std::vector<std::string> rels = {"r", "s", "t"};
  // Derived predicates: name -> (arity, layer).
  std::map<std::string, std::pair<int, int>> derived = {
      {"d0a", {2, 0}}, {"d0b", {2, 0}}, {"K0", {1, 0}}, {"P0", {1, 0}},
      {"d1a", {2, 1}}, {"d1b", {2, 1}}, {"K1", {1, 1}}, {"P1", {1, 1}},
      {"d2a", {2, 2}}, {"K2", {1, 2}}};
  bool IsSub(std::string c, const std::string& a) const {
    while (true) {
      if (c == a) return true;
      auto it = taxonomy.find(c);
      if (it == taxonomy.end() || it->second.empty()) return false;
      c = it->second;
    }
  }
  // The highest layer of a derived class that is-a `c` (-1 if none).
  int ClassLayer(const std::string& c) const {
    int l = -1;
    for (const auto& [d, al] : derived) {
      if (al.first == 1 && IsSub(d, c)) l = std::max(l, al.second);
    }
    return l;
  }
};

struct Features {
  int recursion = 0, negation = 0, count = 0, count_bind = 0, min = 0, max = 0;
  int value_cmp = 0, constant = 0, anon_neg = 0, class_atom = 0, two_groups = 0;
};

class Generator {
 public:
  Generator(std::mt19937* rng, const World& w) : rng_(*rng), w_(w) {}

  std::vector<GRule> Program(Features* f) {
    std::vector<GRule> rules;
    for (const auto& [name, al] : w_.derived) {
      int n = 1 + Pick(2);
      if (al.first == 2 && Coin(0.3)) {
        // Transitive closure: H(x, y) :- B(x, y).  H(x, y) :- B2(x, z), H(z,
        // y).
        GRule base, step;
        base.layer = step.layer = al.second;
        base.head = {name, {Var("x"), Var("y")}};
        base.body.push_back(
            Pos(BinaryPred(al.second, false), {Var("x"), Var("y")}));
        step.head = base.head;
        step.body.push_back(
            Pos(BinaryPred(al.second, false), {Var("x"), Var("z")}));
        step.body.push_back(Pos(name, {Var("z"), Var("y")}));
        if (Coin(0.3)) {
          GLit c;
          c.k = GLit::kCmp;
          c.cmp = {Var("x"), "!=", Var("y")};
          step.body.push_back(c);
        }
        rules.push_back(base);
        rules.push_back(step);
        f->recursion++;
        continue;
      }
      for (int i = 0; i < n; ++i)
        rules.push_back(Rule(name, al.first, al.second, f));
    }
    return rules;
  }

 private:
  int Pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  bool Coin(double p) {
    return std::uniform_real_distribution<double>(0, 1)(rng_) < p;
  }
  template <class T>
  const T& OneOf(const std::vector<T>& v) {
    return v[Pick(static_cast<int>(v.size()))];
  }

  static GLit Pos(std::string pred, std::vector<GTerm> args) {
    GLit l;
    l.k = GLit::kPos;
    l.atom = {std::move(pred), std::move(args)};
    return l;
  }

  // A binary predicate usable at `layer`: positively (same layer allowed) or
  // strictly below (negation, aggregates).
  std::string BinaryPred(int layer, bool strict) {
    std::vector<std::string> c = w_.rels;
    for (const auto& [d, al] : w_.derived) {
      if (al.first == 2 && (strict ? al.second < layer : al.second <= layer))
        c.push_back(d);
    }
    return OneOf(c);
  }
  std::string ClassPred(int layer, bool strict) {
    std::vector<std::string> c;
    for (const auto& [k, p] : w_.taxonomy) {
      int l = w_.ClassLayer(k);
      if (strict ? l < layer : l <= layer) c.push_back(k);
    }
    for (const auto& [d, al] : w_.derived) {
      if (al.first == 1 && !w_.taxonomy.count(d) &&
          (strict ? al.second < layer : al.second <= layer)) {
        c.push_back(d);
      }
    }
    return OneOf(c);
  }
  bool IsRel(const std::string& p) const {
    return std::find(w_.rels.begin(), w_.rels.end(), p) != w_.rels.end();
  }

  GRule Rule(const std::string& head, int arity, int layer, Features* f) {
    GRule r;
    r.layer = layer;
    std::vector<std::string> ent, val;
    int fresh = 0;
    auto new_var = [&]() { return std::string(1, "xyzuq"[fresh++]); };
    auto add_binary = [&](const std::string& a, const std::string& b) {
      std::string p = BinaryPred(layer, false);
      std::vector<GTerm> args{Var(a), Var(b)};
      if (IsRel(p) && Coin(0.5)) {
        std::string v = "v" + std::to_string(val.size());
        args.push_back(Var(v));
        val.push_back(v);
      }
      if (std::find(ent.begin(), ent.end(), a) == ent.end()) ent.push_back(a);
      if (std::find(ent.begin(), ent.end(), b) == ent.end()) ent.push_back(b);
      r.body.push_back(Pos(p, args));
    };
    if (Coin(0.25)) {
      std::string x = new_var();
      r.body.push_back(Pos(ClassPred(layer, false), {Var(x)}));
      ent.push_back(x);
      f->class_atom++;
      if (Coin(0.7)) {
        std::string y = new_var();
        Coin(0.5) ? add_binary(x, y) : add_binary(y, x);
      }
    } else {
      std::string x = new_var(), y = new_var();
      add_binary(x, y);
    }
    if (Coin(0.4) && fresh < 4) {
      std::string old = OneOf(ent), y = new_var();
      Coin(0.5) ? add_binary(old, y) : add_binary(y, old);
    }
    if (Coin(0.3)) {
      r.body.push_back(Pos(ClassPred(layer, false), {Var(OneOf(ent))}));
      f->class_atom++;
    }
    // Head.
    if (arity == 1) {
      r.head = {head, {Var(OneOf(ent))}};
    } else {
      std::string a = OneOf(ent), b = OneOf(ent);
      if (ent.size() > 1) {
        while (b == a) b = OneOf(ent);
      }
      r.head = {head, {Var(a), Var(b)}};
      if (Coin(0.05)) r.head.args[1] = Sym("i1"), f->constant++;
    }
    // Comparisons.
    if (Coin(0.45)) {
      GLit c;
      c.k = GLit::kCmp;
      int kind = Pick(4);
      if (kind == 0 && ent.size() >= 2) {
        c.cmp = {Var(ent[0]), Coin(0.5) ? "!=" : "=", Var(ent[1])};
      } else if (kind == 1) {
        c.cmp = {Var(OneOf(ent)), Coin(0.7) ? "!=" : "=",
                 Sym("i" + std::to_string(Pick(4)))};
        f->constant++;
      } else if (!val.empty()) {
        static const std::vector<std::string> ops = {"<",  "<=", ">",
                                                     ">=", "=",  "!="};
        if (val.size() >= 2 && Coin(0.4)) {
          c.cmp = {Var(val[0]), OneOf(ops), Var(val[1])};
        } else if (Coin(0.2)) {
          c.cmp = {Var(OneOf(val)), Coin(0.5) ? "=" : "!=", Sym("EC")};
        } else {
          c.cmp = {Var(OneOf(val)), OneOf(ops), Num((1 + Pick(9)) / 10.0)};
        }
        f->value_cmp++;
      } else {
        c.cmp = {Var(OneOf(ent)), "!=", Sym("i0")};
        f->constant++;
      }
      r.body.push_back(c);
    }
    // Negation over lower strata.
    if (Coin(0.35)) {
      GLit n;
      n.k = GLit::kNeg;
      if (Coin(0.4)) {
        n.atom = {ClassPred(layer, true), {Var(OneOf(ent))}};
      } else {
        std::string p = BinaryPred(layer, true);
        GTerm a = Var(OneOf(ent)), b = Var(OneOf(ent));
        int shape = Pick(4);
        if (shape == 0) b = Anon(), f->anon_neg++;
        if (shape == 1) a = Anon(), f->anon_neg++;
        if (shape == 2) b = Sym("i" + std::to_string(Pick(4))), f->constant++;
        n.atom = {p, {a, b}};
        if (IsRel(p) && Coin(0.2)) n.atom.args.push_back(Anon());
      }
      r.body.push_back(n);
      f->negation++;
    }
    // Aggregate over lower strata.
    if (Coin(0.35)) {
      GLit l;
      l.k = GLit::kAgg;
      GAgg& a = l.agg;
      std::string g = OneOf(ent);
      std::string p = BinaryPred(layer, true);
      std::string z = "za", w = "wa";
      int kind = Pick(3);
      if (kind != 0 && !IsRel(p)) {
        p = OneOf(w_.rels);  // min/max need a value
      }
      GAtom at{p, Coin(0.5) ? std::vector<GTerm>{Var(g), Var(z)}
                            : std::vector<GTerm>{Var(z), Var(g)}};
      bool with_value = IsRel(p) && (kind != 0 || Coin(0.4));
      if (with_value) at.args.push_back(Var(w));
      a.atoms.push_back(at);
      if (ent.size() >= 2 && Coin(0.25)) {
        // A second group variable: the members joined to another bound
        // variable.
        std::string g2 = OneOf(ent);
        while (g2 == g) g2 = OneOf(ent);
        a.atoms.push_back({BinaryPred(layer, true), {Var(z), Var(g2)}});
        f->two_groups++;
      }
      if (Coin(0.3)) a.atoms.push_back({ClassPred(layer, true), {Var(z)}});
      if (with_value && Coin(0.3))
        a.cmps.push_back(
            {Var(w), Coin(0.5) ? "<" : ">=", Num((1 + Pick(9)) / 10.0)});
      a.members = {z};
      GLit follow;
      bool has_follow = false;
      if (kind == 0) {
        a.kind = "count";
        f->count++;
        if (Coin(0.4)) {
          a.result = "n";
          f->count_bind++;
          follow.k = GLit::kCmp;
          static const std::vector<std::string> ops = {"<",  "<=", ">",
                                                       ">=", "=",  "!="};
          follow.cmp = {Var("n"), OneOf(ops), Num(Pick(4))};
          has_follow = true;
        } else {
          static const std::vector<std::string> ops = {">=", ">", "<",
                                                       "<=", "="};
          a.op = OneOf(ops);
          a.thr = Num(Pick(4));
        }
      } else {
        a.kind = kind == 1 ? "min" : "max";
        (kind == 1 ? f->min : f->max)++;
        a.vvar = w;
        if (Coin(0.5)) {
          a.result = "m";
          follow.k = GLit::kCmp;
          static const std::vector<std::string> ops = {"<",  "<=", ">",
                                                       ">=", "=",  "!="};
          if (!val.empty() && Coin(0.6)) {
            follow.cmp = {Var(OneOf(val)), OneOf(ops), Var("m")};
          } else {
            follow.cmp = {Var("m"), OneOf(ops), Num((1 + Pick(9)) / 10.0)};
          }
          has_follow = true;
        } else {
          static const std::vector<std::string> ops = {"<", "<=", ">", ">="};
          a.op = OneOf(ops);
          a.thr = !val.empty() && Coin(0.5) ? Var(OneOf(val))
                                            : Num((1 + Pick(9)) / 10.0);
        }
      }
      r.body.push_back(l);
      if (has_follow) r.body.push_back(follow);
    }
    return r;
  }

  std::mt19937& rng_;
  const World& w_;
};

// --------------------------------------------------------- naive model --

using Fact = std::pair<std::string, std::string>;

class Naive {
 public:
  Naive(const World& w, const std::vector<GRule>& rules)
      : w_(w), rules_(rules) {
    // Names that only rules mention (a head constant can make a fact about
    // a name no instance or base fact has).
    auto add = [&](const GAtom& a) {
      for (const GTerm& t : a.args) {
        if (t.k == GTerm::kSym) constants_.insert(t.s);
      }
    };
    for (const GRule& r : rules) {
      add(r.head);
      for (const GLit& l : r.body) {
        if (l.k == GLit::kPos || l.k == GLit::kNeg) add(l.atom);
      }
    }
  }

  std::map<std::string, std::string> instances;
  std::map<std::string, std::map<Fact, V>> base;  // rel -> (s, o) -> value
  std::map<std::string, std::set<Fact>> derived;

  void Evaluate() {
    derived.clear();
    for (const auto& [d, al] : w_.derived) derived[d];
    universe_ = constants_;
    for (const auto& [n, c] : instances) universe_.insert(n);
    for (const auto& [rel, facts] : base) {
      for (const auto& [f, v] : facts) {
        universe_.insert(f.first);
        universe_.insert(f.second);
      }
    }
    for (int layer = 0; layer <= 2; ++layer) {
      bool changed = true;
      while (changed) {
        changed = false;
        for (const GRule& r : rules_) {
          if (r.layer != layer) continue;
          std::vector<Fact> out;
          Env env;
          Solve(r, Order(r), 0, &env, &out);
          for (const Fact& f : out)
            changed |= derived[r.head.pred].insert(f).second;
        }
      }
    }
  }

  bool ClassHolds(const std::string& c, const std::string& x) const {
    auto it = instances.find(x);
    if (it != instances.end() && w_.IsSub(it->second, c)) return true;
    for (const auto& [d, al] : w_.derived) {
      if (al.first == 1 && w_.IsSub(d, c) && derived.at(d).count({x, ""}))
        return true;
    }
    return false;
  }

 private:
  using Env = std::map<std::string, V>;

  static bool Less(const V& a, const V& b, bool* ok) {
    *ok = true;
    if (std::holds_alternative<double>(a) &&
        std::holds_alternative<double>(b)) {
      return std::get<double>(a) < std::get<double>(b);
    }
    if (std::holds_alternative<std::string>(a) &&
        std::holds_alternative<std::string>(b)) {
      return std::get<std::string>(a) < std::get<std::string>(b);
    }
    *ok = false;
    return false;
  }
  static bool Cmp(const V& a, const std::string& op, const V& b) {
    if (op == "=") return a == b;
    if (op == "!=") return !(a == b);
    bool ok;
    bool lt = Less(a, b, &ok);
    if (!ok) return false;
    bool gt = Less(b, a, &ok);
    if (op == "<") return lt;
    if (op == "<=") return !gt;
    if (op == ">") return gt;
    return !lt;
  }
  static V TermValue(const GTerm& t, const Env& env) {
    switch (t.k) {
      case GTerm::kVar:
        return env.at(t.s);
      case GTerm::kSym:
        return t.s;
      case GTerm::kNum:
        return t.d;
      case GTerm::kAnon:
        return std::monostate{};
    }
    return std::monostate{};
  }

  // Positives first, then aggregates, then the filters.
  static std::vector<const GLit*> Order(const GRule& r) {
    std::vector<const GLit*> o;
    for (const GLit& l : r.body)
      if (l.k == GLit::kPos) o.push_back(&l);
    for (const GLit& l : r.body)
      if (l.k == GLit::kAgg) o.push_back(&l);
    for (const GLit& l : r.body)
      if (l.k == GLit::kCmp || l.k == GLit::kNeg) o.push_back(&l);
    return o;
  }

  bool IsRel(const std::string& p) const {
    return std::find(w_.rels.begin(), w_.rels.end(), p) != w_.rels.end();
  }
  bool IsClassPred(const std::string& p) const {
    if (w_.taxonomy.count(p)) return true;
    auto it = w_.derived.find(p);
    return it != w_.derived.end() && it->second.first == 1;
  }

  // Enumerates the tuples of an atom's predicate as value vectors.
  void Tuples(const GAtom& a,
              const std::function<void(const std::vector<V>&)>& f) const {
    if (IsClassPred(a.pred)) {
      for (const std::string& x : universe_) {
        if (ClassHolds(a.pred, x)) f({x});
      }
    } else if (IsRel(a.pred)) {
      auto it = base.find(a.pred);
      if (it == base.end()) return;
      for (const auto& [fact, v] : it->second) {
        if (a.args.size() == 3) {
          f({fact.first, fact.second, v});
        } else {
          f({fact.first, fact.second});
        }
      }
    } else {
      for (const Fact& fact : derived.at(a.pred)) f({fact.first, fact.second});
    }
  }

  // Matches an atom under env; calls k with the extended env.
  void Match(const GAtom& a, Env* env, const std::function<void()>& k) const {
    Tuples(a, [&](const std::vector<V>& t) {
      Env saved = *env;
      bool ok = true;
      for (size_t i = 0; i < a.args.size() && ok; ++i) {
        const GTerm& term = a.args[i];
        if (term.k == GTerm::kAnon) continue;
        if (term.k == GTerm::kVar) {
          auto it = env->find(term.s);
          if (it == env->end()) {
            (*env)[term.s] = t[i];
          } else {
            ok = it->second == t[i];
          }
        } else {
          ok = TermValue(term, *env) == t[i];
        }
      }
      if (ok) k();
      *env = saved;
    });
  }

  bool Exists(const GAtom& a, Env* env) const {
    bool any = false;
    Match(a, env, [&]() { any = true; });
    return any;
  }

  void Solve(const GRule& r, const std::vector<const GLit*>& order, size_t i,
             Env* env, std::vector<Fact>* out) {
    if (i == order.size()) {
      Fact f;
      f.first = std::get<std::string>(TermValue(r.head.args[0], *env));
      if (r.head.args.size() == 2)
        f.second = std::get<std::string>(TermValue(r.head.args[1], *env));
      out->push_back(f);
      return;
    }
    const GLit& l = *order[i];
    switch (l.k) {
      case GLit::kPos:
        Match(l.atom, env, [&]() { Solve(r, order, i + 1, env, out); });
        return;
      case GLit::kNeg:
        if (!Exists(l.atom, env)) Solve(r, order, i + 1, env, out);
        return;
      case GLit::kCmp:
        if (Cmp(TermValue(l.cmp.l, *env), l.cmp.op, TermValue(l.cmp.r, *env))) {
          Solve(r, order, i + 1, env, out);
        }
        return;
      case GLit::kAgg: {
        const GAgg& a = l.agg;
        std::set<std::vector<V>> members;
        std::vector<double> values;
        std::function<void(size_t)> body = [&](size_t k) {
          if (k == a.atoms.size()) {
            for (const GCmp& c : a.cmps) {
              if (!Cmp(TermValue(c.l, *env), c.op, TermValue(c.r, *env)))
                return;
            }
            std::vector<V> m;
            for (const std::string& z : a.members) m.push_back(env->at(z));
            members.insert(m);
            if (!a.vvar.empty()) {
              const V& v = env->at(a.vvar);
              if (std::holds_alternative<double>(v))
                values.push_back(std::get<double>(v));
            }
            return;
          }
          Match(a.atoms[k], env, [&]() { body(k + 1); });
        };
        body(0);
        V result;
        if (a.kind == "count") {
          result = static_cast<double>(members.size());
        } else {
          if (values.empty()) return;
          result = a.kind == "min"
                       ? *std::min_element(values.begin(), values.end())
                       : *std::max_element(values.begin(), values.end());
        }
        if (!a.result.empty()) {
          Env saved = *env;
          (*env)[a.result] = result;
          Solve(r, order, i + 1, env, out);
          *env = saved;
        } else if (Cmp(result, a.op, TermValue(a.thr, *env))) {
          Solve(r, order, i + 1, env, out);
        }
        return;
      }
    }
  }

  const World& w_;
  const std::vector<GRule>& rules_;
  std::set<std::string> universe_, constants_;
};

// ------------------------------------------------------------------ run --

std::vector<DerivedChange> Diff(
    const std::map<std::string, std::set<Fact>>& before,
    const std::map<std::string, std::set<Fact>>& after) {
  std::vector<DerivedChange> out;
  for (const auto& [pred, facts] : after) {
    const auto& old = before.count(pred) ? before.at(pred) : std::set<Fact>{};
    for (const Fact& f : facts) {
      if (!old.count(f)) out.push_back({'+', pred, f.first, f.second});
    }
    for (const Fact& f : old) {
      if (!facts.count(f)) out.push_back({'-', pred, f.first, f.second});
    }
  }
  std::sort(out.begin(), out.end(),
            [](const DerivedChange& a, const DerivedChange& b) {
              return std::tie(a.op, a.rel, a.subject, a.object) <
                     std::tie(b.op, b.rel, b.subject, b.object);
            });
  return out;
}

std::string Show(const std::vector<DerivedChange>& v) {
  std::string s;
  for (const auto& c : v) {
    s += std::string(1, c.op) + c.rel + "(" + c.subject +
         (c.object.empty() ? "" : ", " + c.object) + ") ";
  }
  return s;
}

struct Totals {
  long batches = 0, added = 0, removed = 0, value_changes = 0, instance_ops = 0,
       explained = 0;
  int recursive_programs = 0;
};

V RandomValue(std::mt19937& rng, const std::string& rel) {
  std::uniform_int_distribution<int> d(1, 10);
  if (rel == "t") {
    int k = std::uniform_int_distribution<int>(0, 9)(rng);
    if (k < 3) return std::string(k == 0 ? "EC" : k == 1 ? "DC" : "PO");
    if (k < 5) return std::monostate{};
  }
  return d(rng) / 10.0;
}

void RunSeed(uint32_t seed, int programs, int batches_per_program,
             Totals* totals, Features* f) {
  std::mt19937 rng(seed);
  World w;
  Schema schema;
  schema.taxonomy = w.taxonomy;
  schema.relations = w.rels;
  auto pick = [&](int n) {
    return std::uniform_int_distribution<int>(0, n - 1)(rng);
  };
  auto coin = [&](double p) {
    return std::uniform_real_distribution<double>(0, 1)(rng) < p;
  };
  std::vector<std::string> names;
  for (int i = 0; i < 9; ++i) names.push_back("i" + std::to_string(i));
  names.push_back("L0");  // a fact party that is not an instance
  for (int prog = 0; prog < programs; ++prog) {
    Generator gen(&rng, w);
    std::vector<GRule> rules = gen.Program(f);
    std::vector<RuleText> texts;
    std::string listing;
    for (size_t i = 0; i < rules.size(); ++i) {
      texts.push_back(
          {RuleText_(rules[i]), "gen rules[" + std::to_string(i) + "]"});
      listing += texts.back().text + "\n";
    }
    SCOPED_TRACE("seed " + std::to_string(seed) + " program " +
                 std::to_string(prog) + ":\n" + listing);
    Program program = Compile(texts, schema);
    for (int s = 0; s < static_cast<int>(program.strata().size()); ++s) {
      if (program.stratum_is_recursive(s)) {
        totals->recursive_programs++;
        break;
      }
    }
    Evaluator ev(program);
    Naive naive(w, rules);
    std::map<std::string, std::set<Fact>> prev;
    for (const auto& [d, al] : w.derived) prev[d];
    // Initial world: some instances and facts.
    for (const std::string& n : names) {
      if (n[0] == 'i' && coin(0.75)) {
        std::string c =
            w.model_classes[pick(static_cast<int>(w.model_classes.size()))];
        ev.AddInstance(n, c);
        naive.instances[n] = c;
      }
    }
    for (const std::string& rel : w.rels) {
      int n = 6 + pick(8);
      for (int k = 0; k < n; ++k) {
        std::string a = names[pick(static_cast<int>(names.size()))];
        std::string b = names[pick(static_cast<int>(names.size()))];
        V v = RandomValue(rng, rel);
        ev.Apply({BaseChange::kAdd, rel, a, b, v});
        naive.base[rel][{a, b}] = v;
      }
    }
    for (int batch = 0; batch <= batches_per_program; ++batch) {
      std::string log;
      auto show_v = [](const V& v) {
        if (std::holds_alternative<double>(v))
          return std::to_string(std::get<double>(v));
        if (std::holds_alternative<std::string>(v))
          return std::get<std::string>(v);
        return std::string("none");
      };
      if (batch > 0) {
        int ops = coin(0.05) ? 10 + pick(20) : pick(5);
        for (int op = 0; op < ops; ++op) {
          int kind = pick(100);
          std::string rel = w.rels[pick(3)];
          auto& facts = naive.base[rel];
          if (kind < 35 || facts.empty()) {
            std::string a = names[pick(static_cast<int>(names.size()))];
            std::string b = names[pick(static_cast<int>(names.size()))];
            V v = RandomValue(rng, rel);
            ev.Apply({BaseChange::kAdd, rel, a, b, v});
            facts[{a, b}] = v;
            log += "add " + rel + "(" + a + "," + b + ")=" + show_v(v) + "; ";
          } else if (kind < 60) {
            auto it =
                std::next(facts.begin(), pick(static_cast<int>(facts.size())));
            ev.Apply({BaseChange::kRemove,
                      rel,
                      it->first.first,
                      it->first.second,
                      {}});
            log += "remove " + rel + "(" + it->first.first + "," +
                   it->first.second + "); ";
            facts.erase(it);
          } else if (kind < 85) {
            auto it =
                std::next(facts.begin(), pick(static_cast<int>(facts.size())));
            V v = RandomValue(rng, rel);
            ev.Apply({BaseChange::kChange, rel, it->first.first,
                      it->first.second, v});
            it->second = v;
            log += "change " + rel + "(" + it->first.first + "," +
                   it->first.second + ")=" + show_v(v) + "; ";
            totals->value_changes++;
          } else if (kind < 93) {
            std::string n = names[pick(9)];
            if (naive.instances.count(n)) continue;
            std::string c =
                w.model_classes[pick(static_cast<int>(w.model_classes.size()))];
            ev.AddInstance(n, c);
            naive.instances[n] = c;
            log += "instance " + n + ":" + c + "; ";
            totals->instance_ops++;
          } else {
            if (naive.instances.empty()) continue;
            auto it = std::next(naive.instances.begin(),
                                pick(static_cast<int>(naive.instances.size())));
            std::string n = it->first;
            ev.RemoveInstance(n);
            naive.instances.erase(it);
            log += "uninstance " + n + "; ";
            // The caller removes the instance's facts too.
            for (auto& [r, fs] : naive.base) {
              for (auto fi = fs.begin(); fi != fs.end();) {
                if (fi->first.first == n || fi->first.second == n) {
                  ev.Apply({BaseChange::kRemove,
                            r,
                            fi->first.first,
                            fi->first.second,
                            {}});
                  fi = fs.erase(fi);
                } else {
                  ++fi;
                }
              }
            }
            totals->instance_ops++;
          }
        }
      }
      SCOPED_TRACE("batch " + std::to_string(batch) + ": " + log);
      std::vector<DerivedChange> got = ev.Commit();
      naive.Evaluate();
      std::vector<DerivedChange> want = Diff(prev, naive.derived);
      ASSERT_EQ(Show(got), Show(want));
      for (const auto& [pred, facts] : naive.derived) {
        auto facts_got = ev.Facts(pred);
        std::vector<Fact> facts_want(facts.begin(), facts.end());
        ASSERT_EQ(facts_got, facts_want) << pred;
      }
      for (const std::string& n : names) {
        for (const char* c : {"A", "B", "K0", "P1"}) {
          ASSERT_EQ(ev.IsA(n, c), naive.ClassHolds(c, n)) << n << " is-a " << c;
        }
      }
      if (batch % 8 == 0) {
        // Explanations agree with the facts: every derived fact has a
        // well-founded derivation, and a fact that does not hold says so.
        for (const auto& [pred, facts] : naive.derived) {
          bool unary = w.derived.at(pred).first == 1;
          for (const Fact& fact : facts) {
            Explanation e = ev.Explain(pred, fact.first, fact.second);
            ASSERT_TRUE(e.holds)
                << pred << "(" << fact.first << ", " << fact.second << ")\n"
                << e.ToText();
            totals->explained++;
          }
          std::string a = names[pick(static_cast<int>(names.size()))];
          std::string b =
              unary ? "" : names[pick(static_cast<int>(names.size()))];
          if (!facts.count({a, b}) && !(unary && naive.ClassHolds(pred, a))) {
            Explanation e = ev.Explain(pred, a, b);
            ASSERT_FALSE(e.holds) << e.ToText();
            ASSERT_FALSE(e.children.empty()) << e.ToText();
          }
        }
      }
      for (const auto& c : got)
        (c.op == '+' ? totals->added : totals->removed)++;
      prev = naive.derived;
      totals->batches++;
    }
  }
}

TEST(RulesDifferential, EvaluatorEqualsNaiveAfterEveryBatch) {
  Totals totals;
  Features f;
  // SEMAP_RULES_SEEDS=n runs n seeds instead of the fixed five (the long run).
  uint32_t seeds = 5;
  if (const char* env = std::getenv("SEMAP_RULES_SEEDS"))
    seeds = static_cast<uint32_t>(std::atoi(env));
  uint32_t first =
      1;  // SEMAP_RULES_FIRST_SEED=k starts there (to replay one seed)
  if (const char* env = std::getenv("SEMAP_RULES_FIRST_SEED"))
    first = static_cast<uint32_t>(std::atoi(env));
  for (uint32_t seed = first; seed < first + seeds; ++seed) {
    RunSeed(seed, 25, 45, &totals, &f);
    if (HasFatalFailure()) return;
  }
  std::printf(
      "batches %ld, derived +%ld -%ld, value changes %ld, instance ops %ld, "
      "recursive programs %d\n",
      totals.batches, totals.added, totals.removed, totals.value_changes,
      totals.instance_ops, totals.recursive_programs);
  std::printf(
      "features: recursion %d negation %d count %d (bind %d) min %d max %d "
      "value cmp %d constants %d anon-neg %d class atoms %d two-group "
      "aggregates %d\n",
      f.recursion, f.negation, f.count, f.count_bind, f.min, f.max, f.value_cmp,
      f.constant, f.anon_neg, f.class_atom, f.two_groups);
  EXPECT_GE(totals.batches, 5000);
  EXPECT_GT(totals.explained, 1000);
  EXPECT_GT(totals.added, 1000);
  EXPECT_GT(totals.removed, 1000);
  EXPECT_GT(totals.value_changes, 1000);
  EXPECT_GT(totals.instance_ops, 100);
  EXPECT_GT(totals.recursive_programs, 10);
  EXPECT_GT(f.recursion, 10);
  EXPECT_GT(f.negation, 10);
  EXPECT_GT(f.count, 10);
  EXPECT_GT(f.count_bind, 5);
  EXPECT_GT(f.min, 5);
  EXPECT_GT(f.max, 5);
  EXPECT_GT(f.value_cmp, 10);
  EXPECT_GT(f.constant, 10);
  EXPECT_GT(f.anon_neg, 5);
  EXPECT_GT(f.class_atom, 10);
  EXPECT_GT(f.two_groups, 5);
}

}  // namespace
}  // namespace semap::rules
