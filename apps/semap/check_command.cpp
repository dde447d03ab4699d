// SPDX-License-Identifier: Apache-2.0
// `semap check`: validation and summary of a scene or URDF, and the input
// path every command shares (kind detection, import options, loading with
// progress, one-line error reports).
#include "apps/semap/check_command.h"

#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <new>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/model/urdf_import.h"
#include "core/scene/scene_world.h"
#include "rules/semantic_map.h"

namespace semap::apps {
namespace {

namespace fs = std::filesystem;

// How much of a file DetectInputKind and CheckXmlDeclaration read.
constexpr size_t kSniffBytes = 64 * 1024;

// Worlds with more instances than this are not destroyed before exit.
constexpr size_t kLeakWorldAbove = 100'000;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
      .count();
}

// Peak resident set size of this process so far, in bytes.
size_t PeakRssBytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<size_t>(usage.ru_maxrss) * 1024;  // Linux: KiB
}

double MonotonicSeconds() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Quote(const std::string& s) {
  return "\"" + s + "\"";
}

// The first `n` bytes of a file; empty when it cannot be read.
std::string ReadPrefix(const std::string& path, size_t n) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return {};
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::string text(n, '\0');
  in.read(text.data(), static_cast<std::streamsize>(n));
  text.resize(static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return text;
}

// Replaces line breaks and tabs so that a message is one line.
std::string OneLine(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  bool space = false;
  for (char c : text) {
    if (c == '\n' || c == '\r' || c == '\t') {
      space = true;
      continue;
    }
    if (space && !out.empty() && out.back() != ' ') out += ' ';
    space = false;
    out += c;
  }
  return out;
}

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string FormatPoint(const Vec3& p) {
  return "[" + FormatNumber(p.x()) + ", " + FormatNumber(p.y()) + ", " +
         FormatNumber(p.z()) + "]";
}

// ---- Summary -------------------------------------------------------------

struct JointCounts {
  size_t fixed = 0;
  size_t revolute = 0;
  size_t continuous = 0;
  size_t prismatic = 0;
  size_t total() const { return fixed + revolute + continuous + prismatic; }
};

struct Summary {
  size_t models = 0;
  size_t instances = 0;
  size_t links = 0;
  JointCounts joints;
  size_t frames = 0;
  size_t model_triangles = 0;
  size_t instance_triangles = 0;
  Aabb3 bounds;
  size_t relations = 0;
  size_t rules = 0;
  double geometry_seconds = 0.0;
};

// World AABB of every instance, from the link hulls and the link frames'
// world poses: the same box as the union of World::geometry(id)->aabb3
// (an AABB is the box of the hull's vertices), without caching a world-frame
// geometry set per instance.
Aabb3 StreamedBounds(const World& world, Progress* progress) {
  Aabb3 box;
  const size_t n = world.num_instances();
  size_t done = 0;
  for (InstanceId id : world.instances()) {
    const Instance& inst = world.instance(id);
    const Model& model = world.model(inst.model());
    for (size_t l = 0; l < model.links.size(); ++l) {
      const std::optional<GeometrySet>& g = model.links[l].geometry;
      if (!g) continue;
      const Transform& X_WL =
          world.frame_tree().world_pose(inst.link_frame(static_cast<int>(l)));
      for (const Vec3& p_LV : g->hull3.support()) box.Extend(X_WL * p_LV);
    }
    if ((++done & 0xfff) == 0) progress->Count(done, n);
  }
  return box;
}

// The same through World::geometry (caches every instance's set).
Aabb3 WorldGeometryBounds(const World& world, Progress* progress) {
  Aabb3 box;
  const size_t n = world.num_instances();
  size_t done = 0;
  for (InstanceId id : world.instances()) {
    if (const GeometrySet* g = world.geometry(id)) box.Extend(g->aabb3);
    if ((++done & 0xfff) == 0) progress->Count(done, n);
  }
  return box;
}

