// SPDX-License-Identifier: Apache-2.0
// ParseQueryOptions: text options -> Query or NearestQuery.
#include "core/query/query_options.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "core/common/error.h"
#include "core/query/spec_params.h"

namespace semap {
namespace {

// Names options for messages: `--subject-geometry` or `subject_geometry`.
class Namer {
 public:
  explicit Namer(OptionNames names) : names_(names) {}
  std::string operator()(std::string_view field) const {
    if (names_ == OptionNames::kFields) return std::string(field);
    std::string out = "--";
    for (char c : field) out += c == '_' ? '-' : c;
    return out;
  }

 private:
  OptionNames names_;
};

[[noreturn]] void Bad(const std::string& option, const std::string& message) {
  throw Error(ErrorCode::kBadValue, option, message);
}

double ParseNumber(const std::string& option, const std::string& text) {
  double v = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || text.empty()) {
    Bad(option, "\"" + text + "\" is not a number");
  }
  if (!std::isfinite(v)) Bad(option, "\"" + text + "\" is not finite");
  return v;
}

double ParseNonNegative(const std::string& option, const std::string& text) {
  const double v = ParseNumber(option, text);
  if (v < 0) Bad(option, "must not be negative, got " + text);
  return v;
}

size_t ParseCount(const std::string& option, const std::string& text) {
  size_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || text.empty()) {
    Bad(option, "\"" + text + "\" is not a whole number >= 0");
  }
  return v;
}

