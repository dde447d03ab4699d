#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""`semap render` checked by an independent reader: the SVG parses with
xml.etree; it has exactly one polygon per instance that has a footprint;
each polygon's points are the footprint this test computes from the
scene's boxes and room outline (rotated rectangles, to 1e-3 m); the titles
name the instances and their classes; rooms lie underneath the objects;
the plan is y up; the legend has one entry per colour group. After an
update stream the moved mug is drawn where the stream put it. Bad input
exits 2 with one line on stderr and writes nothing.

Usage: plan_svg_test.py SEMAP WORK_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

SEMAP, WORK = sys.argv[1:3]
NS = {"svg": "http://www.w3.org/2000/svg"}
TOLERANCE = 1e-3  # m; the SVG writes 4 decimals

TABLE = (1.6, 0.8, 0.75)
MUG = (0.08, 0.08, 0.1)
ROOM = [(0, 0), (6, 0), (6, 4), (0, 4)]
# name: (model, x, y, z, yaw)
INSTANCES = {
    "room_a": ("office", 0.0, 0.0, 0.0, 0.0),
    "desk_1": ("table", 2.0, 1.5, 0.0, 0.3),
    "desk_2": ("table", 4.5, 2.8, 0.0, 1.2),
    "mug_1": ("mug", 2.1, 1.6, 0.75, 0.7),
    "marker": ("marker", 1.0, 1.0, 0.0, 0.0),
}
CLASSES = {"office": "Office", "table": "DeskTable", "mug": "Mug",
           "marker": "Marker"}
MOVED = ("mug_1", 4.4, 2.9, 0.75, -0.4)

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)


def scene_text():
    scene = {
        "semap": 1,
        "taxonomy": {"Object": None, "Furniture": "Object",
                     "Table": "Furniture", "DeskTable": "Table",
                     "Container": "Object", "Mug": "Container",
                     "Room": None, "Office": "Room"},
        "models": [
            {"name": "office", "class": "Office", "links": [{
                "name": "space",
                "geometry": [{"polygon": {"points": [list(p) for p in ROOM],
                                          "height": 3}}]}]},
            {"name": "table", "class": "DeskTable", "links": [{
                "name": "top", "geometry": [{
                    "box": {"size": list(TABLE)},
                    "origin": {"xyz": [0, 0, TABLE[2] / 2]}}]}]},
            {"name": "mug", "class": "Mug", "links": [{
                "name": "body", "geometry": [{
                    "box": {"size": list(MUG)},
                    "origin": {"xyz": [0, 0, MUG[2] / 2]}}]}]},
            {"name": "marker", "class": "Marker", "links": [{"name": "base"}]},
        ],
        "instances": [
            {"name": name, "model": model,
             "pose": {"xyz": [x, y, z], "rpy": [0, 0, yaw]}}
            for name, (model, x, y, z, yaw) in INSTANCES.items()],
        "relations": [
            {"name": "mug_on_table", "test": "on",
             "subject": {"class": "Mug", "geometry": "aabb3d"},
             "object": {"class": "Table", "geometry": "aabb3d"}},
        ],
    }
    return json.dumps(scene, indent=1)


