#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs a command that uses DDS inside a private network namespace that has
# only `lo`, with Cyclone DDS pinned to lo and unicast discovery
# (dds/cyclonedds-lo.xml), so no DDS traffic can leave the loopback.
# Usage: scripts/netns.sh <command> [args...]   (needs root for unshare -n)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [[ $# -eq 0 ]]; then
  echo "usage: $0 <command> [args...]" >&2
  exit 2
fi
export CYCLONEDDS_URI="file://$root/dds/cyclonedds-lo.xml"
exec unshare -n -- bash -c 'ip link set lo up && exec "$@"' netns "$@"
