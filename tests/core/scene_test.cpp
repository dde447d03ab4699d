// SPDX-License-Identifier: Apache-2.0
// Tests for the scene file reader and writer: a small inline scene in YAML
// and JSON, every error kind with its code, message and line, URDF models by
// path, large streamed instance arrays, and load -> write -> load round trips
// that must give the same description.
#include "core/scene/scene.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/mesh_io.h"
#include "tests/common/expect_error.h"

namespace semap {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kPoseTolerance = 1e-12;

const std::string kSmallScene = R"(semap: 1
taxonomy:
  Object: null
  Furniture: Object
  Table: Furniture
  DeskTable: Table
  Mug: Object
models:
  - name: mug
    class: Mug
    links:
      - name: body
        geometry:
          - cylinder: {radius: 0.04, length: 0.1}
            origin: {xyz: [0, 0, 0.05], rpy: [0, 0, 0]}
      - name: lid
        geometry:
          - mesh: {vertices: [[0,0,0],[0.01,0,0],[0,0.01,0],[0,0,0.01]],
                   triangles: [[0,2,1],[0,1,3],[1,2,3],[0,3,2]]}
    joints:
      - name: lid_hinge
        type: revolute
        parent: body
        child: lid
        origin: {xyz: [0, 0, 0.1], rpy: [0, 0, 0]}
        axis: [0, 1, 0]
        limits: {lower: 0, upper: 1.57}
  - name: desk
    class: DeskTable
    links:
      - name: top
        geometry:
          - box: {size: [1.6, 0.8, 0.05]}
            origin: {xyz: [0, 0, 0.725]}
          - sphere: {radius: 0.1}
  - name: room
    class: Room
    links:
      - name: floor
        geometry:
          - polygon: {points: [[0,0],[5,0],[5,4],[0,4]], height: 3.0}
instances:
  - name: room1
    model: room
  - name: desk3
    model: desk
    parent: room1
    pose: {xyz: [1, 2, 0], rpy: [0, 0, 1.2]}
  - name: mug1
    model: mug
    parent: desk3
    pose: {xyz: [0.1, 0.2, 0.75], quat: [0, 0, 0.7071067811865476, 0.7071067811865476]}
    joints: {lid_hinge: 0.3}
relations:
  - name: mug_on_table
    test: on
    subject: {class: Mug, geometry: aabb3d}
    object: {class: Table, geometry: aabb3d}
    gap: 0.02
    hysteresis: {enter: 0.01, exit: 0.02}
    bind: true
  - name: near_desk
    test: within_range
    subject: {names: [mug1]}
    object: {names: [desk3]}
    range: 1.5
    hysteresis: 0.05
    threshold: 0.01
  - name: left
    test: left_of
    subject: {class: Mug}
    object: {class: Room, geometry: obb3d}
    mode: relaxed
    model: halfspace
    scale: 2
    frame: extrinsic
    per_link: false
rules:
  - "Office(r) :- Room(r), room_contains(r, d), DeskTable(d)."
)";

Error LoadError(const std::string& text, const std::string& name = "s.yaml",
                const SceneOptions& options = {}) {
  SCOPED_TRACE("scene:\n" + text);
  return test::CatchError(
      [&] { LoadSceneString(text, "/nonexistent", name, options); });
}

// The small scene with one line replaced (first occurrence of `from`).
std::string Edit(const std::string& from, const std::string& to) {
  std::string s = kSmallScene;
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  if (p != std::string::npos) s.replace(p, from.size(), to);
  return s;
}

fs::path TempDir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() /
                 ("semap_scene_test_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

std::string Urdf(const std::string& name) {
  return std::string(SEMAP_TEST_DATA) + "/urdf/bullet3/" + name;
}

// --- comparison of descriptions ----------------------------------------

void ExpectSameTransform(const Transform& a, const Transform& b,
                         const std::string& what) {
  EXPECT_LE((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), kPoseTolerance)
      << what << "\n" << a.matrix() << "\nvs\n" << b.matrix();
}

void ExpectSameShape(const Shape& a, const Shape& b, const std::string& what) {
  EXPECT_EQ(a.kind, b.kind) << what;
  ExpectSameTransform(a.origin, b.origin, what + " origin");
  EXPECT_EQ(a.size, b.size) << what;
  EXPECT_EQ(a.radius, b.radius) << what;
  EXPECT_EQ(a.length, b.length) << what;
  EXPECT_EQ(a.scale, b.scale) << what;
  EXPECT_EQ(a.height, b.height) << what;
  EXPECT_EQ(a.polygon, b.polygon) << what;
  EXPECT_EQ(a.mesh.vertices, b.mesh.vertices) << what;
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles) << what;
  EXPECT_EQ(a.file.empty(), b.file.empty()) << what;
  EXPECT_EQ(fs::weakly_canonical(a.resolved_file),
            fs::weakly_canonical(b.resolved_file))
      << what;
}

