// SPDX-License-Identifier: Apache-2.0
// libFuzzer harness of one mesh reader: the input becomes a file named
// fuzz<SEMAP_FUZZ_MESH_EXT> (the reader picks the format by extension) and
// is read with small limits. Bad input must end in semap::Error; a mesh that
// is returned must have only finite vertices and indices in range.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "core/geometry/mesh_io.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      semap::fuzz::WriteTemp("fuzz" SEMAP_FUZZ_MESH_EXT, data, size);
  semap::MeshLimits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_triangles = 100'000;
  try {
    const semap::TriangleMesh mesh = semap::ReadMeshFile(path, limits);
    if (mesh.triangles.empty()) semap::fuzz::Die("a mesh without triangles");
    for (const auto& v : mesh.vertices) {
      if (!v.allFinite()) semap::fuzz::Die("a non-finite vertex");
    }
    for (const auto& t : mesh.triangles) {
      for (uint32_t i : t) {
        if (i >= mesh.vertices.size()) semap::fuzz::Die("index out of range");
      }
    }
  } catch (const semap::Error& e) {
    if (e.info().message.empty()) semap::fuzz::Die("an error without text");
  }
  return 0;
}
