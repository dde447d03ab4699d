#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Panda over a desk over DDS (examples/arm): installs what is missing
# and builds, then in one private network namespace (scripts/netns.sh)
# starts semapd on examples/arm/arm.yaml and a subscriber printing the
# relation changes as JSON lines, and publishes the recorded reach
# (examples/arm/reach.jsonl) as ROS 2 sensor_msgs/JointState samples on
# rt/joint_states, names `panda/panda_jointN`, every STRIDE-th step; stops
# everything cleanly when the reach is done.
# Environment: SEMAP_BUILD_DIR (default build), STRIDE (default 4),
# SHOW_INITIAL=1 to also print the initial grounding (seq 0).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${SEMAP_BUILD_DIR:-build}"
if [[ "${1:-}" != "--inside" ]]; then
  # Installs missing Debian packages and builds everything (DDS included).
  scripts/setup.sh
  exec scripts/netns.sh "$0" --inside
fi

# Inside the namespace.
scene=examples/arm/arm.yaml
reach=examples/arm/reach.jsonl
prefix="semap_arm_$$/"
bin="$build_dir"
filter=(grep -v '"seq":0,')
[[ -n "${SHOW_INITIAL:-}" ]] && filter=(cat)
"$bin/examples/dds/semap-dds-sub" --topic-prefix "$prefix" --idle-ms 600000 \
  > >("${filter[@]}") &
sub=$!
"$bin/apps/semapd" "$scene" --topic-prefix "$prefix" --wait-subscribers 1 &
daemon=$!
trap 'kill -TERM $sub $daemon 2>/dev/null || true' EXIT
# Each joints line of the reach as NAME=POS arguments of one JointState.
python3 - "$reach" "${STRIDE:-4}" <<'PY' |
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
sleep 0.5   # let the last changes arrive
kill -TERM "$sub"; wait "$sub" || true
kill -TERM "$daemon"; wait "$daemon" || true
trap - EXIT