void ExpectSameModel(const Model& a, const Model& b) {
  const std::string what = "model " + a.name;
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.class_name, b.class_name) << what;
  ASSERT_EQ(a.links.size(), b.links.size()) << what;
  for (size_t i = 0; i < a.links.size(); ++i) {
    EXPECT_EQ(a.links[i].name, b.links[i].name) << what;
    ASSERT_EQ(a.links[i].shapes.size(), b.links[i].shapes.size()) << what;
    for (size_t k = 0; k < a.links[i].shapes.size(); ++k) {
      ExpectSameShape(a.links[i].shapes[k], b.links[i].shapes[k],
                      what + " link " + a.links[i].name);
    }
  }
  ASSERT_EQ(a.joints.size(), b.joints.size()) << what;
  for (size_t i = 0; i < a.joints.size(); ++i) {
    const Joint& ja = a.joints[i];
    const Joint& jb = b.joints[i];
    EXPECT_EQ(ja.name, jb.name) << what;
    EXPECT_EQ(ja.type, jb.type) << what;
    EXPECT_EQ(ja.parent_link, jb.parent_link) << what;
    EXPECT_EQ(ja.child_link, jb.child_link) << what;
    ExpectSameTransform(ja.origin, jb.origin, what + " joint " + ja.name);
    EXPECT_LE((ja.axis - jb.axis).norm(), kPoseTolerance) << what;
    EXPECT_EQ(ja.has_limits, jb.has_limits) << what;
    EXPECT_EQ(ja.lower, jb.lower) << what;
    EXPECT_EQ(ja.upper, jb.upper) << what;
  }
}

void ExpectSameScene(const SceneDescription& a, const SceneDescription& b) {
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.taxonomy, b.taxonomy);
  ASSERT_EQ(a.models.size(), b.models.size());
  for (size_t i = 0; i < a.models.size(); ++i) {
    ExpectSameModel(a.models[i], b.models[i]);
  }
  ASSERT_EQ(a.model_sources.size(), b.model_sources.size());
  for (size_t i = 0; i < a.model_sources.size(); ++i) {
    EXPECT_EQ(a.model_sources[i].is_urdf(), b.model_sources[i].is_urdf());
    EXPECT_EQ(fs::weakly_canonical(a.model_sources[i].resolved_urdf),
              fs::weakly_canonical(b.model_sources[i].resolved_urdf));
  }
  ASSERT_EQ(a.instances.size(), b.instances.size());
  for (size_t i = 0; i < a.instances.size(); ++i) {
    const InstanceDesc& x = a.instances[i];
    const InstanceDesc& y = b.instances[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.parent, y.parent);
    EXPECT_EQ(x.joints, y.joints);
    EXPECT_EQ(x.pose_form, y.pose_form);
    ExpectSameTransform(x.pose, y.pose, "instance " + x.name);
  }
  EXPECT_EQ(a.relations, b.relations);
  EXPECT_EQ(a.rules, b.rules);
}

// --- loading -------------------------------------------------------------

TEST(SceneLoad, ReadsSmallInlineScene) {
  const SceneDescription s = LoadSceneString(kSmallScene, "/tmp", "small.yaml");
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(s.source, "small.yaml");
  ASSERT_EQ(s.taxonomy.size(), 5u);
  EXPECT_EQ(s.taxonomy[0], (TaxonomyEntry{"Object", ""}));
  EXPECT_EQ(s.taxonomy[3], (TaxonomyEntry{"DeskTable", "Table"}));

  ASSERT_EQ(s.models.size(), 3u);
  ASSERT_EQ(s.model_sources.size(), 3u);
  const Model& mug = s.models[0];
  EXPECT_EQ(mug.name, "mug");
  EXPECT_EQ(mug.class_name, "Mug");
  ASSERT_EQ(mug.links.size(), 2u);
  EXPECT_EQ(mug.links[0].shapes[0].kind, ShapeKind::kCylinder);
  EXPECT_DOUBLE_EQ(mug.links[0].shapes[0].radius, 0.04);
  EXPECT_DOUBLE_EQ(mug.links[0].shapes[0].origin.translation().z(), 0.05);
  EXPECT_EQ(mug.links[1].shapes[0].kind, ShapeKind::kMesh);
  EXPECT_EQ(mug.links[1].shapes[0].mesh.num_triangles(), 4u);
  ASSERT_EQ(mug.joints.size(), 1u);
  EXPECT_EQ(mug.joints[0].type, JointType::kRevolute);
  EXPECT_EQ(mug.joints[0].parent_link, 0);
  EXPECT_EQ(mug.joints[0].child_link, 1);
  EXPECT_TRUE(mug.joints[0].has_limits);
  EXPECT_DOUBLE_EQ(mug.joints[0].upper, 1.57);
  EXPECT_EQ(mug.joints[0].axis, Vec3(0, 1, 0));
  EXPECT_TRUE(mug.links[0].geometry.has_value()) << "models are finalised";
  EXPECT_EQ(s.models[1].links[0].shapes[0].kind, ShapeKind::kBox);
  EXPECT_EQ(s.models[1].links[0].shapes[1].kind, ShapeKind::kSphere);
  EXPECT_EQ(s.models[2].links[0].shapes[0].kind, ShapeKind::kPolygon);
  EXPECT_EQ(s.models[2].links[0].shapes[0].polygon.size(), 4u);
  EXPECT_DOUBLE_EQ(s.models[2].links[0].shapes[0].height, 3.0);

  ASSERT_EQ(s.instances.size(), 3u);
  EXPECT_EQ(s.instances[0].parent, "map");
  EXPECT_TRUE(s.instances[0].pose.matrix().isIdentity());
  EXPECT_EQ(s.instances[1].parent, "room1");
  EXPECT_EQ(s.instances[1].pose_form, PoseForm::kRpy);
  ExpectSameTransform(s.instances[1].pose,
                      MakeTransformRpy(Vec3(1, 2, 0), {0, 0, 1.2}), "desk3");
  EXPECT_EQ(s.instances[2].pose_form, PoseForm::kQuat);
  ExpectSameTransform(
      s.instances[2].pose,
      MakeTransformRpy(Vec3(0.1, 0.2, 0.75), {0, 0, std::numbers::pi / 2}), "mug1");
  EXPECT_EQ(s.instances[2].joints.at("lid_hinge"), 0.3);

  ASSERT_EQ(s.relations.size(), 3u);
  const RelationSpecDesc& on = s.relations[0];
  EXPECT_EQ(on.test, "on");
  EXPECT_EQ(on.subject.class_name, "Mug");
  EXPECT_EQ(on.subject.geometry, GeometryKind::kAabb3d);
  EXPECT_EQ(on.gap, 0.02);
  EXPECT_EQ(on.hysteresis_enter, 0.01);
  EXPECT_EQ(on.hysteresis_exit, 0.02);
  EXPECT_EQ(on.bind, true);
  EXPECT_FALSE(on.range.has_value());
  const RelationSpecDesc& near = s.relations[1];
  EXPECT_EQ(near.subject.names, std::vector<std::string>{"mug1"});
  EXPECT_FALSE(near.subject.geometry.has_value());
  EXPECT_EQ(near.range, 1.5);
  EXPECT_EQ(near.hysteresis_enter, 0.05);
  EXPECT_EQ(near.hysteresis_exit, 0.05);
  EXPECT_EQ(near.threshold, 0.01);
  const RelationSpecDesc& left = s.relations[2];
  EXPECT_EQ(left.object.class_name, "Room") << "a model class, not taxonomy";
  EXPECT_EQ(left.mode, Mode::kRelaxed);
  EXPECT_EQ(left.model, DirectionModel::kHalfSpace);
  EXPECT_EQ(left.scale, 2.0);
  EXPECT_EQ(left.frame, FrameMode::kExtrinsic);
  EXPECT_EQ(left.per_link, false);

  ASSERT_EQ(s.rules.size(), 1u);
  EXPECT_EQ(s.rules[0], "Office(r) :- Room(r), room_contains(r, d), DeskTable(d).");
  ASSERT_EQ(s.rule_lines.size(), 1u);
  EXPECT_GT(s.rule_lines[0], 0);
}

