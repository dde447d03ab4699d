# SPDX-License-Identifier: Apache-2.0
# The one sanitizer build of semap, sourced by scripts/test.sh
# (SEMAP_SANITIZE=1) and scripts/fuzz.sh: clang-14 with AddressSanitizer +
# UndefinedBehaviorSanitizer and libFuzzer's coverage on every library, so
# the same ./build-asan holds the whole test suite and the fuzz harnesses.
# -O1 with line tables keeps reports readable; NDEBUG is left undefined so
# that SEMAP_ASSERT and Eigen's and the standard library's assertions check
# too. CGAL's own checks are off (CGAL_NDEBUG): they re-verify CGAL's hulls
# and searches, and guard CGAL's code, not ours. Every report
# fails its test or harness; third-party leaks and vptr reports are listed,
# with the reason, in .ci/lsan.supp and .ci/ubsan.supp.
sanitize_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sanitize_packages=(clang-14 libclang-rt-14-dev)
sanitize_build_dir="${SEMAP_SANITIZE_BUILD_DIR:-build-asan}"
sanitize_cmake_args=(
  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14
  -DSEMAP_BUILD_FUZZ=ON -DSEMAP_BUILD_BENCH=OFF -DCMAKE_BUILD_TYPE=None
  "-DCMAKE_C_FLAGS=-O1 -gline-tables-only"
  "-DCMAKE_CXX_FLAGS=-O1 -gline-tables-only -DCGAL_NDEBUG"
)
# The heaviest randomized tests run fewer seeds and batches here (their
# brute-force references are ten times slower under the sanitizers; the
# Release stage runs them in full): one seed of the query tests, 25 batches
# per seed of the engine differential.
export SEMAP_QUERY_SEEDS="${SEMAP_QUERY_SEEDS:-1}"
export SEMAP_DIFF_BATCHES="${SEMAP_DIFF_BATCHES:-25}"
# Ten SIGKILLs of the store's crash tests instead of fifty; ten geometry
# seeds instead of sixty; a tenth of the iterations of the randomized solid
# tests and every 11th (or so) configuration of the exhaustive box-oracle
# grids (tests/common/test_scale.h).
export SEMAP_CRASH_KILLS="${SEMAP_CRASH_KILLS:-10}"
export SEMAP_GEOMETRY_SEEDS="${SEMAP_GEOMETRY_SEEDS:-10}"
export SEMAP_TEST_SCALE="${SEMAP_TEST_SCALE:-0.1}"
# The rt/tf flood at a quarter of the Release rate (semapd's DDS receive
# thread is slower here too).
export SEMAP_FLOOD_RATE="${SEMAP_FLOOD_RATE:-5000}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:check_initialization_order=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$sanitize_root/.ci/ubsan.supp}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$sanitize_root/.ci/lsan.supp:print_suppressions=0}"
