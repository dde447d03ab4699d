# SPDX-License-Identifier: Apache-2.0
# Google Benchmark programs, one per scenario of DESIGN §6. Each runs its
# baseline in the same binary and prints the ratio as a counter; each has a
# ctest smoke run with a tiny --benchmark_min_time (Debian's 1.7.1 takes a
# plain number of seconds and has no --benchmark_dry_run).
find_package(benchmark REQUIRED)

add_executable(semap_dynamic_bvh_bench dynamic_bvh_bench.cpp)
target_link_libraries(semap_dynamic_bvh_bench PRIVATE semap_incremental_bvh
  benchmark::benchmark fcl)
semap_warnings(semap_dynamic_bvh_bench)
if(BUILD_TESTING)
  add_test(NAME dynamic_bvh_bench_smoke
    COMMAND semap_dynamic_bvh_bench --benchmark_min_time=0.01
            --benchmark_filter=n:1000/)
endif()

# One-shot queries on the office scene (paper Tables 4 and 5, DESIGN §6),
# RunQuery beside GroundBruteForce. Needs only semap::core.
add_executable(semap_query_bench query_bench.cpp)
target_link_libraries(semap_query_bench PRIVATE semap::core
  benchmark::benchmark)
target_compile_definitions(semap_query_bench PRIVATE
  SEMAP_OFFICE_YAML="${PROJECT_SOURCE_DIR}/examples/office/office.yaml")
semap_warnings(semap_query_bench)
if(BUILD_TESTING)
  add_test(NAME query_bench_smoke
    COMMAND semap_query_bench --benchmark_min_time=0.01
            --benchmark_filter=room_aabb2d_all_aabb2d|all_aabb3d_all_aabb3d|chair_mug_dist_aabb3d|object_on_table|within_2m_of_robot_aabb3d)
endif()

# The office scene's geometry as SQL for PostGIS, with semap's answers, for
# bench/postgis/run.sh.
add_executable(semap_postgis_export postgis/postgis_export.cpp)
target_link_libraries(semap_postgis_export PRIVATE semap::core)
target_compile_definitions(semap_postgis_export PRIVATE
  SEMAP_OFFICE_YAML="${PROJECT_SOURCE_DIR}/examples/office/office.yaml")
semap_warnings(semap_postgis_export)
if(BUILD_TESTING)
  add_test(NAME postgis_export_smoke
    COMMAND semap_postgis_export --reps 1
            -o ${CMAKE_CURRENT_BINARY_DIR}/office_postgis_smoke.sql)
endif()

# The incremental engine (DESIGN §6: one object moves, insert and re-ground,
# full grounding and memory, 300 … 100 k objects; 1 M with SEMAP_BENCH_1M=1),
# Engine::Apply beside GroundBruteForce of every spec and a from-scratch
# Engine. Scenes beyond the office scene are written by semap-office-gen into
# this build directory on first use.
add_executable(semap_engine_bench engine_bench.cpp)
target_link_libraries(semap_engine_bench PRIVATE semap::incremental
  semap::core benchmark::benchmark)
