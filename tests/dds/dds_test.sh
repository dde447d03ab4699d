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
#   query       QueryRequest/QueryReply equal `semap query`; bad queries get
#               ok=false with a message and the daemon serves on
#   kill_pub    a publisher SIGKILLed mid-stream leaves the daemon consistent
#   two_pubs    two publishers at once on different objects
#   query_concurrent  a long body distance query does not hold up updates, and
#               its reply is the answer at the seq it names
#   kernel_failure  a batch whose re-grounding throws (injected) is
#               rejected and rolled back; the daemon serves on
#   query_limit a pair query over --query-max-pairs gets ok=false (too
#               large) and the daemon serves on
#   flood       a ROS 2-style rt/tf publisher writing 20000 messages at
#               SEMAP_FLOOD_RATE a second (default 20000, faster than semapd
#               applies them as batches: a keep-last 100 reader taken
#               between batches lost most of them), then 5000 semap
#               PoseUpdates as fast as they go:
#               semapd takes every sample (none lost), applies every
#               PoseUpdate as its own batch, and supersedes queued transforms
#               of a frame by later ones (counted as coalesced); the last
#               pose of every frame is the one that holds
#   history     a history request over DDS answers what `semap history
#               --json` answers on the same live store; without --store the
#               request gets ok=false and a message
#   disk_full   semapd --store capped at 256 KiB (--store-max-bytes): the
#               batches that do not fit are rejected and reported (Status,
#               stderr), queries are still answered, and the store reopens
#               to exactly the batches the Status acknowledged
#   store_crash semapd --store fed by a publisher, SIGKILLed
#               SEMAP_CRASH_KILLS times (default 50) at random moments and at
#               the points of its batch path, reopened each time with
#               `semapd --store`: the store holds every batch the Status or
#               the change stream acknowledged, the batches it holds are the
#               samples sent, in order, none twice, none skipped; its facts
#               equal `semap replay` of those batches; after a reopen the
#               change stream goes on with the next seq
#   security    semapd --security (scripts/make-security.sh): an
#               authorised publisher moves the mug and its change arrives; an
#               authenticated intruder whose permissions only allow reading
#               (refused by its own participant, or, when that does not
#               check, by semapd) and a publisher without security move
#               nothing (Status, the daemon's sample count); missing files
#               are named
#   rviz        semapd --markers: rt/semap/markers as a ROS 2 node receives
#               it (raw CDR, decoded from ROS's .msg files by ros_cdr.py):
#               a box per instance where the scene puts it, a spec's facts as
#               lines, and a published pose moving the mug's box
#   navmap      semapd --navmap: rt/map and rt/map_updates as nav2 receives
#               them, equal to `semap navmap`'s files before and after a move
#   farm        the harvest (examples/agriculture), each step one Batch
#               sample of GnssFix and JointUpdate elements: the change
#               stream equals `semap replay` of the campaign
#               (positionedForOverloading from seq 124 to 153, atSilo at
#               189); bad fixes (latitude 95, an unknown frame, an altitude
#               of 20000 km) are rejected, named, and change nothing
#   navsat      ROS 2 sensor_msgs/NavSatFix on rt/fix (as a GNSS driver
#               sends it; its bytes decoded from ROS's .msg files): a fix
#               moves the tractor into the field keeping its heading, as a
#               `gnss` line without heading does in semap-dds-reference; a
#               fix with status NO_FIX and one of an unknown frame are
#               ignored and counted
set -euo pipefail
mode=$1 bin=$2 src=$3
scene="$src/examples/office/office.yaml"
stream="$src/tests/dds/office_stream.jsonl"
semapd="$bin/apps/semapd"
pub="$bin/examples/dds/semap-dds-pub"
sub="$bin/examples/dds/semap-dds-sub"
ref="$bin/tests/dds/semap-dds-reference"
qry="$bin/examples/dds/semap-dds-query"
probe="$bin/tests/dds/semap-dds-ros-probe"
cli="$bin/apps/semap"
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
# Waits scale with the build (SEMAP_TIMEOUT_FACTOR: 5 under the sanitizers,
# where semapd grounds the office several times slower).
factor=${SEMAP_TIMEOUT_FACTOR:-1}
common=(--topic-prefix "$prefix")
nlines=$(grep -c . "$stream")

