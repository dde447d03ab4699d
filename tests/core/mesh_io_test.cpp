// SPDX-License-Identifier: Apache-2.0
// Tests of mesh file reading on the third-party meshes in the shared data
// (triangle counts from data/urdf/SOURCES.md), on malformed and absurd files
// written here (huge claimed counts, oversized files, bad indices, NaN), and
// of the OFF round trip.
#include "core/geometry/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "tests/common/expect_error.h"

namespace semap {
namespace {

namespace fs = std::filesystem;
using test::CatchError;
using ::testing::HasSubstr;

const std::string kUrdf = std::string(SEMAP_TEST_DATA) + "/urdf/";

// File (relative to data/urdf) -> triangles, from SOURCES.md's mesh
// inventory; PLY counts are the fanned face counts of the headers.
const std::map<std::string, size_t>& ExpectedCounts() {
  static const std::map<std::string, size_t> counts = {
      {"assimp_meshes/OBJ/box.obj", 12},
      {"assimp_meshes/OBJ/box_without_lineending.obj", 12},
      {"assimp_meshes/OBJ/concave_polygon.obj", 64},
      {"assimp_meshes/OBJ/cube_usemtl.obj", 12},
      {"assimp_meshes/OBJ/cube_with_vertexcolors.obj", 12},
      {"assimp_meshes/OBJ/mtl_different_folder.obj", 12},
      {"assimp_meshes/OBJ/number_formats.obj", 1},
      {"assimp_meshes/PLY/cube.ply", 12},
      {"assimp_meshes/PLY/cube_binary.ply", 12},
      {"assimp_meshes/PLY/cube_uv.ply", 12},
      {"assimp_meshes/PLY/float-color.ply", 1},
      {"assimp_meshes/STL/3DSMaxExport.STL", 2000},
      {"assimp_meshes/STL/Spider_ascii.stl", 1368},
      {"assimp_meshes/STL/Spider_binary.stl", 1368},
      {"assimp_meshes/STL/sphereWithHole.stl", 285},
      {"assimp_meshes/STL/triangle.stl", 1},
      {"assimp_meshes/STL/triangle_with_empty_solid.stl", 1},
      {"assimp_meshes/STL/triangle_with_two_solids.stl", 2},
      {"bullet3/cube.obj", 12},
      {"bullet3/l_finger.stl", 253},
      {"bullet3/l_finger_collision.stl", 445},
      {"bullet3/l_finger_tip.stl", 151},
      {"bullet3/plane.obj", 2},
      {"bullet3/franka_panda/meshes/collision/finger.obj", 32},
      {"bullet3/franka_panda/meshes/collision/hand.obj", 200},
      {"bullet3/franka_panda/meshes/collision/link0.obj", 200},
      {"bullet3/franka_panda/meshes/collision/link1.obj", 300},
      {"bullet3/franka_panda/meshes/collision/link2.obj", 300},
      {"bullet3/franka_panda/meshes/collision/link3.obj", 300},
      {"bullet3/franka_panda/meshes/collision/link4.obj", 300},
      {"bullet3/franka_panda/meshes/collision/link5.obj", 300},
      {"bullet3/franka_panda/meshes/collision/link6.obj", 1308},
      {"bullet3/franka_panda/meshes/collision/link7.obj", 200},
      {"bullet3/franka_panda/meshes/visual/finger.obj", 624},
      {"bullet3/franka_panda/meshes/visual/hand.obj", 7078},
      {"bullet3/franka_panda/meshes/visual/link1.obj", 12516},
      {"bullet3/franka_panda/meshes/visual/link2.obj", 12716},
      {"bullet3/franka_panda/meshes/visual/link3.obj", 14233},
      {"bullet3/franka_panda/meshes/visual/link4.obj", 14621},
      {"bullet3/franka_panda/meshes/visual/link5.obj", 18327},
      {"bullet3/franka_panda/meshes/visual/link6.obj", 21620},
      {"bullet3/husky/meshes/base_link.stl", 1208},
      {"bullet3/husky/meshes/bumper.stl", 477},
      {"bullet3/husky/meshes/top_plate.stl", 3078},
      {"bullet3/husky/meshes/user_rail.stl", 2302},
      {"bullet3/husky/meshes/wheel.stl", 7090},
      {"bullet3/kuka_iiwa/meshes/link_0.obj", 3038},
      {"bullet3/kuka_iiwa/meshes/link_0.stl", 3038},
      {"bullet3/kuka_iiwa/meshes/link_1.obj", 2759},
      {"bullet3/kuka_iiwa/meshes/link_1.stl", 2759},
      {"bullet3/kuka_iiwa/meshes/link_2.obj", 1449},
      {"bullet3/kuka_iiwa/meshes/link_2.stl", 1449},
      {"bullet3/kuka_iiwa/meshes/link_3.obj", 1938},
      {"bullet3/kuka_iiwa/meshes/link_3.stl", 1938},
      {"bullet3/kuka_iiwa/meshes/link_4.obj", 1547},
      {"bullet3/kuka_iiwa/meshes/link_4.stl", 1547},
      {"bullet3/kuka_iiwa/meshes/link_5.obj", 1358},
      {"bullet3/kuka_iiwa/meshes/link_5.stl", 1358},
      {"bullet3/kuka_iiwa/meshes/link_6.obj", 1157},
      {"bullet3/kuka_iiwa/meshes/link_6.stl", 1157},
      {"bullet3/kuka_iiwa/meshes/link_7.obj", 1512},
      {"bullet3/kuka_iiwa/meshes/link_7.stl", 1512},
      {"bullet3/racecar/meshes/chassis.STL", 324},
      {"bullet3/racecar/meshes/hokuyo.obj", 1250},
      {"bullet3/racecar/meshes/left_front_wheel.obj", 1632},
      {"bullet3/racecar/meshes/left_rear_wheel.obj", 1632},
      {"bullet3/racecar/meshes/left_steering_hinge.STL", 2352},
      {"bullet3/racecar/meshes/right_front_wheel.obj", 1632},
      {"bullet3/racecar/meshes/right_rear_wheel.obj", 1632},
      {"bullet3/racecar/meshes/right_steering_hinge.STL", 2352},
      {"bullet3/table/table.obj", 12},
      {"bullet3/tray/tray_textured4.obj", 72},
      {"bullet3/widowx/meshes/base_link.stl", 532},
      {"bullet3/widowx/meshes/biceps_link.stl", 376},
      {"bullet3/widowx/meshes/forearm_link.stl", 420},
      {"bullet3/widowx/meshes/gripper_hand_fixed_link.stl", 104},
      {"bullet3/widowx/meshes/gripper_rail_link.stl", 348},
      {"bullet3/widowx/meshes/shoulder_link.stl", 236},
      {"bullet3/widowx/meshes/wrist_1_link.stl", 636},
      {"bullet3/widowx/meshes/wrist_2_link.stl", 660},
      {"urdf_tutorial/meshes/l_finger.dae", 2000},
      {"urdf_tutorial/meshes/l_finger_tip.dae", 1000},
  };
  return counts;
}

// Files that must fail, with the code.
const std::map<std::string, ErrorCode>& ExpectedFailures() {
  static const std::map<std::string, ErrorCode> failures = {
      {"assimp_meshes/OBJ/point_cloud.obj", ErrorCode::kBadMesh},
      {"assimp_meshes/PLY/points.ply", ErrorCode::kBadMesh},
  };
  return failures;
}

std::string TempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "semap_mesh_io_test";
  fs::create_directories(dir);
  return (dir / name).string();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void PutU32(std::string* s, uint32_t v) {
  for (int i = 0; i < 4; ++i) s->push_back(static_cast<char>(v >> (8 * i)));
}

void PutF32(std::string* s, float f) {
  uint32_t v;
  std::memcpy(&v, &f, 4);
  PutU32(s, v);
}

// A binary STL with `header` (padded to 80 bytes), `claimed` as the count
// and the given triangles.
std::string BinaryStl(const std::string& header, uint32_t claimed,
                      const std::vector<std::array<Vec3, 3>>& tris) {
  std::string s = header;
  s.resize(80, ' ');
  PutU32(&s, claimed);
  for (const auto& t : tris) {
    for (int i = 0; i < 3; ++i) PutF32(&s, 0.0f);
    for (const Vec3& v : t) {
      for (int i = 0; i < 3; ++i) PutF32(&s, static_cast<float>(v[i]));
    }
    s.push_back('\0');
    s.push_back('\0');
  }
  return s;
}

TEST(ReadMeshFile, EveryInventoryMeshHasItsTriangleCount) {
  for (const auto& [file, count] : ExpectedCounts()) {
    SCOPED_TRACE(file);
    try {
      const TriangleMesh m = ReadMeshFile(kUrdf + file);
      EXPECT_EQ(m.num_triangles(), count);
      for (const auto& t : m.triangles) {
        for (uint32_t i : t) ASSERT_LT(i, m.num_vertices());
      }
      for (const Vec3& v : m.vertices) ASSERT_TRUE(v.allFinite());
    } catch (const Error& e) {
      ADD_FAILURE() << e.what();
    }
  }
}

TEST(ReadMeshFile, PointCloudsFailCleanly) {
  for (const auto& expected : ExpectedFailures()) {
    const std::string& file = expected.first;
    const ErrorCode code = expected.second;
    SCOPED_TRACE(file);
    const Error e = CatchError([&] { ReadMeshFile(kUrdf + file); });
    EXPECT_EQ(e.code(), code) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(file));
  }
  const Error p = CatchError(
      [&] { ReadMeshFile(kUrdf + "assimp_meshes/OBJ/point_cloud.obj"); });
  EXPECT_THAT(p.what(), HasSubstr("no faces"));
}

TEST(ReadMeshFile, EveryMeshFileInTheDataLoadsOrFailsCleanly) {
  std::set<std::string> seen;
  for (const auto& entry : fs::recursive_directory_iterator(kUrdf)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(c));
    if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off" &&
        ext != ".dae") {
      continue;
    }
    const std::string rel = fs::relative(entry.path(), kUrdf).string();
    SCOPED_TRACE(rel);
    seen.insert(rel);
    const bool must_load = ExpectedCounts().count(rel) > 0;
    const bool must_fail = ExpectedFailures().count(rel) > 0;
    EXPECT_TRUE(must_load || must_fail) << "not in the inventory";
    try {
      const TriangleMesh m = ReadMeshFile(entry.path().string());
      EXPECT_FALSE(must_fail);
      EXPECT_GT(m.num_triangles(), 0u);
    } catch (const Error& e) {
      EXPECT_FALSE(must_load) << e.what();
      EXPECT_TRUE(e.code() == ErrorCode::kBadMesh ||
                  e.code() == ErrorCode::kUnsupported)
          << e.what();
    }
  }
  EXPECT_EQ(seen.size(), ExpectedCounts().size() + ExpectedFailures().size());
}

