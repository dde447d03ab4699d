#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Before and after in one run: builds the bench programs of an older
# revision in a worktree of its own, then runs each benchmark filter on the
# old build and on this checkout's build back to back (so both see the same
# machine load), and prints one table: time before, after, and the ratio,
# with the counters both report.
#
#   scripts/bench-compare.sh REV [PROGRAM:FILTER ...]
#
# PROGRAM is a bench program without its semap_ prefix and _bench suffix
# (engine, query, load, ...); FILTER a --benchmark_filter regex. Without
# pairs, the rows of bench/README.md's scaling summary are run.
# Environment: SEMAP_BUILD_DIR (this checkout's bench build, default
# build-bench), SEMAP_COMPARE_DIR (the old revision's worktree, default
# /tmp/semap-bench-REV), SEMAP_JOBS (default 2), SEMAP_BENCH_MIN_TIME
# (default 0.5). JSON of every run goes to $SEMAP_BUILD_DIR/bench-compare/.
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
if [[ $# -lt 1 ]]; then
  sed -n '3,17p' "$0"
  exit 2
fi
rev=$(git rev-parse --short "$1")
shift
pairs=("$@")
if ((${#pairs[@]} == 0)); then
  pairs=(
    'engine:BM_(FullGrounding|BruteAllSpecs)/n:300/'
    'engine:BM_Move/n:300/mover:(mug|chair)$'
    'engine:BM_InsertRemove/n:300/mug$'
    'engine:BM_FullGrounding/n:(1000|10000|100000)/'
    'load:BM_Load/distinct:1$'
    'query:BM_Query/(t4_room_fp2d_all_fp2d|t4_all_aabb3d_all_aabb3d|chair_mug_dist_body)$'
  )
fi
jobs="${SEMAP_JOBS:-2}"
min_time="${SEMAP_BENCH_MIN_TIME:-0.5}"
new_build="${SEMAP_BUILD_DIR:-build-bench}"
old_src="${SEMAP_COMPARE_DIR:-/tmp/semap-bench-$rev}"
out="$new_build/bench-compare"
mkdir -p "$out"

programs=()
for p in "${pairs[@]}"; do programs+=("semap_${p%%:*}_bench"); done
mapfile -t programs < <(printf '%s\n' "${programs[@]}" | sort -u)

build() {  # build SRC BUILD_DIR [cmake args...]
  cmake -S "$1" -B "$2" -DCMAKE_BUILD_TYPE=Release -DSEMAP_BUILD_BENCH=ON \
    "${@:3}" >/dev/null
  local prog
  for prog in "${programs[@]}"; do  # a program the old revision lacks is skipped
    cmake --build "$2" -j "$jobs" --target "$prog" >/dev/null 2>&1 ||
      echo "bench-compare: no $prog in $2" >&2
  done
}
if [[ ! -d "$old_src" ]]; then
  git worktree add --detach "$old_src" "$rev" >/dev/null
fi
echo "bench-compare: building $rev in $old_src/build and this checkout in $new_build" >&2
build "$old_src" "$old_src/build" -DSEMAP_BUILD_DDS=OFF
build "$root" "$new_build"

i=0
for p in "${pairs[@]}"; do
  prog="semap_${p%%:*}_bench"
  filter="${p#*:}"
  for side in before after; do
    bin="$old_src/build/bench/$prog"
    [[ $side == after ]] && bin="$new_build/bench/$prog"
    if [[ ! -x $bin ]]; then
      echo '{"benchmarks": []}' >"$out/$i.$side.json"
      continue
    fi
    bin=$(realpath "$bin")
    echo "bench-compare: $side $prog '$filter'" >&2
    (cd "$(dirname "$bin")" && "$bin" --benchmark_filter="$filter" \
      --benchmark_min_time="$min_time" --benchmark_format=json) \
      >"$out/$i.$side.json"
  done
  i=$((i + 1))
done

python3 - "$out" "$i" "$rev" <<'EOF'
import json, sys
out, n, rev = sys.argv[1], int(sys.argv[2]), sys.argv[3]

def rows(path):
    return {b['name']: b for b in json.load(open(path))['benchmarks']
            if b.get('run_type', 'iteration') == 'iteration'}

def ms(b):
    scale = {'ns': 1e-6, 'us': 1e-3, 'ms': 1.0, 's': 1e3}[b['time_unit']]
    return b['real_time'] * scale

def fmt(v):
    return '%.3g ms' % v if v >= 0.1 else '%.3g µs' % (v * 1e3)

skip = {'name', 'family_index', 'per_family_instance_index', 'run_name',
        'run_type', 'repetitions', 'repetition_index', 'threads', 'iterations',
        'real_time', 'cpu_time', 'time_unit'}
print('| benchmark | %s | now | × | counters (%s → now) |' % (rev, rev))
print('|---|---|---|---|---|')
for k in range(n):
    before, after = rows('%s/%d.before.json' % (out, k)), rows('%s/%d.after.json' % (out, k))
    for name in after:
        if name not in before:
            print('| %s | — | %s | | new |' % (name, fmt(ms(after[name]))))
            continue
        b, a = before[name], after[name]
        ratio = ms(b) / ms(a) if ms(a) > 0 else float('inf')
        counters = ', '.join('%s %.4g → %.4g' % (c, b[c], a[c]) for c in a
                             if c not in skip and c in b and isinstance(a[c], (int, float)))
        print('| %s | %s | %s | %.1f | %s |' % (name, fmt(ms(b)), fmt(ms(a)), ratio, counters))
EOF