case "$mode" in
  stream|late_facts)
    "$sub" "${common[@]}" --until-seq "$nlines" --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms $((20000 * factor))
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$stream" 2>"$tmp/pub.err" || fail "publisher"
    wait "$sub_pid" || fail "subscriber"
    if [[ "$mode" == stream ]]; then
      "$ref" "$scene" "$stream" >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference"
      [[ $(wc -l <"$tmp/ref.out") -gt 10 ]] || fail "reference too short"
      diff "$tmp/ref.out" "$tmp/sub.out" >"$tmp/diff.err" || fail "change streams differ"
      echo "stream: $(wc -l <"$tmp/sub.out") change lines identical to the reference"
    else
      # A subscriber that joins after everything happened.
      "$sub" "${common[@]}" --wait-ms $((10000 * factor)) --facts >"$tmp/facts.out" 2>"$tmp/facts.err" || fail "fact subscriber"
      "$ref" "$scene" "$stream" --facts >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference"
      diff "$tmp/ref.out" "$tmp/facts.out" >"$tmp/diff.err" || fail "fact sets differ"
      echo "late_facts: $(wc -l <"$tmp/facts.out") current facts identical to the reference"
    fi
    stop_daemon
    ;;
  bad_sample)
    "$sub" "${common[@]}" --until-seq 1 --until-rejected 3 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms $((20000 * factor))
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) pose mug_fig11 nan 1.4598 0.75 0 0 0 1 2>"$tmp/pub1.err" || fail "pub nan"
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) pose no_such_frame 1 1 1 0 0 0 1 2>"$tmp/pub2.err" || fail "pub frame"
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) add mug99 no_such_model 1 1 1 2>"$tmp/pub3.err" || fail "pub model"
    kill -0 "$daemon_pid" || fail "semapd died on bad input"
    # A good sample after the bad ones: lift the mug off the desk.
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) pose mug_fig11 1.2174 1.4598 1.05 0 0 -0.40848 0.91277 2>"$tmp/pub4.err" || fail "pub good"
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
    "$sub" "${common[@]}" --until-seq 3 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms $((20000 * factor))
    # rt/tf: mug_fig11 lifted in its parent (map); base_link is not a semap
    # frame, so its transform is ignored.
    "$pub" --wait-ms $((10000 * factor)) tf map mug_fig11 1.2174 1.4598 1.05 0 0 -0.40848 0.91277 2>"$tmp/tf.err" || fail "tf"
    "$pub" --wait-ms $((10000 * factor)) tf map base_link 1 2 0 0 0 0 1 2>"$tmp/tf2.err" || fail "tf ignored"
    # rt/tf_static: put it back on the desk.
    "$pub" --wait-ms $((10000 * factor)) tf --static map mug_fig11 1.2174 1.4598 0.75 0 0 -0.40848 0.91277 2>"$tmp/tfs.err" || fail "tf_static"
    # rt/joint_states: instance/joint naming; wheel_joint is unknown.
    "$pub" --wait-ms $((10000 * factor)) joint-state cabinet_1/door_hinge=1.2 wheel_joint=0.3 2>"$tmp/js.err" || fail "joint_states"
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
    "$sub" "${common[@]}" --until-seq 3 --until-rejected 1 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms $((20000 * factor)) --coalesce-us 300000
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$tmp/good.jsonl" 2>"$tmp/pub1.err" || fail "pub good"
    sleep 1
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$tmp/mixed.jsonl" 2>"$tmp/pub2.err" || fail "pub mixed"
    wait "$sub_pid" || fail "subscriber"
    grep -q '"seq": 3, "applied": 5, "rejected": 1' "$tmp/sub.err" || fail "Status is not seq 3, applied 5, rejected 1"
    grep -q '"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "coalesced batch"
    grep -q '"seq":2,"op":"+","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "fallback batch 2"
    grep -q '"seq":3,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" || fail "fallback batch 3"
    echo "coalesce: 3 samples -> 1 batch; bad sample in a window rejected alone"
    stop_daemon
    ;;
  query)
    start_daemon
    ask() { "$qry" "${common[@]}" --timeout-ms $((20000 * factor)) "$@"; }
    # 1. on Mug -> Table: the same rows (names, values) as the CLI.
    "$cli" query "$scene" --test on --subject Mug --object Table --json \
      >"$tmp/cli_on.out" 2>"$tmp/cli_on.err" || fail "semap query (CLI)"
    [[ $(wc -l <"$tmp/cli_on.out") -gt 5 ]] || fail "CLI answer too short"
    ask --test on --subject Mug --object Table >"$tmp/dds_on.out" 2>"$tmp/q1.err" \
      || fail "DDS query on"
    diff "$tmp/cli_on.out" "$tmp/dds_on.out" >"$tmp/diff_on.err" || fail "on rows differ from the CLI"
    # 2. A bad class: ok=false with the message, exit 3.
    rc=0; ask --test on --subject Mugg --object Table >"$tmp/bad1.out" 2>"$tmp/bad1.msg" || rc=$?
    [[ $rc -eq 3 ]] || fail "bad class: exit $rc, expected 3 (ok=false)"
    grep -q '"Mugg" is neither an instance nor a class' "$tmp/bad1.msg" || fail "bad class message"
    # 3. A bad geometry kind.
    rc=0; ask --test on --subject Mug --object Table --subject-geometry cube >/dev/null 2>"$tmp/bad2.msg" || rc=$?
    [[ $rc -eq 3 ]] || fail "bad kind: exit $rc, expected 3"
    grep -q 'unknown geometry kind "cube"' "$tmp/bad2.msg" || fail "bad kind message"
    # 4. A bad test and a range on a within_range without range.
    rc=0; ask --test nearish --subject Mug --object Table >/dev/null 2>"$tmp/bad3.msg" || rc=$?
    [[ $rc -eq 3 ]] && grep -q 'unknown test "nearish"' "$tmp/bad3.msg" || fail "bad test"
    rc=0; ask --test within_range --subject Mug --object Table >/dev/null 2>"$tmp/bad4.msg" || rc=$?
    [[ $rc -eq 3 ]] && grep -q 'requires `range`' "$tmp/bad4.msg" || fail "within_range without range"
    # The same words as the CLI's for the same bad options (the location
    # names the field, `scale`, where the CLI names the option, `--scale`).
    rc=0; "$cli" query "$scene" --test left_of --subject Mug --object Table --scale -1 \
      >/dev/null 2>"$tmp/cli_bad5.err" || rc=$?
    [[ $rc -eq 2 ]] || fail "CLI bad scale: exit $rc"
    rc=0; ask --test left_of --subject Mug --object Table --scale -1 >/dev/null 2>"$tmp/bad5.msg" || rc=$?
    [[ $rc -eq 3 ]] || fail "DDS bad scale: exit $rc"
    want=$(sed -n 's/.*--scale: //p' "$tmp/cli_bad5.err" | sed 's/ \[[a-z_]*\]$//')
    [[ -n "$want" ]] && grep -qF "scale: $want" "$tmp/bad5.msg" \
      || fail "bad scale: DDS says '$(cat "$tmp/bad5.msg")', CLI says '$(cat "$tmp/cli_bad5.err")'"
    kill -0 "$daemon_pid" 2>/dev/null || fail "semapd died on a bad query"
    # 5. The daemon still serves, with sort, limit, range, per-side kinds.
    args=(--test min_distance --subject Mug --object Table --sort asc --limit 7 --range 2)
    "$cli" query "$scene" "${args[@]}" --json >"$tmp/cli_md.out" 2>"$tmp/cli_md.err" || fail "CLI md"
    ask "${args[@]}" >"$tmp/dds_md.out" 2>"$tmp/q2.err" || fail "DDS query after bad ones"
    diff "$tmp/cli_md.out" "$tmp/dds_md.out" >"$tmp/diff_md.err" || fail "min_distance rows differ"
    args=(--test in --subject Mug --object Office --subject-geometry aabb3d --object-geometry aabb3d)
    "$cli" query "$scene" "${args[@]}" --json >"$tmp/cli_in.out" 2>"$tmp/cli_in.err" || fail "CLI in"
    ask "${args[@]}" >"$tmp/dds_in.out" 2>"$tmp/q3.err" || fail "DDS query in"
    diff "$tmp/cli_in.out" "$tmp/dds_in.out" >"$tmp/diff_in.err" || fail "in rows differ"
    # Every option of the CLI: directional model, scale and frame; nearest
    # to a frame with k; within range of a point.
    for args in "--test left_of --subject Chair --object DeskTable --model halfspace --scale 2 --frame extrinsic" \
                "--nearest-to desk_1 --subject Chair --k 3" \
                "--nearest-to 2,3,0.5 --subject * --range 1.5 --k 4"; do
      read -r -a argv <<<"$args"
      "$cli" query "$scene" "${argv[@]}" --json >"$tmp/cli_x.out" 2>"$tmp/cli_x.err" || fail "CLI $args"
      [[ -s "$tmp/cli_x.out" ]] || fail "CLI $args: no rows"
      ask "${argv[@]}" >"$tmp/dds_x.out" 2>"$tmp/qx.err" || fail "DDS $args: $(cat "$tmp/qx.err")"
      diff "$tmp/cli_x.out" "$tmp/dds_x.out" >"$tmp/diff_x.err" || fail "rows differ for $args"
    done
    # Why over DDS: the explanation `semap why --json` prints; exit 1 when
    # the fact does not hold.
    "$cli" why "$scene" 'Office(room_2)' --json >"$tmp/cli_why.out" 2>"$tmp/cli_why.err" || fail "CLI why"
    ask --why 'Office(room_2)' >"$tmp/dds_why.out" 2>"$tmp/qw.err" || fail "DDS why: $(cat "$tmp/qw.err")"
    diff "$tmp/cli_why.out" "$tmp/dds_why.out" >"$tmp/diff_why.err" || fail "why differs from the CLI"
    rc=0; ask --why 'Office(room_11)' >/dev/null 2>&1 || rc=$?
    [[ $rc -eq 1 ]] || fail "DDS why of a fact that does not hold: exit $rc, expected 1"
    rc=0; ask --why 'Nope(room_2)' >/dev/null 2>"$tmp/qw2.err" || rc=$?
    [[ $rc -eq 3 ]] && grep -q 'Nope' "$tmp/qw2.err" || fail "DDS why of an unknown predicate"
    # 6. The query sees the current world: lift mug_fig11 off the desk.
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) pose mug_fig11 1.2174 1.4598 1.05 0 0 -0.40848 0.91277 2>"$tmp/pub.err" || fail "pub"
    for _ in $(seq 50); do
      ask --test on --subject mug_fig11 --object Table >"$tmp/dds_moved.out" 2>"$tmp/q4.err" || fail "query after move"
      [[ -s "$tmp/dds_moved.out" ]] || break
      sleep 0.1
    done
    [[ ! -s "$tmp/dds_moved.out" ]] || fail "query does not see the moved mug"
    grep -q '"subject":"mug_fig11"' "$tmp/dds_on.out" || fail "mug_fig11 was not on a table before"
    echo "query: $(wc -l <"$tmp/dds_on.out") on rows identical to the CLI; 5 bad queries ok=false with the CLI's words; model/scale/frame, nearest-to, within-range and why over DDS as the CLI; daemon serves on"
    stop_daemon
    ;;
  kill_pub)
    start_daemon
    # Paced replay (10 samples/s, 27 samples), SIGKILLed as soon as the
    # daemon's Status reached seq 4 (a subscriber blocks until then).
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) --rate 10 replay "$stream" 2>"$tmp/pub.err" &
    pub_pid=$!
    "$sub" "${common[@]}" --until-seq 4 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >/dev/null 2>"$tmp/until.err" || fail "until-seq subscriber"
    kill -KILL "$pub_pid"; wait "$pub_pid" 2>/dev/null || true
    sleep 1  # let semapd take what reached it
    status() {  # prints "seq applied rejected" of the latest (latched) Status
      "$sub" "${common[@]}" --until-seq 0 --wait-ms $((20000 * factor)) --idle-ms $((5000 * factor)) \
        >/dev/null 2>"$tmp/status.err" || fail "status subscriber"
      sed -n 's/.*"seq": \([0-9]*\), "applied": \([0-9]*\), "rejected": \([0-9]*\).*/\1 \2 \3/p' "$tmp/status.err"
    }
    read -r seq applied rejected < <(status)
    [[ -n "$applied" ]] || fail "no Status"
    [[ "$applied" -gt 0 && "$applied" -lt "$nlines" ]] || fail "kill not mid-stream (applied $applied of $nlines)"
    [[ "$rejected" -eq 0 && "$seq" -eq "$applied" ]] || fail "seq $seq applied $applied rejected $rejected"
    head -n "$applied" "$stream" >"$tmp/prefix.jsonl"
    "$sub" "${common[@]}" --facts >"$tmp/facts1.out" 2>"$tmp/facts1.err" || fail "fact subscriber"
    "$ref" "$scene" "$tmp/prefix.jsonl" --facts >"$tmp/ref1.out" 2>"$tmp/ref1.err" || fail "reference"
    diff "$tmp/ref1.out" "$tmp/facts1.out" >"$tmp/diff1.err" || fail "fact set differs from the reference on the applied prefix"
    # A new publisher sends the rest; the daemon ends where the full stream does.
    tail -n +"$((applied + 1))" "$stream" >"$tmp/rest.jsonl"
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$tmp/rest.jsonl" 2>"$tmp/pub2.err" || fail "second publisher"
    for _ in $(seq 100); do
      read -r seq applied2 rejected < <(status)
      [[ "$applied2" -ge "$nlines" ]] && break
      sleep 0.1
    done
    [[ "$applied2" -eq "$nlines" && "$rejected" -eq 0 ]] || fail "after the rest: applied $applied2 rejected $rejected"
    "$sub" "${common[@]}" --facts >"$tmp/facts2.out" 2>"$tmp/facts2.err" || fail "fact subscriber 2"
    "$ref" "$scene" "$stream" --facts >"$tmp/ref2.out" 2>"$tmp/ref2.err" || fail "reference 2"
    diff "$tmp/ref2.out" "$tmp/facts2.out" >"$tmp/diff2.err" || fail "fact set differs after the new publisher"
    echo "kill_pub: killed after $applied of $nlines samples; facts equal the reference on that prefix; new publisher served ($nlines applied)"
    stop_daemon
    ;;
  two_pubs)
    # Stream A moves mug_fig11 (office desk, x ~1-3 m), stream B mug_6
    # (room_8's desk_3, x ~38 m): different frames and poses only, so every
    # sample applies whatever the interleaving, and since poses are absolute
    # the final world (hence the final fact set) is the same for every
    # interleaving. The two mugs are 35 m apart, so no fact relates them
    # either.
    head -n 13 "$stream" >"$tmp/a.jsonl"
    awk 'BEGIN { y = -1.3069 / 2; qz = sin(y); qw = cos(y);
      for (i = 0; i < 14; i++) {
        z = (i < 7) ? 0.75 + 0.05 * i : 1.10 - 0.05 * (i - 7);
        x = 38.7792 + 0.02 * i;
        printf "{\"pose\": {\"frame\": \"mug_6\", \"xyz\": [%.6f, 2.8829, %.6f], \"quat\": [0, 0, %.9f, %.9f]}}\n", x, z, qz, qw } }' \
      >"$tmp/b.jsonl"
    na=$(grep -c . "$tmp/a.jsonl"); nb=$(grep -c . "$tmp/b.jsonl"); total=$((na + nb))
    start_daemon
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) --rate 100 replay "$tmp/a.jsonl" 2>"$tmp/pubA.err" &
    pa=$!
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) --rate 100 replay "$tmp/b.jsonl" 2>"$tmp/pubB.err" &
    pb=$!
    wait "$pa" || fail "publisher A"
    wait "$pb" || fail "publisher B"
    for _ in $(seq 100); do
      "$sub" "${common[@]}" --until-seq 0 --wait-ms $((20000 * factor)) --idle-ms $((5000 * factor)) >/dev/null 2>"$tmp/status.err" || fail "status"
      grep -q "\"seq\": $total, \"applied\": $total, \"rejected\": 0" "$tmp/status.err" && break
      sleep 0.1
    done
    grep -q "\"seq\": $total, \"applied\": $total, \"rejected\": 0" "$tmp/status.err" \
      || fail "Status is not $total applied, 0 rejected: $(cat "$tmp/status.err")"
    cat "$tmp/a.jsonl" "$tmp/b.jsonl" >"$tmp/union.jsonl"
    "$sub" "${common[@]}" --facts >"$tmp/facts.out" 2>"$tmp/facts.err" || fail "fact subscriber"
    "$ref" "$scene" "$tmp/union.jsonl" --facts >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference"
    diff "$tmp/ref.out" "$tmp/facts.out" >"$tmp/diff.err" || fail "fact set differs from the reference on the union"
    # The streams must have changed something (not a vacuous check).
    "$ref" "$scene" /dev/null --facts >"$tmp/ref0.out" 2>/dev/null || fail "reference 0"
    ! diff -q "$tmp/ref0.out" "$tmp/ref.out" >/dev/null || fail "streams changed no fact"
    echo "two_pubs: $na + $nb samples from two publishers applied, 0 rejected; facts equal the reference on the union"
    stop_daemon
    ;;
  query_concurrent)
    start_daemon
    "$bin/tests/dds/semap-dds-query-while-updating" "$scene" "${common[@]}" \
      2>"$tmp/qwu.err" || fail "query while updating"
    kill -0 "$daemon_pid" 2>/dev/null || fail "semapd died"
    stop_daemon
    ;;
  kernel_failure)
    "$sub" "${common[@]}" --until-seq 1 --until-rejected 1 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms $((20000 * factor)) --inject-kernel-failure 1
    lift=(pose mug_fig11 1.2174 1.4598 1.05 0 0 -0.40848 0.91277)
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) "${lift[@]}" 2>"$tmp/pub1.err" || fail "pub 1"
    kill -0 "$daemon_pid" || fail "semapd died on a failing kernel"
    # The same sample again: the kernel works now (only the first
    # evaluation failed), so it is applied as seq 1.
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) "${lift[@]}" 2>"$tmp/pub2.err" || fail "pub 2"
    wait "$sub_pid" || fail "subscriber"
    grep -q '"seq": 1, "applied": 1, "rejected": 1' "$tmp/sub.err" || fail "Status is not seq 1, applied 1, rejected 1"
    grep -q 're-grounding failed, the batch was not applied.*injected failure' "$tmp/sub.err" \
      || fail "Status.last_error does not report the failed batch"
    grep -q 'PoseUpdate "mug_fig11" rejected: update 1: re-grounding failed' "$tmp/semapd.err" \
      || fail "semapd did not log the failed batch"
    [[ $(grep -c '"seq":1,' "$tmp/sub.out") -ge 1 ]] || fail "no changes for seq 1"
    ! grep -q '"seq":2,' "$tmp/sub.out" || fail "a second seq"
    grep -q '"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" \
      || fail "the applied sample did not lift the mug"
    # Every change of the applied batch, exactly as for a daemon that never
    # saw the failed one; and the same facts.
    printf '%s\n' '{"pose": {"frame": "mug_fig11", "xyz": [1.2174, 1.4598, 1.05], "quat": [0, 0, -0.40848, 0.91277]}}' >"$tmp/lift.jsonl"
    "$ref" "$scene" "$tmp/lift.jsonl" >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference"
    diff "$tmp/ref.out" "$tmp/sub.out" >"$tmp/diff.err" || fail "change stream differs from a daemon without the failure"
    "$sub" "${common[@]}" --facts >"$tmp/facts.out" 2>"$tmp/facts.err" || fail "fact subscriber"
    "$ref" "$scene" "$tmp/lift.jsonl" --facts >"$tmp/ref_facts.out" 2>"$tmp/ref2.err" || fail "reference facts"
    diff "$tmp/ref_facts.out" "$tmp/facts.out" >"$tmp/diff2.err" || fail "facts differ from a daemon without the failure"
    echo "kernel_failure: failed batch rejected and reported (Status, log), daemon alive; the retry is seq 1 with the reference's $(grep -c '"seq":1,' "$tmp/sub.out") changes and facts"
    stop_daemon
    ;;
  query_limit)
    start_daemon --query-max-pairs 1000
    ask() { "$qry" "${common[@]}" --timeout-ms $((20000 * factor)) "$@"; }
    rc=0; ask --test min_distance --subject '*' --object '*' >/dev/null 2>"$tmp/big.msg" || rc=$?
    [[ $rc -eq 3 ]] || fail "over the limit: exit $rc, expected 3 (ok=false)"
    grep -q 'pairs, over the limit of 1000 (semapd --query-max-pairs)' "$tmp/big.msg" \
      || fail "over the limit: message '$(cat "$tmp/big.msg")'"
    grep -q 'too_large\|over the limit' "$tmp/semapd.err" || fail "semapd did not log the refused query"
    # Under the limit: answered as the CLI answers it.
    args=(--test min_distance --subject mug_fig11 --object Table --sort asc)
    "$cli" query "$scene" "${args[@]}" --json >"$tmp/cli_small.out" 2>"$tmp/cli_small.err" || fail "CLI small"
    [[ -s "$tmp/cli_small.out" ]] || fail "CLI small: no rows"
    ask "${args[@]}" >"$tmp/dds_small.out" 2>"$tmp/q_small.err" || fail "small query after the refused one"
    diff "$tmp/cli_small.out" "$tmp/dds_small.out" >"$tmp/diff_small.err" || fail "small query rows differ"
    echo "query_limit: $(grep -o '[0-9]* pairs' "$tmp/big.msg") refused over the limit of 1000; a small query answered as the CLI; daemon serves on"
    stop_daemon
    ;;
  flood)
    flood="$bin/tests/dds/semap-dds-tf-flood"
    start_daemon
    frames=(mug_1 mug_2 mug_3 mug_4 mug_5 mug_6 mug_7 mug_8 mug_9 mug_10)
    "$flood" 20000 "${SEMAP_FLOOD_RATE:-20000}" "${frames[@]}" >"$tmp/flood.out" 2>"$tmp/flood.err" || fail "tf flood"
    "${PYTHON:-python3}" -c '
