# SPDX-License-Identifier: Apache-2.0
"""What the Python module costs over the C++ calls it makes, in one run on
the office scene: per query row (Scene.query against the same query run in
C++ by Scene._time_query, which names the answers but makes no Python
objects) and per Apply (Engine.apply of a Batch against Engine._time_apply,
SemanticMap::Apply of the same batches in a C++ loop). Targets: < 1 us per
row, < 2 us per Apply. Each figure is the best of --rounds rounds (the
machine may be shared). Run by bench/run_python_bench.sh; --quick is the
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


def best(rounds, f):
    """The smallest of `rounds` timings of f() (seconds)."""
    return min(f() for _ in range(rounds))


def time_python_query(scene, options, repeats):
    start = time.perf_counter()
    for _ in range(repeats):
        rows = scene.query(**options)
    return time.perf_counter() - start, len(rows)


def bench_queries(scene, rounds, repeats):
    print(f"{'query':<18} {'rows':>6} {'C++ us/call':>12} {'Python us/call':>15} "
          f"{'overhead us/row':>16} {'ratio':>6}")
    worst = 0.0
    for name, options in QUERIES.items():
        scene.query(**options)  # geometry cache and derived classes warm
        cpp = best(rounds, lambda: scene._time_query(repeats, **options)[0])
        rows = scene._time_query(1, **options)[1]
        py = best(rounds, lambda: time_python_query(scene, options, repeats)[0])
        per_call_cpp = cpp / repeats * 1e6
        per_call_py = py / repeats * 1e6
        per_row = (per_call_py - per_call_cpp) / max(rows, 1)
        if rows > 1:
            worst = max(worst, per_row)
        print(f"{name:<18} {rows:>6} {per_call_cpp:>12.1f} {per_call_py:>15.1f} "
              f"{per_row:>16.3f} {per_call_py / per_call_cpp:>6.2f}")
    return worst


def bench_apply(engine, rounds, repeats):
    # The mug slides to and fro on its desk: each batch re-grounds it and
    # changes a value or nothing, as most pose updates do.
    batches = [semap.Batch().pose("mug_fig11", [1.2174 + dx, 1.4598, 0.8],
                                  quat=[0, 0, 0, 1])
               for dx in (0.0, 0.01)]
    engine._time_apply(batches, 10)

    def python_apply():
        start = time.perf_counter()
        for _ in range(repeats):
            for b in batches:
                engine.apply(b)
        return time.perf_counter() - start

    def python_apply_dict():
        lines = [{"pose": {"frame": "mug_fig11",
                           "xyz": [1.2174 + dx, 1.4598, 0.8],
                           "quat": [0, 0, 0, 1]}} for dx in (0.0, 0.01)]
        start = time.perf_counter()
        for _ in range(repeats):
            for line in lines:
                engine.apply(line)
        return time.perf_counter() - start

    n = repeats * len(batches)
    cpp = best(rounds, lambda: engine._time_apply(batches, repeats)) / n * 1e6
    py = best(rounds, python_apply) / n * 1e6
    py_dict = best(rounds, python_apply_dict) / n * 1e6
    print(f"{'apply':<18} {'C++ us':>8} {'Python us':>10} {'overhead us':>12} "
          f"{'ratio':>6}")
    print(f"{'Batch':<18} {cpp:>8.2f} {py:>10.2f} {py - cpp:>12.3f} "
          f"{py / cpp:>6.2f}")
    print(f"{'dict (json)':<18} {cpp:>8.2f} {py_dict:>10.2f} "
          f"{py_dict - cpp:>12.3f} {py_dict / cpp:>6.2f}")
    return py - cpp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scene")
    parser.add_argument("--rounds", type=int, default=7)
    parser.add_argument("--quick", action="store_true",
                        help="few repeats: a smoke run, not a measurement")
    args = parser.parse_args()
    rounds = 1 if args.quick else args.rounds
    scene = semap.load(args.scene)
    per_row = bench_queries(scene, rounds, 2 if args.quick else 200)
    engine = semap.Engine(args.scene)
    per_apply = bench_apply(engine, rounds, 5 if args.quick else 2000)
    print(f"python overhead: {per_row:.3f} us per query row (target < 1), "
          f"{per_apply:.3f} us per Apply (target < 2)")


if __name__ == "__main__":
    main()