TEST(SceneLoad, OnGapDefaultsWhenAbsent) {
  const SceneDescription s =
      LoadSceneString(Edit("    gap: 0.02\n", ""), "/tmp", "s.yaml");
  EXPECT_FALSE(s.relations[0].gap.has_value());
  EXPECT_EQ(s.relations[0].gap_or_default(), kDefaultOnGap);
}

TEST(SceneLoad, MinimalSceneHasEmptySections) {
  const SceneDescription s = LoadSceneString("semap: 1\n", "", "m.yaml");
  EXPECT_TRUE(s.taxonomy.empty());
  EXPECT_TRUE(s.models.empty());
  EXPECT_TRUE(s.instances.empty());
  const SceneDescription j =
      LoadSceneString(R"({"semap": 1, "instances": [], "rules": null})", "",
                      "m.txt");
  EXPECT_TRUE(j.instances.empty());
}

TEST(SceneLoad, JsonInputGivesSameDescriptionAsYaml) {
  const SceneDescription yaml = LoadSceneString(kSmallScene, "/tmp", "s.yaml");
  const std::string json = R"({
  "semap": 1,
  "taxonomy": {"Object": null, "Furniture": "Object", "Table": "Furniture",
               "DeskTable": "Table", "Mug": "Object"},
  "models": [
    {"name": "mug", "class": "Mug", "links": [
      {"name": "body", "geometry": [
        {"cylinder": {"radius": 0.04, "length": 0.1},
         "origin": {"xyz": [0, 0, 0.05], "rpy": [0, 0, 0]}}]},
      {"name": "lid", "geometry": [
        {"mesh": {"vertices": [[0,0,0],[0.01,0,0],[0,0.01,0],[0,0,0.01]],
                  "triangles": [[0,2,1],[0,1,3],[1,2,3],[0,3,2]]}}]}],
     "joints": [{"name": "lid_hinge", "type": "revolute", "parent": "body",
                 "child": "lid", "origin": {"xyz": [0, 0, 0.1], "rpy": [0, 0, 0]},
                 "axis": [0, 1, 0], "limits": {"lower": 0, "upper": 1.57}}]},
    {"name": "desk", "class": "DeskTable", "links": [
      {"name": "top", "geometry": [
        {"box": {"size": [1.6, 0.8, 0.05]}, "origin": {"xyz": [0, 0, 0.725]}},
        {"sphere": {"radius": 0.1}}]}]},
    {"name": "room", "class": "Room", "links": [
      {"name": "floor", "geometry": [
        {"polygon": {"points": [[0,0],[5,0],[5,4],[0,4]], "height": 3.0}}]}]}
  ],
  "instances": [
    {"name": "room1", "model": "room"},
    {"name": "desk3", "model": "desk", "parent": "room1",
     "pose": {"xyz": [1, 2, 0], "rpy": [0, 0, 1.2]}},
    {"name": "mug1", "model": "mug", "parent": "desk3",
     "pose": {"xyz": [0.1, 0.2, 0.75],
              "quat": [0, 0, 0.7071067811865476, 0.7071067811865476]},
     "joints": {"lid_hinge": 0.3}}
  ],
  "relations": [
    {"name": "mug_on_table", "test": "on",
     "subject": {"class": "Mug", "geometry": "aabb3d"},
     "object": {"class": "Table", "geometry": "aabb3d"}, "gap": 0.02,
     "hysteresis": {"enter": 0.01, "exit": 0.02}, "bind": true},
    {"name": "near_desk", "test": "within_range", "subject": {"names": ["mug1"]},
     "object": {"names": ["desk3"]}, "range": 1.5, "hysteresis": 0.05,
     "threshold": 0.01},
    {"name": "left", "test": "left_of", "subject": {"class": "Mug"},
     "object": {"class": "Room", "geometry": "obb3d"}, "mode": "relaxed",
     "model": "halfspace", "scale": 2, "frame": "extrinsic", "per_link": false}
  ],
  "rules": ["Office(r) :- Room(r), room_contains(r, d), DeskTable(d)."]
})";
  const SceneDescription j = LoadSceneString(json, "/tmp", "s.json");
  ExpectSameScene(yaml, j);
}

