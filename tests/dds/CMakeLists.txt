# SPDX-License-Identifier: Apache-2.0
# DDS tests with real processes (label `dds`), each run in a private network
# namespace through scripts/netns.sh (needs root for unshare -n).
math(EXPR dds_timeout "120 * ${SEMAP_TIMEOUT_FACTOR}")
add_executable(semap-dds-reference reference_replay.cpp)
target_include_directories(semap-dds-reference PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(semap-dds-reference PRIVATE semap_semantic_map semap_incremental semap_core)
semap_warnings(semap-dds-reference)

# A long query while poses keep coming (dds_test.sh query_concurrent).
add_executable(semap-dds-query-while-updating query_while_updating.cpp)
target_include_directories(semap-dds-query-while-updating PRIVATE
  ${PROJECT_SOURCE_DIR})
target_link_libraries(semap-dds-query-while-updating PRIVATE semap_dds
  semap_incremental semap_core)
semap_warnings(semap-dds-query-while-updating)

# Raw samples of the ROS 2 topics semapd publishes for rviz2 and nav2, for
# the decoder ros_cdr.py (dds_test.sh rviz).
add_executable(semap-dds-ros-probe ros_probe.cpp)
target_link_libraries(semap-dds-ros-probe PRIVATE semap_dds_types CLI11::CLI11)

# dds/convert.cpp in process: samples built as structs, no participant and
# no traffic, so it needs neither root nor a network namespace.
add_executable(semap_dds_convert_tests convert_test.cpp)
target_include_directories(semap_dds_convert_tests PRIVATE
  ${PROJECT_SOURCE_DIR})
target_link_libraries(semap_dds_convert_tests PRIVATE semap_dds semap_dds_types
  semap_test_common GTest::gtest_main GTest::gmock)
semap_warnings(semap_dds_convert_tests)
gtest_discover_tests(semap_dds_convert_tests DISCOVERY_TIMEOUT 60)

# dds/markers.cpp: the markers rviz2 is sent, in process.
add_executable(semap_dds_markers_tests markers_test.cpp)
target_include_directories(semap_dds_markers_tests PRIVATE
  ${PROJECT_SOURCE_DIR})
target_link_libraries(semap_dds_markers_tests PRIVATE semap_dds
  semap_test_common GTest::gtest_main)
semap_warnings(semap_dds_markers_tests)
gtest_discover_tests(semap_dds_markers_tests DISCOVERY_TIMEOUT 60)

# dds/security.cpp in process: the files of an identity and the participant
# QoS properties, with no participant either.
add_executable(semap_dds_security_tests security_test.cpp)
target_include_directories(semap_dds_security_tests PRIVATE
  ${PROJECT_SOURCE_DIR})
target_link_libraries(semap_dds_security_tests PRIVATE semap_dds
  semap_dds_types semap_test_common GTest::gtest_main)
semap_warnings(semap_dds_security_tests)
gtest_discover_tests(semap_dds_security_tests DISCOVERY_TIMEOUT 60)

# The change stream, late joiners, bad samples, coalescing and the ROS 2
# topics; one-shot queries over DDS, a publisher killed mid-stream, two
# publishers; a long query while updates flow, and the query work limit;
# semapd with DDS Security: who may move the world.
foreach(mode stream late_facts bad_sample coalesce ros query kill_pub two_pubs
        query_concurrent query_limit kernel_failure store_crash flood history
        disk_full
        security rviz navmap farm navsat)
  add_test(NAME dds_${mode}
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/dds_test.sh ${mode}
            ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(dds_${mode} PROPERTIES LABELS dds TIMEOUT ${dds_timeout}
    ENVIRONMENT SEMAP_TIMEOUT_FACTOR=${SEMAP_TIMEOUT_FACTOR})
endforeach()

# A ROS 2-style rt/tf publisher writing as fast as it can
# (dds_test.sh flood).
add_executable(semap-dds-tf-flood tf_flood.cpp)
target_include_directories(semap-dds-tf-flood PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(semap-dds-tf-flood PRIVATE semap_dds)
semap_warnings(semap-dds-tf-flood)
# Fifty SIGKILLs of semapd, each with a restart and a reference replay.
math(EXPR dds_long_timeout "600 * ${SEMAP_TIMEOUT_FACTOR}")
set_tests_properties(dds_store_crash PROPERTIES TIMEOUT ${dds_long_timeout})
