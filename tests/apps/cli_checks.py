# SPDX-License-Identifier: Apache-2.0
"""What the Python tests of the `semap` program share: a failure list that
keeps going after a failed check, and running a program with its exit
status checked."""
import subprocess
import sys


class Checks:
    """Collects failed checks; finish() reports them and exits."""

    def __init__(self, name):
        self.name = name
        self.failures = []

    def check(self, condition, message):
        if not condition:
            self.failures.append(message)
            print("FAIL:", message)
        return condition

    def finish(self):
        if self.failures:
            print(f"{self.name}: {len(self.failures)} failures")
            sys.exit(1)
        print(f"{self.name}: OK")


def run_program(program, *args, expect=0):
    """Runs program with args; exits the test when the status is not
    `expect` (None: any status)."""
    p = subprocess.run([program, *args], capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        raise SystemExit(f"{program} {' '.join(args)}: exit {p.returncode}, "
                         f"expected {expect}\n{p.stderr}")
    return p
