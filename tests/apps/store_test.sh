#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Behaviour tests of the store through the `semap` program, with real
# processes, one ctest per case:
#   store_test.sh CASE
# with SEMAP, SRC, WORK and PYTHON in the environment (see cli_test.sh).
#   replay      replay --store prints what replay prints; `semap facts`
#               reopens the store to the facts the change stream adds up to
#   history     the three questions of the README: when was a mug last on
#               a table, what was in a room at t, how long a mug was there
#   refused     an existing store, a missing file, a text file, another
#               schema version: exit 2, one line, nothing changed
#   crash       SEMAP_CRASH_KILLS (default 50) SIGKILLs of `semap replay
#               --store`, at random moments and at each point of the batch
#               path (transaction open, rows written, committed but not
#               printed, inside a snapshot): each reopened store holds
#               exactly the first N batches, N at least the last one
#               printed, and its facts equal a plain replay of those N
#   disk_full   on a 1 MiB tmpfs (a private mount namespace; or, where
#               mounting is not allowed, --store-max-bytes), the batch that
#               does not fit is refused and reported, the run goes on, and
#               the store reopens to exactly the batches acknowledged
set -u

SCENE="$SRC/tests/data/store/two_rooms.yaml"

fail() {
  echo "FAIL: $*" >&2
  for f in out err; do
    if [[ -f "$WORK/$f" ]]; then echo "--- $f:" >&2; head -c 2000 "$WORK/$f" >&2; fi
  done
  exit 1
}

# stream N FILE [SEED]: N update lines (each its own batch), mugs moving
# between the tables, the rooms' floors and each other, t = 1000 + k / 2.
stream() {
  "$PYTHON" - "$1" "$2" "${3:-1}" <<'PY'
import json, random, sys
n, path, seed = int(sys.argv[1]), sys.argv[2], int(sys.argv[3])
rng = random.Random(seed)
spots = [(2, 2, 0.75), (2.4, 2.2, 0.75), (7, 2, 0.75), (7.3, 1.9, 0.75),
         (1, 1, 0), (3, 3, 0), (6, 1, 0), (8, 3, 0)]
with open(path, "w") as out:
    for k in range(1, n + 1):
        x, y, z = rng.choice(spots)
        x += rng.choice([0, 0.03, 0.06, 0.12, 0.2])
        line = {"pose": {"frame": "mug_%d" % rng.randint(1, 4),
                         "xyz": [x, y, z], "quat": [0, 0, 0, 1]},
                "t": 1000 + k / 2}
        out.write(json.dumps(line) + "\n")
PY
}

# facts_of_stream FILE: the facts a change stream adds up to, one
# "rel subject object" a line, sorted.
facts_of_stream() {
  "$PYTHON" - "$1" <<'PY'
import json, sys
cur = set()
for line in open(sys.argv[1]):
    j = json.loads(line)
    k = (j["rel"], j["subject"], j.get("object", ""))
    if j["op"] == "-":
        cur.remove(k)
    else:
        cur.add(k)
for k in sorted(cur):
    print(" ".join(k))
PY
}

# facts_of_store STORE: the same, of the map the store reopens to; also
# writes the seq into $WORK/seq.
facts_of_store() {
  "$SEMAP" facts "$1" --quiet >"$WORK/facts.jsonl" 2>"$WORK/facts.err" ||
    fail "semap facts $1 failed: $(cat "$WORK/facts.err")"
  "$PYTHON" - "$WORK/facts.jsonl" "$WORK/seq" <<'PY'
import json, sys
seqs, keys = set(), []
for line in open(sys.argv[1]):
    j = json.loads(line)
    seqs.add(j["seq"])
    keys.append((j["rel"], j["subject"], j.get("object", "")))
assert len(seqs) == 1, seqs
open(sys.argv[2], "w").write(str(seqs.pop()))
for k in sorted(keys):
    print(" ".join(k))
PY
}

# max_seq FILE: the largest seq of the complete lines of a change stream.
max_seq() {
  "$PYTHON" - "$1" <<'PY'
import json, sys
best = 0
for line in open(sys.argv[1], errors="replace"):
    try:
        best = max(best, json.loads(line)["seq"])
    except Exception:
        pass  # the torn last line of a killed process
print(best)
PY
}

