#!/usr/bin/python3
# SPDX-License-Identifier: Apache-2.0
"""`semap export` checked by an independent parser (rdflib) and by semap's
own answers: both formats parse to the same graph; every spec's triples and
fact values equal `semap query --json` with the spec's selectors, kinds and
parameters; the GeoSPARQL properties hold exactly for the topological specs'
pairs; class membership through rdfs:subClassOf* equals the scene's
taxonomy; after an update stream the graph differs from the first export
exactly where `semap replay` says facts changed (and in the poses of what
moved); bad input exits 2 with one line on stderr.

Usage: rdf_export_test.py SEMAP SOURCE_DIR WORK_DIR. Exits 77 (skipped) when
this interpreter has no rdflib (scripts/setup.sh installs python3-rdflib).
"""
import json
import os
import shutil
import sys

try:
    import rdflib
    from rdflib.compare import isomorphic
except ImportError as error:
    print(f"rdf_export_test: SKIPPED: {sys.executable} cannot import rdflib "
          f"({error}); scripts/setup.sh installs python3-rdflib")
    sys.exit(77)
import yaml

from cli_checks import Checks, run_program

SEMAP, SRC, WORK = sys.argv[1:4]
SCENE = os.path.join(SRC, "examples/office/office.yaml")
STREAM = os.path.join(SRC, "tests/dds/office_stream.jsonl")
BASE = "https://semap.dev/scene/office"
NS = {
    "semap": rdflib.Namespace("https://semap.dev/ns#"),
    "geo": rdflib.Namespace("http://www.opengis.net/ont/geosparql#"),
    "rdfs": rdflib.RDFS,
    "rdf": rdflib.RDF,
    "rel": rdflib.Namespace(BASE + "/rel#"),
    "cls": rdflib.Namespace(BASE + "/class#"),
    "inst": rdflib.Namespace(BASE + "#"),
}
SEM = NS["semap"]
GEO = NS["geo"]
TOLERANCE = 1e-12
checks = Checks("rdf_export_test")
failures = checks.failures
check = checks.check


def run(*args, expect=0):
    return run_program(SEMAP, *args, expect=expect)


def export(*args):
    return run("export", SCENE, *args).stdout


def parse(text, fmt):
    g = rdflib.Graph()
    g.parse(data=text, format=fmt)
    return g


def select(g, query, **iris):
    """Runs a SPARQL query with each {name} replaced by <iri> (rdflib's
    initBindings would bind after matching every triple)."""
    text = query.format(**{k: f"<{v}>" for k, v in iris.items()}) \
        if iris else query
    return [tuple(r) for r in g.query(text, initNs=NS)]


# ---- Both formats, deterministic, one graph --------------------------------
turtle = export("--format", "turtle")
ntriples = export("--format", "ntriples")
check(turtle == export(), "turtle is not the default format")
check(turtle == export("--format", "turtle"), "two turtle exports differ")
check(ntriples == export("--format", "ntriples"), "two ntriples exports differ")
out_file = os.path.join(WORK, "office.nt")
run("export", SCENE, "--format", "ntriples", "--out", out_file)
with open(out_file) as f:
    check(f.read() == ntriples, "--out differs from standard output")
g = parse(turtle, "turtle")
g_nt = parse(ntriples, "nt")
nt_lines = [l for l in ntriples.splitlines() if l.strip()]
print(f"turtle {len(g)} triples, ntriples {len(g_nt)} triples, "
      f"{len(nt_lines)} lines")
check(len(g) == len(g_nt), f"triple counts differ: turtle {len(g)}, "
      f"ntriples {len(g_nt)}")
check(len(nt_lines) == len(g_nt), "ntriples has repeated or extra lines")
check(isomorphic(g, g_nt), "turtle and ntriples graphs are not isomorphic")

# ---- The scene itself, read independently ----------------------------------
with open(SCENE) as f:
    scene = yaml.safe_load(f)
parent = dict(scene["taxonomy"])
model_class = {m["name"]: m["class"] for m in scene["models"]}
instance_class = {i["name"]: model_class[i["model"]] for i in scene["instances"]}


def is_a(cls, ancestor):
    while cls is not None:
        if cls == ancestor:
            return True
        cls = parent.get(cls)
    return False