import json, sys
with open(sys.argv[1], "w") as f:
    for k in range(5000):
        z = 5.0 if k >= 4995 else 1.5
        f.write(json.dumps({"pose": {"frame": "mug_%d" % (11 + k % 5),
                "xyz": [1.0 + 2 * (k % 5), 12.0, z], "quat": [0, 0, 0, 1]}}) + "\n")
' "$tmp/poses.jsonl"
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) --rate 0 replay "$tmp/poses.jsonl" 2>"$tmp/pub.err" || fail "pose flood"
    # Every sample taken; the facts once the backlog is applied.
    for ((w = 0; w < 100; ++w)); do
      "$sub" "${common[@]}" --facts --idle-ms $((500 * factor)) >"$tmp/facts.out" 2>"$tmp/facts.err" || fail "fact subscriber"
      n=$(grep -c '"rel":"object_in_room","subject":"mug_[0-9]*","object":"room_10"' "$tmp/facts.out" || true)
      [[ $n -ge 10 ]] && break
      sleep 0.2
    done
    stop_daemon
    line=$(grep 'semapd: stopped' "$tmp/semapd.err")
    read -r seq samples coalesced applied rejected ignored < <(echo "$line" |
      sed -E 's/.*seq ([0-9]+), ([0-9]+) samples, ([0-9]+) coalesced, ([0-9]+) applied, ([0-9]+) rejected, ([0-9]+) ignored.*/\1 \2 \3 \4 \5 \6/')
    [[ $samples -eq 25000 ]] || fail "took $samples of 25000 samples ($line)"
    [[ $((applied + coalesced + rejected + ignored)) -eq 25000 ]] || fail "samples unaccounted for: $line"
    [[ $seq -eq $applied ]] || fail "seq $seq, applied $applied"
    [[ $applied -ge 5000 ]] || fail "PoseUpdates lost: $line"
    [[ $coalesced -gt 0 ]] || fail "never behind: nothing coalesced ($line)"
    # The last transform of each tf frame (z 5, over the corridor room_10)
    # and the last PoseUpdate of mug_11..mug_15 (z 5 at y 12) hold.
    for k in 1 2 3 4 5 6 7 8 9 10; do
      grep -q "\"rel\":\"object_in_room\",\"subject\":\"mug_$k\",\"object\":\"room_10\"" "$tmp/facts.out" ||
        fail "mug_$k is not where its last transform put it"
      grep -q "\"rel\":\"mug_on_table\",\"subject\":\"mug_$k\"" "$tmp/facts.out" && fail "mug_$k still on a table"
    done
    echo "flood: $(cat "$tmp/flood.out"); semapd took all 25000 samples, applied $applied, coalesced $coalesced"
    ;;
  disk_full)
    scene="$src/tests/data/store/two_rooms.yaml"
    "${PYTHON:-python3}" -c '