case_replay() {
  stream 80 "$WORK/u.jsonl"
  "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet >"$WORK/plain" 2>"$WORK/err" || fail "plain replay"
  "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet --store "$WORK/s.semap" \
    --snapshot-batches 7 >"$WORK/out" 2>"$WORK/err" || fail "replay --store"
  cmp -s "$WORK/plain" "$WORK/out" || fail "replay --store printed other changes than replay"
  [[ ! -s "$WORK/err" ]] || fail "replay --store wrote to stderr"
  facts_of_stream "$WORK/plain" >"$WORK/want"
  facts_of_store "$WORK/s.semap" >"$WORK/got"
  [[ $(cat "$WORK/seq") == 80 ]] || fail "reopened at seq $(cat "$WORK/seq"), want 80"
  [[ $(wc -l <"$WORK/want") -gt 10 ]] || fail "too few facts to compare"
  diff "$WORK/want" "$WORK/got" >&2 || fail "the reopened facts differ from the change stream's"
}

case_history() {
  # mug_1: on table_a from the scene, onto the floor of room_b at t=1001,
  # back on table_a at t=1002, into room_b's floor for good at t=1003.
  cat >"$WORK/u.jsonl" <<'JSON'
{"pose": {"frame": "mug_1", "xyz": [6, 1, 0], "quat": [0, 0, 0, 1]}, "t": 1001}
{"pose": {"frame": "mug_1", "xyz": [2, 2, 0.75], "quat": [0, 0, 0, 1]}, "t": 1002}
{"pose": {"frame": "mug_1", "xyz": [6, 1, 0], "quat": [0, 0, 0, 1]}, "t": 1003}
{"pose": {"frame": "mug_2", "xyz": [8, 3, 0], "quat": [0, 0, 0, 1]}, "t": 1010}
JSON
  "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet --store "$WORK/s.semap" >/dev/null 2>"$WORK/err" ||
    fail "replay --store"
  # When was mug_1 last on table_a? From batch 2 (t 1002) to batch 3 (t 1003).
  "$SEMAP" history "$WORK/s.semap" --rel on_table --subject mug_1 --object table_a \
    --last --json >"$WORK/out" 2>"$WORK/err" || fail "history --last"
  "$PYTHON" - "$WORK/out" <<'PY' || fail "last interval of on_table(mug_1, table_a)"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
assert len(rows) == 1, rows
r = rows[0]
assert (r["from_seq"], r["to_seq"], r["t_from"], r["t_to"], r["duration"]) == (2, 3, 1002, 1003, 1), r
PY
  # What was in room_b at t = 1005? mug_1 (since 1003), mug_3, table_b.
  "$SEMAP" history "$WORK/s.semap" --rel in_room --object room_b --at 1005 --json \
    >"$WORK/out" 2>"$WORK/err" || fail "history --at"
  got=$("$PYTHON" -c 'import json,sys; print(" ".join(sorted(json.loads(l)["subject"] for l in open(sys.argv[1]))))' "$WORK/out")
  [[ $got == "mug_1 mug_3 table_b" ]] || fail "in room_b at 1005: got '$got'"
  # How long was mug_1 in room_b? 1001-1002, then 1003 until the last batch (1010): 8 s.
  "$SEMAP" history "$WORK/s.semap" --rel in_room --subject mug_1 --object room_b \
    >"$WORK/out" 2>"$WORK/err" || fail "history text"
  grep -q '^2 intervals, 8 s in all (store at seq 4)$' "$WORK/out" || fail "total time in room_b"
  grep -q '^in_room(mug_1, room_b): from seq 3 (t 1003) to now, 7 s$' "$WORK/out" || fail "open interval line"
}

# expect_refused NEEDLE CMD...: exit 2, one stderr line containing NEEDLE.
expect_refused() {
  local needle=$1
  shift
  "$@" >"$WORK/out" 2>"$WORK/err"
  local rc=$?
  [[ $rc -eq 2 ]] || fail "$* exited $rc, want 2"
  [[ $(wc -l <"$WORK/err") -eq 1 ]] || fail "$*: want one line on stderr"
  grep -qF -- "$needle" "$WORK/err" || fail "$*: message lacks '$needle'"
}