Summary Summarize(const LoadedInput& input, bool world_geometry,
                  Progress* progress) {
  const World& world = input.world;
  Summary s;
  s.models = input.scene.models.size();
  s.instances = world.num_instances();
  s.frames = world.frame_tree().num_frames();
  s.relations = input.specs.size();
  s.rules = input.scene.rules.size();
  for (const Model& model : input.scene.models) {
    s.links += model.links.size();
    s.model_triangles += model.num_triangles();
    for (const Joint& joint : model.joints) {
      switch (joint.type) {
        case JointType::kFixed:
          ++s.joints.fixed;
          break;
        case JointType::kRevolute:
          ++s.joints.revolute;
          break;
        case JointType::kContinuous:
          ++s.joints.continuous;
          break;
        case JointType::kPrismatic:
          ++s.joints.prismatic;
          break;
      }
    }
  }
  std::unordered_map<const Model*, size_t> triangles;
  for (InstanceId id : world.instances()) {
    const Model& model = world.model(world.instance(id).model());
    auto it = triangles.find(&model);
    if (it == triangles.end()) {
      it = triangles.emplace(&model, model.num_triangles()).first;
    }
    s.instance_triangles += it->second;
  }

  progress->Phase("world geometry");
  const auto start = std::chrono::steady_clock::now();
  if (input.kind == InputKind::kUrdf) {
    // The model at rest, whatever the joint limits make of position 0.
    const auto& rest = input.scene.models.front().rest_geometry();
    if (rest) s.bounds = rest->aabb3;
  } else if (world_geometry) {
    s.bounds = WorldGeometryBounds(world, progress);
  } else {
    s.bounds = StreamedBounds(world, progress);
  }
  s.geometry_seconds = SecondsSince(start);
  return s;
}

void PrintText(const LoadedInput& input, const Summary& s) {
  std::string out;
  auto line = [&out](const std::string& key, const std::string& value) {
    out += key + ": " + value + "\n";
  };
  line("file", input.path);
  line("kind", input.kind == InputKind::kUrdf ? "urdf" : "scene");
  line("models", std::to_string(s.models));
  line("instances", std::to_string(s.instances));
  line("links", std::to_string(s.links));
  line("joints", std::to_string(s.joints.total()) + " (fixed " +
                     std::to_string(s.joints.fixed) + ", revolute " +
                     std::to_string(s.joints.revolute) + ", continuous " +
                     std::to_string(s.joints.continuous) + ", prismatic " +
                     std::to_string(s.joints.prismatic) + ")");
  line("frames", std::to_string(s.frames));
  line("triangles", std::to_string(s.instance_triangles) + " in instances, " +
                        std::to_string(s.model_triangles) + " in models");
  line("bounds", s.bounds.is_empty() ? std::string("none (no geometry)")
                                     : FormatPoint(s.bounds.min) + " .. " +
                                           FormatPoint(s.bounds.max));
  line("relations", std::to_string(s.relations));
  line("rules", std::to_string(s.rules));
  if (const auto& o = input.world.geodetic_origin()) {
    line("geodetic origin", "lat " + FormatNumber(o->lat) + ", lon " +
                                FormatNumber(o->lon) + ", alt " +
                                FormatNumber(o->alt) + " (map frame: east, north, up)");
  }
  line("warnings", std::to_string(input.warnings.size()));
  for (const std::string& w : input.warnings) out += "  " + OneLine(w) + "\n";
  char times[160];
  std::snprintf(times, sizeof times,
                "%.3f s (world and specs %.3f s, geometry %.3f s)",
                input.load_seconds, input.build_seconds, s.geometry_seconds);
  line("load time", times);
  std::snprintf(times, sizeof times, "%.1f MB",
                static_cast<double>(PeakRssBytes()) / 1e6);
  line("peak memory", times);
  std::fwrite(out.data(), 1, out.size(), stdout);
}

