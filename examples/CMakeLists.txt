# SPDX-License-Identifier: Apache-2.0
# Example scenes and the programs that generate them. semap-office-gen writes
# the office data set of the paper (18 rooms, 35 object models, 300 instances)
# and scales it up to a million instances; it uses only CLI11 and the standard
# library, so it builds without semap's own libraries.

add_executable(semap-office-gen office/generate_office.cpp)
target_compile_features(semap-office-gen PRIVATE cxx_std_20)
target_link_libraries(semap-office-gen PRIVATE CLI11::CLI11)
semap_warnings(semap-office-gen)

if(BUILD_TESTING)
  set(office_args -DGEN=$<TARGET_FILE:semap-office-gen>
      -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/office -DOUT=${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME office_scene_matches_generator
           COMMAND ${CMAKE_COMMAND} ${office_args} -DMODE=reproduce
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/office/run_checks.cmake)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_Interpreter_FOUND)
    add_test(NAME office_scene_check
             COMMAND ${CMAKE_COMMAND} ${office_args} -DMODE=check
                     -DPYTHON=${Python3_EXECUTABLE}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/office/run_checks.cmake)
  endif()
endif()

# semap-farm-gen writes examples/agriculture/campaign.jsonl (GNSS fixes
# through core/common/geodetic.h, so it links semap's core).
add_executable(semap-farm-gen agriculture/generate_campaign.cpp)
target_include_directories(semap-farm-gen PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_features(semap-farm-gen PRIVATE cxx_std_20)
target_link_libraries(semap-farm-gen PRIVATE semap::core CLI11::CLI11)
semap_warnings(semap-farm-gen)
