#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs semap-dds-bench against semapd on the office scene, inside a private
# network namespace (scripts/netns.sh): latency (with the ping-pong
# baseline), then throughput without and with coalescing.
# Usage: bench/dds/run_dds_bench.sh [BUILD_DIR] [N_LATENCY] [N_THROUGHPUT]
set -euo pipefail
cd "$(dirname "$0")/../.."
bin="${1:-build-dds}" nl="${2:-2000}" nt="${3:-50000}"
if [[ "${4:-}" != "--inside" ]]; then
  exec scripts/netns.sh "$0" "$bin" "$nl" "$nt" --inside
fi
run() {  # run <semapd args> -- <bench args>
  local dargs=() prefix="semap_bench_$$_$RANDOM/"
  while [[ "$1" != "--" ]]; do dargs+=("$1"); shift; done; shift
  "$bin/apps/semapd" examples/office/office.yaml --topic-prefix "$prefix" \
    "${dargs[@]}" 2>/tmp/semapd_bench.$$.err &
  local pid=$!
  "$bin/bench/dds/semap-dds-bench" --topic-prefix "$prefix" "$@" || true
  kill -TERM "$pid"; wait "$pid" || true
  tail -1 /tmp/semapd_bench.$$.err; rm -f /tmp/semapd_bench.$$.err
}
echo "== latency"; run --no-ros -- --mode latency -n "$nl"
echo "== throughput, no coalescing"; run --no-ros -- --mode throughput -n "$nt"
echo "== throughput, --coalesce-us 200"; run --no-ros --coalesce-us 200 -- --mode throughput -n "$nt"
