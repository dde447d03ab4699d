// SPDX-License-Identifier: Apache-2.0
// Tests of DynamicBvh: handles, fat-box moves, refit and rebuild, and a
// randomized differential test that drives seeded inserts, moves and removes
// and after every step checks Validate() and compares every box and ray
// query with a brute-force scan of all leaves.
#include "incremental/dynamic_bvh.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace semap::incremental {
namespace {

Aabb3 Box(const Vec3& lo, const Vec3& hi) {
  Aabb3 b;
  b.min = lo;
  b.max = hi;
  return b;
}

Aabb3 Cube(const Vec3& centre, double half) {
  return Box(centre - Vec3::Constant(half), centre + Vec3::Constant(half));
}

std::vector<uint32_t> QueryIds(const DynamicBvh& bvh, const Aabb3& q) {
  std::vector<uint32_t> ids;
  bvh.Query(q, [&](uint32_t id) { ids.push_back(id); });
  std::sort(ids.begin(), ids.end());
  return ids;
}

TEST(DynamicBvh, EmptyTreeIsValidAndReportsNothing) {
  DynamicBvh bvh;
  EXPECT_EQ(bvh.Validate(), "");
  EXPECT_EQ(bvh.num_leaves(), 0);
  EXPECT_EQ(bvh.height(), -1);
  EXPECT_TRUE(bvh.bounds().is_empty());
  EXPECT_TRUE(QueryIds(bvh, Cube(Vec3::Zero(), 1e9)).empty());
  const BvhQueryStats stats =
      bvh.RayCast(Vec3::Zero(), Vec3::UnitX(), 10.0, [](uint32_t) {});
  EXPECT_EQ(stats.nodes_visited, 0);
}

TEST(DynamicBvh, InsertQueryAndRemoveOneLeaf) {
  DynamicBvh bvh(DynamicBvhOptions{.margin = 0.1});
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 0.5), 7);
  EXPECT_TRUE(bvh.is_live(a));
  EXPECT_EQ(bvh.user_id(a), 7u);
  EXPECT_EQ(bvh.height(), 0);
  EXPECT_TRUE(bvh.fat_box(a).min.isApprox(Vec3::Constant(-0.6)));
  EXPECT_TRUE(bvh.fat_box(a).max.isApprox(Vec3::Constant(0.6)));
  EXPECT_EQ(bvh.tight_box(a).max, Vec3::Constant(0.5));
  EXPECT_EQ(QueryIds(bvh, Cube(Vec3(1.0, 0, 0), 0.45)),
            std::vector<uint32_t>{7});  // meets the fat box only
  EXPECT_TRUE(QueryIds(bvh, Cube(Vec3(1.0, 0, 0), 0.35)).empty());
  bvh.Remove(a);
  EXPECT_FALSE(bvh.is_live(a));
  EXPECT_EQ(bvh.num_leaves(), 0);
  EXPECT_EQ(bvh.Validate(), "");
}

TEST(DynamicBvh, TouchingBoxesOverlap) {
  DynamicBvh bvh(DynamicBvhOptions{.margin = 0.0});
  bvh.Insert(Box(Vec3::Zero(), Vec3::Ones()), 1);
  EXPECT_EQ(QueryIds(bvh, Box(Vec3(1, 0, 0), Vec3(2, 1, 1))),
            std::vector<uint32_t>{1});
  EXPECT_TRUE(QueryIds(bvh, Box(Vec3(1.0001, 0, 0), Vec3(2, 1, 1))).empty());
}

TEST(DynamicBvh, MoveInsideFatBoxLeavesTreeUnchanged) {
  DynamicBvh bvh(DynamicBvhOptions{.margin = 0.1});
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 0.5), 1);
  bvh.Insert(Cube(Vec3(3, 0, 0), 0.5), 2);
  const Aabb3 fat = bvh.fat_box(a);
  EXPECT_FALSE(bvh.Move(a, Cube(Vec3(0.05, 0, 0), 0.5)));
  EXPECT_EQ(bvh.fat_box(a).min, fat.min);
  EXPECT_EQ(bvh.tight_box(a).min.x(), -0.45);
  EXPECT_TRUE(bvh.Move(a, Cube(Vec3(0.2, 0, 0), 0.5)));
  EXPECT_TRUE(bvh.fat_box(a).min.isApprox(Vec3(-0.4, -0.6, -0.6)));
  EXPECT_EQ(bvh.counters().moves, 2u);
  EXPECT_EQ(bvh.counters().reinsertions, 1u);
  EXPECT_EQ(bvh.Validate(), "");
}

