#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# Runs bench/python_bench.py (the Python module's overhead per query row and
# per Apply against the C++ calls, in one run) on the office scene with the
# module of BUILD_DIR and Debian's python3.
# Usage: bench/run_python_bench.sh [BUILD_DIR] [python_bench.py args...]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
shift || true
PYTHONPATH="$build/python" exec "${SEMAP_PYTHON:-/usr/bin/python3}" \
  bench/python_bench.py examples/office/office.yaml "$@"
