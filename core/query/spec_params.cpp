// SPDX-License-Identifier: Apache-2.0
// DecodeSpecParams and CheckSpecDesc: the catalogue's parameter rules.
#include "core/query/spec_params.h"

#include <cmath>
#include <sstream>

namespace semap {
namespace {

std::string Quote(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string Num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// `only on takes it`, `only the metric tests, on take it`, ...
std::string WhoTakes(Param p) {
  std::string names;
  int n = 0;
  for (const TestInfo& t : TestCatalogue()) {
    if ((t.takes & ParamBit(p)) == 0) continue;
    names += (names.empty() ? "" : ", ") + std::string(t.name);
    ++n;
  }
  return "only " + names + (n == 1 ? " takes it" : " take it");
}

// The rule a value breaks, or empty.
std::string RangeProblem(ParamType type, double v) {
  if (type == ParamType::kNonNegative || type == ParamType::kMargins) {
    if (v < 0.0) return "must not be negative, got " + Num(v);
  }
  if (type == ParamType::kPositive && !(v > 0.0)) {
    return "must be positive, got " + Num(v);
  }
  return {};
}

// The index of `text` in the choices, or -1 with the message in *problem.
int Choice(const ParamInfo& info, const std::string& text,
           std::string* problem) {
  std::string list;
  for (size_t i = 0; i < info.choices.size(); ++i) {
    if (text == info.choices[i]) return static_cast<int>(i);
    list += (list.empty() ? "" : " | ") + std::string(info.choices[i]);
  }
  *problem = "unknown value " + Quote(text) + " (expected " + list + ")";
  return -1;
}

double ReadNumber(ParamSource& src, const ParamInfo& info,
                  const std::string& key) {
  const double v = src.Number(key);
  const std::string problem = RangeProblem(info.type, v);
  if (!problem.empty()) src.Fail(ErrorCode::kBadValue, key, problem);
  return v;
}

void ReadMargins(ParamSource& src, const ParamInfo& info,
                 RelationSpecDesc* spec) {
  const std::string key = info.name;
  if (src.IsMap(key)) {
    src.CheckKeys(key, {"enter", "exit"});
    for (const char* part : {"enter", "exit"}) {
      const std::string sub = key + "." + part;
      if (!src.Has(sub)) {
        src.Fail(ErrorCode::kMissingField, key,
                 std::string("missing field `") + part + "`");
        continue;
      }
      const double v = ReadNumber(src, info, sub);
      (part[1] == 'n' ? spec->hysteresis_enter : spec->hysteresis_exit) = v;
    }
    return;
  }
  const double v = ReadNumber(src, info, key);
  spec->hysteresis_enter = v;
  spec->hysteresis_exit = v;
}

template <class E>
void ReadChoice(ParamSource& src, const ParamInfo& info, std::optional<E>* out) {
  std::string problem;
  const int i = Choice(info, src.Text(info.name), &problem);
  if (i < 0) {
    src.Fail(ErrorCode::kBadValue, info.name, problem);
    return;
  }
  *out = static_cast<E>(i);
}

void ReadParam(ParamSource& src, const ParamInfo& info, RelationSpecDesc* s) {
  const std::string key = info.name;
  switch (info.param) {
    case Param::kRange: s->range = ReadNumber(src, info, key); break;
    case Param::kGap: s->gap = ReadNumber(src, info, key); break;
    case Param::kScale: s->scale = ReadNumber(src, info, key); break;
    case Param::kThreshold: s->threshold = ReadNumber(src, info, key); break;
    case Param::kMode: ReadChoice(src, info, &s->mode); break;
    case Param::kModel: ReadChoice(src, info, &s->model); break;
    case Param::kFrame: ReadChoice(src, info, &s->frame); break;
    case Param::kHysteresis: ReadMargins(src, info, s); break;
    case Param::kPerLink: s->per_link = src.Bool(key); break;
    case Param::kBind: s->bind = src.Bool(key); break;
  }
}

// Whether the description sets the parameter.
bool IsSet(const RelationSpecDesc& d, Param p) {
  switch (p) {
    case Param::kRange: return d.range.has_value();
    case Param::kGap: return d.gap.has_value();
    case Param::kMode: return d.mode.has_value();
    case Param::kModel: return d.model.has_value();
    case Param::kScale: return d.scale.has_value();
    case Param::kFrame: return d.frame.has_value();
    case Param::kHysteresis:
      return d.hysteresis_enter.has_value() || d.hysteresis_exit.has_value();
    case Param::kThreshold: return d.threshold.has_value();
    case Param::kPerLink: return d.per_link.has_value();
    case Param::kBind: return d.bind.has_value();
  }
  return false;
}

// The values of a parameter a description sets (for range checks).
std::vector<double> Numbers(const RelationSpecDesc& d, Param p) {
  switch (p) {
    case Param::kRange: return {*d.range};
    case Param::kGap: return {*d.gap};
    case Param::kScale: return {*d.scale};
    case Param::kThreshold: return {*d.threshold};
    case Param::kHysteresis:
      return {d.hysteresis_enter.value_or(0.0), d.hysteresis_exit.value_or(0.0)};
    default: return {};
  }
}

std::string NotTaken(const TestInfo& t, Param p) {
  return "test " + Quote(t.name) + " takes no `" +
         GetParamInfo(p).name + "` (" + WhoTakes(p) + ")";
}

std::string Required(const TestInfo& t, Param p) {
  return "test " + Quote(t.name) + " requires `" + GetParamInfo(p).name + "`";
}

}  // namespace

std::vector<std::string_view> SplitDottedKey(std::string_view key) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string_view::npos) return parts;
    start = dot + 1;
  }
}

