# SPDX-License-Identifier: Apache-2.0
# semap_rdf: the RDF export of rules/ (rules/rdf_export.h). serd writes the
# Turtle and N-Triples; it is linked PRIVATE, as no public header names it.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SERD REQUIRED IMPORTED_TARGET serd-0)

add_library(semap_rdf STATIC ${PROJECT_SOURCE_DIR}/rules/rdf_export.cpp)
add_library(semap::rdf ALIAS semap_rdf)
target_include_directories(semap_rdf PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_rdf PUBLIC semap::incremental PRIVATE PkgConfig::SERD)
target_compile_features(semap_rdf PUBLIC cxx_std_20)
semap_warnings(semap_rdf)