void PrintJson(const LoadedInput& input, const Summary& s) {
  nlohmann::ordered_json j;
  j["file"] = input.path;
  j["kind"] = input.kind == InputKind::kUrdf ? "urdf" : "scene";
  j["models"] = s.models;
  j["instances"] = s.instances;
  j["links"] = s.links;
  j["joints"] = {{"total", s.joints.total()},
                 {"fixed", s.joints.fixed},
                 {"revolute", s.joints.revolute},
                 {"continuous", s.joints.continuous},
                 {"prismatic", s.joints.prismatic}};
  j["frames"] = s.frames;
  j["triangles"] = {{"instances", s.instance_triangles},
                    {"models", s.model_triangles}};
  if (s.bounds.is_empty()) {
    j["bounds"] = nullptr;
  } else {
    j["bounds"] = {
        {"min", {s.bounds.min.x(), s.bounds.min.y(), s.bounds.min.z()}},
        {"max", {s.bounds.max.x(), s.bounds.max.y(), s.bounds.max.z()}}};
  }
  j["relations"] = s.relations;
  j["rules"] = s.rules;
  if (const auto& o = input.world.geodetic_origin()) {
    j["geodetic_origin"] = {{"lat", o->lat}, {"lon", o->lon}, {"alt", o->alt}};
  }
  j["warnings"] = input.warnings;
  j["seconds"] = {{"load", input.load_seconds},
                  {"build", input.build_seconds},
                  {"geometry", s.geometry_seconds}};
  j["peak_rss_bytes"] = PeakRssBytes();
  const std::string text = j.dump() + "\n";
  std::fwrite(text.data(), 1, text.size(), stdout);
}

struct CheckArgs {
  std::string file;
  bool json = false;
  bool world_geometry = false;
  InputOptions input;
};

int RunCheck(const CheckArgs& args) {
  Progress progress("check");
  return RunReportingErrors("check", args.file, &progress, [&] {
    auto owned = std::make_unique<LoadedInput>(
        LoadInput(args.file, args.input, &progress));
    const LoadedInput& input = *owned;
    // The rules compile (syntax, safety, strata) and no spec selects a
    // class derived from its own facts.
    (void)rules::CompileSceneRules(input.scene);
    const Summary summary = Summarize(input, args.world_geometry, &progress);
    progress.Clear();
    if (args.json) {
      PrintJson(input, summary);
    } else {
      PrintText(input, summary);
    }
    FlushStdout("summary");
    // The process ends next: freeing a big world allocation by allocation
    // takes seconds (about 2 s for a million instances), so leave it to
    // the kernel. Small worlds are freed, which keeps leak checkers quiet.
    if (input.world.num_instances() > kLeakWorldAbove) (void)owned.release();
    return kExitOk;
  });
}

}  // namespace

// ---- Input ----------------------------------------------------------------

InputKind DetectInputKind(const std::string& path) {
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext == ".urdf") return InputKind::kUrdf;
  if (ext == ".yaml" || ext == ".yml" || ext == ".json") {
    return InputKind::kScene;
  }
  const std::string head = ReadPrefix(path, kSniffBytes);
  return head.find("<robot") != std::string::npos ? InputKind::kUrdf
                                                  : InputKind::kScene;
}

void AddInputOptions(CLI::App& command, InputOptions* options) {
  command
      .add_option("--package", options->packages,
                  "Directory of a ROS package for package:// mesh URIs, as "
                  "name=dir (repeatable)")
      ->type_name("NAME=DIR");
  command.add_flag("--skip-unsupported-meshes",
                   options->skip_unsupported_meshes,
                   "Drop meshes in formats semap cannot read (e.g. .3ds) "
                   "with a warning instead of failing");
}

SceneOptions MakeSceneOptions(const InputOptions& options) {
  SceneOptions out;
  for (const std::string& entry : options.packages) {
    const size_t eq = entry.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size()) {
      throw Error(
          ErrorCode::kBadValue, "--package " + Quote(entry),
          "expected NAME=DIR, e.g. urdf_tutorial=/path/to/urdf_tutorial");
    }
    out.urdf.packages[entry.substr(0, eq)] = entry.substr(eq + 1);
  }
  out.urdf.skip_unsupported_meshes = options.skip_unsupported_meshes;
  return out;
}