# ---- Every spec equals semap query with the spec's options -----------------
def query_args(spec):
    args = ["query", SCENE, "--json", "--test", spec["test"]]
    for side in ("subject", "object"):
        sel = spec[side]
        args += [f"--{side}", sel["class"] if "class" in sel
                 else ",".join(sel["names"])]
        if "geometry" in sel:
            args += [f"--{side}-geometry", sel["geometry"]]
    for key in ("range", "gap", "mode", "model", "scale", "frame"):
        if key in spec:
            args += [f"--{key}", str(spec[key])]
    if spec.get("per_link"):
        args.append("--per-link")
    return args


def query_facts(spec):
    rows = [json.loads(l) for l in run(*query_args(spec)).stdout.splitlines()]
    return {(r["subject"], r["object"]): (r.get("value"), r.get("label"))
            for r in rows}


PAIRS = """SELECT ?sn ?on WHERE {{ ?s {p} ?o . ?s semap:name ?sn .
                                   ?o semap:name ?on }}"""
FACTS = """SELECT ?sn ?on ?v ?l WHERE {{
  ?f a semap:Fact ; semap:relation {p} ; semap:subject ?s ; semap:object ?o .
  OPTIONAL {{ ?f semap:value ?v }} OPTIONAL {{ ?f semap:label ?l }}
  ?s semap:name ?sn . ?o semap:name ?on }}"""


def graph_pairs(graph, prop):
    return {(str(s), str(o)) for s, o in select(graph, PAIRS, p=prop)}


def test_property(graph, spec_name):
    props = list(graph.objects(NS["rel"][spec_name], rdflib.RDFS.subPropertyOf))
    check(len(props) == 1, f"{spec_name}: {len(props)} super-properties")
    return props[0]


facts_by_spec = {}
for spec in scene["relations"]:
    name = spec["name"]
    expected = query_facts(spec)
    facts_by_spec[name] = expected
    prop = NS["rel"][name]
    got = graph_pairs(g, prop)
    check(got == set(expected), f"{name}: {len(got)} pairs in RDF, "
          f"{len(expected)} from semap query; only RDF: "
          f"{sorted(got - set(expected))[:5]}, only query: "
          f"{sorted(set(expected) - got)[:5]}")
    check(str(g.value(prop, SEM.test)) == spec["test"], f"{name}: semap:test")
    tp = test_property(g, name)
    check(graph_pairs(g, tp) >= got, f"{name}: pairs lack {tp}")
    nodes = {(str(s), str(o)): (v, l) for s, o, v, l in select(g, FACTS, p=prop)}
    valued = {k for k, (v, l) in expected.items() if v is not None or l}
    check(set(nodes) == valued, f"{name}: {len(nodes)} fact nodes, "
          f"{len(valued)} valued facts")
    for key in valued & set(nodes):
        v, l = expected[key]
        rv, rl = nodes[key]
        if v is not None:
            check(rv is not None and abs(float(rv) - v) <= TOLERANCE,
                  f"{name} {key}: value {rv} in RDF, {v} from semap query")
            check(rv is not None and rv.datatype == rdflib.XSD.double,
                  f"{name} {key}: value is not an xsd:double")
        if l:
            check(str(rl) == l, f"{name} {key}: label {rl}, query {l}")
    print(f"{name}: {len(got)} facts, {len(nodes)} fact nodes agree")
check(sum(len(v) for v in facts_by_spec.values()) > 0, "no facts at all")

# ---- GeoSPARQL: sfWithin of the `in` spec, and each geo property overall ----
in_spec = next(s for s in scene["relations"] if s["test"] == "in")
WITHIN_OF_IN = """SELECT ?sn ?on WHERE {
  ?p rdfs:subPropertyOf geo:sfWithin ; semap:test "in" .
  ?s ?p ?o . ?s geo:sfWithin ?o .
  ?s semap:name ?sn . ?o semap:name ?on }"""
got = {(str(s), str(o)) for s, o in select(g, WITHIN_OF_IN)}
check(got == set(query_facts(in_spec)),
      f"geo:sfWithin of {in_spec['name']} differs from semap query --test in")
GEO_OF = {"in": "sfWithin", "inside": "sfWithin", "contains": "sfContains",
          "intersects": "sfIntersects", "touches": "sfTouches",
          "equals": "sfEquals"}
for geo_name in sorted(set(GEO_OF.values())):
    expected = set()
    for spec in scene["relations"]:
        mapped = GEO_OF.get(spec["test"])
        if spec["test"] in ("in", "inside", "contains") and \
                spec.get("mode") == "relaxed":
            mapped = "sfIntersects"
        if mapped == geo_name:
            expected |= set(facts_by_spec[spec["name"]])
    got = graph_pairs(g, GEO[geo_name])
    check(got == expected, f"geo:{geo_name}: {len(got)} pairs, expected "
          f"{len(expected)}")
    print(f"geo:{geo_name}: {len(got)} pairs agree")

