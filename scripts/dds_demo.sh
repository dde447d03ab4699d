# SPDX-License-Identifier: Apache-2.0
# Sourced by scripts/run-office.sh, run-arm.sh and run-farm.sh: the parts of a
# demo over DDS they share. demo_enter re-runs the script inside a private
# network namespace (scripts/netns.sh) after installing what is missing and
# building (scripts/setup.sh); demo_start starts a subscriber printing the
# relation changes as JSON lines (without the initial grounding unless
# SHOW_INITIAL=1) and semapd on a scene; demo_stop lets the last changes
# arrive and stops both. Environment: SEMAP_BUILD_DIR (default build).
bin="${SEMAP_BUILD_DIR:-build}"

# demo_enter SCRIPT ARGS...: returns only inside the namespace.
demo_enter() {
  local script=$1
  shift
  if [[ "${1:-}" != "--inside" ]]; then
    scripts/setup.sh
    exec scripts/netns.sh "$script" --inside
  fi
}

# demo_start SCENE PREFIX [SEMAPD ARGS...]: sets demo_sub and demo_daemon.
demo_start() {
  local filter=(grep --line-buffered -v '"seq":0,')
  [[ -n "${SHOW_INITIAL:-}" ]] && filter=(cat)
  "$bin/examples/dds/semap-dds-sub" --topic-prefix "$2" --idle-ms 600000 \
    > >("${filter[@]}") &
  demo_sub=$!
  "$bin/apps/semapd" "$1" --topic-prefix "$2" --wait-subscribers 1 "${@:3}" &
  demo_daemon=$!
  trap 'kill -TERM $demo_sub $demo_daemon 2>/dev/null || true' EXIT
}

demo_stop() {
  sleep 0.5   # let the last changes arrive
  kill -TERM "$demo_sub"; wait "$demo_sub" || true
  kill -TERM "$demo_daemon"; wait "$demo_daemon" || true
  trap - EXIT
}