void CheckXmlDeclaration(const std::string& text, const std::string& path) {
  size_t i = 0;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) {
    ++i;
  }
  if (text.compare(i, 5, "<?xml") != 0) return;
  if (i + 5 < text.size() &&
      !std::isspace(static_cast<unsigned char>(text[i + 5])) &&
      text[i + 5] != '?') {
    return;  // a processing instruction such as <?xml-stylesheet ...?>
  }
  const std::string where = path + " XML declaration";
  auto fail = [&](const std::string& what) {
    throw Error(ErrorCode::kParse, where, what);
  };
  const size_t end = text.find("?>", i);
  if (end == std::string::npos)
    fail("the declaration <?xml ... is not closed by ?>");
  static const std::vector<std::string> kOrder = {"version", "encoding",
                                                  "standalone"};
  size_t next = 0;  // index into kOrder of the earliest allowed name
  bool has_version = false;
  size_t p = i + 5;
  auto skip_space = [&] {
    while (p < end && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
  };
  for (skip_space(); p < end; skip_space()) {
    const size_t name_start = p;
    while (p < end && (std::isalnum(static_cast<unsigned char>(text[p])) ||
                       text[p] == '_' || text[p] == '-' || text[p] == ':')) {
      ++p;
    }
    const std::string name = text.substr(name_start, p - name_start);
    if (name.empty()) {
      fail("unexpected " + Quote(std::string(1, text[p])) +
           " in the declaration");
    }
    auto it =
        std::find(kOrder.begin() + static_cast<long>(next), kOrder.end(), name);
    if (it == kOrder.end()) {
      const bool known =
          std::find(kOrder.begin(), kOrder.end(), name) != kOrder.end();
      fail(known ? "attribute " + Quote(name) +
                       " is out of order or repeated "
                       "(expected version, encoding, standalone)"
                 : "unknown attribute " + Quote(name) +
                       " (expected version, encoding, standalone)");
    }
    if (it != kOrder.begin() && !has_version) {
      fail("the declaration has no version before " + Quote(name));
    }
    next = static_cast<size_t>(it - kOrder.begin()) + 1;
    skip_space();
    if (p >= end || text[p] != '=')
      fail("attribute " + Quote(name) + " has no value");
    ++p;
    skip_space();
    if (p >= end || (text[p] != '"' && text[p] != '\'')) {
      fail("the value of " + Quote(name) + " is not quoted");
    }
    const char q = text[p++];
    const size_t close = text.find(q, p);
    if (close == std::string::npos || close > end) {
      fail("the value of " + Quote(name) + " is not closed");
    }
    // The value itself is not checked: bullet3's humanoid.urdf declares
    // version "0.0", which every URDF parser accepts.
    if (name == "version") has_version = true;
    p = close + 1;
    if (p < end && !std::isspace(static_cast<unsigned char>(text[p]))) {
      fail("attributes must be separated by white space");
    }
  }
  if (!has_version) fail("the declaration has no version attribute");
}

// ---- Progress -------------------------------------------------------------

