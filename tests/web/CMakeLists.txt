# SPDX-License-Identifier: Apache-2.0
# The pictures of the map (label `web`): the SVG floor plan read by an
# independent parser, the web view's formats and HTTP endpoints in process,
# and the live page in a real browser on semapd.
find_package(Python3 COMPONENTS Interpreter)
math(EXPR web_timeout "120 * ${SEMAP_TIMEOUT_FACTOR}")

if(TARGET semap AND Python3_Interpreter_FOUND)
  add_test(NAME web_plan_svg
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/plan_svg_test.py
      $<TARGET_FILE:semap> ${CMAKE_CURRENT_BINARY_DIR}/plan_svg_out)
  set_tests_properties(web_plan_svg PROPERTIES LABELS "web;cli"
    TIMEOUT ${web_timeout})
endif()

# Formats, the feed and the HTTP endpoints in process (127.0.0.1, an
# ephemeral port).
add_executable(semap_web_tests web_test.cpp)
target_include_directories(semap_web_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(semap_web_tests PRIVATE semap_web semap_test_common
  PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main
  GTest::gmock)
semap_warnings(semap_web_tests)
gtest_discover_tests(semap_web_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS web)

# The page in headless Chromium on semapd with the office example, inside
# a private network namespace (scripts/netns.sh); skipped (77) only when
# chromium is missing and CI is unset.
if(TARGET semapd AND TARGET semap-dds-pub AND Python3_Interpreter_FOUND)
  add_test(NAME web_browser
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns.sh ${Python3_EXECUTABLE}
      ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py ${PROJECT_BINARY_DIR}
      ${PROJECT_SOURCE_DIR})
  set_tests_properties(web_browser PROPERTIES LABELS "web;dds"
    SKIP_RETURN_CODE 77 TIMEOUT ${web_timeout}
    ENVIRONMENT SEMAP_TIMEOUT_FACTOR=${SEMAP_TIMEOUT_FACTOR})
endif()