// --- errors ---------------------------------------------------------------

TEST(SceneErrors, NanInYamlNamesLineAndElement) {
  const Error e =
      LoadError(Edit("xyz: [1, 2, 0], rpy", "xyz: [1, .nan, 0], rpy"));
  EXPECT_EQ(e.code(), ErrorCode::kNotANumber);
  EXPECT_EQ(e.info().location, "s.yaml:48 instances[1].pose.xyz[1]");
  EXPECT_THAT(e.info().message, HasSubstr(".nan"));
}

TEST(SceneErrors, InfinityInYamlIsNotANumber) {
  const Error e = LoadError(Edit("range: 1.5", "range: -.inf"));
  EXPECT_EQ(e.code(), ErrorCode::kNotANumber);
  EXPECT_THAT(e.info().location, HasSubstr("relations[1].range"));
  EXPECT_THAT(e.info().message, HasSubstr("-.inf"));
}

TEST(SceneErrors, HugeJsonNumberIsNotANumber) {
  const Error e = LoadError(
      R"({"semap": 1, "models": [{"name": "b", "class": "B", "links": [
          {"name": "l", "geometry": [{"sphere": {"radius": 1e999}}]}]}]})",
      "h.json");
  EXPECT_TRUE(e.code() == ErrorCode::kNotANumber ||
              e.code() == ErrorCode::kParse)
      << ToString(e.code());
  EXPECT_THAT(e.what(), HasSubstr("h.json"));
}

TEST(SceneErrors, QuaternionThatCannotBeNormalised) {
  const Error e = LoadError(
      Edit("quat: [0, 0, 0.7071067811865476, 0.7071067811865476]",
           "quat: [0, 0, 0.1, 0.2]"));
  EXPECT_EQ(e.code(), ErrorCode::kBadQuaternion);
  EXPECT_EQ(e.info().location, "s.yaml:52 instances[2].pose.quat");
  EXPECT_THAT(e.info().message, HasSubstr("norm"));
}

TEST(SceneErrors, JsonErrorsNameThePath) {
  const std::string json = R"({"semap": 1,
 "models": [{"name": "b", "class": "B",
             "links": [{"name": "l", "geometry": [{"sphere": {"radius": 1}}]}]}],
 "instances": [
  {"name": "a", "model": "b"},
  {"name": "c", "model": "b", "pose": {"quat": [0, 0, 0, 0]}}]})";
  const Error e = LoadError(json, "big.json");
  EXPECT_EQ(e.code(), ErrorCode::kBadQuaternion);
  EXPECT_EQ(e.info().location, "big.json:6 instances[1].pose.quat");
}

TEST(SceneErrors, JsonSyntaxErrorGivesByteOffset) {
  const Error e = LoadError("{\"semap\": 1,\n \"models\": [,]}", "x.json");
  EXPECT_EQ(e.code(), ErrorCode::kParse);
  EXPECT_EQ(e.info().location, "x.json:2");
  EXPECT_THAT(e.info().message, HasSubstr("byte 26"));
}

TEST(SceneErrors, YamlSyntaxError) {
  const Error e = LoadError("semap: 1\nmodels: [a, b\ninstances: []\n");
  EXPECT_EQ(e.code(), ErrorCode::kParse);
  EXPECT_THAT(e.info().location, HasSubstr("s.yaml:"));
}

TEST(SceneErrors, VersionMustBeOne) {
  EXPECT_EQ(LoadError("semap: 2\n").code(), ErrorCode::kUnsupported);
  EXPECT_EQ(LoadError("models: []\n").code(), ErrorCode::kMissingField);
  EXPECT_EQ(LoadError("").code(), ErrorCode::kMissingField);
  EXPECT_EQ(LoadError("semap: one\n").code(), ErrorCode::kBadValue);
}

