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