TEST(ReadMeshFile, AsciiAndBinarySpiderAgree) {
  const TriangleMesh a =
      ReadMeshFile(kUrdf + "assimp_meshes/STL/Spider_ascii.stl");
  const TriangleMesh b =
      ReadMeshFile(kUrdf + "assimp_meshes/STL/Spider_binary.stl");
  const Aabb3 ba = ComputeAabb(a.vertices);
  const Aabb3 bb = ComputeAabb(b.vertices);
  EXPECT_TRUE(ba.min.isApprox(bb.min, 1e-5));
  EXPECT_TRUE(ba.max.isApprox(bb.max, 1e-5));
  EXPECT_NEAR(ba.max.y(), 4.0, 1e-3);
}

TEST(ReadMeshFile, KukaObjAndStlHaveTheSameBox) {
  const TriangleMesh obj =
      ReadMeshFile(kUrdf + "bullet3/kuka_iiwa/meshes/link_3.obj");
  const TriangleMesh stl =
      ReadMeshFile(kUrdf + "bullet3/kuka_iiwa/meshes/link_3.stl");
  const Aabb3 a = ComputeAabb(obj.vertices);
  const Aabb3 b = ComputeAabb(stl.vertices);
  EXPECT_LT((a.min - b.min).norm(), 1e-4);
  EXPECT_LT((a.max - b.max).norm(), 1e-4);
}

