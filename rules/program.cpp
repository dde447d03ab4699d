// SPDX-License-Identifier: Apache-2.0
// Compile(): the rule parser, the name, arity and safety checks, the internal
// relations and rules, stratification (strongly connected components of the
// dependency graph) and the join plans the evaluator runs.
#include "rules/program.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <utility>

#include "core/common/error.h"
#include "rules/program_internal.h"

namespace semap::rules {
namespace internal {

const char* ToString(CmpOp op) {
  switch (op) {
    case CmpOp::kEq:
      return "=";
    case CmpOp::kNe:
      return "!=";
    case CmpOp::kLt:
      return "<";
    case CmpOp::kLe:
      return "<=";
    case CmpOp::kGt:
      return ">";
    case CmpOp::kGe:
      return ">=";
  }
  return "?";
}

bool CompiledProgram::IsSubclass(const std::string& c,
                                 const std::string& ancestor) const {
  std::string cur = c;
  for (size_t guard = 0; guard <= schema.taxonomy.size() + 1; ++guard) {
    if (cur == ancestor) return true;
    auto it = schema.taxonomy.find(cur);
    if (it == schema.taxonomy.end() || it->second.empty()) return false;
    cur = it->second;
  }
  return false;
}

namespace {

// ---------------------------------------------------------------- parser --

// The rule as quoted in messages: without a trailing comment and the
// surrounding blanks.
std::string RuleDisplay(const std::string& text) {
  std::string t;
  bool in_str = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (c == '"') in_str = !in_str;
    if (c == '%' && !in_str) {
      while (i < text.size() && text[i] != '\n') ++i;
      c = ' ';
    }
    if (c == '\n' || c == '\t' || c == '\r') c = ' ';
    t += c;
  }
  while (!t.empty() && std::isspace(static_cast<unsigned char>(t.back())))
    t.pop_back();
  size_t b = 0;
  while (b < t.size() && std::isspace(static_cast<unsigned char>(t[b]))) ++b;
  return t.substr(b);
}

struct Token {
  enum Kind {
    kIdent,
    kString,
    kNumber,
    kLParen,
    kRParen,
    kComma,
    kColon,
    kImplies,
    kDot,
    kOp,
    kEnd
  } kind = kEnd;
  std::string text;
  double number = 0;
  int column = 0;  // 1-based
  int end = 0;     // column after the token
};

class Parser {
 public:
  Parser(const Parser&) = delete;
  Parser& operator=(const Parser&) = delete;
  Parser(Parser&&) = delete;
  Parser& operator=(Parser&&) = delete;

  explicit Parser(const RuleText& rule) : rule_(rule) { Tokenize(); }

  AstRule Parse() {
    AstRule r;
    if (Peek().kind == Token::kEnd) Fail(1, "the rule is empty");
    r.head = ParseAtom();
    if (Peek().kind != Token::kImplies) {
      Fail(Peek().column,
           "expected ':-' after the head, found " + Describe(Peek()));
    }
    Next();
    while (true) {
      r.body.push_back(ParseLiteral(false));
      if (Peek().kind == Token::kComma) {
        Next();
        continue;
      }
      break;
    }
    if (Peek().kind == Token::kDot) Next();
    if (Peek().kind != Token::kEnd) {
      Fail(Peek().column,
           "expected ',' or the end of the rule, found " + Describe(Peek()));
    }
    return r;
  }

  [[noreturn]] void Fail(int column, const std::string& what) const {
    throw Error(ErrorCode::kParse, rule_.location,
                "column " + std::to_string(column) + ": " + what +
                    " in rule `" + Trimmed() + "`");
  }

 private:
  std::string Trimmed() const { return RuleDisplay(rule_.text); }

  static std::string Describe(const Token& t) {
    switch (t.kind) {
      case Token::kEnd:
        return "the end of the rule";
      case Token::kString:
        return "\"" + t.text + "\"";
      default:
        return "'" + t.text + "'";
    }
  }