# ---- `on` values through the test property ----------------------------------
ON_VALUES = """SELECT ?sn ?on ?v WHERE {
  ?p semap:test "on" . ?f semap:relation ?p ; semap:value ?v ;
  semap:subject ?s ; semap:object ?o . ?s semap:on ?o .
  ?s semap:name ?sn . ?o semap:name ?on }"""
on_expected = {}
for spec in scene["relations"]:
    if spec["test"] == "on":
        for k, (v, _) in facts_by_spec[spec["name"]].items():
            on_expected.setdefault(k, set()).add(v)
on_got = {}
for s, o, v in select(g, ON_VALUES):
    on_got.setdefault((str(s), str(o)), set()).add(float(v))
check(set(on_got) == set(on_expected), "semap:on pairs differ")
for k in set(on_got) & set(on_expected):
    check(len(on_got[k]) == len(on_expected[k]) and all(
        abs(a - b) <= TOLERANCE
        for a, b in zip(sorted(on_got[k]), sorted(on_expected[k]))),
        f"on values of {k}: {on_got[k]} vs {on_expected[k]}")

# ---- Classes through rdfs:subClassOf* --------------------------------------
MEMBERS = """SELECT ?n WHERE {{ ?x a/rdfs:subClassOf* {c} ; semap:name ?n }}"""
for cls in ("Mug", "Container", "Table", "Chair", "Furniture", "Room"):
    got = {str(n) for (n,) in select(g, MEMBERS, c=NS["cls"][cls])}
    expected = {n for n, c in instance_class.items() if is_a(c, cls)}
    check(got == expected, f"members of {cls}: {len(got)} in RDF, "
          f"{len(expected)} in the scene")
    check(cls != "Mug" or len(expected) > 0, "the scene has no mugs")
    print(f"{cls}: {len(got)} members agree")
for cls, par in parent.items():
    sup = g.value(NS["cls"][cls], rdflib.RDFS.subClassOf)
    check((sup is None and par is None) or sup == NS["cls"][par],
          f"{cls} rdfs:subClassOf {sup}, taxonomy parent {par}")

# ---- After an update stream: differs exactly where replay says -------------
replay = run("replay", "--quiet", SCENE, STREAM).stdout
state, initial = {}, None
for line in replay.splitlines():
    r = json.loads(line)
    if r["seq"] > 0 and initial is None:
        initial = set(state)
    key = (r["rel"], r["subject"], r.get("object"))
    if r["op"] == "-":
        state.pop(key, None)
    else:
        state[key] = r.get("value")
final = set(state)
# Spatial facts come from the specs; the rest the scene's rules derive
# (unary: a class, as rdf:type; binary: a rel: property).
spec_names = {sp["name"] for sp in scene["relations"]}
derived_initial = {k for k in initial if k[0] not in spec_names}
derived_final = {k for k in final if k[0] not in spec_names}
initial = {k for k in initial if k[0] in spec_names}
final = {k for k in final if k[0] in spec_names}
check(initial == {(n, s, o) for n, f in facts_by_spec.items() for s, o in f},
      "replay's seq 0 differs from semap query")
check(any(k[2] is None for k in derived_initial) and
      any(k[2] is not None for k in derived_initial),
      "the office rules derive no unary or no binary fact")
check(initial != final, "the update stream changes no fact")
after_text = export(STREAM, "--format", "turtle")
check(after_text == export(STREAM), "two exports after the stream differ")
after = parse(after_text, "turtle")
specs = [s["name"] for s in scene["relations"]]
props = {n: test_property(g, n) for n in specs}


def fact_triples(graph):
    """Every triple between parties: spec, test and label properties."""
    parties = set(graph.subjects(SEM.name, None))
    return {(s, p, o) for s, p, o in graph
            if s in parties and o in parties and p != SEM.linkOf}


def expected_fact_triples(facts, derived, graph):
    out = set()
    for rel, s, o in facts:
        si, oi = NS["inst"][quote(s)], NS["inst"][quote(o)]
        out.add((si, NS["rel"][rel], oi))
        out.add((si, props[rel], oi))
    for rel, s, o in derived:
        if o is not None:
            out.add((NS["inst"][quote(s)], NS["rel"][rel], NS["inst"][quote(o)]))
    for s, p, o in graph:
        if str(p).startswith(str(GEO) + "rcc8") or \
                str(p).startswith(str(SEM) + "rcc5"):
            out.add((s, p, o))
    return out


