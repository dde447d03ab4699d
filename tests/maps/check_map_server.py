#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# An independent reader of nav2 map_server files: parses each map.yaml with
# PyYAML and its image as a netpbm PGM (magic P5, white space and # comments
# between the header fields, maxval < 256 so one byte per sample, rows top
# first), checks the fields map_server's loader requires, reads every pixel
# back with the loader's trinary rule (occ = 1 - p / 255; occupied when
# occ > occupied_thresh, free when occ < free_thresh, else unknown) and
# compares the counts with `semap navmap --json`'s summary.
#   check_map_server.py SUMMARY.json [--levels N]
import json
import os
import sys

import yaml

REQUIRED = ["image", "resolution", "origin", "negate", "occupied_thresh",
            "free_thresh"]


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def read_pgm(path):
    data = open(path, "rb").read()
    pos = 0
    fields = []
    if data[:2] != b"P5":
        fail(f"{path}: magic is {data[:2]!r}, not P5")
    pos = 2
    while len(fields) < 3:
        # White space, then an optional comment to the end of its line.
        if pos >= len(data):
            fail(f"{path}: header ends early")
        c = data[pos:pos + 1]
        if c in b" \t\r\n\v\f":
            pos += 1
        elif c == b"#":
            while pos < len(data) and data[pos:pos + 1] not in b"\r\n":
                pos += 1
        else:
            start = pos
            while pos < len(data) and data[pos:pos + 1].isdigit():
                pos += 1
            if start == pos:
                fail(f"{path}: header field is not a decimal number")
            fields.append(int(data[start:pos]))
    # Exactly one white-space character ends the header.
    if data[pos:pos + 1] not in b" \t\r\n\v\f":
        fail(f"{path}: no white space after maxval")
    pos += 1
    width, height, maxval = fields
    if not (0 < maxval < 256):
        fail(f"{path}: maxval {maxval} is not one byte")
    body = data[pos:]
    if len(body) != width * height:
        fail(f"{path}: {len(body)} bytes of raster for {width}x{height}")
    return width, height, maxval, body


def check_level(level):
    yaml_path = level["yaml"]
    doc = yaml.safe_load(open(yaml_path))
    for key in REQUIRED:
        if key not in doc:
            fail(f"{yaml_path}: no '{key}'")
    if doc.get("mode", "trinary") != "trinary":
        fail(f"{yaml_path}: mode {doc['mode']}")
    if not (isinstance(doc["origin"], list) and len(doc["origin"]) == 3):
        fail(f"{yaml_path}: origin is not [x, y, yaw]")
    if doc["negate"] not in (0, 1):
        fail(f"{yaml_path}: negate {doc['negate']}")
    occ_t, free_t = float(doc["occupied_thresh"]), float(doc["free_thresh"])
    if not (0.0 <= free_t < occ_t <= 1.0):
        fail(f"{yaml_path}: thresholds {free_t} {occ_t}")
    if abs(float(doc["resolution"]) - level["resolution"]) > 1e-12:
        fail(f"{yaml_path}: resolution differs from the summary")
    if [float(v) for v in doc["origin"]] != [level["origin"][0],
                                             level["origin"][1], 0.0]:
        fail(f"{yaml_path}: origin differs from the summary")
    image = doc["image"]
    if not os.path.isabs(image):
        image = os.path.join(os.path.dirname(yaml_path), image)
    width, height, maxval, body = read_pgm(image)
    if (width, height) != (level["width"], level["height"]):
        fail(f"{image}: {width}x{height}, summary says "
             f"{level['width']}x{level['height']}")
    counts = {"occupied": 0, "free": 0, "unknown": 0}
    values = set()
    for p in body:
        values.add(p)
        shade = p / maxval
        occ = shade if doc["negate"] else 1.0 - shade
        if occ > occ_t:
            counts["occupied"] += 1
        elif occ < free_t:
            counts["free"] += 1
        else:
            counts["unknown"] += 1
    if not values <= {0, 205, 254}:
        fail(f"{image}: pixel values {sorted(values)} beyond 0, 205, 254")
    for key, n in counts.items():
        if n != level[key]:
            fail(f"{image}: map_server reads {n} {key} cells, "
                 f"the summary says {level[key]}")
    return counts


def main():
    summary = json.load(open(sys.argv[1]))
    levels = summary["levels"]
    if "--levels" in sys.argv:
        want = int(sys.argv[sys.argv.index("--levels") + 1])
        if len(levels) != want:
            fail(f"{len(levels)} levels, expected {want}")
    for level in levels:
        c = check_level(level)
        if c["occupied"] == 0 or c["free"] == 0:
            fail(f"level {level['level']}: no occupied or no free cell")
        print(f"level {level['level']}: {c}")


if __name__ == "__main__":
    main()
