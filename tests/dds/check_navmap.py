#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Checks the live navigation map semapd publishes (dds_test.sh navmap).

    check_navmap.py MSGDIR GRID.out UPDATES.out LATE.out BEFORE.pgm AFTER.pgm

GRID.out and LATE.out: semap-dds-ros-probe's output for rt/map (a late
transient-local subscriber, at start and after the move); UPDATES.out: for
rt/map_updates while an object moved. The samples are decoded by ros_cdr.py
from ROS's .msg files; BEFORE.pgm and AFTER.pgm are `semap navmap`'s files for
the same level before and after the move, read as map_server reads them
(tests/maps/check_map_server.py's PGM reader; 0 occupied, 254 free, 205
unknown; rows top first). Asserts:
- rt/map is nav_msgs/OccupancyGrid's DDS name, reliable, transient-local;
- the grid at start equals BEFORE.pgm cell for cell, with its size;
- rt/map_updates is map_msgs/OccupancyGridUpdate's DDS name; its updates,
  applied in order to the start grid, give AFTER.pgm, and they changed cells;
- the grid a late subscriber gets after the move equals AFTER.pgm.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), '..', 'maps'))
import check_map_server  # noqa: E402
import ros_cdr  # noqa: E402

PIXEL = {0: 100, 254: 0, 205: -1}


def fail(msg):
    print('check_navmap: ' + msg, file=sys.stderr)
    sys.exit(1)


def read_probe(path, defs, msg):
    header, samples = None, []
    for line in open(path):
        line = line.strip()
        if line.startswith('# '):
            header = dict(kv.split('=', 1) for kv in line[2:].split())
        elif line:
            samples.append(ros_cdr.decode(defs, msg, bytes.fromhex(line)))
    if header is None or not samples:
        fail('%s: no samples' % path)
    return header, samples


def pgm_cells(path):
    width, height, _, body = check_map_server.read_pgm(path)
    cells = [0] * (width * height)
    for row in range(height):  # PGM row 0 is the top: nav_msgs row height-1
        for col in range(width):
            v = body[row * width + col]
            if v not in PIXEL:
                fail('%s: pixel %d is none of 0, 254, 205' % (path, v))
            cells[(height - 1 - row) * width + col] = PIXEL[v]
    return width, height, cells


def check_grid(header, grid, pgm, what):
    if header['type'] != 'nav_msgs::msg::dds_::OccupancyGrid_':
        fail('rt/map type %s' % header['type'])
    if header['reliability'] != 'reliable' or header['durability'] != 'transient_local':
        fail('rt/map QoS %s' % header)
    width, height, cells = pgm_cells(pgm)
    info = grid['info']
    if (info['width'], info['height']) != (width, height):
        fail('%s: %dx%d cells, the file %dx%d' % (what, info['width'], info['height'],
                                                 width, height))
    if grid['header']['frame_id'] != 'map':
        fail('%s: frame %s' % (what, grid['header']['frame_id']))
    diff = sum(1 for a, b in zip(grid['data'], cells) if a != b)
    if diff:
        fail('%s: %d cells differ from %s' % (what, diff, pgm))
    return cells


def main():
    msgdir, grid_out, updates_out, late_out, before, after = sys.argv[1:7]
    defs = ros_cdr.Definitions(msgdir)
    header, grids = read_probe(grid_out, defs, 'nav_msgs/OccupancyGrid')
    cells = check_grid(header, grids[0], before, 'the grid at start')
    start = list(cells)
    width = grids[0]['info']['width']

    header, updates = read_probe(updates_out, defs, 'map_msgs/OccupancyGridUpdate')
    if header['type'] != 'map_msgs::msg::dds_::OccupancyGridUpdate_':
        fail('rt/map_updates type %s' % header['type'])
    for u in updates:
        if len(u['data']) != u['width'] * u['height']:
            fail('an update of %dx%d with %d cells' % (u['width'], u['height'], len(u['data'])))
        for r in range(u['height']):
            for c in range(u['width']):
                cells[(u['y'] + r) * width + u['x'] + c] = u['data'][r * u['width'] + c]
    _, _, want = pgm_cells(after)
    diff = sum(1 for a, b in zip(cells, want) if a != b)
    if diff:
        fail('the start grid with %d updates applied differs from %s in %d cells'
             % (len(updates), after, diff))
    changed = sum(1 for a, b in zip(start, want) if a != b)
    if changed == 0:
        fail('the move changed no cell')

    header, late = read_probe(late_out, defs, 'nav_msgs/OccupancyGrid')
    check_grid(header, late[-1], after, 'the grid after the move')
    print('navmap: %dx%d grid equal to semap navmap; %d updates changed %d cells, '
          'equal to semap navmap after the move' % (width, grids[0]['info']['height'],
                                                   len(updates), changed))


if __name__ == '__main__':
    main()
