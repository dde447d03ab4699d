# SPDX-License-Identifier: Apache-2.0
# A project outside semap's tree that uses an installed semap through
# find_package(semap): the test of the installed CMake package
# (tests/install/install_test.sh configures it against a private prefix).
cmake_minimum_required(VERSION 3.25)
project(semap_consumer LANGUAGES CXX)

find_package(semap 0.1 REQUIRED)

add_executable(semap_consumer consumer.cpp)
target_link_libraries(semap_consumer PRIVATE semap::semantic_map semap::rules
  semap::incremental semap::core)
if(TARGET semap::dds)
  target_link_libraries(semap_consumer PRIVATE semap::dds)
  target_compile_definitions(semap_consumer PRIVATE SEMAP_CONSUMER_DDS=1)
endif()
