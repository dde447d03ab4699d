# SPDX-License-Identifier: Apache-2.0
# semap_web: pictures of the map. The SVG floor plan (floor_plan.h, used by
# `semap render`), and the live web view of semapd (web_server.h) over
# cpp-httplib (Debian libcpp-httplib-dev, found through pkg-config as
# cpp-httplib; linked PRIVATE, no public header names it). The page
# (page.html) is embedded in the library at build time.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(page_cpp ${CMAKE_CURRENT_BINARY_DIR}/page_html.cpp)
add_custom_command(OUTPUT ${page_cpp}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/page.html
          -DOUT=${page_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_page.cmake
  DEPENDS page.html embed_page.cmake
  COMMENT "Embedding web/page.html")

add_library(semap_web STATIC
  floor_plan.cpp
  map_feed.cpp
  sse.cpp
  web_server.cpp
  ${page_cpp})
add_library(semap::web ALIAS semap_web)
target_include_directories(semap_web PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_web
  PUBLIC semap::incremental semap::core
  PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
target_compile_features(semap_web PUBLIC cxx_std_20)
semap_warnings(semap_web)