import json, sys
with open(sys.argv[1], "w") as f:
    for k in range(3000):
        x = [2, 6, 7.2, 1][k % 4] + k * 1e-6
        f.write(json.dumps({"pose": {"frame": "mug_%d" % (1 + k % 4), "xyz": [x, 2, 0.75 if k % 2 else 0],
                                     "quat": [0, 0, 0, 1]}}) + "\n")
' "$tmp/u.jsonl"
    start_daemon --store "$tmp/s.semap" --no-ros --store-max-bytes 262144 --snapshot-batches 0 --snapshot-seconds 0
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$tmp/u.jsonl" 2>"$tmp/pub.err" || fail "publisher"
    "$sub" "${common[@]}" --until-seq 1 --until-rejected 1 --wait-ms $((20000 * factor)) --idle-ms $((3000 * factor)) \
      >/dev/null 2>"$tmp/sub.err" || fail "subscriber"
    # Reads are still served.
    "$qry" "${common[@]}" --test in --subject Mug --object Room --geometry aabb2d \
      >"$tmp/q.out" 2>"$tmp/q.err" || fail "a query after the disk filled up"
    [[ $(wc -l <"$tmp/q.out") -ge 4 ]] || fail "query rows"
    stop_daemon
    line=$(grep 'semapd: stopped' "$tmp/semapd.err")
    read -r seq applied rejected < <(echo "$line" |
      sed -E 's/.*seq ([0-9]+), .* ([0-9]+) applied, ([0-9]+) rejected.*/\1 \2 \3/')
    [[ $rejected -gt 0 && $applied -gt 0 && $((applied + rejected)) -eq 3000 ]] ||
      fail "want applied + rejected = 3000, both > 0: $line"
    grep -q 'was not recorded (database or disk is full)' "$tmp/semapd.err" || fail "no refusal reported"
    "$cli" facts "$tmp/s.semap" --quiet >"$tmp/facts.jsonl" 2>"$tmp/facts.err" || fail "the full store does not reopen"
    grep -q "\"seq\":$seq," "$tmp/facts.jsonl" || fail "reopened at another seq than $seq"
    echo "disk_full: $applied batches recorded, $rejected refused and reported, queries served, reopened at seq $seq"
    ;;
  history)
    scene="$src/tests/data/store/two_rooms.yaml"
    cat >"$tmp/u.jsonl" <<'JSON'
{"pose": {"frame": "mug_1", "xyz": [6, 1, 0], "quat": [0, 0, 0, 1]}}
{"pose": {"frame": "mug_1", "xyz": [2, 2, 0.75], "quat": [0, 0, 0, 1]}}
{"pose": {"frame": "mug_1", "xyz": [6, 1, 0], "quat": [0, 0, 0, 1]}}
JSON
    start_daemon --store "$tmp/s.semap" --no-ros
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$tmp/u.jsonl" 2>"$tmp/pub.err" || fail "publisher"
    "$sub" "${common[@]}" --until-seq 3 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) >/dev/null 2>"$tmp/sub.err" || fail "until seq 3"
    filter='{"rel": "in_room", "subject": "mug_1"}'
    "$qry" "${common[@]}" --history "$filter" >"$tmp/dds.out" 2>"$tmp/qry.err" || fail "history request"
    "$cli" history "$tmp/s.semap" --rel in_room --subject mug_1 --json >"$tmp/cli.out" 2>"$tmp/cli.err" || fail "semap history"
    [[ $(wc -l <"$tmp/cli.out") -eq 4 ]] || fail "want 4 intervals of in_room(mug_1, ...)"
    diff "$tmp/cli.out" "$tmp/dds.out" >"$tmp/diff.err" || fail "DDS history differs from semap history"
    rc=0
    "$qry" "${common[@]}" --history '{"rel": 3}' >/dev/null 2>"$tmp/bad.err" || rc=$?
    [[ $rc -eq 3 ]] || fail "a bad filter is not ok=false (exit $rc)"
    grep -q 'rel must be a string' "$tmp/bad.err" || fail "bad filter message"
    stop_daemon
    start_daemon --no-ros
    rc=0
    "$qry" "${common[@]}" --history "$filter" >/dev/null 2>"$tmp/nostore.err" || rc=$?
    [[ $rc -eq 3 ]] || fail "history without a store is not ok=false (exit $rc)"
    grep -q 'without --store' "$tmp/nostore.err" || fail "no-store message"
    stop_daemon
    echo "history: 4 intervals over DDS equal to semap history --json; bad filter and no store refused"
    ;;
  store_crash)
    scene="$src/tests/data/store/two_rooms.yaml"
    store="$tmp/s.semap"
    kills=${SEMAP_CRASH_KILLS:-50}
    chunk=8
    "${PYTHON:-python3}" - "$((kills * chunk))" "$tmp/all.jsonl" <<'PY'
