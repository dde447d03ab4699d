// SPDX-License-Identifier: Apache-2.0
// Reading mesh files (STL binary and ASCII, OBJ, PLY, OFF through CGAL's
// polygon-soup IO; COLLADA through assimp) into a TriangleMesh, with the
// limits that keep an absurd file from exhausting memory. Polygons with more
// than three corners are fanned into triangles.
#pragma once

#include <cstdint>
#include <string>

#include "core/geometry/mesh.h"

namespace semap {

struct MeshLimits {
  /** Files larger than this are refused before reading (kTooLarge). */
  uint64_t max_file_bytes = uint64_t{512} << 20;
  /** Meshes with more triangles than this are refused (kTooLarge). */
  uint64_t max_triangles = 5'000'000;
};

/**
 * Reads a mesh file; the format is chosen by extension (case-insensitive:
 * .stl, .obj, .ply, .off, .dae). Binary STL is told from ASCII by its size
 * (84 + 50 n bytes), not by a leading "solid".
 *
 * COLLADA (.dae): every mesh instanced by the scene's nodes, with the node
 * transforms applied, in metres (`<unit meter="m">` scales the coordinates),
 * triangulated, points and lines dropped, identical positions welded.
 * `<up_axis>` is not applied, as in RViz, MoveIt and Gazebo: a ROS mesh's
 * coordinates are its link's coordinates (x forward, z up) whatever the
 * exporter wrote (urdf_tutorial's Y_UP fingers rely on this).
 * @throws Error kFileNotFound, kUnsupported (extension, e.g. .3ds), kBadMesh
 * (unreadable, no triangles, non-finite coordinates, indices out of range),
 * kTooLarge; the message names the file.
 */
TriangleMesh ReadMeshFile(const std::string& path,
                          const MeshLimits& limits = {});

/** Writes OFF (used by scene write-back for inline meshes and by tests). */
void WriteOffFile(const TriangleMesh& mesh, const std::string& path);

}  // namespace semap
