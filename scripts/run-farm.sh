#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The harvest over DDS (examples/agriculture): installs what is missing and
# builds, then in one private network namespace (scripts/netns.sh) starts
# semapd on examples/agriculture/farm.yaml and a subscriber printing the
# relation changes as JSON lines, and publishes the recorded campaign
# (examples/agriculture/campaign.jsonl) as semap GnssFix samples (the
# harvester's and the tractor's fixes, turned into map poses by semapd
# through the farm's geodetic origin) and JointUpdate samples (the auger,
# the hitch), each step of the campaign (its `commit` group) as one Batch
# sample that semapd applies as one batch, as `semap replay` does, RATE
# steps a second (default 10: ten times the campaign's pace of one step a
# second). Stops everything cleanly when the campaign is done.
# Among the changes: positionedForOverloading(trailer, harvester) while the
# trailer runs beside the harvester, atSilo when it unloads.
# Environment: SEMAP_BUILD_DIR (default build), RATE, SHOW_INITIAL=1 to also
# print the initial grounding (seq 0).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/dds_demo.sh
demo_enter "$0" "$@"

prefix="semap_farm_$$/"
demo_start examples/agriculture/farm.yaml "$prefix"
"$bin/examples/dds/semap-dds-pub" --topic-prefix "$prefix" --rate "${RATE:-10}" \
  replay examples/agriculture/campaign.jsonl
demo_stop