  void Tokenize() {
    const std::string& s = rule_.text;
    size_t i = 0;
    while (i < s.size()) {
      char c = s[i];
      int col = static_cast<int>(i) + 1;
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      if (c == '%') {
        while (i < s.size() && s[i] != '\n') ++i;
        continue;
      }
      Token t;
      t.column = col;
      if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
        size_t j = i;
        while (j < s.size() &&
               (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_'))
          ++j;
        t.kind = Token::kIdent;
        t.text = s.substr(i, j - i);
        i = j;
      } else if (std::isdigit(static_cast<unsigned char>(c)) ||
                 ((c == '-' || c == '.') && i + 1 < s.size() &&
                  std::isdigit(static_cast<unsigned char>(s[i + 1])))) {
        const char* begin = s.c_str() + i;
        char* end = nullptr;
        t.number = std::strtod(begin, &end);
        size_t len = static_cast<size_t>(end - begin);
        t.kind = Token::kNumber;
        t.text = s.substr(i, len);
        i += len;
      } else if (c == '"') {
        size_t j = i + 1;
        std::string v;
        while (j < s.size() && s[j] != '"') {
          if (s[j] == '\\' && j + 1 < s.size()) ++j;
          v += s[j];
          ++j;
        }
        if (j >= s.size()) Fail(col, "unterminated string");
        t.kind = Token::kString;
        t.text = v;
        i = j + 1;
      } else if (c == '(') {
        t.kind = Token::kLParen;
        t.text = "(";
        ++i;
      } else if (c == ')') {
        t.kind = Token::kRParen;
        t.text = ")";
        ++i;
      } else if (c == ',') {
        t.kind = Token::kComma;
        t.text = ",";
        ++i;
      } else if (c == ':' && i + 1 < s.size() && s[i + 1] == '-') {
        t.kind = Token::kImplies;
        t.text = ":-";
        i += 2;
      } else if (c == ':') {
        t.kind = Token::kColon;
        t.text = ":";
        ++i;
      } else if (c == '.') {
        t.kind = Token::kDot;
        t.text = ".";
        ++i;
      } else if (c == '=') {
        t.kind = Token::kOp;
        t.text = "=";
        ++i;
      } else if (c == '!' && i + 1 < s.size() && s[i + 1] == '=') {
        t.kind = Token::kOp;
        t.text = "!=";
        i += 2;
      } else if (c == '<' || c == '>') {
        t.kind = Token::kOp;
        t.text = std::string(1, c);
        ++i;
        if (i < s.size() && s[i] == '=') {
          t.text += "=";
          ++i;
        }
      } else {
        Fail(col, std::string("unexpected character '") + c + "'");
      }
      t.end = static_cast<int>(i) + 1;
      tokens_.push_back(t);
    }
    Token end;
    end.kind = Token::kEnd;
    end.column = static_cast<int>(s.size()) + 1;
    end.end = end.column;
    tokens_.push_back(end);
  }

  const Token& Peek(int ahead = 0) const {
    size_t k = std::min(pos_ + static_cast<size_t>(ahead), tokens_.size() - 1);
    return tokens_[k];
  }
  const Token& Next() {
    const Token& t = tokens_[pos_];
    if (pos_ + 1 < tokens_.size()) ++pos_;
    return t;
  }
  void Expect(Token::Kind kind, const char* what) {
    if (Peek().kind != kind) {
      Fail(Peek().column,
           std::string("expected ") + what + ", found " + Describe(Peek()));
    }
    Next();
  }
  std::string TextFrom(int column) const {
    int end = tokens_[pos_ > 0 ? pos_ - 1 : 0].end;
    if (end <= column) return "";
    return rule_.text.substr(column - 1, end - column);
  }

  static bool IsAggName(const std::string& s) {
    return s == "count" || s == "min" || s == "max";
  }

  AstTerm ParseTerm(bool allow_anon) {
    const Token& t = Peek();
    AstTerm term;
    term.column = t.column;
    if (t.kind == Token::kString) {
      term.kind = AstTerm::kString;
      term.text = t.text;
    } else if (t.kind == Token::kNumber) {
      term.kind = AstTerm::kNumber;
      term.number = t.number;
      term.text = t.text;
    } else if (t.kind == Token::kIdent) {
      if (t.text == "_") {
        if (!allow_anon) Fail(t.column, "'_' is not allowed here");
        term.kind = AstTerm::kAnon;
      } else {
        if (!std::islower(static_cast<unsigned char>(t.text[0])) &&
            t.text[0] != '_') {
          Fail(t.column, "variable '" + t.text +
                             "' must start with a lower-case letter (quote "
                             "instance names)");
        }
        term.kind = AstTerm::kVar;
        term.text = t.text;
      }
    } else {
      Fail(t.column, "expected a variable, a number or a quoted name, found " +
                         Describe(t));
    }
    Next();
    return term;
  }

  AstAtom ParseAtom() {
    const Token& t = Peek();
    if (t.kind != Token::kIdent || t.text == "_") {
      Fail(t.column, "expected an atom, found " + Describe(t));
    }
    AstAtom a;
    a.pred = t.text;
    a.column = t.column;
    Next();
    Expect(Token::kLParen, "'('");
    while (true) {
      a.args.push_back(ParseTerm(true));
      if (Peek().kind == Token::kComma) {
        Next();
        continue;
      }
      break;
    }
    Expect(Token::kRParen, "')' or ','");
    return a;
  }

  CmpOp ParseOp() {
    const Token& t = Peek();
    if (t.kind != Token::kOp) {
      Fail(t.column,
           "expected a comparison (= != < <= > >=), found " + Describe(t));
    }
    Next();
    if (t.text == "=") return CmpOp::kEq;
    if (t.text == "!=") return CmpOp::kNe;
    if (t.text == "<") return CmpOp::kLt;
    if (t.text == "<=") return CmpOp::kLe;
    if (t.text == ">") return CmpOp::kGt;
    return CmpOp::kGe;
  }

  std::string ParseVarName() {
    const Token& t = Peek();
    if (t.kind != Token::kIdent || t.text == "_" ||
        !std::islower(static_cast<unsigned char>(t.text[0]))) {
      Fail(t.column, "expected a variable, found " + Describe(t));
    }
    Next();
    return t.text;
  }

  AstAggregate ParseAggregate() {
    AstAggregate agg;
    const Token& name = Next();
    agg.column = name.column;
    agg.kind = name.text == "count" ? AggKind::kCount
               : name.text == "min" ? AggKind::kMin
                                    : AggKind::kMax;
    Expect(Token::kLParen, "'('");
    if (agg.kind != AggKind::kCount) {
      agg.value_var = ParseVarName();
      if (Peek().kind == Token::kComma) Next();
    }
    while (Peek().kind != Token::kColon) {
      agg.member_vars.push_back(ParseVarName());
      if (Peek().kind == Token::kComma) {
        Next();
        continue;
      }
      if (Peek().kind != Token::kColon) {
        Fail(Peek().column, "expected ',' or ':' in " + name.text +
                                "(...), found " + Describe(Peek()));
      }
    }
    if (agg.kind == AggKind::kCount && agg.member_vars.empty()) {
      Fail(Peek().column, "count(...) needs at least one variable before ':'");
    }
    Next();  // ':'
    while (true) {
      agg.body.push_back(ParseLiteral(true));
      if (Peek().kind == Token::kComma) {
        Next();
        continue;
      }
      break;
    }
    Expect(Token::kRParen, "')' closing the aggregate");
    return agg;
  }

  AstLiteral ParseLiteral(bool in_aggregate) {
    AstLiteral lit;
    const Token& t = Peek();
    lit.column = t.column;
    if (t.kind == Token::kIdent && t.text == "not" &&
        Peek(1).kind == Token::kIdent) {
      if (in_aggregate) {
        throw Error(ErrorCode::kUnsupported, rule_.location,
                    "column " + std::to_string(t.column) +
                        ": negation inside an aggregate body is not supported "
                        "in rule `" +
                        Trimmed() + "`");
      }
      Next();
      lit.kind = AstLiteral::kNegated;
      lit.atom = ParseAtom();
    } else if (t.kind == Token::kIdent && IsAggName(t.text) &&
               Peek(1).kind == Token::kLParen) {
      if (in_aggregate) {
        throw Error(ErrorCode::kUnsupported, rule_.location,
                    "column " + std::to_string(t.column) +
                        ": an aggregate inside an aggregate is not supported "
                        "in rule `" +
                        Trimmed() + "`");
      }
      AstAggregate agg = ParseAggregate();
      agg.op = ParseOp();
      agg.threshold = ParseTerm(false);
      agg.text = TextFrom(lit.column);
      lit.kind = AstLiteral::kAggregate;
      lit.agg.push_back(std::move(agg));
    } else if (t.kind == Token::kIdent && t.text != "_" &&
               Peek(1).kind == Token::kLParen) {
      lit.kind = AstLiteral::kAtom;
      lit.atom = ParseAtom();
    } else {
      AstTerm lhs = ParseTerm(false);
      CmpOp op = ParseOp();
      if (op == CmpOp::kEq && Peek().kind == Token::kIdent &&
          IsAggName(Peek().text) && Peek(1).kind == Token::kLParen) {
        if (in_aggregate) {
          throw Error(ErrorCode::kUnsupported, rule_.location,
                      "column " + std::to_string(Peek().column) +
                          ": an aggregate inside an aggregate is not supported "
                          "in rule `" +
                          Trimmed() + "`");
        }
        if (lhs.kind != AstTerm::kVar) {
          Fail(lhs.column,
               "the result of an aggregate must be bound to a variable");
        }
        AstAggregate agg = ParseAggregate();
        agg.result_var = lhs.text;
        agg.text = TextFrom(lit.column);
        lit.kind = AstLiteral::kAggregate;
        lit.agg.push_back(std::move(agg));
      } else {
        lit.kind = AstLiteral::kCompare;
        lit.lhs = lhs;
        lit.op = op;
        lit.rhs = ParseTerm(false);
      }
    }
    lit.text = TextFrom(lit.column);
    return lit;
  }

  const RuleText& rule_;
  std::vector<Token> tokens_;
  size_t pos_ = 0;
};

// -------------------------------------------------------------- compiler --

class Compiler {
 public:
  Compiler(const Compiler&) = delete;
  Compiler& operator=(const Compiler&) = delete;
  Compiler(Compiler&&) = delete;
  Compiler& operator=(Compiler&&) = delete;

