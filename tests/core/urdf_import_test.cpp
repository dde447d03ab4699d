// SPDX-License-Identifier: Apache-2.0
// Tests for the URDF importer against the third-party files described in
// data/urdf/SOURCES.md (link and joint counts per file, the real-world and
// regression files that must fail with a clear error), mesh URI resolution
// (package map, search path, pybullet and ROS fallbacks, file://), missing
// and unsupported meshes, mesh scale, joint types and size limits.
#include "core/model/urdf_import.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/common/error.h"
#include "tests/common/expect_error.h"

namespace semap {
namespace {

namespace fs = std::filesystem;
using test::ExpectError;
using test::Literal;
using ::testing::HasSubstr;

const fs::path kUrdfDir = fs::path(SEMAP_TEST_DATA) / "urdf";

struct Counts {
  int links = 0;
  int revolute = 0;
  int continuous = 0;
  int prismatic = 0;
  int fixed = 0;
};

bool operator==(const Counts& a, const Counts& b) {
  return a.links == b.links && a.revolute == b.revolute &&
         a.continuous == b.continuous && a.prismatic == b.prismatic &&
         a.fixed == b.fixed;
}

std::ostream& operator<<(std::ostream& os, const Counts& c) {
  return os << "{links " << c.links << ", rev " << c.revolute << ", cont "
            << c.continuous << ", pris " << c.prismatic << ", fix " << c.fixed
            << "}";
}

Counts CountsOf(const Model& model) {
  Counts c;
  c.links = static_cast<int>(model.links.size());
  for (const Joint& j : model.joints) {
    switch (j.type) {
      case JointType::kRevolute:
        ++c.revolute;
        break;
      case JointType::kContinuous:
        ++c.continuous;
        break;
      case JointType::kPrismatic:
        ++c.prismatic;
        break;
      case JointType::kFixed:
        ++c.fixed;
        break;
    }
  }
  return c;
}

size_t NumShapes(const Model& model) {
  size_t n = 0;
  for (const Link& link : model.links) n += link.shapes.size();
  return n;
}

// SOURCES.md: links and joints by type {links, rev, cont, pris, fix}.
const std::map<std::string, Counts>& ExpectedCounts() {
  static const std::map<std::string, Counts> counts = {
      {"bullet3/kuka_iiwa/model.urdf", {8, 7, 0, 0, 0}},
      {"bullet3/franka_panda/panda.urdf", {13, 7, 0, 2, 3}},
      {"bullet3/widowx/widowx.urdf", {10, 6, 0, 2, 1}},
      {"bullet3/racecar/racecar.urdf", {13, 1, 5, 0, 6}},
      {"bullet3/r2d2.urdf", {16, 2, 5, 1, 7}},
      {"bullet3/pr2_gripper.urdf", {5, 2, 0, 0, 2}},
      {"bullet3/door.urdf", {3, 0, 1, 0, 1}},
      {"bullet3/cartpole.urdf", {3, 0, 1, 1, 0}},
      {"bullet3/pole.urdf", {5, 0, 2, 1, 1}},
      {"bullet3/TwoJointRobot_w_fixedJoints.urdf", {7, 2, 0, 0, 4}},
      {"bullet3/pantilt.urdf", {3, 2, 0, 0, 0}},
      {"bullet3/humanoid.urdf", {34, 0, 21, 0, 12}},
      {"bullet3/cube.urdf", {1, 0, 0, 0, 0}},
      {"bullet3/plane.urdf", {1, 0, 0, 0, 0}},
      {"bullet3/table/table.urdf", {1, 0, 0, 0, 0}},
      {"bullet3/tray/tray.urdf", {1, 0, 0, 0, 0}},
      {"bullet3/wheel.urdf", {2, 0, 1, 0, 0}},
      {"urdf_tutorial/urdf/01-myfirst.urdf", {1, 0, 0, 0, 0}},
      {"urdf_tutorial/urdf/02-multipleshapes.urdf", {2, 0, 0, 0, 1}},
      {"urdf_tutorial/urdf/03-origins.urdf", {2, 0, 0, 0, 1}},
      {"urdf_tutorial/urdf/04-materials.urdf", {3, 0, 0, 0, 2}},
      {"urdf_tutorial/urdf/05-visual.urdf", {16, 0, 0, 0, 15}},
      {"urdf_tutorial/urdf/06-flexible.urdf", {16, 2, 5, 1, 7}},
      {"urdf_tutorial/urdf/07-physics.urdf", {16, 2, 5, 1, 7}},
  };
  return counts;
}

// Files whose meshes are COLLADA (.dae), read through assimp.
bool UsesDae(const std::string& rel) {
  return rel.rfind("urdf_tutorial/urdf/0", 0) == 0 &&
         (rel.find("05-") != std::string::npos ||
          rel.find("06-") != std::string::npos ||
          rel.find("07-") != std::string::npos);
}

std::vector<std::string> UrdfFilesOutsideInvalid() {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(kUrdfDir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".urdf") {
      continue;
    }
    const std::string rel = fs::relative(entry.path(), kUrdfDir).string();
    if (rel.rfind("invalid/", 0) == 0) continue;
    files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(UrdfImport, EveryThirdPartyFileLoadsWithItsCountsOrFailsCleanly) {
  const std::vector<std::string> files = UrdfFilesOutsideInvalid();
  ASSERT_EQ(files.size(), ExpectedCounts().size() + 1);  // + husky
  for (const std::string& rel : files) {
    SCOPED_TRACE(rel);
    const std::string path = (kUrdfDir / rel).string();
    if (rel == "bullet3/husky/husky.urdf") {
      // Unexpanded xacro: urdfdom's reason must reach the message.
      ExpectError([&] { ImportUrdf(path); }, ErrorCode::kParse, "husky.urdf",
                  Literal("$(optenv"));
      continue;
    }
    auto expected = ExpectedCounts().find(rel);
    ASSERT_NE(expected, ExpectedCounts().end()) << "not listed in SOURCES.md";
    UrdfOptions options;
    try {
      const Model model = ImportUrdf(path, options);
      EXPECT_EQ(CountsOf(model), expected->second);
      EXPECT_EQ(model.joints.size(),
                static_cast<size_t>(expected->second.links - 1));
      EXPECT_EQ(model.source, path);
      EXPECT_FALSE(model.name.empty());
      EXPECT_EQ(model.class_name, model.name);
      EXPECT_EQ(model.root_link, 0);  // the root comes first
      EXPECT_EQ(model.parent_joint(model.root_link), -1);
      // Joints follow their child links, so that order is topological.
      for (size_t j = 0; j < model.joint_order().size(); ++j) {
        EXPECT_EQ(model.joint_order()[j], static_cast<int>(j));
      }
      EXPECT_THAT(model.warnings,
                  ::testing::Not(::testing::Contains(HasSubstr("dropped"))));
      if (UsesDae(rel)) {
        size_t dae = 0;
        for (const Link& link : model.links) {
          for (const Shape& shape : link.shapes) {
            if (fs::path(shape.resolved_file).extension() == ".dae") ++dae;
          }
        }
        EXPECT_GT(dae, 0u);
      }
    } catch (const Error& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(UrdfImport, KukaChainWithCollisionStlMeshes) {
  const Model model =
      ImportUrdf((kUrdfDir / "bullet3/kuka_iiwa/model.urdf").string());
  EXPECT_EQ(model.name, "lbr_iiwa");
  EXPECT_EQ(model.links[model.root_link].name, "lbr_iiwa_link_0");
  EXPECT_EQ(model.num_movable_joints(), 7);
  // Collision meshes are the binary STLs (SOURCES.md mesh inventory).
  EXPECT_EQ(model.num_triangles(),
            3038u + 2759 + 1449 + 1938 + 1547 + 1358 + 1157 + 1512);
  for (const Link& link : model.links) {
    ASSERT_EQ(link.shapes.size(), 1u) << link.name;
    EXPECT_EQ(fs::path(link.shapes[0].resolved_file).extension(), ".stl");
  }
  for (const Joint& joint : model.joints) {
    EXPECT_TRUE(joint.has_limits) << joint.name;
    EXPECT_LT(joint.lower, joint.upper) << joint.name;
    EXPECT_NEAR(joint.axis.norm(), 1.0, 1e-12);
  }
  ASSERT_TRUE(model.rest_geometry().has_value());
  // The arm stands upright: about 1.3 m tall at rest.
  EXPECT_GT(model.rest_geometry()->aabb3.size().z(), 1.0);
}

TEST(UrdfImport, HumanoidHasLinksButNoShapes) {
  const Model model = ImportUrdf((kUrdfDir / "bullet3/humanoid.urdf").string());
  EXPECT_EQ(model.links.size(), 34u);
  EXPECT_EQ(NumShapes(model), 0u);
  EXPECT_EQ(model.name, "humanoid");  // <robot name=""> takes the file's name
  EXPECT_FALSE(model.rest_geometry().has_value());
  // urdfdom's complaints about <capsule> are kept as warnings.
  EXPECT_THAT(model.warnings, ::testing::Contains(HasSubstr("capsule")));
}

TEST(UrdfImport, PantiltHasFramesWithoutGeometry) {
  const Model model = ImportUrdf((kUrdfDir / "bullet3/pantilt.urdf").string());
  EXPECT_EQ(model.links.size(), 3u);
  EXPECT_EQ(NumShapes(model), 0u);
  EXPECT_EQ(model.num_triangles(), 0u);
  EXPECT_FALSE(model.rest_geometry().has_value());
}

TEST(UrdfImport, FrankaPybulletPackageUrisResolveAgainstUrdfDir) {
  const Model model =
      ImportUrdf((kUrdfDir / "bullet3/franka_panda/panda.urdf").string());
  size_t meshes = 0;
  for (const Link& link : model.links) {
    for (const Shape& shape : link.shapes) {
      if (shape.kind != ShapeKind::kMesh) continue;
      ++meshes;
      EXPECT_THAT(shape.file, HasSubstr("package://meshes/collision/"));
      EXPECT_THAT(shape.resolved_file,
                  HasSubstr("franka_panda/meshes/collision/"));
      EXPECT_TRUE(fs::exists(shape.resolved_file));
    }
  }
  EXPECT_GT(meshes, 0u);
}

TEST(UrdfImport, RosPackageFoundAsAncestorDirectory) {
  // package://urdf_tutorial/meshes/... from urdf_tutorial/urdf/: the DAE is
  // found without a package map, and read (2000 triangles, SOURCES.md).
  const Model model =
      ImportUrdf((kUrdfDir / "urdf_tutorial/urdf/07-physics.urdf").string());
  size_t fingers = 0;
  for (const Link& link : model.links) {
    for (const Shape& shape : link.shapes) {
      if (fs::path(shape.resolved_file).filename() != "l_finger.dae") continue;
      ++fingers;
      EXPECT_EQ(shape.mesh.num_triangles(), 2000u);
    }
  }
  EXPECT_GT(fingers, 0u);
}

TEST(UrdfImport, InvalidFilesFailNamingTheFile) {
  const fs::path dir = kUrdfDir / "invalid/urdfdom_robot_model";
  const std::map<std::string, std::string> failing = {
      {"fail_pr2_desc_bracket.urdf", "Unable to parse component [}]"},
      {"fail_pr2_desc_double.urdf", "is not unique"},
      {"fail_pr2_desc_double_joint.urdf", "is not unique"},
      {"fail_pr2_desc_loop.urdf", "No root link found"},
      {"fail_pr2_desc_parent_itself.urdf", "No root link found"},
      {"fail_pr2_desc_two_trees.urdf", "not found"},
      {"fail_pr2_desc_no_filename_in_mesh.urdf", "filename"},
      {"fail_pr2_desc_no_joint2.urdf", "urdfdom could not parse"},
      {"fail_three_links_one_joint.urdf", "urdfdom could not parse"},
      {"two_links_one_joint.urdf", "urdfdom could not parse"},
  };
  size_t seen = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".urdf") continue;
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    ++seen;
    if (name == "one_link.urdf" || name == "no_visual.urdf") {
      // Only the XML declaration is bad; urdfdom (and so semap) accepts it.
      const Model model = ImportUrdf(entry.path().string());
      EXPECT_EQ(model.links.size(), 1u);
      EXPECT_EQ(NumShapes(model), 1u);
      continue;
    }
    auto it = failing.find(name);
    ASSERT_NE(it, failing.end());
    ExpectError([&] { ImportUrdf(entry.path().string()); }, ErrorCode::kParse,
                name, Literal(it->second));
  }
  EXPECT_EQ(seen, failing.size() + 2);
}

// Writes `xml` to a fresh temporary directory; returns the file path.
class TempUrdf {
 public:
  TempUrdf(const std::string& name, const std::string& xml) {
    dir_ = fs::path(::testing::TempDir()) /
           ("semap_urdf_" + std::to_string(::getpid()) + "_" + name);
    fs::create_directories(dir_);
    path_ = dir_ / (name + ".urdf");
    std::ofstream(path_) << xml;
  }
  ~TempUrdf() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path() const { return path_.string(); }
  const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  fs::path path_;
};

std::string OneMeshUrdf(const std::string& filename,
                        const std::string& scale = "") {
  return "<?xml version=\"1.0\"?>\n<robot name=\"probe\">\n"
         "  <link name=\"finger\"><collision><geometry>\n"
         "    <mesh filename=\"" +
         filename + "\"" + (scale.empty() ? "" : " scale=\"" + scale + "\"") +
         "/>\n  </geometry></collision></link>\n</robot>\n";
}

const Shape& OnlyShape(const Model& model) {
  EXPECT_EQ(model.links.size(), 1u);
  EXPECT_EQ(model.links.at(0).shapes.size(), 1u);
  return model.links.at(0).shapes.at(0);
}

TEST(UrdfImport, PackageMapResolvesPackageUris) {
  TempUrdf urdf("package_map", OneMeshUrdf("package://mypkg/l_finger.stl"));
  UrdfOptions options;
  options.packages["mypkg"] = (kUrdfDir / "bullet3").string();
  const Model model = ImportUrdf(urdf.path(), options);
  const Shape& shape = OnlyShape(model);
  EXPECT_EQ(fs::path(shape.resolved_file),
            kUrdfDir / "bullet3" / "l_finger.stl");
  EXPECT_EQ(model.num_triangles(), 253u);
}

TEST(UrdfImport, PackageSearchPathResolvesPackageUris) {
  TempUrdf urdf("search_path", OneMeshUrdf("package://bullet3/l_finger.stl"));
  UrdfOptions options;
  options.package_search_path = {"/nonexistent/semap", kUrdfDir.string()};
  const Model model = ImportUrdf(urdf.path(), options);
  EXPECT_EQ(fs::path(OnlyShape(model).resolved_file),
            kUrdfDir / "bullet3" / "l_finger.stl");
}

TEST(UrdfImport, PackageMapTakesPrecedenceOverFallbacks) {
  // The temp dir holds its own "tip.stl"; the map points elsewhere.
  TempUrdf urdf("precedence", OneMeshUrdf("package://pkg/l_finger_tip.stl"));
  fs::copy_file(kUrdfDir / "bullet3/l_finger.stl",
                urdf.dir() / "l_finger_tip.stl");
  UrdfOptions options;
  EXPECT_EQ(ImportUrdf(urdf.path(), options).num_triangles(), 253u);
  options.packages["pkg"] = (kUrdfDir / "bullet3").string();
  EXPECT_EQ(ImportUrdf(urdf.path(), options).num_triangles(), 151u);
}

TEST(UrdfImport, UnknownPackageIsFileNotFoundListingTriedPaths) {
  TempUrdf urdf("unknown_pkg", OneMeshUrdf("package://nopkg/meshes/x.stl"));
  ExpectError([&] { ImportUrdf(urdf.path()); }, ErrorCode::kFileNotFound,
              urdf.path() + ", link \"finger\"",
              Literal("package://nopkg/meshes/x.stl") + ".*tried");
}

TEST(UrdfImport, MissingMeshFileNamesLinkAndFile) {
  TempUrdf urdf("missing", OneMeshUrdf("meshes/absent.stl"));
  ExpectError([&] { ImportUrdf(urdf.path()); }, ErrorCode::kFileNotFound,
              "missing.urdf, link \"finger\"", Literal("meshes/absent.stl"));
}

TEST(UrdfImport, FileUriAndAbsolutePath) {
  const std::string abs = (kUrdfDir / "bullet3/l_finger_tip.stl").string();
  for (const std::string& uri : {abs, "file://" + abs}) {
    SCOPED_TRACE(uri);
    TempUrdf urdf("file_uri", OneMeshUrdf(uri));
    const Model model = ImportUrdf(urdf.path());
    EXPECT_EQ(fs::path(OnlyShape(model).resolved_file), fs::path(abs));
    EXPECT_EQ(model.num_triangles(), 151u);
  }
}

TEST(UrdfImport, UnknownUriSchemeIsUnsupported) {
  TempUrdf urdf("scheme", OneMeshUrdf("http://example.com/m.stl"));
  ExpectError([&] { ImportUrdf(urdf.path()); }, ErrorCode::kUnsupported,
              "link \"finger\"", "http");
}

TEST(UrdfImport, UnsupportedMeshFormatFailsOrIsDroppedOnRequest) {
  TempUrdf urdf("unsupported", OneMeshUrdf("part.3ds"));
  { std::ofstream(urdf.dir() / "part.3ds") << "MM"; }
  ExpectError([&] { ImportUrdf(urdf.path()); }, ErrorCode::kUnsupported,
              "unsupported.urdf, link \"finger\"", R"(\.3ds)");
  UrdfOptions options;
  options.skip_unsupported_meshes = true;
  const Model model = ImportUrdf(urdf.path(), options);
  EXPECT_EQ(NumShapes(model), 0u);
  EXPECT_THAT(model.warnings,
              ::testing::Contains(HasSubstr("part.3ds\" was dropped")));
}

TEST(UrdfImport, MeshScaleScalesExtents) {
  const std::string cube = (kUrdfDir / "bullet3/cube.obj").string();
  TempUrdf urdf("scale", OneMeshUrdf(cube, "2 3 0.5"));
  const Model model = ImportUrdf(urdf.path());
  EXPECT_EQ(OnlyShape(model).scale, Vec3(2, 3, 0.5));
  ASSERT_TRUE(model.links[0].geometry.has_value());
  const Aabb3& box = model.links[0].geometry->aabb3;
  EXPECT_TRUE(box.min.isApprox(Vec3(-1, -1.5, -0.25), 1e-9))
      << box.min.transpose();
  EXPECT_TRUE(box.max.isApprox(Vec3(1, 1.5, 0.25), 1e-9))
      << box.max.transpose();
}

TEST(UrdfImport, ColladaMeshTakesTheUrdfScale) {
  // l_finger.dae, hand-checked: x in [-0.09173892, 0.9539831] and z in
  // [-0.2775011, 0.2775228] in the file, times the node's scale (0.1 on x,
  // 0.10125 on z), unit 1 m; the URDF scales by 2 and -1 (mirrored) on z.
  const std::string dae =
      (kUrdfDir / "urdf_tutorial/meshes/l_finger.dae").string();
  TempUrdf urdf("dae_scale", OneMeshUrdf(dae, "2 1 -1"));
  const Model model = ImportUrdf(urdf.path());
  ASSERT_TRUE(model.links[0].geometry.has_value());
  const Aabb3& box = model.links[0].geometry->aabb3;
  EXPECT_NEAR(box.min.x(), 2 * -0.009173892, 1e-7);
  EXPECT_NEAR(box.max.x(), 2 * 0.09539831, 1e-7);
  EXPECT_NEAR(box.min.z(), -0.2775228 * 0.10125, 1e-7);
  EXPECT_NEAR(box.max.z(), 0.2775011 * 0.10125, 1e-7);
  EXPECT_EQ(model.num_triangles(), 2000u);
}

TEST(UrdfImport, TrayMeshScaleHalvesItsExtents) {
  const Model model =
      ImportUrdf((kUrdfDir / "bullet3/tray/tray.urdf").string());
  ASSERT_TRUE(model.links[0].geometry.has_value());
  const Aabb3& box = model.links[0].geometry->aabb3;
  // SOURCES.md: file AABB [-0.5939 -0.5901 -0.009942] .. [0.5937 0.6409
  // 0.2668], given to 4 digits; scale 0.5.
  const Vec3 lo(-0.5939, -0.5901, -0.009942), hi(0.5937, 0.6409, 0.2668);
  EXPECT_TRUE(((box.min - 0.5 * lo).cwiseAbs().array() < 1e-4).all())
      << box.min.transpose();
  EXPECT_TRUE(((box.max - 0.5 * hi).cwiseAbs().array() < 1e-4).all())
      << box.max.transpose();
}

TEST(UrdfImport, PrimitivesAndOrigins) {
  const std::string xml = R"(<?xml version="1.0"?>
<robot name="prims">
  <link name="base">
    <collision><origin xyz="1 2 3" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="0.1 0.2 0.3"/></geometry></collision>
    <collision><geometry><sphere radius="0.5"/></geometry></collision>
  </link>
  <link name="arm">
    <visual><geometry><cylinder radius="0.2" length="0.6"/></geometry></visual>
  </link>
  <joint name="j" type="prismatic">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 2"/>
    <limit lower="-0.5" upper="0.25" effort="1" velocity="1"/>
  </joint>
</robot>)";
  const Model model = ImportUrdfString(xml, ".", "prims.urdf");
  EXPECT_EQ(model.name, "prims");
  EXPECT_EQ(model.source, "prims.urdf");
  ASSERT_EQ(model.links.size(), 2u);
  EXPECT_EQ(model.links[0].name, "base");  // the root comes first
  const std::vector<Shape>& base = model.links[0].shapes;
  ASSERT_EQ(base.size(), 2u);
  EXPECT_EQ(base[0].kind, ShapeKind::kBox);
  EXPECT_EQ(base[0].size, Vec3(0.1, 0.2, 0.3));
  EXPECT_TRUE(base[0].origin.translation().isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(
      (base[0].origin.linear() * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  EXPECT_EQ(base[1].kind, ShapeKind::kSphere);
  EXPECT_EQ(base[1].radius, 0.5);
  const std::vector<Shape>& arm = model.links[1].shapes;  // visual fallback
  ASSERT_EQ(arm.size(), 1u);
  EXPECT_EQ(arm[0].kind, ShapeKind::kCylinder);
  EXPECT_EQ(arm[0].radius, 0.2);
  EXPECT_EQ(arm[0].length, 0.6);
  ASSERT_EQ(model.joints.size(), 1u);
  const Joint& j = model.joints[0];
  EXPECT_EQ(j.type, JointType::kPrismatic);
  EXPECT_EQ(j.axis, Vec3(0, 0, 1));  // normalised
  EXPECT_TRUE(j.has_limits);
  EXPECT_EQ(j.lower, -0.5);
  EXPECT_EQ(j.upper, 0.25);
  EXPECT_TRUE(j.origin.translation().isApprox(Vec3(0, 0, 1)));

  UrdfOptions no_fallback;
  no_fallback.visual_fallback = false;
  const Model bare = ImportUrdfString(xml, ".", "prims.urdf", no_fallback);
  EXPECT_TRUE(bare.links[1].shapes.empty());
}

std::string JointUrdf(const std::string& type) {
  return R"(<?xml version="1.0"?>
<robot name="j">
  <link name="a"/><link name="b"/>
  <joint name="slide" type=")" +
         type + R"(">
    <parent link="a"/><child link="b"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>)";
}

TEST(UrdfImport, PlanarAndFloatingJointsAreUnsupported) {
  for (const std::string type : {"planar", "floating"}) {
    SCOPED_TRACE(type);
    ExpectError([&] { ImportUrdfString(JointUrdf(type), ".", "j.urdf"); },
                ErrorCode::kUnsupported, "j.urdf, joint \"slide\"",
                "joint type " + type);
  }
  EXPECT_NO_THROW(ImportUrdfString(JointUrdf("continuous"), ".", "j.urdf"));
}

TEST(UrdfImport, ParseErrorCarriesUrdfdomReason) {
  ExpectError([&] { ImportUrdfString("<robot name=\"x\">", ".", "bad.urdf"); },
              ErrorCode::kParse, "bad.urdf", "urdfdom could not parse");
  ExpectError([&] { ImportUrdfString("", ".", "empty.urdf"); },
              ErrorCode::kParse, "empty.urdf", "");
}

TEST(UrdfImport, RefusesFilesAboveTheLimit) {
  UrdfOptions options;
  options.max_file_bytes = 100;
  ExpectError(
      [&] { ImportUrdf((kUrdfDir / "bullet3/r2d2.urdf").string(), options); },
      ErrorCode::kTooLarge, "r2d2.urdf", "more than the limit of 100");
}

TEST(UrdfImport, MissingUrdfFile) {
  ExpectError([&] { ImportUrdf((kUrdfDir / "no_such.urdf").string()); },
              ErrorCode::kFileNotFound, "no_such.urdf",
              R"(^URDF file ".*no_such\.urdf" does not exist$)");
  ExpectError([&] { ImportUrdf(kUrdfDir.string()); }, ErrorCode::kFileNotFound,
              kUrdfDir.string(), "not a regular file");
}

}  // namespace
}  // namespace semap
