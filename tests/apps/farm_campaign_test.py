#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The harvest campaign of examples/agriculture through `semap`: the
checked-in campaign.jsonl is what semap-farm-gen writes; `semap replay`
reports positionedForOverloading(trailer, harvester) starting while the
auger swings out beside the trailer and ending while it folds back, then
atSilo(trailer, silo_1); `semap why` confirms the relations at named moments
of the stream (the start, the first second with the auger fully out, the
end); bad GNSS lines (not JSON numbers, out-of-range latitude or longitude,
an unknown frame, a frame under another frame) are refused with exit 2 and
one line each, and the change stream is that of an empty stream.

Usage: farm_campaign_test.py SEMAP SEMAP_FARM_GEN SOURCE_DIR WORK_DIR.
"""
import json
import os
import sys

from cli_checks import Checks, run_program

SEMAP, GEN, SRC, WORK = sys.argv[1:5]
os.makedirs(WORK, exist_ok=True)
FARM = os.path.join(SRC, "examples/agriculture/farm.yaml")
CAMPAIGN = os.path.join(SRC, "examples/agriculture/campaign.jsonl")
checks = Checks("farm_campaign_test")
check = checks.check


def run(*args):
    return run_program(*args, expect=None)


def batches(lines):
    """The stream's batches (lists of parsed lines), closed by commit."""
    out, open_batch = [], []
    for line in lines:
        open_batch.append(json.loads(line))
        if open_batch[-1].get("commit"):
            out.append(open_batch)
            open_batch = []
    return out


def write_prefix(lines_by_batch, n, name):
    path = os.path.join(WORK, name)
    with open(path, "w") as f:
        for batch in lines_by_batch[:n]:
            for line in batch:
                f.write(json.dumps(line) + "\n")
    return path


def holds(stream, fact):
    p = run(SEMAP, "why", FARM, stream, fact)
    check(p.returncode in (0, 1), f"why {fact}: exit {p.returncode} {p.stderr}")
    return p.returncode == 0


def auger(batch):
    for line in batch:
        if "joints" in line and line["joints"]["instance"] == "harvester":
            return line["joints"]["positions"]["auger_swivel"]
    return None


# The scene's origin, as semap check reads it.
summary = json.loads(run(SEMAP, "check", FARM, "--json").stdout)
check(summary.get("geodetic_origin") == {"lat": 52.2833, "lon": 8.05, "alt": 60.0},
      f"check: geodetic_origin {summary.get('geodetic_origin')}")

# What the machines carry: the auger and the trailer hang from link frames.
def inventory(*args):
    p = run(SEMAP, "inventory", FARM, *args, "--json")
    check(p.returncode == 0, f"inventory {args}: {p.stderr}")
    return [json.loads(line) for line in p.stdout.splitlines()]


rows = inventory("tractor")
check([(r["frame"], r["depth"]) for r in rows] == [("tractor", 0), ("trailer", 1)],
      f"inventory tractor: {rows}")
rows = inventory("harvester", "--links")
check([(r["frame"], r["depth"], r.get("link", False)) for r in rows] ==
      [("harvester", 0, False), ("harvester/auger_mount", 1, True), ("auger", 2, False)],
      f"inventory harvester --links: {rows}")
check(rows[2].get("parent") == "harvester/auger_mount", f"auger's parent: {rows[2]}")

# The stream is the generator's.
gen = run(GEN)
with open(CAMPAIGN) as f:
    text = f.read()
check(gen.returncode == 0 and gen.stdout == text,
      "campaign.jsonl differs from semap-farm-gen's output; regenerate it")
stream = batches(text.splitlines())
check(len(stream) > 150, f"{len(stream)} batches")

# The change stream: one start and one end of overloading, then the silo.
replay = run(SEMAP, "replay", FARM, CAMPAIGN)
check(replay.returncode == 0, f"replay: exit {replay.returncode} {replay.stderr}")
changes = [json.loads(line) for line in replay.stdout.splitlines()]
over = [c for c in changes if c["rel"] == "positionedForOverloading"]
check([(c["op"], c["subject"], c["object"]) for c in over] ==
      [("+", "trailer", "harvester"), ("-", "trailer", "harvester")],
      f"overloading lines {over}")
if len(over) == 2:
    start, stop = over[0]["seq"], over[1]["seq"]
    # seq k is the k-th batch: the auger is swinging out at the start (not
    # folded) and folding back (not out) at the end.
    check(0 < auger(stream[start - 1]) < 1.5707, f"auger at start seq {start}")
    check(0 < auger(stream[stop - 1]) < 1.5708, f"auger at stop seq {stop}")
    check(stop - start > 20, f"overloading lasted {stop - start} s")
