#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The main job on the office example: installs what is missing, builds,
# validates the scene, prints the first facts of its maintained relations
# (seq 0), then replays a person carrying a mug off the desk and back (plus a
# mug added, a chair pushed, the mug removed) and prints the relation changes
# batch by batch.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
build_dir="${SEMAP_BUILD_DIR:-build}"
semap="$build_dir/apps/semap"
scene=examples/office/office.yaml
updates=examples/office/carry_mug.jsonl

echo "== semap check $scene"
"$semap" check "$scene"
echo
facts=$(mktemp)
trap 'rm -f "$facts"' EXIT
"$semap" ground "$scene" >"$facts"
echo "== semap ground $scene (first 10 of $(wc -l <"$facts") facts)"
head -n 10 "$facts"
echo
echo "== semap replay $scene $updates (the changes after seq 0)"
"$semap" replay "$scene" "$updates" | grep -v '^{"seq":0,'
