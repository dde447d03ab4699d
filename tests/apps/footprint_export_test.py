#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""`semap query --with-pose/--with-geometry` and `semap export --format
geojson` checked by independent readers: the GeoJSON through Python's json
and a shape check of RFC 7946 written here (types, closed rings of at least
four positions, counter-clockwise exterior rings, finite numbers, feature
properties), the WKT through shapely (python3-shapely); every footprint
equals the convex hull of the scene's boxes as computed here from their
poses, and every pose the composition of the scene's poses. On the office
scene every instance is a feature and the default query output has no
extra columns. With --wgs84 the farm's footprints are WGS84 longitude and
latitude placed from its geodetic_origin. Bad input exits 2 with one line.

Usage: footprint_export_test.py SEMAP SOURCE_DIR WORK_DIR. Exits 77 when
this interpreter cannot import shapely (scripts/setup.sh installs it).
"""
import json
import math
import os
import sys

from cli_checks import Checks, run_program

try:
    from shapely import wkt as shapely_wkt
except ImportError as error:
    print(f"footprint_export_test: SKIPPED: cannot import shapely ({error}); "
          "scripts/setup.sh installs python3-shapely")
    sys.exit(77)

SEMAP, SRC, WORK = sys.argv[1:4]
os.makedirs(WORK, exist_ok=True)
TOL = 1e-9
checks = Checks("footprint_export_test")
check = checks.check

# Boxes (size x, y, z) and their poses (parent, x, y, z, yaw): the scene
# below and the truth the test computes footprints from.
BOXES = {
    "crate": (2.0, 1.0, 1.0),
    "plank": (3.0, 0.5, 0.2),
}
INSTANCES = [
    ("a", "crate", "map", (0.0, 0.0, 0.0, 0.0)),
    ("b", "crate", "map", (5.0, 1.0, 0.0, 0.5)),
    ("c", "plank", "b", (1.0, 0.0, 1.0, 0.3)),
    ("d", "plank", "map", (-4.0, 3.0, 0.5, -2.0)),
]


def run(*args, expect=0):
    return run_program(SEMAP, *args, expect=expect)


def write_scene():
    lines = ["semap: 1", "taxonomy:", "  Thing: null", "models:"]
    for name, (sx, sy, sz) in BOXES.items():
        lines += [f"  - name: {name}", "    class: Thing", "    links:",
                  "      - name: body", "        geometry:",
                  f"          - box: {{size: [{sx}, {sy}, {sz}]}}",
                  f"            origin: {{xyz: [0, 0, {sz / 2}]}}"]
    lines.append("instances:")
    for name, model, parent, (x, y, z, yaw) in INSTANCES:
        lines += [f"  - name: {name}", f"    model: {model}",
                  f"    parent: {parent}",
                  f"    pose: {{xyz: [{x}, {y}, {z}], rpy: [0, 0, {yaw}]}}"]
    path = os.path.join(WORK, "boxes.yaml")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path


def world_pose(name):
    """(x, y, z, yaw) of an instance in the map frame (yaw-only poses)."""
    for n, _, parent, (x, y, z, yaw) in INSTANCES:
        if n != name:
            continue
        if parent == "map":
            return (x, y, z, yaw)
        px, py, pz, pyaw = world_pose(parent)
        c, s = math.cos(pyaw), math.sin(pyaw)
        return (px + c * x - s * y, py + s * x + c * y, pz + z, pyaw + yaw)
    raise KeyError(name)


def hull(points):
    """Andrew's monotone chain, counter-clockwise, no repeated point."""
    pts = sorted(set((round(x, 12), round(y, 12)) for x, y in points))
    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def footprint(name):
    model = next(m for n, m, _, _ in INSTANCES if n == name)
    sx, sy, _ = BOXES[model]
    x, y, _, yaw = world_pose(name)
    c, s = math.cos(yaw), math.sin(yaw)
    corners = [(u * sx / 2, v * sy / 2) for u in (-1, 1) for v in (-1, 1)]
    return hull([(x + c * u - s * v, y + s * u + c * v) for u, v in corners])


def signed_area(ring):
    return sum(ring[i][0] * ring[i + 1][1] - ring[i + 1][0] * ring[i][1]
               for i in range(len(ring) - 1)) / 2


def same_polygon(got, want, what):
    """got: vertices (open); want: hull vertices; same set within TOL."""
    check(len(got) == len(want), f"{what}: {len(got)} vertices, want {len(want)}")
    for p in want:
        check(any(abs(p[0] - q[0]) < TOL and abs(p[1] - q[1]) < TOL for q in got),
              f"{what}: vertex {p} missing in {got}")


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def check_position(pos, what):
    check(isinstance(pos, list) and len(pos) in (2, 3) and all(map(is_number, pos)),
          f"{what}: position {pos} is not 2 or 3 finite numbers")


def check_geometry(g, what):
    """RFC 7946 section 3.1 for the kinds semap writes."""
    if g is None:
        return
    check(isinstance(g, dict) and set(g) == {"type", "coordinates"},
          f"{what}: geometry members {sorted(g) if isinstance(g, dict) else g}")
    kind, coords = g.get("type"), g.get("coordinates")
    if kind == "Point":
        check_position(coords, what)
    elif kind == "LineString":
        check(len(coords) >= 2, f"{what}: LineString of {len(coords)} positions")
        for p in coords:
            check_position(p, what)
    elif kind == "Polygon":
        check(isinstance(coords, list) and len(coords) >= 1, f"{what}: no ring")
        for i, ring in enumerate(coords):
            for p in ring:
                check_position(p, what)
            check(len(ring) >= 4, f"{what}: ring of {len(ring)} positions")
            check(ring[0] == ring[-1], f"{what}: ring not closed")
            area = signed_area(ring)
            # Exterior rings counter-clockwise, holes clockwise (3.1.6).
            check(area > 0 if i == 0 else area < 0,
                  f"{what}: ring {i} has signed area {area}")
    else:
        check(False, f"{what}: geometry type {kind!r}")


def check_feature_collection(doc, what):
    check(doc.get("type") == "FeatureCollection", f"{what}: type {doc.get('type')}")
    check(isinstance(doc.get("features"), list), f"{what}: no features list")
    for f in doc["features"]:
        name = f.get("properties", {}).get("name")
        check(f.get("type") == "Feature", f"{what} {name}: not a Feature")
        check("geometry" in f, f"{what} {name}: no geometry member")
        props = f.get("properties")
        check(isinstance(props, dict) and
              all(isinstance(props.get(k), str) for k in ("name", "class", "model")),
              f"{what} {name}: properties {props}")
        check_geometry(f.get("geometry"), f"{what} {name}")


def test_geojson_boxes(scene):
    doc = json.loads(run("export", scene, "--format", "geojson").stdout)
    check_feature_collection(doc, "boxes")
    names = [f["properties"]["name"] for f in doc["features"]]
    check(names == sorted(n for n, _, _, _ in INSTANCES), f"features {names}")
    for f in doc["features"]:
        name = f["properties"]["name"]
        check(f["properties"]["class"] == "Thing", f"{name}: class")
        model = next(m for n, m, _, _ in INSTANCES if n == name)
        check(f["properties"]["model"] == model, f"{name}: model")
        ring = f["geometry"]["coordinates"][0]
        same_polygon(ring[:-1], footprint(name), f"geojson {name}")


def test_geojson_after_updates(scene):
    stream = os.path.join(WORK, "move.jsonl")
    with open(stream, "w") as f:
        f.write('{"pose": {"frame": "b", "xyz": [10, -2, 0], "rpy": [0, 0, 1.0]}}\n')
    doc = json.loads(run("export", scene, stream, "--format", "geojson").stdout)
    saved = list(INSTANCES)
    INSTANCES[1] = ("b", "crate", "map", (10.0, -2.0, 0.0, 1.0))
    for f in doc["features"]:
        name = f["properties"]["name"]
        same_polygon(f["geometry"]["coordinates"][0][:-1], footprint(name),
                     f"geojson after the move {name}")
    INSTANCES[:] = saved


def test_query_extras(scene):
    p = run("query", scene, "--test", "max_distance", "--subject", "a,c",
            "--object", "b,d", "--json", "--with-pose", "--with-geometry", "wkt")
    rows = [json.loads(line) for line in p.stdout.splitlines()]
    check(len(rows) == 4, f"{len(rows)} rows, want 4")
    for row in rows:
        for role in ("subject", "object"):
            name = row[role]
            x, y, z, yaw = world_pose(name)
            pose = row[role + "_pose"]
            check(all(abs(u - v) < TOL for u, v in zip(pose["xyz"], (x, y, z))),
                  f"{name}: xyz {pose['xyz']}, want {(x, y, z)}")
            want_q = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
            q = pose["quat"]
            sign = 1 if q[3] * want_q[3] + q[2] * want_q[2] >= 0 else -1
            check(all(abs(sign * u - v) < TOL for u, v in zip(q, want_q)),
                  f"{name}: quat {q}, want {want_q}")
            shape = shapely_wkt.loads(row[role + "_geometry"])
            check(shape.geom_type == "Polygon" and shape.is_valid,
                  f"{name}: WKT {row[role + '_geometry']}")
            coords = list(shape.exterior.coords)
            check(coords[0] == coords[-1], f"{name}: WKT ring not closed")
            check(shape.exterior.is_ccw, f"{name}: WKT ring not counter-clockwise")
            same_polygon(coords[:-1], footprint(name), f"wkt {name}")
    # GeoJSON geometry inline, and the same footprints.
    p = run("query", scene, "--test", "max_distance", "--subject", "a",
            "--object", "c", "--json", "--with-geometry", "geojson")
    row = json.loads(p.stdout)
    check("subject_pose" not in row, "--with-geometry alone added a pose")
    check_geometry(row["object_geometry"], "query geojson c")
    same_polygon(row["object_geometry"]["coordinates"][0][:-1], footprint("c"),
                 "query geojson c")
    # Nearest queries carry them too.
    p = run("query", scene, "--subject", "*", "--nearest-to", "a", "--k", "1",
            "--json", "--with-pose")
    row = json.loads(p.stdout)
    check(row.get("subject_pose", {}).get("xyz") is not None, f"nearest: {row}")


def test_office():
    scene = os.path.join(SRC, "examples/office/office.yaml")
    doc = json.loads(run("export", scene, "--format", "geojson").stdout)
    check_feature_collection(doc, "office")
    check(len(doc["features"]) == 300, f"office: {len(doc['features'])} features")
    base = ["query", scene, "--test", "on", "--subject", "Mug", "--object", "Table"]
    plain = run(*base).stdout.splitlines()
    check(plain[0].split() == ["subject", "object", "value"],
          f"default header {plain[0]!r}")
    extra = run(*base, "--with-pose", "--with-geometry", "wkt").stdout.splitlines()
    check(extra[0].split() == ["subject", "object", "value", "subject_pose",
                               "subject_geometry", "object_pose", "object_geometry"],
          f"extended header {extra[0]!r}")
    check(len(extra) == len(plain), "extras changed the number of rows")
    for line in run(*base, "--json").stdout.splitlines():
        check(set(json.loads(line)) <= {"test", "subject", "object", "value"},
              f"default JSON line {line}")


def test_wgs84():
    """With the farm's geodetic_origin: [lon, lat] positions, rings still
    closed and counter-clockwise, field_1's corner (0, 0) at the origin and
    its (400, 300) corner where 400 m east and 300 m north of it lie."""
    farm = os.path.join(SRC, "examples/agriculture/farm.yaml")
    doc = json.loads(run("export", farm, "--format", "geojson", "--wgs84").stdout)
    check_feature_collection(doc, "farm wgs84")
    field = next(f for f in doc["features"] if f["properties"]["name"] == "field_1")
    ring = field["geometry"]["coordinates"][0]
    lon0, lat0 = 8.05, 52.2833
    check(any(abs(lon - lon0) < 1e-12 and abs(lat - lat0) < 1e-12 for lon, lat in ring),
          f"field_1: no corner at the origin in {ring}")
    # Metres per degree on WGS84 at 52.2833 N (meridian and parallel radii
    # of curvature), to 1e-4 relative: enough to place the far corner.
    a, f = 6378137.0, 1 / 298.257223563
    e2 = f * (2 - f)
    s = math.sin(math.radians(lat0))
    n = a / math.sqrt(1 - e2 * s * s)
    m = a * (1 - e2) / (1 - e2 * s * s) ** 1.5
    want = (lon0 + math.degrees(400 / (n * math.cos(math.radians(lat0)))),
            lat0 + math.degrees(300 / m))
    check(any(abs(lon - want[0]) < 1e-6 and abs(lat - want[1]) < 1e-6 for lon, lat in ring),
          f"field_1: no corner near {want} in {ring}")
    metres = json.loads(run("export", farm, "--format", "geojson").stdout)
    check(len(metres["features"]) == len(doc["features"]), "wgs84 changed the features")


def test_bad_input(scene):
    for args, needle in [
        (["query", scene, "--test", "max_distance", "--subject", "a",
          "--object", "b", "--with-geometry", "svg"], "wkt or geojson"),
        (["export", scene, "--format", "kml"], "turtle, ntriples or geojson"),
        (["export", scene, "--format", "geojson", "--wgs84"], "no geodetic_origin"),
        (["export", scene, "--format", "turtle", "--wgs84"], "goes with --format geojson"),
    ]:
        p = run(*args, expect=2)
        check(p.stdout == "", f"{args}: output on stdout")
        check(len(p.stderr.splitlines()) == 1 and needle in p.stderr,
              f"{args}: stderr {p.stderr!r}")


scene_path = write_scene()
test_geojson_boxes(scene_path)
test_geojson_after_updates(scene_path)
test_query_extras(scene_path)
test_bad_input(scene_path)
test_wgs84()
test_office()
checks.finish()
