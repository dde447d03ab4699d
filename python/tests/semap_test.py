# SPDX-License-Identifier: Apache-2.0
"""The Python module `semap` against the `semap` program: the README tour's
questions Q1-Q4 answered as `semap query --json` answers them, an update
stream replayed equal to `semap replay`'s output, `why` as `semap why`
prints it, and bad input raising semap.Error with the program's message and
exit status. Run by ctest with the module on PYTHONPATH and the program in
SEMAP, the source tree in SRC."""
import json
import os
import pydoc
import subprocess
import sys
import tempfile
import threading
import unittest

import semap

SEMAP = os.environ["SEMAP"]
SRC = os.environ["SRC"]
OFFICE = os.path.join(SRC, "examples", "office", "office.yaml")
CARRY_MUG = os.path.join(SRC, "examples", "office", "carry_mug.jsonl")


# The program carries its own sanitizer runtime in the sanitizer build, where
# this interpreter runs with clang's shared one preloaded.
PROGRAM_ENV = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}


def run(*args):
    """The program's (status, stdout, stderr) for args."""
    p = subprocess.run([SEMAP, *args], capture_output=True, text=True,
                       env=PROGRAM_ENV)
    return p.returncode, p.stdout, p.stderr


def cli_rows(*args):
    """`semap query --json` as (subject, object, value, label) rows or, for a
    nearest query, (name, distance) rows."""
    status, out, err = run("query", *args, "--json")
    assert status == 0, err
    rows = []
    for line in out.splitlines():
        o = json.loads(line)
        if "name" in o:
            rows.append((o["name"], o["distance"]))
        else:
            rows.append((o["subject"], o["object"], o.get("value"),
                         o.get("label")))
    return rows


def cli_error(command, *args):
    """The one error line of a refused `semap COMMAND` and its status."""
    status, _, err = run(command, *args)
    lines = err.strip().splitlines()
    assert len(lines) >= 1, err
    return status, lines