TEST(ReadMeshFile, WidowxBinaryWithSolidHeaderIsBinary) {
  const TriangleMesh m =
      ReadMeshFile(kUrdf + "bullet3/widowx/meshes/base_link.stl");
  EXPECT_EQ(m.num_triangles(), 532u);
  const Aabb3 box = ComputeAabb(m.vertices);
  EXPECT_NEAR(box.max.z(), 0.089, 1e-4);
  EXPECT_NEAR(box.min.x(), -0.09535, 1e-4);
}

TEST(ReadMeshFile, BinaryStlWithSolidTabHeader) {
  // CGAL 5.5 alone would first try binary, then ASCII on top of what the
  // binary attempt left; size decides here.
  const std::string path = TempPath("solid_tab.stl");
  WriteBytes(path, BinaryStl("solid\tname", 2,
                             {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)},
                              {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)}}));
  const TriangleMesh m = ReadMeshFile(path);
  EXPECT_EQ(m.num_triangles(), 2u);
  EXPECT_EQ(m.num_vertices(), 4u);  // welded
}

TEST(ReadMeshFile, AsciiStlWithSolidTab) {
  const std::string path = TempPath("ascii_tab.stl");
  WriteBytes(path,
             "solid\tx\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
             "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n");
  EXPECT_EQ(ReadMeshFile(path).num_triangles(), 1u);
}

