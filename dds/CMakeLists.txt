# SPDX-License-Identifier: Apache-2.0
# semap_dds: the only module that includes Cyclone DDS (C API) or idlc
# output. IDL types in idl/, RAII wrappers, the daemon core behind semapd and
# the client side (publishers and subscribers speaking semap value types)
# used by the examples, tests and benches.
find_package(CycloneDDS 0.10 QUIET)
if(NOT CycloneDDS_FOUND OR NOT COMMAND idlc_generate)
  # semapd, the DDS examples and tests are skipped (they test for the
  # targets); scripts/setup.sh installs cyclonedds-dev and cyclonedds-tools.
  message(WARNING "SEMAP_BUILD_DDS: Cyclone DDS (cyclonedds-dev, "
                  "cyclonedds-tools) not found; semap_dds is not built")
  return()
endif()

idlc_generate(TARGET semap_dds_idl FILES idl/semap.idl idl/ros2.idl
  WARNINGS no-implicit-extensibility)
# The generated C compiles once, here, without our C++ warning flags (the
# INTERFACE target would add its sources to every target linking it).
add_library(semap_dds_types STATIC)
# Build-interface only: the generated sources are compiled in, so the
# installed package (packaging/) does not name the idlc target or the build
# folder.
target_link_libraries(semap_dds_types PRIVATE $<BUILD_INTERFACE:semap_dds_idl>
  PUBLIC CycloneDDS::ddsc)
target_include_directories(semap_dds_types PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>)
set_target_properties(semap_dds_types PROPERTIES LINKER_LANGUAGE C)

add_library(semap_dds STATIC
  convert.cpp
  daemon.cpp
  client.cpp
  security.cpp
  markers.cpp
  viz.cpp)
add_library(semap::dds ALIAS semap_dds)
target_include_directories(semap_dds PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_dds
  PUBLIC semap_store semap_semantic_map semap_maps semap_incremental semap_core
  PRIVATE semap_dds_types CycloneDDS::ddsc)
target_compile_features(semap_dds PUBLIC cxx_std_20)
semap_warnings(semap_dds)

# The DDS examples live in examples/dds/ (semap-dds-pub, semap-dds-sub).
add_subdirectory(${PROJECT_SOURCE_DIR}/examples/dds
                 ${PROJECT_BINARY_DIR}/examples/dds)

# End-to-end bench (bench/dds/; run it with bench/dds/run_dds_bench.sh).
if(SEMAP_BUILD_BENCH)
  add_executable(semap-dds-bench ${PROJECT_SOURCE_DIR}/bench/dds/dds_e2e_bench.cpp)
  set_target_properties(semap-dds-bench PROPERTIES
    RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench/dds)
  target_include_directories(semap-dds-bench PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(semap-dds-bench PRIVATE semap::dds CLI11::CLI11)
  semap_warnings(semap-dds-bench)
endif()
