# SPDX-License-Identifier: Apache-2.0
# Unit, randomized and differential tests. Each area of core has its own
# executable linking only the parts it needs, so an area builds and tests
# alone.
find_package(GTest REQUIRED)
include(GoogleTest)

set(SEMAP_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data" CACHE PATH
    "Third-party test data (URDFs, meshes, QSRlib outputs; see its README.md)")

# tests/common/: error checks, dumps and builders shared by the executables
# (header-only, included as "tests/common/...").
add_library(semap_test_common INTERFACE)
target_include_directories(semap_test_common INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(semap_test_common INTERFACE Eigen3::Eigen GTest::gtest)

# semap_test(NAME <exe> PARTS <core parts...> SOURCES <files...> [LIBS ...]
#            [PREFIX <prefix of the ctest names>])
function(semap_test)
  cmake_parse_arguments(T "" "NAME;PREFIX" "PARTS;SOURCES;LIBS" ${ARGN})
  set(objects)
  foreach(part IN LISTS T_PARTS)
    list(APPEND objects $<TARGET_OBJECTS:semap_core_${part}>)
  endforeach()
  add_executable(${T_NAME} ${T_SOURCES} ${objects})
  target_include_directories(${T_NAME} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${T_NAME} PRIVATE semap_test_common Eigen3::Eigen
    GTest::gtest_main GTest::gmock ${T_LIBS})
  # The common part's geodetic conversions use GeographicLib.
  if("common" IN_LIST T_PARTS)
    target_link_libraries(${T_NAME} PRIVATE ${GeographicLib_LIBRARIES})
  endif()
  # The geometry part's mesh reader uses assimp (COLLADA).
  if("geometry" IN_LIST T_PARTS)
    target_link_libraries(${T_NAME} PRIVATE assimp::assimp)
  endif()
  target_compile_definitions(${T_NAME} PRIVATE
    SEMAP_TEST_DATA="${SEMAP_TEST_DATA_DIR}"
    SEMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SEMAP_BINARY_DIR="${PROJECT_BINARY_DIR}")
  semap_warnings(${T_NAME})
  if(T_PREFIX)
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60 TEST_PREFIX ${T_PREFIX})
  else()
    gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

semap_test(NAME semap_common_tests PARTS common
  SOURCES core/pose_test.cpp core/error_test.cpp common/expect_error_test.cpp)

semap_test(NAME semap_geometry_tests PARTS common geometry
  SOURCES core/mesh_test.cpp core/mesh_io_test.cpp core/geometry_set_test.cpp
  LIBS CGAL::CGAL)

semap_test(NAME semap_model_tests PARTS common geometry model
  SOURCES core/model_test.cpp core/urdf_import_test.cpp
  LIBS CGAL::CGAL urdfdom::urdfdom_model)

semap_test(NAME semap_world_tests PARTS common geometry model world
  SOURCES core/frame_tree_test.cpp core/taxonomy_test.cpp core/world_test.cpp
  LIBS CGAL::CGAL urdfdom::urdfdom_model)

semap_test(NAME semap_scene_tests PARTS common geometry model world spatial qsr query scene
  SOURCES core/scene_test.cpp core/scene_world_test.cpp
  LIBS CGAL::CGAL urdfdom::urdfdom_model yaml-cpp nlohmann_json::nlohmann_json
    Boost::boost fcl)

semap_test(NAME semap_qsr_tests PARTS common qsr
  SOURCES core/qsr_test.cpp core/qsr_qsrlib_test.cpp
  LIBS nlohmann_json::nlohmann_json)

semap_test(NAME semap_spatial_tests PARTS common geometry spatial qsr
  SOURCES core/planar_test.cpp core/planar_union_test.cpp core/solid_test.cpp
    core/solid_parts_test.cpp
    core/relation_test_test.cpp
    core/test_catalogue_test.cpp
  LIBS CGAL::CGAL Boost::boost fcl)

# Directional tests, `on` and the calculi against an independent box oracle
# (tests/core/box_oracle.h, which uses no core code).
semap_test(NAME semap_box_oracle_tests PARTS common geometry spatial qsr
  SOURCES core/box_oracle.cpp core/box_oracle_test.cpp
  LIBS CGAL::CGAL Boost::boost fcl)

# One-shot queries against the brute-force oracle.
semap_test(NAME semap_query_tests PARTS common geometry model world spatial qsr scene query
  SOURCES core/query_test.cpp
  LIBS CGAL::CGAL urdfdom::urdfdom_model yaml-cpp nlohmann_json::nlohmann_json
    Boost::boost fcl)

# Headers of a module may not include a module to its right
# (core <- incremental <- rules <- web <- dds <- apps).
add_test(NAME include_boundaries
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
          -P ${PROJECT_SOURCE_DIR}/scripts/check_includes.cmake)

semap_test(NAME semap_incremental_tests
  SOURCES incremental/dynamic_bvh_test.cpp
    incremental/update_batch_test.cpp incremental/engine_test.cpp
    incremental/round_hook_test.cpp incremental/differential_test.cpp
    incremental/culling_test.cpp incremental/update_writer_test.cpp
    incremental/parallel_test.cpp
  LIBS semap_incremental nlohmann_json::nlohmann_json)

# The rule language and its incremental evaluator, with the differential
# test against a naive from-scratch evaluator.
semap_test(NAME semap_rules_tests PARTS common PREFIX rules.
  SOURCES rules/program_test.cpp rules/evaluator_test.cpp
    rules/differential_test.cpp
  LIBS semap_rules nlohmann_json::nlohmann_json)

# The spatial engine and the rules together (rules/semantic_map.h).
# Specs and queries over derived classes, with their differential test.
semap_test(NAME semap_semantic_map_tests PARTS common PREFIX rules.
  SOURCES rules/semantic_map_test.cpp rules/derived_selector_test.cpp
    rules/checkpoint_test.cpp
  LIBS semap_semantic_map)

# The embedded store (store/store.h): reopen equals a map that never
# stopped, the fact history, refused files, a full disk, retention.
semap_test(NAME semap_store_tests PREFIX store.
  SOURCES store/store_test.cpp
  LIBS semap_store SQLite::SQLite3)

# The RDF writer of rules/ (rules/rdf_export.h).
semap_test(NAME semap_rdf_tests
  SOURCES rules/rdf_export_test.cpp
  LIBS semap_rdf)

# Navigation maps (maps/, docs/navmap.md): against an independent
# rasterisation of examples/navmap, and the live map against a full one.
semap_test(NAME semap_maps_tests PREFIX maps.
  SOURCES maps/nav_map_test.cpp maps/live_nav_map_test.cpp
  LIBS semap_maps)

# The semap program (tests/apps/, label `cli`).
if(TARGET semap)
  add_subdirectory(apps)
endif()

# DDS tests with real processes (tests/dds/, label `dds`).
if(TARGET semapd)
  add_subdirectory(dds)
endif()

# The floor plan and the web view (tests/web/, label `web`).
add_subdirectory(web)

# The installed CMake package and the Debian packages (tests/install/,
# label `install`).
add_subdirectory(install)

# The paper's applications (examples/office bind, examples/agriculture):
# topological restructuring and inventories, GNSS fixes, the arm's
# per-link re-computation (examples/arm).
semap_test(NAME semap_apps_tests PREFIX apps.
  SOURCES apps/restructuring_test.cpp apps/gnss_test.cpp apps/arm_test.cpp
  LIBS semap_semantic_map)
