#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Panda over a desk over DDS (examples/arm): installs what is missing
# and builds, then in one private network namespace (scripts/netns.sh)
# starts semapd on examples/arm/arm.yaml and a subscriber printing the
# relation changes as JSON lines, and publishes the recorded reach
# (examples/arm/reach.jsonl) as ROS 2 sensor_msgs/JointState samples on
# rt/joint_states, names `panda/panda_jointN`, every STRIDE-th step and the
# last; stops everything cleanly when the reach is done.
# Environment: SEMAP_BUILD_DIR (default build), STRIDE (default 4),
# SHOW_INITIAL=1 to also print the initial grounding (seq 0).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/dds_demo.sh
demo_enter "$0" "$@"

prefix="semap_arm_$$/"
demo_start examples/arm/arm.yaml "$prefix"
# Each joints line of the reach as the NAME=POS arguments of one JointState.
python3 - examples/arm/reach.jsonl "${STRIDE:-4}" <<'PY' |
import json, sys
path, stride = sys.argv[1], int(sys.argv[2])
lines = [json.loads(l) for l in open(path) if l.strip()]
for i, line in enumerate(lines):
    if (i + 1) % stride and i + 1 != len(lines):
        continue
    j = line["joints"]
    print(" ".join(f"{j['instance']}/{name}={pos}" for name, pos in j["positions"].items()))
PY
while read -r -a names; do
  "$bin/examples/dds/semap-dds-pub" --topic-prefix "$prefix" joint-state "${names[@]}"
done
demo_stop
