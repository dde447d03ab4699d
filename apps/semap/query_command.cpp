// SPDX-License-Identifier: Apache-2.0
// `semap query`: takes the query options (core/query/query_options.h parses
// them into a pair query or, with --nearest-to, a nearest query), runs it on
// the loaded scene and prints the facts as a
// plain table or as JSON lines; --stats adds the culling counts and the
// time on stderr. Every bad input ends in one message and exit status 2.
#include "apps/semap/query_command.h"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/semap/check_command.h"
#include "apps/semap/footprint_format.h"
#include "core/common/error.h"
#include "core/query/query.h"
#include "core/query/query_options.h"
#include "core/spatial/test_catalogue.h"
#include "rules/semantic_map.h"

namespace semap::apps {
namespace {

struct QueryArgs {
  std::string file;
  QueryOptions query;
  bool json = false;
  bool stats = false;
  bool with_pose = false;
  std::string with_geometry;  // "", "wkt" or "geojson"
  InputOptions input;
};

// What --with-pose and --with-geometry add to each row.
struct Extras {
  bool pose = false;
  std::optional<FootprintFormat> geometry;

  bool any() const { return pose || geometry.has_value(); }
};

Extras ParseExtras(const QueryArgs& a) {
  Extras e;
  e.pose = a.with_pose;
  if (!a.with_geometry.empty()) {
    e.geometry = ParseFootprintFormat(a.with_geometry, "--with-geometry");
  }
  return e;
}

// `,"<role>_pose":{...},"<role>_geometry":...` for one party.
std::string ExtraJson(const World& world, const Party& party,
                      const std::string& role, const Extras& e) {
  std::string out;
  if (e.pose) out += ",\"" + role + "_pose\":" + PoseJson(PartyPose(world, party));
  if (e.geometry) {
    out += ",\"" + role + "_geometry\":" +
           FootprintJson(PartyFootprint(world, party), *e.geometry);
  }
  return out;
}

// A JSON line with the extra members appended before its closing brace.
std::string WithExtras(std::string line, const std::string& extra) {
  if (extra.empty()) return line;
  line.pop_back();
  return line + extra + "}";
}

void AddExtraHeader(const std::string& role, const Extras& e,
                    std::vector<std::string>* header) {
  if (e.pose) header->push_back(role + "_pose");
  if (e.geometry) header->push_back(role + "_geometry");
}

void AddExtraCells(const World& world, const Party& party, const Extras& e,
                   std::vector<std::string>* row) {
  if (e.pose) row->push_back(PoseJson(PartyPose(world, party)));
  if (e.geometry) {
    row->push_back(FootprintText(PartyFootprint(world, party), *e.geometry));
  }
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

int RunNearest(const LoadedInput& input, const World& world,
               const QueryArgs& a, const NearestQuery& q) {
  const double geometry_seconds = WarmGeometry(world, q.subject.per_link);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Neighbor> found = RunNearest(world, q);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  const Extras extras = ParseExtras(a);
  if (a.json) {
    std::string out;
    for (const Neighbor& n : found) {
      out += WithExtras(FormatNeighborLine(PartyName(world, n.party), n.distance),
                        ExtraJson(world, n.party, "subject", extras)) +
             "\n";
    }
    std::fwrite(out.data(), 1, out.size(), stdout);
  } else {
    std::vector<std::string> header = {"name", "distance"};
    AddExtraHeader("subject", extras, &header);
    std::vector<std::vector<std::string>> rows = {header};
    for (const Neighbor& n : found) {
      std::vector<std::string> row = {PartyName(world, n.party),
                                      FormatNumber(n.distance)};
      AddExtraCells(world, n.party, extras, &row);
      rows.push_back(std::move(row));
    }
    PrintTable(rows);
  }
  FlushStdout("answer");
  if (a.stats) {
    std::fprintf(stderr,
                 "semap query: %zu found; query %.3f ms (load %.3f s, world "
                 "geometry %.3f s)\n",
                 found.size(), Millis(elapsed), input.load_seconds,
                 geometry_seconds);
  }
  return kExitOk;
}

int RunPairs(const LoadedInput& input, const World& world, const QueryArgs& a,
             const Query& q) {
  const double geometry_seconds = WarmGeometry(world, q.subject.per_link);
  QueryStats stats;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<PairFact> facts = RunQuery(world, q, &stats);
  const auto elapsed = std::chrono::steady_clock::now() - start;

  const bool has_value = GetTestInfo(q.test).has_value;
  const bool has_label = GetTestInfo(q.test).has_label;
  const Extras extras = ParseExtras(a);
  if (a.json) {
    std::string out;
    for (const PairFact& f : facts) {
      std::string extra;
      if (extras.any()) {
        extra = ExtraJson(world, f.subject, "subject", extras) +
                ExtraJson(world, f.object, "object", extras);
      }
      out += WithExtras(FormatQueryLine(a.query.test, PartyName(world, f.subject),
                                        PartyName(world, f.object), f.value,
                                        f.label),
                        extra);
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
    AddExtraHeader("subject", extras, &header);
    AddExtraHeader("object", extras, &header);
    rows.push_back(header);
    for (const PairFact& f : facts) {
      std::vector<std::string> row = {PartyName(world, f.subject),
                                      PartyName(world, f.object)};
      if (has_value) row.push_back(f.value ? FormatNumber(*f.value) : "");
      if (has_label) row.push_back(f.label);
      AddExtraCells(world, f.subject, extras, &row);
      AddExtraCells(world, f.object, extras, &row);
      rows.push_back(std::move(row));
    }
    PrintTable(rows);
  }
  FlushStdout("answer");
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
    ParseExtras(args);  // a bad --with-geometry fails before the load
    LoadedInput input = LoadInput(args.file, args.input, &progress);
    const ParsedQuery q = ParseQueryOptions(input.world, args.query,
                                            OptionNames::kCommandLine);
    // A side over a class the rules give members to (`Office`) needs the
    // rules evaluated over the grounded specs first.
    std::optional<rules::SemanticMap> map;
    if (rules::SelectsDerivedClass(input.scene, q)) {
      progress.Phase("evaluating the rules");
      map.emplace(std::move(input.world), input.scene);
    }
    progress.Clear();
    const World& world = map ? map->engine().world() : input.world;
    if (const auto* pairs = std::get_if<Query>(&q)) {
      return RunPairs(input, world, args, *pairs);
    }
    return RunNearest(input, world, args, std::get<NearestQuery>(q));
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
  cmd->add_option("--test", a->query.test,
                  "Test: min_distance, within_range, inside, intersects, "
                  "in_front_of, above, on, in, rcc8, ...")
      ->type_name("TEST");
  cmd->add_option("--subject", a->query.subject,
                  "Class, instance, comma-separated instances, or * (all); an "
                  "instance name wins over a class")
      ->type_name("WHO");
  cmd->add_option("--object", a->query.object, "As --subject")->type_name("WHO");
  cmd->add_option("--subject-geometry", a->query.subject_geometry,
                  "Geometry kind of the subjects")
      ->type_name("KIND");
  cmd->add_option("--object-geometry", a->query.object_geometry,
                  "Geometry kind of the objects")
      ->type_name("KIND");
  cmd->add_option("--geometry", a->query.geometry,
                  "Geometry kind of both sides (default aabb3d; aabb2d for the "
                  "calculi)")
      ->type_name("KIND");
  cmd->add_option("--range", a->query.range,
                  "Range in metres (within_range, fully_within_range; bound "
                  "of the min/max distance tests; radius with --nearest-to)")
      ->type_name("R");
  cmd->add_option("--gap", a->query.gap, "Largest vertical gap of `on` (metres)")
      ->type_name("G");
  cmd->add_option("--mode", a->query.mode, "strict or relaxed")->type_name("MODE");
  cmd->add_option("--model", a->query.model,
                  "Directional model: projection or halfspace")
      ->type_name("MODEL");
  cmd->add_option("--scale", a->query.scale, "Directional extrusion scale")
      ->type_name("S");
  cmd->add_option("--frame", a->query.frame, "intrinsic or extrinsic directions")
      ->type_name("FRAME");
  cmd->add_flag("--per-link", a->query.per_link, "Test link by link (both sides)");
  cmd->add_option("--sort", a->query.sort, "asc, desc (by value) or none")
      ->type_name("ORDER");
  cmd->add_option("--min", a->query.min, "Keep facts with value >= V")->type_name("V");
  cmd->add_option("--max", a->query.max, "Keep facts with value <= V")->type_name("V");
  cmd->add_option("--limit", a->query.limit, "At most N facts (after sorting)")
      ->type_name("N");
  cmd->add_option("--nearest-to", a->query.nearest_to,
                  "Nearest subjects to a frame or instance NAME, or a point "
                  "x,y,z")
      ->type_name("NAME|x,y,z");
  cmd->add_option("--k", a->query.k, "How many nearest (default 1)")->type_name("N");
  cmd->add_flag("--json", a->json, "JSON lines instead of a table");
  cmd->add_flag("--with-pose", a->with_pose,
                "Add each party's world pose (xyz, quat [x,y,z,w])");
  cmd->add_option("--with-geometry", a->with_geometry,
                  "Add each party's footprint (hull2d, map frame) as wkt or "
                  "geojson")
      ->type_name("FORMAT");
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