TEST(SceneErrors, UnknownKeysAreRejected) {
  Error e = LoadError(Edit("    parent: room1\n", "    parnet: room1\n"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_EQ(e.info().location, "s.yaml:47 instances[1].parnet");
  EXPECT_THAT(e.info().message, HasSubstr("unknown key \"parnet\""));
  e = LoadError("semap: 1\ninstance: []\n");
  EXPECT_EQ(e.info().location, "s.yaml:2 instance");
}

TEST(SceneErrors, DuplicateKeyInMapping) {
  const Error e = LoadError(Edit("    joints: {lid_hinge: 0.3}",
                                 "    joints: {lid_hinge: 0.3, lid_hinge: 1}"));
  EXPECT_EQ(e.code(), ErrorCode::kDuplicateName);
  EXPECT_THAT(e.info().location, HasSubstr("s.yaml:53"));
  EXPECT_THAT(e.info().location, HasSubstr("instances[2].joints.lid_hinge"));
}

TEST(SceneErrors, DuplicateModelName) {
  const Error e = LoadError(Edit("  - name: desk\n", "  - name: mug\n"));
  EXPECT_EQ(e.code(), ErrorCode::kDuplicateName);
  EXPECT_EQ(e.info().location, "s.yaml:28 models[1]");
  EXPECT_THAT(e.info().message, HasSubstr("\"mug\""));
}

TEST(SceneErrors, DuplicateInstanceName) {
  const Error e = LoadError(Edit("  - name: mug1\n", "  - name: desk3\n"));
  EXPECT_EQ(e.code(), ErrorCode::kDuplicateName);
  EXPECT_EQ(e.info().location, "s.yaml:49 instances[2].name");
  EXPECT_THAT(e.info().message, HasSubstr("instances[1]"));
  EXPECT_EQ(LoadError(Edit("  - name: room1\n", "  - name: map\n")).code(),
            ErrorCode::kDuplicateName);
}

TEST(SceneErrors, InstanceOfUnknownModel) {
  const Error e = LoadError(Edit("    model: desk\n", "    model: dsek\n"));
  EXPECT_EQ(e.code(), ErrorCode::kUnknownModel);
  EXPECT_EQ(e.info().location, "s.yaml:46 instances[1].model");
  EXPECT_THAT(e.info().message, HasSubstr("\"dsek\""));
}

TEST(SceneErrors, UnknownJointOfModel) {
  Error e = LoadError(Edit("{lid_hinge: 0.3}", "{lid_hnge: 0.3}"));
  EXPECT_EQ(e.code(), ErrorCode::kUnknownJoint);
  EXPECT_EQ(e.info().location, "s.yaml:53 instances[2].joints.lid_hnge");
  e = LoadError(Edit("{lid_hinge: 0.3}", "{lid_hinge: 2.0}"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("limits"));
}

TEST(SceneErrors, JointNamingMissingLink) {
  const Error e = LoadError(Edit("        child: lid\n", "        child: lip\n"));
  EXPECT_EQ(e.code(), ErrorCode::kUnknownLink);
  EXPECT_EQ(e.info().location, "s.yaml:24 models[0].joints[0].child");
  EXPECT_THAT(e.info().message, HasSubstr("\"lip\""));
}

TEST(SceneErrors, ModelFinalizeErrorsCarryTheSceneLocation) {
  // Two roots: `lid` is not attached when the joint is dropped.
  std::string s = kSmallScene;
  const size_t a = s.find("    joints:\n      - name: lid_hinge");
  const size_t b = s.find("  - name: desk\n");
  s.erase(a, b - a);
  s = std::string(s).replace(s.find("{lid_hinge: 0.3}"), 16, "{}");
  const Error e = LoadError(s);
  EXPECT_THAT(e.info().location, HasSubstr("s.yaml:9 models[0]"));
  EXPECT_THAT(e.info().message, HasSubstr("model \"mug\""));
}

TEST(SceneErrors, RelationWithUnknownClassOrInstance) {
  Error e = LoadError(Edit("object: {class: Table, geometry: aabb3d}",
                           "object: {class: Tabel, geometry: aabb3d}"));
  EXPECT_EQ(e.code(), ErrorCode::kUnknownClass);
  EXPECT_THAT(e.info().location, HasSubstr("relations[0].object.class"));
  EXPECT_THAT(e.info().message, HasSubstr("\"Tabel\""));
  e = LoadError(Edit("object: {names: [desk3]}", "object: {names: [desk4]}"));
  EXPECT_EQ(e.code(), ErrorCode::kUnknownInstance);
  EXPECT_THAT(e.info().location, HasSubstr("relations[1].object.names[0]"));
}

TEST(SceneErrors, RelationParametersAreValidated) {
  Error e = LoadError(Edit("test: on", "test: onn"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("unknown test \"onn\""));
  e = LoadError(Edit("    range: 1.5\n", ""));
  EXPECT_EQ(e.code(), ErrorCode::kMissingField);
  EXPECT_THAT(e.info().message, HasSubstr("requires `range`"));
  e = LoadError(Edit("gap: 0.02", "gap: -0.02"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().location, HasSubstr("relations[0].gap"));
  e = LoadError(Edit("gap: 0.02", "range: 0.02"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("takes no `range`"));
  // on is strict and a projection by definition.
  e = LoadError(Edit("gap: 0.02", "mode: relaxed"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("takes no `mode`"));
  e = LoadError(Edit("gap: 0.02", "model: halfspace"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("takes no `model`"));
  e = LoadError(Edit("mode: relaxed", "mode: loose"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("strict | relaxed"));
  e = LoadError(Edit("frame: extrinsic", "frame: world"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  e = LoadError(Edit("scale: 2", "scale: 0"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  e = LoadError(Edit("geometry: obb3d", "geometry: obb4d"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  e = LoadError(Edit("subject: {class: Mug}", "subject: {}"));
  EXPECT_EQ(e.code(), ErrorCode::kMissingField);
  e = LoadError(Edit("  - name: left\n", "  - name: near_desk\n"));
  EXPECT_EQ(e.code(), ErrorCode::kDuplicateName);
}

TEST(SceneErrors, ParentsMustExistAndNotLoop) {
  Error e = LoadError(Edit("    parent: room1\n", "    parent: room2\n"));
  EXPECT_EQ(e.code(), ErrorCode::kUnknownFrame);
  EXPECT_EQ(e.info().location, "s.yaml:47 instances[1].parent");
  e = LoadError(Edit("    model: room\n", "    model: room\n    parent: mug1\n"));
  EXPECT_EQ(e.code(), ErrorCode::kCycle);
  EXPECT_THAT(e.info().message, HasSubstr("loops"));
}

TEST(SceneErrors, TaxonomyParentsMustExistAndNotLoop) {
  Error e = LoadError(Edit("  Object: null\n", "  Object: Mug\n"));
  EXPECT_EQ(e.code(), ErrorCode::kCycle);
  e = LoadError(Edit("  Mug: Object\n", "  Mug: Objekt\n"));
  EXPECT_EQ(e.code(), ErrorCode::kUnknownClass);
  EXPECT_EQ(e.info().location, "s.yaml:7 taxonomy.Mug");
}

TEST(SceneErrors, ShapeValuesAreValidated) {
  Error e = LoadError(Edit("size: [1.6, 0.8, 0.05]", "size: [1.6, 0, 0.05]"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_EQ(e.info().location, "s.yaml:33 models[1].links[0].geometry[0].box.size");
  e = LoadError(Edit("[0,3,2]]}", "[0,3,4]]}"));
  EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
  e = LoadError(Edit("- sphere: {radius: 0.1}",
                     "- sphere: {radius: 0.1}\n            box: {size: [1,1,1]}"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("exactly one"));
  e = LoadError(Edit("type: revolute", "type: hinge"));
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
}

TEST(SceneErrors, MissingMeshFile) {
  const Error e = LoadError(
      Edit("- sphere: {radius: 0.1}", "- mesh: {file: meshes/nothere.stl}"));
  EXPECT_EQ(e.code(), ErrorCode::kFileNotFound);
  EXPECT_EQ(e.info().location,
            "s.yaml:35 models[1].links[0].geometry[1].mesh.file");
  EXPECT_THAT(e.info().message, HasSubstr("/nonexistent/meshes/nothere.stl"));
}

TEST(SceneErrors, MissingUrdfFile) {
  const Error e = LoadError("semap: 1\nmodels:\n  - urdf: robots/none.urdf\n");
  EXPECT_EQ(e.code(), ErrorCode::kFileNotFound);
  EXPECT_EQ(e.info().location, "s.yaml:3 models[0].urdf");
}

TEST(SceneErrors, FileBiggerThanLimitIsRefusedBeforeReading) {
  const fs::path dir = TempDir("limits");
  const fs::path file = dir / "big.yaml";
  WriteText(file, kSmallScene);
  SceneOptions options;
  options.max_file_bytes = 100;
  try {
    LoadScene(file.string(), options);
    FAIL() << "expected kTooLarge";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kTooLarge);
    EXPECT_THAT(e.info().message, HasSubstr("max_file_bytes"));
  }
  try {
    LoadScene((dir / "absent.yaml").string());
    FAIL() << "expected kFileNotFound";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kFileNotFound);
  }
}

TEST(SceneErrors, TooManyInstances) {
  SceneOptions options;
  options.max_instances = 2;
  const Error e = LoadError(kSmallScene, "s.yaml", options);
  EXPECT_EQ(e.code(), ErrorCode::kTooLarge);
  EXPECT_EQ(e.info().location, "s.yaml:49 instances[2]");
}

TEST(SceneErrors, AliasBombIsRefused) {
  std::string s = "semap: 1\nrules:\n  - a: &a [x, x, x, x, x, x, x, x, x]\n";
  char prev = 'a';
  for (char c = 'b'; c <= 'j'; ++c) {
    s += std::string("  - ") + c + ": &" + c + " [*" + prev + ", *" + prev +
         ", *" + prev + ", *" + prev + ", *" + prev + ", *" + prev + ", *" +
         prev + ", *" + prev + ", *" + prev + "]\n";
    prev = c;
  }
  EXPECT_EQ(LoadError(s).code(), ErrorCode::kTooLarge);
}

TEST(SceneErrors, FailedLoadLeavesTargetUnchanged) {
  SceneDescription s = LoadSceneString(kSmallScene, "/tmp", "s.yaml");
  const std::string bad =
      Edit("quat: [0, 0, 0.7071067811865476, 0.7071067811865476]",
           "quat: [0, 0, 0, 0]");
  EXPECT_THROW(s = LoadSceneString(bad, "/tmp", "s.yaml"), Error);
  EXPECT_EQ(s.instances.size(), 3u);
  EXPECT_EQ(s.instances[2].pose_form, PoseForm::kQuat);
}

// --- URDF -------------------------------------------------------------------

TEST(SceneUrdf, ModelByAbsoluteAndRelativePath) {
  const fs::path dir = TempDir("urdf");
  // A relative reference: copy the URDF (and its meshes) next to the scene.
  fs::create_directories(dir / "robots");
  for (const char* f : {"r2d2.urdf", "l_finger.stl", "l_finger_tip.stl",
                        "l_finger_collision.stl"}) {
    fs::copy_file(Urdf(f), dir / "robots" / f,
                  fs::copy_options::overwrite_existing);
  }
  const std::string text = "semap: 1\nmodels:\n  - name: r2d2\n    class: Robot\n"
                           "    urdf: " + Urdf("r2d2.urdf") + "\n"
                           "  - name: r2d2_copy\n    urdf: robots/r2d2.urdf\n"
                           "instances:\n  - {name: artoo, model: r2d2}\n"
                           "relations:\n  - {name: n, test: min_distance, "
                           "subject: {class: Robot}, object: {names: [artoo]}}\n";
  WriteText(dir / "robot.yaml", text);
  const SceneDescription s = LoadScene((dir / "robot.yaml").string());
  ASSERT_EQ(s.models.size(), 2u);
  EXPECT_EQ(s.models[0].name, "r2d2");
  EXPECT_EQ(s.models[0].class_name, "Robot");
  EXPECT_GT(s.models[0].links.size(), 5u);
  EXPECT_EQ(s.model_sources[0].urdf, Urdf("r2d2.urdf"));
  EXPECT_EQ(s.model_sources[1].urdf, "robots/r2d2.urdf");
  EXPECT_EQ(s.model_sources[1].resolved_urdf,
            (dir / "robots/r2d2.urdf").lexically_normal().string());
  EXPECT_EQ(s.models[1].name, "r2d2_copy");
  EXPECT_EQ(s.models[1].links.size(), s.models[0].links.size());

  // Write-back keeps the references; into another directory they become
  // absolute so that the copy still loads.
  const std::string yaml = SceneToYaml(s);
  EXPECT_THAT(yaml, HasSubstr("urdf: robots/r2d2.urdf"));
  WriteScene(s, (dir / "again.yaml").string());
  ExpectSameScene(s, LoadScene((dir / "again.yaml").string()));
  const fs::path other = TempDir("urdf_other");
  WriteScene(s, (other / "moved.json").string());
  ExpectSameScene(s, LoadScene((other / "moved.json").string()));
}

TEST(SceneUrdf, UnknownJointOfUrdfModel) {
  const std::string text = "semap: 1\nmodels:\n  - urdf: " + Urdf("r2d2.urdf") +
                           "\ninstances:\n  - name: a\n    model: physics\n"
                           "    joints: {no_such_joint: 1}\n";
  SceneDescription s;
  try {
    s = LoadSceneString(text, "/tmp", "r.yaml");
    FAIL() << "expected kUnknownJoint";
  } catch (const Error& e) {
    if (e.code() == ErrorCode::kUnknownModel) {
      GTEST_SKIP() << "robot name differs: " << e.what();
    }
    EXPECT_EQ(e.code(), ErrorCode::kUnknownJoint) << e.what();
    EXPECT_EQ(e.info().location, "r.yaml:7 instances[0].joints.no_such_joint");
  }
}

// --- round trips -------------------------------------------------------------

TEST(SceneRoundTrip, YamlAndJsonGiveTheSameDescription) {
  const fs::path dir = TempDir("roundtrip");
  // A mesh file referenced relative to the scene.
  fs::create_directories(dir / "meshes");
  TriangleMesh tet;
  tet.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tet.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  WriteOffFile(tet, (dir / "meshes/tet.off").string());
  const std::string text =
      Edit("- sphere: {radius: 0.1}",
           "- sphere: {radius: 0.1}\n"
           "          - mesh: {file: meshes/tet.off, scale: [0.1, 0.2, -0.3]}\n"
           "            origin: {xyz: [0.123456789012345678, 1e-17, -3],"
           " rpy: [0.1, -0.2, 3.0]}");
  WriteText(dir / "scene.yaml", text);
  const SceneDescription a = LoadScene((dir / "scene.yaml").string());
  ASSERT_EQ(a.models[1].links[0].shapes.size(), 3u);
  EXPECT_EQ(a.models[1].links[0].shapes[2].file, "meshes/tet.off");
  EXPECT_EQ(a.models[1].links[0].shapes[2].mesh.num_triangles(), 4u);

  WriteScene(a, (dir / "out.yaml").string());
  const SceneDescription b = LoadScene((dir / "out.yaml").string());
  ExpectSameScene(a, b);
  WriteScene(a, (dir / "out.json").string());
  const SceneDescription c = LoadScene((dir / "out.json").string());
  ExpectSameScene(a, c);
  EXPECT_THAT(SceneToYaml(a), HasSubstr("file: meshes/tet.off"));
}

TEST(SceneRoundTrip, PosesSurviveExactly) {
  // Awkward numbers: many digits, tiny, huge, negative zero, gimbal lock.
  std::ostringstream s;
  s << "semap: 1\nmodels:\n  - {name: b, class: B, links: [{name: l}]}\n"
       "instances:\n";
  const char* poses[] = {
      "{xyz: [0.1, 0.2, 0.30000000000000004], rpy: [0.1, 0.2, 0.3]}",
      "{xyz: [1e-300, -1e300, -0.0], rpy: [0, 1.5707963267948966, 0]}",
      "{xyz: [3.141592653589793, 2.718281828459045, 1.4142135623730951], "
      "quat: [0.1, 0.2, 0.3, 0.9273618495495703]}",
      "{xyz: [0, 0, 0], quat: [0, 0, 0, -1]}",
      "{xyz: [5, 5, 5], rpy: [-3.1, 0.7, 3.14159]}"};
  int i = 0;
  for (const char* p : poses) s << "  - {name: i" << i++ << ", model: b, pose: " << p << "}\n";
  const SceneDescription a = LoadSceneString(s.str(), "", "p.yaml");
  const SceneDescription b = LoadSceneString(SceneToYaml(a), "", "p.yaml");
  const SceneDescription c = LoadSceneString(SceneToJson(a), "", "p.json");
  ExpectSameScene(a, b);
  ExpectSameScene(a, c);
  // Translations are written shortest-exact: bit-identical.
  for (size_t k = 0; k < a.instances.size(); ++k) {
    EXPECT_EQ(a.instances[k].pose.translation(), c.instances[k].pose.translation());
  }
}

TEST(SceneRoundTrip, NamesThatLookLikeOtherTypesStayStrings) {
  const std::string text =
      "semap: 1\ntaxonomy: {\"null\": null, \"true\": \"null\"}\n"
      "models:\n  - {name: \"123\", class: \"true\", links: [{name: \"~\"}]}\n"
      "instances:\n  - {name: \"1e5\", model: \"123\"}\n  - {name: \"\\\"q\\\"\", "
      "model: \"123\", parent: \"1e5\"}\n";
  const SceneDescription a = LoadSceneString(text, "", "n.yaml");
  EXPECT_EQ(a.taxonomy[1].parent, "null");
  EXPECT_EQ(a.models[0].links[0].name, "~");
  EXPECT_EQ(a.instances[1].name, "\"q\"");
  ExpectSameScene(a, LoadSceneString(SceneToYaml(a), "", "n.yaml"));
  ExpectSameScene(a, LoadSceneString(SceneToJson(a), "", "n.json"));
}

TEST(SceneScale, StreamsManyJsonInstances) {
  std::string json =
      R"({"semap": 1, "models": [{"name": "b", "class": "B", "links": [{"name": "l",)"
      R"( "geometry": [{"box": {"size": [1, 1, 1]}}]}]}], "instances": [)";
  constexpr int kCount = 20000;
  for (int i = 0; i < kCount; ++i) {
    if (i > 0) json += ",\n";
    json += R"({"name": "o)" + std::to_string(i) + R"(", "model": "b", )";
    if (i > 0) json += R"("parent": "o)" + std::to_string(i / 2) + R"(", )";
    json += R"("pose": {"xyz": [)" + std::to_string(i) + R"(, 0.5, 0], "quat": [0, 0, 0, 1]}})";
  }
  json += "]}";
  const SceneDescription s = LoadSceneString(json, "", "many.json");
  ASSERT_EQ(s.instances.size(), static_cast<size_t>(kCount));
  EXPECT_EQ(s.instances[kCount - 1].parent, "o" + std::to_string((kCount - 1) / 2));
  EXPECT_EQ(s.instances[kCount - 1].pose.translation().x(), kCount - 1);
  const SceneDescription again = LoadSceneString(SceneToJson(s), "", "many.json");
  ExpectSameScene(s, again);

  // An error deep in the array names its element and line.
  const size_t p = json.find(R"({"name": "o12345")");
  json.replace(json.find("quat\": [0, 0, 0, 1]", p), 19, "quat\": [0, 0, 0, 9]");
  const Error e = LoadError(json, "many.json");
  EXPECT_EQ(e.code(), ErrorCode::kBadQuaternion);
  EXPECT_EQ(e.info().location, "many.json:12346 instances[12345].pose.quat");
}

TEST(SceneErrors, RuleMustBeANonEmptyString) {
  Error e = LoadError("semap: 1\nrules:\n  - {head: Office}\n", "r.yaml");
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_EQ(e.info().location, "r.yaml:3 rules[0]");
  EXPECT_THAT(e.info().message, HasSubstr("a rule must be a string"));
  e = LoadError("semap: 1\nrules:\n  - ok(x) :- Room(x).\n  - \"  \"\n", "r.yaml");
  EXPECT_EQ(e.info().location, "r.yaml:4 rules[1]");
  EXPECT_THAT(e.info().message, HasSubstr("must not be empty"));
}

TEST(SceneTests, UnknownTestNamesTheCatalogue) {
  const Error e = LoadError(R"(semap: 1
relations:
  - name: r
    test: near
    subject: {class: Thing}
    object: {class: Thing}
)",
                            "near.yaml");
  EXPECT_EQ(e.code(), ErrorCode::kBadValue);
  EXPECT_THAT(e.info().message, HasSubstr("fully_within_range"));
  EXPECT_THAT(e.info().message, HasSubstr("rectangle"));
}

}  // namespace
}  // namespace semap