TEST(DynamicBvh, MoveRefattensAShrunkenObject) {
  DynamicBvh bvh(DynamicBvhOptions{.margin = 0.1});
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 2.0), 1);
  // Inside the fat box, but far more than kBvhMaxSlackMargins margins smaller.
  EXPECT_TRUE(bvh.Move(a, Cube(Vec3::Zero(), 0.1)));
  EXPECT_TRUE(bvh.fat_box(a).max.isApprox(Vec3::Constant(0.2)));
  EXPECT_EQ(bvh.Validate(), "");
}

TEST(DynamicBvh, ZeroMarginReinsertsOnEveryRealMove) {
  DynamicBvh bvh(DynamicBvhOptions{.margin = 0.0});
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 0.5), 1);
  bvh.Insert(Cube(Vec3(2, 0, 0), 0.5), 2);
  EXPECT_FALSE(bvh.Move(a, Cube(Vec3::Zero(), 0.5)));
  EXPECT_TRUE(bvh.Move(a, Cube(Vec3(1e-9, 0, 0), 0.5)));
  EXPECT_EQ(bvh.Validate(), "");
}

TEST(DynamicBvh, StaleHandleIsNotLiveAfterSlotReuse) {
  DynamicBvh bvh;
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 0.5), 1);
  bvh.Remove(a);
  const BvhLeafId b = bvh.Insert(Cube(Vec3::Zero(), 0.5), 2);
  EXPECT_EQ(a.index(), b.index());
  EXPECT_FALSE(bvh.is_live(a));
  EXPECT_TRUE(bvh.is_live(b));
  EXPECT_FALSE(bvh.is_live(BvhLeafId()));
  EXPECT_FALSE(bvh.is_live(BvhLeafId::FromIndex(1000)));
}

TEST(DynamicBvhDeathTest, StaleHandleOrBadBoxFailsADemand) {
  DynamicBvh bvh;
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 0.5), 1);
  bvh.Remove(a);
  EXPECT_DEATH(bvh.Remove(a), "is_live");
  EXPECT_DEATH(bvh.Insert(Aabb3{}, 1), "IsUsableBox");
  EXPECT_DEATH(bvh.Insert(Cube(Vec3(NAN, 0, 0), 1.0), 1), "IsUsableBox");
  EXPECT_DEATH(DynamicBvh(DynamicBvhOptions{.margin = -1.0}), "margin");
}

TEST(DynamicBvh, VisitorReturningFalseStopsTheQuery) {
  DynamicBvh bvh;
  for (int i = 0; i < 50; ++i) bvh.Insert(Cube(Vec3(i, 0, 0), 0.4), i);
  int calls = 0;
  const BvhQueryStats stats =
      bvh.Query(Cube(Vec3(25, 0, 0), 100.0), [&](uint32_t) {
        ++calls;
        return calls < 3;
      });
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(stats.leaves_reported, 3);
  EXPECT_GT(stats.nodes_visited, 3);
}

TEST(DynamicBvh, StdFunctionVisitorWorks) {
  DynamicBvh bvh;
  for (int i = 0; i < 10; ++i) bvh.Insert(Cube(Vec3(i, 0, 0), 0.4), i);
  std::vector<uint32_t> ids;
  const std::function<void(uint32_t)> visit = [&](uint32_t id) {
    ids.push_back(id);
  };
  bvh.Query(Cube(Vec3(4.5, 0, 0), 0.2), visit);
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<uint32_t>{4, 5}));
}

TEST(DynamicBvh, RotationsKeepSortedInsertsShallow) {
  for (const BvhRotation rotation :
       {BvhRotation::kHeight, BvhRotation::kSurfaceArea}) {
    DynamicBvh bvh(DynamicBvhOptions{.margin = 0.0, .rotation = rotation});
    constexpr int kN = 4096;
    for (int i = 0; i < kN; ++i) bvh.Insert(Cube(Vec3(i, 0, 0), 0.4), i);
    EXPECT_EQ(bvh.Validate(), "");
    if (rotation == BvhRotation::kHeight) {
      // AVL bound: height < 1.45 log2(n + 2).
      EXPECT_LE(bvh.height(), 1.45 * std::log2(kN + 2.0));
      EXPECT_LE(bvh.MaxImbalance(), 1);
    } else {
      EXPECT_LE(bvh.height(), 2.0 * std::log2(kN));
    }
    EXPECT_GT(bvh.counters().rotations, 0u);
  }
}

