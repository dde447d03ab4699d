# SPDX-License-Identifier: Apache-2.0
# Behaviour tests of the `semap` program (label `cli`): each ctest runs
# cli_test.sh with one case, the program, the test data and a scratch
# directory of its own (emptied by the script).
find_package(Python3 COMPONENTS Interpreter)
math(EXPR cli_timeout "120 * ${SEMAP_TIMEOUT_FACTOR}")
math(EXPR long_timeout "600 * ${SEMAP_TIMEOUT_FACTOR}")

set(cli_script ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh)
set(cli_work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(urdf_dir ${SEMAP_TEST_DATA_DIR}/urdf)

# cli_test(NAME <test> CASE <case> [ARGS ...] [LABELS ...])
function(cli_test)
  cmake_parse_arguments(T "" "NAME;CASE" "ARGS;LABELS" ${ARGN})
  set(work ${cli_work}/${T_NAME})
  add_test(NAME ${T_NAME}
    COMMAND ${CMAKE_COMMAND} -E env
      SEMAP=$<TARGET_FILE:semap> DATA=${SEMAP_TEST_DATA_DIR}
      SRC=${PROJECT_SOURCE_DIR} WORK=${work} PYTHON=${Python3_EXECUTABLE}
      bash ${cli_script} ${T_CASE} ${T_ARGS})
  set_tests_properties(${T_NAME} PROPERTIES LABELS "cli;${T_LABELS}"
    TIMEOUT ${cli_timeout})
endfunction()

# Valid URDFs outside invalid/ with their true link counts (SOURCES.md).
set(urdf_links
  bullet3/TwoJointRobot_w_fixedJoints.urdf=7
  bullet3/cartpole.urdf=3
  bullet3/cube.urdf=1
  bullet3/door.urdf=3
  bullet3/franka_panda/panda.urdf=13
  bullet3/humanoid.urdf=34
  bullet3/kuka_iiwa/model.urdf=8
  bullet3/pantilt.urdf=3
  bullet3/plane.urdf=1
  bullet3/pole.urdf=5
  bullet3/pr2_gripper.urdf=5
  bullet3/r2d2.urdf=16
  bullet3/racecar/racecar.urdf=13
  bullet3/table/table.urdf=1
  bullet3/tray/tray.urdf=1
  bullet3/wheel.urdf=2
  bullet3/widowx/widowx.urdf=10
  urdf_tutorial/urdf/01-myfirst.urdf=1
  urdf_tutorial/urdf/02-multipleshapes.urdf=2
  urdf_tutorial/urdf/03-origins.urdf=2
  urdf_tutorial/urdf/04-materials.urdf=3)
# COLLADA meshes: read (through assimp), with or without
# --skip-unsupported-meshes.
set(urdf_dae
  urdf_tutorial/urdf/05-visual.urdf=16
  urdf_tutorial/urdf/06-flexible.urdf=16
  urdf_tutorial/urdf/07-physics.urdf=16)
# Real-world files that must fail (unexpanded xacro).
set(urdf_bad bullet3/husky/husky.urdf)

set(listed)
foreach(entry IN LISTS urdf_links urdf_dae)
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 rel)
  list(GET parts 1 links)
  list(APPEND listed ${rel})
  get_filename_component(stem ${rel} NAME_WE)
  string(MAKE_C_IDENTIFIER ${stem} id)
  cli_test(NAME cli_urdf_${id}_links CASE urdf_links
    ARGS ${urdf_dir}/${rel} ${links} LABELS urdf)
  if(entry IN_LIST urdf_dae)
    cli_test(NAME cli_urdf_${id}_links_skip_flag CASE urdf_links
      ARGS ${urdf_dir}/${rel} ${links} --skip-unsupported-meshes LABELS urdf)
  endif()
endforeach()
foreach(rel IN LISTS urdf_bad)
  list(APPEND listed ${rel})
  get_filename_component(stem ${rel} NAME_WE)
  string(MAKE_C_IDENTIFIER ${stem} id)
  cli_test(NAME cli_urdf_${id}_refused CASE urdf_bad ARGS ${urdf_dir}/${rel}
    LABELS urdf)
endforeach()
cli_test(NAME cli_urdf_all_listed CASE urdf_all_listed ARGS ${listed}
  LABELS urdf)
cli_test(NAME cli_urdf_json CASE urdf_json
  ARGS ${urdf_dir}/bullet3/kuka_iiwa/model.urdf 8 LABELS urdf)
cli_test(NAME cli_urdf_joint_types CASE urdf_joint_types LABELS urdf)
cli_test(NAME cli_urdf_no_geometry CASE urdf_no_geometry LABELS urdf)
cli_test(NAME cli_urdf_by_content CASE urdf_by_content LABELS urdf)
cli_test(NAME cli_urdf_package_option CASE urdf_package_option LABELS urdf)
cli_test(NAME cli_urdf_huge CASE urdf_huge LABELS urdf)

