# SPDX-License-Identifier: Apache-2.0
"""What the Python module costs over the C++ calls it makes, in one run on
the office scene: per query row (Scene.query against the same query run in
C++ by Scene._time_query, which names the answers but makes no Python
objects) and per Apply (Engine.apply of a Batch against Engine._time_apply,
SemanticMap::Apply of the same batches in a C++ loop). Targets: < 1 us per
row, < 2 us per Apply. Times are the thread's CPU time (the machine may be
shared); C++ and Python samples are taken in turns and each figure is the
smallest of --rounds samples. Run by bench/run_python_bench.sh; --quick is the
ctest smoke run.

    python_bench.py SCENE [--rounds N] [--quick]
"""
import argparse
import time

import semap

# Queries with many rows (the per-row cost) and with one (the per-call cost).
QUERIES = {
    "in_room_aabb2d": dict(test="in", subject="Object", object="Room",
                           geometry="aabb2d"),
    "within_3m_aabb3d": dict(test="within_range", subject="Object",
                             object="Object", range=3.0, geometry="aabb3d"),
    "one_row": dict(test="in", subject="mug_2", object="Room",
                    geometry="aabb2d"),
}


def cpu(f):
    """The CPU time of this thread running f() (seconds): on a shared machine
    the time spent waiting for a core is not counted."""
    start = time.thread_time()
    f()
    return time.thread_time() - start


def interleaved(rounds, cpp, py):
    """The smallest of `rounds` timings of each of cpp() and py() (seconds),
    taken in turns, so that both see the same machine: on a shared machine
    the smallest sample is the one least disturbed."""
    best_cpp = best_py = float("inf")
    for _ in range(rounds):
        best_cpp = min(best_cpp, cpp())
        best_py = min(best_py, py())
    return best_cpp, best_py


def time_python_query(scene, options, repeats):
    def loop():
        for _ in range(repeats):
            scene.query(**options)
    return cpu(loop)


def bench_queries(scene, rounds, repeats):
    print(f"{'query':<18} {'rows':>6} {'C++ us/call':>12} {'Python us/call':>15} "
          f"{'overhead us/row':>16} {'ratio':>6}")
    worst = 0.0
    for name, options in QUERIES.items():
        scene.query(**options)  # geometry cache and derived classes warm
        rows = scene._time_query(1, **options)[1]
        n = max(1, repeats // max(1, rows // 100))
        cpp, py = interleaved(
            rounds, lambda: cpu(lambda: scene._time_query(n, **options)),
            lambda: time_python_query(scene, options, n))
        per_call_cpp = cpp / n * 1e6
        per_call_py = py / n * 1e6
        per_row = (per_call_py - per_call_cpp) / max(rows, 1)
        if rows > 1:
            worst = max(worst, per_row)
        print(f"{name:<18} {rows:>6} {per_call_cpp:>12.2f} {per_call_py:>15.2f} "
              f"{per_row:>16.3f} {per_call_py / per_call_cpp:>6.3f}")
    return worst


def bench_apply(engine, rounds, repeats):
    # The mug slides to and fro on its desk: each batch re-grounds it and
    # changes a value or nothing, as most pose updates do.
    batches = [semap.Batch().pose("mug_fig11", [1.2174 + dx, 1.4598, 0.8],
                                  quat=[0, 0, 0, 1])
               for dx in (0.0, 0.01)]
    lines = [{"pose": {"frame": "mug_fig11", "xyz": [1.2174 + dx, 1.4598, 0.8],
                       "quat": [0, 0, 0, 1]}} for dx in (0.0, 0.01)]
    engine._time_apply(batches, 10)

    def python_apply(items):
        def loop():
            for _ in range(repeats):
                for b in items:
                    engine.apply(b)
        return cpu(loop)

    n = repeats * len(batches)
    cpp, py = interleaved(rounds,
                          lambda: cpu(lambda: engine._time_apply(batches, repeats)),
                          lambda: python_apply(batches))
    _, py_dict = interleaved(rounds, lambda: 0.0, lambda: python_apply(lines))
    cpp, py, py_dict = (t / n * 1e6 for t in (cpp, py, py_dict))
    print(f"{'apply':<18} {'C++ us':>8} {'Python us':>10} {'overhead us':>12} "
          f"{'ratio':>6}")
    print(f"{'Batch':<18} {cpp:>8.2f} {py:>10.2f} {py - cpp:>12.3f} "
          f"{py / cpp:>6.3f}")
    print(f"{'dict (json)':<18} {cpp:>8.2f} {py_dict:>10.2f} "
          f"{py_dict - cpp:>12.3f} {py_dict / cpp:>6.3f}")
    return py - cpp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--rounds", type=int, default=100)
    parser.add_argument("--quick", action="store_true",
                        help="few repeats: a smoke run, not a measurement")
    args = parser.parse_args()
    rounds = 1 if args.quick else args.rounds
    scene = semap.load(args.scene)
    per_row = bench_queries(scene, rounds, 2 if args.quick else 20)
    engine = semap.Engine(args.scene)
    per_apply = bench_apply(engine, rounds, 5 if args.quick else 100)
    print(f"python overhead: {per_row:.3f} us per query row (target < 1), "
          f"{per_apply:.3f} us per Apply (target < 2)")


if __name__ == "__main__":
    main()
