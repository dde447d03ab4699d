# SPDX-License-Identifier: Apache-2.0
# libFuzzer harnesses (SEMAP_BUILD_FUZZ, clang only): the scene reader (YAML
# and JSON), URDF import, every mesh reader, the update-stream parser and
# DDS sample conversion. Every library they link is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt).
# scripts/fuzz.sh builds the target semap_fuzzers and runs each harness on
# its seed corpus.

add_custom_target(semap_fuzzers)

# semap_fuzzer(<name> <source> LIBS <libs...> [DEFS <definitions...>])
function(semap_fuzzer name source)
  cmake_parse_arguments(F "" "" "LIBS;DEFS" ${ARGN})
  add_executable(${name} ${source})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${name} PRIVATE
    SEMAP_FUZZ_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    SEMAP_FUZZ_WORLD="${CMAKE_CURRENT_SOURCE_DIR}/fuzz_world.yaml"
    ${F_DEFS})
  semap_warnings(${name})
  add_dependencies(semap_fuzzers ${name})
endfunction()

semap_fuzzer(fuzz_scene_yaml scene_fuzzer.cpp LIBS semap_incremental
  DEFS SEMAP_FUZZ_SCENE_NAME="fuzz.yaml")
semap_fuzzer(fuzz_scene_json scene_fuzzer.cpp LIBS semap_incremental
  DEFS SEMAP_FUZZ_SCENE_NAME="fuzz.json")
semap_fuzzer(fuzz_urdf urdf_fuzzer.cpp LIBS semap_incremental)
foreach(ext stl obj ply off dae)
  semap_fuzzer(fuzz_mesh_${ext} mesh_fuzzer.cpp LIBS semap_incremental
    DEFS SEMAP_FUZZ_MESH_EXT=".${ext}")
endforeach()
semap_fuzzer(fuzz_update_stream update_stream_fuzzer.cpp
  LIBS semap_incremental)
if(TARGET semap_dds)
  semap_fuzzer(fuzz_dds_convert dds_convert_fuzzer.cpp
    LIBS semap_dds semap_dds_types)
endif()