TEST(DynamicBvh, RebuildKeepsHandlesAndBalancesTheTree) {
  DynamicBvh bvh(
      DynamicBvhOptions{.margin = 0.0, .rotation = BvhRotation::kNone});
  std::vector<BvhLeafId> ids;
  for (int i = 0; i < 1000; ++i) {
    ids.push_back(bvh.Insert(Cube(Vec3(i, 0, 0), 0.4), i));
  }
  EXPECT_GT(bvh.height(), 100);  // sorted input, no rotations
  const Aabb3 before = bvh.bounds();
  bvh.Rebuild();
  EXPECT_EQ(bvh.Validate(), "");
  EXPECT_LE(bvh.height(), 10);
  EXPECT_EQ(bvh.bounds().min, before.min);
  EXPECT_EQ(bvh.bounds().max, before.max);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_TRUE(bvh.is_live(ids[i]));
    EXPECT_EQ(bvh.user_id(ids[i]), static_cast<uint32_t>(i));
  }
  EXPECT_EQ(QueryIds(bvh, Cube(Vec3(500, 0, 0), 0.1)),
            std::vector<uint32_t>{500});
}

TEST(DynamicBvh, RefitShrinksFatBoxesToTheMargin) {
  DynamicBvh bvh(DynamicBvhOptions{.margin = 0.5});
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 1.0), 1);
  const BvhLeafId b = bvh.Insert(Cube(Vec3(5, 0, 0), 1.0), 2);
  bvh.Move(a, Cube(Vec3(0.4, 0, 0), 1.0));  // stays inside its fat box
  bvh.Refit();
  EXPECT_EQ(bvh.Validate(), "");
  EXPECT_TRUE(bvh.fat_box(a).min.isApprox(Vec3(-1.1, -1.5, -1.5)));
  EXPECT_TRUE(bvh.fat_box(b).max.isApprox(Vec3(6.5, 1.5, 1.5)));
}

TEST(DynamicBvh, CopiesAreIndependent) {
  DynamicBvh bvh;
  const BvhLeafId a = bvh.Insert(Cube(Vec3::Zero(), 0.5), 1);
  DynamicBvh copy = bvh;
  copy.Move(a, Cube(Vec3(10, 0, 0), 0.5));
  EXPECT_EQ(QueryIds(bvh, Cube(Vec3(10, 0, 0), 0.1)).size(), 0u);
  EXPECT_EQ(QueryIds(copy, Cube(Vec3(10, 0, 0), 0.1)).size(), 1u);
  EXPECT_EQ(bvh.Validate(), "");
  EXPECT_EQ(copy.Validate(), "");
}

TEST(DynamicBvh, RayCastReportsBoxesAlongTheSegment) {
  DynamicBvh bvh(DynamicBvhOptions{.margin = 0.0});
  for (int i = 0; i < 10; ++i) bvh.Insert(Cube(Vec3(i, 0, 0), 0.25), i);
  bvh.Insert(Cube(Vec3(5, 3, 0), 0.25), 100);
  std::vector<uint32_t> ids;
  bvh.RayCast(Vec3(-1, 0, 0), Vec3::UnitX(), 4.6,
              [&](uint32_t id) { ids.push_back(id); });
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<uint32_t>{0, 1, 2, 3}));
  ids.clear();
  // Axis-parallel ray along y through x = 5 (direction has zero x and z).
  bvh.RayCast(Vec3(5, -10, 0), Vec3(0, 2, 0), 100.0,
              [&](uint32_t id) { ids.push_back(id); });
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(ids, (std::vector<uint32_t>{5, 100}));
}

// ---- Randomized differential test against a brute-force scan. ----

struct Mirror {
  BvhLeafId leaf;
  uint32_t user_id;
  Aabb3 tight;
};

Aabb3 RandomBox(std::mt19937& rng, double world, double max_half) {
  std::uniform_real_distribution<double> pos(-world, world);
  std::uniform_real_distribution<double> half(0.01, max_half);
  const Vec3 c(pos(rng), pos(rng), pos(rng));
  const Vec3 h(half(rng), half(rng), half(rng));
  return Box(c - h, c + h);
}

// Every leaf whose tight box meets q is reported; every reported leaf's fat
// box meets q; and the report is exactly the brute-force set over fat boxes,
// each leaf once.
void CheckBoxQuery(const DynamicBvh& bvh, const std::vector<Mirror>& live,
                   const Aabb3& q) {
  std::vector<uint32_t> got = QueryIds(bvh, q);
  ASSERT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end())
      << "a leaf was reported twice";
  std::vector<uint32_t> fat_hits;
  for (const Mirror& m : live) {
    const bool tight_hit = internal::Overlaps(m.tight, q);
    const bool fat_hit = internal::Overlaps(bvh.fat_box(m.leaf), q);
    const bool reported = std::binary_search(got.begin(), got.end(), m.user_id);
    if (tight_hit) {
      ASSERT_TRUE(reported) << "tight hit " << m.user_id << " missed";
    }
    if (reported) {
      ASSERT_TRUE(fat_hit) << "reported " << m.user_id << " without overlap";
    }
    if (fat_hit) fat_hits.push_back(m.user_id);
  }
  std::sort(fat_hits.begin(), fat_hits.end());
  ASSERT_EQ(got, fat_hits);
}

