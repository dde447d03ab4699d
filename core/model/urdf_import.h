// SPDX-License-Identifier: Apache-2.0
// URDF import through urdfdom: links, joints and collision geometry (box,
// cylinder, sphere, mesh with scale) into a Model. Mesh URIs are resolved
// relative to the URDF, through a package map for package://name/..., and as
// a fallback by stripping package:// and resolving relative to the URDF.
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
  MeshLimits mesh_limits;
  /** Files larger than this are refused (kTooLarge). */
  uint64_t max_file_bytes = uint64_t{64} << 20;
};

/**
 * Parses a URDF file into a finalised Model named after the robot.
 * @throws Error kFileNotFound, kParse (with urdfdom's reason), kBadMesh /
 * kFileNotFound for meshes (naming link and file), kUnsupported for
 * planar/floating joints; the location is the file and the element.
 */
Model ImportUrdf(const std::string& path, const UrdfOptions& options = {});

/** Same from a string; `base_dir` resolves relative mesh paths. */
Model ImportUrdfString(const std::string& xml, const std::string& base_dir,
                       const std::string& source_name,
                       const UrdfOptions& options = {});

}  // namespace semap
