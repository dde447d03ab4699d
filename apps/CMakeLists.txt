# SPDX-License-Identifier: Apache-2.0
# The programs: `semap` (command line: check, ground, query, replay, why,
# export, navmap, render, history, facts). semapd (the DDS
# daemon) joins here when SEMAP_BUILD_DDS is on.

# The input path the commands share (semap/check_command.h: loading a scene
# or a URDF, the one-line error messages). The Python module (python/) links
# it too, so it is position-independent.
add_library(semap_cli_input OBJECT semap/check_command.cpp)
target_include_directories(semap_cli_input PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(semap_cli_input PUBLIC cxx_std_20)
target_link_libraries(semap_cli_input PUBLIC semap::semantic_map semap::core
  CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(semap_cli_input PROPERTIES POSITION_INDEPENDENT_CODE ON)
semap_warnings(semap_cli_input)

add_executable(semap
  semap/main.cpp
  semap/ground_command.cpp
  semap/query_command.cpp
  semap/replay_command.cpp
  semap/why_command.cpp
  semap/export_command.cpp
  semap/footprint_format.cpp
  semap/inventory_command.cpp
  semap/navmap_command.cpp
  semap/store_command.cpp
  semap/render_command.cpp)
target_include_directories(semap PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_features(semap PRIVATE cxx_std_20)
target_link_libraries(semap PRIVATE semap_cli_input semap::maps semap::web semap::store semap::semantic_map semap::rdf semap::incremental semap::core CLI11::CLI11
  nlohmann_json::nlohmann_json)
semap_warnings(semap)

# semapd: the DDS daemon (SEMAP_BUILD_DDS).
if(TARGET semap_dds)
  add_executable(semapd semapd/main.cpp)
  target_include_directories(semapd PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_features(semapd PRIVATE cxx_std_20)
  target_link_libraries(semapd PRIVATE semap::dds semap::maps semap::web semap::store
    CLI11::CLI11)
  semap_warnings(semapd)
endif()