case_refused() {
  stream 5 "$WORK/u.jsonl"
  "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet --store "$WORK/s.semap" >/dev/null 2>&1 || fail "replay --store"
  cp "$WORK/s.semap" "$WORK/before"
  expect_refused "exists" "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet --store "$WORK/s.semap"
  cmp -s "$WORK/s.semap" "$WORK/before" || fail "a refused create changed the store"
  expect_refused "no such file" "$SEMAP" facts "$WORK/missing.semap"
  echo "just text" >"$WORK/text.semap"
  expect_refused "not a semap store" "$SEMAP" facts "$WORK/text.semap"
  cp "$WORK/s.semap" "$WORK/v9.semap"
  "$PYTHON" -c 'import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); c.execute("PRAGMA user_version=9"); c.commit()' "$WORK/v9.semap"
  expect_refused "schema version 9" "$SEMAP" facts "$WORK/v9.semap"
  expect_refused "schema version 9" "$SEMAP" history "$WORK/v9.semap"
  # The scene file moved away does not matter: the store holds its text.
  cp "$SCENE" "$WORK/scene.yaml"
  "$SEMAP" replay "$WORK/scene.yaml" "$WORK/u.jsonl" --quiet --store "$WORK/t.semap" >/dev/null 2>&1 || fail "replay"
  rm "$WORK/scene.yaml"
  "$SEMAP" facts "$WORK/t.semap" --quiet >/dev/null 2>"$WORK/err" || fail "reopen without the scene file"
}

# One kill: run replay --store with `crash` in the environment (a
# SEMAP_STORE_CRASH_AT value, or empty for a kill after `delay` seconds),
# then check the store against a plain replay of what it holds.
kill_once() {
  local crash=$1 delay=$2
  rm -f "$WORK"/k.semap*
  if [[ -n $crash ]]; then
    SEMAP_STORE_CRASH_AT=$crash "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet \
      --store "$WORK/k.semap" --snapshot-batches 9 >"$WORK/printed" 2>"$WORK/err"
  else
    "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet --store "$WORK/k.semap" \
      --snapshot-batches 9 >"$WORK/printed" 2>"$WORK/err" &
    local pid=$!
    sleep "$delay"
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  fi
  [[ -f "$WORK/k.semap" ]] || return 1  # killed before the store existed
  local printed
  printed=$(max_seq "$WORK/printed")
  facts_of_store "$WORK/k.semap" >"$WORK/got"
  local n
  n=$(cat "$WORK/seq")
  [[ $n -ge $printed ]] || fail "kill ($crash $delay): store at seq $n, but seq $printed was printed"
  head -n "$n" "$WORK/u.jsonl" >"$WORK/prefix.jsonl"
  "$SEMAP" replay "$SCENE" "$WORK/prefix.jsonl" --quiet >"$WORK/ref" 2>/dev/null || fail "reference replay"
  facts_of_stream "$WORK/ref" >"$WORK/want"
  diff -q "$WORK/want" "$WORK/got" >/dev/null ||
    fail "kill ($crash $delay): the store at seq $n differs from a replay of its first $n batches"
  echo "$n"
}