import json, random, sys
n, path = int(sys.argv[1]), sys.argv[2]
rng = random.Random(4)
spots = [(2, 2, 0.75), (2.4, 2.2, 0.75), (7, 2, 0.75), (1, 1, 0), (6, 1, 0), (8, 3, 0)]
with open(path, "w") as out:
    for k in range(n):
        x, y, z = rng.choice(spots)
        x += rng.choice([0, 0.04, 0.1, 0.2]) + k * 1e-7  # every sample unique
        out.write(json.dumps({"pose": {"frame": "mug_%d" % rng.randint(1, 4),
                                       "xyz": [x, y, z], "quat": [0, 0, 0, 1]}}) + "\n")
PY
    points=(begin history committed snapshot)
    RANDOM=11
    prev=0 exact=0
    for ((i = 0; i < kills; ++i)); do
      sed -n "$((i * chunk + 1)),$(((i + 1) * chunk))p" "$tmp/all.jsonl" >"$tmp/chunk.jsonl"
      args=(--store "$store" --topic-prefix "$prefix" --no-ros --snapshot-batches 5)
      ((i == 0)) && args=("$scene" "${args[@]}")
      crash=""
      if ((i % 2 == 1)); then
        crash="${points[$(((i / 2) % 4))]}:$((1 + RANDOM % chunk))"
        [[ $crash == snapshot:* ]] && crash="snapshot:1"
      fi
      "$sub" "${common[@]}" --idle-ms $((60000 * factor)) --wait-ms $((60000 * factor)) >"$tmp/sub.out" 2>"$tmp/sub.status" &
      sub_pid=$!
      SEMAP_STORE_CRASH_AT=$crash "$semapd" "${args[@]}" 2>"$tmp/semapd.err" &
      daemon_pid=$!
      "$pub" "${common[@]}" --wait-ms $((10000 * factor)) --rate 40 replay "$tmp/chunk.jsonl" 2>"$tmp/pub.err" &
      pub_pid=$!
      if [[ -z $crash ]]; then
        # The first run creates the store the others reopen: kill it only
        # once the store is there (a slow start, as under the sanitizers,
        # would otherwise be killed before it).
        if ((i == 0)); then
          for ((w = 0; w < 400 * factor; ++w)); do
            [[ -f $store ]] && break
            sleep 0.05
          done
        fi
        sleep "$(awk -v r=$RANDOM 'BEGIN { printf "%.3f", 0.2 + (r / 32768) * 0.4 }')"
        kill -KILL "$daemon_pid" 2>/dev/null || true
      else
        for ((w = 0; w < 200 && $(kill -0 "$daemon_pid" 2>/dev/null && echo 1 || echo 0); ++w)); do sleep 0.05; done
        kill -KILL "$daemon_pid" 2>/dev/null || true
      fi
      wait "$daemon_pid" 2>/dev/null || true
      daemon_pid=""
      kill -KILL "$pub_pid" 2>/dev/null || true
      wait "$pub_pid" 2>/dev/null || true
      kill -TERM "$sub_pid" 2>/dev/null || true
      wait "$sub_pid" 2>/dev/null || true
      [[ -f $store ]] || fail "kill $i: no store"
      "$cli" facts "$store" --quiet >"$tmp/facts.jsonl" 2>"$tmp/facts.err" || fail "kill $i: the store does not reopen"
      "${PYTHON:-python3}" - "$store" "$tmp/all.jsonl" "$chunk" "$i" "$prev" "$tmp/sub.out" \
        "$tmp/sub.status" "$tmp/facts.jsonl" "$tmp/recorded.jsonl" "$tmp/n" <<'PY' || fail "kill $i ($crash)"
import json, re, sqlite3, sys
store, allp, chunk, i, prev, subp, statusp, factsp, recp, np = sys.argv[1:]
chunk, i, prev = int(chunk), int(i), int(prev)
sent = [json.loads(l) for l in open(allp)]
db = sqlite3.connect("file:%s?mode=ro" % store, uri=True)
rows = db.execute("SELECT seq, updates FROM batches ORDER BY seq").fetchall()
n = len(rows)
assert [r[0] for r in rows] == list(range(1, n + 1)), "seqs are not 1..n"
# The recorded batches are, chunk by chunk, a prefix of the samples sent.
pos = 0
offsets = {}
with open(recp, "w") as rec:
    for seq, text in rows:
        lines = [json.loads(l) for l in text.splitlines() if l.strip()]
        assert len(lines) == 1, (seq, text)
        u = lines[0]
        u.pop("commit", None)
        rec.write(json.dumps(u) + "\n")
        while pos < len(sent) and sent[pos]["pose"] != u["pose"]:
            pos += 1  # samples lost with a killed daemon: only at chunk ends
        assert pos < len(sent), "batch %d was never sent" % seq
        offsets[seq] = pos
        pos += 1
