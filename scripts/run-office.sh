#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The office over DDS: installs what is missing and builds, then in
# one private network namespace (scripts/netns.sh) starts semapd on
# examples/office/office.yaml, a subscriber printing the relation changes as
# JSON lines as they happen, and a publisher that moves objects (a person
# carries mug_fig11 from desk_fig11 to a shelf board, a robot box drives
# along the corridor); stops everything cleanly when the publisher is done.
# Environment: SEMAP_BUILD_DIR (default build), RATE (steps/s, default
# 10), SHOW_INITIAL=1 to also print the initial grounding (seq 0).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${SEMAP_BUILD_DIR:-build}"
if [[ "${1:-}" != "--inside" ]]; then
  # Installs missing Debian packages and builds everything (DDS included).
  scripts/setup.sh
  exec scripts/netns.sh "$0" --inside
fi

# Inside the namespace.
scene=examples/office/office.yaml
prefix="semap_office_$$/"
bin="$build_dir"
filter=(grep -v '"seq":0,')
[[ -n "${SHOW_INITIAL:-}" ]] && filter=(cat)
"$bin/examples/dds/semap-dds-sub" --topic-prefix "$prefix" --idle-ms 600000 \
  > >("${filter[@]}") &
sub=$!
"$bin/apps/semapd" "$scene" --topic-prefix "$prefix" --wait-subscribers 1 &
daemon=$!
trap 'kill -TERM $sub $daemon 2>/dev/null || true' EXIT
"$bin/examples/dds/semap-dds-pub" --topic-prefix "$prefix" --rate "${RATE:-10}" office
sleep 0.5   # let the last changes arrive
kill -TERM "$sub"; wait "$sub" || true
kill -TERM "$daemon"; wait "$daemon" || true
trap - EXIT
