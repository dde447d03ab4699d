#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Behaviour tests of the `semap` program, one ctest per case:
#   cli_test.sh CASE [ARGS...]
# with SEMAP (the program), DATA (third-party test data), SRC (the source
# tree) and WORK (an empty scratch directory for this case) in the
# environment. A case fails with a message saying what it expected and what
# it got; "bad input" always means exit status 2, exactly one line on stderr
# naming the file, and never a signal.
set -u

fail() {
  echo "FAIL: $*" >&2
  if [[ -f "$WORK/out" ]]; then echo "--- stdout:" >&2; head -c 3000 "$WORK/out" >&2; fi
  if [[ -f "$WORK/err" ]]; then echo "--- stderr:" >&2; head -c 3000 "$WORK/err" >&2; fi
  exit 1
}

# run ARGS...: runs semap with stdout/stderr captured in $WORK/out, $WORK/err.
run() {
  "$SEMAP" "$@" >"$WORK/out" 2>"$WORK/err" </dev/null
  rc=$?
}

# expect_ok: exit 0 and nothing on stderr.
expect_ok() {
  [[ $rc -eq 0 ]] || fail "expected exit 0, got $rc"
  [[ ! -s "$WORK/err" ]] || fail "expected an empty stderr"
}

# expect_bad_input NEEDLE...: exit 2 (not a signal), one stderr line that
# contains every NEEDLE (fixed strings), nothing on stdout.
expect_bad_input() {
  if [[ $rc -gt 128 ]]; then fail "killed by signal $((rc - 128))"; fi
  [[ $rc -eq 2 ]] || fail "expected exit 2, got $rc"
  local lines
  lines=$(wc -l <"$WORK/err")
  [[ $lines -eq 1 ]] || fail "expected one line on stderr, got $lines"
  grep -q '^semap [a-z]*: error: ' "$WORK/err" || fail "message does not start with 'semap CMD: error: '"
  local needle
  for needle in "$@"; do
    grep -qF -- "$needle" "$WORK/err" || fail "message does not contain '$needle'"
  done
  [[ ! -s "$WORK/out" ]] || fail "expected an empty stdout"
}

# expect_line REGEX: stdout has a line matching the extended regex.
expect_line() {
  grep -qE -- "$1" "$WORK/out" || fail "stdout has no line matching '$1'"
}

json_field() {  # json_field EXPR: evaluates EXPR on the JSON object j of stdout
  "$PYTHON" -c "import json,sys; j=json.load(open(sys.argv[1])); print($1)" "$WORK/out"
}

# expect_huge_refused NAME: `semap check` refuses a sparse 5 GB file
# $WORK/NAME as too large before reading it, in 1 GB of address space and
# well under 20 s.
expect_huge_refused() {
  local file="$WORK/$1"
  truncate -s 5G "$file" || fail "truncate failed"
  trap "rm -f '$file'" EXIT
  # At most 1 GB: address space, or under AddressSanitizer (whose shadow
  # memory needs terabytes of address space) resident memory.
  if [[ -n "${ASAN_OPTIONS:-}" ]]; then
    export ASAN_OPTIONS="$ASAN_OPTIONS:hard_rss_limit_mb=1024"
  else
    ulimit -v 1048576
  fi
  SECONDS=0
  run check "$file"
  expect_bad_input "$file" "too_large"
  [[ $SECONDS -lt 20 ]] || fail "took $SECONDS s"
}

write_scene() {  # write_scene NAME: stdin to $WORK/NAME
  cat >"$WORK/$1"
}

# A valid base of small scenes: the header and taxonomy ...
scene_header() {
  cat <<'EOF'
semap: 1
taxonomy:
  Object: null
  Box: Object
EOF
}

# ... and `models:` with one unit box model named `box`.
box_model() {
  cat <<'EOF'
models:
  - name: box
    class: Box
    links:
      - name: body
        geometry:
          - box: {size: [1, 1, 1]}
EOF
}

