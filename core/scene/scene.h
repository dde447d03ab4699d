// SPDX-License-Identifier: Apache-2.0
// The scene file (docs/scene-format.md) as a value: format version,
// taxonomy, models (inline links and joints, or a URDF), instances, the
// maintained relation specs and the rules, plus loading it from YAML or JSON
// with complete validation (every error names file, line and element) and
// writing it back so that load -> write -> load gives the same description.
// Building a World from a description is scene_world.h's job, not this one's.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/common/geodetic.h"
#include "core/common/pose.h"
#include "core/geometry/geometry_set.h"
#include "core/geometry/mesh_io.h"
#include "core/model/model.h"
#include "core/model/urdf_import.h"
#include "core/query/relation_spec.h"

namespace semap {

/** The only format version this reader understands (`semap: 1`). */
inline constexpr int kSceneFormatVersion = 1;

/** Name of the root frame every instance hangs from by default. */
inline constexpr const char* kMapFrame = FrameTree::kRootName;

/** Limits and import settings for LoadScene. */
struct SceneOptions {
  /** Scene files larger than this are refused before reading (kTooLarge). */
  uint64_t max_file_bytes = uint64_t{4} << 30;
  /** More instances than this are refused while reading (kTooLarge). */
  uint64_t max_instances = 2'000'000;
  /** Settings for `urdf:` models (packages, limits). */
  UrdfOptions urdf;
  /** Limits for mesh files referenced by inline models. */
  MeshLimits mesh_limits;
};

/** One taxonomy line: `class_name: parent` (parent empty for a root). */
struct TaxonomyEntry {
  std::string class_name;
  std::string parent;

  friend bool operator==(const TaxonomyEntry&, const TaxonomyEntry&) = default;
};

/**
 * Where a model came from, parallel to SceneDescription::models. For a URDF
 * model, `urdf` is the path as written in the file and `resolved_urdf` the
 * path that was read; both are empty for inline models.
 */
struct ModelSource {
  std::string urdf;
  std::string resolved_urdf;

  bool is_urdf() const { return !urdf.empty(); }
  friend bool operator==(const ModelSource&, const ModelSource&) = default;
};

/** How an instance pose was written; write-back keeps the same form. */
enum class PoseForm { kRpy, kQuat };

/** One `instances` entry. */
struct InstanceDesc {
  std::string name;
  std::string model;
  std::string parent = kMapFrame;
  /** X_PI: parent frame to instance frame; rotation is orthonormal. */
  Transform pose = Transform::Identity();
  /** Joint positions by joint name (movable joints of the model only). */
  std::map<std::string, double> joints;
  PoseForm pose_form = PoseForm::kRpy;
};


/**
 * A whole scene file. Models are Finalize()d. Instances, relations and rules
 * keep the file's order; names are unique and every cross reference (model,
 * joint, class, instance, parent frame) has been checked.
 */
struct SceneDescription {
  // Copyable and movable value type.
  int version = kSceneFormatVersion;
  /** File name used in messages (the path given to LoadScene). */
  std::string source;
  /** Directory that relative mesh and URDF paths were resolved against. */
  std::string base_dir;
  std::vector<TaxonomyEntry> taxonomy;
  std::vector<Model> models;
  std::vector<ModelSource> model_sources;  // parallel to models
  std::vector<InstanceDesc> instances;
  std::vector<RelationSpecDesc> relations;
  /** The rules (DESIGN section 8), one rule a string, in file order. */
  std::vector<std::string> rules;
  /** The line of each rule in the file (0 when unknown), parallel to rules. */
  std::vector<int> rule_lines;
  /** `geodetic_origin`: the WGS84 point of the map frame's origin, which
   * makes the map frame a local east-north-up frame (core/common/geodetic.h)
   * and lets `gnss` updates place frames. */
  std::optional<GeodeticOrigin> geodetic_origin;

  /** Index into models, by name (linear search). */
  std::optional<size_t> FindModel(const std::string& name) const;
  /** Index into instances, by name (linear search). */
  std::optional<size_t> FindInstance(const std::string& name) const;
};

/**
 * Reads and validates a scene file: YAML, or JSON when the extension is
 * `.json` or the first non-blank character is `{`. Nothing is returned
 * unless the whole file is valid. Relative mesh and URDF paths resolve
 * against the file's directory.
 *
 * Error locations read `file:line element-path`, e.g.
 * `office.yaml:41 instances[3].pose.quat`.
 * @throws Error kFileNotFound (the scene, a mesh or a URDF), kTooLarge (file
 * beyond max_file_bytes, checked before reading; more than max_instances;
 * meshes beyond the limits), kParse (syntax; JSON errors give the byte
 * offset), kUnsupported (format version), kMissingField, kBadValue (wrong
 * type, unknown key, out-of-range value, unknown test or enum value),
 * kNotANumber (NaN or infinity), kBadQuaternion, kDuplicateName (class,
 * model, instance, relation or map key), kUnknownModel, kUnknownJoint,
 * kUnknownLink (joint naming a missing link), kUnknownClass, kUnknownInstance,
 * kUnknownFrame (instance parent), kCycle (taxonomy or parent chain), kBadMesh,
 * and the errors of ImportUrdf and Model::Finalize with the scene location
 * prefixed to their message.
 */
SceneDescription LoadScene(const std::string& path,
                           const SceneOptions& options = {});

/**
 * Same from text. `base_dir` resolves relative paths; `name` names the
 * document in messages (and tells JSON from YAML by its extension when the
 * text does not start with `{`).
 * @throws Error as LoadScene.
 */
SceneDescription LoadSceneString(const std::string& text,
                                 const std::string& base_dir,
                                 const std::string& name,
                                 const SceneOptions& options = {});

/**
 * The description as a YAML scene file. Numbers are written shortest-exact
 * (they read back to the same double); mesh files and URDFs are written as
 * the paths they were given as; inline meshes as vertices and triangles.
 */
std::string SceneToYaml(const SceneDescription& scene);

/** The description as a JSON scene file (same content as SceneToYaml). */
std::string SceneToJson(const SceneDescription& scene);

/** One relation spec as the JSON object of a scene file's `relations`
 * entry, on one line (the `add_relation` value of an update stream). */
std::string RelationToJson(const RelationSpecDesc& relation);

/**
 * Writes YAML, or JSON when `path` ends in `.json`. When `path` is in another
 * directory than scene.base_dir, relative mesh and URDF paths are rewritten
 * as absolute resolved paths so that the new file still finds them.
 * @throws Error kFileNotFound when the file cannot be written.
 */
void WriteScene(const SceneDescription& scene, const std::string& path);

/**
 * The classes the rules may derive: the predicates of the unary rule heads
 * (`Office(r) :- ...`), by a shallow reading of each rule's head (rules/
 * parses the rules fully). Sorted, unique. Selectors may name them.
 */
std::vector<std::string> RuleHeadClasses(const std::vector<std::string>& rules);

}  // namespace semap
