// SPDX-License-Identifier: Apache-2.0
// libFuzzer harness of URDF import: the input is a URDF document, imported
// with mesh paths resolved against the bullet3 test data (so that seeds
// reading real meshes keep doing so). Bad input must end in semap::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/common/error.h"
#include "core/model/urdf_import.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const semap::Model model = semap::ImportUrdfString(
        xml, SEMAP_FUZZ_DATA "/urdf/bullet3", "fuzz.urdf");
    (void)model.rest_geometry();
  } catch (const semap::Error& e) {
    if (e.info().message.empty()) semap::fuzz::Die("an error without text");
  }
  return 0;
}
