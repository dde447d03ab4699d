#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""Decodes ROS 2 messages from the bytes a ROS 2 node receives.

An independent reader of what semapd publishes for rviz2 and nav2: the
message layouts come from ROS's own .msg files (tests/data/ros2_msgs, copied
from ros2/common_interfaces and ros2/rcl_interfaces), read with rosidl's own
parser (Debian's python3-rosidl); the bytes are decoded by the CDR rules
rmw_cyclonedds uses (plain CDR / XCDR1: a 4-byte encapsulation header,
each primitive aligned to its size, at most 8, counted from the end of the
header; strings and sequences as a uint32 length first, strings with their
NUL). Nothing here reads semap's IDL or code.

    ros_cdr.py MSGDIR nav_msgs/OccupancyGrid < hexlines   # one JSON a line
"""
import json
import os
import struct
import sys

from rosidl_adapter.parser import parse_message_file

PRIMITIVES = {
    'bool': '?', 'byte': 'B', 'char': 'B', 'int8': 'b', 'uint8': 'B',
    'int16': 'h', 'uint16': 'H', 'int32': 'i', 'uint32': 'I',
    'int64': 'q', 'uint64': 'Q', 'float32': 'f', 'float64': 'd',
}


class Definitions:
    """The .msg files under a directory laid out as PKG/msg/NAME.msg."""

    def __init__(self, root):
        self.root = root
        self.cache = {}

    def spec(self, pkg, name):
        key = (pkg, name)
        if key not in self.cache:
            path = os.path.join(self.root, pkg, 'msg', name + '.msg')
            self.cache[key] = parse_message_file(pkg, path)
        return self.cache[key]


class Decoder:
    def __init__(self, data):
        if len(data) < 4:
            raise ValueError('shorter than the encapsulation header')
        kind = data[0:2]
        if kind == b'\x00\x01':
            self.endian = '<'
        elif kind == b'\x00\x00':
            self.endian = '>'
        else:
            raise ValueError('not plain CDR: encapsulation %s' % kind.hex())
        self.data = data
        self.pos = 4

    def align(self, size):
        offset = self.pos - 4
        self.pos += (-offset) % min(size, 8)

    def primitive(self, code):
        size = struct.calcsize(code)
        self.align(size)
        if self.pos + size > len(self.data):
            raise ValueError('truncated at byte %d' % self.pos)
        (value,) = struct.unpack_from(self.endian + code, self.data, self.pos)
        self.pos += size
        return value

    def string(self):
        n = self.primitive('I')
        if n == 0 or self.pos + n > len(self.data):
            raise ValueError('bad string length %d at byte %d' % (n, self.pos))
        raw = self.data[self.pos:self.pos + n]
        if raw[-1] != 0:
            raise ValueError('string without its NUL at byte %d' % self.pos)
        self.pos += n
        return raw[:-1].decode('utf-8')

    def done(self):
        # CDR pads a sample to a multiple of 4 at most.
        return len(self.data) - self.pos < 4


def decode_value(dec, defs, field_type, pkg):
    if field_type.is_primitive_type():
        if field_type.type in ('string', 'wstring'):
            return dec.string()
        return dec.primitive(PRIMITIVES[field_type.type])
    sub_pkg = field_type.pkg_name or pkg
    return decode_message(dec, defs, sub_pkg, field_type.type)


def decode_field(dec, defs, field, pkg):
    t = field.type
    if not t.is_array:
        return decode_value(dec, defs, t, pkg)
    if t.array_size is not None and not t.is_upper_bound:
        n = t.array_size
    else:
        n = dec.primitive('I')
    return [decode_value(dec, defs, t, pkg) for _ in range(n)]


def decode_message(dec, defs, pkg, name):
    spec = defs.spec(pkg, name)
    return {f.name: decode_field(dec, defs, f, pkg) for f in spec.fields}


def decode(defs, full_name, data):
    pkg, name = full_name.split('/')
    dec = Decoder(data)
    msg = decode_message(dec, defs, pkg, name)
    if not dec.done():
        raise ValueError('%d bytes left after %s' % (len(data) - dec.pos, full_name))
    return msg


def main():
    defs = Definitions(sys.argv[1])
    for line in sys.stdin:
        line = line.strip()
        if not line or line.startswith('#'):
            continue
        print(json.dumps(decode(defs, sys.argv[2], bytes.fromhex(line))))


if __name__ == '__main__':
    main()