def quote(name):
    return "".join(c if c.isascii() and (c.isalnum() or c in "_-")
                   else "".join(f"%{b:02X}" for b in c.encode())
                   for c in name)


before_facts, after_facts = fact_triples(g), fact_triples(after)
check(before_facts == expected_fact_triples(initial, derived_initial, g),
      "fact triples of the first export differ from the grounding")
check(after_facts == expected_fact_triples(final, derived_final, after),
      "fact triples after the stream differ from replay's final state")
added = {(str(p).split("#")[1], str(after.value(s, SEM.name)),
          str(after.value(o, SEM.name)))
         for s, p, o in after_facts - before_facts
         if str(p).startswith(str(NS["rel"]))}
removed = {(str(p).split("#")[1], str(g.value(s, SEM.name)),
            str(g.value(o, SEM.name)))
           for s, p, o in before_facts - after_facts
           if str(p).startswith(str(NS["rel"]))}
binary_initial = initial | {k for k in derived_initial if k[2] is not None}
binary_final = final | {k for k in derived_final if k[2] is not None}
check(added == binary_final - binary_initial, f"added facts {sorted(added)[:5]} "
      f"vs replay {sorted(binary_final - binary_initial)[:5]}")
check(removed == binary_initial - binary_final, f"removed facts "
      f"{sorted(removed)[:5]} vs replay {sorted(binary_initial - binary_final)[:5]}")
# Derived classes: rdf:type of exactly the derived members (beside the
# model class), before and after the stream.
for graph, derived in ((g, derived_initial), (after, derived_final)):
    for rel in {k[0] for k in derived if k[2] is None}:
        got = {str(graph.value(x, SEM.name))
               for x in graph.subjects(rdflib.RDF.type, NS["cls"][rel])}
        want = {k[1] for k in derived if k[0] == rel and k[2] is None}
        want |= {n for n, c in instance_class.items() if is_a(c, rel)}
        check(got == want, f"rdf:type {rel}: {sorted(got)[:4]} vs derived "
              f"and model classes {sorted(want)[:4]}")
print(f"after the stream: +{len(added)} -{len(removed)} facts, as replay says")
# Outside the facts, only the poses of what moved change.
moved = {"mug_fig11", "cabinet_1", "robot_box"}


def plain(graph):
    return {t for t in graph if not isinstance(t[0], rdflib.BNode)} - \
        fact_triples(graph)


for s, p, o in plain(after) ^ plain(g):
    name = str((after.value(s, SEM.name) or g.value(s, SEM.name)))
    check(name.split("/")[0] in moved and p in (
        SEM.x, SEM.y, SEM.z, SEM.qx, SEM.qy, SEM.qz, SEM.qw),
        f"unexpected change after the stream: {s} {p} {o}")

# ---- Bad input: exit 2, one line on stderr, nothing written ----------------
bad_stream = os.path.join(WORK, "bad.jsonl")
with open(bad_stream, "w") as f:
    f.write('{"pose": {"frame": "mug_fig11", "xyz": [1, 1, 1], '
            '"quat": [0, 0, 0, 1]}}\n'
            '{"pose": {"frame": "no_such_frame", "xyz": [0, 0, 0], '
            '"quat": [0, 0, 0, 1]}}\n')
not_written = os.path.join(WORK, "not_written.ttl")
cases = [
    (["export", os.path.join(WORK, "missing.yaml")], "missing.yaml"),
    (["export", SCENE, "--format", "xml"], "xml"),
    (["export", SCENE, os.path.join(WORK, "missing.jsonl")], "missing.jsonl"),
    (["export", SCENE, bad_stream, "--out", not_written], "no_such_frame"),
    (["export", SCENE, "--base", "not an iri"], "not an absolute IRI"),
    (["export", SCENE, "--out", os.path.join(WORK, "no/such/dir/x.ttl")],
     "x.ttl"),
]
for args, needle in cases:
    p = run(*args, expect=None)
    lines = p.stderr.splitlines()
    check(p.returncode == 2, f"{args}: exit {p.returncode}, expected 2")
    check(len(lines) == 1 and needle in p.stderr,
          f"{args}: stderr is not one line naming {needle!r}: {p.stderr!r}")
    check(p.stdout == "", f"{args}: wrote to stdout")
check(not os.path.exists(not_written), "a rejected export wrote its --out file")

if failures:
    print(f"rdf_export_test: {len(failures)} failures")
    sys.exit(1)
print("rdf_export_test: all checks passed")
