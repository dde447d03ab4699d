#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job on the office example: installs what is missing, builds, then
# validates the scene and prints the facts of its maintained relations in the
# change-stream format (seq 0, all "+").
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build_dir="${SEMAP_BUILD_DIR:-build}"
scene=examples/office/office.yaml
"$build_dir/apps/semap" check "$scene"
"$build_dir/apps/semap" ground "$scene"
