#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The installed CMake package: `cmake --install` of the build into a prefix
# of the scratch folder, the boundary check of the installed headers
# (scripts/check_includes.cmake with INSTALLED: no CGAL, Boost, FCL or
# Cyclone, every quoted include installed), then a project outside the tree
# (consumer/) configured with find_package(semap), built and run: its change
# stream for one move equals `semap replay`'s for that move.
# Environment: BUILD (semap's build folder), SRC, WORK (scratch, emptied),
# SEMAP (the program), CONSUMER_CMAKE_ARGS (compiler and flags of the build).
set -euo pipefail
rm -rf "$WORK"
mkdir -p "$WORK"
prefix=$WORK/prefix
fail() { echo "FAIL: $*"; exit 1; }

cmake --install "$BUILD" --prefix "$prefix" > "$WORK/install.log"
config=$(find "$prefix" -name semapConfig.cmake)
[[ -n $config ]] || fail "no semapConfig.cmake under the prefix"
[[ -f $(dirname "$config")/semapConfigVersion.cmake ]] || fail "no semapConfigVersion.cmake"
for lib in core incremental rules semantic_map store maps; do
  [[ -n $(find "$prefix" -name "libsemap_$lib.a") ]] || fail "libsemap_$lib.a not installed"
done
[[ -x $prefix/bin/semap ]] || fail "bin/semap not installed"
[[ -f $prefix/include/semap/core/world/world.h ]] || fail "core/world/world.h not installed"
[[ ! -e $prefix/include/semap/dds/dds_internal.h ]] || fail "an internal header was installed"

cmake -DINSTALLED="$prefix/include/semap" -P "$SRC/scripts/check_includes.cmake"
# The check refuses a tree with one header that includes CGAL, and one
# whose quoted include is missing.
for bad in '#include <CGAL/Exact_predicates_exact_constructions_kernel.h>' \
           '#include "core/no_such_header.h"'; do
  rm -rf "$WORK/bad" && cp -r "$prefix/include/semap" "$WORK/bad"
  echo "$bad" >> "$WORK/bad/core/world/world.h"
  if cmake -DINSTALLED="$WORK/bad" -P "$SRC/scripts/check_includes.cmake" \
       > "$WORK/bad.log" 2>&1; then
    fail "the installed-header check accepted: $bad"
  fi
  grep -q "world.h" "$WORK/bad.log" || fail "the check did not name the header"
done

# shellcheck disable=SC2086
cmake -S "$SRC/tests/install/consumer" -B "$WORK/consumer" \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  ${CONSUMER_CMAKE_ARGS:-} > "$WORK/configure.log" \
  || { cat "$WORK/configure.log"; fail "find_package(semap) failed"; }
grep -q "semap_consumer" "$WORK/consumer/CMakeCache.txt" || fail "no consumer project"
grep -q "^semap_DIR:PATH=$prefix/" "$WORK/consumer/CMakeCache.txt" \
  || fail "find_package(semap) did not take the installed package"
cmake --build "$WORK/consumer" > "$WORK/build.log" \
  || { cat "$WORK/build.log"; fail "the consumer did not build"; }

scene=$SRC/examples/office/office.yaml
"$WORK/consumer/semap_consumer" "$scene" mug_fig11 2 2 0 > "$WORK/consumer.out"
printf '{"pose": {"frame": "mug_fig11", "xyz": [2, 2, 0], "quat": [0, 0, 0, 1]}}\n' \
  > "$WORK/move.jsonl"
"$SEMAP" replay "$scene" "$WORK/move.jsonl" --quiet > "$WORK/replay.out"
grep -q '"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"' \
  "$WORK/consumer.out" || fail "the consumer's move did not take mug_fig11 off the desk"
diff "$WORK/replay.out" "$WORK/consumer.out" > "$WORK/diff.txt" \
  || { head -20 "$WORK/diff.txt"; fail "the consumer's stream differs from semap replay's"; }
echo "install: OK ($(wc -l < "$WORK/consumer.out") change lines, as semap replay)"
