#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs what is missing, builds, and runs every test (ctest). Tests that
# start DDS run inside a private network namespace (see scripts/netns.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build_dir="${SEMAP_BUILD_DIR:-build}"
ctest --test-dir "$build_dir" --output-on-failure -j "${SEMAP_JOBS:-$(nproc)}" "$@"