  Compiler(const std::vector<RuleText>& rules, const Schema& schema)
      : p_(std::make_shared<CompiledProgram>()) {
    p_->schema = schema;
    p_->texts = rules;
  }

  std::shared_ptr<CompiledProgram> Run() {
    CheckTaxonomy();
    for (const RuleText& r : p_->texts) p_->ast.push_back(Parser(r).Parse());
    CollectHeads();
    for (size_t i = 0; i < p_->ast.size(); ++i) CheckRule(static_cast<int>(i));
    BuildRelations();
    for (size_t i = 0; i < p_->ast.size(); ++i)
      BuildUserRule(static_cast<int>(i));
    BuildClassRules();
    Stratify();
    for (IRule& r : p_->rules) BuildPlans(r);
    return p_;
  }

 private:
  [[noreturn]] void Fail(ErrorCode code, int rule, int column,
                         const std::string& what) const {
    const RuleText& rt = p_->texts[rule];
    std::string msg;
    if (column > 0) msg = "column " + std::to_string(column) + ": ";
    msg += what + " in rule `" + Text(rule) + "`";
    throw Error(code, rt.location, msg);
  }

  std::string Text(int rule) const { return RuleDisplay(p_->texts[rule].text); }

  bool IsClass(const std::string& s) const {
    return p_->schema.taxonomy.count(s) > 0;
  }
  bool IsRelation(const std::string& s) const {
    return std::find(p_->schema.relations.begin(), p_->schema.relations.end(),
                     s) != p_->schema.relations.end();
  }

  void CheckTaxonomy() {
    for (const auto& [c, parent] : p_->schema.taxonomy) {
      if (!parent.empty() && !IsClass(parent)) {
        throw Error(ErrorCode::kUnknownClass, "taxonomy",
                    "class `" + c + "` has parent `" + parent +
                        "`, which is not a class");
      }
      std::string cur = parent;
      for (size_t n = 0; !cur.empty(); ++n) {
        if (cur == c || n > p_->schema.taxonomy.size()) {
          throw Error(ErrorCode::kCycle, "taxonomy",
                      "class `" + c + "` is its own ancestor");
        }
        cur = p_->schema.taxonomy.at(cur);
      }
    }
  }

  void CollectHeads() {
    for (size_t i = 0; i < p_->ast.size(); ++i) {
      const AstAtom& h = p_->ast[i].head;
      int r = static_cast<int>(i);
      int n = static_cast<int>(h.args.size());
      if (n != 1 && n != 2) {
        Fail(ErrorCode::kBadValue, r, h.column,
             "head `" + h.pred + "` has " + std::to_string(n) +
                 " arguments; heads are unary (classes) or binary (relations)");
      }
      if (IsRelation(h.pred)) {
        Fail(ErrorCode::kBadValue, r, h.column,
             "head `" + h.pred +
                 "` is a relation spec; spec facts are base facts and cannot "
                 "be derived");
      }
      if (h.pred == "not" || h.pred == "count" || h.pred == "min" ||
          h.pred == "max") {
        Fail(ErrorCode::kBadValue, r, h.column,
             "`" + h.pred + "` is reserved and cannot be a head");
      }
      if (IsClass(h.pred) && n != 1) {
        Fail(ErrorCode::kBadValue, r, h.column,
             "`" + h.pred + "` is a class and takes one argument, not " +
                 std::to_string(n));
      }
      auto it = head_arity_.find(h.pred);
      if (it != head_arity_.end() && it->second != n) {
        Fail(ErrorCode::kBadValue, r, h.column,
             "head `" + h.pred + "` has " + std::to_string(n) +
                 " arguments but " + p_->texts[head_first_[h.pred]].location +
                 " gives it " + std::to_string(it->second));
      }
      if (it == head_arity_.end()) {
        head_arity_[h.pred] = n;
        head_first_[h.pred] = r;
      }
      for (const AstTerm& t : h.args) {
        if (t.kind == AstTerm::kAnon) {
          Fail(ErrorCode::kBadValue, r, t.column,
               "'_' cannot appear in a head");
        }
        if (t.kind == AstTerm::kNumber) {
          Fail(ErrorCode::kBadValue, r, t.column,
               "head arguments are variables or quoted names, not the number " +
                   t.text);
        }
      }
      p_->heads.push_back(h.pred);
    }
  }

  void CheckAtom(int r, const AstAtom& a) {
    int n = static_cast<int>(a.args.size());
    auto head = head_arity_.find(a.pred);
    if (IsClass(a.pred) || (head != head_arity_.end() && head->second == 1)) {
      if (n != 1) {
        Fail(ErrorCode::kBadValue, r, a.column,
             "`" + a.pred + "` is a class and takes one argument, not " +
                 std::to_string(n));
      }
      return;
    }
    if (IsRelation(a.pred)) {
      if (n != 2 && n != 3) {
        Fail(ErrorCode::kBadValue, r, a.column,
             "relation `" + a.pred +
                 "` takes two arguments (and optionally its value), not " +
                 std::to_string(n));
      }
      return;
    }
    if (head != head_arity_.end()) {
      if (n == 3) {
        Fail(ErrorCode::kBadValue, r, a.column,
             "derived relation `" + a.pred +
                 "` has no value; only relation specs take a third argument");
      }
      if (n != 2) {
        Fail(ErrorCode::kBadValue, r, a.column,
             "derived relation `" + a.pred + "` takes two arguments, not " +
                 std::to_string(n));
      }
      return;
    }
    if (n == 1) {
      Fail(ErrorCode::kUnknownClass, r, a.column,
           "unknown class `" + a.pred +
               "`: not in the taxonomy and no rule derives it");
    }
    Fail(ErrorCode::kBadValue, r, a.column,
         "unknown relation `" + a.pred +
             "`: neither a relation spec nor the head of a rule");
  }

  static void AtomVars(const AstAtom& a, std::set<std::string>* all,
                       std::set<std::string>* entity) {
    for (size_t k = 0; k < a.args.size(); ++k) {
      if (a.args[k].kind != AstTerm::kVar) continue;
      all->insert(a.args[k].text);
      if (entity && k < 2) entity->insert(a.args[k].text);
    }
  }

  static void TermVar(const AstTerm& t,
                      std::vector<std::pair<std::string, int>>* out) {
    if (t.kind == AstTerm::kVar) out->push_back({t.text, t.column});
  }