case_name=$1
shift
rm -rf "$WORK" && mkdir -p "$WORK" || { echo "FAIL: cannot create $WORK" >&2; exit 1; }
case "$case_name" in

  # ---- URDF ---------------------------------------------------------------
  urdf_links)  # FILE LINKS [FLAGS...]: valid URDF, link count
    file=$1 links=$2
    shift 2
    run check "$file" "$@"
    expect_ok
    expect_line "^kind: urdf$"
    expect_line "^links: $links$"
    expect_line "^models: 1$"
    ;;

  urdf_json)  # FILE LINKS: the same in JSON
    run check "$1" --json
    expect_ok
    [[ "$(json_field "j['links']")" == "$2" ]] || fail "JSON links != $2"
    [[ "$(json_field "j['kind']")" == "urdf" ]] || fail "JSON kind != urdf"
    ;;

  urdf_bad)  # FILE [NEEDLE...]: refused
    file=$1
    shift
    run check "$file" "$@"
    expect_bad_input "$file"
    ;;

  urdf_joint_types)  # r2d2: joints by type
    run check "$DATA/urdf/bullet3/r2d2.urdf"
    expect_ok
    expect_line "^joints: 15 \(fixed 7, revolute 2, continuous 5, prismatic 1\)$"
    expect_line "^bounds: \[.*\] \.\. \[.*\]$"
    ;;

  urdf_no_geometry)  # pantilt: links without shapes still check
    run check "$DATA/urdf/bullet3/pantilt.urdf"
    expect_ok
    expect_line "^links: 3$"
    expect_line "^bounds: none"
    ;;

  urdf_by_content)  # a URDF without the .urdf extension
    cp "$DATA/urdf/bullet3/cartpole.urdf" "$WORK/cartpole.xml"
    run check "$WORK/cartpole.xml"
    expect_ok
    expect_line "^kind: urdf$"
    expect_line "^links: 3$"
    ;;

  urdf_package_option)  # --package maps package:// URIs; malformed entry refused
    run check "$DATA/urdf/urdf_tutorial/urdf/07-physics.urdf" \
      --skip-unsupported-meshes --package "urdf_tutorial=$DATA/urdf/urdf_tutorial"
    expect_ok
    expect_line "^links: 16$"
    run check "$DATA/urdf/bullet3/r2d2.urdf" --package nodir
    expect_bad_input "nodir" "NAME=DIR"
    ;;

  urdf_huge)  # a sparse 5 GB .urdf is refused before reading
    expect_huge_refused huge.urdf
    ;;

  urdf_all_listed)  # every .urdf outside invalid/ has a test (LIST in $@)
    while IFS= read -r f; do
      rel=${f#"$DATA/urdf/"}
      found=0
      for listed in "$@"; do [[ "$listed" == "$rel" ]] && found=1; done
      [[ $found -eq 1 ]] || fail "$rel has no expected link count in tests/apps/CMakeLists.txt"
    done < <(find "$DATA/urdf" -name '*.urdf' -not -path '*/invalid/*' | sort)
    ;;

  # ---- Scenes ---------------------------------------------------------------
  scene_nan_pose)
    { scene_header; box_model; cat <<'EOF'
instances:
  - name: box1
    model: box
    pose: {xyz: [.nan, 0, 0], rpy: [0, 0, 0]}
EOF
    } | write_scene nan.yaml
    run check "$WORK/nan.yaml"
    expect_bad_input "$WORK/nan.yaml" "instances[0].pose" "not_a_number"
    ;;

  scene_bad_quaternion)
    { scene_header; box_model; cat <<'EOF'
instances:
  - name: box1
    model: box
  - name: box2
    model: box
    pose: {xyz: [1, 0, 0], quat: [0, 0, 0, 2]}
EOF
    } | write_scene quat.yaml
    run check "$WORK/quat.yaml"
    expect_bad_input "$WORK/quat.yaml" "instances[1].pose" "bad_quaternion"
    ;;

  scene_missing_mesh)
    { scene_header; cat <<'EOF'
models:
  - name: thing
    class: Box
    links:
      - name: body
        geometry:
          - mesh: {file: meshes/not_there.stl}
EOF
    } | write_scene missing_mesh.yaml
    run check "$WORK/missing_mesh.yaml"
    expect_bad_input "$WORK/missing_mesh.yaml" "models[0]" "not_there.stl" "file_not_found"
    ;;

  scene_empty_mesh_file)
    : >"$WORK/empty.stl"
    { scene_header; cat <<'EOF'
models:
  - name: thing
    class: Box
    links:
      - name: body
        geometry:
          - mesh: {file: empty.stl}
EOF
    } | write_scene empty_mesh.yaml
    run check "$WORK/empty_mesh.yaml"
    expect_bad_input "$WORK/empty_mesh.yaml" "models[0]" "empty.stl"
    ;;

  scene_empty_inline_mesh)
    { scene_header; cat <<'EOF'
models:
  - name: thing
    class: Box
    links:
      - name: body
        geometry:
          - mesh: {vertices: [], triangles: []}
EOF
    } | write_scene empty_inline.yaml
    run check "$WORK/empty_inline.yaml"
    expect_bad_input "$WORK/empty_inline.yaml" "models[0]"
    ;;

  scene_joint_missing_link)
    { scene_header; cat <<'EOF'
models:
  - name: thing
    class: Box
    links:
      - name: base
        geometry:
          - box: {size: [1, 1, 1]}
    joints:
      - name: hinge
        type: revolute
        parent: base
        child: lid
        axis: [0, 0, 1]
EOF
    } | write_scene joint.yaml
    run check "$WORK/joint.yaml"
    expect_bad_input "$WORK/joint.yaml" "models[0].joints[0]" "lid" "unknown_link"
    ;;

  scene_json_syntax)
    printf '{"semap": 1, "instances": [\n  {"name": "a",\n' >"$WORK/broken.json"
    run check "$WORK/broken.json"
    expect_bad_input "$WORK/broken.json" "parse"
    ;;

  scene_missing_file)
    run check "$WORK/does_not_exist.yaml"
    expect_bad_input "$WORK/does_not_exist.yaml" "file_not_found"
    run check "$WORK"
    expect_bad_input "$WORK"
    ;;

  scene_huge)  # a sparse 5 GB .json is refused before reading
    expect_huge_refused huge.json
    ;;

  scene_deep_nesting)  # pathological nesting: an error, never a crash
    nest() { head -c 200000 /dev/zero | tr '\0' "$1"; }
    { printf 'semap: 1\nrules: '; nest '['; nest ']'; printf '\n'; } >"$WORK/deep.yaml"
    run check "$WORK/deep.yaml"
    expect_bad_input "$WORK/deep.yaml"
    { printf '{"semap": 1, "rules": '; nest '['; nest ']'; printf '}'; } >"$WORK/deep.json"
    run check "$WORK/deep.json"
    expect_bad_input "$WORK/deep.json"
    ;;

  # ---- The office scene -----------------------------------------------------
  office_text)
    run check "$SRC/examples/office/office.yaml"
    expect_ok
    expect_line "^kind: scene$"
    expect_line "^instances: 300$"
    expect_line "^models: 53$"
    expect_line "^relations: 17$"
    ;;

  office_json)
    run check "$SRC/examples/office/office.yaml" --json
    expect_ok
    [[ "$(json_field "j['instances']")" == "300" ]] || fail "JSON instances != 300"
    [[ "$(json_field "j['relations']")" == "17" ]] || fail "JSON relations != 17"
    [[ "$(json_field "len(j['bounds']['min'])")" == "3" ]] || fail "JSON bounds"
    ;;

  office_bounds_match_world_geometry)  # streamed bounds == World::geometry
    run check "$SRC/examples/office/office.yaml" --json
    expect_ok
    cp "$WORK/out" "$WORK/streamed"
    run check "$SRC/examples/office/office.yaml" --json --world-geometry
    expect_ok
    "$PYTHON" - "$WORK/streamed" "$WORK/out" <<'EOF' || fail "bounds differ"