Progress::Progress(std::string command)
    : command_(std::move(command)), enabled_(::isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() {
  Clear();
}

void Progress::Phase(const std::string& phase) {
  phase_ = phase;
  Draw(phase_ + " ...", true);
}

void Progress::Count(size_t done, size_t total) {
  if (!enabled_) return;
  const double pct =
      total ? 100.0 * static_cast<double>(done) / static_cast<double>(total)
            : 100.0;
  char buf[96];
  std::snprintf(buf, sizeof buf, " %zu / %zu (%.0f%%)", done, total, pct);
  Draw(phase_ + buf, false);
}

void Progress::Clear() {
  if (!enabled_ || !drawn_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

void Progress::Draw(const std::string& text, bool force) {
  if (!enabled_) return;
  const double now = MonotonicSeconds();
  if (!force && now - last_draw_ < 0.1) return;
  last_draw_ = now;
  std::fprintf(stderr, "\r\033[Ksemap %s: %s", command_.c_str(), text.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

// ---- Loading --------------------------------------------------------------

LoadedInput LoadInput(const std::string& path, const InputOptions& options,
                      Progress* progress) {
  LoadedInput input;
  input.path = path;
  input.kind = DetectInputKind(path);
  const SceneOptions scene_options = MakeSceneOptions(options);

  progress->Phase("reading " + path);
  auto start = std::chrono::steady_clock::now();
  if (input.kind == InputKind::kUrdf) {
    CheckXmlDeclaration(ReadPrefix(path, kSniffBytes), path);
    Model model = ImportUrdf(path, scene_options.urdf);
    SceneDescription& scene = input.scene;
    scene.source = path;
    scene.base_dir = fs::path(path).parent_path().string();
    InstanceDesc instance;
    instance.name = model.name == kMapFrame ? std::string("robot") : model.name;
    instance.model = model.name;
    scene.instances.push_back(std::move(instance));
    scene.model_sources.push_back(ModelSource{path, path});
    scene.models.push_back(std::move(model));
  } else {
    input.scene = LoadScene(path, scene_options);
  }
  input.load_seconds = SecondsSince(start);
  for (const Model& model : input.scene.models) {
    for (const std::string& w : model.warnings) {
      input.warnings.push_back(model.name + ": " + w);
    }
  }

  progress->Phase("building the world");
  start = std::chrono::steady_clock::now();
  input.world = BuildWorld(input.scene);
  // The world holds the instances now.
  std::vector<InstanceDesc>().swap(input.scene.instances);
  input.specs.reserve(input.scene.relations.size());
  for (size_t i = 0; i < input.scene.relations.size(); ++i) {
    const RelationSpecDesc& desc = input.scene.relations[i];
    try {
      input.specs.push_back(CompileSpec(desc, input.world));
    } catch (const Error& e) {
      ErrorInfo info = e.info();
      info.location = path + " relations[" + std::to_string(i) + "]" +
                      (info.location.empty() ? "" : " (" + info.location + ")");
      throw Error(info);
    }
  }
  input.build_seconds = SecondsSince(start);
  return input;
}

void FlushStdout(const std::string& what) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    throw Error(ErrorCode::kFileNotFound, "standard output",
                "cannot write the " + what);
  }
}

Expected<std::vector<incremental::UpdateBatch>> ReadUpdateStream(
    const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ErrorCode::kFileNotFound, path, "cannot open the update file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return incremental::ParseUpdateStream(text.str());
}

Error FirstBatchError(const std::vector<ErrorInfo>& errors,
                      const std::string& path) {
  ErrorInfo info = errors.front();
  info.location = path + ": " + info.location;
  if (errors.size() > 1) {
    info.message +=
        " (and " + std::to_string(errors.size() - 1) + " more errors)";
  }
  return Error(std::move(info));
}

void WriteOutputFile(const std::string& text, const std::string& path) {
  if (path.empty() || path == "-") {
    std::fwrite(text.data(), 1, text.size(), stdout);
    FlushStdout("output");
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw Error(ErrorCode::kFileNotFound, path,
                "cannot open the output file for writing");
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) {
    throw Error(ErrorCode::kFileNotFound, path, "cannot write the output file");
  }
}

std::string DescribeFailure(std::exception_ptr failure,
                            const std::string& file) {
  std::string message;
  try {
    std::rethrow_exception(failure);
  } catch (const Error& e) {
    message = e.info().ToString() + " [" + ToString(e.code()) + "]";
  } catch (const std::bad_alloc&) {
    message = "out of memory while reading " + file;
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "unknown failure while reading " + file;
  }
  message = OneLine(message);
  if (message.find(file) == std::string::npos) message = file + ": " + message;
  return message;
}

int RunReportingErrors(const std::string& command, const std::string& file,
                       Progress* progress, const std::function<int()>& body) {
  std::string message;
  try {
    return body();
  } catch (...) {
    message = DescribeFailure(std::current_exception(), file);
  }
  if (progress) progress->Clear();
  std::fprintf(stderr, "semap %s: error: %s\n", command.c_str(),
               message.c_str());
  std::fflush(stderr);
  return kExitBadInput;
}

void AddCheckCommand(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Validate a scene (.yaml, .yml, .json) or a URDF and print a summary");
  cmd->add_option("FILE", args->file, "Scene or URDF file")->required();
  cmd->add_flag("--json", args->json, "Print the summary as one JSON object");
  cmd->add_flag("--world-geometry", args->world_geometry,
                "Compute the bounds through the world's cached geometry "
                "(slower, more memory; for cross-checking)");
  AddInputOptions(*cmd, &args->input);
  cmd->callback([args] {
    const int status = RunCheck(*args);
    if (status != kExitOk) throw CLI::RuntimeError(status);
  });
}

}  // namespace semap::apps
