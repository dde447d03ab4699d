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
  PRIVATE nlohmann_json::nlohmann_json)
target_compile_features(semap_rules PUBLIC cxx_std_20)
semap_warnings(semap_rules)

# semap_semantic_map: the spatial engine and the rules maintained together
# (rules/semantic_map.h), for the programs and the daemon.
add_library(semap_semantic_map STATIC semantic_map.cpp)
add_library(semap::semantic_map ALIAS semap_semantic_map)
target_include_directories(semap_semantic_map PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_semantic_map PUBLIC semap_rules semap::incremental)
target_compile_features(semap_semantic_map PUBLIC cxx_std_20)
semap_warnings(semap_semantic_map)
