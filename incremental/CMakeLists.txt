# SPDX-License-Identifier: Apache-2.0
# semap_incremental: the maintained side of semap (dependency graph, dynamic
# BVH, relation specs, fact store, engine). The dynamic BVH is also its own
# small library, semap_incremental_bvh: it needs only core's header-only Aabb3
# and SEMAP_DEMAND from core/common, so programs that use just the broad
# phase (bench/dynamic_bvh_bench) build while the rest of the module changes.
add_library(semap_incremental_bvh STATIC
  dynamic_bvh.cpp
  $<TARGET_OBJECTS:semap_core_common>)
target_include_directories(semap_incremental_bvh PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# core/common's geodetic.cpp (in its objects) needs GeographicLib.
target_link_libraries(semap_incremental_bvh PUBLIC Eigen3::Eigen
  PRIVATE ${GeographicLib_LIBRARIES})
target_compile_features(semap_incremental_bvh PUBLIC cxx_std_20)
# Position-independent, as core's parts are, so that the Python module
# (python/, a shared object) can link the static libraries.
set_target_properties(semap_incremental_bvh PROPERTIES POSITION_INDEPENDENT_CODE ON)
semap_warnings(semap_incremental_bvh)

add_library(semap_incremental STATIC
  update_batch.cpp
  fact_store.cpp
  engine.cpp
  worker_pool.cpp
  checkpoint.cpp)
add_library(semap::incremental ALIAS semap_incremental)
target_include_directories(semap_incremental PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_incremental
  PUBLIC semap::core semap_incremental_bvh
  PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_compile_features(semap_incremental PUBLIC cxx_std_20)
set_target_properties(semap_incremental PROPERTIES POSITION_INDEPENDENT_CODE ON)
semap_warnings(semap_incremental)
