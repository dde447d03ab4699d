#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs what is missing, builds, and runs every test (ctest). Tests that
# start DDS run inside a private network namespace (see scripts/netns.sh).
#
#   scripts/test.sh [ctest args...]                  Release build in ./build
#   SEMAP_SANITIZE=1 scripts/test.sh [ctest args...] the same suite built with
#       AddressSanitizer + UndefinedBehaviorSanitizer in ./build-asan (several
#       times the build and run time; CI runs both, see .ci/run)
#
# Environment: SEMAP_BUILD_DIR, SEMAP_JOBS (default: the number of cores),
# SEMAP_CMAKE_ARGS (extra cmake arguments).
set -euo pipefail
cd "$(dirname "$0")/.."
if [[ "${SEMAP_SANITIZE:-0}" == 1 ]]; then
  export SEMAP_BUILD_DIR="${SEMAP_BUILD_DIR:-build-asan}"
  # -O1 with line tables (build type None adds nothing): readable reports
  # at a moderate compile cost; NDEBUG as in Release. CMake reads CFLAGS and
  # CXXFLAGS when it first configures the build dir.
  export CFLAGS="${CFLAGS:--O1 -g1 -DNDEBUG}" CXXFLAGS="${CXXFLAGS:--O1 -g1 -DNDEBUG}"
  export SEMAP_CMAKE_ARGS="-DSEMAP_SANITIZE=ON -DCMAKE_BUILD_TYPE=None ${SEMAP_CMAKE_ARGS:-}"
  # Every report fails its test; third-party leaks and vptr reports are
  # listed, with the reason, in .ci/lsan.supp and .ci/ubsan.supp.
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:suppressions=$(pwd)/.ci/ubsan.supp}"
  export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$(pwd)/.ci/lsan.supp:print_suppressions=0}"
fi
scripts/setup.sh
build_dir="${SEMAP_BUILD_DIR:-build}"
ctest --test-dir "$build_dir" --output-on-failure -j "${SEMAP_JOBS:-$(nproc)}" "$@"
