// SPDX-License-Identifier: Apache-2.0
// semap_postgis_export: writes the office scene (or any scene file) as SQL
// for PostGIS, for the comparison in bench/postgis/run.sh. One row per
// instance with its class, its ancestor classes, and every geometry kind in
// world coordinates: the position (POINT Z and its 2D POINT), the 2D
// footprints aabb2d, obb2d and hull2d as POLYGON, the up-facing projected
// triangles of the body as MULTIPOLYGON (run.sh unions them into the exact
// footprint2d with GEOS, so PostGIS computes that footprint itself), the 3D
// boxes aabb3d and obb3d and the 3D hull as closed, outward-oriented
// POLYHEDRALSURFACE Z, and the body mesh as TIN Z. Coordinates are printed
// with 17 significant digits, so PostGIS reads the very doubles semap uses.
//
// It also writes what semap answers for the compared queries (table
// semap_expected: query, subject, object, value) and how long RunQuery took
// for each (table semap_timing: best wall and thread-CPU time of --reps
// runs, pairs, results), so that the SQL side can check and time the same
// questions. Query names are those of bench/query_bench.cpp.
//
// Usage: semap_postgis_export [--scene FILE] [-o FILE] [--reps N]
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/query/query.h"
#include "core/query/relation_spec.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "core/world/world.h"

namespace semap {
namespace {

#ifndef SEMAP_OFFICE_YAML
#define SEMAP_OFFICE_YAML "examples/office/office.yaml"
#endif

using K = GeometryKind;

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v == 0.0 ? 0.0 : v);
  return buf;
}

std::string P3(const Vec3& p) {
  return Num(p.x()) + " " + Num(p.y()) + " " + Num(p.z());
}
std::string P2(const Vec2& p) { return Num(p.x()) + " " + Num(p.y()); }

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += '\'';
    out += c;
  }
  return out + "'";
}

// A closed ring "(x y, ..., x y)" of a polygon given without closing point.
std::string Ring2(const std::vector<Vec2>& pts) {
  std::string s = "(";
  for (const Vec2& p : pts) s += P2(p) + ",";
  return s + P2(pts.front()) + ")";
}

std::string Polygon2(const std::vector<Vec2>& pts) {
  if (pts.size() == 1) return "POINT(" + P2(pts[0]) + ")";
  if (pts.size() == 2) {
    return "LINESTRING(" + P2(pts[0]) + "," + P2(pts[1]) + ")";
  }
  return "POLYGON(" + Ring2(pts) + ")";
}

std::string Face3(const std::vector<Vec3>& pts) {
  std::string s = "((";
  for (const Vec3& p : pts) s += P3(p) + ",";
  return s + P3(pts.front()) + "))";
}

// The 6 faces of a box, counter-clockwise seen from outside (for right-
// handed axes; reversed otherwise). Corner index bit i = +half on axis i.
std::string BoxSurface(const Obb3& box) {
  const std::array<Vec3, 8> c = box.Corners();
  static constexpr int kFaces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5},
                                       {0, 1, 5, 4}, {2, 6, 7, 3},
                                       {0, 2, 3, 1}, {4, 5, 7, 6}};
  const bool flip = box.axes.determinant() < 0.0;
  std::string s = "POLYHEDRALSURFACE Z (";
  for (int f = 0; f < 6; ++f) {
    std::vector<Vec3> pts;
    for (int k = 0; k < 4; ++k) pts.push_back(c[kFaces[f][flip ? 3 - k : k]]);
    if (f) s += ",";
    s += Face3(pts);
  }
  return s + ")";
}

// Triangles of a mesh in world coordinates (already mapped).
std::string MeshWkt(const char* type, const std::vector<Vec3>& v,
                    const std::vector<std::array<uint32_t, 3>>& tris) {
  std::string s = std::string(type) + " Z (";
  for (size_t t = 0; t < tris.size(); ++t) {
    if (t) s += ",";
    s += Face3({v[tris[t][0]], v[tris[t][1]], v[tris[t][2]]});
  }
  return s + ")";
}