for seq in range(2, n + 1):
    a, b = offsets[seq - 1], offsets[seq]
    assert b == a + 1 or b % chunk == 0, "batch %d skips samples %d..%d within a chunk" % (seq, a + 1, b - 1)
assert n >= prev, "the store lost batches: %d < %d" % (n, prev)
# Everything acknowledged is in the store.
acked = 0
for l in open(subp, errors="replace"):
    try:
        acked = max(acked, json.loads(l)["seq"])
    except Exception:
        pass
for l in open(statusp, errors="replace"):
    m = re.search(r'"status": \{"seq": (\d+)', l)
    if m:
        acked = max(acked, int(m.group(1)))
assert acked <= n, "seq %d acknowledged, the store holds %d" % (acked, n)
# After a reopen the change stream goes on with the next seq.
seqs = []
for l in open(subp, errors="replace"):
    try:
        seqs.append(json.loads(l)["seq"])
    except Exception:
        pass
if i > 0 and seqs:
    assert min(seqs) > prev, "after a reopen at seq %d the stream printed seq %d" % (prev, min(seqs))
facts = {json.loads(l)["seq"] for l in open(factsp)}
assert facts == {n}, "reopened at %s, the store holds %d" % (facts, n)
open(np, "w").write(str(n))
PY
      n=$(cat "$tmp/n")
      "$cli" replay "$scene" "$tmp/recorded.jsonl" --quiet >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "kill $i: reference replay"
      "${PYTHON:-python3}" - "$tmp/ref.out" "$tmp/facts.jsonl" <<'PY' || fail "kill $i ($crash): facts differ from a replay of the recorded batches"
import json, sys
cur = set()
for l in open(sys.argv[1]):
    j = json.loads(l)
    k = (j["rel"], j["subject"], j.get("object"))
    if j["op"] == "-":
        cur.remove(k)
    else:
        cur.add(k)