TEST(ReadMeshFile, BinaryStlClaimingABillionTrianglesIsRefused) {
  for (const std::string header : {"binary", "solid evil"}) {
    SCOPED_TRACE(header);
    const std::string path = TempPath("billion.stl");
    WriteBytes(path,
               BinaryStl(header, 1000000000u,
                         {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}}));
    const Error e = CatchError([&] { ReadMeshFile(path); });
    EXPECT_EQ(e.code(), ErrorCode::kBadMesh) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(path));
  }
  const Error e = CatchError([&] { ReadMeshFile(TempPath("billion.stl")); });
  EXPECT_THAT(e.what(), HasSubstr("1000000000"));
}

TEST(ReadMeshFile, TriangleLimitIsEnforced) {
  const std::string path = TempPath("three.stl");
  const std::array<Vec3, 3> t = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  WriteBytes(path, BinaryStl("x", 3, {t, t, t}));
  MeshLimits limits;
  limits.max_triangles = 2;
  const Error e = CatchError([&] { ReadMeshFile(path, limits); });
  EXPECT_EQ(e.code(), ErrorCode::kTooLarge);
  EXPECT_THAT(e.what(), HasSubstr("limit"));
  // The same limit holds for OBJ after fanning.
  const std::string obj = TempPath("quad.obj");
  WriteBytes(obj, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  limits.max_triangles = 1;
  EXPECT_EQ(CatchError([&] { ReadMeshFile(obj, limits); }).code(),
            ErrorCode::kTooLarge);
}

TEST(ReadMeshFile, OversizedFileIsRefusedBeforeReading) {
  // A sparse 600 MiB file: reading it would take visible time and memory.
  const std::string path = TempPath("huge.stl");
  { std::ofstream out(path, std::ios::binary); }
  fs::resize_file(path, uint64_t{600} << 20);
  const Error e = CatchError([&] { ReadMeshFile(path); });
  EXPECT_EQ(e.code(), ErrorCode::kTooLarge);
  EXPECT_THAT(e.what(), HasSubstr("629145600"));
  fs::remove(path);
  MeshLimits small;
  small.max_file_bytes = 10;
  EXPECT_EQ(CatchError([&] {
              ReadMeshFile(kUrdf + "bullet3/cube.obj", small);
            }).code(),
            ErrorCode::kTooLarge);
}

TEST(ReadMeshFile, NonFiniteCoordinatesAreBadMesh) {
  const std::string path = TempPath("nan.stl");
  WriteBytes(
      path,
      BinaryStl("x", 1,
                {{Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0), Vec3(0, 1, 0)}}));
  const Error e = CatchError([&] { ReadMeshFile(path); });
  EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
  EXPECT_THAT(e.what(), HasSubstr("finite"));
  const std::string obj = TempPath("inf.obj");
  WriteBytes(obj, "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(CatchError([&] { ReadMeshFile(obj); }).code(), ErrorCode::kBadMesh);
}

TEST(ReadMeshFile, ObjIndicesOutOfRangeAreBadMesh) {
  for (const std::string faces : {"f 1 2 4\n", "f 0 1 2\n", "f -4 -1 -2\n"}) {
    SCOPED_TRACE(faces);
    const std::string path = TempPath("bad_index.obj");
    WriteBytes(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\n" + faces);
    const Error e = CatchError([&] { ReadMeshFile(path); });
    EXPECT_EQ(e.code(), ErrorCode::kBadMesh) << e.what();
  }
}

TEST(ReadMeshFile, ObjRelativeIndicesLinesAndTabs) {
  const std::string path = TempPath("relative.obj");
  WriteBytes(path,
             "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nv 0 0 1\r\n"
             "f -4 -3 -2\r\nf\t1/1/1\t2/2/2\t4/4/4\r\nl 1 2\r\n");
  const TriangleMesh m = ReadMeshFile(path);
  ASSERT_EQ(m.num_triangles(), 2u);
  EXPECT_EQ(m.triangles[0], (std::array<uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(m.triangles[1], (std::array<uint32_t, 3>{0, 1, 3}));
}

TEST(ReadMeshFile, PlyWideListCountsAreRefused) {
  const std::string path = TempPath("wide.ply");
  WriteBytes(path,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
             "property float y\nproperty float z\nelement face 1\n"
             "property list int int vertex_indices\nend_header\n"
             "0 0 0\n1 0 0\n0 1 0\n2147483647 0 1 2\n");
  const Error e = CatchError([&] { ReadMeshFile(path); });
  EXPECT_EQ(e.code(), ErrorCode::kUnsupported);
  EXPECT_THAT(e.what(), HasSubstr("int"));
}

TEST(ReadMeshFile, PlyIndexOutOfRange) {
  const std::string path = TempPath("bad_index.ply");
  WriteBytes(path,
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
             "property float y\nproperty float z\nelement face 1\n"
             "property list uchar int vertex_indices\nend_header\n"
             "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  const Error e = CatchError([&] { ReadMeshFile(path); });
  EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
  EXPECT_THAT(e.what(), HasSubstr("vertex 7"));
}

TEST(ReadMeshFile, OffHeaderClaimingTooMuchIsRefused) {
  const std::string path = TempPath("huge.off");
  WriteBytes(path, "OFF\n1000000000 1000000000 0\n0 0 0\n");
  const Error e = CatchError([&] { ReadMeshFile(path); });
  EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
  EXPECT_THAT(e.what(), HasSubstr("1000000000"));
}

TEST(ReadMeshFile, MissingAndUnsupported) {
  const Error missing = CatchError([] { ReadMeshFile("/nonexistent/a.stl"); });
  EXPECT_EQ(missing.code(), ErrorCode::kFileNotFound);
  EXPECT_THAT(missing.what(), HasSubstr("/nonexistent/a.stl"));
  const Error ext = CatchError([] { ReadMeshFile("/tmp/model.3ds"); });
  EXPECT_EQ(ext.code(), ErrorCode::kUnsupported);
  EXPECT_THAT(ext.what(), HasSubstr(".3ds"));
  const std::string empty = TempPath("empty.obj");
  WriteBytes(empty, "");
  EXPECT_EQ(CatchError([&] { ReadMeshFile(empty); }).code(),
            ErrorCode::kBadMesh);
  const std::string junk = TempPath("junk.stl");
  WriteBytes(junk, std::string(200, 'x'));
  EXPECT_EQ(CatchError([&] { ReadMeshFile(junk); }).code(),
            ErrorCode::kBadMesh);
}

// An independent reading of the simple COLLADA files of urdf_tutorial: one
// <triangles> list over one positions array, instanced by one node whose
// transform is a scale alone. Returns the referenced positions in metres.
struct DaeReading {
  size_t triangles = 0;
  std::vector<Vec3> positions;  // per referenced corner, scaled
};

std::string Between(const std::string& s, const std::string& open,
                    const std::string& close, size_t from = 0) {
  const size_t a = s.find(open, from);
  if (a == std::string::npos) return "";
  const size_t b = s.find(close, a + open.size());
  if (b == std::string::npos) return "";
  return s.substr(a + open.size(), b - a - open.size());
}

// The text of the first element `name` at or after `from`.
std::string Element(const std::string& s, const std::string& name,
                    size_t from = 0) {
  const size_t a = s.find("<" + name, from);
  if (a == std::string::npos) return "";
  return Between(s, ">", "</" + name + ">", a);
}

std::vector<double> Numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  for (double d; in >> d;) out.push_back(d);
  return out;
}

DaeReading ReadDaeByHand(const std::string& path) {
  std::ifstream in(path);
  const std::string xml((std::istreambuf_iterator<char>(in)),
                        std::istreambuf_iterator<char>());
  DaeReading r;
  const double meter = std::stod(Between(xml, "meter=\"", "\""));
  // The node: translate 0 0 0, rotations by 0 degrees, then a scale.
  const std::string node = Between(xml, "<node ", "</node>");
  EXPECT_EQ(Numbers(Element(node, "translate")), std::vector<double>(3, 0.0));
  for (size_t at = node.find("<rotate"); at != std::string::npos;
       at = node.find("<rotate", at + 1)) {
    const std::vector<double> axis_angle = Numbers(Element(node, "rotate", at));
    EXPECT_EQ(axis_angle.size(), 4u);
    EXPECT_EQ(axis_angle.back(), 0.0);
  }
  const std::vector<double> scale = Numbers(Element(node, "scale"));
  if (scale.size() != 3) {
    ADD_FAILURE() << "no <scale> in the node";
    return r;
  }
  const size_t positions_at = xml.find("-positions-array\"");
  const std::vector<double> xyz =
      Numbers(Between(xml, ">", "</float_array>", positions_at));
  const std::string tris = Between(xml, "<triangles ", "</triangles>");
  r.triangles = std::stoul(Between(tris, "count=\"", "\""));
  size_t inputs = 0;
  for (size_t at = tris.find("<input"); at != std::string::npos;
       at = tris.find("<input", at + 1)) {
    ++inputs;
  }
  EXPECT_NE(tris.find("\"VERTEX\" source=\"#"), std::string::npos);
  EXPECT_NE(Between(tris, "\"VERTEX\"", "/>").find("offset=\"0\""),
            std::string::npos);
  const std::vector<double> p = Numbers(Element(tris, "p"));
  EXPECT_EQ(p.size(), r.triangles * 3 * inputs);
  for (size_t i = 0; i < p.size(); i += inputs) {
    const size_t v = static_cast<size_t>(p[i]);
    r.positions.emplace_back(xyz.at(3 * v) * scale[0] * meter,
                             xyz.at(3 * v + 1) * scale[1] * meter,
                             xyz.at(3 * v + 2) * scale[2] * meter);
  }
  return r;
}

TEST(ReadMeshFile, ColladaMatchesTheFilesOwnNumbers) {
  for (const std::string rel : {"urdf_tutorial/meshes/l_finger.dae",
                                "urdf_tutorial/meshes/l_finger_tip.dae"}) {
    SCOPED_TRACE(rel);
    const DaeReading expected = ReadDaeByHand(kUrdf + rel);
    ASSERT_GT(expected.triangles, 0u);
    const TriangleMesh m = ReadMeshFile(kUrdf + rel);
    EXPECT_EQ(m.num_triangles(), expected.triangles);
    // Distinct referenced positions (the reader welds equal positions;
    // float precision, as assimp keeps them).
    std::set<std::array<float, 3>> distinct;
    for (const Vec3& v : expected.positions) {
      distinct.insert({static_cast<float>(v.x()), static_cast<float>(v.y()),
                       static_cast<float>(v.z())});
    }
    EXPECT_EQ(m.num_vertices(), distinct.size());
    // Y_UP in the file, and not rotated: the bounds are the file's own.
    const Aabb3 want = ComputeAabb(expected.positions);
    const Aabb3 got = ComputeAabb(m.vertices);
    EXPECT_TRUE(got.min.isApprox(want.min, 1e-6))
        << got.min.transpose() << " vs " << want.min.transpose();
    EXPECT_TRUE(got.max.isApprox(want.max, 1e-6))
        << got.max.transpose() << " vs " << want.max.transpose();
  }
  // Hand-checked from l_finger.dae: x in [-0.09173892, 0.9539831] scaled by
  // the node's 0.1, z in [-0.2775011, 0.2775228] scaled by 0.10125.
  const Aabb3 b =
      ComputeAabb(ReadMeshFile(kUrdf + "urdf_tutorial/meshes/l_finger.dae")
                      .vertices);
  EXPECT_NEAR(b.min.x(), -0.009173892, 1e-8);
  EXPECT_NEAR(b.max.x(), 0.09539831, 1e-8);
  EXPECT_NEAR(b.max.z(), 0.2775228 * 0.10125, 1e-8);
}

// A COLLADA document with one node instancing a <polylist> of the given
// vertex counts over the given positions.
std::string Dae(const std::string& unit, const std::string& up,
                const std::string& positions, const std::string& vcount,
                const std::string& indices, size_t count,
                const std::string& node_extra = "") {
  const size_t n = Numbers(positions).size();
  return "<?xml version=\"1.0\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" "
         "version=\"1.4.1\">\n<asset>" +
         unit + "<up_axis>" + up +
         "</up_axis></asset>\n<library_geometries><geometry id=\"g\">"
         "<mesh><source id=\"p\"><float_array id=\"pa\" count=\"" +
         std::to_string(n) + "\">" + positions +
         "</float_array><technique_common><accessor source=\"#pa\" count=\"" +
         std::to_string(n / 3) +
         "\" stride=\"3\"><param name=\"X\" type=\"float\"/>"
         "<param name=\"Y\" type=\"float\"/><param name=\"Z\" "
         "type=\"float\"/></accessor></technique_common></source>"
         "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/>"
         "</vertices><polylist count=\"" +
         std::to_string(count) +
         "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/>"
         "<vcount>" +
         vcount + "</vcount><p>" + indices +
         "</p></polylist></mesh></geometry></library_geometries>\n"
         "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\">" +
         node_extra +
         "<instance_geometry url=\"#g\"/></node></visual_scene>"
         "</library_visual_scenes>\n<scene><instance_visual_scene "
         "url=\"#s\"/></scene>\n</COLLADA>\n";
}

TEST(ReadMeshFile, ColladaUnitScalesAndUpAxisIsKept) {
  // A unit square quad (fanned into 2 triangles) in millimetres.
  const std::string quad = "0 0 0 1000 0 0 1000 2000 0 0 2000 3000";
  for (const std::string up : {"Z_UP", "Y_UP", "X_UP"}) {
    SCOPED_TRACE(up);
    const std::string path = TempPath("quad_" + up + ".dae");
    WriteBytes(path, Dae("<unit name=\"millimeter\" meter=\"0.001\"/>", up,
                         quad, "4", "0 1 2 3", 1));
    const TriangleMesh m = ReadMeshFile(path);
    EXPECT_EQ(m.num_triangles(), 2u);
    ASSERT_EQ(m.num_vertices(), 4u);
    const Aabb3 b = ComputeAabb(m.vertices);
    EXPECT_TRUE(b.min.isApprox(Vec3(0, 0, 0), 1e-9)) << b.min.transpose();
    EXPECT_TRUE(b.max.isApprox(Vec3(1, 2, 3), 1e-6)) << b.max.transpose();
  }
  // Node transforms apply: a translation of 5 m along y.
  const std::string moved = TempPath("moved.dae");
  WriteBytes(moved, Dae("<unit meter=\"1\"/>", "Z_UP", quad, "4", "0 1 2 3", 1,
                        "<translate>0 5 0</translate>"));
  const Aabb3 b = ComputeAabb(ReadMeshFile(moved).vertices);
  EXPECT_NEAR(b.min.y(), 5.0, 1e-9);
  EXPECT_NEAR(b.max.y(), 2005.0, 1e-3);
}

TEST(ReadMeshFile, BadColladaFailsCleanly) {
  const std::string quad = "0 0 0 1 0 0 1 1 0 0 1 0";
  struct Case {
    std::string name, bytes, needle;
  };
  const std::string good = Dae("", "Z_UP", quad, "4", "0 1 2 3", 1);
  const std::vector<Case> cases = {
      {"not_collada.dae", "solid x\nendsolid x\n", "not a COLLADA file"},
      {"truncated.dae", good.substr(0, good.size() / 2), "malformed COLLADA"},
      {"index.dae", Dae("", "Z_UP", quad, "3", "0 1 9", 1), ""},
      {"nan.dae", Dae("", "Z_UP", "0 0 0 1 0 0 nan 1 0", "3", "0 1 2", 1),
       ""},
      {"lines_only.dae", Dae("", "Z_UP", quad, "2 2", "0 1 2 3", 2),
       "no triangles"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = TempPath(c.name);
    WriteBytes(path, c.bytes);
    const Error e = CatchError([&] { ReadMeshFile(path); });
    EXPECT_EQ(e.code(), ErrorCode::kBadMesh) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(c.name));
    EXPECT_THAT(e.what(), HasSubstr(c.needle));
  }
  MeshLimits small;
  small.max_triangles = 1;
  const std::string path = TempPath("limit.dae");
  WriteBytes(path, good);
  EXPECT_EQ(CatchError([&] { ReadMeshFile(path, small); }).code(),
            ErrorCode::kTooLarge);
}

// Inputs the fuzzers (fuzz/) found, kept in tests/data/fuzz/: each used to
// reach undefined behaviour in CGAL or exhaust memory in assimp.
TEST(ReadMeshFile, FuzzFoundInputsFailCleanly) {
  const std::string dir = std::string(SEMAP_TEST_DATA) + "/fuzz/";
  const std::map<std::string, std::string> cases = {
      // CGAL's PLY reader took the last element of an empty list.
      {"ply_property_before_element.ply", "property before any element"},
      // CGAL's PLY reader looped over the items a garbled element claimed.
      {"ply_element_count_beyond_file.ply", "PLY header line 8: element"},
      // CGAL's OFF reader cast -3 through a double to an unsigned index
      // (the file's last face is cut short) ...
      {"off_negative_index.off", "truncated OFF: 4 vertices and 4 faces"},
      // ... and resized a face to a corner count of 444444440444444440
      // (a face before it names a vertex "0" followed by NUL bytes).
      {"off_huge_corner_count.off", "line 10: vertex index \"0???"},
      // assimp's <p> parser stopped at 'w' and appended indices forever.
      {"dae_letter_in_index_list.dae", "must hold indices only, found 'w'"},
      // assimp followed an <instance_geometry> without url through null.
      {"dae_instance_without_url.dae",
       "instance_geometry at byte 1148 must have url=\"#id\""},
      // CGAL's OFF header reader overflowed an int on "BINARY" on a line
      // of its own (UBSan: 2 * 1229865298).
      {"off_binary_header_on_its_own_line.off",
       "binary OFF must start with the line \"OFF BINARY\""},
      // assimp read a <float_array> without count through null.
      {"dae_array_without_count.dae",
       "float_array at byte 279 must have a count attribute"},
      // CGAL's OFF header reader doubled the edge count in an int.
      {"off_binary_huge_edge_count.off",
       "OFF header claims 1176519241 edges"},
  };
  for (const auto& c : cases) {
    const std::string& file = c.first;
    const std::string& needle = c.second;
    SCOPED_TRACE(file);
    const Error e = CatchError([&] { ReadMeshFile(dir + file); });
    EXPECT_EQ(e.code(), ErrorCode::kBadMesh) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(file));
    EXPECT_THAT(e.what(), HasSubstr(needle));
  }
}

TEST(ReadMeshFile, OffIndicesAreCheckedAndColoursIgnored) {
  const std::string path = TempPath("huge_index.off");
  WriteBytes(path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 99999999999999\n");
  EXPECT_THAT(CatchError([&] { ReadMeshFile(path); }).what(),
              HasSubstr("\"99999999999999\" is not a number below 3"));
  WriteBytes(path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -3\n");
  EXPECT_THAT(CatchError([&] { ReadMeshFile(path); }).what(),
              HasSubstr("line 6: vertex index \"-3\" is not a number below 3"));
  WriteBytes(path, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4444444444 0 1 2\n");
  EXPECT_THAT(CatchError([&] { ReadMeshFile(path); }).what(),
              HasSubstr("corner count \"4444444444\" is not a number below"));
  // Colours after the indices and comments stay allowed.
  WriteBytes(path,
             "OFF\n# a comment\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n"
             "3 0 1 2 0.5 0.5 0.5 # red\n\n");
  EXPECT_EQ(ReadMeshFile(path).num_triangles(), 1u);
}

TEST(ReadMeshFile, ColladaCountsBeyondTheFileAreRefused) {
  const std::string quad = "0 0 0 1 0 0 1 1 0 0 1 0";
  std::string dae = Dae("", "Z_UP", quad, "4", "0 1 2 3", 1);
  dae.replace(dae.find("count=\"12\""), 10, "count=\"4000000000\"");
  const std::string path = TempPath("huge_count.dae");
  WriteBytes(path, dae);
  const Error e = CatchError([&] { ReadMeshFile(path); });
  EXPECT_EQ(e.code(), ErrorCode::kBadMesh);
  EXPECT_THAT(e.what(), HasSubstr("count=\"4000000000\""));
}

TEST(WriteOffFile, RoundTripsThroughReadMeshFile) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1.0 / 3.0, 0, 0}, {0, 1e-7, 0}, {0, 0, 12345.6789}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  const std::string path = TempPath("round.off");
  WriteOffFile(m, path);
  const TriangleMesh r = ReadMeshFile(path);
  ASSERT_EQ(r.num_vertices(), m.num_vertices());
  EXPECT_EQ(r.triangles, m.triangles);
  for (size_t i = 0; i < m.num_vertices(); ++i) {
    EXPECT_EQ(r.vertices[i], m.vertices[i]);
  }
  EXPECT_EQ(
      CatchError([&] { WriteOffFile(m, "/nonexistent/dir/x.off"); }).code(),
      ErrorCode::kFileNotFound);
}

}  // namespace
}  // namespace semap
