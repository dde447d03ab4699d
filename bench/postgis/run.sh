#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# One command: semap vs PostGIS + SFCGAL on the office scene.
#
# Installs PostgreSQL, PostGIS and SFCGAL from Debian when missing, builds
# semap_postgis_export, writes the scene's geometry and semap's answers as
# SQL, starts a private PostgreSQL cluster in a temporary directory that
# listens on a unix socket only (listen_addresses=''; no TCP, no traffic
# leaves the machine), loads the SQL, runs the same queries in PostGIS
# (compare.sql), prints both times, the ratio and every mismatch with their
# count (report.sql), then stops the cluster and removes the directory (also
# on error or Ctrl-C).
#
# Environment: SEMAP_BUILD_DIR (default build-bench), PG_REPS (repetitions
# of the cheap queries, default 5), PG_SAMPLE_EVERY (the 3D containment
# without pre-query is timed on every n-th of the 89,700 pairs, default 300),
# PG_BODY (1: also the chairs x mugs mesh distances, default 1),
# SEMAP_REPS (RunQuery repetitions, default 20).
# Exit status: 0 when PostGIS and semap agree, 1 on mismatches, 2 on errors.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build_dir="${SEMAP_BUILD_DIR:-$root/build-bench}"
case "$build_dir" in /*) ;; *) build_dir="$root/$build_dir" ;; esac

log() { printf '== %s\n' "$*" >&2; }

# ---- PostgreSQL + PostGIS + SFCGAL from Debian. ----
find_pg_bin() {
  local d
  for d in $(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V -r); do
    local v
    v="$(basename "$(dirname "$d")")"
    if [ -x "$d/initdb" ] &&
       [ -f "/usr/share/postgresql/$v/extension/postgis_sfcgal.control" ]; then
      echo "$d"
      return 0
    fi
  done
  return 1
}
if ! pg_bin="$(find_pg_bin)"; then
  log "installing postgresql + postgis (with SFCGAL) from Debian"
  export DEBIAN_FRONTEND=noninteractive
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  pkg="$(apt-cache search --names-only '^postgresql-[0-9]+-postgis-3$' |
         awk '{print $1}' | sort -V | tail -n 1)"
  if [ -z "$pkg" ]; then
    echo "no postgresql-N-postgis-3 package found (apt-cache search postgis)" >&2
    exit 2
  fi
  "${sudo_cmd[@]}" apt-get install -y -qq "$pkg" postgresql-client >/dev/null
  pg_bin="$(find_pg_bin)" || { echo "PostGIS install failed" >&2; exit 2; }
fi
log "PostgreSQL binaries: $pg_bin"

# ---- The exporter. ----
exporter="$build_dir/bench/semap_postgis_export"
if [ ! -x "$exporter" ]; then
  log "building semap_postgis_export in $build_dir"
  cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build_dir" --target semap_postgis_export -j2 >/dev/null
fi

# ---- Private cluster, unix socket only, removed on exit. ----
tmp="$(mktemp -d /tmp/semap_postgis.XXXXXX)"
run_pg=()
if [ "$(id -u)" -eq 0 ]; then
  # initdb and postgres refuse to run as root.
  chown postgres: "$tmp"
  run_pg=(runuser -u postgres --)
fi
started=0
cleanup() {
  if [ "$started" = 1 ]; then
    "${run_pg[@]}" "$pg_bin/pg_ctl" -D "$tmp/data" -m fast -w stop \
      >/dev/null 2>&1 || true
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 2' INT TERM

log "exporting the office scene (semap answers and RunQuery times)"
"$exporter" --reps "${SEMAP_REPS:-20}" -o "$tmp/office.sql" 2>"$tmp/export.log"
chmod a+r "$tmp/office.sql"

"${run_pg[@]}" "$pg_bin/initdb" -D "$tmp/data" -A trust -U postgres \
  -E UTF8 --no-sync >/dev/null
started=1
"${run_pg[@]}" "$pg_bin/pg_ctl" -D "$tmp/data" -l "$tmp/server.log" -w \
  -o "-k $tmp -c listen_addresses='' -c fsync=off" start >/dev/null
log "cluster in $tmp (unix socket only)"

psql_() {
  "$pg_bin/psql" -X -q -h "$tmp" -U postgres -v ON_ERROR_STOP=1 "$@"
}
psql_ -d postgres -c "CREATE DATABASE semap_bench" >/dev/null
psql_ -d semap_bench -c "CREATE EXTENSION postgis" \
  -c "CREATE EXTENSION postgis_sfcgal" >/dev/null
psql_ -d semap_bench -At -c "SELECT postgis_full_version()" |
  sed 's/^/PostGIS: /'

# Which 3D operators does this PostGIS offer? (\df; no 3D within/contains
# in 3.3, CG_* only from 3.5.)
log "3D operators offered (\\df)"
for f in st_3dintersects st_3ddistance st_3ddwithin st_3ddifference \
         st_3dintersection st_volume st_makesolid st_3dcontains st_3dwithin \
         cg_3dintersects cg_3ddistance cg_3dcontains; do
  if psql_ -d semap_bench -At -c "\\df $f" | grep -qi "|$f|"; then
    echo "  $f: yes"
  else
    echo "  $f: NOT AVAILABLE"
  fi
done
echo "  3D strict containment is computed as ST_3DIntersects(a,b) AND"
echo "  ST_IsEmpty(ST_3DDifference(a,b)) AND ST_Volume(a) > 0 on ST_MakeSolid boxes."

log "loading the scene ($(du -h "$tmp/office.sql" | cut -f1))"
psql_ -d semap_bench -f "$tmp/office.sql" >/dev/null

log "running the PostGIS queries (several minutes: SFCGAL takes ms per pair)"
psql_ -d semap_bench -v reps2d="${PG_REPS:-5}" \
  -v sample_every="${PG_SAMPLE_EVERY:-300}" -v body="${PG_BODY:-1}" \
  -f "$here/compare.sql" 2> >(sed -u -e 's/^psql:[^ ]* NOTICE:  /  /' >&2)

log "comparison"
psql_ -d semap_bench -f "$here/report.sql" | tee "$tmp/report.txt"
cores="$(nproc)"
echo "machine: $cores cores, $(. /etc/os-release && echo "$PRETTY_NAME"),"\
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
if grep -q '^MISMATCHES: 0$' "$tmp/report.txt"; then
  exit 0
fi
exit 1