add_dependencies(semap_engine_bench semap-office-gen)
target_compile_definitions(semap_engine_bench PRIVATE
  SEMAP_OFFICE_YAML="${PROJECT_SOURCE_DIR}/examples/office/office.yaml"
  SEMAP_OFFICE_GEN="$<TARGET_FILE:semap-office-gen>"
  SEMAP_BENCH_SCENE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
semap_warnings(semap_engine_bench)
if(BUILD_TESTING)
  add_test(NAME engine_bench_smoke
    COMMAND semap_engine_bench --benchmark_min_time=0.01
            --benchmark_filter=n:1000/)
endif()

# The rule evaluator (docs/rules.md): one base fact changes in an office-like
# fact set (batches with and without a derived change), Commit beside the
# same evaluator re-run from scratch; initial evaluation at 100 k objects.
add_executable(semap_rules_bench rules_bench.cpp)
target_link_libraries(semap_rules_bench PRIVATE semap::rules
  benchmark::benchmark)
semap_warnings(semap_rules_bench)
if(BUILD_TESTING)
  add_test(NAME rules_bench_smoke
    COMMAND semap_rules_bench --benchmark_min_time=0.01
            --benchmark_filter=n:1000$)
endif()

# What the rules add to a batch on the office scene: SemanticMap beside the
# bare Engine on the same moves, and the rules re-evaluated from scratch.
add_executable(semap_semantic_map_bench semantic_map_bench.cpp)
target_link_libraries(semap_semantic_map_bench PRIVATE semap::semantic_map
  benchmark::benchmark)
target_compile_definitions(semap_semantic_map_bench PRIVATE
  SEMAP_OFFICE_YAML="${PROJECT_SOURCE_DIR}/examples/office/office.yaml")
semap_warnings(semap_semantic_map_bench)
if(BUILD_TESTING)
  add_test(NAME semantic_map_bench_smoke
    COMMAND semap_semantic_map_bench --benchmark_filter=BM_MugNudged)
endif()

# Scene load (LoadScene + BuildWorld) of the office, and of the office with
# every instance its own mesh, beside the eager load that computes every
# geometry kind of every model.
add_executable(semap_load_bench load_bench.cpp)
target_link_libraries(semap_load_bench PRIVATE semap::core yaml-cpp
  benchmark::benchmark)
target_compile_definitions(semap_load_bench PRIVATE
  SEMAP_OFFICE_YAML="${PROJECT_SOURCE_DIR}/examples/office/office.yaml")
semap_warnings(semap_load_bench)
if(BUILD_TESTING)
  add_test(NAME load_bench_smoke
    COMMAND semap_load_bench --benchmark_min_time=0.01
            --benchmark_filter=BM_Load/)
endif()

# The batch path with the store (sync normal and full) against no store, and
# the reopen of a store beside replaying every batch.
add_executable(semap_store_bench store_bench.cpp)
target_link_libraries(semap_store_bench PRIVATE semap::store benchmark::benchmark)
target_compile_definitions(semap_store_bench PRIVATE
  SEMAP_OFFICE_YAML="${PROJECT_SOURCE_DIR}/examples/office/office.yaml")
semap_warnings(semap_store_bench)
if(BUILD_TESTING)
  add_test(NAME store_bench_smoke
    COMMAND semap_store_bench --benchmark_filter=BM_Batch/0)
endif()

# Navigation maps (docs/navmap.md): full rasterisation of the office and of
# a 100 k-object office; one object moving through the live map beside a
# full re-rasterisation (ratio).
add_executable(semap_navmap_bench navmap_bench.cpp)
target_include_directories(semap_navmap_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(semap_navmap_bench PRIVATE semap::maps semap::core
  benchmark::benchmark)
add_dependencies(semap_navmap_bench semap-office-gen)
target_compile_definitions(semap_navmap_bench PRIVATE
  SEMAP_OFFICE_YAML="${PROJECT_SOURCE_DIR}/examples/office/office.yaml"
  SEMAP_OFFICE_GEN="$<TARGET_FILE:semap-office-gen>"
  SEMAP_BENCH_SCENE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
semap_warnings(semap_navmap_bench)
if(BUILD_TESTING)
  add_test(NAME navmap_bench_smoke
    COMMAND semap_navmap_bench --benchmark_min_time=0.01
            --benchmark_filter=n:300$)
endif()

# What the office's furniture carries (paper 4.2): the frame-subtree
# inventory beside the spatial query it replaces, on office_bind.yaml.
add_executable(semap_inventory_bench inventory_bench.cpp)
target_link_libraries(semap_inventory_bench PRIVATE semap::semantic_map
  semap::core benchmark::benchmark)
target_compile_definitions(semap_inventory_bench PRIVATE
  SEMAP_OFFICE_BIND_YAML="${PROJECT_SOURCE_DIR}/examples/office/office_bind.yaml")
semap_warnings(semap_inventory_bench)
if(BUILD_TESTING)
  add_test(NAME inventory_bench_smoke
    COMMAND semap_inventory_bench --benchmark_min_time=0.01)
endif()

# The Python module's overhead over the C++ calls (bench/python_bench.py,
# run by bench/run_python_bench.sh); the smoke run checks that it runs.
if(BUILD_TESTING AND TARGET semap_python)
  add_test(NAME python_bench_smoke
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=$<TARGET_FILE_DIR:semap_python>
      ${SEMAP_PYTHON_TEST_ENV} ${SEMAP_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/python_bench.py
      ${PROJECT_SOURCE_DIR}/examples/office/office.yaml --quick)
  set_tests_properties(python_bench_smoke PROPERTIES LABELS python)
endif()