  // Variables of a literal other than those inside an aggregate body.
  static std::vector<std::pair<std::string, int>> OuterVarsOf(
      const AstLiteral& l) {
    std::vector<std::pair<std::string, int>> v;
    switch (l.kind) {
      case AstLiteral::kAtom:
      case AstLiteral::kNegated:
        for (const AstTerm& t : l.atom.args) TermVar(t, &v);
        break;
      case AstLiteral::kCompare:
        TermVar(l.lhs, &v);
        TermVar(l.rhs, &v);
        break;
      case AstLiteral::kAggregate:
        if (!l.agg[0].result_var.empty())
          v.push_back({l.agg[0].result_var, l.column});
        else
          TermVar(l.agg[0].threshold, &v);
        break;
    }
    return v;
  }

  void CheckRule(int r) {
    const AstRule& rule = p_->ast[r];
    std::set<std::string> pos, entity, agg_bound;
    int num_pos = 0;
    for (const AstLiteral& l : rule.body) {
      if (l.kind == AstLiteral::kAtom || l.kind == AstLiteral::kNegated)
        CheckAtom(r, l.atom);
      if (l.kind == AstLiteral::kAtom) {
        AtomVars(l.atom, &pos, &entity);
        ++num_pos;
      }
      if (l.kind == AstLiteral::kAggregate) {
        for (const AstLiteral& b : l.agg[0].body) {
          if (b.kind == AstLiteral::kAtom) CheckAtom(r, b.atom);
        }
        if (!l.agg[0].result_var.empty()) agg_bound.insert(l.agg[0].result_var);
      }
    }
    if (num_pos == 0) {
      Fail(ErrorCode::kBadValue, r, 0,
           "the body needs at least one positive atom");
    }
    for (const AstTerm& t : rule.head.args) {
      if (t.kind != AstTerm::kVar) continue;
      if (!entity.count(t.text)) {
        if (pos.count(t.text) || agg_bound.count(t.text)) {
          Fail(ErrorCode::kBadValue, r, t.column,
               "head variable `" + t.text +
                   "` is bound only to a value; head arguments must be "
                   "subjects or objects of body atoms");
        }
        Fail(ErrorCode::kBadValue, r, t.column,
             "unsafe variable `" + t.text +
                 "` in the head: not bound by a positive atom of the body");
      }
    }
    std::set<std::string> bound = pos;
    bound.insert(agg_bound.begin(), agg_bound.end());
    for (size_t li = 0; li < rule.body.size(); ++li) {
      const AstLiteral& l = rule.body[li];
      if (l.kind == AstLiteral::kNegated || l.kind == AstLiteral::kCompare) {
        for (auto& [v, c] : OuterVarsOf(l)) {
          if (!bound.count(v)) {
            Fail(ErrorCode::kBadValue, r, c,
                 "unsafe variable `" + v + "` in `" + l.text +
                     "`: not bound by a positive atom of the body");
          }
        }
      }
      if (l.kind != AstLiteral::kAggregate) continue;
      const AstAggregate& a = l.agg[0];
      std::set<std::string> apos, aent;
      for (const AstLiteral& b : a.body) {
        if (b.kind == AstLiteral::kAtom) AtomVars(b.atom, &apos, &aent);
      }
      if (apos.empty() &&
          std::none_of(a.body.begin(), a.body.end(), [](const AstLiteral& b) {
            return b.kind == AstLiteral::kAtom;
          })) {
        Fail(
            ErrorCode::kBadValue, r, a.column,
            "the aggregate `" + a.text + "` needs a positive atom in its body");
      }
      for (const AstLiteral& b : a.body) {
        if (b.kind != AstLiteral::kCompare) continue;
        for (auto& [v, c] : OuterVarsOf(b)) {
          if (!apos.count(v)) {
            Fail(ErrorCode::kBadValue, r, c,
                 "unsafe variable `" + v + "` in `" + b.text +
                     "`: not bound by a positive atom of the aggregate body");
          }
        }
      }
      std::vector<std::string> agg_vars = a.member_vars;
      if (!a.value_var.empty()) agg_vars.push_back(a.value_var);
      for (const std::string& v : agg_vars) {
        if (!apos.count(v)) {
          Fail(ErrorCode::kBadValue, r, a.column,
               "variable `" + v + "` of `" + a.text +
                   "` is not bound by a positive atom of the aggregate body");
        }
      }
      if (!a.result_var.empty() && apos.count(a.result_var)) {
        Fail(ErrorCode::kBadValue, r, a.column,
             "the result `" + a.result_var + "` of `" + a.text +
                 "` also appears inside the aggregate body");
      }
      if (a.result_var.empty() && a.threshold.kind == AstTerm::kVar &&
          !bound.count(a.threshold.text)) {
        Fail(ErrorCode::kBadValue, r, a.threshold.column,
             "unsafe variable `" + a.threshold.text + "` in `" + a.text +
                 "`: not bound by a positive atom of the body");
      }
      // Group variables: aggregate body variables that appear outside every
      // aggregate body (each aggregate's other variables are its own).
      std::set<std::string> elsewhere;
      for (const AstTerm& t : rule.head.args) {
        if (t.kind == AstTerm::kVar) elsewhere.insert(t.text);
      }
      for (size_t lj = 0; lj < rule.body.size(); ++lj) {
        if (lj == li) continue;
        const AstLiteral& o = rule.body[lj];
        for (auto& [v, c] : OuterVarsOf(o)) elsewhere.insert(v);
      }
      int cols = 0;
      for (const std::string& v : apos) {
        if (elsewhere.count(v)) {
          ++cols;
          if (!pos.count(v)) {
            Fail(ErrorCode::kBadValue, r, a.column,
                 "group variable `" + v + "` of `" + a.text +
                     "` is not bound by a positive atom outside the aggregate");
          }
        } else if (std::find(agg_vars.begin(), agg_vars.end(), v) !=
                   agg_vars.end()) {
          ++cols;
        }
      }
      if (cols > kMaxArity) {
        Fail(ErrorCode::kUnsupported, r, a.column,
             "`" + a.text + "` has " + std::to_string(cols) +
                 " group, member and value variables; at most 4 are supported");
      }
    }
  }

  int AddRel(const std::string& name, RelKind kind, int arity,
             const std::string& base) {
    RelInfo info;
    info.name = name;
    info.kind = kind;
    info.arity = arity;
    info.base = base;
    p_->rels.push_back(info);
    return static_cast<int>(p_->rels.size()) - 1;
  }