silo = [c for c in changes if c["rel"] == "atSilo" and c["subject"] == "trailer"]
check(len(silo) == 1 and silo[0]["op"] == "+" and silo[0]["seq"] > over[-1]["seq"],
      f"atSilo(trailer) lines {silo}")

# Named moments.
first_out = next(i for i, b in enumerate(stream) if auger(b) == 0.0) + 1
at_start = write_prefix(stream, 1, "start.jsonl")
at_out = write_prefix(stream, first_out, "auger_out.jsonl")
check(holds(at_start, "inField(harvester, field_1)"), "start: harvester in field_1")
check(holds(at_start, "isAt(tractor, road_1)"), "start: tractor on road_1")
check(holds(at_start, "onFarm(trailer, farm)"), "start: trailer on the farm")
check(not holds(at_start, "positionedForOverloading(trailer, harvester)"),
      "start: overloading already possible")
check(holds(at_out, "positionedForOverloading(trailer, harvester)"),
      f"auger out (t {first_out}): overloading not possible")
check(holds(at_out, "inField(trailer, field_1)"), "auger out: trailer in field_1")
check(not holds(at_out, "atSilo(trailer, silo_1)"), "auger out: at the silo")
check(holds(CAMPAIGN, "atSilo(trailer, silo_1)"), "end: trailer not at the silo")
check(holds(CAMPAIGN, "isAt(trailer, farmyard)"), "end: trailer not in the farmyard")
check(not holds(CAMPAIGN, "positionedForOverloading(trailer, harvester)"),
      "end: still overloading")
check(not holds(CAMPAIGN, "inField(trailer, field_1)"), "end: trailer in field_1")

# Bad GNSS lines: refused, one line, the initial grounding only.
empty = os.path.join(WORK, "empty.jsonl")
open(empty, "w").close()
initial = run(SEMAP, "replay", "--quiet", FARM, empty).stdout
# Into the farmyard: applied alone, this changes inField, isAt, ...
good = '{"gnss": {"frame": "harvester", "lat": 52.2867, "lon": 8.0493, "heading": 0}}'
with open(os.path.join(WORK, "good.jsonl"), "w") as f:
    f.write(good + "\n")
moved = run(SEMAP, "replay", "--quiet", FARM, os.path.join(WORK, "good.jsonl"))
check(moved.returncode == 0 and '"rel":"vehicle_in_farmyard"' in moved.stdout[len(initial):],
      f"the good fix does not reach the farmyard: {moved.stdout[len(initial):]!r}")
for name, line, needles in [
    ("nan", '{"gnss": {"frame": "harvester", "lat": NaN, "lon": 8.05, "heading": 0}}',
     ["update line 1", "not valid JSON"]),
    ("overflow", '{"gnss": {"frame": "harvester", "lat": 1e999, "lon": 8.05, "heading": 0}}',
     ["update line 1", "not valid JSON"]),
    ("latitude", '{"gnss": {"frame": "harvester", "lat": 95, "lon": 8.05, "heading": 0}}',
     ["update line 1", "latitude 95 is outside [-90, 90]"]),
    ("longitude", '{"gnss": {"frame": "harvester", "lat": 52.3, "lon": -181, "heading": 0}}',
     ["update line 1", "longitude -181 is outside [-180, 180]"]),
    ("frame", '{"gnss": {"frame": "combine", "lat": 52.3, "lon": 8.05, "heading": 0}}',
     ["update line 1", 'no frame named "combine"']),
    ("child", '{"gnss": {"frame": "trailer", "lat": 52.3, "lon": 8.05, "heading": 0}}',
     ["update line 1", 'parent is "map"']),
]:
    path = os.path.join(WORK, f"bad_{name}.jsonl")
    with open(path, "w") as f:
        f.write(line + "\n")
    p = run(SEMAP, "replay", "--quiet", FARM, path)
    check(p.returncode == 2, f"{name}: exit {p.returncode}")
    check(len(p.stderr.splitlines()) == 1, f"{name}: stderr {p.stderr!r}")
    check(all(n in p.stderr for n in needles), f"{name}: stderr {p.stderr!r}")
    check(p.stdout in ("", initial), f"{name}: the stream changed facts")
    # In one batch with a good fix: the whole batch is refused.
    with open(path, "w") as f:
        f.write(good[:-1] + ', "commit": false}\n' + line[:-1] + ', "commit": true}\n')
    p = run(SEMAP, "replay", "--quiet", FARM, path)
    check(p.returncode == 2 and p.stdout in ("", initial),
          f"{name} after a good fix: exit {p.returncode}, changes {p.stdout[len(initial):]!r}")

checks.finish()