import json, sys
a, b = (json.load(open(f))["bounds"] for f in sys.argv[1:3])
d = max(abs(x - y) for k in ("min", "max") for x, y in zip(a[k], b[k]))
print("streamed", a, "world", b, "max difference", d)
sys.exit(0 if d <= 1e-9 else 1)
EOF
    ;;

  office_ground)
    run ground "$SRC/examples/office/office.yaml"
    expect_ok
    cp "$WORK/out" "$WORK/first"
    run ground "$SRC/examples/office/office.yaml"
    expect_ok
    cmp -s "$WORK/first" "$WORK/out" || fail "two runs differ"
    [[ -s "$WORK/out" ]] || fail "no facts"
    if grep -qv '^{"seq":0,"op":"+","rel":"' "$WORK/out"; then
      fail "a line is not seq 0 / op +"
    fi
    grep -qF '"rel":"teapot_above_table","subject":"teapot_hover","object":"conference_table_fig8"' "$WORK/out" ||
      fail "teapot_hover is not above conference_table_fig8"
    if grep -qF '"rel":"teapot_on_table","subject":"teapot_hover"' "$WORK/out"; then
      fail "teapot_hover is on a table"
    fi
    # Sorted by (op, rel, subject, object): compare with a sort of the keys.
    "$PYTHON" - "$WORK/out" <<'EOF' || fail "lines are not sorted or not unique"