# Every file in invalid/ is refused with one line naming it.
file(GLOB_RECURSE invalid_urdfs ${urdf_dir}/invalid/*.urdf)
list(SORT invalid_urdfs)
foreach(file IN LISTS invalid_urdfs)
  get_filename_component(stem ${file} NAME_WE)
  string(MAKE_C_IDENTIFIER ${stem} id)
  cli_test(NAME cli_invalid_${id} CASE urdf_bad ARGS ${file}
    LABELS "urdf;invalid")
endforeach()

foreach(case scene_nan_pose scene_bad_quaternion scene_missing_mesh
             scene_empty_mesh_file scene_empty_inline_mesh
             scene_joint_missing_link scene_json_syntax scene_missing_file
             scene_huge scene_deep_nesting scene_huge_coordinates usage
             query_bad_input query_bad_option_one_line)
  cli_test(NAME cli_${case} CASE ${case} LABELS scene)
endforeach()

if(Python3_Interpreter_FOUND)
  foreach(case office_text office_json office_bounds_match_world_geometry
               office_ground office_ground_spec office_replay
               replay_bad_batch office_rules office_derived_classes
               office_bind_move_table
               query_readme_tour)
    cli_test(NAME cli_${case} CASE ${case} LABELS office)
  endforeach()
  # About 20 loads of the office scene (1.5 to 2 s of CPU each).
  set_tests_properties(cli_query_readme_tour PROPERTIES TIMEOUT ${long_timeout})
endif()

# `semap export` against rdflib (an independent RDF parser) and `semap query`
# on the office scene. Debian's python3-rdflib is installed for the system
# interpreter (scripts/setup.sh), so this test calls that one; it is skipped
# (exit 77) only when that interpreter cannot import rdflib.
set(SEMAP_RDF_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python interpreter with rdflib for the RDF export test")
set(rdf_work ${cli_work}/cli_rdf_export)
file(MAKE_DIRECTORY ${rdf_work})
if(EXISTS ${SEMAP_RDF_PYTHON})
  add_test(NAME cli_rdf_export
    COMMAND ${SEMAP_RDF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/rdf_export_test.py
      $<TARGET_FILE:semap> ${PROJECT_SOURCE_DIR} ${rdf_work})
else()
  add_test(NAME cli_rdf_export
    COMMAND sh -c "echo 'cli_rdf_export: SKIPPED: ${SEMAP_RDF_PYTHON} not found; scripts/setup.sh installs python3-rdflib'; exit 77")
endif()
set_tests_properties(cli_rdf_export PROPERTIES LABELS "cli;office;rdf"
  SKIP_RETURN_CODE 77 TIMEOUT ${long_timeout})

# The store through the program, with real processes (store_test.sh): replay
# --store, `semap history` and `semap facts`, refused files, SIGKILLs along
# the batch path, a full disk.
foreach(store_case replay history refused crash disk_full)
  set(work ${cli_work}/store_${store_case})
  add_test(NAME store.${store_case}
    COMMAND ${CMAKE_COMMAND} -E env
      SEMAP=$<TARGET_FILE:semap> SRC=${PROJECT_SOURCE_DIR} WORK=${work}
      PYTHON=${Python3_EXECUTABLE}
      bash ${CMAKE_CURRENT_SOURCE_DIR}/store_test.sh ${store_case})
  set_tests_properties(store.${store_case} PROPERTIES LABELS "cli;store"
    TIMEOUT ${long_timeout})
endforeach()

# semap navmap (docs/navmap.md): the map_server files read back by an
# independent reader, and bad input.
cli_test(NAME cli_navmap_files CASE navmap_files)
cli_test(NAME cli_navmap_bad_input CASE navmap_bad_input)

# `semap query --with-pose/--with-geometry` and `semap export --format
# geojson` against independent readers (json plus an RFC 7946 shape check,
# shapely for WKT); skipped (77) when the system interpreter has no shapely.
set(footprint_work ${cli_work}/cli_footprint_export)
add_test(NAME cli_footprint_export
  COMMAND ${SEMAP_RDF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/footprint_export_test.py
    $<TARGET_FILE:semap> ${PROJECT_SOURCE_DIR} ${footprint_work})
set_tests_properties(cli_footprint_export PROPERTIES LABELS "cli;office"
  SKIP_RETURN_CODE 77 TIMEOUT ${long_timeout})

# The harvest campaign of examples/agriculture (GNSS stream, the overloading
# rule, the silo) and bad GNSS lines, through the program.
set(farm_work ${cli_work}/cli_farm_campaign)
add_test(NAME cli_farm_campaign
  COMMAND ${SEMAP_RDF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/farm_campaign_test.py
    $<TARGET_FILE:semap> $<TARGET_FILE:semap-farm-gen> ${PROJECT_SOURCE_DIR}
    ${farm_work})
set_tests_properties(cli_farm_campaign PROPERTIES LABELS "cli;agriculture"
  TIMEOUT ${long_timeout})
