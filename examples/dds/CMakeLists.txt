# SPDX-License-Identifier: Apache-2.0
# DDS examples: semap-dds-pub (replays an update stream or runs the office
# story) and semap-dds-sub (prints the change stream / the fact set).
foreach(prog publisher subscriber)
  if(prog STREQUAL publisher)
    set(exe semap-dds-pub)
  else()
    set(exe semap-dds-sub)
  endif()
  add_executable(${exe} ${prog}.cpp)
  target_include_directories(${exe} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_features(${exe} PRIVATE cxx_std_20)
  target_link_libraries(${exe} PRIVATE semap::dds CLI11::CLI11)
  semap_warnings(${exe})
endforeach()

# semap-dds-query: one-shot queries to semapd (QueryRequest / QueryReply).
add_executable(semap-dds-query query.cpp)
target_include_directories(semap-dds-query PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_features(semap-dds-query PRIVATE cxx_std_20)
target_link_libraries(semap-dds-query PRIVATE semap::dds CLI11::CLI11)
semap_warnings(semap-dds-query)