got = {(j["rel"], j["subject"], j.get("object")) for j in map(json.loads, open(sys.argv[2]))}
assert got == cur, sorted(got ^ cur)[:5]
PY
      if [[ -n $crash && $crash != snapshot:* ]]; then exact=$((exact + 1)); fi
      prev=$n
    done
    ((prev > kills)) || fail "only $prev batches recorded over $kills kills"
    echo "store_crash: $kills kills ($exact at exact points of the batch path), $prev batches recorded, every reopen equal to a replay"
    ;;
  security)
    sec="$tmp/security"
    "$src/scripts/make-security.sh" "$sec" --prefix "$prefix" 2>"$tmp/make.err" || fail "make-security.sh"
    publisher=(--security "$sec" --identity publisher)
    intruder=(--security "$sec" --identity intruder)
    status() {  # status ARGS...: "seq applied rejected" of the latched Status, or nothing
      "$sub" "${common[@]}" "$@" --until-seq 0 --wait-ms $((20000 * factor)) --idle-ms $((3000 * factor)) \
        >/dev/null 2>"$tmp/status.err" || fail "status subscriber $*"
      sed -n 's/.*"seq": \([0-9]*\), "applied": \([0-9]*\), "rejected": \([0-9]*\).*/\1 \2 \3/p' "$tmp/status.err"
    }
    # A missing file is named before DDS is called.
    rc=0; "$semapd" "$scene" "${common[@]}" --security "$tmp/nowhere" >/dev/null 2>"$tmp/missing.out" || rc=$?
    [[ $rc -eq 1 ]] && grep -q "cannot read $tmp/nowhere/identity_ca.pem" "$tmp/missing.out" \
      || fail "semapd with a missing security dir: exit $rc, $(cat "$tmp/missing.out")"
    rc=0; "$pub" "${common[@]}" --wait-ms $((10000 * factor)) --security "$sec" --identity nobody pose mug_fig11 0 0 0 0 0 0 1 >/dev/null 2>"$tmp/missing.out" || rc=$?
    [[ $rc -eq 1 ]] && grep -q "cannot read $sec/nobody_cert.pem" "$tmp/missing.out" \
      || fail "publisher with an unknown identity: exit $rc, $(cat "$tmp/missing.out")"
    # The authorised publisher: its change arrives at a secure subscriber.
    "$sub" "${common[@]}" "${publisher[@]}" --until-seq 1 --wait-ms $((30000 * factor)) --idle-ms $((20000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --security "$sec" --wait-subscribers 1 --wait-ms $((30000 * factor))
    lift=(pose mug_fig11 1.2174 1.4598 1.05 0 0 -0.40848 0.91277)
    down=(pose mug_fig11 1.2174 1.4598 0.75 0 0 -0.40848 0.91277)
    "$pub" "${common[@]}" "${publisher[@]}" --wait-ms $((30000 * factor)) "${lift[@]}" 2>"$tmp/pub.err" \
      || fail "authorised publisher"
    wait "$sub_pid" || fail "secure subscriber"
    grep -q '"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' "$tmp/sub.out" \
      || fail "the authorised publisher's change did not arrive"
    grep -q '"seq": 1, "applied": 1, "rejected": 0' "$tmp/sub.err" || fail "Status is not seq 1, applied 1"
    # Its queries are answered; the intruder may not ask.
    "$qry" "${common[@]}" "${publisher[@]}" --timeout-ms $((20000 * factor)) --why 'Office(room_2)' \
      >"$tmp/why.out" 2>"$tmp/why.err" || fail "secure query: $(cat "$tmp/why.err")"
    [[ -s "$tmp/why.out" ]] || fail "secure query: no answer"
    rc=0; "$qry" "${common[@]}" "${intruder[@]}" --timeout-ms $((5000 * factor)) --why 'Office(room_2)' \
      >/dev/null 2>"$tmp/intruder_q.out" || rc=$?
    [[ $rc -ne 0 ]] || fail "the intruder's query was answered"
    # The intruder (same CA, read-only permissions): its writers are refused
    # or never matched, on semap's topics and on rt/tf.
    rc=0; "$pub" "${common[@]}" "${intruder[@]}" --wait-ms $((5000 * factor)) "${down[@]}" 2>"$tmp/intruder.out" || rc=$?
    [[ $rc -ne 0 ]] || fail "the intruder's pose was accepted by its participant"
    rc=0; "$pub" "${intruder[@]}" --wait-ms $((5000 * factor)) tf map mug_fig11 1.2174 1.4598 0.75 0 0 -0.40848 0.91277 \
      2>"$tmp/intruder_tf.out" || rc=$?
    [[ $rc -ne 0 ]] || fail "the intruder's rt/tf writer was matched"
    # An intruder whose own participant does not check write access (a
    # governance without it, signed by the same CA: what a patched library
    # would do) creates its writers; semapd does not match them.
    lax="$tmp/lax"
    cp -r "$sec" "$lax"
    sed 's|<enable_write_access_control>true|<enable_write_access_control>false|' \
      "$sec/governance.xml" >"$lax/governance.xml"
    openssl smime -sign -text -in "$lax/governance.xml" -out "$lax/governance.p7s" \
      -signer "$sec/permissions_ca.pem" -inkey "$sec/ca_key.pem" || fail "signing the lax governance"
    rc=0; "$pub" "${common[@]}" --security "$lax" --identity intruder --wait-ms $((5000 * factor)) "${down[@]}" \
      2>"$tmp/lax.out" || rc=$?
    [[ $rc -ne 0 ]] && grep -q "semapd not found" "$tmp/lax.out" \
      || fail "the lax intruder: exit $rc, $(cat "$tmp/lax.out")"
    grep -q "match_remote_writer .* security_attributes mismatch" "$tmp/semapd.err" \
      || fail "semapd did not refuse the lax intruder's writers"
    # A publisher without security is not matched either.
    rc=0; "$pub" "${common[@]}" --wait-ms $((5000 * factor)) "${down[@]}" 2>"$tmp/plain.out" || rc=$?
    [[ $rc -ne 0 ]] && grep -q "semapd not found" "$tmp/plain.out" || fail "a plain publisher: exit $rc, $(cat "$tmp/plain.out")"
    rc=0; "$pub" --wait-ms $((5000 * factor)) tf map mug_fig11 1.2174 1.4598 0.75 0 0 -0.40848 0.91277 2>"$tmp/plain_tf.out" || rc=$?
    [[ $rc -ne 0 ]] || fail "a plain rt/tf writer was matched"
    sleep 1  # anything that reached semapd is taken by now
    # Nothing applied: the intruder itself may read the Status (so it was
    # authenticated and matched for reading), a plain subscriber gets none.
    read -r seq applied rejected < <(status "${intruder[@]}")
    [[ -n "$seq" ]] || fail "the intruder could not read the Status (authentication failed?)"
    [[ "$seq" -eq 1 && "$applied" -eq 1 && "$rejected" -eq 0 ]] \
      || fail "after the intruder and the plain publisher: seq $seq applied $applied rejected $rejected"
    [[ -z "$(status)" ]] || fail "a subscriber without security read the Status"
    stop_daemon
    grep -q "semapd: stopped: seq 1, 1 samples, 0 coalesced, 1 applied, 0 rejected" "$tmp/semapd.err" \
      || fail "semapd took samples besides the authorised one: $(grep stopped "$tmp/semapd.err")"
    echo "security: authorised publisher applied (seq 1); intruder ($(grep -o 'semap-dds-pub: .*' "$tmp/intruder.out" | head -1); unchecked: not matched by semapd) and plain publisher ($(grep -o 'semapd not found' "$tmp/plain.out")) moved nothing; semapd took 1 sample"
    ;;
  rviz)
    # What rviz2 receives on rt/semap/markers, read as raw CDR (a ROS 2
    # node's bytes) and decoded from ROS's own .msg files (ros_cdr.py):
    # every instance's box, the facts of one spec as lines, a moved mug.
    spec=mug_near_office_chair
    nfacts=$("$cli" ground "$scene" | grep -c "\"rel\":\"$spec\"")
    [[ $nfacts -gt 0 ]] || fail "no $spec facts to draw"
    "$probe" --topic rt/semap/markers --type MarkerArray --duration-ms $((8000 * factor)) \
      >"$tmp/markers.out" 2>"$tmp/probe.err" &
    probe_pid=$!
    start_daemon --markers --marker-spec "$spec" --markers-full-period-ms 500 --viz-period-ms 20
    for ((i = 0; i < 100 * factor; ++i)); do
      [[ $(grep -vc '^#' "$tmp/markers.out") -gt 0 ]] && break
      sleep 0.1
    done
    [[ $(grep -vc '^#' "$tmp/markers.out") -gt 0 ]] || fail "no markers"
    # Yaw 0.5 about z: quat (0, 0, sin 0.25, cos 0.25).
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) pose mug_fig11 1.5 1.25 0.75 \
      0 0 0.24740395925452294 0.9689124217106447 2>"$tmp/pub.err" || fail "publisher"
    wait "$probe_pid" || fail "probe"
    stop_daemon
    /usr/bin/python3 "$src/tests/dds/check_markers.py" "$src/tests/data/ros2_msgs" "$scene" \
      "$tmp/markers.out" mug_fig11 1.5 1.25 0.75 0.5 "$spec" "$nfacts" 2>"$tmp/check.err" \
      || fail "markers"
    grep -q "semapd: stopped: seq 1, 1 samples" "$tmp/semapd.err" || fail "the pose was not applied"
    # Bad viewing options: one clear line, and semapd does not serve.
    bad_start() {  # bad_start WHAT ARGS...
      local what=$1 rc=0
      shift
      "$semapd" "$scene" "${common[@]}" --no-ros "$@" >/dev/null 2>"$tmp/bad.err" || rc=$?
      [[ $rc -ne 0 ]] || fail "semapd $* started"
      [[ $(wc -l <"$tmp/bad.err") -eq 1 ]] && grep -q -- "$what" "$tmp/bad.err" \
        || fail "semapd $*: $(cat "$tmp/bad.err")"
      grep -q "serving" "$tmp/bad.err" && fail "semapd $* served"
      return 0
    }
    bad_start "no relation spec named 'nosuch'" --marker-spec nosuch
    bad_start "resolution" --navmap --map-resolution -1
    bad_start "Person" --navmap --map-pad Person
    bad_start "nonsense" --http nonsense
    ;;
  navmap)
    # The live navigation map as nav2 receives it: rt/map (a late
    # transient-local subscriber) equal to `semap navmap`'s file, and the
    # rt/map_updates of a move applied to it equal to the file after the move.
    scene="$src/examples/navmap/navmap.yaml"
    head -1 "$src/examples/navmap/walk.jsonl" >"$tmp/move.jsonl"
    "$cli" navmap "$scene" --pad Person=0.3 --out "$tmp/before" >/dev/null 2>"$tmp/nm.err" || fail "semap navmap"
    "$cli" navmap "$scene" "$tmp/move.jsonl" --pad Person=0.3 --out "$tmp/after" >/dev/null 2>"$tmp/nm2.err" || fail "semap navmap after"
    start_daemon --no-ros --navmap --map-pad Person=0.3 --viz-period-ms 20 --map-period-ms 200 --http 0
    "$probe" --topic rt/map --type OccupancyGrid --transient-local --count 1 --wait-ms $((20000 * factor)) \
      >"$tmp/grid.out" 2>"$tmp/probe1.err" || fail "no rt/map"
    "$probe" --topic rt/map_updates --type OccupancyGridUpdate --duration-ms $((4000 * factor)) \
      >"$tmp/updates.out" 2>"$tmp/probe2.err" &
    probe_pid=$!
    sleep 1  # the update subscriber is matched
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$tmp/move.jsonl" 2>"$tmp/pub.err" || fail "publisher"
    wait "$probe_pid" || fail "no rt/map_updates"
    "$probe" --topic rt/map --type OccupancyGrid --transient-local --count 1 --wait-ms $((20000 * factor)) \
      >"$tmp/late.out" 2>"$tmp/probe3.err" || fail "no rt/map after the move"
    # The web view's overlay is the same live grid.
    url=$(grep -o 'web view on http://[^ ]*' "$tmp/semapd.err" | sed 's/web view on //')
    [[ -n $url ]] || fail "no web view"
    /usr/bin/python3 - "$url" "$tmp/after/map_ground.pgm" "$src/tests/maps" <<'PY' || fail "the web overlay"
import json, sys, urllib.request
sys.path.insert(0, sys.argv[3])
import check_map_server
grid = json.load(urllib.request.urlopen(sys.argv[1] + "navmap.json", timeout=10))
cells = []
for value, count in zip(grid["rle"][0::2], grid["rle"][1::2]):
    cells += [value] * count