  void BuildRelations() {
    for (const auto& [pred, n] : head_arity_) {
      p_->derived[pred] = AddRel(pred, RelKind::kDerived, n, pred);
    }
    // Classes and relations referenced by bodies.
    for (const AstRule& rule : p_->ast) {
      std::function<void(const std::vector<AstLiteral>&)> visit =
          [&](const std::vector<AstLiteral>& body) {
            for (const AstLiteral& l : body) {
              if (l.kind == AstLiteral::kAggregate) {
                visit(l.agg[0].body);
                continue;
              }
              if (l.kind != AstLiteral::kAtom && l.kind != AstLiteral::kNegated)
                continue;
              const std::string& pred = l.atom.pred;
              if (l.atom.args.size() == 1) {
                class_atoms_.insert(pred);
                if (IsClass(pred)) p_->classes_used.insert(pred);
              } else if (IsRelation(pred)) {
                p_->relations_used.insert(pred);
                auto& m = l.atom.args.size() == 2 ? p_->base2 : p_->base3;
                if (!m.count(pred)) {
                  m[pred] = AddRel(pred,
                                   l.atom.args.size() == 2 ? RelKind::kBase2
                                                           : RelKind::kBase3,
                                   static_cast<int>(l.atom.args.size()), pred);
                }
              }
            }
          };
      visit(rule.body);
    }
    // Class atoms: model membership plus the derived heads that contribute.
    for (const std::string& c : class_atoms_) {
      std::vector<std::string> contributors;
      for (const auto& [d, n] : head_arity_) {
        if (n != 1) continue;
        if (d == c) {
          contributors.push_back(d);
          continue;
        }
        if (!p_->IsSubclass(d, c)) continue;
        if (Guarded(d, c)) continue;
        contributors.push_back(d);
      }
      int base = -1;
      if (IsClass(c)) base = AddRel(c + "@model", RelKind::kClassBase, 1, c);
      if (base >= 0) p_->class_base[c] = base;
      if (contributors.empty()) {
        class_rel_[c] = base;
        continue;
      }
      int isa = AddRel("isa:" + c, RelKind::kIsa, 1, c);
      p_->isa[c] = isa;
      class_rel_[c] = isa;
      isa_contributors_[c] = contributors;
      for (const std::string& d : contributors) p_->deps[c].insert({d, false});
    }
  }

  // A derived head D below class C need not feed C's atoms when every rule for
  // D already requires, on its head variable, a class atom A(x) with A is-a C:
  // each derivation of D(x) then rests on a C(x) that holds without it.
  bool Guarded(const std::string& d, const std::string& c) const {
    for (const AstRule& rule : p_->ast) {
      if (rule.head.pred != d) continue;
      const AstTerm& h = rule.head.args[0];
      if (h.kind != AstTerm::kVar) return false;
      bool ok = false;
      for (const AstLiteral& l : rule.body) {
        if (l.kind == AstLiteral::kAtom && l.atom.args.size() == 1 &&
            l.atom.args[0].kind == AstTerm::kVar &&
            l.atom.args[0].text == h.text && IsClass(l.atom.pred) &&
            p_->IsSubclass(l.atom.pred, c)) {
          ok = true;
          break;
        }
      }
      if (!ok) return false;
    }
    return true;
  }

  Val Intern(const std::string& s) {
    auto it = sym_.find(s);
    if (it != sym_.end()) return SymVal(it->second);
    uint32_t id = static_cast<uint32_t>(p_->symbols.size());
    p_->symbols.push_back(s);
    sym_[s] = id;
    return SymVal(id);
  }

  int RelOfAtom(const AstAtom& a) {
    if (a.args.size() == 1) return class_rel_.at(a.pred);
    if (IsRelation(a.pred))
      return (a.args.size() == 2 ? p_->base2 : p_->base3).at(a.pred);
    return p_->derived.at(a.pred);
  }

  struct VarScope {
    std::map<std::string, int> ids;
    std::vector<std::string> names;
    int Get(const std::string& n) {
      auto it = ids.find(n);
      if (it != ids.end()) return it->second;
      int id = static_cast<int>(names.size());
      ids[n] = id;
      names.push_back(n);
      return id;
    }
  };

  Operand MakeOperand(const AstTerm& t, VarScope* scope) {
    Operand o;
    switch (t.kind) {
      case AstTerm::kVar:
        o.is_var = true;
        o.var = scope->Get(t.text);
        break;
      case AstTerm::kAnon:
        o.is_var = false;
        o.value = kNone;
        break;
      case AstTerm::kString:
        o.value = Intern(t.text);
        break;
      case AstTerm::kNumber:
        o.value = NumVal(t.number);
        break;
    }
    return o;
  }

  Literal MakeAtomLiteral(const AstLiteral& l, VarScope* scope) {
    Literal lit;
    lit.kind = l.kind == AstLiteral::kAtom ? LitKind::kPos : LitKind::kNeg;
    lit.rel = RelOfAtom(l.atom);
    for (const AstTerm& t : l.atom.args) {
      lit.terms.push_back(MakeOperand(t, scope));
      lit.anon.push_back(t.kind == AstTerm::kAnon);
    }
    return lit;
  }

  void CheckVarCount(int r, const VarScope& s) {
    if (s.names.size() > static_cast<size_t>(kMaxVars)) {
      Fail(ErrorCode::kUnsupported, r, 0,
           "the rule has " + std::to_string(s.names.size()) +
               " variables; at most 32 are supported");
    }
  }

  void BuildUserRule(int r) {
    const AstRule& rule = p_->ast[r];
    IRule ir;
    ir.user_rule = r;
    ir.head_rel = p_->derived.at(rule.head.pred);
    VarScope scope;
    for (const AstTerm& t : rule.head.args)
      ir.head.push_back(MakeOperand(t, &scope));
    auto& deps = p_->deps[rule.head.pred];
    for (size_t li = 0; li < rule.body.size(); ++li) {
      const AstLiteral& l = rule.body[li];
      Literal lit;
      switch (l.kind) {
        case AstLiteral::kAtom:
        case AstLiteral::kNegated:
          lit = MakeAtomLiteral(l, &scope);
          deps.insert({l.atom.pred, l.kind == AstLiteral::kNegated});
          break;
        case AstLiteral::kCompare:
          lit.kind = LitKind::kCmp;
          lit.op = l.op;
          lit.lhs = MakeOperand(l.lhs, &scope);
          lit.rhs = MakeOperand(l.rhs, &scope);
          break;
        case AstLiteral::kAggregate:
          lit.kind = LitKind::kAgg;
          lit.agg = BuildAggregate(r, static_cast<int>(li), &scope);
          break;
      }
      lit.user_literal = static_cast<int>(li);
      ir.body.push_back(lit);
    }
    CheckVarCount(r, scope);
    ir.num_vars = static_cast<int>(scope.names.size());
    ir.var_names = scope.names;
    int id = static_cast<int>(p_->rules.size());
    for (const Literal& lit : ir.body) {
      if (lit.kind == LitKind::kAgg) p_->aggs[lit.agg].rule = id;
    }
    p_->rels[ir.head_rel].head_rules.push_back(id);
    p_->rules.push_back(std::move(ir));
  }

