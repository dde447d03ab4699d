#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# The Debian packages: `cpack -G DEB` makes libsemap, libsemap-dev, semap and
# python3-semap; each is unpacked with `dpkg -x` into a tree of the scratch
# folder (the machine's own /usr is not touched), its dependencies are
# checked to be Debian packages (installed here, as the build needed them)
# or semap's own, and the unpacked programs, module and CMake package run
# from that tree: `semap check` on the office example, the tour's Q2 in
# Python, and find_package(semap) of a project outside the tree.
# Environment: BUILD, SRC, WORK (scratch, emptied), PYTHON (the module's
# interpreter).
set -euo pipefail
rm -rf "$WORK"
mkdir -p "$WORK"
fail() { echo "FAIL: $*"; exit 1; }

cpack --config "$BUILD/CPackConfig.cmake" -G DEB -B "$WORK/debs" > "$WORK/cpack.log" \
  || { tail -30 "$WORK/cpack.log"; fail "cpack failed"; }
root=$WORK/root
mkdir -p "$root"
own=" libsemap libsemap-dev semap python3-semap "
for name in libsemap libsemap-dev semap python3-semap; do
  deb=$(ls "$WORK"/debs/"${name}"_*.deb 2>/dev/null | head -1)
  [[ -n $deb ]] || fail "no package $name"
  [[ $(dpkg-deb -f "$deb" Package) == "$name" ]] || fail "$deb is not $name"
  depends=$(dpkg-deb -f "$deb" Depends)
  [[ -n $depends ]] || fail "$name has no dependencies"
  # Each dependency (alternatives split, versions dropped) is semap's own
  # package or one dpkg knows.
  IFS=',|' read -ra deps <<< "$depends"
  for d in "${deps[@]}"; do
    d=$(sed -E 's/\(.*\)//; s/:any//; s/ //g' <<< "$d")
    [[ -z $d || $own == *" $d "* ]] && continue
    [[ $(dpkg-query -W -f='${Status}' "$d" 2>/dev/null) == *"install ok installed"* ]] \
      || fail "$name depends on $d, which is not an installed Debian package"
  done
  description=$(dpkg-deb -f "$deb" Description)
  [[ $(wc -l <<< "$description") -gt 2 ]] || fail "$name has no long description"
  dpkg -x "$deb" "$root"
  echo "$name: $(dpkg-deb -f "$deb" Version), depends: $depends"
done
[[ $(dpkg-deb -f "$WORK"/debs/python3-semap_*.deb Depends) == *"libsemap (="* ]] \
  || fail "python3-semap does not depend on libsemap"
[[ $(dpkg-deb -f "$WORK"/debs/libsemap-dev_*.deb Depends) == *libcgal-dev* ]] \
  || fail "libsemap-dev does not bring the static libraries' dependencies"

scene=$root/usr/share/semap/examples/office/office.yaml
[[ -f $scene ]] || fail "libsemap has no office example"
"$root/usr/bin/semap" check "$scene" > "$WORK/check.out" \
  || fail "semap check failed on the unpacked tree"
grep -qx "instances: 300" "$WORK/check.out" || fail "semap check: $(cat "$WORK/check.out")"
[[ -x $root/usr/bin/semapd || ! -f $BUILD/apps/semapd ]] || fail "semapd is not packaged"

PYTHONPATH=$root/usr/lib/python3/dist-packages "$PYTHON" - "$scene" <<'PY' \
  || fail "the unpacked Python module failed"
import sys
import semap
rows = semap.load(sys.argv[1]).query(test="in", subject="Chair", object="Room",
                                     geometry="aabb2d")
assert len(rows) == 37, len(rows)
print("python3-semap:", semap.__file__, len(rows), "chairs")
PY
PYTHONPATH=$root/usr/lib/python3/dist-packages "$PYTHON" -c \
  'import semap, sys; sys.exit(0 if "/root/usr/lib/python3/dist-packages/" in semap.__file__ else 1)' \
  || fail "python imported a module outside the unpacked tree"

config=$(find "$root/usr" -name semapConfig.cmake)
[[ -n $config ]] || fail "libsemap-dev has no semapConfig.cmake"
cmake -S "$SRC/tests/install/consumer" -B "$WORK/consumer" \
  -DCMAKE_PREFIX_PATH="$root/usr" > "$WORK/configure.log" \
  || { cat "$WORK/configure.log"; fail "find_package(semap) on the unpacked tree failed"; }
grep -q "^semap_DIR:PATH=$root/usr/" "$WORK/consumer/CMakeCache.txt" \
  || fail "find_package(semap) did not take the unpacked package"
echo "deb: OK"