case_crash() {
  local kills=${SEMAP_CRASH_KILLS:-50}
  stream 400 "$WORK/u.jsonl" 3
  # How long a whole run takes, to spread the timed kills over it.
  local start end
  start=$(date +%s%N)
  "$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet --store "$WORK/full.semap" \
    --snapshot-batches 9 >/dev/null 2>&1 || fail "an uninterrupted run"
  end=$(date +%s%N)
  local run_ms=$(((end - start) / 1000000))
  local points=(begin history committed snapshot)
  local done=0 exact=0 i
  RANDOM=7
  for ((i = 0; i < kills; ++i)); do
    local crash="" delay=0 want=""
    if ((i % 2 == 0)); then
      local point=${points[$(((i / 2) % 4))]}
      local k=$((1 + RANDOM % 300))
      [[ $point == snapshot ]] && k=$((1 + RANDOM % 30))
      crash="$point:$k"
      case $point in
        begin | history) want=$((k - 1)) ;;
        committed) want=$k ;;
      esac
    else
      delay=$(awk -v r=$RANDOM -v ms="$run_ms" 'BEGIN { printf "%.3f", (r / 32768) * ms / 1000 }')
    fi
    local n
    n=$(kill_once "$crash" "$delay") || continue
    if [[ -n $want && $n != "$want" ]]; then
      fail "crash at $crash: the store holds $n batches, want $want"
    fi
    [[ -n $want ]] && exact=$((exact + 1))
    done=$((done + 1))
  done
  echo "crash: $done of $kills kills checked ($exact at exact points), run ${run_ms} ms"
  [[ $done -ge $((kills * 8 / 10)) ]] || fail "only $done of $kills kills left a store to check"
  [[ $exact -ge $((kills * 3 / 8)) ]] || fail "only $exact kills at exact points"
}

case_disk_full() {
  stream 3000 "$WORK/u.jsonl" 5
  mkdir -p "$WORK/mnt"
  local how="tmpfs"
  local run=("$SEMAP" replay "$SCENE" "$WORK/u.jsonl" --quiet --store "$WORK/mnt/s.semap"
    --snapshot-batches 0 --snapshot-seconds 0)
  if unshare -m true 2>/dev/null; then
    unshare -m bash -c 'mount -t tmpfs -o size=1m tmpfs "$1" && shift && "$@"; rc=$?; cp "$0"/s.semap* "$0"/.. 2>/dev/null; exit $rc' \
      "$WORK/mnt" "$WORK/mnt" "${run[@]}" >"$WORK/out" 2>"$WORK/err"
  else
    how="--store-max-bytes"
    "${run[@]}" --store-max-bytes 1048576 >"$WORK/out" 2>"$WORK/err"
    cp "$WORK"/mnt/s.semap* "$WORK"/
  fi
  local rc=$?
  [[ $rc -eq 2 ]] || fail "($how) replay exited $rc, want 2 (batches refused)"
  grep -q 'rejected: update line [0-9]*: store .* batch [0-9]* was not recorded' "$WORK/err" ||
    fail "($how) no refusal reported"
  local refused accepted
  refused=$(grep -c 'was not recorded' "$WORK/err")
  accepted=$(max_seq "$WORK/out")
  facts_of_store "$WORK/s.semap" >"$WORK/got"
  local n
  n=$(cat "$WORK/seq")
  [[ $n -ge $accepted && $n -gt 0 ]] || fail "($how) store at seq $n, behind what was printed ($accepted)"
  # What it holds is exactly the accepted batches: the stream without the
  # lines whose batches were refused.
  grep -o 'rejected: update line [0-9]*' "$WORK/err" | grep -o '[0-9]*$' >"$WORK/refused"
  [[ $(wc -l <"$WORK/refused") -eq $refused ]] || fail "($how) a refusal does not name its line"
  "$PYTHON" - "$WORK/u.jsonl" "$WORK/refused" "$WORK/accepted.jsonl" <<'PY'
import sys
refused = {int(x) for x in open(sys.argv[2])}
with open(sys.argv[3], "w") as out:
    for k, line in enumerate(open(sys.argv[1]), 1):
        if k not in refused:
            out.write(line)
PY
  [[ $(wc -l <"$WORK/accepted.jsonl") -eq $n ]] || fail "($how) store at seq $n, $(wc -l <"$WORK/accepted.jsonl") lines accepted"
  "$SEMAP" replay "$SCENE" "$WORK/accepted.jsonl" --quiet >"$WORK/ref" 2>/dev/null || fail "reference replay"
  facts_of_stream "$WORK/ref" >"$WORK/want"
  diff -q "$WORK/want" "$WORK/got" >/dev/null || fail "($how) the store differs from a replay of its $n batches"
  echo "disk_full ($how): $refused batches refused, store at seq $(cat "$WORK/seq")"
}

[[ -n "${WORK:-}" ]] || { echo "WORK is not set" >&2; exit 2; }
rm -rf "$WORK"
mkdir -p "$WORK"
"case_$1"
