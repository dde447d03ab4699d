// SPDX-License-Identifier: Apache-2.0
// Tests of the RDF writer (rules/rdf_export.h) on a small scene built here:
// the IRIs of instances and link parties, escaping of names in IRIs and
// literals, the GeoSPARQL and semap properties of facts, fact nodes with
// values that read back exactly, derived facts, determinism and the
// N-Triples line count. The office scene is checked against rdflib and
// `semap query` by tests/apps/rdf_export_test.py.
#include "rules/rdf_export.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "incremental/engine.h"

namespace semap::rules {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr const char* kBase = "https://example.org/lab";
constexpr const char* kNs = "https://example.org/lab#";

// A table, a mug on it, a second mug whose name needs escaping, a two-link
// cabinet (link parties) and a room; specs with a value (on), a label
// (rcc8), a GeoSPARQL test (in) and a per-link test.
constexpr const char* kScene = R"(
semap: 1
taxonomy:
  Object: null
  Table: Object
  Container: Object
  Mug: Container
  Cabinet: Object
  Room: null
models:
  - name: table
    class: Table
    links:
      - name: top
        geometry:
          - box: {size: [1.0, 0.8, 0.75]}
            origin: {xyz: [0, 0, 0.375]}
  - name: mug
    class: Mug
    links:
      - name: body
        geometry:
          - cylinder: {radius: 0.04, length: 0.1}
            origin: {xyz: [0, 0, 0.05]}
  - name: cabinet
    class: Cabinet
    links:
      - name: carcass
        geometry:
          - box: {size: [0.5, 0.5, 0.6]}
            origin: {xyz: [0, 0, 0.3]}
      - name: drawer
        geometry:
          - box: {size: [0.45, 0.45, 0.2]}
    joints:
      - name: slide
        type: prismatic
        parent: carcass
        child: drawer
        origin: {xyz: [0, 0, 0.4]}
        axis: [1, 0, 0]
        limits: {lower: 0, upper: 0.4}
  - name: room
    class: Room
    links:
      - name: space
        geometry:
          - polygon: {points: [[-2, -2], [6, -2], [6, 4], [-2, 4]], height: 3}
instances:
  - name: room1
    model: room
  - name: table1
    model: table
    pose: {xyz: [0, 0, 0]}
  - name: mug1
    model: mug
    pose: {xyz: [0.1, 0.1, 0.7505]}
  - name: "mug \"two\"/ü"
    model: mug
    pose: {xyz: [3.2, 0, 0], rpy: [0, 0, 1.5]}
  - name: cab
    model: cabinet
    pose: {xyz: [0.6, 0.2, 0]}
relations:
  - name: mug_on_table
    test: "on"
    subject: {class: Mug, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
  - name: object_in_room
    test: in
    subject: {class: Object, geometry: aabb2d}
    object: {class: Room, geometry: aabb2d}
    mode: strict
  - name: table_rcc8
    test: rcc8
    subject: {class: Table, geometry: aabb2d}
    object: {class: Object, geometry: aabb2d}
  - name: cabinet_touches_table
    test: intersects
    subject: {class: Cabinet, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    per_link: true
)";

incremental::Engine MakeEngine() {
  const SceneDescription scene = LoadSceneString(kScene, ".", "lab.yaml");
  return incremental::Engine(BuildWorld(scene), scene.relations);
}

std::string Export(const incremental::Engine& engine, RdfFormat format,
                   const std::vector<DerivedFact>& derived = {}) {
  std::ostringstream out;
  RdfOptions options;
  options.base = kBase;
  WriteRdf(engine, derived, format, out, options);
  return out.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string I(const std::string& local) {
  return "<" + std::string(kNs) + local + ">";
}
std::string S(const std::string& local) {
  return "<https://semap.dev/ns#" + local + ">";
}
std::string Rel(const std::string& name) {
  return "<https://example.org/lab/rel#" + name + ">";
}
std::string Cls(const std::string& name) {
  return "<https://example.org/lab/class#" + name + ">";
}
constexpr const char* kType =
    "<http://www.w3.org/1999/02/22-rdf-syntax-ns#type>";
std::string Geo(const std::string& local) {
  return "<http://www.opengis.net/ont/geosparql#" + local + ">";
}

TEST(RdfLocalName, KeepsSafeCharactersAndPercentEncodesTheRest) {
  EXPECT_EQ(RdfLocalName("mug_1-a"), "mug_1-a");
  EXPECT_EQ(RdfLocalName("kuka/link_7"), "kuka%2Flink_7");
  EXPECT_EQ(RdfLocalName("a b.c"), "a%20b%2Ec");
  EXPECT_EQ(RdfLocalName("100%"), "100%25");
  EXPECT_EQ(RdfLocalName("ü"), "%C3%BC");
  EXPECT_EQ(RdfLocalName("#<>\"\\"), "%23%3C%3E%22%5C");
  // Distinct names stay distinct: `%` itself is encoded.
  EXPECT_NE(RdfLocalName("a/b"), RdfLocalName("a%2Fb"));
}

TEST(RdfBase, DefaultFromSceneFileAndChecks) {
  EXPECT_EQ(DefaultRdfBase("examples/office/office.yaml"),
            "https://semap.dev/scene/office");
  EXPECT_EQ(DefaultRdfBase("my scene.json"),
            "https://semap.dev/scene/my%20scene");
  EXPECT_FALSE(CheckRdfBase("https://example.org/lab"));
  EXPECT_FALSE(CheckRdfBase("urn:semap:lab#"));
  ASSERT_TRUE(CheckRdfBase("example.org/lab"));
  EXPECT_THAT(*CheckRdfBase("example.org/lab"),
              HasSubstr("not an absolute IRI"));
  EXPECT_THAT(*CheckRdfBase("http://a b"), HasSubstr("offset 8"));
  EXPECT_THAT(*CheckRdfBase("http://a#b"), HasSubstr("fragment"));
}

TEST(WriteRdf, RejectsBadBaseAndWritesNothing) {
  const incremental::Engine engine = MakeEngine();
  std::ostringstream out;
  RdfOptions options;
  options.base = "not an iri";
  try {
    WriteRdf(engine, {}, RdfFormat::kTurtle, out, options);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadValue);
    EXPECT_THAT(e.what(), HasSubstr("not an absolute IRI"));
  }
  EXPECT_TRUE(out.str().empty());
}

TEST(WriteRdf, InstancesHaveClassModelNameAndWorldPose) {
  const std::string nt = Export(MakeEngine(), RdfFormat::kNTriples);
  EXPECT_THAT(nt, HasSubstr(I("mug1") + " " + kType + " " + Cls("Mug") + " ."));
  EXPECT_THAT(nt,
              HasSubstr(I("mug1") + " " + kType + " " + S("Instance") + " ."));
  EXPECT_THAT(nt, HasSubstr(I("mug1") + " " + S("model") + " \"mug\" ."));
  EXPECT_THAT(nt, HasSubstr(I("mug1") + " " + S("parentFrame") + " \"map\" ."));
  EXPECT_THAT(
      nt,
      HasSubstr(I("mug1") + " " + S("z") +
                " \"0.7505\"^^<http://www.w3.org/2001/XMLSchema#double> ."));
  EXPECT_THAT(nt,
              HasSubstr(I("mug1") + " " + S("qw") +
                        " \"1\"^^<http://www.w3.org/2001/XMLSchema#double> ."));
  EXPECT_THAT(nt,
              HasSubstr(Cls("Mug") +
                        " <http://www.w3.org/2000/01/rdf-schema#subClassOf> " +
                        Cls("Container") + " ."));
  EXPECT_THAT(nt, HasSubstr(Cls("Room") + " " + kType +
                            " <http://www.w3.org/2002/07/owl#Class> ."));
  EXPECT_THAT(
      nt, Not(HasSubstr(Cls("Room") +
                        " <http://www.w3.org/2000/01/rdf-schema#subClassOf>")));
}

TEST(WriteRdf, LinkPartiesAreInstanceSlashLinkPercentEncoded) {
  const std::string nt = Export(MakeEngine(), RdfFormat::kNTriples);
  const std::string drawer = I("cab%2Fdrawer");
  EXPECT_THAT(nt, HasSubstr(drawer + " " + kType + " " + S("Link") + " ."));
  EXPECT_THAT(nt,
              HasSubstr(drawer + " " + S("linkOf") + " " + I("cab") + " ."));
  EXPECT_THAT(nt, HasSubstr(drawer + " " + S("name") + " \"cab/drawer\" ."));
  // The root link's frame is the instance frame, named after the instance.
  EXPECT_THAT(nt, HasSubstr(drawer + " " + S("parentFrame") + " \"cab\" ."));
  EXPECT_THAT(nt, HasSubstr(I("cab%2Fcarcass") + " " + S("parentFrame") +
                            " \"map\" ."));
  // The per-link spec relates link parties: the drawer (z 0.3..0.5) meets
  // the table top (z 0..0.75).
  EXPECT_THAT(nt, HasSubstr(drawer + " " + Rel("cabinet_touches_table") + " " +
                            I("table1") + " ."));
  EXPECT_THAT(nt, HasSubstr(drawer + " " + Geo("sfIntersects") + " " +
                            I("table1") + " ."));
}

TEST(WriteRdf, NamesAreEscapedInIrisAndLiterals) {
  const incremental::Engine engine = MakeEngine();
  const std::string nt = Export(engine, RdfFormat::kNTriples);
  const std::string iri = I("mug%20%22two%22%2F%C3%BC");
  EXPECT_THAT(
      nt, HasSubstr(iri + " " + S("name") + " \"mug \\\"two\\\"/\\u00FC\" ."));
  // Turtle keeps UTF-8 in literals and writes percent-encoded names as
  // full IRIs, plain ones as prefixed names.
  const std::string ttl = Export(engine, RdfFormat::kTurtle);
  EXPECT_THAT(ttl, HasSubstr("\n" + I("mug%20%22two%22%2F%C3%BC") + "\n"));
  EXPECT_THAT(ttl, HasSubstr("mug \"two\"/ü"));
  EXPECT_THAT(ttl, HasSubstr("\n" + I("cab%2Fdrawer") + "\n"));
  EXPECT_THAT(ttl, Not(HasSubstr("\\%")));
  EXPECT_THAT(ttl, HasSubstr("rel:mug_on_table inst:table1"));
  // N-Triples is ASCII.
  EXPECT_TRUE(std::all_of(nt.begin(), nt.end(), [](char c) {
    return static_cast<unsigned char>(c) < 0x80;
  }));
}

TEST(WriteRdf, FactsGetSpecAndTestPropertiesAndValueNodes) {
  const incremental::Engine engine = MakeEngine();
  const std::string nt = Export(engine, RdfFormat::kNTriples);
  EXPECT_THAT(nt, HasSubstr(I("mug1") + " " + Rel("mug_on_table") + " " +
                            I("table1") + " ."));
  EXPECT_THAT(nt,
              HasSubstr(I("mug1") + " " + S("on") + " " + I("table1") + " ."));
  EXPECT_THAT(nt, HasSubstr(I("mug1") + " " + Geo("sfWithin") + " " +
                            I("room1") + " ."));
  EXPECT_THAT(
      nt, HasSubstr(Rel("object_in_room") +
                    " <http://www.w3.org/2000/01/rdf-schema#subPropertyOf> " +
                    Geo("sfWithin") + " ."));
  EXPECT_THAT(
      nt, HasSubstr(Rel("mug_on_table") +
                    " <http://www.w3.org/2000/01/rdf-schema#subPropertyOf> " +
                    S("on") + " ."));
  // The table's footprint strictly contains the mug's: ntppi.
  EXPECT_THAT(nt, HasSubstr(I("table1") + " " + Geo("rcc8ntppi") + " " +
                            I("mug1") + " ."));

  // The value node of mug1 on table1 reads back as the engine's value.
  const std::vector<PairFact> facts = engine.Facts("mug_on_table").value();
  ASSERT_EQ(facts.size(), 1u);
  ASSERT_TRUE(facts[0].value);
  const std::regex subject_line(
      "(_:fact[0-9]+) " + S("subject") + " " +
      std::regex_replace(I("mug1"), std::regex("[.^$|()\\[\\]{}*+?\\\\]"),
                         "\\$&") +
      " \\.");
  std::set<std::string> nodes;
  for (const std::string& line : Lines(nt)) {
    std::smatch m;
    if (std::regex_match(line, m, subject_line)) nodes.insert(m[1]);
  }
  bool found = false;
  for (const std::string& node : nodes) {
    const std::string rel_line =
        node + " " + S("relation") + " " + Rel("mug_on_table") + " .";
    if (nt.find(rel_line) == std::string::npos) continue;
    const std::string prefix = node + " " + S("value") + " \"";
    const size_t at = nt.find(prefix);
    ASSERT_NE(at, std::string::npos);
    const double v = std::strtod(nt.c_str() + at + prefix.size(), nullptr);
    EXPECT_EQ(v, *facts[0].value);
    EXPECT_THAT(nt, HasSubstr(node + " " + S("test") + " \"on\" ."));
    EXPECT_THAT(nt,
                HasSubstr(node + " " + S("subjectGeometry") + " \"aabb3d\" ."));
    found = true;
  }
  EXPECT_TRUE(found) << nt;
}

TEST(WriteRdf, DerivedFactsBecomeTypesAndRelations) {
  const incremental::Engine engine = MakeEngine();
  const std::string nt = Export(engine, RdfFormat::kNTriples,
                                {{"near_pair", "mug1", "cab"},
                                 {"Workplace", "table1", ""},
                                 {"Mug", "mug1", ""}});
  EXPECT_THAT(
      nt, HasSubstr(I("table1") + " " + kType + " " + Cls("Workplace") + " ."));
  EXPECT_THAT(nt, HasSubstr(Cls("Workplace") + " " + kType +
                            " <http://www.w3.org/2002/07/owl#Class> ."));
  EXPECT_THAT(nt, HasSubstr(I("mug1") + " " + Rel("near_pair") + " " +
                            I("cab") + " ."));
  EXPECT_THAT(nt, HasSubstr(Rel("near_pair") + " " + kType + " " +
                            S("DerivedRelation") + " ."));
  // A derived class the model already has is one triple, not two.
  const std::string mug_type =
      I("mug1") + " " + kType + " " + Cls("Mug") + " .";
  EXPECT_EQ(nt.find(mug_type), nt.rfind(mug_type));

  std::ostringstream out;
  try {
    WriteRdf(engine, {{"", "mug1", ""}}, RdfFormat::kTurtle, out);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadValue);
    EXPECT_THAT(e.what(), HasSubstr("derived fact 1"));
  }
}

TEST(WriteRdf, IsDeterministic) {
  const incremental::Engine a = MakeEngine();
  const incremental::Engine b = MakeEngine();
  for (RdfFormat format : {RdfFormat::kTurtle, RdfFormat::kNTriples}) {
    SCOPED_TRACE(ToString(format));
    const std::string first =
        Export(a, format, {{"x", "mug1", "cab"}, {"Y", "cab", ""}});
    EXPECT_EQ(first,
              Export(a, format, {{"Y", "cab", ""}, {"x", "mug1", "cab"}}));
    EXPECT_EQ(first,
              Export(b, format, {{"x", "mug1", "cab"}, {"Y", "cab", ""}}));
  }
}

TEST(WriteRdf, NTriplesHasOneDistinctTriplePerLine) {
  const incremental::Engine engine = MakeEngine();
  const std::vector<std::string> lines =
      Lines(Export(engine, RdfFormat::kNTriples));
  const std::set<std::string> distinct(lines.begin(), lines.end());
  EXPECT_EQ(distinct.size(), lines.size());
  for (const std::string& line : lines) {
    EXPECT_TRUE(line.size() > 2 && line.compare(line.size() - 2, 2, " .") == 0)
        << line;
  }
  // Counted by hand for kScene:
  //   classes: 7 x (owl:Class, rdfs:Class, label) + 4 subClassOf      = 25
  //   instances: 5 x (2 types, name, model, parentFrame, 7 pose)     = 60
  //   links of cab: 2 x (type, name, linkName, linkOf, parent, 7)    = 24
  //   specs: 4 x the common triples plus their parameters (on: gap,
  //     scale, frame; in: mode; intersects: perLink; rcc8: none)    = 39
  //   facts, see below.
  size_t facts = 0, values = 0;
  for (const std::string& name : engine.spec_names()) {
    const std::vector<PairFact> spec_facts = engine.Facts(name).value();
    for (const PairFact& f : spec_facts) {
      // Spec and test property, plus geo:rcc8xx for rcc8.
      facts += name == "table_rcc8" ? 3 : 2;
      // Fact node: type, relation, subject, object, value or label, test,
      // two geometries.
      if (f.value || !f.label.empty()) values += 8;
    }
  }
  // object_in_room shares nothing with other specs, so no triple repeats.
  EXPECT_EQ(lines.size(), 25u + 60u + 24u + 39u + facts + values);
}

TEST(WriteRdf, ReportsAFailedStream) {
  const incremental::Engine engine = MakeEngine();
  std::ostringstream out;
  out.setstate(std::ios::badbit);
  try {
    WriteRdf(engine, {}, RdfFormat::kNTriples, out);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFileNotFound);
    EXPECT_THAT(e.what(), HasSubstr("cannot write"));
  }
}

}  // namespace
}  // namespace semap::rules