import json, sys
keys = [(j["op"], j["rel"], j["subject"], j.get("object", ""))
        for j in map(json.loads, open(sys.argv[1]))]
sys.exit(0 if keys == sorted(keys) and len(set(keys)) == len(keys) else 1)
EOF
    ;;

  office_ground_spec)  # --spec selects; an unknown name is refused
    run ground "$SRC/examples/office/office.yaml" --spec teapot_above_table --spec mug_on_table
    expect_ok
    if grep -vqE '"rel":"(teapot_above_table|mug_on_table)"' "$WORK/out"; then
      fail "lines of other specs"
    fi
    expect_line '"rel":"mug_on_table"'
    run ground "$SRC/examples/office/office.yaml" --spec no_such_spec
    expect_bad_input "office.yaml" "no_such_spec" "[unknown_relation]"
    ;;

  office_bind_move_table)  # a stream moves desk_fig11; its bound mug rides
    # along (pose and relations), and the inventory lists it.
    scene="$SRC/examples/office/office_bind.yaml"
    echo '{"pose": {"frame": "desk_fig11", "xyz": [1.6449, 2.302, 0], "rpy": [0, 0, 0.25]}}' \
      >"$WORK/move.jsonl"
    "$SEMAP" replay --quiet "$scene" "$WORK/move.jsonl" >"$WORK/out" 2>"$WORK/err" ||
      fail "replay failed"
    grep -q '"seq":1,.*"subject":"mug_fig11"' "$WORK/out" &&
      fail "the mug's relations changed when its desk moved"
    run inventory "$scene" desk_fig11 "$WORK/move.jsonl" --json
    expect_ok
    expect_line '^\{"frame":"mug_fig11","depth":1,"parent":"desk_fig11","instance":"mug_fig11","class":"Mug"\}$'
    # The mug's footprint moved by the desk's (0.3, 0.2).
    "$SEMAP" export "$scene" --format geojson >"$WORK/before.json" || fail "export failed"
    "$SEMAP" export "$scene" "$WORK/move.jsonl" --format geojson >"$WORK/after.json" ||
      fail "export after the move failed"
    "$PYTHON" - "$WORK/before.json" "$WORK/after.json" <<'PY' || fail "the mug did not ride with its desk"
import json, sys
def ring(path, name):
    doc = json.load(open(path))
    f = next(f for f in doc["features"] if f["properties"]["name"] == name)
    return f["geometry"]["coordinates"][0]
for name in ("mug_fig11", "desk_fig11"):
    before, after = ring(sys.argv[1], name), ring(sys.argv[2], name)
    assert len(before) == len(after), name
    for (x0, y0), (x1, y1) in zip(before, after):
        assert abs(x1 - x0 - 0.3) < 1e-9 and abs(y1 - y0 - 0.2) < 1e-9, (name, x0, x1)
PY
    ;;

  office_replay)  # deterministic; seq 0 is the grounding; the carried mug
    scene="$SRC/examples/office/office.yaml"
    updates="$SRC/examples/office/carry_mug.jsonl"
    "$SEMAP" replay "$scene" "$updates" >"$WORK/first" 2>"$WORK/err" ||
      fail "replay failed"
    grep -q 'batches (0 rejected)' "$WORK/err" || fail "no summary on stderr"
    "$SEMAP" replay --quiet "$scene" "$updates" >"$WORK/out" 2>/dev/null
    cmp -s "$WORK/first" "$WORK/out" || fail "two replays differ"
    "$SEMAP" ground "$scene" >"$WORK/ground" 2>/dev/null || fail "ground failed"
    grep '^{"seq":0,' "$WORK/out" | cmp -s - "$WORK/ground" ||
      fail "seq 0 of replay differs from semap ground"
    expect_line '^\{"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11","object":"desk_fig11"\}$'
    expect_line '^\{"seq":30,"op":"\+","rel":"mug_on_table","subject":"mug_fig11","object":"desk_fig11"'
    "$PYTHON" - "$WORK/out" <<'EOF' || fail "seq does not rise by batch or a batch is unsorted"
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
seqs = [r["seq"] for r in rows]
assert seqs == sorted(seqs), "seq not monotone"
for s in set(seqs):
    keys = [(r["op"], r["rel"], r["subject"], r.get("object", ""))
            for r in rows if r["seq"] == s]
    assert keys == sorted(keys) and len(set(keys)) == len(keys), s