std::vector<Vec3> WorldBodyVertices(const GeometrySet& s) {
  std::vector<Vec3> v;
  v.reserve(s.body->vertices.size());
  for (const Vec3& p : s.body->vertices) v.push_back(s.X_body * p);
  return v;
}

// Every projected body triangle with an area, counter-clockwise: their
// union is the exact footprint (footprint2d). Slivers below 1e-12 of the
// squared extent are dropped, as semap drops them.
std::string FootprintTriangles(const std::vector<Vec3>& v,
                               const std::vector<std::array<uint32_t, 3>>& t) {
  double extent = 0.0;
  for (const Vec3& p : v) extent = std::max(extent, p.head<2>().cwiseAbs().maxCoeff());
  const double min_area = 1e-12 * (1.0 + extent) * (1.0 + extent);
  std::string s = "MULTIPOLYGON(";
  bool first = true;
  for (const auto& tri : t) {
    Vec2 a = v[tri[0]].head<2>(), b = v[tri[1]].head<2>(),
         c = v[tri[2]].head<2>();
    const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    if (std::abs(det) < min_area) continue;
    if (det < 0) std::swap(b, c);
    s += first ? "(" : ",(";
    s += Ring2({a, b, c});
    s += ")";
    first = false;
  }
  if (first) return "MULTIPOLYGON EMPTY";
  return s + ")";
}

std::vector<Vec2> BoxCorners2(const Aabb2& b) {
  return {b.min, Vec2(b.max.x(), b.min.y()), b.max, Vec2(b.min.x(), b.max.y())};
}

// ---- The compared queries (names as in bench/query_bench.cpp). ----

struct Named {
  std::string name;
  Query query;
};

Query Contain(Selector s, Selector o) {
  Query q;
  q.test = TestKind::kIn;
  q.params.mode = Mode::kStrict;
  q.subject = std::move(s);
  q.object = std::move(o);
  return q;
}

std::vector<Named> Queries(const std::vector<std::string>& all_names) {
  auto all = [&](K k) {
    Selector s;
    s.names = all_names;
    s.geometry = k;
    return s;
  };
  auto cls = [](const char* c, K k) {
    Selector s;
    s.class_name = c;
    s.geometry = k;
    return s;
  };
  auto metric = [](TestKind t, Selector s, Selector o,
                   std::optional<double> range) {
    Query q;
    q.test = t;
    q.params.range = range;
    q.subject = std::move(s);
    q.object = std::move(o);
    return q;
  };
  return {
      {"t4_room_aabb2d_all_pos2d",
       Contain(all(K::kPosition2d), cls("Room", K::kAabb2d))},
      {"t4_room_hull2d_all_pos2d",
       Contain(all(K::kPosition2d), cls("Room", K::kHull2d))},
      {"t4_room_aabb2d_all_aabb2d",
       Contain(all(K::kAabb2d), cls("Room", K::kAabb2d))},
      {"t4_room_hull2d_all_hull2d",
       Contain(all(K::kHull2d), cls("Room", K::kHull2d))},
      {"t4_room_obb2d_all_obb2d",
       Contain(all(K::kObb2d), cls("Room", K::kObb2d))},
      {"t4_room_fp2d_all_fp2d",
       Contain(all(K::kFootprint2d), cls("Room", K::kFootprint2d))},
      {"t4_all_aabb2d_all_pos2d",
       Contain(all(K::kPosition2d), all(K::kAabb2d))},
      {"t4_all_hull2d_all_pos2d",
       Contain(all(K::kPosition2d), all(K::kHull2d))},
      {"t4_all_aabb2d_all_aabb2d", Contain(all(K::kAabb2d), all(K::kAabb2d))},
      {"t4_all_hull2d_all_hull2d", Contain(all(K::kHull2d), all(K::kHull2d))},
      {"t4_all_obb2d_all_obb2d", Contain(all(K::kObb2d), all(K::kObb2d))},
      {"t4_all_fp2d_all_fp2d",
       Contain(all(K::kFootprint2d), all(K::kFootprint2d))},
      {"t4_room_aabb3d_all_aabb3d",
       Contain(all(K::kAabb3d), cls("Room", K::kAabb3d))},
      {"t4_room_aabb3d_all_pos3d",
       Contain(all(K::kPosition3d), cls("Room", K::kAabb3d))},
      {"t4_all_aabb3d_all_aabb3d", Contain(all(K::kAabb3d), all(K::kAabb3d))},
      {"t4_all_aabb3d_all_pos3d",
       Contain(all(K::kPosition3d), all(K::kAabb3d))},
      {"chair_mug_dist_body",
       metric(TestKind::kMinDistance, cls("Chair", K::kBody),
              cls("Mug", K::kBody), std::nullopt)},
      {"chair_mug_dist_aabb3d",
       metric(TestKind::kMinDistance, cls("Chair", K::kAabb3d),
              cls("Mug", K::kAabb3d), std::nullopt)},
      {"chair_mug_dist_obb3d",
       metric(TestKind::kMinDistance, cls("Chair", K::kObb3d),
              cls("Mug", K::kObb3d), std::nullopt)},
      {"chair_mug_dist_hull3d",
       metric(TestKind::kMinDistance, cls("Chair", K::kHull3d),
              cls("Mug", K::kHull3d), std::nullopt)},
      {"chair_near_table_2d",
       metric(TestKind::kWithinRange, cls("Chair", K::kPosition2d),
              cls("Table", K::kHull2d), 1.0)},
      {"mug_near_chair_hull3d",
       metric(TestKind::kWithinRange, cls("Mug", K::kHull3d),
              cls("OfficeChair", K::kHull3d), 1.0)},
  };
}

