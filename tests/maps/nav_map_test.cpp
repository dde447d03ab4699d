// SPDX-License-Identifier: Apache-2.0
// The navigation map of examples/navmap against an independent
// rasterisation written here from the scene description alone (box corners
// through the poses, a hull by gift wrapping, cells by clipping the
// footprint to each cell's square and measuring the area left, padding by
// exact distance), sharing no code with maps/: per class, walls and doors,
// the person's disc, padding widths, levels, and the cell semantics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/scene/scene.h"
#include "core/scene/scene_world.h"
#include "maps/live_nav_map.h"

namespace semap::maps {
namespace {

using P2 = Eigen::Vector2d;
using Poly = std::vector<P2>;

const std::string kScene =
    std::string(SEMAP_SOURCE_DIR) + "/examples/navmap/navmap.yaml";

// ---- The independent oracle ----------------------------------------------

double Cross(const P2& o, const P2& a, const P2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Counter-clockwise hull by gift wrapping.
Poly GiftWrap(const Poly& pts) {
  if (pts.size() < 3) return pts;
  size_t start = 0;
  for (size_t i = 1; i < pts.size(); ++i) {
    if (pts[i].x() < pts[start].x() ||
        (pts[i].x() == pts[start].x() && pts[i].y() < pts[start].y())) {
      start = i;
    }
  }
  Poly hull;
  size_t p = start;
  do {
    hull.push_back(pts[p]);
    size_t q = (p + 1) % pts.size();
    for (size_t r = 0; r < pts.size(); ++r) {
      const double c = Cross(pts[p], pts[q], pts[r]);
      if (c < -1e-12 || (std::abs(c) <= 1e-12 && (pts[r] - pts[p]).norm() >
                                                     (pts[q] - pts[p]).norm())) {
        q = r;
      }
    }
    p = q;
  } while (p != start && hull.size() <= pts.size());
  return hull;
}

// Sutherland-Hodgman: the part of `poly` with a*x + b*y <= c.
Poly ClipHalf(const Poly& poly, double a, double b, double c) {
  Poly out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const P2& s = poly[i];
    const P2& e = poly[(i + 1) % poly.size()];
    const double ds = a * s.x() + b * s.y() - c;
    const double de = a * e.x() + b * e.y() - c;
    if (ds <= 0) out.push_back(s);
    if ((ds < 0 && de > 0) || (ds > 0 && de < 0)) {
      out.push_back(s + (e - s) * (ds / (ds - de)));
    }
  }
  return out;
}

double Area(const Poly& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const P2& p = poly[i];
    const P2& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return std::abs(a) / 2;
}

struct Cell {
  double x0, y0, x1, y1;
};

bool Overlaps(const Poly& poly, const Cell& c, double res) {
  Poly p = ClipHalf(poly, -1, 0, -c.x0);
  p = ClipHalf(p, 1, 0, c.x1);
  p = ClipHalf(p, 0, -1, -c.y0);
  p = ClipHalf(p, 0, 1, c.y1);
  return p.size() >= 3 && Area(p) > 1e-9 * res * res;
}

double SegmentDistance(const P2& p, const P2& a, const P2& b) {
  const P2 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

double Distance(const Poly& poly, const Cell& c, double res) {
  if (Overlaps(poly, c, res)) return 0;
  const Poly sq{{c.x0, c.y0}, {c.x1, c.y0}, {c.x1, c.y1}, {c.x0, c.y1}};
  double d = 1e300;
  for (size_t i = 0; i < 4; ++i) {
    for (size_t j = 0; j < poly.size(); ++j) {
      d = std::min(d, SegmentDistance(sq[i], poly[j],
                                      poly[(j + 1) % poly.size()]));
      d = std::min(d, SegmentDistance(poly[j], sq[i], sq[(i + 1) % 4]));
    }
  }
  return d;
}

// One link's footprint (hull of its box corners) or disc, in world xy.
struct Piece {
  std::string instance;
  std::string cls;
  Poly hull;
  bool disc = false;
  P2 centre = P2::Zero();
  double radius = 0;
  double zmin = 1e300, zmax = -1e300;
};

// Every link of every instance, from the description (parents are `map`,
// joints fixed).
std::vector<Piece> Pieces(const SceneDescription& scene) {
  std::vector<Piece> pieces;
  for (const InstanceDesc& inst : scene.instances) {
    const Model& model = scene.models[*scene.FindModel(inst.model)];
    std::vector<Transform> X_ML(model.links.size(), Transform::Identity());
    for (int pass = 0; pass < 4; ++pass) {
      for (const Joint& j : model.joints) {
        X_ML[j.child_link] = X_ML[j.parent_link] * j.origin;
      }
    }
    for (size_t l = 0; l < model.links.size(); ++l) {
      Piece piece;
      piece.instance = inst.name;
      piece.cls = model.class_name;
      Poly corners;
      for (const Shape& s : model.links[l].shapes) {
        const Transform X = inst.pose * X_ML[l] * s.origin;
        if (s.kind == ShapeKind::kCylinder) {
          piece.disc = true;
          const Vec3 c = X * Vec3::Zero();
          piece.centre = P2(c.x(), c.y());
          piece.radius = s.radius;
          piece.zmin = c.z() - s.length / 2;
          piece.zmax = c.z() + s.length / 2;
          continue;
        }
        if (s.kind == ShapeKind::kPolygon) {
          for (const Vec2& q : s.polygon) {
            const Vec3 w = X * Vec3(q.x(), q.y(), 0);
            corners.emplace_back(w.x(), w.y());
            piece.zmin = std::min(piece.zmin, w.z());
            piece.zmax = std::max(piece.zmax, w.z() + s.height);
          }
          continue;
        }
        for (int k = 0; k < 8; ++k) {
          const Vec3 local((k & 1 ? 0.5 : -0.5) * s.size.x(),
                           (k & 2 ? 0.5 : -0.5) * s.size.y(),
                           (k & 4 ? 0.5 : -0.5) * s.size.z());
          const Vec3 w = X * local;
          corners.emplace_back(w.x(), w.y());
          piece.zmin = std::min(piece.zmin, w.z());
          piece.zmax = std::max(piece.zmax, w.z());
        }
      }
      piece.hull = GiftWrap(corners);
      pieces.push_back(piece);
    }
  }
  return pieces;
}

bool InBand(const Piece& p, double floor_z) {
  return p.zmin < floor_z + 1.8 && p.zmax > floor_z + 0.05;
}

Cell CellOf(const OccupancyGrid& g, uint32_t col, uint32_t row) {
  const double x0 = g.origin_x + col * g.resolution;
  const double y0 = g.origin_y + row * g.resolution;
  return {x0, y0, x0 + g.resolution, y0 + g.resolution};
}

// ---- Helpers on the code under test --------------------------------------

// The world of the example keeping only the levels and instances of `keep`.
World WorldWith(const SceneDescription& scene,
                const std::vector<std::string>& keep) {
  World world = BuildWorld(scene);
  std::vector<InstanceId> drop;
  for (InstanceId id : world.instances()) {
    bool kept = world.IsA(id, "Level");
    for (const std::string& cls : keep) kept = kept || world.IsA(id, cls);
    if (!kept) drop.push_back(id);
  }
  for (InstanceId id : drop) EXPECT_TRUE(world.RemoveInstance(id).has_value());
  return world;
}

size_t CountValue(const OccupancyGrid& g, int8_t v) {
  return static_cast<size_t>(std::count(g.data.begin(), g.data.end(), v));
}

class NavMapExample : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = LoadScene(kScene);
    pieces_ = Pieces(scene_);
  }
  // The oracle's occupied cells of the pieces of class `cls` on grid `g`.
  std::vector<uint8_t> OracleCells(const OccupancyGrid& g,
                                   const std::string& cls, double pad) const {
    std::vector<uint8_t> occ(g.data.size(), 0);
    for (const Piece& p : pieces_) {
      if (p.cls != cls || p.disc || !InBand(p, g.origin_z)) continue;
      for (uint32_t r = 0; r < g.height; ++r) {
        for (uint32_t c = 0; c < g.width; ++c) {
          const Cell cell = CellOf(g, c, r);
          const bool hit = pad > 0 ? Distance(p.hull, cell, g.resolution) < pad
                                   : Overlaps(p.hull, cell, g.resolution);
          if (hit) occ[r * g.width + c] = 1;
        }
      }
    }
    return occ;
  }
  SceneDescription scene_;
  std::vector<Piece> pieces_;
};

TEST_F(NavMapExample, LevelsArePlacedByTheirPlates) {
  World world = BuildWorld(scene_);
  const LiveNavMap map(world, NavMapOptions{});
  ASSERT_EQ(map.grids().size(), 2u);
  const OccupancyGrid& ground = map.grids()[0];
  const OccupancyGrid& first = map.grids()[1];
  EXPECT_EQ(ground.level, "ground");
  EXPECT_EQ(first.level, "first");
  EXPECT_DOUBLE_EQ(ground.origin_z, 0.0);
  EXPECT_DOUBLE_EQ(first.origin_z, 3.0);
  EXPECT_DOUBLE_EQ(ground.origin_x, -0.5);
  EXPECT_DOUBLE_EQ(ground.origin_y, -0.5);
  EXPECT_EQ(ground.width, 220u);
  EXPECT_EQ(ground.height, 140u);
  EXPECT_EQ(first.width, 250u);
  EXPECT_EQ(first.height, 140u);
  // Only the balcony's cut corner is unknown.
  EXPECT_EQ(CountValue(ground, kUnknown), 0u);
  size_t unknown = 0;
  const Poly plate{{-0.5, -0.5}, {12, -0.5}, {12, 3}, {10.5, 6.5}, {-0.5, 6.5}};
  for (uint32_t r = 0; r < first.height; ++r) {
    for (uint32_t c = 0; c < first.width; ++c) {
      const bool known = Overlaps(plate, CellOf(first, c, r), 0.05);
      EXPECT_EQ(first.at(c, r) == kUnknown, !known) << c << "," << r;
      unknown += !known;
    }
  }
  EXPECT_GT(unknown, 100u);
}

TEST_F(NavMapExample, CellCountsPerClassMatchTheOracle) {
  for (const std::string cls : {"Table", "OfficeChair", "Shelf", "Lamp",
                                "Rug"}) {
    SCOPED_TRACE(cls);
    World world = WorldWith(scene_, {cls});
    const LiveNavMap map(world, NavMapOptions{});
    size_t total = 0;
    for (const OccupancyGrid& g : map.grids()) {
      const std::vector<uint8_t> oracle = OracleCells(g, cls, 0.0);
      size_t expected = 0, mismatches = 0;
      for (size_t i = 0; i < g.data.size(); ++i) {
        expected += oracle[i];
        mismatches += (g.data[i] == kOccupied) != (oracle[i] == 1);
      }
      EXPECT_EQ(CountValue(g, kOccupied), expected) << g.level;
      EXPECT_EQ(mismatches, 0u) << g.level;
      total += expected;
    }
    // The lamp hangs above the band and the rug lies below it.
    if (cls == "Lamp" || cls == "Rug") {
      EXPECT_EQ(total, 0u);
    } else {
      EXPECT_GT(total, 100u);
    }
  }
}

TEST_F(NavMapExample, PersonIsItsDisc) {
  World world = WorldWith(scene_, {"Person"});
  const LiveNavMap map(world, NavMapOptions{});
  size_t inner = 0;
  for (const OccupancyGrid& g : map.grids()) {
    for (const Piece& p : pieces_) {
      if (!p.disc || !InBand(p, g.origin_z)) continue;
      // The cylinder's mesh is a polygon between the inscribed and the
      // circumscribed circle of its segments.
      const double r_in = p.radius * std::cos(std::numbers::pi / 32);
      for (uint32_t r = 0; r < g.height; ++r) {
        for (uint32_t c = 0; c < g.width; ++c) {
          const Cell cell = CellOf(g, c, r);
          double far = 0, near_x, near_y;
          for (double x : {cell.x0, cell.x1}) {
            for (double y : {cell.y0, cell.y1}) {
              far = std::max(far, (P2(x, y) - p.centre).norm());
            }
          }
          near_x = std::clamp(p.centre.x(), cell.x0, cell.x1);
          near_y = std::clamp(p.centre.y(), cell.y0, cell.y1);
          const double near = (P2(near_x, near_y) - p.centre).norm();
          if (far < r_in) {
            EXPECT_EQ(g.at(c, r), kOccupied) << p.instance;
            ++inner;
          }
          if (near >= p.radius && near < p.radius + 0.3) {
            EXPECT_EQ(g.at(c, r), kFree) << p.instance;
          }
        }
      }
    }
  }
  EXPECT_GT(inner, 50u);
}

TEST_F(NavMapExample, PaddingGrowsChairsByTheirClass) {
  const double pad = 0.3;
  World world = WorldWith(scene_, {"Chair"});
  NavMapOptions options;
  options.padding = {{"Chair", pad}};  // OfficeChair is-a Chair
  const LiveNavMap map(world, options);
  const LiveNavMap bare(world, NavMapOptions{});
  const double outer = pad / std::cos(std::numbers::pi / 16) + 1e-9;
  for (size_t l = 0; l < map.grids().size(); ++l) {
    const OccupancyGrid& g = map.grids()[l];
    // Cells at exactly `pad` (0.3 from an edge on cell lines) touch the
    // padded footprint; the oracle's sums round either way there.
    const std::vector<uint8_t> inside =
        OracleCells(g, "OfficeChair", pad - 1e-9);
    const std::vector<uint8_t> beyond = OracleCells(g, "OfficeChair", outer);
    for (size_t i = 0; i < g.data.size(); ++i) {
      if (inside[i]) {
        EXPECT_EQ(g.data[i], kOccupied) << i;
      }
      if (!beyond[i]) {
        EXPECT_NE(g.data[i], kOccupied) << i;
      }
    }
    EXPECT_GT(CountValue(g, kOccupied),
              CountValue(bare.grids()[l], kOccupied) + 200);
  }
  // The padded width through chair_1 (x 1.65..2.25 with its back, y 4):
  // the footprint's width plus twice the pad, to one cell.
  const OccupancyGrid& ground = map.grids()[0];
  const uint32_t row = static_cast<uint32_t>((4.0 - ground.origin_y) / 0.05);
  uint32_t run = 0;
  for (uint32_t c = 0; c < ground.width; ++c) {
    const Cell cell = CellOf(ground, c, row);
    if (cell.x1 > 0.5 && cell.x0 < 3.5) run += ground.at(c, row) == kOccupied;
  }
  const double width = (2.25 - 1.65) + 2 * pad;
  EXPECT_NEAR(run * 0.05, width, 0.05 + 1e-9);
  // The most specific class wins.
  options.padding = {{"Chair", pad}, {"OfficeChair", 0.1}};
  NavMapOptions specific;
  specific.padding = {{"OfficeChair", 0.1}};
  EXPECT_EQ(LiveNavMap(world, options).grids()[0].data,
            LiveNavMap(world, specific).grids()[0].data);
}

TEST_F(NavMapExample, WallsFollowRoomsAndDoorsOpenThem) {
  World world = WorldWith(scene_, {"Room", "Door"});
  const LiveNavMap map(world, NavMapOptions{});  // auto: the scene has doors
  const double h = 0.05;                          // half the wall thickness
  for (const OccupancyGrid& g : map.grids()) {
    std::vector<Poly> walls, doors;
    for (const Piece& p : pieces_) {
      if (!InBand(p, g.origin_z)) continue;
      const bool room = p.cls == "Office" || p.cls == "Lab" ||
                        p.cls == "Lounge";
      if (p.cls == "Door") doors.push_back(p.hull);
      if (!room) continue;
      for (size_t i = 0; i < p.hull.size(); ++i) {
        const P2 a = p.hull[i], b = p.hull[(i + 1) % p.hull.size()];
        const double x0 = std::min(a.x(), b.x()) - h;
        const double x1 = std::max(a.x(), b.x()) + h;
        const double y0 = std::min(a.y(), b.y()) - h;
        const double y1 = std::max(a.y(), b.y()) + h;
        walls.push_back({{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
      }
    }
    size_t occupied = 0, mismatches = 0;
    for (uint32_t r = 0; r < g.height; ++r) {
      for (uint32_t c = 0; c < g.width; ++c) {
        if (g.at(c, r) == kUnknown) continue;
        const Cell cell = CellOf(g, c, r);
        bool wall = false, door = false;
        for (const Poly& w : walls) wall = wall || Overlaps(w, cell, 0.05);
        for (const Poly& d : doors) door = door || Overlaps(d, cell, 0.05);
        const bool expected = wall && !door;
        mismatches += expected != (g.at(c, r) == kOccupied);
        occupied += expected;
      }
    }
    EXPECT_EQ(mismatches, 0u) << g.level;
    EXPECT_GT(occupied, 1000u) << g.level;
  }
  // The door between office and lab is open; the wall beside it is not.
  const OccupancyGrid& ground = map.grids()[0];
  const auto at = [&](double x, double y) {
    return ground.at(static_cast<uint32_t>((x - ground.origin_x) / 0.05),
                     static_cast<uint32_t>((y - ground.origin_y) / 0.05));
  };
  EXPECT_EQ(at(5.0, 3.01), kFree);
  EXPECT_EQ(at(5.0, 1.01), kOccupied);
  EXPECT_EQ(at(2.01, 0.0), kFree);  // the front door
  // Without doors (walls auto) the rooms are free space.
  World rooms_only = WorldWith(scene_, {"Room"});
  EXPECT_EQ(CountValue(LiveNavMap(rooms_only, NavMapOptions{}).grids()[0],
                       kOccupied),
            0u);
  NavMapOptions on;
  on.walls = WallMode::kOn;
  EXPECT_GT(CountValue(LiveNavMap(rooms_only, on).grids()[0], kOccupied),
            1000u);
}

// ---- Cell semantics on a one-box scene -------------------------------------

World OneBox(double x, double z) {
  const std::string text =
      "semap: 1\nmodels:\n  - name: box\n    class: Box\n    links:\n"
      "      - name: body\n        geometry:\n"
      "          - box: {size: [1, 1, 1]}\ninstances:\n"
      "  - {name: b, model: box, pose: {xyz: [" +
      std::to_string(x) + ", 0.5, " + std::to_string(z) + "]}}\n";
  return BuildWorld(LoadSceneString(text, ".", "one_box.yaml"));
}

NavMapOptions FixedGrid() {
  NavMapOptions o;
  o.origin = Vec2(-1, -1);
  o.size = Vec2(3, 3);
  return o;
}

TEST(NavMapCells, ACellCountsWhenTheFootprintOverlapsItsOpenSquare) {
  // [0, 1] x [0, 1] on cell edges: 20 x 20 cells; touching edges are free.
  EXPECT_EQ(CountValue(RasteriseWorld(OneBox(0.5, 0.5), FixedGrid())[0],
                       kOccupied),
            400u);
  // Shifted by 0.01 it overlaps one more column.
  EXPECT_EQ(CountValue(RasteriseWorld(OneBox(0.51, 0.5), FixedGrid())[0],
                       kOccupied),
            420u);
}

TEST(NavMapCells, TheBandIsOpen) {
  // A box whose top is exactly at the band's bottom (0.05) is not in it.
  EXPECT_EQ(CountValue(RasteriseWorld(OneBox(0.5, -0.45), FixedGrid())[0],
                       kOccupied),
            0u);
  EXPECT_EQ(CountValue(RasteriseWorld(OneBox(0.5, -0.4), FixedGrid())[0],
                       kOccupied),
            400u);
}

TEST(NavMapOptionsTest, BadOptionsThrowAndNameTheOption) {
  World world = OneBox(0.5, 0.5);
  NavMapOptions o;
  o.resolution = 0;
  try {
    LiveNavMap map(world, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kBadValue);
    EXPECT_NE(std::string(e.what()).find("--resolution"), std::string::npos);
  }
  o = NavMapOptions{};
  o.padding = {{"Nothing", 0.2}};
  try {
    LiveNavMap map(world, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kUnknownClass);
  }
  o = NavMapOptions{};
  o.band_z0 = 2;
  o.band_z1 = 1;
  EXPECT_THROW(LiveNavMap(world, o), Error);
  o = NavMapOptions{};
  o.resolution = 1e-6;  // 3e12 cells
  EXPECT_THROW(LiveNavMap(world, o), Error);
}

}  // namespace
}  // namespace semap::maps