EOF
    ;;

  replay_bad_batch)  # a rejected batch is reported; later batches still apply
    printf '%s\n' '{"pose": {"frame": "no_such_frame", "xyz": [0, 0, 0], "quat": [0, 0, 0, 1]}}' \
      '{"pose": {"frame": "mug_fig11", "xyz": [1, 1, 0.75], "quat": [0, 0, 0, 0.3]}}' \
      '{"pose": {"frame": "mug_fig11", "xyz": [1, 1, 2.0], "quat": [0, 0, 0, 1]}}' >"$WORK/u.jsonl"
    run replay "$SRC/examples/office/office.yaml" "$WORK/u.jsonl"
    [[ $rc -eq 2 ]] || fail "expected exit 2 after rejected batches, got $rc"
    grep -qF 'no_such_frame' "$WORK/err" || fail "unknown frame not named"
    grep -qF '0.3' "$WORK/err" || fail "quaternion norm not named"
    expect_line '^\{"seq":1,"op":"-","rel":"mug_on_table","subject":"mug_fig11"'
    printf '%s\n' '{"pose": {"frame": "mug_fig11", "xyz": [1, 1]}}' >"$WORK/v.jsonl"
    run replay "$SRC/examples/office/office.yaml" "$WORK/v.jsonl"
    [[ $rc -eq 2 ]] || fail "malformed stream: expected exit 2, got $rc"
    grep -qF 'line 1' "$WORK/err" || fail "malformed line not named"
    ;;

  scene_huge_coordinates)
    # Finite but absurd sizes and positions: one line and exit 2, never a
    # signal from the exact kernels.
    box_scene() {  # box_scene SIZE_X POSE_X ORIGIN_Z
      printf 'semap: 1\nmodels:\n  - name: m\n    class: Thing\n    links:\n'
      printf '      - name: base\n        geometry:\n          - box: {size: [%s, 1, 1]}\n' "$1"
      printf '      - name: tip\n        geometry:\n          - box: {size: [1, 1, 1]}\n'
      printf '    joints:\n      - {name: j, type: fixed, parent: base, child: tip, origin: {xyz: [0, 0, %s], rpy: [0, 0, 0]}}\n' "$3"
      printf 'instances:\n  - {name: b1, model: m, pose: {xyz: [%s, 0, 0], rpy: [0, 0, 0]}}\n' "$2"
    }
    box_scene 1e200 0 1 >"$WORK/size.yaml"
    run check "$WORK/size.yaml"
    expect_bad_input "size.yaml" "coordinate limit"
    box_scene 1 1e200 1 >"$WORK/pose.yaml"
    run check "$WORK/pose.yaml"
    expect_bad_input "pose.yaml" "coordinate limit"
    box_scene 1 0 -1e200 >"$WORK/joint.yaml"
    run check "$WORK/joint.yaml"
    expect_bad_input "joint.yaml" "coordinate limit"
    box_scene 1e8 1e8 1e8 >"$WORK/large_ok.yaml"
    run check "$WORK/large_ok.yaml"
    expect_ok
    run query "$WORK/large_ok.yaml" --nearest-to 1e200,0,0 --subject '*'
    expect_bad_input "coordinate limit"
    printf '%s\n' '{"pose": {"frame": "b1", "xyz": [0, 1e200, 0], "quat": [0, 0, 0, 1]}}' >"$WORK/far.jsonl"
    run replay "$WORK/large_ok.yaml" "$WORK/far.jsonl" --quiet
    [[ $rc -eq 2 ]] || fail "a far pose: expected exit 2, got $rc"
    grep -qF 'coordinate limit' "$WORK/err" || fail "the far pose is not refused by the limit"
    ;;

  # ---- Rules ---------------------------------------------------------------------
  office_derived_classes)
    # A query over a derived class: the chairs in the rooms the rules make
    # offices (room_11, a computer lab with chairs, is not one).
    run query "$SRC/examples/office/office.yaml" --test in --subject Chair \
      --object Office --geometry aabb2d --json
    expect_ok
    expect_line '"subject":"office_chair_1","object":"room_2"'
    grep -q '"object":"room_11"' "$WORK/out" && fail "a chair in room_11 (a computer lab) is in an office"
    grep -q '"object":"room_4"' "$WORK/out" && fail "a chair in room_4 (the conference room) is in an office"
    [[ $(wc -l <"$WORK/out") -ge 10 ]] || fail "expected at least 10 chairs in offices"
    # A spec over a derived class: ground gives its facts and the rules'.
    { scene_header; echo "  Room: null"; box_model; cat <<'EOF'
  - name: room
    class: Room
    links:
      - name: floor
        geometry:
          - box: {size: [4, 4, 0.1]}
instances:
  - {name: room_a, model: room, pose: {xyz: [0, 0, 0]}}
  - {name: room_b, model: room, pose: {xyz: [10, 0, 0]}}
  - {name: box_1, model: box, pose: {xyz: [0.5, 0, 0.5]}}
  - {name: box_2, model: box, pose: {xyz: [10.5, 0, 0.5]}}
  - {name: box_3, model: box, pose: {xyz: [11, 1, 0.5]}}
relations:
  - name: box_in_room
    test: in
    subject: {class: Box, geometry: aabb2d}
    object: {class: Room, geometry: aabb2d}
  - name: box_in_store
    test: in
    subject: {class: Box, geometry: aabb2d}
    object: {class: Store, geometry: aabb2d}
rules:
  - 'Store(r) :- Room(r), count(b : box_in_room(b, r)) >= 2.'
EOF
    } | write_scene store.yaml
    run ground "$WORK/store.yaml"
    expect_ok
    expect_line '^\{"seq":0,"op":"\+","rel":"Store","subject":"room_b"\}$'
    expect_line '"rel":"box_in_store","subject":"box_2","object":"room_b"'
    expect_line '"rel":"box_in_store","subject":"box_3","object":"room_b"'
    grep -q '"rel":"box_in_store","subject":"box_1"' "$WORK/out" && fail "room_a (one box) is a store"
    # The same spec read by the rule that derives its class: refused.
    sed 's/box_in_room(b, r)/box_in_store(b, r)/' "$WORK/store.yaml" >"$WORK/cycle.yaml"
    run check "$WORK/cycle.yaml"
    expect_bad_input "cycle.yaml relations[1]" 'relation "box_in_store" selects class "Store"' \
      "may not depend on its own facts"
    ;;
  office_rules)
    # ground prints the derived facts with the spatial ones.
    run ground "$SRC/examples/office/office.yaml"
    expect_ok
    expect_line '^\{"seq":0,"op":"\+","rel":"ComputerLab","subject":"room_11"\}$'
    expect_line '^\{"seq":0,"op":"\+","rel":"Office","subject":"room_2"\}$'
    expect_line '^\{"seq":0,"op":"\+","rel":"free_desk","subject":"desk_1","object":"room_2"\}$'
    grep -q '"rel":"Office","subject":"room_11"' "$WORK/out" && fail "room_11 (a computer lab) is an office"
    # why: the derivation down to the spatial facts, exit 0.
    run why "$SRC/examples/office/office.yaml" 'Office(room_2)'
    expect_ok
    expect_line '^Office\(room_2\) by rule 1 '
    expect_line 'object_in_room\(desk_1, room_2\) \(test in, subject aabb2d, object aabb2d\)'
    run why "$SRC/examples/office/office.yaml" 'Office(room_11)' --json
    [[ $rc -eq 1 ]] || fail "a fact that does not hold: expected exit 1, got $rc"
    [[ "$(json_field 'j["holds"]')" == "False" ]] || fail "--json holds is not false"
    grep -qF 'not ComputerLab(r)' "$WORK/out" || fail "the failing atom is not named"
    # After an update stream: mug_fig11 is back on its desk, mug_new (added
    # on the desk, then removed) is in no room.
    run why "$SRC/examples/office/office.yaml" "$SRC/examples/office/carry_mug.jsonl" \
      'object_on_table(mug_fig11, desk_fig11)'
    expect_ok
    run why "$SRC/examples/office/office.yaml" "$SRC/examples/office/carry_mug.jsonl" \
      'in_room(mug_new, room_1)'
    [[ $rc -eq 1 ]] || fail "mug_new after its removal: expected exit 1, got $rc"
    expect_line 'does not hold' 
    # Bad input: one line, exit 2.
    run why "$SRC/examples/office/office.yaml" 'Office room_2'
    expect_bad_input "Office room_2"
    run why "$SRC/examples/office/office.yaml" 'Nope(room_2)'
    expect_bad_input "Nope" "unknown_relation"
    printf 'semap: 1\nrules:\n  - "x(a) :- Nothing(a)."\n' >"$WORK/bad_rule.yaml"
    run ground "$WORK/bad_rule.yaml"
    expect_bad_input "bad_rule.yaml:3 rules[0]" "Nothing"
    ;;

  # ---- semap query ---------------------------------------------------------------
  query_readme_tour)
    # Every `$ semap ...` command of README.md's tour, run from the source
    # tree with S=examples/office/office.yaml and TMPDIR a fresh directory
    # (for the store the tour records), prints what the README shows:
    # exactly, or where the README elides lines with `...`, the shown lines
    # in order (the first and last ones at the ends); stderr stays empty.
    (cd "$SRC" && "$PYTHON" - "$SEMAP" README.md) <<'EOF' || fail "a README tour output differs"
