# SPDX-License-Identifier: Apache-2.0
# DDS tests with real processes (label `dds`), each run in a private network
# namespace through scripts/netns.sh (needs root for unshare -n).
add_executable(semap-dds-reference reference_replay.cpp)
target_include_directories(semap-dds-reference PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(semap-dds-reference PRIVATE semap_incremental semap_core)
semap_warnings(semap-dds-reference)

foreach(mode stream late_facts bad_sample coalesce ros)
  add_test(NAME dds_${mode}
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/dds_test.sh ${mode}
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(dds_${mode} PROPERTIES LABELS dds TIMEOUT 120)
endforeach()

# One-shot queries over DDS, a publisher killed mid-stream, two publishers.
foreach(mode query kill_pub two_pubs)
  add_test(NAME dds_${mode}
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/dds_test.sh ${mode}
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(dds_${mode} PROPERTIES LABELS dds TIMEOUT 120)
endforeach()