class TourTest(unittest.TestCase):
    """README's tour, Fig. 1 of the paper, on the office scene."""

    @classmethod
    def setUpClass(cls):
        cls.scene = semap.load(OFFICE)

    def test_q1_objects_in_room(self):
        rows = self.scene.query(test="inside", subject="Object",
                                object="room_1", geometry="footprint2d")
        self.assertEqual(rows, cli_rows(OFFICE, "--test", "inside", "--subject",
                                        "Object", "--object", "room_1",
                                        "--geometry", "footprint2d"))
        names = [r.subject for r in rows]
        self.assertIn("binder_7", names)
        self.assertIn("teapot_on_desk", names)
        self.assertTrue(all(r.object == "room_1" for r in rows))
        self.assertTrue(all(isinstance(r, tuple) for r in rows))

    def test_q2_how_many_chairs(self):
        rows = self.scene.query(test="in", subject="Chair", object="Room",
                                geometry="aabb2d")
        self.assertEqual(len(rows), 37)
        self.assertEqual(rows, cli_rows(OFFICE, "--test", "in", "--subject",
                                        "Chair", "--object", "Room",
                                        "--geometry", "aabb2d"))

    def test_q3_where_is_mug_2(self):
        rows = self.scene.query(test="in", subject="mug_2", object="Room",
                                geometry="aabb2d")
        self.assertEqual(rows, [("mug_2", "room_4", None, None)])
        on = self.scene.query(test="on", subject="mug_2", object="Furniture")
        self.assertEqual([(r.subject, r.object) for r in on],
                         [("mug_2", "conference_table_fig8")])
        self.assertEqual(on[0].value, 0.0)
        self.assertEqual(on, cli_rows(OFFICE, "--test", "on", "--subject",
                                      "mug_2", "--object", "Furniture"))

    def test_q4_closest_mug(self):
        found = self.scene.query(subject="Mug", nearest_to="office_chair_1",
                                 k=3, geometry="hull3d")
        self.assertEqual([n.name for n in found],
                         ["mug_3", "mug_27", "mug_fig11"])
        self.assertEqual(found, cli_rows(OFFICE, "--subject", "Mug",
                                         "--nearest-to", "office_chair_1",
                                         "--k", "3", "--geometry", "hull3d"))
        self.assertAlmostEqual(found[0].distance, 1.2623195722118852, places=12)

    def test_numbers_as_options(self):
        # range given as a float reads as the same text on the command line.
        rows = self.scene.query(test="within_range", subject="Chair",
                                object="DeskTable", range=0.5, sort="asc",
                                limit=5)
        self.assertEqual(rows, cli_rows(OFFICE, "--test", "within_range",
                                        "--subject", "Chair", "--object",
                                        "DeskTable", "--range", "0.5",
                                        "--sort", "asc", "--limit", "5"))
        self.assertEqual(len(rows), 5)
        values = [r.value for r in rows]
        self.assertEqual(values, sorted(values))

    def test_derived_class_selector(self):
        # Office is derived by the rules: answered on the rules' map.
        args = dict(test="in", subject="Chair", object="Office",
                    geometry="aabb2d")
        rows = self.scene.query(**args)
        self.assertGreater(len(rows), 0)
        self.assertEqual(rows, cli_rows(OFFICE, "--test", "in", "--subject",
                                        "Chair", "--object", "Office",
                                        "--geometry", "aabb2d"))

    def test_gil_released_during_long_calls(self):
        # A second thread, woken just before a call, takes the GIL while
        # the call runs only if the call released it: the switch interval
        # is set so long that this thread never hands the GIL over between
        # bytecodes.
        def other_thread_ran_during(call):
            inside = [False]
            seen = []
            go, done = threading.Event(), threading.Event()

            def observe():
                go.wait()
                seen.append(inside[0])
                done.set()

            observer = threading.Thread(target=observe)
            observer.start()
            interval = sys.getswitchinterval()
            sys.setswitchinterval(100.0)
            try:
                inside[0] = True
                go.set()
                call()
                inside[0] = False
                done.wait(60)
            finally:
                sys.setswitchinterval(interval)
                observer.join()
            return seen == [True]

        # json.loads holds the GIL: the check can fail.
        text = "[" + "1," * 200000 + "1]"
        self.assertFalse(other_thread_ran_during(lambda: json.loads(text)))
        self.assertTrue(other_thread_ran_during(lambda: semap.Engine(OFFICE)))
        # (Long calls: the second thread has to be scheduled meanwhile.)
        self.assertTrue(other_thread_ran_during(lambda: self.scene.query(
            test="min_distance", subject="Chair", object="Mug",
            geometry="body")))

    def test_concurrent_queries_agree(self):
        # The GIL is released during a query; the scene serialises them.
        expected = self.scene.query(test="on", subject="Mug", object="Object")
        results = []

        def ask():
            results.append(self.scene.query(test="on", subject="Mug",
                                            object="Object"))

        threads = [threading.Thread(target=ask) for _ in range(4)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(results, [expected] * 4)


class EngineTest(unittest.TestCase):

    def test_replay_equals_program(self):
        status, out, err = run("replay", OFFICE, CARRY_MUG, "--quiet")
        self.assertEqual(status, 0, err)
        engine = semap.Engine(OFFICE)
        lines = [c.json() for c in engine.initial()]
        batches = semap.read_updates(CARRY_MUG)
        self.assertEqual(len(batches), 33)
        for batch in batches:
            changes = engine.apply(batch)
            self.assertTrue(all(c.seq == engine.seq for c in changes))
            lines += [c.json() for c in changes]
        self.assertEqual(lines, out.splitlines())
        self.assertEqual(engine.seq, 33)
        # The mug ends where it started: on the desk again.
        on = [f for f in engine.facts("mug_on_table")
              if f.subject == "mug_fig11"]
        self.assertEqual([(f.subject, f.object) for f in on],
                         [("mug_fig11", "desk_fig11")])

    def test_batch_forms_agree(self):
        move = {"pose": {"frame": "mug_2", "xyz": [2.0, 2.0, 0.0],
                         "quat": [0, 0, 0, 1]}}
        built = semap.Batch().pose("mug_2", [2.0, 2.0, 0.0], quat=[0, 0, 0, 1])
        self.assertEqual(len(built), 1)
        self.assertEqual(semap.parse_updates(built.lines())[0].lines(),
                         built.lines())
        a = semap.Engine(OFFICE)
        from_batch = a.apply(built)
        self.assertIn(("-", "mug_on_table", "mug_2", "conference_table_fig8"),
                      [(c.op, c.rel, c.subject, c.object) for c in from_batch])
        # The mug stands on the floor now; the same move as a dict and as
        # JSON text gives the same changes.
        back = a.query(test="on", subject="mug_2", object="Furniture")
        self.assertEqual(back, [])
        b = semap.Engine(OFFICE)
        self.assertEqual(b.apply(move), from_batch)
        c = semap.Engine(OFFICE)
        self.assertEqual(c.apply(json.dumps(move)), from_batch)
        # A list of dicts is one batch: one seq.
        changes = c.apply([move, {"remove": "mug_3"}])
        self.assertEqual({ch.seq for ch in changes}, {2})
        self.assertIn("mug_3", {ch.subject for ch in changes})

    def test_why_equals_program(self):
        engine = semap.Engine(OFFICE)
        for fact, holds in (("Office(room_5)", True), ("Office(room_11)", False)):
            status, out, _ = run("why", OFFICE, fact)
            e = engine.why(fact)
            self.assertEqual(e.holds, holds)
            self.assertEqual(status, 0 if holds else 1)
            self.assertEqual(e.text, out)
            self.assertEqual(e.tree["holds"], holds)
        offices = {f.subject for f in engine.facts("Office")}
        self.assertIn("room_5", offices)
        self.assertNotIn("room_11", offices)

    def test_refused_batch_changes_nothing(self):
        engine = semap.Engine(OFFICE)
        before = engine.facts()
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.jsonl")
            with open(bad, "w") as f:
                f.write('{"pose": {"frame": "no_such_frame", '
                        '"xyz": [1, 2, 3]}}\n')
            status, lines = cli_error("replay", OFFICE, bad, "--quiet")
            batches = semap.read_updates(bad)
            with self.assertRaises(semap.Error) as caught:
                engine.apply(batches[0])
        self.assertEqual(caught.exception.code, status)
        self.assertEqual(lines[0], f"semap replay: {bad}: rejected: "
                                   f"{caught.exception}")
        self.assertEqual(caught.exception.kind, "unknown_frame")
        self.assertEqual(engine.seq, 0)
        self.assertEqual(engine.facts(), before)

    def test_unknown_relation(self):
        engine = semap.Engine(OFFICE)
        status, lines = cli_error("why", OFFICE, "no_such(room_1)")
        with self.assertRaises(semap.Error) as caught:
            engine.why("no_such(room_1)")
        self.assertEqual(lines, [f"semap why: error: {caught.exception}"])
        self.assertEqual(caught.exception.code, status)
        with self.assertRaises(semap.Error) as caught:
            engine.facts("no_such")
        self.assertEqual(caught.exception.kind, "unknown_relation")


class BadInputTest(unittest.TestCase):
    """Each refusal reads as the program's, with its exit status."""

    @classmethod
    def setUpClass(cls):
        cls.scene = semap.load(OFFICE)

    def assert_query_error(self, cli_args, **options):
        status, lines = cli_error("query", OFFICE, *cli_args)
        with self.assertRaises(semap.Error) as caught:
            self.scene.query(**options)
        self.assertEqual(lines, [f"semap query: error: {caught.exception}"])
        self.assertEqual(caught.exception.code, status)
        self.assertEqual(status, semap.EXIT_BAD_INPUT)
        return caught.exception

    def test_unknown_class(self):
        e = self.assert_query_error(
            ["--test", "on", "--subject", "Unicorn", "--object", "Table"],
            test="on", subject="Unicorn", object="Table")
        self.assertEqual(e.kind, "unknown_class")
        self.assertIn("Unicorn", str(e))

    def test_bad_number(self):
        e = self.assert_query_error(
            ["--test", "within_range", "--subject", "Chair", "--object",
             "Table", "--range", "far"],
            test="within_range", subject="Chair", object="Table", range="far")
        self.assertEqual(e.kind, "bad_value")

    def test_unknown_test(self):
        self.assert_query_error(
            ["--test", "levitates", "--subject", "Mug", "--object", "Table"],
            test="levitates", subject="Mug", object="Table")

    def test_missing_scene(self):
        missing = os.path.join(tempfile.gettempdir(), "semap-no-such-scene.yaml")
        status, lines = cli_error("query", missing, "--test", "on",
                                  "--subject", "Mug", "--object", "Table")
        with self.assertRaises(semap.Error) as caught:
            semap.load(missing)
        self.assertEqual(lines, [f"semap query: error: {caught.exception}"])
        self.assertEqual(caught.exception.kind, "file_not_found")
        with self.assertRaises(semap.Error):
            semap.Engine(missing)

    def test_bad_update_line(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.jsonl")
            with open(bad, "w") as f:
                f.write('{"pose": {"frame": "mug_2", "xyz": [1, 2, 3]}}\n'
                        '{"pose": \n')
            status, lines = cli_error("replay", OFFICE, bad)
            with self.assertRaises(semap.Error) as caught:
                semap.read_updates(bad)
        self.assertEqual(lines[0], f"semap replay: {caught.exception}")
        self.assertEqual(caught.exception.code, status)
        self.assertEqual(caught.exception.kind, "parse")
        with self.assertRaises(semap.Error):
            semap.parse_updates('{"teleport": "mug_2"}')

    def test_wrong_types(self):
        with self.assertRaises(TypeError):
            self.scene.query(test="on", subject="Mug", objekt="Table")
        with self.assertRaises(TypeError):
            self.scene.query(test="on", subject="Mug", object=["Table"])


class DocsTest(unittest.TestCase):

    def test_readme_python_section(self):
        # The README's Python examples, run as doctests from the source tree.
        import doctest
        with open(os.path.join(SRC, "README.md")) as f:
            text = f.read()
        section = text[text.index("## From Python"):]
        section = section[:section.index("\n## ", 1)]
        self.assertIn(">>> ", section)
        # A code fence ends an example's expected output.
        section = "\n".join("" if line.startswith("```") else line
                             for line in section.splitlines())
        parser = doctest.DocTestParser()
        test = parser.get_doctest(section, {}, "README.md", "README.md", 0)
        self.assertGreater(len(test.examples), 8)
        runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
        cwd = os.getcwd()
        os.chdir(SRC)
        try:
            result = runner.run(test)
        finally:
            os.chdir(cwd)
        self.assertEqual(result.failed, 0)

    def test_help_reads_well(self):
        text = pydoc.render_doc(semap, renderer=pydoc.plaintext)
        for name in ("load", "Engine", "Batch", "Scene", "Error", "Row",
                     "Change", "read_updates", "semap query"):
            self.assertIn(name, text)
        for name in ("load", "read_updates", "parse_updates", "format_change"):
            self.assertTrue(getattr(semap, name).__doc__, name)
        for cls in (semap.Scene, semap.Engine, semap.Batch):
            for name, member in vars(cls).items():
                if not name.startswith("_") and callable(member):
                    self.assertTrue(member.__doc__, f"{cls.__name__}.{name}")


if __name__ == "__main__":
    unittest.main(verbosity=2)