void CheckRayQuery(const DynamicBvh& bvh, const std::vector<Mirror>& live,
                   const Vec3& origin, const Vec3& direction, double max_t) {
  std::vector<uint32_t> got;
  bvh.RayCast(origin, direction, max_t,
              [&](uint32_t id) { got.push_back(id); });
  std::sort(got.begin(), got.end());
  const internal::Segment s{origin, direction, direction.cwiseInverse(), max_t};
  std::vector<uint32_t> want;
  for (const Mirror& m : live) {
    if (internal::SegmentHitsBox(s, bvh.fat_box(m.leaf))) {
      want.push_back(m.user_id);
    }
    if (internal::SegmentHitsBox(s, m.tight)) {
      ASSERT_TRUE(std::binary_search(got.begin(), got.end(), m.user_id))
          << "ray missed tight hit " << m.user_id;
    }
  }
  std::sort(want.begin(), want.end());
  ASSERT_EQ(got, want);
}

struct RandomCase {
  BvhRotation rotation;
  double margin;
};

void PrintTo(const RandomCase& c, std::ostream* os) {
  *os << "rotation " << static_cast<int>(c.rotation) << ", margin " << c.margin;
}

class DynamicBvhRandomTest : public ::testing::TestWithParam<RandomCase> {};

TEST_P(DynamicBvhRandomTest, EveryStepMatchesBruteForce) {
  constexpr double kWorld = 10.0;
  constexpr double kMaxHalf = 1.5;
  constexpr int kSteps = 2000;
  constexpr int kQueriesPerStep = 3;
  for (const uint32_t seed : {1u, 2u, 3u, 42u, 20240601u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    DynamicBvh bvh(DynamicBvhOptions{.margin = GetParam().margin,
                                     .rotation = GetParam().rotation});
    std::vector<Mirror> live;
    uint32_t next_user = 0;
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::normal_distribution<double> step(0.0, 0.1);
    for (int s = 0; s < kSteps; ++s) {
      SCOPED_TRACE("step " + std::to_string(s));
      const double r = unit(rng);
      if (live.empty() || r < 0.35) {
        const Aabb3 b = RandomBox(rng, kWorld, kMaxHalf);
        live.push_back({bvh.Insert(b, next_user), next_user, b});
        ++next_user;
      } else if (r < 0.5) {
        const size_t k = rng() % live.size();
        bvh.Remove(live[k].leaf);
        live[k] = live.back();
        live.pop_back();
      } else if (r < 0.98) {
        Mirror& m = live[rng() % live.size()];
        const Vec3 d(step(rng), step(rng), step(rng));
        m.tight.min += d;
        m.tight.max += d;
        const Aabb3 fat_before = bvh.fat_box(m.leaf);
        const bool changed = bvh.Move(m.leaf, m.tight);
        if (!changed) {
          ASSERT_EQ(bvh.fat_box(m.leaf).min, fat_before.min);
        }
      } else if (r < 0.99) {
        bvh.Refit();
      } else {
        bvh.Rebuild();
      }
      const std::string why = bvh.Validate();
      ASSERT_EQ(why, "");
      ASSERT_EQ(bvh.num_leaves(), static_cast<int>(live.size()));
      for (int q = 0; q < kQueriesPerStep; ++q) {
        CheckBoxQuery(bvh, live, RandomBox(rng, kWorld, 3.0));
      }
      std::uniform_real_distribution<double> pos(-kWorld, kWorld);
      const Vec3 origin(pos(rng), pos(rng), pos(rng));
      Vec3 dir(pos(rng), pos(rng), pos(rng));
      if (s % 3 == 0) dir[s % 2] = 0.0;  // axis-parallel slabs too
      CheckRayQuery(bvh, live, origin, dir, unit(rng) * 2.0);
      if (HasFatalFailure()) return;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Options, DynamicBvhRandomTest,
    ::testing::Values(RandomCase{BvhRotation::kHeight, 0.05},
                      RandomCase{BvhRotation::kHeight, 0.0},
                      RandomCase{BvhRotation::kSurfaceArea, 0.05},
                      RandomCase{BvhRotation::kSurfaceArea, 0.0},
                      RandomCase{BvhRotation::kNone, 0.2}),
    [](const ::testing::TestParamInfo<RandomCase>& info) {
      const char* r = info.param.rotation == BvhRotation::kHeight ? "Height"
                      : info.param.rotation == BvhRotation::kSurfaceArea
                          ? "SurfaceArea"
                          : "None";
      return std::string(r) + (info.param.margin > 0 ? "Fat" : "Tight");
    });

}  // namespace
}  // namespace semap::incremental
