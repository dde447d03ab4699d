# SPDX-License-Identifier: Apache-2.0
# semap_core: geometry, frames, models, instances, import and scene files.
# Each area is an object library so that it builds and tests on its own;
# semap_core bundles them. CGAL, assimp, urdfdom and yaml-cpp stay PRIVATE.

function(semap_core_part name)
  add_library(${name} OBJECT ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC Eigen3::Eigen)
  target_compile_features(${name} PUBLIC cxx_std_20)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  semap_warnings(${name})
endfunction()

semap_core_part(semap_core_common
  common/error.cpp
  common/pose.cpp
  common/geodetic.cpp)
# GeographicLib (LocalCartesian) only inside geodetic.cpp.
target_include_directories(semap_core_common SYSTEM PRIVATE ${GeographicLib_INCLUDE_DIRS})

semap_core_part(semap_core_geometry
  geometry/mesh.cpp
  geometry/mesh_io.cpp
  geometry/geometry_set.cpp
  geometry/box_search.cpp)
# assimp reads COLLADA only, inside mesh_io.cpp.
target_link_libraries(semap_core_geometry PRIVATE CGAL::CGAL assimp::assimp)
# The sanitizer build compiles CGAL's box search optimised and without
# instrumentation: it is CGAL's code, and instrumented at -O1 (Eigen's 3x3
# products not inlined) it made grounding the office 40 times slower
# (79 s instead of 1.8 s), most of the sanitizer stage's time.
if(SEMAP_SANITIZE)
  set_source_files_properties(geometry/box_search.cpp
    PROPERTIES COMPILE_OPTIONS "-O2;-fno-sanitize=all")
endif()

semap_core_part(semap_core_model
  model/model.cpp
  model/urdf_import.cpp)
target_link_libraries(semap_core_model PRIVATE urdfdom::urdfdom_model)

semap_core_part(semap_core_world
  world/taxonomy.cpp
  frames/frame_tree.cpp
  world/world.cpp)

semap_core_part(semap_core_qsr
  qsr/qsr.cpp)

semap_core_part(semap_core_spatial
  spatial/metric.cpp
  spatial/topology.cpp
  spatial/planar.cpp
  spatial/planar_exact.cpp
  spatial/solid.cpp
  spatial/solid_mesh.cpp
  spatial/relation_test.cpp
  spatial/test_catalogue.cpp)
target_link_libraries(semap_core_spatial PRIVATE Boost::boost CGAL::CGAL fcl)

semap_core_part(semap_core_scene
  scene/scene.cpp
  scene/scene_document.cpp
  scene/scene_decode.cpp
  scene/scene_link.cpp
  scene/scene_write.cpp
  scene/scene_world.cpp)
target_link_libraries(semap_core_scene PRIVATE yaml-cpp nlohmann_json::nlohmann_json)

semap_core_part(semap_core_query
  query/relation_spec.cpp
  query/spec_params.cpp
  query/query_options.cpp
  query/query.cpp
  query/inventory.cpp)
target_link_libraries(semap_core_query PRIVATE nlohmann_json::nlohmann_json)

add_library(semap_core STATIC
  $<TARGET_OBJECTS:semap_core_common>
  $<TARGET_OBJECTS:semap_core_geometry>
  $<TARGET_OBJECTS:semap_core_model>
  $<TARGET_OBJECTS:semap_core_world>
  $<TARGET_OBJECTS:semap_core_scene>
  $<TARGET_OBJECTS:semap_core_qsr>
  $<TARGET_OBJECTS:semap_core_spatial>
  $<TARGET_OBJECTS:semap_core_query>)
add_library(semap::core ALIAS semap_core)
target_include_directories(semap_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_core
  PUBLIC Eigen3::Eigen
  PRIVATE CGAL::CGAL assimp::assimp urdfdom::urdfdom_model yaml-cpp nlohmann_json::nlohmann_json
          Boost::boost fcl ${GeographicLib_LIBRARIES})
target_compile_features(semap_core PUBLIC cxx_std_20)
