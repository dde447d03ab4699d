#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""The live web view in a real browser: semapd --http 127.0.0.1:0 on the
office example, headless Chromium on its page (driven through the DevTools
protocol), and semap-dds-pub moving mug_fig11 off its desk. The page loads,
draws one polygon per instance of the office, hides the navigation map
toggle (semapd has no provider), and shows the mug's relation changes (the
page stamps each arrival with Date.now()) within a second of the pose's
publication; the mug's polygon moves to the published pose. Run inside
scripts/netns.sh (DDS and the browser stay on the namespace's loopback).

Usage: browser_test.py BUILD_DIR SOURCE_DIR
Exits 77 (skipped) when chromium is missing and CI is unset; in CI a
missing chromium fails. SEMAP_WEB_SCREENSHOT=FILE also saves a screenshot.
"""
import base64
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from devtools import DevTools, page_websocket  # noqa: E402

BUILD, SRC = sys.argv[1:3]
SCENE = os.path.join(SRC, "examples/office/office.yaml")
SEMAPD = os.path.join(BUILD, "apps/semapd")
PUB = os.path.join(BUILD, "examples/dds/semap-dds-pub")
DEVTOOLS_PORT = 9227
FACTOR = float(os.environ.get("SEMAP_TIMEOUT_FACTOR", "1"))
LATENCY_MS = 1000  # the change must be on the page within this of the pose
MUG, MOVED_TO = "mug_fig11", (6.0, 12.5, 0.0)


def fail(message, *logs):
    print(f"FAIL: {message}")
    for path in logs:
        if os.path.exists(path):
            print(f"--- {path}")
            with open(path, errors="replace") as f:
                print(f.read()[-4000:])
    sys.exit(1)


def wait_for(what, predicate, timeout, logs=()):
    deadline = time.time() + timeout * FACTOR
    while time.time() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    fail(f"timed out waiting for {what}", *logs)


def instances_with_geometry():
    """The office's instance names, read from the scene file itself."""
    names = []
    with open(SCENE) as f:
        for line in f:
            m = re.match(r"\s*- \{name: ([A-Za-z0-9_]+), model:", line)
            if m:
                names.append(m.group(1))
    return names


def main():
    chromium = shutil.which("chromium")
    if chromium is None:
        if not os.environ.get("CI"):
            print("browser_test: SKIPPED: chromium is not installed "
                  "(scripts/setup.sh installs it)")
            return 77
        fail("chromium is not installed (CI must install it through "
             "scripts/setup.sh)")
    tmp = tempfile.mkdtemp(prefix="semap_web_")
    daemon_err = os.path.join(tmp, "semapd.err")
    browser_err = os.path.join(tmp, "chromium.err")
    prefix = f"semap_test_web_{os.getpid()}/"
    procs = []
    try:
        with open(daemon_err, "w") as err:
            daemon = subprocess.Popen(
                [SEMAPD, SCENE, "--topic-prefix", prefix, "--no-ros",
                 "--http", "127.0.0.1:0"], stderr=err, stdout=subprocess.DEVNULL)
        procs.append(daemon)

        def daemon_url():
            with open(daemon_err) as f:
                m = re.search(r"web view on (http://127\.0\.0\.1:\d+/)", f.read())
            if daemon.poll() is not None:
                fail(f"semapd exited {daemon.returncode}", daemon_err)
            return m and m.group(1)
        url = wait_for("semapd's web view", daemon_url, 120, [daemon_err])

        profile = os.path.join(tmp, "profile")
        with open(browser_err, "w") as err:
            browser = subprocess.Popen(
                [chromium, "--headless", "--no-sandbox", "--disable-gpu",
                 "--no-first-run", "--disable-extensions",
                 f"--user-data-dir={profile}", "--window-size=1600,800",
                 f"--remote-debugging-port={DEVTOOLS_PORT}", url],
                stderr=err, stdout=subprocess.DEVNULL)
        procs.append(browser)
        page = DevTools(page_websocket(DEVTOOLS_PORT, url, 30 * FACTOR))
        wait_for("the page to load the map",
                 lambda: page.evaluate(
                     "document.body && document.body.dataset.ready") == "true",
                 30, [browser_err])

        # The office is drawn: one polygon per instance.
        drawn = page.evaluate(
            "[...document.querySelectorAll('#plan svg polygon.item')]"
            ".map(p => p.dataset.name)")
        expected = instances_with_geometry()
        if len(expected) < 300:
            fail(f"read only {len(expected)} instances from {SCENE}")
        if sorted(drawn) != sorted(expected):
            missing = sorted(set(expected) - set(drawn))[:10]
            extra = sorted(set(drawn) - set(expected))[:10]
            fail(f"the page draws {len(drawn)} polygons, the office has "
                 f"{len(expected)} instances (missing {missing}, extra {extra})")
        rooms = page.evaluate("document.querySelectorAll('#rooms polygon').length")
        if rooms != 18:
            fail(f"{rooms} rooms drawn, the office has 18")
        hidden = page.evaluate(
            "document.getElementById('navmap-toggle').classList.contains('hidden')")
        if not hidden:
            fail("the navigation map toggle shows although semapd has no provider")
        facts = page.evaluate("document.getElementById('fact-count').textContent")
        on_before = page.evaluate(
            f"[...document.getElementById('facts').textContent.split('\\n')]"
            f".filter(l => l.startsWith('mug_on_table({MUG},')).length")
        if on_before != 1:
            fail(f"the page does not list {MUG} on its desk ({facts} facts)")
        if os.environ.get("SEMAP_WEB_SCREENSHOT"):
            shot = page.call("Page.captureScreenshot", format="png")
            with open(os.environ["SEMAP_WEB_SCREENSHOT"], "wb") as f:
                f.write(base64.b64decode(shot["data"]))

        # Move the mug off its desk over DDS.
        x, y, z = MOVED_TO
        start = time.time() * 1000
        pub = subprocess.run(
            [PUB, "--topic-prefix", prefix, "pose", MUG, str(x), str(y),
             str(z), "0", "0", "0", "1"],
            capture_output=True, text=True, timeout=60 * FACTOR)
        acked = time.time() * 1000
        if pub.returncode != 0:
            fail(f"semap-dds-pub exited {pub.returncode}: {pub.stderr}")

        def arrivals():
            return page.evaluate(
                "[...document.getElementById('log').children]"
                ".map(l => [l.dataset.change, Number(l.dataset.arrived)])")
        lines = wait_for(f"{MUG}'s change on the page",
                         lambda: [a for a in arrivals()
                                  if json.loads(a[0])["subject"] == MUG],
                         10, [daemon_err])
        changes = [json.loads(c) for c, _ in lines]
        off = [c for c in changes
               if c["rel"] == "mug_on_table" and c["op"] == "-"]
        if not off:
            fail(f"no `-` mug_on_table change for {MUG}: {changes}")
        if any(c["seq"] != 1 for c in changes):
            fail(f"the first batch is not seq 1: {changes}")
        arrived = min(t for _, t in lines)
        if not start <= arrived <= acked + LATENCY_MS:
            fail(f"the change arrived at {arrived:.0f} ms, the pose was "
                 f"published between {start:.0f} and {acked:.0f} ms")
        # The plan moved: the mug's polygon is around the published pose.
        points = page.evaluate(
            f"document.querySelector('#plan polygon[data-name=\"{MUG}\"]')"
            ".getAttribute('points')")
        xy = [tuple(map(float, p.split(","))) for p in points.split()]
        cx = sum(p[0] for p in xy) / len(xy)
        cy = sum(p[1] for p in xy) / len(xy)
        if math.dist((cx, cy), (x, y)) > 0.1:
            fail(f"{MUG}'s polygon is centred at ({cx:.3f}, {cy:.3f}), "
                 f"published at ({x}, {y})")
        print(f"browser_test: {len(drawn)} polygons; {MUG}'s change on the "
              f"page {arrived - start:.0f} ms after the publisher started, "
              f"{arrived - acked:+.0f} ms from its acknowledgement")
        return 0
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.terminate()
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
