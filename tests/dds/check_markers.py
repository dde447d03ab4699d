#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Checks what rviz2 would receive on rt/semap/markers (dds_test.sh rviz).

    check_markers.py MSGDIR SCENE.yaml PROBE.out MOVED X Y Z YAW SPEC NFACTS

PROBE.out is semap-dds-ros-probe's output: the matched writer's type and QoS,
then one hex line a sample, decoded here by ros_cdr.py from ROS's .msg files.
The expected boxes come from the scene file itself (the model's vertices and
boxes, the instance's pose), not from semap. Asserts:
- the type is visualization_msgs/MarkerArray's DDS name, reliable, volatile;
- a full set: one CUBE per scene instance in namespace "instances", named
  by its text, and one LINE_LIST for SPEC holding 2 * NFACTS points;
- MOVED's box first where the scene puts it, then (a later sample) where
  the published pose (X Y Z, yaw YAW) puts it.
"""
import math
import sys

import yaml

import ros_cdr

TOL = 1e-6


def fail(msg):
    print('check_markers: ' + msg, file=sys.stderr)
    sys.exit(1)


def read_probe(path, defs):
    header, samples = None, []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line.startswith('# '):
                header = dict(kv.split('=', 1) for kv in line[2:].split())
            elif line:
                samples.append(ros_cdr.decode(defs, 'visualization_msgs/MarkerArray',
                                              bytes.fromhex(line))['markers'])
    return header, samples


def local_box(model):
    """The body-frame box of a one-link model of meshes and boxes (no rpy)."""
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for g in model['links'][0]['geometry']:
        o = g.get('origin', {}).get('xyz', [0, 0, 0])
        if 'mesh' in g:
            pts = [[v[i] + o[i] for i in range(3)] for v in g['mesh']['vertices']]
        elif 'box' in g:
            s = g['box']['size']
            pts = [[o[i] - s[i] / 2 for i in range(3)], [o[i] + s[i] / 2 for i in range(3)]]
        else:
            fail('unexpected geometry in model %s' % model['name'])
        for p in pts:
            lo = [min(lo[i], p[i]) for i in range(3)]
            hi = [max(hi[i], p[i]) for i in range(3)]
    return [(lo[i] + hi[i]) / 2 for i in range(3)], [hi[i] - lo[i] for i in range(3)]


def expected(centre, size, xyz, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    x = xyz[0] + c * centre[0] - s * centre[1]
    y = xyz[1] + s * centre[0] + c * centre[1]
    return [x, y, xyz[2] + centre[2]], size, [0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)]


def matches(marker, want):
    pos, size, quat = want
    p, q, sc = marker['pose']['position'], marker['pose']['orientation'], marker['scale']
    got = [p['x'], p['y'], p['z']]
    if any(abs(got[i] - pos[i]) > TOL for i in range(3)):
        return False
    if any(abs(v - w) > TOL for v, w in zip([sc['x'], sc['y'], sc['z']], size)):
        return False
    gq = [q['x'], q['y'], q['z'], q['w']]
    sign = 1 if sum(a * b for a, b in zip(gq, quat)) >= 0 else -1
    return all(abs(sign * a - b) < TOL for a, b in zip(gq, quat))


def main():
    msgdir, scene_path, probe_path, moved = sys.argv[1:5]
    x, y, z, yaw = map(float, sys.argv[5:9])
    spec, nfacts = sys.argv[9], int(sys.argv[10])
    defs = ros_cdr.Definitions(msgdir)
    header, samples = read_probe(probe_path, defs)
    if header is None or not samples:
        fail('no samples')
    if header['type'] != 'visualization_msgs::msg::dds_::MarkerArray_':
        fail('type %s' % header['type'])
    if header['reliability'] != 'reliable' or header['durability'] != 'volatile':
        fail('QoS %s' % header)

    scene = yaml.safe_load(open(scene_path))
    names = {i['name'] for i in scene['instances']}
    inst = next(i for i in scene['instances'] if i['name'] == moved)
    model = next(m for m in scene['models'] if m['name'] == inst['model'])
    centre, size = local_box(model)
    before = expected(centre, size, inst['pose']['xyz'], inst['pose']['rpy'][2])
    after = expected(centre, size, [x, y, z], yaw)

    full = None
    seen_before = seen_after = None
    for k, markers in enumerate(samples):
        boxes = {m['text']: m for m in markers if m['ns'] == 'instances'}
        if full is None and set(boxes) == names:
            full = markers
        m = boxes.get(moved)
        if m is None:
            continue
        if m['type'] != 1 or m['action'] != 0:
            fail('%s: type %d action %d' % (moved, m['type'], m['action']))
        if seen_before is None and matches(m, before):
            seen_before = k
        if seen_before is not None and matches(m, after):
            seen_after = k
    if full is None:
        fail('no full set of the %d instances in %d samples' % (len(names), len(samples)))
    ids = [m['id'] for m in full if m['ns'] == 'instances']
    if len(set(ids)) != len(names) or any(m['type'] != 1 for m in full if m['ns'] == 'instances'):
        fail('a full set needs one CUBE with its own id per instance')
    lines = [m for m in full if m['ns'] == 'facts' and m['text'] == spec]
    if len(lines) != 1 or lines[0]['type'] != 5 or len(lines[0]['points']) != 2 * nfacts:
        fail('the facts of %s: want one LINE_LIST of %d points' % (spec, 2 * nfacts))
    if seen_before is None:
        fail('%s never where the scene puts it' % moved)
    if seen_after is None:
        fail('%s never where the published pose puts it' % moved)
    print('rviz: %d samples; %d instance boxes and %d %s lines; %s moved in sample %d'
          % (len(samples), len(ids), nfacts, spec, moved, seen_after))


if __name__ == '__main__':
    main()