width, height, _, body = check_map_server.read_pgm(sys.argv[2])
pixel = {0: 100, 254: 0, 205: -1}
want = [pixel[body[(height - 1 - r) * width + c]] for r in range(height) for c in range(width)]
assert (grid["width"], grid["height"]) == (width, height), (grid["width"], grid["height"])
assert cells == want, "the overlay differs from semap navmap after the move"
PY
    stop_daemon
    /usr/bin/python3 "$src/tests/dds/check_navmap.py" "$src/tests/data/ros2_msgs" "$tmp/grid.out" \
      "$tmp/updates.out" "$tmp/late.out" "$tmp/before/map_ground.pgm" "$tmp/after/map_ground.pgm" \
      2>"$tmp/check.err" || fail "navmap"
    grep -q "semapd: stopped: seq 1, 1 samples" "$tmp/semapd.err" || fail "the move was not applied"
    ;;
  farm)
    scene="$src/examples/agriculture/farm.yaml"
    campaign="$src/examples/agriculture/campaign.jsonl"
    "$cli" replay "$scene" "$campaign" >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "semap replay"
    steps=$(grep -c '"commit": true' "$campaign")
    [[ $steps -gt 150 ]] || fail "campaign too short ($steps steps)"
    "$sub" "${common[@]}" --until-seq "$steps" --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms $((20000 * factor))
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$campaign" 2>"$tmp/pub.err" || fail "publisher"
    wait "$sub_pid" || fail "subscriber"
    diff "$tmp/ref.out" "$tmp/sub.out" >"$tmp/diff.err" || fail "change streams differ"
    for want in '"seq":124,"op":"+","rel":"positionedForOverloading","subject":"trailer"' \
                '"seq":153,"op":"-","rel":"positionedForOverloading","subject":"trailer"' \
                '"seq":189,"op":"+","rel":"atSilo","subject":"trailer","object":"silo_1"'; do
      grep -qF "$want" "$tmp/sub.out" || fail "no $want"
    done
    "$sub" "${common[@]}" --wait-ms $((10000 * factor)) --facts >"$tmp/facts1.out" 2>"$tmp/facts1.err" || fail "fact subscriber"
    # Bad fixes, one batch each: refused, and the facts stay as they are.
    {
      echo '{"gnss": {"frame": "harvester", "lat": 95, "lon": 8.05, "alt": 60, "heading": 0}}'
      echo '{"gnss": {"frame": "no_such_machine", "lat": 52.28, "lon": 8.05, "alt": 60, "heading": 0}}'
      echo '{"gnss": {"frame": "tractor", "lat": 52.28, "lon": 8.05, "alt": 2e7, "heading": 0}}'
    } >"$tmp/bad.jsonl"
    "$sub" "${common[@]}" --until-seq "$steps" --until-rejected 3 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub2.out" 2>"$tmp/sub2.err" &
    sub_pid=$!
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) replay "$tmp/bad.jsonl" 2>"$tmp/pub2.err" || fail "bad publisher"
    wait "$sub_pid" || fail "subscriber of the bad fixes"
    grep -q '"rejected": 3' "$tmp/sub2.err" || fail "Status does not count 3 rejected"
    for what in 'GnssFix "harvester".*lat' 'GnssFix "no_such_machine"' 'GnssFix "tractor".*alt'; do
      grep -qi "$what" "$tmp/semapd.err" || fail "semapd stderr does not name $what"
    done
    "$sub" "${common[@]}" --wait-ms $((10000 * factor)) --facts >"$tmp/facts2.out" 2>"$tmp/facts2.err" || fail "fact subscriber after"
    [[ $(wc -l <"$tmp/facts1.out") -gt 5 ]] || fail "too few facts"
    diff "$tmp/facts1.out" "$tmp/facts2.out" >"$tmp/diff2.err" || fail "bad fixes changed facts"
    stop_daemon
    grep -q "semapd: stopped: seq $steps, $((steps + 3)) samples" "$tmp/semapd.err" || fail "samples not all taken"
    echo "farm: $(wc -l <"$tmp/sub.out") change lines identical to semap replay; 3 bad fixes rejected"
    ;;
  navsat)
    scene="$src/examples/agriculture/farm.yaml"
    lat=52.2838356150 lon=8.0504513253  # in field_1 (the campaign at t 130)
    echo "{\"gnss\": {\"frame\": \"tractor\", \"lat\": $lat, \"lon\": $lon, \"alt\": 60.0}}" >"$tmp/fix.jsonl"
    "$ref" "$scene" "$tmp/fix.jsonl" --facts >"$tmp/ref.out" 2>"$tmp/ref.err" || fail "reference"
    grep -q '"rel":"inField","subject":"tractor","object":"field_1"' "$tmp/ref.out" || fail "the reference fix is not in the field"
    "$probe" --topic rt/fix --type NavSatFix --count 3 --wait-ms $((20000 * factor)) \
      >"$tmp/fix.out" 2>"$tmp/probe.err" &
    probe_pid=$!
    "$sub" "${common[@]}" --until-seq 1 --wait-ms $((20000 * factor)) --idle-ms $((15000 * factor)) \
      >"$tmp/sub.out" 2>"$tmp/sub.err" &
    sub_pid=$!
    start_daemon --wait-subscribers 1 --wait-ms $((20000 * factor))
    # Once semapd serves (its best-effort rt/fix reader then knows a new
    # writer within the publisher's pause), to both readers of rt/fix:
    # semapd's and the probe's.
    for _ in $(seq 200); do grep -q "semapd: serving" "$tmp/semapd.err" && break; sleep 0.1; done
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) navsat-fix tractor 52.2836 8.0503 60 --status -1 --subscribers 2 \
      2>"$tmp/pub1.err" || fail "publisher (no fix)"
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) navsat-fix /no_such_machine "$lat" "$lon" 60 --subscribers 2 \
      2>"$tmp/pub2.err" || fail "publisher (unknown frame)"
    "$pub" "${common[@]}" --wait-ms $((10000 * factor)) navsat-fix /tractor "$lat" "$lon" nan --status 2 --subscribers 2 \
      2>"$tmp/pub3.err" || fail "publisher"
    wait "$sub_pid" || fail "subscriber"
    wait "$probe_pid" || fail "no NavSatFix on rt/fix"
    "$sub" "${common[@]}" --wait-ms $((10000 * factor)) --facts >"$tmp/facts.out" 2>"$tmp/facts.err" || fail "fact subscriber"
    diff "$tmp/ref.out" "$tmp/facts.out" >"$tmp/diff.err" || fail "facts differ from the gnss line's"
    grep -q '"seq":1,"op":"+","rel":"inField","subject":"tractor","object":"field_1"' "$tmp/sub.out" \
      || fail "the tractor did not enter the field"
    stop_daemon
    grep -q "semapd: stopped: seq 1, 3 samples, 0 coalesced, 1 applied, 0 rejected, 2 ignored" "$tmp/semapd.err" \
      || fail "not 1 applied and 2 ignored: $(grep stopped "$tmp/semapd.err")"
    /usr/bin/python3 - "$src/tests/dds" "$src/tests/data/ros2_msgs" "$tmp/fix.out" "$lat" "$lon" <<'PY' \
      2>"$tmp/check.err" || fail "rt/fix as ROS decodes it"
import math, sys
sys.path.insert(0, sys.argv[1])
import ros_cdr
defs = ros_cdr.Definitions(sys.argv[2])
lines = [l.strip() for l in open(sys.argv[3]) if l.strip()]
header = dict(kv.split('=', 1) for kv in lines[0][2:].split())
assert header['type'] == 'sensor_msgs::msg::dds_::NavSatFix_', header
fixes = [ros_cdr.decode(defs, 'sensor_msgs/NavSatFix', bytes.fromhex(l)) for l in lines[1:]]
assert len(fixes) == 3, len(fixes)
assert [f['header']['frame_id'] for f in fixes] == ['tractor', '/no_such_machine', '/tractor']
assert [f['status']['status'] for f in fixes] == [-1, 0, 2]
last = fixes[2]
assert last['latitude'] == float(sys.argv[4]) and last['longitude'] == float(sys.argv[5]), last
assert math.isnan(last['altitude']) and fixes[1]['altitude'] == 60.0
assert last['status']['service'] == 1 and last['position_covariance_type'] == 0
assert last['position_covariance'] == [0.0] * 9
PY
    echo "navsat: a NavSatFix moved the tractor as the gnss line does; 2 ignored"
    ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
