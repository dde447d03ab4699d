# SPDX-License-Identifier: Apache-2.0
# semap: qualitative spatial relations of a semantic map, kept true while the
# world moves.
cmake_minimum_required(VERSION 3.25)
project(semap VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SEMAP_WERROR "Treat warnings as errors" OFF)
option(SEMAP_BUILD_BENCH "Build the benchmarks" ON)
option(SEMAP_BUILD_DDS "Build the DDS module and semapd" ON)
option(SEMAP_BUILD_PYTHON "Build the Python module (python/)" ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
option(SEMAP_SANITIZE
  "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEMAP_BUILD_FUZZ "Build the libFuzzer harnesses in fuzz/ (clang)" OFF)

# Sanitizers go on every target, third-party generated code (idlc) included,
# so that instrumented and plain code never mix in one binary. A sanitizer
# report ends the process (-fno-sanitize-recover), so ctest sees it fail.
# The vptr check alone stays recoverable so that .ci/ubsan.supp can name a
# third-party header; UBSAN_OPTIONS=halt_on_error=1 still ends the process
# on every other vptr report.
if(SEMAP_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEMAP_BUILD_FUZZ needs clang (libFuzzer), e.g. "
      "-DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(SEMAP_SANITIZE ON CACHE BOOL "" FORCE)
  # Coverage for libFuzzer everywhere; -fsanitize=fuzzer (libFuzzer's main)
  # only on the harnesses.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(SEMAP_SANITIZE)
  add_compile_options(-fsanitize=address,undefined
    -fno-sanitize-recover=undefined -fsanitize-recover=vptr
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(CTest)
# Test timeouts are set for the Release build; the sanitizer build runs
# several times slower.
set(SEMAP_TIMEOUT_FACTOR 1)
if(SEMAP_SANITIZE)
  set(SEMAP_TIMEOUT_FACTOR 5)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Boost REQUIRED)
find_package(fcl REQUIRED)
find_package(assimp REQUIRED)
# Debian installs FindGeographicLib.cmake under /usr/share/cmake/geographiclib.
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)

# Warnings for our own targets only.
function(semap_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
    -Wnon-virtual-dtor -Woverloaded-virtual)
  # GCC 12 reports -Wrestrict inside libstdc++ for plain std::string
  # concatenation at -O3 (GCC bug 105329), a false positive.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND
     CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(SEMAP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

add_subdirectory(core)
add_subdirectory(incremental)
add_subdirectory(rules)
add_subdirectory(store)
add_subdirectory(maps)
add_subdirectory(web)
if(SEMAP_BUILD_DDS)
  add_subdirectory(dds)
endif()
add_subdirectory(apps)
if(SEMAP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(examples)
if(SEMAP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Install rules, semapConfig.cmake and the Debian packages (CPack).
add_subdirectory(packaging)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(SEMAP_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
