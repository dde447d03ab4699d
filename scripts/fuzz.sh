#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Builds the libFuzzer harnesses of fuzz/ in the sanitizer build (clang-14,
# ASan + UBSan, ./build-asan, scripts/sanitize-env.sh) and runs each for
# SECONDS (default 60) on its corpus: the seeds from the repository's data
# (tests/data, examples/, fuzz/seeds/) plus what earlier runs found
# (build-asan/corpus/<harness>/, kept between runs).
#
#   scripts/fuzz.sh [SECONDS] [HARNESS...]
#
# A crash, leak, timeout (60 s per input: the optimal oriented bounding box
# of CGAL takes seconds per shape under ASan) or sanitizer report stops that
# harness; its input is saved as build-asan/artifacts/<harness>/crash-*
# (or leak-*, timeout-*, oom-*), the others still run, and the exit status
# is 1. Reproduce with: build-asan/fuzz/<harness> <that file>.
# Environment: SEMAP_FUZZ_BUILD_DIR (default build-asan), SEMAP_JOBS
# (default: the number of cores), SEMAP_FUZZ_RUNS=N with SEMAP_FUZZ_SEED=S:
# a bounded run instead (N inputs per harness from libFuzzer seed S, still
# stopped after SECONDS), as CI runs them; it starts the same way on every
# machine, though not bit for bit (coverage of address-ordered code varies).
set -uo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
seconds="${1:-60}"
shift || true
jobs="${SEMAP_JOBS:-$(nproc)}"

all=(fuzz_scene_yaml fuzz_scene_json fuzz_urdf fuzz_mesh_stl fuzz_mesh_obj
     fuzz_mesh_ply fuzz_mesh_off fuzz_mesh_dae fuzz_update_stream
     fuzz_dds_convert)
harnesses=("$@")
[[ ${#harnesses[@]} -eq 0 ]] && harnesses=("${all[@]}")

# The sanitizer build of scripts/sanitize-env.sh (the one scripts/test.sh
# runs the tests in with SEMAP_SANITIZE=1): configured by scripts/setup.sh,
# which installs what is missing, clang with libFuzzer among it. Only the
# harnesses are built here.
source scripts/sanitize-env.sh
build_dir="${SEMAP_FUZZ_BUILD_DIR:-$sanitize_build_dir}"
SEMAP_BUILD_DIR="$build_dir" SEMAP_PACKAGES="${sanitize_packages[*]}" \
  SEMAP_SETUP_CONFIGURE_ONLY=1 scripts/setup.sh "${sanitize_cmake_args[@]}" || exit 2
targets=()
for h in "${harnesses[@]}"; do targets+=(--target "$h"); done
echo "== building ${harnesses[*]} in $build_dir"
if ! cmake --build "$build_dir" -j "$jobs" "${targets[@]}" \
     >"$build_dir/fuzz-build.log" 2>&1; then
  echo "fuzz: build failed (see $build_dir/fuzz-build.log)" >&2
  tail -n 20 "$build_dir/fuzz-build.log" >&2
  exit 2
fi

# Seed directories of a harness (read-only for libFuzzer).
seed_dir() {
  local h=$1 dir="$build_dir/seeds/$1"
  rm -rf "$dir"
  mkdir -p "$dir"
  case "$h" in
    # (examples/office/office.yaml is left out: grounding its 300 objects
    # under the sanitizers takes minutes.)
    fuzz_scene_yaml)
      cp fuzz/fuzz_world.yaml "$dir"/ ;;
    fuzz_scene_json)
      # The YAML seed as JSON (python3-yaml is in scripts/setup.sh).
      for f in fuzz/fuzz_world.yaml; do
        python3 -c 'import json,sys,yaml; json.dump(yaml.safe_load(open(sys.argv[1])), sys.stdout)' \
          "$f" >"$dir/$(basename "$f" .yaml).json"
      done ;;
    fuzz_urdf)
      find tests/data/urdf -name '*.urdf' -exec cp -t "$dir" {} + ;;
    fuzz_mesh_*)
      local ext=${h#fuzz_mesh_}
      find tests/data fuzz/seeds -iname "*.$ext" -size -200k -print0 |
        while IFS= read -r -d '' f; do
          cp "$f" "$dir/$(echo "$f" | tr '/' '_')"
        done ;;
    fuzz_update_stream)
      cp examples/office/carry_mug.jsonl tests/dds/office_stream.jsonl \
        fuzz/seeds/updates/*.jsonl "$dir"/ ;;
    fuzz_dds_convert) ;;  # bytes for FuzzedDataProvider: start empty
  esac
  echo "$dir"
}

status=0
summary=()
for h in "${harnesses[@]}"; do
  bin="$build_dir/fuzz/$h"
  corpus="$build_dir/corpus/$h"
  artifacts="$build_dir/artifacts/$h/"
  mkdir -p "$corpus" "$artifacts"
  seeds=$(seed_dir "$h")
  echo "== $h for ${seconds}s (seeds: $(ls "$seeds" | wc -l), corpus: $(ls "$corpus" | wc -l))"
  log="$build_dir/$h.log"
  repeatable=()
  if [[ -n "${SEMAP_FUZZ_RUNS:-}" ]]; then
    repeatable=(-runs="$SEMAP_FUZZ_RUNS" -seed="${SEMAP_FUZZ_SEED:-1}")
  fi
  "$bin" "${repeatable[@]}" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts" \
    "$corpus" "$seeds" >"$log" 2>&1
  rc=$?
  stats=$(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}')
  if [[ $rc -eq 0 ]]; then
    summary+=("$h: ok, ${stats:-?} runs, corpus $(ls "$corpus" | wc -l)")
  else
    status=1
    summary+=("$h: FAILED (exit $rc), input in $artifacts, log $log")
    grep -E -m 12 'ERROR|SUMMARY|runtime error|semap fuzz check|#[0-9]+ 0x' "$log" | sed 's/^/   /'
  fi
done
echo
echo "== fuzz summary (${seconds}s each)"
for s in "${summary[@]}"; do echo "   $s"; done
exit "$status"
