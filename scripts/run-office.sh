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
source scripts/dds_demo.sh
demo_enter "$0" "$@"

prefix="semap_office_$$/"
demo_start examples/office/office.yaml "$prefix"
"$bin/examples/dds/semap-dds-pub" --topic-prefix "$prefix" --rate "${RATE:-10}" office
demo_stop