import os, subprocess, sys
semap, readme = sys.argv[1], sys.argv[2]
text = open(readme).read()
tour = text[text.index("## A tour"):text.index("## Guarantees")]
cases, block = [], None
for line in tour.splitlines():
    if line.startswith("```"):
        block = [] if block is None else None
        continue
    if block is None:
        continue
    if line.startswith("$ semap "):
        cases.append((line[2:], []))
    elif cases:
        cases[-1][1].append(line.rstrip())
assert sum(c.startswith("semap query") for c, _ in cases) >= 12, "too few queries"
import tempfile
# The store the tour records lives in a fresh directory of its own.
env = dict(os.environ, S="examples/office/office.yaml", SEMAP_BIN=semap,
           TMPDIR=tempfile.mkdtemp(dir=os.environ.get("WORK")))
bad = 0
for command, want in cases:
    shell = 'semap() { "$SEMAP_BIN" "$@"; }; ' + command
    run = subprocess.run(["bash", "-c", shell], capture_output=True, text=True,
                         env=env)
    got = [l.rstrip() for l in run.stdout.splitlines()]
    if "..." not in want:
        ok = got == want
    else:
        rest = iter(got)
        ok = (all(any(g == w for g in rest) for w in want if w != "...") and
              got[:1] == want[:1] and
              (want[-1] == "..." or got[-1:] == want[-1:]))
    ok = ok and run.stderr == ""
    print(("ok   " if ok else "FAIL ") + command)
    if not ok:
        bad += 1
        print("  want:", want, "\n  got:", got[:8], "\n  stderr:", run.stderr)
