#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Writes examples/arm/reach.jsonl: the Panda on the desk reaches from its
ready pose over the desk to the mug, back, then into the shelf on its left
and back, as `joints` lines of the update stream (one line a step, 20 steps
a second of motion, `t` in seconds). Joint positions are linear between the
key poses below. With --where it prints, for each key pose, the grasp
target's position in the arm's base frame (forward kinematics of
franka_panda/panda.urdf, computed here), which is how arm.yaml places the
mug and the shelf. The output is the same on every run.

Usage: generate_reach.py [--where] > reach.jsonl
"""
import math
import os
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
JOINTS = [f"panda_joint{i}" for i in range(1, 8)]
READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
OVER_MUG = [0.0, 0.35, 0.0, -2.0, 0.0, 2.35, 0.785]
INTO_SHELF = [1.5708, 0.25, 0.0, -1.5, 0.0, 1.75, 0.785]
STEPS = 20  # per segment


def compose(a, b):
    """4x4 homogeneous product a * b (lists of rows)."""
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)]
            for i in range(4)]


def transform(R, t):
    return [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0, 0, 0, 1]]


def axis_angle(axis, angle):
    x, y, z = axis
    c, s, v = math.cos(angle), math.sin(angle), 1 - math.cos(angle)
    return [[c + x * x * v, x * y * v - z * s, x * z * v + y * s],
            [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
            [z * x * v - y * s, z * y * v + x * s, c + z * z * v]]


def rpy_matrix(r, p, y):
    """URDF's fixed-axis roll, pitch, yaw: Rz(y) * Ry(p) * Rx(r)."""
    def mul(a, b):
        return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)]
                for i in range(3)]
    return mul(axis_angle([0, 0, 1], y),
               mul(axis_angle([0, 1, 0], p), axis_angle([1, 0, 0], r)))


def chain(urdf, tip):
    """The joints from the root to `tip`: (name, type, origin, axis)."""
    by_child = {}
    for j in urdf.findall("joint"):
        o = j.find("origin")
        xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
        rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
        a = j.find("axis")
        axis = [float(v) for v in (a.get("xyz") if a is not None else "1 0 0").split()]
        by_child[j.find("child").get("link")] = (
            j.get("name"), j.get("type"), transform(rpy_matrix(*rpy), xyz), axis,
            j.find("parent").get("link"))
    out, link = [], tip
    while link in by_child:
        name, kind, origin, axis, parent = by_child[link]
        out.append((name, kind, origin, axis))
        link = parent
    return list(reversed(out))


def grasp_target(q):
    urdf = ET.parse(os.path.join(HERE, "franka_panda/panda.urdf")).getroot()
    X = transform([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 0])
    positions = dict(zip(JOINTS, q))
    for name, kind, origin, axis in chain(urdf, "panda_grasptarget"):
        X = compose(X, origin)
        if kind in ("revolute", "continuous"):
            X = compose(X, transform(axis_angle(axis, positions[name]), [0, 0, 0]))
    return [X[0][3], X[1][3], X[2][3]]


def main():
    keys = [READY, OVER_MUG, READY, INTO_SHELF, READY]
    if "--where" in sys.argv:
        for name, q in [("ready", READY), ("over_mug", OVER_MUG),
                        ("into_shelf", INTO_SHELF)]:
            x, y, z = grasp_target(q)
            print(f"{name}: grasp target at [{x:.4f}, {y:.4f}, {z:.4f}] in the base frame")
        return
    t = 0.0
    for a, b in zip(keys, keys[1:]):
        for step in range(1, STEPS + 1):
            t += 1.0 / STEPS
            u = step / STEPS
            q = {j: round(x + (y - x) * u, 6) for j, x, y in zip(JOINTS, a, b)}
            line = ('{"t": %.2f, "joints": {"instance": "panda", "positions": {%s}}}'
                    % (t, ", ".join(f'"{j}": {q[j]:.6f}' for j in JOINTS)))
            print(line)


if __name__ == "__main__":
    main()