def rectangle(cx, cy, sx, sy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    return [(cx + c * dx - s * dy, cy + s * dx + c * dy)
            for dx, dy in ((-sx / 2, -sy / 2), (sx / 2, -sy / 2),
                           (sx / 2, sy / 2), (-sx / 2, sy / 2))]


def expected_footprint(model, x, y, yaw):
    if model == "office":
        return [(x + px, y + py) for px, py in ROOM]
    size = TABLE if model == "table" else MUG
    return rectangle(x, y, size[0], size[1], yaw)


def parse_points(text):
    return [tuple(float(v) for v in pair.split(",")) for pair in text.split()]


def same_polygon(actual, expected):
    """Same vertices (any start, either orientation) to TOLERANCE."""
    if len(actual) != len(expected):
        return False
    for e in expected:
        if min(math.dist(e, a) for a in actual) > TOLERANCE:
            return False
    return True


def render(args, out):
    if os.path.exists(out):
        os.remove(out)
    return subprocess.run([SEMAP, "render", *args, "--svg", out],
                          capture_output=True, text=True, timeout=120)


def polygons(root):
    return root.findall(".//svg:polygon", NS)


def check_plan(svg_path, where):
    tree = ET.parse(svg_path)  # raises on a document that is not well-formed
    root = tree.getroot()
    check(root.tag == "{http://www.w3.org/2000/svg}svg", f"{where}: root is {root.tag}")
    plan = root.find("svg:g[@id='plan']", NS)
    check(plan is not None and plan.get("transform") == "scale(1,-1)",
          f"{where}: no y-up plan group")
    polys = polygons(root)
    names = [p.get("data-name") for p in polys]
    with_footprint = [n for n, v in INSTANCES.items() if v[0] != "marker"]
    check(sorted(names) == sorted(with_footprint),
          f"{where}: polygons {sorted(names)}, expected one each for "
          f"{sorted(with_footprint)}")
    for poly in polys:
        name = poly.get("data-name")
        model = INSTANCES[name][0]
        title = poly.find("svg:title", NS)
        check(title is not None and title.text == f"{name} ({CLASSES[model]})",
              f"{where}: {name}'s title is "
              f"{None if title is None else title.text!r}")
        check(poly.get("data-class") == CLASSES[model],
              f"{where}: {name}'s data-class {poly.get('data-class')}")
    rooms = [p.get("data-name") for p in root.findall(
        ".//svg:g[@id='rooms']/svg:polygon", NS)]
    check(rooms == ["room_a"], f"{where}: rooms group holds {rooms}")
    order = [p.get("data-name") for p in polys]
    check(order and order[0] == "room_a", f"{where}: room not drawn first: {order}")
    by_name = {p.get("data-name"): p for p in polys}
    # One colour per group, a legend entry per group.
    fills = {n: by_name[n].get("fill") for n in by_name}
    check(fills["desk_1"] == fills["desk_2"], f"{where}: desks differ in colour")
    check(len({fills["desk_1"], fills["mug_1"], fills["room_a"]}) == 3,
          f"{where}: groups share a colour: {fills}")
    legend = [t.text for t in root.findall(".//svg:g[@id='legend']/svg:text", NS)]
    check(legend == ["Container", "Furniture", "Office"],
          f"{where}: legend {legend}")
    scale = root.findall(".//svg:g[@id='scale']/svg:text", NS)
    check(len(scale) == 1 and scale[0].text.endswith(" m"),
          f"{where}: no scale bar label")
    return by_name


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    scene = os.path.join(WORK, "plan.json")
    with open(scene, "w") as f:
        f.write(scene_text())
    out = os.path.join(WORK, "plan.svg")

    r = render([scene], out)
    check(r.returncode == 0, f"render exited {r.returncode}: {r.stderr}")
    by_name = check_plan(out, "scene")
    for name, (model, x, y, _, yaw) in INSTANCES.items():
        if model == "marker" or name not in by_name:
            continue
        actual = parse_points(by_name[name].get("points"))
        expected = expected_footprint(model, x, y, yaw)
        check(same_polygon(actual, expected),
              f"{name}: points {actual}, expected {expected}")

    # After an update stream: the mug where the stream put it.
    updates = os.path.join(WORK, "move.jsonl")
    name, x, y, z, yaw = MOVED
    with open(updates, "w") as f:
        f.write(json.dumps({"pose": {"frame": name, "xyz": [x, y, z],
                                     "quat": [0, 0, math.sin(yaw / 2),
                                              math.cos(yaw / 2)]}}) + "\n")
    r = render([scene, updates], out)
    check(r.returncode == 0, f"render with updates exited {r.returncode}: {r.stderr}")
    by_name = check_plan(out, "after the stream")
    actual = parse_points(by_name[name].get("points"))
    expected = expected_footprint("mug", x, y, yaw)
    check(same_polygon(actual, expected),
          f"moved {name}: points {actual}, expected {expected}")

    # Bad input: exit 2, one line, nothing written.
    bad_stream = os.path.join(WORK, "bad.jsonl")
    with open(bad_stream, "w") as f:
        f.write('{"pose": {"frame": "no_such_frame", "xyz": [0, 0, 0]}}\n')
    for args, what in (([os.path.join(WORK, "missing.yaml")], "missing scene"),
                       ([scene, bad_stream], "unknown frame in the stream"),
                       ([scene, os.path.join(WORK, "missing.jsonl")],
                        "missing stream")):
        r = render(args, out)
        lines = r.stderr.strip().splitlines()
        check(r.returncode == 2, f"{what}: exit {r.returncode}, expected 2")
        check(len(lines) == 1, f"{what}: stderr has {len(lines)} lines: {r.stderr!r}")
        check(not os.path.exists(out), f"{what}: {out} was written")
    r = subprocess.run([SEMAP, "render", scene], capture_output=True, text=True)
    check(r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1,
          f"no --svg: exit {r.returncode}, stderr {r.stderr!r}")

    if failures:
        print("\n".join("FAIL: " + f for f in failures))
        return 1
    print("plan_svg_test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
