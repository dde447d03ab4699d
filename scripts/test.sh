#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs what is missing, builds, and runs every test (ctest). Tests that
# start DDS run inside a private network namespace (see scripts/netns.sh).
#
#   scripts/test.sh [ctest args...]                  Release build in ./build
#   SEMAP_SANITIZE=1 scripts/test.sh [ctest args...] the same suite built with
#       clang, AddressSanitizer + UndefinedBehaviorSanitizer in ./build-asan
#       (scripts/sanitize-env.sh; several times the build and run time; CI
#       runs both, see .ci/run)
#
# Environment: SEMAP_BUILD_DIR, SEMAP_JOBS (default: the number of cores),
# SEMAP_CMAKE_ARGS (extra cmake arguments).
set -euo pipefail
cd "$(dirname "$0")/.."
setup_args=()
if [[ "${SEMAP_SANITIZE:-0}" == 1 ]]; then
  source scripts/sanitize-env.sh
  export SEMAP_BUILD_DIR="$sanitize_build_dir"
  export SEMAP_PACKAGES="${sanitize_packages[*]}"
  setup_args=("${sanitize_cmake_args[@]}")
fi
scripts/setup.sh "${setup_args[@]}"
build_dir="${SEMAP_BUILD_DIR:-build}"
ctest --test-dir "$build_dir" --output-on-failure -j "${SEMAP_JOBS:-$(nproc)}" "$@"
