#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Panda over a desk over DDS (examples/arm): installs what is missing
# and builds, then in one private network namespace (scripts/netns.sh)
# starts semapd on examples/arm/arm.yaml and a subscriber printing the
# relation changes as JSON lines, and publishes the recorded reach
# (examples/arm/reach.jsonl) as ROS 2 sensor_msgs/JointState samples on
# rt/joint_states, names `panda/panda_jointN`, RATE a second (default 20,
# the recording's rate); stops everything cleanly when the reach is done.
# Environment: SEMAP_BUILD_DIR (default build), RATE, SHOW_INITIAL=1 to also
# print the initial grounding (seq 0).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/dds_demo.sh
demo_enter "$0" "$@"

prefix="semap_arm_$$/"
demo_start examples/arm/arm.yaml "$prefix"
"$bin/examples/dds/semap-dds-pub" --topic-prefix "$prefix" --rate "${RATE:-20}" \
  joint-states examples/arm/reach.jsonl
demo_stop
