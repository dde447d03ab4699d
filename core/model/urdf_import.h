// SPDX-License-Identifier: Apache-2.0
// URDF import through urdfdom: links, joints and collision geometry (box,
// cylinder, sphere, mesh with scale) into a Model. Mesh URIs are resolved
// relative to the URDF, through a package map for package://name/..., and as
// a fallback by stripping package:// and resolving relative to the URDF.
// A mesh in a format the mesh reader does not handle (e.g. .3ds) fails the
// import unless `skip_unsupported_meshes` drops it with a warning.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/geometry/mesh_io.h"
#include "core/model/model.h"

namespace semap {

struct UrdfOptions {
  /** package name -> directory holding that package. */
  std::map<std::string, std::string> packages;
  /** Extra directories tried in order for package://name (name/ inside). */
  std::vector<std::string> package_search_path;
  /** Use visual geometry for links that have no collision geometry. */
  bool visual_fallback = true;
  /**
   * Drop mesh shapes whose format ReadMeshFile does not support (kUnsupported,
   * e.g. .3ds) and note each in Model::warnings, instead of failing.
   */
  bool skip_unsupported_meshes = false;
  MeshLimits mesh_limits;
  /** Files larger than this are refused (kTooLarge). */
  uint64_t max_file_bytes = uint64_t{64} << 20;
};

/**
 * Parses a URDF file into a finalised Model named after the robot (name and
 * class_name; the file's stem when the robot's name is empty), with `source`
 * = `path`. Links take their collision shapes (or
 * their visual shapes when they have none and `visual_fallback` is set).
 *
 * Mesh filenames are resolved in this order: absolute path; `file://` URI;
 * relative to the URDF's directory; for `package://name/rest`:
 * `packages[name]/rest`, then `dir/name/rest` for each `package_search_path`
 * entry, then the pybullet fallbacks `urdf_dir/name/rest` and
 * `urdf_dir/rest`, then `ancestor/rest` for the nearest ancestor directory
 * of the URDF that is itself called `name`.
 *
 * What urdfdom logs through console_bridge while parsing is captured: it
 * becomes the kParse message when parsing fails and Model::warnings (with
 * the shapes dropped) when it succeeds.
 * @throws Error kFileNotFound (the URDF, or a mesh: the message names link,
 * URI and the paths tried), kTooLarge (file beyond max_file_bytes, or a mesh
 * beyond mesh_limits), kParse (with urdfdom's reason), kBadMesh (naming link
 * and file), kUnsupported (planar/floating joints naming the joint; meshes in
 * an unsupported format unless skip_unsupported_meshes), and Finalize()'s
 * errors; the location is the file and the element.
 */
Model ImportUrdf(const std::string& path, const UrdfOptions& options = {});

/**
 * Same from a string; `base_dir` resolves relative mesh paths and
 * `source_name` names the document in messages and Model::source.
 */
Model ImportUrdfString(const std::string& xml, const std::string& base_dir,
                       const std::string& source_name,
                       const UrdfOptions& options = {});

}  // namespace semap