  int BuildAggregate(int r, int li, VarScope* outer) {
    const AstRule& rule = p_->ast[r];
    const AstAggregate& a = rule.body[li].agg[0];
    auto& deps = p_->deps[rule.head.pred];
    // Which aggregate-body variables are shared with the rest of the rule.
    std::set<std::string> elsewhere;
    for (const AstTerm& t : rule.head.args) {
      if (t.kind == AstTerm::kVar) elsewhere.insert(t.text);
    }
    for (size_t lj = 0; lj < rule.body.size(); ++lj) {
      if (static_cast<int>(lj) == li) continue;
      for (auto& [v, c] : OuterVarsOf(rule.body[lj])) elsewhere.insert(v);
    }
    IRule sol;
    sol.user_rule = -1;
    VarScope scope;
    std::vector<std::string> group, cols;
    // Group variables in order of first appearance in the aggregate body.
    for (const AstLiteral& l : a.body) {
      if (l.kind != AstLiteral::kAtom) continue;
      for (const AstTerm& t : l.atom.args) {
        if (t.kind == AstTerm::kVar && elsewhere.count(t.text) &&
            std::find(group.begin(), group.end(), t.text) == group.end()) {
          group.push_back(t.text);
        }
      }
    }
    cols = group;
    Aggregate agg;
    agg.kind = a.kind;
    agg.num_group = static_cast<int>(group.size());
    for (const std::string& z : a.member_vars) {
      auto it = std::find(cols.begin(), cols.end(), z);
      if (it == cols.end()) {
        cols.push_back(z);
        agg.member_cols.push_back(static_cast<int>(cols.size()) - 1);
      } else {
        agg.member_cols.push_back(static_cast<int>(it - cols.begin()));
      }
    }
    if (!a.value_var.empty()) {
      auto it = std::find(cols.begin(), cols.end(), a.value_var);
      if (it == cols.end()) {
        cols.push_back(a.value_var);
        agg.value_col = static_cast<int>(cols.size()) - 1;
      } else {
        agg.value_col = static_cast<int>(it - cols.begin());
      }
    }
    if (cols.size() > static_cast<size_t>(kMaxArity)) {
      Fail(ErrorCode::kUnsupported, r, a.column,
           "`" + a.text + "` has " + std::to_string(cols.size()) +
               " group, member and value variables; at most 4 are supported");
    }
    for (const std::string& c : cols) {
      Operand o;
      o.is_var = true;
      o.var = scope.Get(c);
      sol.head.push_back(o);
    }
    for (const AstLiteral& l : a.body) {
      Literal lit;
      if (l.kind == AstLiteral::kAtom) {
        lit = MakeAtomLiteral(l, &scope);
        deps.insert({l.atom.pred, true});
      } else {
        lit.kind = LitKind::kCmp;
        lit.op = l.op;
        lit.lhs = MakeOperand(l.lhs, &scope);
        lit.rhs = MakeOperand(l.rhs, &scope);
      }
      sol.body.push_back(lit);
    }
    CheckVarCount(r, scope);
    sol.num_vars = static_cast<int>(scope.names.size());
    sol.var_names = scope.names;
    int agg_id = static_cast<int>(p_->aggs.size());
    const char* kname = a.kind == AggKind::kCount ? "count"
                        : a.kind == AggKind::kMin ? "min"
                                                  : "max";
    int sol_rel = AddRel(std::string(kname) + "#" + std::to_string(agg_id) +
                             " of " + p_->texts[r].location,
                         RelKind::kSol, static_cast<int>(cols.size()), "");
    p_->rels[sol_rel].agg = agg_id;
    sol.head_rel = sol_rel;
    p_->rels[sol_rel].head_rules.push_back(static_cast<int>(p_->rules.size()));
    sol.user_rule = -1;
    sol_owner_[sol_rel] = r;
    p_->rules.push_back(std::move(sol));
    agg.sol_rel = sol_rel;
    for (const std::string& g : group) agg.group_vars.push_back(outer->Get(g));
    if (!a.result_var.empty()) {
      agg.result_var = outer->Get(a.result_var);
    } else {
      agg.op = a.op;
      agg.threshold = MakeOperand(a.threshold, outer);
    }
    agg.text = a.text;
    p_->aggs.push_back(agg);
    return agg_id;
  }

  void BuildClassRules() {
    for (const auto& [c, contributors] : isa_contributors_) {
      int isa = p_->isa.at(c);
      auto add = [&](int body_rel) {
        IRule ir;
        ir.head_rel = isa;
        Operand x;
        x.is_var = true;
        x.var = 0;
        ir.head.push_back(x);
        Literal lit;
        lit.kind = LitKind::kPos;
        lit.rel = body_rel;
        lit.terms.push_back(x);
        lit.anon.push_back(false);
        ir.body.push_back(lit);
        ir.num_vars = 1;
        ir.var_names = {"x"};
        p_->rels[isa].head_rules.push_back(static_cast<int>(p_->rules.size()));
        p_->rules.push_back(std::move(ir));
      };
      auto base = p_->class_base.find(c);
      if (base != p_->class_base.end()) add(base->second);
      for (const std::string& d : contributors) add(p_->derived.at(d));
    }
  }

  // Tarjan's strongly connected components over relations, edges body -> head.
  void Stratify() {
    int n = static_cast<int>(p_->rels.size());
    std::vector<std::vector<int>> out(n);
    for (const IRule& r : p_->rules) {
      for (const Literal& l : r.body) {
        if (l.kind == LitKind::kPos || l.kind == LitKind::kNeg)
          out[l.rel].push_back(r.head_rel);
        if (l.kind == LitKind::kAgg)
          out[p_->aggs[l.agg].sol_rel].push_back(r.head_rel);
      }
    }
    std::vector<int> index(n, -1), low(n, 0), comp(n, -1);
    std::vector<bool> on(n, false);
    std::vector<int> stack;
    std::vector<std::vector<int>> sccs;
    int counter = 0;
    std::function<void(int)> strong = [&](int v) {
      index[v] = low[v] = counter++;
      stack.push_back(v);
      on[v] = true;
      for (int w : out[v]) {
        if (index[w] < 0) {
          strong(w);
          low[v] = std::min(low[v], low[w]);
        } else if (on[w]) {
          low[v] = std::min(low[v], index[w]);
        }
      }
      if (low[v] == index[v]) {
        std::vector<int> scc;
        int w;
        do {
          w = stack.back();
          stack.pop_back();
          on[w] = false;
          scc.push_back(w);
        } while (w != v);
        sccs.push_back(scc);
      }
    };
    for (int v = 0; v < n; ++v) {
      if (index[v] < 0) strong(v);
    }
    std::reverse(sccs.begin(), sccs.end());  // sources first
    for (const auto& scc : sccs) {
      bool has_rules = false;
      for (int rel : scc) has_rules |= !p_->rels[rel].head_rules.empty();
      if (!has_rules) continue;
      int cid = static_cast<int>(p_->components.size());
      Component c;
      c.rels = scc;
      std::sort(c.rels.begin(), c.rels.end());
      for (int rel : scc) {
        comp[rel] = cid;
        p_->rels[rel].component = cid;
        for (int ri : p_->rels[rel].head_rules) c.rules.push_back(ri);
      }
      std::sort(c.rules.begin(), c.rules.end());
      p_->components.push_back(c);
    }
    for (Component& c : p_->components) {
      int cid = static_cast<int>(&c - p_->components.data());
      std::set<int> in_rels, in_aggs, users;
      for (int ri : c.rules) {
        const IRule& r = p_->rules[ri];
        if (r.user_rule >= 0) users.insert(r.user_rule);
        auto owner = sol_owner_.find(r.head_rel);
        if (owner != sol_owner_.end()) users.insert(owner->second);
        for (const Literal& l : r.body) {
          if (l.kind == LitKind::kPos || l.kind == LitKind::kNeg) {
            if (comp[l.rel] == cid) {
              c.recursive = true;
            } else {
              in_rels.insert(l.rel);
            }
          }
          if (l.kind == LitKind::kAgg) in_aggs.insert(l.agg);
        }
      }
      c.input_rels.assign(in_rels.begin(), in_rels.end());
      c.input_aggs.assign(in_aggs.begin(), in_aggs.end());
      c.user_rules.assign(users.begin(), users.end());
      if (c.rels.size() > 1) c.recursive = true;
    }
    // Negation and aggregates only over lower components.
    for (const IRule& r : p_->rules) {
      int hc = comp[r.head_rel];
      for (const Literal& l : r.body) {
        int bc = -2;
        if (l.kind == LitKind::kNeg) bc = comp[l.rel];
        if (l.kind == LitKind::kAgg) bc = comp[p_->aggs[l.agg].sol_rel];
        if (bc != hc) continue;
        const Component& c = p_->components[hc];
        int where = r.user_rule >= 0 ? r.user_rule : sol_owner_.at(r.head_rel);
        std::string lit_text =
            r.user_rule >= 0 ? p_->ast[r.user_rule].body[l.user_literal].text
                             : std::string("its aggregate");
        std::string names;
        for (int u : c.user_rules) {
          if (!names.empty()) names += ", ";
          names += p_->texts[u].location + " `" + Text(u) + "`";
        }
        throw Error(ErrorCode::kCycle, p_->texts[where].location,
                    "cycle through " +
                        std::string(l.kind == LitKind::kNeg ? "negation"
                                                            : "an aggregate") +
                        " at `" + lit_text +
                        "`; the rules in the cycle: " + names);
      }
    }
  }

