// SPDX-License-Identifier: Apache-2.0
// `semap export`: loads the scene, grounds its relation specs in the
// incremental engine, applies the update stream when one is given (every
// batch must be accepted), and writes the RDF graph of rules/rdf_export.h
// (--format turtle|ntriples) or the instances' footprints as a GeoJSON
// FeatureCollection (--format geojson, footprint_format.h) to stdout or to
// --out. Nothing is written unless the whole export succeeded;
// every failure is one line on stderr and exit status 2.
#include "apps/semap/export_command.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "apps/semap/check_command.h"
#include "apps/semap/footprint_format.h"
#include "apps/semap/replay_command.h"
#include "rules/semantic_map.h"
#include "core/common/error.h"
#include "incremental/engine.h"
#include "incremental/update_batch.h"
#include "rules/rdf_export.h"

namespace semap::apps {
namespace {

struct ExportArgs {
  std::string scene;
  std::string updates;
  std::string format = "turtle";
  std::string out;
  std::string base;
  bool wgs84 = false;
  InputOptions input;
};

bool IsGeoJson(const std::string& name) { return name == "geojson"; }

rules::RdfFormat ParseFormat(const std::string& name) {
  if (name == "turtle" || name == "ttl") return rules::RdfFormat::kTurtle;
  if (name == "ntriples" || name == "nt") return rules::RdfFormat::kNTriples;
  throw Error(ErrorCode::kBadValue, "--format",
              "unknown export format \"" + name +
                  "\" (turtle, ntriples or geojson)");
}

int RunExport(const ExportArgs& args) {
  Progress progress("export");
  return RunReportingErrors("export", args.scene, &progress, [&] {
    const bool geojson = IsGeoJson(args.format);
    if (args.wgs84 && !geojson) {
      throw Error(ErrorCode::kBadValue, "--wgs84",
                  "--wgs84 goes with --format geojson");
    }
    const rules::RdfFormat format =
        geojson ? rules::RdfFormat::kTurtle : ParseFormat(args.format);
    rules::RdfOptions options;
    options.base =
        args.base.empty() ? rules::DefaultRdfBase(args.scene) : args.base;
    if (const auto why = rules::CheckRdfBase(options.base)) {
      throw Error(ErrorCode::kBadValue, "--base", *why);
    }
    rules::SemanticMap map =
        LoadAndApply(args.scene, args.updates, args.input, progress);
    if (geojson) {
      progress.Clear();
      WriteOutputFile(WorldGeoJson(map.engine().world(), args.wgs84), args.out);
      return kExitOk;
    }
    progress.Phase("writing RDF");
    std::vector<rules::DerivedFact> derived;
    for (const ChangeLine& l : map.DerivedFacts()) {
      derived.push_back({l.rel, l.subject, l.object});
    }
    std::ostringstream text;
    rules::WriteRdf(map.engine(), derived, format, text, options);
    progress.Clear();
    WriteOutputFile(text.str(), args.out);
    return kExitOk;
  });
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export",
                                     "Write the semantic map (taxonomy, "
                                     "instances, facts) as RDF (docs/rdf.md), "
                                     "optionally after an update stream");
  cmd->add_option("SCENE", args->scene, "Scene file (or URDF)")->required();
  cmd->add_option("UPDATES", args->updates,
                  "Update stream (JSON Lines) applied before the export");
  cmd->add_option("--format", args->format, "turtle (default), ntriples, or geojson (footprints in the map frame)")
      ->type_name("FORMAT");
  cmd->add_option("--out", args->out, "Output file (default: standard output)")
      ->type_name("FILE");
  cmd->add_option("--base", args->base,
                  "Base IRI of the scene's instances, classes and relations "
                  "(default https://semap.dev/scene/<scene file stem>)")
      ->type_name("IRI");
  cmd->add_flag("--wgs84", args->wgs84,
                "GeoJSON in WGS84 longitude and latitude (the scene's "
                "geodetic_origin) instead of map-frame metres");
  AddInputOptions(*cmd, &args->input);
  cmd->callback([args] {
    const int status = RunExport(*args);
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps
