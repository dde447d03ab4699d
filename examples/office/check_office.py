#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
# Smoke check for scenes written by semap-office-gen: parses the YAML or JSON
# file, resolves every instance's links and geometries to world coordinates
# (forward kinematics over the model's joints, parent frames followed), and
# checks the generator's promises: counts and names, every object that does
# not stand on the floor rests exactly on a supporting surface (teapot_hover
# 0.5 m above its table), no two objects' primitives interpenetrate (boxes,
# cylinders, spheres and meshes compared as oriented boxes), chairs pushed
# under tables overlap them as whole-body boxes but not link by link (paper
# Fig. 11), and the straddlers cross two rooms. Standard library (and PyYAML
# for .yaml files) only. Usage: check_office.py scene.{yaml,json}
import json
import math
import sys
from collections import defaultdict

EPS = 1e-6
NAMED = ["teapot_hover", "conference_table_fig8", "conference_chair_away",
         "conference_chair_opposite", "conference_chair_under", "desk_fig11",
         "chair_under_desk", "teapot_on_desk", "mug_fig11", "plant_straddle",
         "bin_straddle", "shelf_straddle"]


def rpy_matrix(r, p, y):
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p),
                              math.sin(p), math.cos(y), math.sin(y))
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def axis_angle(axis, a):
    n = math.sqrt(sum(c * c for c in axis))
    x, y, z = (c / n for c in axis)
    c, s, t = math.cos(a), math.sin(a), 1 - math.cos(a)
    return [[t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c]]


def mat_mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)]
            for i in range(3)]


def mat_vec(a, v):
    return [sum(a[i][k] * v[k] for k in range(3)) for i in range(3)]


def compose(t1, t2):
    r1, p1 = t1
    r2, p2 = t2
    return (mat_mul(r1, r2), [a + b for a, b in zip(p1, mat_vec(r1, p2))])


IDENTITY = ([[1, 0, 0], [0, 1, 0], [0, 0, 1]], [0.0, 0.0, 0.0])


def origin_tf(o):
    if not o:
        return IDENTITY
    return (rpy_matrix(*o.get("rpy", [0, 0, 0])), list(o.get("xyz", [0, 0, 0])))


def pose_tf(p):
    if "quat" in p:
        x, y, z, w = p["quat"]
        r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w),
              2 * (x * z + y * w)],
             [2 * (x * y + z * w), 1 - 2 * (x * x + z * z),
              2 * (y * z - x * w)],
             [2 * (x * z - y * w), 2 * (y * z + x * w),
              1 - 2 * (x * x + y * y)]]
        return (r, list(p["xyz"]))
    return (rpy_matrix(*p.get("rpy", [0, 0, 0])), list(p["xyz"]))


def link_transforms(model, positions):
    """Transform of each link in the model frame, for the given joints."""
    joints = model.get("joints", [])
    children = {j["child"] for j in joints}
    roots = [l["name"] for l in model["links"] if l["name"] not in children]
    assert len(roots) == 1, (model["name"], roots)
    tf = {roots[0]: IDENTITY}
    pending = list(joints)
    while pending:
        rest = []
        for j in pending:
            if j["parent"] not in tf:
                rest.append(j)
                continue
            t = compose(tf[j["parent"]], origin_tf(j.get("origin")))
            q = positions.get(j["name"], 0.0)
            if j["type"] in ("revolute", "continuous"):
                t = compose(t, (axis_angle(j["axis"], q), [0, 0, 0]))
                if j["type"] == "revolute":
                    lim = j["limits"]
                    assert lim["lower"] - EPS <= q <= lim["upper"] + EPS, j
            elif j["type"] == "prismatic":
                t = compose(t, (IDENTITY[0], [c * q for c in j["axis"]]))
            tf[j["child"]] = t
        assert len(rest) < len(pending), model["name"]
        pending = rest
    return tf


def primitive_box(g):
    """(centre, half extents) of a geometry entry in its own frame."""
    if "box" in g:
        return [0, 0, 0], [s / 2 for s in g["box"]["size"]]
    if "cylinder" in g:
        c = g["cylinder"]
        return [0, 0, 0], [c["radius"], c["radius"], c["length"] / 2]
    if "sphere" in g:
        r = g["sphere"]["radius"]
        return [0, 0, 0], [r, r, r]
    if "mesh" in g:
        v = g["mesh"]["vertices"]
        lo = [min(p[i] for p in v) for i in range(3)]
        hi = [max(p[i] for p in v) for i in range(3)]
        return ([(a + b) / 2 for a, b in zip(lo, hi)],
                [(b - a) / 2 for a, b in zip(lo, hi)])
    return None


class Obb:
    def __init__(self, tf, centre, half):
        r, p = tf
        self.c = [a + b for a, b in zip(p, mat_vec(r, centre))]
        self.axes = [[r[0][i], r[1][i], r[2][i]] for i in range(3)]
        self.h = half
        ext = [sum(abs(self.axes[k][i]) * half[k] for k in range(3))
               for i in range(3)]
        self.lo = [self.c[i] - ext[i] for i in range(3)]
        self.hi = [self.c[i] + ext[i] for i in range(3)]


def boxes_overlap(lo1, hi1, lo2, hi2, eps=EPS):
    return all(lo1[i] < hi2[i] - eps and lo2[i] < hi1[i] - eps
               for i in range(3))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0]]


def obb_overlap(a, b):
    """Separating axis test; touching (depth below EPS) is not overlap."""
    d = [y - x for x, y in zip(a.c, b.c)]
    axes = a.axes + b.axes + [cross(u, v) for u in a.axes for v in b.axes]
    for ax in axes:
        n = math.sqrt(sum(c * c for c in ax))
        if n < 1e-9:
            continue
        ax = [c / n for c in ax]
        ra = sum(a.h[k] * abs(sum(a.axes[k][i] * ax[i] for i in range(3)))
                 for k in range(3))
        rb = sum(b.h[k] * abs(sum(b.axes[k][i] * ax[i] for i in range(3)))
                 for k in range(3))
        if abs(sum(d[i] * ax[i] for i in range(3))) >= ra + rb - EPS:
            return False
    return True


def point_in_polygon(x, y, poly):
    inside = False
    for i in range(len(poly)):
        x1, y1 = poly[i]
        x2, y2 = poly[(i + 1) % len(poly)]
        if (y1 > y) != (y2 > y):
            if x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
                inside = not inside
    return inside


def main(path):
    with open(path) as f:
        if path.endswith(".json"):
            scene = json.load(f)
        else:
            import yaml
            scene = yaml.safe_load(f)
    errors = []
    assert scene["semap"] == 1
    models = {m["name"]: m for m in scene["models"]}
    room_models = [m for m in models.values()
                   if any("polygon" in g for l in m["links"]
                          for g in l["geometry"])]
    print(f"models: {len(models)} ({len(room_models)} room models, "
          f"{len(models) - len(room_models)} object models)")
    if len(models) - len(room_models) != 35:
        errors.append("expected 35 object models")
    tax = scene["taxonomy"]
    for m in models.values():
        if m["class"] not in tax:
            errors.append(f"class {m['class']} not in taxonomy")

    def is_a(cls, ancestor):
        while cls:
            if cls == ancestor:
                return True
            cls = tax.get(cls)
        return False

    insts = scene["instances"]
    by_name = {}
    for i in insts:
        if i["name"] in by_name:
            errors.append(f"duplicate name {i['name']}")
        by_name[i["name"]] = i
        if i["model"] not in models:
            errors.append(f"{i['name']}: unknown model {i['model']}")
    print(f"instances: {len(insts)}")
    for n in NAMED:
        if n not in by_name:
            errors.append(f"named instance {n} missing")

    world = {}

    def world_tf(name):
        if name not in world:
            i = by_name[name]
            t = pose_tf(i["pose"])
            parent = i.get("parent", "map")
            if parent != "map":
                t = compose(world_tf(parent), t)
            world[name] = t
        return world[name]

    # Primitives of every object, grouped by link, in world coordinates.
    prims = {}
    local_prims = {}  # the same in the instance frame
    rooms = []
    for i in insts:
        m = models[i["model"]]
        t = world_tf(i["name"])
        if m in room_models:
            poly = m["links"][0]["geometry"][0]["polygon"]
            pts = [mat_vec(t[0], [p[0], p[1], 0]) for p in poly["points"]]
            rooms.append((i["name"], [(p[0] + t[1][0], p[1] + t[1][1])
                                      for p in pts], t[1][2]))
            continue
        links = link_transforms(m, i.get("joints", {}))
        out = []
        local = []
        for l in m["links"]:
            lt = links[l["name"]]
            for g in l["geometry"]:
                c, h = primitive_box(g)
                gt = compose(lt, origin_tf(g.get("origin")))
                out.append((l["name"], Obb(compose(t, gt), c, h)))
                local.append((l["name"], Obb(gt, c, h)))
        prims[i["name"]] = out
        local_prims[i["name"]] = local

    def body_box(name):
        lo = [min(o.lo[k] for _, o in prims[name]) for k in range(3)]
        hi = [max(o.hi[k] for _, o in prims[name]) for k in range(3)]
        return lo, hi

    def obbs(name, per_link):
        """Oriented boxes (instance axes) of the body or of each link."""
        groups = defaultdict(list)
        for l, o in local_prims[name]:
            groups[l if per_link else ""].append(o)
        out = []
        for os_ in groups.values():
            lo = [min(o.lo[k] for o in os_) for k in range(3)]
            hi = [max(o.hi[k] for o in os_) for k in range(3)]
            out.append(Obb(world_tf(name),
                           [(a + b) / 2 for a, b in zip(lo, hi)],
                           [(b - a) / 2 for a, b in zip(lo, hi)]))
        return out

    def link_boxes(name):
        boxes = defaultdict(lambda: [[1e18] * 3, [-1e18] * 3])
        for l, o in prims[name]:
            b = boxes[l]
            b[0] = [min(x, y) for x, y in zip(b[0], o.lo)]
            b[1] = [max(x, y) for x, y in zip(b[1], o.hi)]
        return boxes

    # Interpenetration, on a 1 m grid of whole-body boxes.
    grid = defaultdict(list)
    boxes = {n: body_box(n) for n in prims}
    for n, (lo, hi) in boxes.items():
        for gx in range(math.floor(lo[0]), math.floor(hi[0]) + 1):
            for gy in range(math.floor(lo[1]), math.floor(hi[1]) + 1):
                grid[(gx, gy, math.floor(lo[2] / 3.5 + 1e-6))].append(n)
    candidate = set()
    for cell in grid.values():
        for a in range(len(cell)):
            for b in range(a + 1, len(cell)):
                candidate.add(tuple(sorted((cell[a], cell[b]))))
    box_pairs = [p for p in candidate
                 if boxes_overlap(*boxes[p[0]], *boxes[p[1]])]
    penetrating = []
    for a, b in sorted(box_pairs):
        for _, oa in prims[a]:
            hit = False
            for _, ob in prims[b]:
                if boxes_overlap(oa.lo, oa.hi, ob.lo, ob.hi) and \
                        obb_overlap(oa, ob):
                    penetrating.append((a, b))
                    hit = True
                    break
            if hit:
                break
    print(f"whole-body 3D boxes overlapping: {len(box_pairs)} pairs; "
          f"primitives interpenetrating: {len(penetrating)} pairs")
    for a, b in penetrating[:20]:
        errors.append(f"{a} and {b} interpenetrate")

    # Chairs and tables: whole-body boxes versus link boxes (Fig. 11).
    def cls(n):
        return models[by_name[n]["model"]]["class"]
    chair_table = [(a, b) if is_a(cls(a), "Chair") else (b, a)
                   for a, b in box_pairs
                   if (is_a(cls(a), "Chair") and is_a(cls(b), "Table")) or
                   (is_a(cls(b), "Chair") and is_a(cls(a), "Table"))]
    link_hits = 0
    obb_hits = []
    obb_link_hits = 0
    for c, t in chair_table:
        lc, lt = link_boxes(c), link_boxes(t)
        if any(boxes_overlap(*x, *y) for x in lc.values() for y in lt.values()):
            link_hits += 1
        if obb_overlap(obbs(c, False)[0], obbs(t, False)[0]):
            obb_hits.append((c, t))
            if any(obb_overlap(x, y) for x in obbs(c, True)
                   for y in obbs(t, True)):
                obb_link_hits += 1
                errors.append(f"{c} meets {t} link-wise (obb3d)")
    print(f"chair/table pairs: whole-body aabb3d intersect {len(chair_table)}, "
          f"of them link aabb3d intersect {link_hits}; whole-body obb3d "
          f"intersect {len(obb_hits)}, of them link obb3d {obb_link_hits}")
    if ("chair_under_desk", "desk_fig11") not in chair_table:
        errors.append("chair_under_desk's box does not meet desk_fig11's")
    lc, lt = link_boxes("chair_under_desk"), link_boxes("desk_fig11")
    if any(boxes_overlap(*x, *y) for x in lc.values() for y in lt.values()):
        errors.append("chair_under_desk meets desk_fig11 link-wise")

    # Support: every object above its floor rests on a surface. The tops of
    # the support's primitives are the candidate surfaces.
    supported = defaultdict(int)
    for n in prims:
        i = by_name[n]
        z = world_tf(n)[1][2]
        floor_z = round(z / 3.5) * 3.5
        if abs(z - floor_z) < EPS and z < floor_z + 0.5:
            continue
        x, y = world_tf(n)[1][0], world_tf(n)[1][1]
        found = None
        near = grid.get((math.floor(x), math.floor(y),
                         math.floor(z / 3.5 + 1e-6)), [])
        for s in near:
            if s == n:
                continue
            for link, o in prims[s]:
                if abs(o.hi[2] - z) > EPS and not (
                        n == "teapot_hover" and abs(o.hi[2] + 0.5 - z) < EPS):
                    continue
                # (x, y) inside the primitive's footprint.
                d = [x - o.c[0], y - o.c[1]]
                u, v = o.axes[0], o.axes[1]
                if abs(d[0] * u[0] + d[1] * u[1]) <= o.h[0] + EPS and \
                        abs(d[0] * v[0] + d[1] * v[1]) <= o.h[1] + EPS:
                    found = (s, link)
                    break
            if found:
                break
        if not found:
            errors.append(f"{n} at z {z} rests on nothing")
        else:
            supported[(i["model"], models[by_name[found[0]]["model"]]["class"],
                       "hover" if n == "teapot_hover" else "on")] += 1
    print("objects resting on surfaces (model, support class, how): count")
    for k in sorted(supported):
        print(f"  {k}: {supported[k]}")
    hover = [k for k in supported if k[2] == "hover"]
    if len(hover) != 1:
        errors.append("teapot_hover is not exactly 0.5 m above a surface")

    # Rooms: objects per room by position, straddlers in two rooms.
    per_room = defaultdict(int)
    outside = []
    room_grid = defaultdict(list)  # 10 m cells and floors
    for room in rooms:
        xs = [p[0] for p in room[1]]
        ys = [p[1] for p in room[1]]
        for gx in range(math.floor(min(xs) / 10), math.floor(max(xs) / 10) + 1):
            for gy in range(math.floor(min(ys) / 10),
                            math.floor(max(ys) / 10) + 1):
                room_grid[(gx, gy, round(room[2] / 3.5))].append(room)
    for n in prims:
        x, y, z = world_tf(n)[1]
        near = room_grid.get((math.floor(x / 10), math.floor(y / 10),
                              math.floor(z / 3.5 + 1e-6)), [])
        hits = [r for r, poly, rz in near
                if rz - EPS <= z <= rz + 3 and point_in_polygon(x, y, poly)]
        if hits:
            per_room[hits[0]] += 1
        elif not n.endswith("_straddle"):
            outside.append(n)
    for n in ("plant_straddle", "bin_straddle", "shelf_straddle"):
        lo, hi = boxes[n]
        corners = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]),
                   (lo[0], hi[1])]
        touched = {r for r, poly, rz in rooms[:18] for c in corners
                   if abs(rz - lo[2]) < EPS and
                   point_in_polygon(c[0], c[1], poly)}
        if len(touched) != 2:
            errors.append(f"{n} reaches {sorted(touched)}, not two rooms")
    print(f"rooms: {len(rooms)}; objects by room (first floor): " +
          ", ".join(f"{r}={per_room[r]}" for r, _, _ in rooms[:18]))
    for n in outside[:10]:
        errors.append(f"{n} is in no room")
    print(f"relations: {len(scene.get('relations', []))}")
    for e in errors:
        print("ERROR:", e)
    print("OK" if not errors else f"{len(errors)} errors")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