  // Greedy join order from the bound variables: filters as soon as their
  // variables are bound, then the atom with the most bound positions.
  Step AtomStep(const IRule& r, int li, std::vector<bool>* bound) {
    const Literal& l = r.body[li];
    Step s;
    s.lit = li;
    std::vector<bool> local(r.num_vars, false);
    for (size_t k = 0; k < l.terms.size(); ++k) {
      const Operand& t = l.terms[k];
      Arg a;
      if (l.anon[k]) {
        a.op = ArgOp::kAnon;
      } else if (!t.is_var) {
        a.op = ArgOp::kConst;
        a.value = t.value;
        s.mask |= static_cast<uint8_t>(1u << k);
      } else if ((*bound)[t.var]) {
        a.op = ArgOp::kCheck;
        a.var = t.var;
        s.mask |= static_cast<uint8_t>(1u << k);
      } else if (local[t.var]) {
        a.op = ArgOp::kCheckLocal;
        a.var = t.var;
      } else {
        a.op = ArgOp::kBind;
        a.var = t.var;
        local[t.var] = true;
      }
      s.args.push_back(a);
    }
    for (int v = 0; v < r.num_vars; ++v) {
      if (local[v]) (*bound)[v] = true;
    }
    return s;
  }

  bool Ready(const IRule& r, const Literal& l,
             const std::vector<bool>& bound) const {
    auto ok = [&](const Operand& o) { return !o.is_var || bound[o.var]; };
    switch (l.kind) {
      case LitKind::kPos:
        return false;
      case LitKind::kNeg:
        for (size_t k = 0; k < l.terms.size(); ++k) {
          if (!l.anon[k] && !ok(l.terms[k])) return false;
        }
        return true;
      case LitKind::kCmp:
        return ok(l.lhs) && ok(l.rhs);
      case LitKind::kAgg: {
        const Aggregate& a = p_->aggs[l.agg];
        for (int v : a.group_vars) {
          if (!bound[v]) return false;
        }
        if (a.result_var < 0) return ok(a.threshold);
        return true;
      }
    }
    (void)r;
    return false;
  }

  void Complete(IRule& r, Plan* plan, std::vector<bool> bound,
                std::vector<bool> done) {
    auto& rels = p_->rels;
    while (true) {
      bool progress = false;
      for (size_t li = 0; li < r.body.size(); ++li) {
        if (done[li] || !Ready(r, r.body[li], bound)) continue;
        const Literal& l = r.body[li];
        Step s;
        s.lit = static_cast<int>(li);
        if (l.kind == LitKind::kNeg) {
          s = AtomStep(r, static_cast<int>(li), &bound);
          uint8_t full = static_cast<uint8_t>((1u << l.terms.size()) - 1);
          if (s.mask != 0 && s.mask != full) rels[l.rel].masks.insert(s.mask);
        }
        if (l.kind == LitKind::kAgg) {
          // mask 1: the step binds the result variable (else checks it).
          const Aggregate& a = p_->aggs[l.agg];
          if (a.result_var >= 0) {
            s.mask = bound[a.result_var] ? 0 : 1;
            bound[a.result_var] = true;
          }
        }
        plan->steps.push_back(s);
        done[li] = true;
        progress = true;
      }
      int best = -1, best_score = -1000;
      for (size_t li = 0; li < r.body.size(); ++li) {
        if (done[li] || r.body[li].kind != LitKind::kPos) continue;
        const Literal& l = r.body[li];
        int nb = 0;
        for (size_t k = 0; k < l.terms.size(); ++k) {
          if (l.anon[k]) continue;
          if (!l.terms[k].is_var || bound[l.terms[k].var]) ++nb;
        }
        int score = nb * 10 - static_cast<int>(l.terms.size());
        if (nb == static_cast<int>(l.terms.size())) score += 1000;
        if (score > best_score) {
          best_score = score;
          best = static_cast<int>(li);
        }
      }
      if (best < 0) {
        if (!progress) break;
        continue;
      }
      Step s = AtomStep(r, best, &bound);
      const Literal& l = r.body[best];
      uint8_t full = static_cast<uint8_t>((1u << l.terms.size()) - 1);
      if (s.mask != 0 && s.mask != full) rels[l.rel].masks.insert(s.mask);
      plan->steps.push_back(s);
      done[best] = true;
    }
    for (size_t li = 0; li < r.body.size(); ++li) SEMAP_DEMAND(done[li]);
  }

