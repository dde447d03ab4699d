// SPDX-License-Identifier: Apache-2.0
// `semap query`: parses the query options into a Query (or a point query
// for --nearest-to), resolves --subject and --object (an instance name wins
// over a class; a comma-separated list is a list of instance names; `*` is
// every instance), runs it on the loaded scene and prints the facts as a
// plain table or as JSON lines; --stats adds the culling counts and the
// time on stderr. Every bad input ends in one message and exit status 2.
#include "apps/semap/query_command.h"

#include <chrono>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/semap/check_command.h"
#include "core/common/error.h"
#include "core/query/query.h"

namespace semap::apps {
namespace {

struct QueryArgs {
  std::string file;
  std::string test;
  std::string subject;
  std::string object;
  std::string subject_geometry;
  std::string object_geometry;
  std::string geometry;
  std::string range;
  std::string gap;
  std::string mode;
  std::string model;
  std::string scale;
  std::string frame;
  bool per_link = false;
  std::string sort;
  std::string min;
  std::string max;
  std::string limit;
  std::string nearest_to;
  std::string k;
  bool json = false;
  bool stats = false;
  InputOptions input;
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
  if (v < 0) Bad(option, "must be >= 0, got " + text);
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
  if (!k) {
    Bad(option,
        "unknown geometry kind \"" + text +
            "\" (position2d, position3d, aabb2d, aabb3d, obb2d, obb3d, "
            "hull2d, hull3d, body, footprint2d)");
  }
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

// `Mug` (class), `mug_3` (instance: wins over a class of that name),
// `mug_3,mug_4` (instances), `*` (every instance).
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

void PrintTable(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> width;
  for (const auto& row : rows) {
    width.resize(std::max(width.size(), row.size()), 0);
    for (size_t c = 0; c < row.size(); ++c) {
      width[c] = std::max(width[c], row[c].size());
    }
  }
  std::string out;
  for (const auto& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 2, ' ');
    }
    out += line + "\n";
  }
  std::fwrite(out.data(), 1, out.size(), stdout);
}

void CheckStdout() {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    throw Error(ErrorCode::kFileNotFound, "standard output",
                "cannot write the answer");
  }
}

