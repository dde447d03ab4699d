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