  void BuildPlans(IRule& r) {
    int n = static_cast<int>(r.body.size());
    r.trigger_plans.assign(n, Plan{});
    for (int li = 0; li < n; ++li) {
      const Literal& l = r.body[li];
      if (l.kind == LitKind::kCmp) continue;
      std::vector<bool> bound(r.num_vars, false), done(n, false);
      Plan plan;
      Step s;
      if (l.kind == LitKind::kAgg) {
        s.lit = li;
        s.trigger = true;
        for (int v : p_->aggs[l.agg].group_vars) bound[v] = true;
      } else {
        s = AtomStep(r, li, &bound);
        s.trigger = true;
        // The trigger tuple is matched, not looked up: every position checks.
        s.mask = 0;
        if (l.kind == LitKind::kPos) done[li] = true;
      }
      plan.steps.push_back(s);
      Complete(r, &plan, bound, done);
      r.trigger_plans[li] = std::move(plan);
    }
    std::vector<bool> bound(r.num_vars, false), done(n, false);
    Complete(r, &r.full_plan, bound, done);
    for (const Operand& h : r.head) {
      if (h.is_var) bound[h.var] = true;
    }
    Complete(r, &r.head_plan, bound, done);
  }

  std::shared_ptr<CompiledProgram> p_;
  std::map<std::string, int> head_arity_, head_first_;
  std::set<std::string> class_atoms_;
  std::map<std::string, int> class_rel_;
  std::map<std::string, std::vector<std::string>> isa_contributors_;
  std::map<int, int> sol_owner_;
  std::map<std::string, uint32_t> sym_;
};

}  // namespace
}  // namespace internal

Program::Program(std::shared_ptr<const internal::CompiledProgram> compiled)
    : compiled_(std::move(compiled)) {}
Program::~Program() = default;

int Program::num_rules() const {
  return static_cast<int>(compiled_->texts.size());
}
const std::string& Program::rule_text(int i) const {
  return compiled_->texts.at(i).text;
}
const std::string& Program::rule_location(int i) const {
  return compiled_->texts.at(i).location;
}
const std::string& Program::rule_head(int i) const {
  return compiled_->heads.at(i);
}

std::vector<std::vector<int>> Program::strata() const {
  std::vector<std::vector<int>> out;
  for (const auto& c : compiled_->components) {
    std::vector<int> users;
    for (int ri : c.rules) {
      int u = compiled_->rules[ri].user_rule;
      if (u >= 0) users.push_back(u);
    }
    if (!users.empty()) out.push_back(users);
  }
  return out;
}

bool Program::stratum_is_recursive(int stratum) const {
  int k = 0;
  for (const auto& c : compiled_->components) {
    bool has_user = false;
    for (int ri : c.rules) has_user |= compiled_->rules[ri].user_rule >= 0;
    if (!has_user) continue;
    if (k == stratum) return c.recursive;
    ++k;
  }
  return false;
}

std::vector<std::string> Program::derived_classes() const {
  std::vector<std::string> out;
  for (const auto& [name, rel] : compiled_->derived) {
    if (compiled_->rels[rel].arity == 1) out.push_back(name);
  }
  return out;
}

std::vector<std::string> Program::derived_relations() const {
  std::vector<std::string> out;
  for (const auto& [name, rel] : compiled_->derived) {
    if (compiled_->rels[rel].arity == 2) out.push_back(name);
  }
  return out;
}

std::vector<std::string> Program::relations_used() const {
  return {compiled_->relations_used.begin(), compiled_->relations_used.end()};
}

std::vector<std::string> Program::classes_used() const {
  return {compiled_->classes_used.begin(), compiled_->classes_used.end()};
}

bool Program::IsDerived(const std::string& pred) const {
  return compiled_->derived.count(pred) > 0;
}

std::map<std::string, bool> Program::Dependencies(
    const std::string& pred) const {
  const auto& deps = compiled_->deps;
  // States (predicate, passed a negation or an aggregate); depth first.
  std::map<std::string, bool> out;
  std::set<std::pair<std::string, bool>> seen;
  std::vector<std::pair<std::string, bool>> work{{pred, false}};
  while (!work.empty()) {
    auto [p, neg] = work.back();
    work.pop_back();
    auto it = deps.find(p);
    if (it == deps.end()) continue;
    for (const auto& [q, qneg] : it->second) {
      std::pair<std::string, bool> next{q, neg || qneg};
      out[q] = out[q] || next.second;
      if (seen.insert(next).second) work.push_back(next);
    }
  }
  return out;
}

bool Program::DependsOn(const std::string& pred, const std::string& on,
                        bool* through_negation) const {
  std::map<std::string, bool> all = Dependencies(pred);
  auto it = all.find(on);
  if (through_negation) *through_negation = it != all.end() && it->second;
  return it != all.end();
}

namespace {

// Whether the body holds a positive class atom at or below `cls` on `var`.
bool RequiresClass(const internal::CompiledProgram& p,
                   const internal::AstRule& rule, const std::string& var,
                   const std::string& cls) {
  for (const internal::AstLiteral& l : rule.body) {
    if (l.kind != internal::AstLiteral::kAtom || l.atom.args.size() != 1) {
      continue;
    }
    const internal::AstTerm& t = l.atom.args[0];
    if (t.kind == internal::AstTerm::kVar && t.text == var &&
        p.IsSubclass(l.atom.pred, cls)) {
      return true;
    }
  }
  return false;
}

// The predicates a body names directly, with whether negated or aggregated.
void BodyPredicates(const std::vector<internal::AstLiteral>& body, bool neg,
                    std::map<std::string, bool>* out) {
  for (const internal::AstLiteral& l : body) {
    switch (l.kind) {
      case internal::AstLiteral::kAtom:
      case internal::AstLiteral::kNegated: {
        bool& n = (*out)[l.atom.pred];
        n = n || neg || l.kind == internal::AstLiteral::kNegated;
        break;
      }
      case internal::AstLiteral::kAggregate:
        for (const internal::AstAggregate& a : l.agg) {
          BodyPredicates(a.body, true, out);
        }
        break;
      case internal::AstLiteral::kCompare:
        break;
    }
  }
}

}  // namespace

std::vector<MemberSource> Program::MemberSources(const std::string& cls) const {
  const internal::CompiledProgram& p = *compiled_;
  std::vector<MemberSource> out;
  for (size_t r = 0; r < p.ast.size(); ++r) {
    const internal::AstRule& rule = p.ast[r];
    if (rule.head.args.size() != 1 || !p.IsSubclass(rule.head.pred, cls)) {
      continue;
    }
    const internal::AstTerm& head = rule.head.args[0];
    if (head.kind == internal::AstTerm::kVar &&
        RequiresClass(p, rule, head.text, cls)) {
      continue;
    }
    MemberSource source;
    source.rule = static_cast<int>(r);
    std::map<std::string, bool> direct;
    BodyPredicates(rule.body, false, &direct);
    for (const auto& [pred, neg] : direct) {
      source.reads[pred] = source.reads[pred] || neg;
      for (const auto& [q, qneg] : Dependencies(pred)) {
        source.reads[q] = source.reads[q] || neg || qneg;
      }
    }
    out.push_back(std::move(source));
  }
  return out;
}

const Schema& Program::schema() const {
  return compiled_->schema;
}

Program Compile(const std::vector<RuleText>& rules, const Schema& schema) {
  return Program(internal::Compiler(rules, schema).Run());
}

}  // namespace semap::rules