double Millis(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

// Fills the world's geometry cache (computed on first use) so that the
// query's time does not include it; returns the seconds spent.
double WarmGeometry(const World& world, bool per_link) {
  const auto start = std::chrono::steady_clock::now();
  for (InstanceId id : world.instances()) {
    world.geometry(id);
    if (!per_link) continue;
    const size_t links = world.model(world.instance(id).model()).links.size();
    for (size_t l = 0; links > 1 && l < links; ++l) {
      world.link_geometry(id, static_cast<int>(l));
    }
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// The selector of --subject with its geometry and per-link flag.
Selector SubjectSelector(const World& world, const QueryArgs& a,
                         GeometryKind fallback) {
  Selector s = ResolveSide(world, "--subject", a.subject);
  s.geometry = !a.subject_geometry.empty()
                   ? ParseKind("--subject-geometry", a.subject_geometry)
               : !a.geometry.empty() ? ParseKind("--geometry", a.geometry)
                                     : fallback;
  s.per_link = a.per_link;
  return s;
}

int RunNearest(const LoadedInput& input, const QueryArgs& a) {
  const World& world = input.world;
  if (!a.test.empty() || !a.object.empty()) {
    Bad("--nearest-to", "takes --subject (and --k or --range), not --test or "
                        "--object");
  }
  const Selector subject =
      SubjectSelector(world, a, DefaultGeometry(TestKind::kMinDistance));
  Anchor anchor = Vec3::Zero();
  if (a.nearest_to.find(',') != std::string::npos) {
    const std::vector<std::string> xyz = SplitCommas(a.nearest_to);
    if (xyz.size() != 3) {
      Bad("--nearest-to", "a point is x,y,z, got \"" + a.nearest_to + "\"");
    }
    anchor = Vec3(ParseNumber("--nearest-to", xyz[0]),
                  ParseNumber("--nearest-to", xyz[1]),
                  ParseNumber("--nearest-to", xyz[2]));
  } else {
    const std::optional<FrameId> f = world.frame_tree().Find(a.nearest_to);
    if (!f) {
      throw Error(ErrorCode::kUnknownFrame, "--nearest-to",
                  "no frame or instance named \"" + a.nearest_to + "\"");
    }
    anchor = *f;
  }
  const double geometry_seconds = WarmGeometry(world, subject.per_link);
  const auto start = std::chrono::steady_clock::now();
  std::vector<Neighbor> found;
  if (!a.range.empty()) {
    found = WithinRangeOf(world, subject, anchor,
                          ParseNonNegative("--range", a.range));
    if (!a.k.empty()) {
      const size_t k = ParseCount("--k", a.k);
      if (found.size() > k) found.resize(k);
    }
  } else {
    found = Nearest(world, subject, anchor,
                    a.k.empty() ? size_t{1} : ParseCount("--k", a.k));
  }
  const auto elapsed = std::chrono::steady_clock::now() - start;
  if (a.json) {
    std::string out;
    for (const Neighbor& n : found) {
      out += "{\"name\":" + JsonQuote(PartyName(world, n.party)) +
             ",\"distance\":" + FormatNumber(n.distance) + "}\n";
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
  } else {
    std::vector<std::vector<std::string>> rows = {{"name", "distance"}};
    for (const Neighbor& n : found) {
      rows.push_back({PartyName(world, n.party), FormatNumber(n.distance)});
    }
    PrintTable(rows);
  }
  CheckStdout();
  if (a.stats) {
    std::fprintf(stderr,
                 "semap query: %zu found; query %.3f ms (load %.3f s, world "
                 "geometry %.3f s)\n",
                 found.size(), Millis(elapsed), input.load_seconds,
                 geometry_seconds);
  }
  return kExitOk;
}

int RunPairs(const LoadedInput& input, const QueryArgs& a) {
  const World& world = input.world;
  if (a.test.empty()) Bad("--test", "is required (or use --nearest-to)");
  if (!a.k.empty()) Bad("--k", "needs --nearest-to");
  Query q;
  const std::optional<TestKind> test = ParseTestKind(a.test);
  if (!test) Bad("--test", "unknown test \"" + a.test + "\"");
  q.test = *test;
  if (a.object.empty()) Bad("--object", "is required");
  q.subject = SubjectSelector(world, a, DefaultGeometry(q.test));
  q.object = ResolveSide(world, "--object", a.object);
  q.object.geometry = !a.object_geometry.empty()
                          ? ParseKind("--object-geometry", a.object_geometry)
                      : !a.geometry.empty() ? ParseKind("--geometry", a.geometry)
                                            : DefaultGeometry(q.test);
  q.object.per_link = a.per_link;
  if (!a.range.empty()) q.params.range = ParseNonNegative("--range", a.range);
  if ((q.test == TestKind::kWithinRange ||
       q.test == TestKind::kFullyWithinRange) &&
      !q.params.range) {
    Bad("--range", std::string("test ") + a.test + " needs --range");
  }
  if (!a.gap.empty()) q.params.gap = ParseNonNegative("--gap", a.gap);
  if (!a.mode.empty()) {
    if (a.mode == "strict") {
      q.params.mode = Mode::kStrict;
    } else if (a.mode == "relaxed") {
      q.params.mode = Mode::kRelaxed;
    } else {
      Bad("--mode", "must be strict or relaxed, got \"" + a.mode + "\"");
    }
  }
  if (!a.model.empty()) {
    if (a.model == "projection") {
      q.params.model = DirectionModel::kProjection;
    } else if (a.model == "halfspace") {
      q.params.model = DirectionModel::kHalfSpace;
    } else {
      Bad("--model",
          "must be projection or halfspace, got \"" + a.model + "\"");
    }
  }
  if (!a.scale.empty()) q.params.scale = ParseNonNegative("--scale", a.scale);
  if (!a.frame.empty()) {
    if (a.frame == "intrinsic") {
      q.params.frame = FrameMode::kIntrinsic;
    } else if (a.frame == "extrinsic") {
      q.params.frame = FrameMode::kExtrinsic;
    } else {
      Bad("--frame",
          "must be intrinsic or extrinsic, got \"" + a.frame + "\"");
    }
  }
  if (!a.sort.empty()) {
    if (a.sort == "asc") {
      q.sort = SortOrder::kAscending;
    } else if (a.sort == "desc") {
      q.sort = SortOrder::kDescending;
    } else if (a.sort != "none") {
      Bad("--sort", "must be asc, desc or none, got \"" + a.sort + "\"");
    }
  }
  if (!a.min.empty()) q.min_value = ParseNumber("--min", a.min);
  if (!a.max.empty()) q.max_value = ParseNumber("--max", a.max);
  if (!a.limit.empty()) q.limit = ParseCount("--limit", a.limit);

  const double geometry_seconds = WarmGeometry(world, a.per_link);
  QueryStats stats;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<PairFact> facts = RunQuery(world, q, &stats);
  const auto elapsed = std::chrono::steady_clock::now() - start;

  const bool has_value = IsMetric(q.test) || q.test == TestKind::kOn;
  const bool has_label = IsCalculus(q.test);
  if (a.json) {
    std::string out;
    for (const PairFact& f : facts) {
      out += FormatQueryLine(a.test, PartyName(world, f.subject),
                             PartyName(world, f.object), f.value, f.label);
      out += '\n';
      if (out.size() > (1u << 20)) {
        std::fwrite(out.data(), 1, out.size(), stdout);
        out.clear();
      }
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
  } else {
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> header = {"subject", "object"};
    if (has_value) header.push_back("value");
    if (has_label) header.push_back("label");
    rows.push_back(header);
    for (const PairFact& f : facts) {
      std::vector<std::string> row = {PartyName(world, f.subject),
                                      PartyName(world, f.object)};
      if (has_value) row.push_back(f.value ? FormatNumber(*f.value) : "");
      if (has_label) row.push_back(f.label);
      rows.push_back(std::move(row));
    }
    PrintTable(rows);
  }
  CheckStdout();
  if (a.stats) {
    std::fprintf(stderr,
                 "semap query: %zu subjects x %zu objects = %zu pairs; "
                 "%s %zu candidate pairs; %zu rejected by cascades; %zu "
                 "narrow-phase tests; %zu facts; query %.3f ms (load %.3f s, "
                 "world geometry %.3f s)\n",
                 stats.subjects, stats.objects, stats.all_pairs,
                 stats.culled ? "broad phase kept" : "no culling:",
                 stats.candidates, stats.cascade_rejected, stats.narrow_tests,
                 stats.results, Millis(elapsed), input.load_seconds,
                 geometry_seconds);
  }
  return kExitOk;
}

int RunQueryCommand(const QueryArgs& args) {
  Progress progress("query");
  return RunReportingErrors("query", args.file, &progress, [&] {
    const LoadedInput input = LoadInput(args.file, args.input, &progress);
    progress.Clear();
    return args.nearest_to.empty() ? RunPairs(input, args)
                                   : RunNearest(input, args);
  });
}

}  // namespace

void AddQueryCommand(CLI::App& app) {
  auto a = std::make_shared<QueryArgs>();
  CLI::App* cmd = app.add_subcommand(
      "query",
      "One-shot query: the pairs a test holds for (subject, object), or the "
      "nearest parties to a point or frame");
  cmd->add_option("SCENE", a->file, "Scene file (or URDF)")->required();
  cmd->add_option("--test", a->test,
                  "Test: min_distance, within_range, inside, intersects, "
                  "in_front_of, above, on, in, rcc8, ...")
      ->type_name("TEST");
  cmd->add_option("--subject", a->subject,
                  "Class, instance, comma-separated instances, or * (all); an "
                  "instance name wins over a class")
      ->type_name("WHO");
  cmd->add_option("--object", a->object, "As --subject")->type_name("WHO");
  cmd->add_option("--subject-geometry", a->subject_geometry,
                  "Geometry kind of the subjects")
      ->type_name("KIND");
  cmd->add_option("--object-geometry", a->object_geometry,
                  "Geometry kind of the objects")
      ->type_name("KIND");
  cmd->add_option("--geometry", a->geometry,
                  "Geometry kind of both sides (default aabb3d; aabb2d for the "
                  "calculi)")
      ->type_name("KIND");
  cmd->add_option("--range", a->range,
                  "Range in metres (within_range, fully_within_range; bound "
                  "of the min/max distance tests; radius with --nearest-to)")
      ->type_name("R");
  cmd->add_option("--gap", a->gap, "Largest vertical gap of `on` (metres)")
      ->type_name("G");
  cmd->add_option("--mode", a->mode, "strict or relaxed")->type_name("MODE");
  cmd->add_option("--model", a->model,
                  "Directional model: projection or halfspace")
      ->type_name("MODEL");
  cmd->add_option("--scale", a->scale, "Directional extrusion scale")
      ->type_name("S");
  cmd->add_option("--frame", a->frame, "intrinsic or extrinsic directions")
      ->type_name("FRAME");
  cmd->add_flag("--per-link", a->per_link, "Test link by link (both sides)");
  cmd->add_option("--sort", a->sort, "asc, desc (by value) or none")
      ->type_name("ORDER");
  cmd->add_option("--min", a->min, "Keep facts with value >= V")->type_name("V");
  cmd->add_option("--max", a->max, "Keep facts with value <= V")->type_name("V");
  cmd->add_option("--limit", a->limit, "At most N facts (after sorting)")
      ->type_name("N");
  cmd->add_option("--nearest-to", a->nearest_to,
                  "Nearest subjects to a frame or instance NAME, or a point "
                  "x,y,z")
      ->type_name("NAME|x,y,z");
  cmd->add_option("--k", a->k, "How many nearest (default 1)")->type_name("N");
  cmd->add_flag("--json", a->json, "JSON lines instead of a table");
  cmd->add_flag("--stats", a->stats,
                "Print pair counts (after culling, narrow phase) and time on "
                "stderr");
  AddInputOptions(*cmd, &a->input);
  cmd->callback([a] {
    const int status = RunQueryCommand(*a);
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps
