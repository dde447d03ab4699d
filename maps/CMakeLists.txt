# SPDX-License-Identifier: Apache-2.0
# semap_maps: navigation maps of the semantic map (docs/navmap.md): the
# height-band rasterisation, per-class padding, walls and doors, levels, the
# live re-rasterisation and nav2 map_server files.
add_library(semap_maps STATIC
  nav_map_options.cpp
  footprint.cpp
  live_nav_map.cpp
  map_files.cpp)
add_library(semap::maps ALIAS semap_maps)
target_include_directories(semap_maps PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_maps PUBLIC semap::incremental semap::core)
target_compile_features(semap_maps PUBLIC cxx_std_20)
semap_warnings(semap_maps)