GeometryKind ParseKind(const std::string& option, const std::string& text) {
  const std::optional<GeometryKind> k = ParseGeometryKind(text);
  if (!k) Bad(option, UnknownKindMessage(text));
  return *k;
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    out.push_back(text.substr(start, comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

// The test parameters of the options as DecodeSpecParams reads them.
class OptionParams final : public ParamSource {
 public:
  OptionParams(const QueryOptions& o, const Namer& name) : o_(o), name_(name) {}
  bool Has(std::string_view key) const override { return At(key) != nullptr; }
  bool IsMap(std::string_view) const override { return false; }
  void CheckKeys(std::string_view,
                 std::initializer_list<std::string_view>) override {}
  double Number(std::string_view key) override {
    return ParseNumber(name_(key), *At(key));
  }
  bool Bool(std::string_view key) override {
    Bad(name_(key), "is a flag");
  }
  std::string Text(std::string_view key) override { return *At(key); }
  void Fail(ErrorCode code, std::string_view key,
            const std::string& message) override {
    throw Error(code, key.empty() ? name_("test") : name_(key), message);
  }

 private:
  const std::string* At(std::string_view key) const {
    const std::string* v = nullptr;
    if (key == "range") v = &o_.range;
    if (key == "gap") v = &o_.gap;
    if (key == "mode") v = &o_.mode;
    if (key == "model") v = &o_.model;
    if (key == "scale") v = &o_.scale;
    if (key == "frame") v = &o_.frame;
    return v != nullptr && !v->empty() ? v : nullptr;
  }
  const QueryOptions& o_;
  const Namer& name_;
};

constexpr ParamSet kQueryParams =
    ParamBit(Param::kRange) | ParamBit(Param::kGap) | ParamBit(Param::kMode) |
    ParamBit(Param::kModel) | ParamBit(Param::kScale) | ParamBit(Param::kFrame);

// The geometry kind of one side: its own option, else --geometry, else the
// test's default.
GeometryKind SideKind(const QueryOptions& o, const Namer& name,
                      const std::string& own_field, const std::string& own,
                      GeometryKind fallback) {
  if (!own.empty()) return ParseKind(name(own_field), own);
  if (!o.geometry.empty()) return ParseKind(name("geometry"), o.geometry);
  return fallback;
}

// Options that only one kind of query uses.
void RefuseOptions(const Namer& name,
                   std::initializer_list<std::pair<const char*, const std::string*>>
                       options,
                   const std::string& why) {
  for (const auto& [field, value] : options) {
    if (!value->empty()) Bad(name(field), why);
  }
}

NearestQuery ParseNearest(const World& world, const QueryOptions& o,
                          const Namer& name) {
  RefuseOptions(name,
                {{"test", &o.test}, {"object", &o.object},
                 {"object_geometry", &o.object_geometry}, {"gap", &o.gap},
                 {"mode", &o.mode}, {"model", &o.model}, {"scale", &o.scale},
                 {"frame", &o.frame}, {"sort", &o.sort}, {"min", &o.min},
                 {"max", &o.max}, {"limit", &o.limit}},
                "is not an option of " + name("nearest_to") +
                    " (it takes " + name("subject") + ", " + name("k") +
                    " and " + name("range") + ")");
  NearestQuery q;
  q.subject = ResolveSide(world, name("subject"), o.subject);
  q.subject.geometry = SideKind(o, name, "subject_geometry", o.subject_geometry,
                                DefaultGeometry(TestKind::kMinDistance));
  q.subject.per_link = o.per_link;
  if (o.nearest_to.find(',') != std::string::npos) {
    const std::vector<std::string> xyz = SplitCommas(o.nearest_to);
    if (xyz.size() != 3) {
      Bad(name("nearest_to"), "a point is x,y,z, got \"" + o.nearest_to + "\"");
    }
    const Vec3 p(ParseNumber(name("nearest_to"), xyz[0]),
                 ParseNumber(name("nearest_to"), xyz[1]),
                 ParseNumber(name("nearest_to"), xyz[2]));
    if (!WithinCoordinateLimit(p)) {
      throw Error(ErrorCode::kTooLarge, name("nearest_to"),
                  "the point " + o.nearest_to +
                      " is beyond the coordinate limit of +-1e9 m");
    }
    q.anchor = p;
  } else {
    const std::optional<FrameId> f = world.frame_tree().Find(o.nearest_to);
    if (!f) {
      throw Error(ErrorCode::kUnknownFrame, name("nearest_to"),
                  "no frame or instance named \"" + o.nearest_to + "\"");
    }
    q.anchor = *f;
  }
  if (!o.range.empty()) q.range = ParseNonNegative(name("range"), o.range);
  if (!o.k.empty()) q.k = ParseCount(name("k"), o.k);
  return q;
}

Query ParsePairs(const World& world, const QueryOptions& o, const Namer& name) {
  if (o.test.empty()) Bad(name("test"), "is required (or use " + name("nearest_to") + ")");
  if (!o.k.empty()) Bad(name("k"), "needs " + name("nearest_to"));
  const TestInfo* info = FindTest(o.test);
  if (info == nullptr) Bad(name("test"), UnknownTestMessage(o.test));
  if (o.object.empty()) Bad(name("object"), "is required");
  Query q;
  q.test = info->kind;
  q.subject = ResolveSide(world, name("subject"), o.subject);
  q.subject.geometry = SideKind(o, name, "subject_geometry", o.subject_geometry,
                                info->default_kind);
  q.subject.per_link = o.per_link;
  q.object = ResolveSide(world, name("object"), o.object);
  q.object.geometry = SideKind(o, name, "object_geometry", o.object_geometry,
                               info->default_kind);
  q.object.per_link = o.per_link;
  if (auto problem = CheckKinds(q.test, q.subject.geometry, q.object.geometry)) {
    Bad(name(o.subject_geometry.empty() && o.object_geometry.empty()
                 ? "geometry"
                 : "subject_geometry"),
        *problem);
  }
  RelationSpecDesc desc;
  desc.test = o.test;
  OptionParams params(o, name);
  DecodeSpecParams(params, &desc, kQueryParams);
  q.params = ToTestParams(desc);
  if (!o.sort.empty()) {
    if (o.sort == "asc") {
      q.sort = SortOrder::kAscending;
    } else if (o.sort == "desc") {
      q.sort = SortOrder::kDescending;
    } else if (o.sort != "none") {
      Bad(name("sort"), "unknown value \"" + o.sort +
                            "\" (expected asc | desc | none)");
    }
  }
  if (!o.min.empty()) q.min_value = ParseNumber(name("min"), o.min);
  if (!o.max.empty()) q.max_value = ParseNumber(name("max"), o.max);
  if (!o.limit.empty()) q.limit = ParseCount(name("limit"), o.limit);
  return q;
}

}  // namespace

Selector ResolveSide(const World& world, const std::string& option,
                     const std::string& text) {
  Selector s;
  if (text.empty()) Bad(option, "is required");
  if (text == "*") {
    for (InstanceId id : world.instances()) {
      s.names.push_back(world.instance(id).name());
    }
    return s;
  }
  if (text.find(',') == std::string::npos) {
    if (world.FindInstance(text)) {
      s.names = {text};
    } else if (world.taxonomy().Find(text)) {
      s.class_name = text;
    } else {
      throw Error(ErrorCode::kUnknownClass, option,
                  "\"" + text + "\" is neither an instance nor a class");
    }
    return s;
  }
  for (const std::string& name : SplitCommas(text)) {
    if (name.empty()) Bad(option, "empty name in \"" + text + "\"");
    if (!world.FindInstance(name)) {
      throw Error(ErrorCode::kUnknownInstance, option,
                  "no instance named \"" + name + "\"");
    }
    s.names.push_back(name);
  }
  return s;
}

ParsedQuery ParseQueryOptions(const World& world, const QueryOptions& options,
                              OptionNames names) {
  const Namer name(names);
  if (!options.nearest_to.empty()) return ParseNearest(world, options, name);
  return ParsePairs(world, options, name);
}

std::vector<Neighbor> RunNearest(const World& world, const NearestQuery& q) {
  if (q.range) {
    std::vector<Neighbor> found = WithinRangeOf(world, q.subject, q.anchor, *q.range);
    if (q.k && found.size() > *q.k) found.resize(*q.k);
    return found;
  }
  return Nearest(world, q.subject, q.anchor, q.k.value_or(1));
}

std::string FormatNeighborLine(const std::string& name, double distance) {
  return "{\"name\":" + JsonQuote(name) + ",\"distance\":" +
         FormatNumber(distance) + "}";
}

}  // namespace semap