void DecodeSpecParams(ParamSource& src, RelationSpecDesc* spec,
                      ParamSet allowed) {
  const TestInfo* t = FindTest(spec->test);
  SEMAP_DEMAND(t != nullptr);
  for (const ParamInfo& info : ParamCatalogue()) {
    const ParamSet bit = ParamBit(info.param);
    if (!src.Has(info.name)) {
      if ((t->required & bit) != 0) {
        src.Fail(ErrorCode::kMissingField, "", Required(*t, info.param));
      }
      continue;
    }
    if ((allowed & bit) == 0) {
      src.Fail(ErrorCode::kBadValue, info.name,
               std::string("`") + info.name + "` is not an option here");
      continue;
    }
    if ((t->takes & bit) == 0) {
      src.Fail(ErrorCode::kBadValue, info.name, NotTaken(*t, info.param));
      continue;
    }
    ReadParam(src, info, spec);
  }
}

const std::vector<std::string_view>& SpecKeys() {
  static const std::vector<std::string_view> kKeys = [] {
    std::vector<std::string_view> keys = {"name", "test", "subject", "object"};
    for (const ParamInfo& p : ParamCatalogue()) keys.push_back(p.name);
    return keys;
  }();
  return kKeys;
}

std::string UnknownTestMessage(const std::string& name) {
  return "unknown test " + Quote(name) + " (expected one of: " +
         TestNameList() + ")";
}

std::string UnknownKindMessage(const std::string& name) {
  return "unknown geometry kind " + Quote(name) + " (expected " +
         KindNameList() + ")";
}

std::vector<ErrorInfo> CheckSpecDesc(const RelationSpecDesc& desc,
                                     const std::string& where) {
  std::vector<ErrorInfo> errors;
  auto fail = [&](ErrorCode code, const std::string& message) {
    errors.push_back(ErrorInfo{code, where, message});
  };
  const TestInfo* t = FindTest(desc.test);
  if (t == nullptr) {
    fail(ErrorCode::kBadValue, UnknownTestMessage(desc.test));
    return errors;
  }
  for (const ParamInfo& info : ParamCatalogue()) {
    const ParamSet bit = ParamBit(info.param);
    if (!IsSet(desc, info.param)) {
      if ((t->required & bit) != 0) {
        fail(ErrorCode::kMissingField, Required(*t, info.param));
      }
      continue;
    }
    if ((t->takes & bit) == 0) {
      fail(ErrorCode::kBadValue, NotTaken(*t, info.param));
      continue;
    }
    for (double v : Numbers(desc, info.param)) {
      if (!std::isfinite(v)) {
        fail(ErrorCode::kNotANumber,
             std::string("`") + info.name + "` is not a finite number");
        continue;
      }
      const std::string problem = RangeProblem(info.type, v);
      if (!problem.empty()) {
        fail(ErrorCode::kBadValue, std::string("`") + info.name + "` " + problem);
      }
    }
  }
  const GeometryKind s = desc.subject.geometry.value_or(t->default_kind);
  const GeometryKind o = desc.object.geometry.value_or(t->default_kind);
  if (auto problem = CheckKinds(t->kind, s, o)) {
    fail(ErrorCode::kBadValue, *problem);
  }
  return errors;
}

TestParams ToTestParams(const RelationSpecDesc& desc) {
  TestParams p;
  p.range = desc.range;
  p.gap = desc.gap.value_or(kDefaultOnGap);
  p.mode = desc.mode.value_or(Mode::kStrict);
  p.model = desc.model.value_or(DirectionModel::kProjection);
  p.scale = desc.scale.value_or(1.0);
  p.frame = desc.frame.value_or(FrameMode::kIntrinsic);
  return p;
}

}  // namespace semap
