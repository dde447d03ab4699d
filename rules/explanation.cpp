// SPDX-License-Identifier: Apache-2.0
// Renderings of an Explanation: an indented text tree and a JSON object.
#include <nlohmann/json.hpp>
#include <string>

#include "rules/evaluator.h"

namespace semap::rules {
namespace {

const char* KindName(Explanation::Kind k) {
  switch (k) {
    case Explanation::Kind::kDerived:
      return "derived";
    case Explanation::Kind::kNotDerived:
      return "not_derived";
    case Explanation::Kind::kRuleFails:
      return "rule_fails";
    case Explanation::Kind::kBase:
      return "relation";
    case Explanation::Kind::kClass:
      return "class";
    case Explanation::Kind::kNegation:
      return "negation";
    case Explanation::Kind::kComparison:
      return "comparison";
    case Explanation::Kind::kAggregate:
      return "aggregate";
  }
  return "?";
}

void Text(const Explanation& e, int depth, std::string* out) {
  out->append(static_cast<size_t>(depth) * 2, ' ');
  *out += e.text;
  if (e.kind == Explanation::Kind::kDerived && !e.rule_text.empty()) {
    *out += ": " + e.rule_text;
  }
  if (!e.bindings.empty()) {
    *out += "  {";
    for (size_t i = 0; i < e.bindings.size(); ++i) {
      if (i) *out += ", ";
      *out += e.bindings[i].first + "=" + e.bindings[i].second;
    }
    *out += "}";
  }
  if (!e.members.empty()) {
    *out += "  [";
    for (size_t i = 0; i < e.members.size(); ++i) {
      if (i) *out += "; ";
      *out += e.members[i];
    }
    *out += "]";
  }
  *out += "\n";
  for (const Explanation& c : e.children) Text(c, depth + 1, out);
}

nlohmann::json Json(const Explanation& e) {
  nlohmann::json j;
  j["kind"] = KindName(e.kind);
  j["holds"] = e.holds;
  j["text"] = e.text;
  if (!e.pred.empty()) j["pred"] = e.pred;
  if (!e.subject.empty()) j["subject"] = e.subject;
  if (!e.object.empty()) j["object"] = e.object;
  if (std::holds_alternative<double>(e.value))
    j["value"] = std::get<double>(e.value);
  if (std::holds_alternative<std::string>(e.value))
    j["value"] = std::get<std::string>(e.value);
  if (e.rule_index >= 0) {
    j["rule"] = {{"index", e.rule_index},
                 {"text", e.rule_text},
                 {"location", e.rule_location}};
  }
  if (!e.bindings.empty()) {
    nlohmann::json b = nlohmann::json::object();
    for (const auto& [k, v] : e.bindings) b[k] = v;
    j["bindings"] = b;
  }
  if (!e.members.empty()) j["members"] = e.members;
  if (!e.children.empty()) {
    nlohmann::json c = nlohmann::json::array();
    for (const Explanation& x : e.children) c.push_back(Json(x));
    j["children"] = c;
  }
  return j;
}

}  // namespace

std::string Explanation::ToText() const {
  std::string out;
  Text(*this, 0, &out);
  return out;
}

std::string Explanation::ToJson() const {
  return Json(*this).dump();
}

}  // namespace semap::rules
