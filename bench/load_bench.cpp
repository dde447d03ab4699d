// SPDX-License-Identifier: Apache-2.0
// Scene load: the text of a scene to a world ready for queries (LoadScene
// plus BuildWorld), on the office scene (70 models for 319 instances) and on
// the same scene with every instance its own model, its mesh vertices
// scaled by a factor of its own (319 distinct meshes, nothing shared).
//
// BM_LoadEager is the baseline: the same load, then every model link's
// optimal oriented box (obb3d) and convex hull (hull3d) read, which is what
// loading cost while every kind was computed with its model. BM_Load
// computes a kind when a query first reads it; its counter `x_vs_eager` is
// the eager CPU time over ours, from the same run (BM_LoadEager is
// registered first; when the filter leaves it out, the eager load is timed
// once inline). `models` and `instances` count what was loaded.
//
// The scene path is SEMAP_OFFICE_SCENE (environment), else the path compiled
// in (SEMAP_OFFICE_YAML).
#include <time.h>

#include <cstdlib>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/bench_clock.h"
#include <yaml-cpp/yaml.h>

#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "core/world/world.h"

namespace semap {
namespace {

#ifndef SEMAP_OFFICE_YAML
#define SEMAP_OFFICE_YAML "examples/office/office.yaml"
#endif

using bench::ThreadCpuNs;

std::string ScenePath() {
  const char* env = std::getenv("SEMAP_OFFICE_SCENE");
  return env != nullptr ? env : SEMAP_OFFICE_YAML;
}

// Every `vertices` list under `node` scaled by `factor`.
void ScaleVertices(YAML::Node node, double factor) {
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (it->first.as<std::string>() == "vertices" && it->second.IsSequence()) {
        for (YAML::Node v : it->second) {
          for (size_t k = 0; k < v.size(); ++k) {
            v[k] = v[k].as<double>() * factor;
          }
        }
      } else {
        ScaleVertices(it->second, factor);
      }
    }
  } else if (node.IsSequence()) {
    for (YAML::Node child : node) ScaleVertices(child, factor);
  }
}

// The office with one model per instance: a copy of its model under a new
// name, mesh vertices scaled by 1 + (i + 1) * 1e-4.
std::string DistinctMeshScene(const std::string& path) {
  YAML::Node root = YAML::LoadFile(path);
  std::map<std::string, YAML::Node> models;
  for (YAML::Node m : root["models"]) models[m["name"].as<std::string>()] = m;
  YAML::Node out_models(YAML::NodeType::Sequence);
  size_t i = 0;
  for (YAML::Node inst : root["instances"]) {
    const std::string name = inst["model"].as<std::string>();
    YAML::Node copy = YAML::Clone(models.at(name));
    const std::string own = name + "__" + std::to_string(i);
    copy["name"] = own;
    ScaleVertices(copy["links"], 1.0 + static_cast<double>(i + 1) * 1e-4);
    out_models.push_back(copy);
    inst["model"] = own;
    ++i;
  }
  root["models"] = out_models;
  YAML::Emitter emitter;
  emitter << root;
  return emitter.c_str();
}

struct Input {
  std::string text;
  std::string source;
  std::string base_dir;
};

const Input& SceneInput(bool distinct) {
  static const Input kOffice = [] {
    Input in;
    in.source = ScenePath();
    in.base_dir = in.source.substr(0, in.source.find_last_of('/') + 1);
    YAML::Emitter e;
    e << YAML::LoadFile(in.source);
    in.text = e.c_str();
    return in;
  }();
  static const Input kDistinct = [] {
    Input in;
    in.source = ScenePath();
    in.base_dir = in.source.substr(0, in.source.find_last_of('/') + 1);
    in.text = DistinctMeshScene(in.source);
    return in;
  }();
  return distinct ? kDistinct : kOffice;
}

// Reads every link's obb3d and hull3d of every model (what an eager load
// computed).
void ReadEveryKind(const SceneDescription& scene) {
  for (const Model& m : scene.models) {
    for (const Link& link : m.links) {
      if (!link.geometry.has_value()) continue;
      benchmark::DoNotOptimize(link.geometry->obb3.get());
      benchmark::DoNotOptimize(link.geometry->hull3.get());
    }
    if (m.rest_geometry().has_value()) {
      benchmark::DoNotOptimize(m.rest_geometry()->obb3.get());
      benchmark::DoNotOptimize(m.rest_geometry()->hull3.get());
    }
  }
}

// One load: scene text to world; with `eager`, every kind read after.
void LoadOnce(const Input& in, bool eager, size_t* models, size_t* instances) {
  SceneDescription scene = LoadSceneString(in.text, in.base_dir, in.source);
  World world = BuildWorld(scene);
  if (eager) ReadEveryKind(scene);
  *models = scene.models.size();
  *instances = scene.instances.size();
  benchmark::DoNotOptimize(world);
}

std::map<bool, double>& EagerNsPerLoad() {
  static std::map<bool, double> ns;
  return ns;
}

// Times loads of the scene of state.range(0) (distinct meshes or not);
// returns the CPU time per load and sets the count counters.
double TimeLoads(benchmark::State& state, bool eager) {
  const Input& in = SceneInput(state.range(0) != 0);
  size_t models = 0, instances = 0;
  const double t0 = ThreadCpuNs();
  for (auto _ : state) LoadOnce(in, eager, &models, &instances);
  state.counters["models"] = static_cast<double>(models);
  state.counters["instances"] = static_cast<double>(instances);
  return (ThreadCpuNs() - t0) / static_cast<double>(state.iterations());
}

void BM_LoadEager(benchmark::State& state) {
  EagerNsPerLoad()[state.range(0) != 0] = TimeLoads(state, true);
}

void BM_Load(benchmark::State& state) {
  const bool distinct = state.range(0) != 0;
  const double ours = TimeLoads(state, false);
  if (EagerNsPerLoad().count(distinct) == 0) {
    size_t models = 0, instances = 0;
    const double e0 = ThreadCpuNs();
    LoadOnce(SceneInput(distinct), true, &models, &instances);
    EagerNsPerLoad()[distinct] = ThreadCpuNs() - e0;
  }
  state.counters["x_vs_eager"] = EagerNsPerLoad()[distinct] / ours;
}

BENCHMARK(BM_LoadEager)->ArgName("distinct")->Arg(0)->Arg(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Load)->ArgName("distinct")->Arg(0)->Arg(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace semap

BENCHMARK_MAIN();