print(len(cases), "commands,", bad, "differ")
sys.exit(1 if bad else 0)
EOF
    ;;

  query_bad_input)
    # Each bad option: exit 2, one line on stderr naming the file, the
    # option and the value, nothing on stdout (a small scene: options are
    # checked the same whatever the scene).
    { scene_header; box_model; cat <<'EOF'
instances:
  - {name: box1, model: box}
  - {name: box2, model: box, pose: {xyz: [2, 0, 0], rpy: [0, 0, 0]}}
EOF
    } | write_scene small.yaml
    scene="$WORK/small.yaml"
    run query "$scene" --test within_range --subject Box --object Box --range 3
    expect_ok
    expect_line "^box1 +box2 +1$"
    run query "$scene" --test near --subject Box --object Box
    expect_bad_input "small.yaml" "--test" '"near"' "[bad_value]"
    run query "$scene" --test on --subject Box --object Box --geometry hull4d
    expect_bad_input "small.yaml" "--geometry" '"hull4d"' "[bad_value]"
    run query "$scene" --test within_range --subject Box --object Box --range -1
    expect_bad_input "small.yaml" "--range" "-1" "[bad_value]"
    run query "$scene" --test within_range --subject Box --object Box
    expect_bad_input "small.yaml" "within_range" "range" "[missing_field]"
    run query "$scene" --subject Box --nearest-to box1 --k x
    expect_bad_input "small.yaml" "--k" '"x"' "[bad_value]"
    run query "$scene" --test on --object Box
    expect_bad_input "small.yaml" "--subject" "required"
    run query "$scene" --test on --subject NoSuchClass --object Box
    expect_bad_input "small.yaml" "NoSuchClass" "[unknown_class]"
    run query "$scene" --test above --subject Box --object Box --geometry footprint2d
    expect_bad_input "small.yaml" "above" "footprint2d" "[bad_value]"
    run query "$scene" --test left_of --subject Box --object Box --scale -1
    expect_bad_input "small.yaml" "--scale" "-1" "[bad_value]"
    run query "$scene" --test above --subject Box --object Box --mode sideways
    expect_bad_input "small.yaml" "--mode" '"sideways"' "strict | relaxed"
    # on is strict by definition: it takes no mode.
    run query "$scene" --test on --subject Box --object Box --mode relaxed
    expect_bad_input "small.yaml" "--mode" 'takes no `mode`' "inside"
    run query "$scene" --subject Box --nearest-to no_such_thing
    expect_bad_input "small.yaml" "no_such_thing" "[unknown_frame]"
    run query "$WORK/no_such_scene.yaml" --test on --subject Box --object Box
    expect_bad_input "no_such_scene.yaml" "[file_not_found]"
    ;;

  query_bad_option_one_line)
    # An unknown option and an option without its value are bad input too:
    # one line, exit 2.
    run query "$SRC/examples/office/office.yaml" --test on --subject Mug --object Table --bogus
    expect_bad_input "--bogus"
    run query "$SRC/examples/office/office.yaml" --test on --subject Mug --object Table --gap
    expect_bad_input "--gap"
    ;;

  # ---- Command line -----------------------------------------------------------
  usage)
    run
    [[ $rc -eq 2 ]] || fail "no subcommand: expected 2, got $rc"
    run check
    [[ $rc -eq 2 ]] || fail "check without FILE: expected 2, got $rc"
    run check --help
    expect_ok
    expect_line "skip-unsupported-meshes"
    ;;

  # ---- navmap -------------------------------------------------------------
  navmap_files)  # the example's two levels, read back as map_server reads
    run navmap "$SRC/examples/navmap/navmap.yaml" "$SRC/examples/navmap/walk.jsonl" \
      --out "$WORK/maps" --pad Person=0.5 --json
    expect_ok
    [[ -f "$WORK/maps/map_ground.pgm" && -f "$WORK/maps/map_first.yaml" ]] \
      || fail "expected map_ground.pgm and map_first.yaml"
    "$PYTHON" "$SRC/tests/maps/check_map_server.py" "$WORK/out" --levels 2 \
      >"$WORK/check" 2>&1 || { cat "$WORK/check" >&2; fail "map_server reader"; }
    run navmap "$SRC/examples/office/office.yaml" --out "$WORK/office" --json
    expect_ok
    [[ -f "$WORK/office/map.pgm" && -f "$WORK/office/map.yaml" ]] \
      || fail "expected map.pgm and map.yaml for the one-level office"
    "$PYTHON" "$SRC/tests/maps/check_map_server.py" "$WORK/out" --levels 1 \
      >"$WORK/check" 2>&1 || { cat "$WORK/check" >&2; fail "map_server reader"; }
    ;;

  navmap_bad_input)  # exit 2, one line, no file written
    scene="$SRC/examples/navmap/navmap.yaml"
    expect_nothing_written() {
      [[ ! -e "$WORK/maps" ]] || fail "files written: $(ls "$WORK/maps")"
    }
    run navmap "$scene" --out "$WORK/maps" --resolution -1
    expect_bad_input "--resolution" "must be positive"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --band 2:1
    expect_bad_input "--band" "not below"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --band high
    expect_bad_input "--band" "Z0:Z1"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --pad Chiar=0.3
    expect_bad_input "--pad Chiar" "no class"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --pad Chair=wide
    expect_bad_input "--pad Chair" "not a number"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --pad Chair=-1
    expect_bad_input "--pad Chair" "negative"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --size 0,3
    expect_bad_input "--size" "positive"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --walls maybe
    expect_bad_input "--walls" "auto, on or off"; expect_nothing_written
    run navmap "$scene" --out "$WORK/maps" --wall-thickness 0
    expect_bad_input "--wall-thickness"; expect_nothing_written
    run navmap "$WORK/missing.yaml" --out "$WORK/maps"
    expect_bad_input "missing.yaml"; expect_nothing_written
    echo '{"pose": {"frame": "nobody", "xyz": [0, 0, 0]}}' >"$WORK/bad.jsonl"
    run navmap "$scene" "$WORK/bad.jsonl" --out "$WORK/maps"
    expect_bad_input "bad.jsonl" "nobody"; expect_nothing_written
    touch "$WORK/file"
    run navmap "$scene" --out "$WORK/file"
    expect_bad_input "--out" "not a directory"
    [[ ! -s "$WORK/file" ]] || fail "the file given as --out was written"
    ;;

  *)
    fail "unknown case $case_name"
    ;;
esac
echo "PASS: $case_name"
