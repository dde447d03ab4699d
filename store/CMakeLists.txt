# SPDX-License-Identifier: Apache-2.0
# semap_store: the embedded store (SQLite, WAL) of store/store.h. SQLite
# stays private: the public header names none of it.
add_library(semap_store STATIC store.cpp)
add_library(semap::store ALIAS semap_store)
target_include_directories(semap_store PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(semap_store
  PUBLIC semap_semantic_map semap::incremental
  PRIVATE SQLite::SQLite3 Threads::Threads nlohmann_json::nlohmann_json)
target_compile_features(semap_store PUBLIC cxx_std_20)
semap_warnings(semap_store)
