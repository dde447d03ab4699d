// SPDX-License-Identifier: Apache-2.0
// Internal tables of a compiled rule program, shared by the compiler
// (program.cpp) and the evaluator (evaluator.cpp): the value encoding, the
// parsed rules, the internal relations (base views, class memberships, rule
// heads, aggregate solutions), the internal rules with their join plans, and
// the components evaluated in order.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "rules/program.h"

namespace semap::rules::internal {

// A bound value: a finite double stored as its bits, or a tagged NaN carrying
// a symbol id (instance names, constants, labels) or "no value".
using Val = uint64_t;
constexpr uint64_t kTagMask = 0xFFFF000000000000ull;
constexpr uint64_t kSymTag = 0x7FF9000000000000ull;
constexpr Val kNone = 0x7FFA000000000000ull;

inline bool IsSym(Val v) {
  return (v & kTagMask) == kSymTag;
}
inline bool IsNum(Val v) {
  return (v & 0x7FF0000000000000ull) != 0x7FF0000000000000ull;
}
inline uint32_t SymId(Val v) {
  return static_cast<uint32_t>(v);
}
inline Val SymVal(uint32_t id) {
  return kSymTag | id;
}
inline double NumOf(Val v) {
  return std::bit_cast<double>(v);
}
inline Val NumVal(double d) {
  if (d == 0.0) d = 0.0;  // one zero
  return std::bit_cast<Val>(d);
}

constexpr int kMaxArity = 4;
constexpr int kMaxVars = 32;

enum class CmpOp { kEq, kNe, kLt, kLe, kGt, kGe };
enum class AggKind { kCount, kMin, kMax };

const char* ToString(CmpOp op);

// ---- parsed form ----
struct AstTerm {
  enum Kind { kVar, kAnon, kString, kNumber } kind = kVar;
  std::string text;  // variable name or string constant
  double number = 0;
  int column = 0;
};

struct AstLiteral;

struct AstAtom {
  std::string pred;
  std::vector<AstTerm> args;
  int column = 0;
};

struct AstAggregate {
  AggKind kind = AggKind::kCount;
  std::string value_var;                 // min/max only
  std::vector<std::string> member_vars;  // the z variables
  std::vector<AstLiteral> body;
  std::string result_var;  // `n = count(...)`; empty for the compare form
  CmpOp op = CmpOp::kGe;
  AstTerm threshold;
  int column = 0;
  std::string text;
};

struct AstLiteral {
  enum Kind { kAtom, kNegated, kCompare, kAggregate } kind = kAtom;
  AstAtom atom;
  AstTerm lhs, rhs;
  CmpOp op = CmpOp::kEq;
  std::vector<AstAggregate> agg;  // exactly one for kAggregate
  int column = 0;
  std::string text;  // source text of the literal
};

struct AstRule {
  AstAtom head;
  std::vector<AstLiteral> body;
};

// ---- compiled form ----
enum class RelKind {
  kBase2,      // rel(x, y) view of a base relation
  kBase3,      // rel(x, y, v) view of a base relation
  kClassBase,  // instances whose model class is-a the class
  kIsa,        // class atom: model membership or a contributing derived head
  kDerived,    // a rule head
  kSol,        // the solutions of an aggregate body (group, members, value)
};

struct RelInfo {
  std::string name;  // display name (pred, or "count#k" for solutions)
  RelKind kind = RelKind::kDerived;
  int arity = 1;
  std::string base;  // base relation or class name
  int component = -1;
  int agg = -1;                 // kSol: the aggregate it feeds
  std::set<uint8_t> masks;      // index masks the plans use
  std::vector<int> head_rules;  // internal rules writing it
};

struct Operand {
  bool is_var = false;
  int var = -1;
  Val value = kNone;
};

enum class ArgOp : uint8_t { kConst, kCheck, kBind, kAnon, kCheckLocal };
struct Arg {
  ArgOp op = ArgOp::kAnon;
  int var = -1;
  Val value = kNone;
};

enum class LitKind { kPos, kNeg, kCmp, kAgg };

struct Literal {
  LitKind kind = LitKind::kPos;
  int rel = -1;
  std::vector<Operand> terms;  // atoms: var (anon = var -1, !is_var) or const
  std::vector<bool> anon;      // atoms: which terms are `_`
  CmpOp op = CmpOp::kEq;
  Operand lhs, rhs;  // comparisons
  int agg = -1;      // aggregates
  int user_literal = -1;
};

struct Aggregate {
  AggKind kind = AggKind::kCount;
  int sol_rel = -1;
  int num_group = 0;             // leading columns of the solution relation
  std::vector<int> group_vars;   // outer rule vars for those columns
  int value_col = -1;            // min/max
  std::vector<int> member_cols;  // the z columns
  int result_var = -1;           // bind/check form
  CmpOp op = CmpOp::kGe;         // compare form
  Operand threshold;
  std::string text;
  int rule = -1;  // the internal rule using it
};

struct Step {
  int lit = -1;
  std::vector<Arg> args;  // atoms: per position, resolved for this plan
  uint8_t mask = 0;       // bound positions (kConst/kCheck)
  bool trigger = false;   // the literal bound from the trigger tuple/group
};

struct Plan {
  std::vector<Step> steps;
};

struct IRule {
  int head_rel = -1;
  std::vector<Operand> head;
  std::vector<Literal> body;
  int num_vars = 0;
  std::vector<std::string> var_names;
  int user_rule = -1;               // -1 for internal rules
  Plan head_plan;                   // head bound
  Plan full_plan;                   // nothing bound (first evaluation)
  std::vector<Plan> trigger_plans;  // per body literal; empty if none
};

struct Component {
  std::vector<int> rules;
  std::vector<int> rels;
  std::vector<int> input_rels;  // lower relations read
  std::vector<int> input_aggs;  // aggregates read
  bool recursive = false;
  std::vector<int> user_rules;
};

struct CompiledProgram {
  Schema schema;
  std::vector<RuleText> texts;
  std::vector<AstRule> ast;
  std::vector<std::string> heads;  // per user rule

  std::vector<RelInfo> rels;
  std::map<std::string, int> base2, base3, class_base, isa, derived;
  std::vector<IRule> rules;
  std::vector<Aggregate> aggs;
  std::vector<Component> components;

  // Symbols known at compile time (constants); the evaluator starts from them.
  std::vector<std::string> symbols;

  // User-level dependency graph: pred -> (pred it reads, through negation).
  std::map<std::string, std::set<std::pair<std::string, bool>>> deps;
  std::set<std::string> classes_used, relations_used;

  bool IsSubclass(const std::string& c, const std::string& ancestor) const;
};

}  // namespace semap::rules::internal
