#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Installs the Debian 12 packages semap needs when they are missing, then
# configures and builds semap into ./build (override with SEMAP_BUILD_DIR).
#
#   scripts/setup.sh [cmake args...]
#
# Environment: SEMAP_BUILD_DIR, SEMAP_JOBS (default: the number of cores),
# SEMAP_CMAKE_ARGS (more cmake arguments, split on spaces), SEMAP_PACKAGES
# (more Debian packages), SEMAP_SETUP_CONFIGURE_ONLY=1 (configure, do not
# build).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libcgal-dev libfcl-dev libccd-dev liburdfdom-dev libboost-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev cyclonedds-dev cyclonedds-tools
  libassimp-dev libgeographiclib-dev
  libserd-dev python3-rdflib python3-yaml python3-rosidl python3-shapely
  libcpp-httplib-dev chromium
  pybind11-dev python3-dev
  iproute2 util-linux
  ${SEMAP_PACKAGES:-}
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "semap setup: installing ${missing[*]}" >&2
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir="${SEMAP_BUILD_DIR:-build}"
jobs="${SEMAP_JOBS:-$(nproc)}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release ${SEMAP_CMAKE_ARGS:-} "$@" >/dev/null
[[ "${SEMAP_SETUP_CONFIGURE_ONLY:-0}" == 1 ]] && exit 0
cmake --build "$build_dir" -j "$jobs"