double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

int Main(int argc, char** argv) {
  std::string scene_path = SEMAP_OFFICE_YAML;
  std::string out_path = "-";
  int reps = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--scene") {
      scene_path = next();
    } else if (a == "-o") {
      out_path = next();
    } else if (a == "--reps") {
      reps = std::max(1, std::atoi(next().c_str()));
    } else {
      std::cerr << "usage: semap_postgis_export [--scene FILE] [-o FILE] "
                   "[--reps N]\n";
      return a == "-h" || a == "--help" ? 0 : 2;
    }
  }

  const SceneDescription scene = LoadScene(scene_path);
  World world = BuildWorld(scene);
  std::vector<InstanceId> ids;
  std::vector<std::string> names;
  for (InstanceId id : world.instances()) {
    ids.push_back(id);
    names.push_back(world.instance(id).name());
  }
  std::sort(names.begin(), names.end());

  std::ostringstream sql;
  sql << "-- Written by semap_postgis_export from " << scene_path << "\n"
      << "-- Geometry in world coordinates (metres); see "
         "bench/postgis/postgis_export.cpp.\n"
      << "SET client_min_messages = warning;\n"
      << "DROP TABLE IF EXISTS inst, semap_expected, semap_timing CASCADE;\n"
      << "CREATE TABLE inst (\n"
         "  name text PRIMARY KEY, class text NOT NULL, classes text[] NOT "
         "NULL,\n"
         "  is_room boolean NOT NULL,\n"
         "  pos geometry NOT NULL, pos2d geometry NOT NULL,\n"
         "  aabb2d geometry, obb2d geometry, hull2d geometry,\n"
         "  fp_tris geometry, footprint2d geometry,\n"
         "  aabb3d geometry, obb3d geometry, hull3d geometry, body geometry);\n";

  for (InstanceId id : ids) {
    const Instance& inst = world.instance(id);
    const std::string& cls = world.model(inst.model()).class_name;
    std::string classes = "ARRAY[";
    std::optional<std::string> c = cls;
    bool first = true;
    while (c) {
      if (!first) classes += ",";
      classes += Quote(*c);
      first = false;
      c = world.taxonomy().parent(*c);
    }
    classes += "]::text[]";
    const bool is_room = world.taxonomy().IsA(cls, "Room");
    const GeometrySet* g = world.geometry(id);
    if (g == nullptr) continue;
    const std::vector<Vec3> body = WorldBodyVertices(*g);
    const Obb2& ob = g->obb2;
    const std::array<Vec2, 4> oc = ob.Corners();
    sql << "INSERT INTO inst VALUES (" << Quote(inst.name()) << ","
        << Quote(cls) << "," << classes << "," << (is_room ? "true" : "false")
        << ",\n 'POINT Z (" << P3(g->position) << ")', 'POINT("
        << P2(g->position.head<2>()) << ")',\n '"
        << Polygon2(BoxCorners2(g->aabb2)) << "',\n '"
        << Polygon2({oc.begin(), oc.end()}) << "',\n '"
        << Polygon2(g->hull2.points) << "',\n '"
        << FootprintTriangles(body, g->body->triangles) << "', NULL,\n '"
        << BoxSurface(MakeObb3(g->aabb3)) << "',\n '" << BoxSurface(g->obb3.get())
        << "',\n '"
        << MeshWkt("POLYHEDRALSURFACE", g->hull3.get().mesh.vertices,
                   g->hull3.get().mesh.triangles)
        << "',\n '" << MeshWkt("TIN", body, g->body->triangles) << "');\n";
  }

  sql << "CREATE TABLE semap_expected (query text, subject text, object "
         "text, value float8);\n"
      << "CREATE TABLE semap_timing (query text PRIMARY KEY, wall_s float8, "
         "cpu_s float8, reps int, pairs bigint, candidates bigint, results "
         "bigint);\n";
  for (const Named& n : Queries(names)) {
    QueryStats st;
    std::vector<PairFact> facts = RunQuery(world, n.query, &st);
    double best_wall = std::numeric_limits<double>::infinity();
    double best_cpu = best_wall;
    for (int r = 0; r < reps; ++r) {
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = ThreadCpuSeconds();
      std::vector<PairFact> again = RunQuery(world, n.query);
      const double cpu = ThreadCpuSeconds() - c0;
      const double wall = std::chrono::duration<double>(
                              std::chrono::steady_clock::now() - w0)
                              .count();
      if (again.size() != facts.size()) {
        throw Error(ErrorCode::kInvalidState, n.name,
                    "RunQuery gave different answers on a repeat");
      }
      best_wall = std::min(best_wall, wall);
      best_cpu = std::min(best_cpu, cpu);
    }
    sql << "INSERT INTO semap_timing VALUES (" << Quote(n.name) << ","
        << Num(best_wall) << "," << Num(best_cpu) << "," << reps << ","
        << st.all_pairs << "," << st.candidates << "," << st.results << ");\n";
    for (size_t i = 0; i < facts.size(); i += 200) {
      sql << "INSERT INTO semap_expected VALUES\n";
      for (size_t j = i; j < std::min(facts.size(), i + 200); ++j) {
        const PairFact& f = facts[j];
        if (j > i) sql << ",\n";
        sql << "(" << Quote(n.name) << ","
            << Quote(PartyName(world, f.subject)) << ","
            << Quote(PartyName(world, f.object)) << ","
            << (f.value ? Num(*f.value) : std::string("NULL")) << ")";
      }
      sql << ";\n";
    }
    std::cerr << n.name << ": " << facts.size() << " facts, best "
              << best_wall * 1e6 << " us wall\n";
  }

  if (out_path == "-") {
    std::cout << sql.str();
  } else {
    std::ofstream out(out_path);
    out << sql.str();
    if (!out) {
      throw Error(ErrorCode::kFileNotFound, out_path, "cannot write");
    }
  }
  return 0;
}

}  // namespace
}  // namespace semap

int main(int argc, char** argv) {
  try {
    return semap::Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "semap_postgis_export: " << e.what() << "\n";
    return 1;
  }
}
