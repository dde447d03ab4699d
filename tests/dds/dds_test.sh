#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# DDS tests with real processes (semapd, semap-dds-pub, semap-dds-sub) on
# the office scene. ctest runs each mode through scripts/netns.sh, so all
# traffic stays in a private network namespace on lo. Topic names are unique
# per run (prefix with mode and pid).
# Usage: dds_test.sh MODE BUILD_DIR SOURCE_DIR
#   stream      subscriber receives exactly the reference change stream
#   late_facts  a late-joining fact subscriber gets the full current set
#   bad_sample  bad samples are rejected, counted, and the daemon serves on
#   coalesce    --coalesce-us windows, with a bad sample in one
#   ros         rt/tf, rt/tf_static and rt/joint_states drive the map
set -euo pipefail
mode=$1 bin=$2 src=$3
scene="$src/examples/office/office.yaml"
stream="$src/tests/dds/office_stream.jsonl"
semapd="$bin/apps/semapd"
pub="$bin/examples/dds/semap-dds-pub"
sub="$bin/examples/dds/semap-dds-sub"
ref="$bin/tests/dds/semap-dds-reference"
prefix="semap_test_${mode}_$$/"
tmp=$(mktemp -d)
daemon_pid=""
cleanup() {
  if [[ -n "$daemon_pid" ]] && kill -0 "$daemon_pid" 2>/dev/null; then
    kill -TERM "$daemon_pid"; wait "$daemon_pid" || true
  fi
  [[ -n "${KEEP_TMP:-}" ]] || rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL ($mode): $*" >&2; for f in "$tmp"/*.err; do echo "--- $f"; cat "$f"; done >&2; exit 1; }

start_daemon() {  # start_daemon [extra args...]
  "$semapd" "$scene" --topic-prefix "$prefix" "$@" 2>"$tmp/semapd.err" &
  daemon_pid=$!
}
stop_daemon() {
  kill -0 "$daemon_pid" 2>/dev/null || fail "semapd died"
  kill -TERM "$daemon_pid"
  wait "$daemon_pid" || fail "semapd exited with $?"
  daemon_pid=""
  grep -q "semapd: stopped" "$tmp/semapd.err" || fail "no clean stop"
}
common=(--topic-prefix "$prefix")
nlines=$(grep -c . "$stream")

case "$mode" in
  stream|late_facts)
    "$sub" "${common[@]}" --until-seq "$nlines" --wait-ms 20000 --idle-ms 15000 \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms 20000
    "$pub" "${common[@]}" replay "$stream" 2>"$tmp/pub.err" || fail "publisher"
    wait "$sub_pid" || fail "subscriber"
    if [[ "$mode" == stream ]]; then
      "$ref" "$scene" "$stream" >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference"
      [[ $(wc -l <"$tmp/ref.out") -gt 10 ]] || fail "reference too short"
      diff "$tmp/ref.out" "$tmp/sub.out" >"$tmp/diff.err" || fail "change streams differ"
      echo "stream: $(wc -l <"$tmp/sub.out") change lines identical to the reference"
    else
      # A subscriber that joins after everything happened.
      "$sub" "${common[@]}" --facts >"$tmp/facts.out" 2>"$tmp/facts.err" || fail "fact subscriber"
      "$ref" "$scene" "$stream" --facts >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference"
      diff "$tmp/ref.out" "$tmp/facts.out" >"$tmp/diff.err" || fail "fact sets differ"
      echo "late_facts: $(wc -l <"$tmp/facts.out") current facts identical to the reference"
    fi
    stop_daemon
    ;;
  bad_sample)
    "$sub" "${common[@]}" --until-seq 1 --until-rejected 3 --wait-ms 20000 --idle-ms 15000 \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms 20000
    "$pub" "${common[@]}" pose mug_fig11 nan 1.4598 0.75 0 0 0 1 2>"$tmp/pub1.err" || fail "pub nan"
    "$pub" "${common[@]}" pose no_such_frame 1 1 1 0 0 0 1 2>"$tmp/pub2.err" || fail "pub frame"
    "$pub" "${common[@]}" add mug99 no_such_model 1 1 1 2>"$tmp/pub3.err" || fail "pub model"
    kill -0 "$daemon_pid" || fail "semapd died on bad input"
    # A good sample after the bad ones: lift the mug off the desk.
    "$pub" "${common[@]}" pose mug_fig11 1.2174 1.4598 1.05 0 0 -0.40848 0.91277 2>"$tmp/pub4.err" || fail "pub good"
    wait "$sub_pid" || fail "subscriber"
    grep -q '"rejected": 3' "$tmp/sub.err" || fail "Status does not count 3 rejected"
    grep -q '"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" \
      || fail "no change for the good sample"
    for what in 'not a number\|NaN\|finite' 'no_such_frame' 'no_such_model'; do
      grep -qi "$what" "$tmp/semapd.err" || fail "semapd stderr does not name $what"
    done
    echo "bad_sample: 3 rejected, daemon alive, good sample applied (seq 1)"
    stop_daemon
    ;;
  ros)
    "$sub" "${common[@]}" --until-seq 3 --wait-ms 20000 --idle-ms 15000 \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms 20000
    # rt/tf: mug_fig11 lifted in its parent (map); base_link is not a semap
    # frame, so its transform is ignored.
    "$pub" tf map mug_fig11 1.2174 1.4598 1.05 0 0 -0.40848 0.91277 2>"$tmp/tf.err" || fail "tf"
    "$pub" tf map base_link 1 2 0 0 0 0 1 2>"$tmp/tf2.err" || fail "tf ignored"
    # rt/tf_static: put it back on the desk.
    "$pub" tf --static map mug_fig11 1.2174 1.4598 0.75 0 0 -0.40848 0.91277 2>"$tmp/tfs.err" || fail "tf_static"
    # rt/joint_states: instance/joint naming; wheel_joint is unknown.
    "$pub" joint-state cabinet_1/door_hinge=1.2 wheel_joint=0.3 2>"$tmp/js.err" || fail "joint_states"
    wait "$sub_pid" || fail "subscriber"
    grep -q '"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "rt/tf did not move the mug"
    grep -q '"seq":2,"op":"+","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "rt/tf_static did not move the mug"
    grep -q '"seq": 3, "applied": 3' "$tmp/sub.err" || fail "rt/joint_states not applied (Status)"
    grep -q '"ignored": 2' "$tmp/sub.err" || fail "Status does not count 2 ignored"
    echo "ros: rt/tf, rt/tf_static, rt/joint_states applied; 2 unknown names ignored"
    stop_daemon
    ;;
  coalesce)
    # One 300 ms window: three good poses become one batch (seq 1); a window
    # with a bad sample falls back to one batch per sample (seq 2, 3).
    up='{"pose": {"frame": "mug_fig11", "xyz": [1.2174, 1.4598, 1.05], "quat": [0, 0, -0.408337, 0.912831]}}'
    down='{"pose": {"frame": "mug_fig11", "xyz": [1.2174, 1.4598, 0.75], "quat": [0, 0, -0.408337, 0.912831]}}'
    bad='{"pose": {"frame": "no_such_frame", "xyz": [0, 0, 0]}}'
    printf '%s\n' "$up" "$down" "$up" >"$tmp/good.jsonl"
    printf '%s\n' "$down" "$bad" "$up" >"$tmp/mixed.jsonl"
    "$sub" "${common[@]}" --until-seq 3 --until-rejected 1 --wait-ms 20000 --idle-ms 15000 \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms 20000 --coalesce-us 300000
    "$pub" "${common[@]}" replay "$tmp/good.jsonl" 2>"$tmp/pub1.err" || fail "pub good"
    sleep 1
    "$pub" "${common[@]}" replay "$tmp/mixed.jsonl" 2>"$tmp/pub2.err" || fail "pub mixed"
    wait "$sub_pid" || fail "subscriber"
    grep -q '"seq": 3, "applied": 5, "rejected": 1' "$tmp/sub.err" || fail "Status is not seq 3, applied 5, rejected 1"
    grep -q '"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "coalesced batch"
    grep -q '"seq":2,"op":"+","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "fallback batch 2"
    grep -q '"seq":3,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "fallback batch 3"
    echo "coalesce: 3 samples -> 1 batch; bad sample in a window rejected alone"
    stop_daemon
    ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
