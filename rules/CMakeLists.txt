# SPDX-License-Identifier: Apache-2.0
# semap_rules: the rule language (parser, checks, stratification) and its
# incremental evaluator. It sees names, facts and the taxonomy only: it links
# core/common (errors) and nothing of the geometry.
add_library(semap_rules STATIC
  program.cpp
  evaluator.cpp
  explanation.cpp
  $<TARGET_OBJECTS:semap_core_common>)
add_library(semap::rules ALIAS semap_rules)
target_include_directories(semap_rules PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_rules
  PRIVATE nlohmann_json::nlohmann_json ${GeographicLib_LIBRARIES})
target_compile_features(semap_rules PUBLIC cxx_std_20)
# Position-independent for the Python module (python/), as core's parts are.
set_target_properties(semap_rules PROPERTIES POSITION_INDEPENDENT_CODE ON)
semap_warnings(semap_rules)

# semap_semantic_map: the spatial engine and the rules maintained together
# (rules/semantic_map.h), for the programs and the daemon.
add_library(semap_semantic_map STATIC semantic_map.cpp)
add_library(semap::semantic_map ALIAS semap_semantic_map)
target_include_directories(semap_semantic_map PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_semantic_map PUBLIC semap_rules semap::incremental)
target_compile_features(semap_semantic_map PUBLIC cxx_std_20)
set_target_properties(semap_semantic_map PROPERTIES POSITION_INDEPENDENT_CODE ON)
semap_warnings(semap_semantic_map)

# semap_rdf: the RDF export (rules/rdf_export.h). serd writes the Turtle and
# N-Triples; it is linked PRIVATE, as no public header names it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SERD REQUIRED IMPORTED_TARGET serd-0)

add_library(semap_rdf STATIC rdf_export.cpp)
add_library(semap::rdf ALIAS semap_rdf)
target_include_directories(semap_rdf PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_rdf PUBLIC semap::incremental PRIVATE PkgConfig::SERD)
target_compile_features(semap_rdf PUBLIC cxx_std_20)
semap_warnings(semap_rdf)
