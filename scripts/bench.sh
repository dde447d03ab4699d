#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds and runs every benchmark program in bench/ (each bench/*_bench.cpp
# is the target semap_<name>_bench, present and future ones alike), prints
# each program's results table, and keeps the JSON of every run.
#
#   scripts/bench.sh [--postgis] [--min-time S] [--filter REGEX] [--reps N]
#
#   --postgis     afterwards run bench/postgis/run.sh (semap vs PostGIS)
#   --min-time S  --benchmark_min_time in seconds (Debian's benchmark 1.7.1
#                 takes a plain number; default 0.5)
#   --filter RE   --benchmark_filter for every program
#   --reps N      --benchmark_repetitions (reports mean, median, stddev)
#
# Environment: SEMAP_BUILD_DIR (default build-bench), SEMAP_JOBS (default 2),
# SEMAP_BENCH_OUT (JSON directory, default $SEMAP_BUILD_DIR/bench-results).
# A program that fails to build or run is reported and the others still
# run; the exit status is then 1.
set -uo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"

postgis=0
min_time=0.5
filter=""
reps=""
while [ $# -gt 0 ]; do
  case "$1" in
    --postgis) postgis=1 ;;
    --min-time) min_time="$2"; shift ;;
    --filter) filter="$2"; shift ;;
    --reps) reps="$2"; shift ;;
    -h|--help) sed -n '3,17p' "$0"; exit 0 ;;
    *) echo "unknown argument: $1" >&2; exit 2 ;;
  esac
  shift
done

build_dir="${SEMAP_BUILD_DIR:-build-bench}"
out_dir="${SEMAP_BENCH_OUT:-$build_dir/bench-results}"
jobs="${SEMAP_JOBS:-2}"

targets=()
for src in bench/*_bench.cpp; do
  [ -e "$src" ] || continue
  targets+=("semap_$(basename "$src" .cpp)")
done
if [ ${#targets[@]} -eq 0 ]; then
  echo "no bench/*_bench.cpp found" >&2
  exit 2
fi

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DSEMAP_BUILD_BENCH=ON \
  >/dev/null || exit 2
mkdir -p "$out_dir"

status=0
summary=()
for t in "${targets[@]}"; do
  echo "== building $t"
  if ! cmake --build "$build_dir" --target "$t" -j "$jobs" \
       >"$out_dir/$t.build.log" 2>&1; then
    echo "   BUILD FAILED (see $out_dir/$t.build.log)"
    tail -n 5 "$out_dir/$t.build.log" | sed 's/^/   /'
    summary+=("$t: build failed")
    status=1
    continue
  fi
  args=(--benchmark_min_time="$min_time"
        --benchmark_out="$out_dir/$t.json" --benchmark_out_format=json)
  [ -n "$filter" ] && args+=(--benchmark_filter="$filter")
  [ -n "$reps" ] && args+=(--benchmark_repetitions="$reps"
                           --benchmark_report_aggregates_only=true)
  echo "== running $t ${args[*]}"
  echo "   load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
  if "$build_dir/bench/$t" "${args[@]}"; then
    summary+=("$t: ok ($out_dir/$t.json)")
  else
    summary+=("$t: run failed")
    status=1
  fi
done

if [ "$postgis" = 1 ]; then
  echo "== semap vs PostGIS (bench/postgis/run.sh)"
  if SEMAP_BUILD_DIR="$build_dir" "$root/bench/postgis/run.sh"; then
    summary+=("postgis comparison: ok, 0 mismatches")
  else
    summary+=("postgis comparison: mismatches or failure (see above)")
    status=1
  fi
fi

# One compact table over every program: CPU time and the ratio counters.
if command -v python3 >/dev/null; then
  echo
  echo "== results (CPU time per iteration; x_vs_* = baseline / ours)"
  python3 - "$out_dir" "${targets[@]}" <<'PY'
import json, os, sys
out = sys.argv[1]
for t in sys.argv[2:]:
    path = os.path.join(out, t + ".json")
    if not os.path.exists(path):
        continue
    try:
        runs = json.load(open(path)).get("benchmarks", [])
    except ValueError:
        continue  # the filter left nothing to run
    for b in runs:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        ratios = " ".join(f"{k}={v:.3g}" for k, v in sorted(b.items())
                          if k.startswith("x_vs_"))
        print(f"{b['name']:<60} {b['cpu_time']:>12.3f} {b['time_unit']:<3} {ratios}")
PY
fi

echo
echo "== summary ($(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg))"
for s in "${summary[@]}"; do echo "   $s"; done
exit "$status"
