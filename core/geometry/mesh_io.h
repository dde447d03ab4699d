// SPDX-License-Identifier: Apache-2.0
// Reading mesh files (STL binary and ASCII, OBJ, PLY, OFF) into a
// TriangleMesh through CGAL's polygon-soup IO, with the limits that keep an
// absurd file from exhausting memory. Polygons with more than three corners
// are fanned into triangles.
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
 * .stl, .obj, .ply, .off). Binary STL is told from ASCII by its size
 * (84 + 50 n bytes), not by a leading "solid".
 * @throws Error kFileNotFound, kUnsupported (extension, e.g. .dae), kBadMesh
 * (unreadable, no triangles, non-finite coordinates, indices out of range),
 * kTooLarge; the message names the file.
 */
TriangleMesh ReadMeshFile(const std::string& path,
                          const MeshLimits& limits = {});

/** Writes OFF (used by scene write-back for inline meshes and by tests). */
void WriteOffFile(const TriangleMesh& mesh, const std::string& path);

}  // namespace semap
