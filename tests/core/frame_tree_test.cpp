// SPDX-License-Identifier: Apache-2.0
// Tests of FrameTree: construction, validation with the tree left unchanged,
// cycles, stale ids, world-version semantics, and a randomized check that the
// lazily cached world poses equal a recomputation from the relative poses
// after random sequences of moves, reparents and subtree removals.
#include "core/frames/frame_tree.h"

#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/common/builders.h"
#include "tests/common/dump.h"
#include "tests/common/expect_error.h"

namespace semap {
namespace {

using test::DumpFrameTree;
using test::ExpectError;
using test::Literal;
using test::Named;
using test::RandomTransform;
using test::Translation;

// Cached world poses and recomputed ones agree to this (a few products of
// rotations; the trees here are at most a few dozen frames deep).
constexpr double kPoseTolerance = 1e-9;

// Reach of the random relative poses (metres).
constexpr double kReach = 2.0;

// X_WF from the relative poses alone.
Transform Recompute(const FrameTree& tree, FrameId f) {
  Transform X = Transform::Identity();
  for (FrameId a = f; a.is_valid(); a = tree.parent(a)) {
    X = tree.relative_pose(a) * X;
  }
  return X;
}

double PoseDistance(const Transform& A, const Transform& B) {
  return (A.matrix() - B.matrix()).cwiseAbs().maxCoeff();
}

TEST(FrameTree, RootExistsAtConstruction) {
  FrameTree tree;
  EXPECT_EQ(tree.num_frames(), 1u);
  const auto root = tree.Find("map");
  ASSERT_TRUE(root.has_value());
  EXPECT_EQ(*root, tree.root());
  EXPECT_TRUE(tree.is_root(*root));
  EXPECT_FALSE(tree.parent(*root).is_valid());
  EXPECT_TRUE(tree.world_pose(*root).isApprox(Transform::Identity()));
  EXPECT_FALSE(tree.Find("nothing").has_value());
}

TEST(FrameTree, AddFrameComposesWorldPoses) {
  FrameTree tree;
  const FrameId room = *tree.AddFrame("room", tree.root(), Translation(1, 0, 0));
  const Transform X_RD = MakeTransformRpy(Vec3(0, 2, 0), {0, 0, M_PI / 2});
  const FrameId desk = *tree.AddFrame("desk", room, X_RD);
  const FrameId mug =
      *tree.AddFrame("mug", desk, Translation(1, 0, 0.75));
  EXPECT_EQ(tree.num_frames(), 4u);
  EXPECT_EQ(tree.name(mug), "mug");
  EXPECT_EQ(tree.parent(mug), desk);
  EXPECT_EQ(tree.children(room), std::vector<FrameId>{desk});
  // Mug at desk x=1 -> rotated by 90 deg about z -> world (1, 3, 0.75).
  EXPECT_LT((tree.world_pose(mug).translation() - Vec3(1, 3, 0.75)).norm(),
            1e-12);
  EXPECT_TRUE(tree.IsAncestor(room, mug));
  EXPECT_TRUE(tree.IsAncestor(tree.root(), mug));
  EXPECT_FALSE(tree.IsAncestor(mug, room));
  EXPECT_FALSE(tree.IsAncestor(mug, mug));
  EXPECT_EQ(tree.Subtree(room), (std::vector<FrameId>{room, desk, mug}));
}

TEST(FrameTree, AddFrameRejectsBadInputAndLeavesTreeUnchanged) {
  FrameTree tree;
  const FrameId a = *tree.AddFrame("a", tree.root(), Translation(1, 2, 3));
  const std::string before = DumpFrameTree(tree);

  auto dup = tree.AddFrame("a", tree.root(), Transform::Identity());
  ASSERT_FALSE(dup);
  EXPECT_EQ(dup.errors().front().code, ErrorCode::kDuplicateName);
  EXPECT_NE(dup.errors().front().ToString().find("\"a\" already exists"),
            std::string::npos);

  auto root_dup = tree.AddFrame("map", a, Transform::Identity());
  ExpectError(root_dup, ErrorCode::kDuplicateName, "", "");

  auto unknown = tree.AddFrame("b", FrameId::FromIndex(42), Transform::Identity());
  ExpectError(unknown, ErrorCode::kUnknownFrame, "", Literal("parent"));

  auto invalid = tree.AddFrame("b", FrameId(), Transform::Identity());
  ExpectError(invalid, ErrorCode::kUnknownFrame, "", "");

  Transform nan = Transform::Identity();
  nan.translation().x() = std::nan("");
  auto not_finite = tree.AddFrame("b", a, nan);
  ExpectError(not_finite, ErrorCode::kNotANumber, "", Literal("nan"));

  Transform scaled = Transform::Identity();
  scaled.linear() *= 2.0;
  auto non_rigid = tree.AddFrame("b", a, scaled);
  ExpectError(non_rigid, ErrorCode::kBadValue, "", Literal("not rigid"));

  Transform mirrored = Transform::Identity();
  mirrored.linear()(2, 2) = -1.0;
  EXPECT_EQ(tree.AddFrame("b", a, mirrored).errors().front().code,
            ErrorCode::kBadValue);

  auto empty = tree.AddFrame("", a, Transform::Identity());
  ExpectError(empty, ErrorCode::kBadValue, "", "");

  // Several problems at once are all reported.
  auto many = tree.AddFrame("a", FrameId::FromIndex(7), nan);
  ASSERT_FALSE(many);
  EXPECT_EQ(many.errors().size(), 3u);

  EXPECT_EQ(DumpFrameTree(tree), before);
}

TEST(FrameTree, ReparentRejectsCycleAndLeavesTreeUnchanged) {
  FrameTree tree;
  const FrameId a = *tree.AddFrame("a", tree.root(), Translation(1, 0, 0));
  const FrameId b = *tree.AddFrame("b", a, Translation(0, 1, 0));
  const FrameId c = *tree.AddFrame("c", b, Translation(0, 0, 1));
  const std::string before = DumpFrameTree(tree);

  for (KeepPose keep : {KeepPose::kWorld, KeepPose::kRelative}) {
    auto self = tree.Reparent(a, a, keep);
    ExpectError(self, ErrorCode::kCycle, "", Literal("itself"));

    auto below = tree.Reparent(a, c, keep);
    ExpectError(below, ErrorCode::kCycle, "",
                Literal("\"c\" is a descendant of frame \"a\""));

    auto root = tree.Reparent(tree.root(), c, keep);
    ExpectError(root, ErrorCode::kInvalidState, "", "");

    auto unknown = tree.Reparent(b, FrameId::FromIndex(99), keep);
    ExpectError(unknown, ErrorCode::kUnknownFrame, "", "");
    EXPECT_EQ(DumpFrameTree(tree), before);
  }
}

TEST(FrameTree, RootCannotBeMovedOrRemoved) {
  FrameTree tree;
  const std::string before = DumpFrameTree(tree);
  EXPECT_EQ(tree.SetRelativePose(tree.root(), Translation(1, 0, 0))
                .errors()
                .front()
                .code,
            ErrorCode::kInvalidState);
  EXPECT_EQ(tree.SetWorldPose(tree.root(), Translation(1, 0, 0))
                .errors()
                .front()
                .code,
            ErrorCode::kInvalidState);
  auto removed = tree.RemoveSubtree(tree.root());
  ExpectError(removed, ErrorCode::kInvalidState, "", Literal("\"map\""));
  EXPECT_EQ(DumpFrameTree(tree), before);
}

TEST(FrameTree, SetPoseRejectsBadTransformsAndLeavesTreeUnchanged) {
  FrameTree tree;
  const FrameId a = *tree.AddFrame("a", tree.root(), Translation(1, 0, 0));
  (void)tree.world_pose(a);
  const std::string before = DumpFrameTree(tree);
  Transform inf = Transform::Identity();
  inf.linear()(0, 1) = INFINITY;
  EXPECT_EQ(tree.SetRelativePose(a, inf).errors().front().code,
            ErrorCode::kNotANumber);
  EXPECT_EQ(tree.SetWorldPose(a, inf).errors().front().code,
            ErrorCode::kNotANumber);
  Transform shear = Transform::Identity();
  shear.linear()(0, 1) = 0.5;
  EXPECT_EQ(tree.SetRelativePose(a, shear).errors().front().code,
            ErrorCode::kBadValue);
  EXPECT_EQ(DumpFrameTree(tree), before);
  EXPECT_TRUE(tree.world_pose(a).isApprox(Translation(1, 0, 0)));
}

TEST(FrameTree, StaleIdsAreDetectedAfterSlotReuse) {
  FrameTree tree;
  const FrameId a = *tree.AddFrame("a", tree.root(), Translation(1, 0, 0));
  const FrameId b = *tree.AddFrame("b", a, Translation(1, 0, 0));
  auto removed = tree.RemoveSubtree(a);
  ASSERT_TRUE(removed);
  EXPECT_EQ(*removed, (std::vector<FrameId>{a, b}));
  EXPECT_FALSE(tree.contains(a));
  EXPECT_FALSE(tree.contains(b));
  EXPECT_FALSE(tree.Find("a").has_value());
  EXPECT_EQ(tree.num_frames(), 1u);

  // New frames reuse the slots with a new generation.
  const FrameId c = *tree.AddFrame("c", tree.root(), Translation(2, 0, 0));
  const FrameId d = *tree.AddFrame("a", tree.root(), Translation(3, 0, 0));
  EXPECT_TRUE(c.index() == a.index() || c.index() == b.index());
  EXPECT_TRUE(d.index() == a.index() || d.index() == b.index());
  EXPECT_NE(c, a);
  EXPECT_NE(d, a);
  EXPECT_FALSE(tree.contains(a));
  EXPECT_FALSE(tree.contains(b));

  const std::string before = DumpFrameTree(tree);
  auto set = tree.SetRelativePose(a, Transform::Identity());
  ExpectError(set, ErrorCode::kUnknownFrame, "", Literal("stale"));
  EXPECT_EQ(tree.Reparent(b, tree.root(), KeepPose::kWorld)
                .errors()
                .front()
                .code,
            ErrorCode::kUnknownFrame);
  EXPECT_EQ(tree.RemoveSubtree(a).errors().front().code,
            ErrorCode::kUnknownFrame);
  EXPECT_EQ(tree.AddFrame("e", b, Transform::Identity()).errors().front().code,
            ErrorCode::kUnknownFrame);
  EXPECT_EQ(DumpFrameTree(tree), before);
  EXPECT_TRUE(tree.world_pose(d).isApprox(Translation(3, 0, 0)));
}

TEST(FrameTreeDeathTest, AccessorOnStaleIdAborts) {
  FrameTree tree;
  const FrameId a = *tree.AddFrame("a", tree.root(), Transform::Identity());
  ASSERT_TRUE(tree.RemoveSubtree(a));
  EXPECT_DEATH((void)tree.name(a), "internal check failed");
}

TEST(FrameTree, WorldVersionChangesOnlyBelowTheChange) {
  FrameTree tree;
  const FrameId a = *tree.AddFrame("a", tree.root(), Translation(1, 0, 0));
  const FrameId a1 = *tree.AddFrame("a1", a, Translation(1, 0, 0));
  const FrameId a2 = *tree.AddFrame("a2", a1, Translation(1, 0, 0));
  const FrameId b = *tree.AddFrame("b", tree.root(), Translation(0, 1, 0));
  for (FrameId f : tree.frames()) (void)tree.world_pose(f);
  std::map<FrameId, uint64_t> v;
  for (FrameId f : tree.frames()) v[f] = tree.world_version(f);

  ASSERT_TRUE(tree.SetRelativePose(a1, Translation(0, 0, 5)));
  EXPECT_EQ(tree.world_version(a), v[a]);
  EXPECT_EQ(tree.world_version(b), v[b]);
  EXPECT_NE(tree.world_version(a1), v[a1]);
  EXPECT_NE(tree.world_version(a2), v[a2]);
  EXPECT_GT(tree.world_version(a2), v[b]);  // one counter, increasing
  EXPECT_LT((tree.world_pose(a2).translation() - Vec3(2, 0, 5)).norm(), 1e-12);

  // A second change while a1 is still dirty: versions need not move again,
  // but the pose is right once read.
  for (FrameId f : tree.frames()) v[f] = tree.world_version(f);
  ASSERT_TRUE(tree.SetRelativePose(a, Translation(0, 0, 0)));
  EXPECT_NE(tree.world_version(a), v[a]);
  ASSERT_TRUE(tree.SetRelativePose(a, Translation(0, 3, 0)));
  EXPECT_LT((tree.world_pose(a2).translation() - Vec3(1, 3, 5)).norm(), 1e-12);

  // Reparent keeping the world pose changes no version and no world pose.
  for (FrameId f : tree.frames()) v[f] = tree.world_version(f);
  const Transform X_Wa2 = tree.world_pose(a2);
  ASSERT_TRUE(tree.Reparent(a1, b, KeepPose::kWorld));
  for (FrameId f : tree.frames()) EXPECT_EQ(tree.world_version(f), v[f]);
  EXPECT_LT(PoseDistance(tree.world_pose(a2), X_Wa2), kPoseTolerance);
  EXPECT_LT(PoseDistance(Recompute(tree, a2), X_Wa2), kPoseTolerance);
  EXPECT_EQ(tree.parent(a1), b);
  EXPECT_EQ(tree.children(a), std::vector<FrameId>{});

  // Reparent keeping the relative pose moves the subtree.
  ASSERT_TRUE(tree.Reparent(a1, a, KeepPose::kRelative));
  EXPECT_NE(tree.world_version(a2), v[a2]);
  EXPECT_EQ(tree.world_version(b), v[b]);
}

TEST(FrameTree, SetWorldPosePlacesTheFrame) {
  FrameTree tree;
  const FrameId a = *tree.AddFrame(
      "a", tree.root(), MakeTransformRpy(Vec3(1, 2, 3), {0.1, 0.2, 0.3}));
  const FrameId b = *tree.AddFrame("b", a, Translation(1, 0, 0));
  const Transform X_WB = MakeTransformRpy(Vec3(-1, 0, 4), {0.5, -0.2, 2.0});
  ASSERT_TRUE(tree.SetWorldPose(b, X_WB));
  EXPECT_LT(PoseDistance(tree.world_pose(b), X_WB), kPoseTolerance);
  EXPECT_EQ(tree.parent(b), a);
}

TEST(FrameTree, IteratesOverLiveFramesOnly) {
  FrameTree tree;
  std::vector<FrameId> ids;
  for (int i = 0; i < 10; ++i) {
    ids.push_back(*tree.AddFrame(Named("f", i), tree.root(),
                                 Translation(i, 0, 0)));
  }
  ASSERT_TRUE(tree.RemoveSubtree(ids[3]));
  ASSERT_TRUE(tree.RemoveSubtree(ids[7]));
  std::vector<std::string> names;
  for (FrameId f : tree.frames()) names.push_back(tree.name(f));
  EXPECT_EQ(names, (std::vector<std::string>{"map", "f0", "f1", "f2", "f4",
                                             "f5", "f6", "f8", "f9"}));
  EXPECT_EQ(tree.num_frames(), names.size());
}

TEST(FrameTree, DeepChainNeedsNoRecursion) {
  FrameTree tree;
  constexpr int kDepth = 200000;
  FrameId f = tree.root();
  const FrameId first = *tree.AddFrame("c0", f, Translation(1e-3, 0, 0));
  f = first;
  for (int i = 1; i < kDepth; ++i) {
    f = *tree.AddFrame(Named("c", i), f, Translation(1e-3, 0, 0));
  }
  EXPECT_NEAR(tree.world_pose(f).translation().x(), kDepth * 1e-3, 1e-6);
  ASSERT_TRUE(tree.SetRelativePose(first, Translation(1, 0, 0)));
  EXPECT_NEAR(tree.world_pose(f).translation().x(), 1 + (kDepth - 1) * 1e-3,
              1e-6);
  auto removed = tree.RemoveSubtree(first);
  ASSERT_TRUE(removed);
  EXPECT_EQ(removed->size(), static_cast<size_t>(kDepth));
  EXPECT_EQ(tree.num_frames(), 1u);
}

// Random sequences of adds, moves, reparents (both modes) and removals, with
// random partial reads of world poses in between so the lazy cache is in
// every mixed state. After each step: cached == recomputed for every frame,
// any frame whose world pose changed has a new version, and rejected
// operations leave the dump unchanged.
TEST(FrameTree, RandomizedCachedWorldPosesMatchRecomputation) {
  for (uint32_t seed : {1u, 2u, 3u, 17u, 2024u, 99991u}) {
    SCOPED_TRACE(Named("seed ", seed));
    std::mt19937 rng(seed);
    FrameTree tree;
    int next_name = 0;
    auto random_frame = [&](bool allow_root) {
      std::vector<FrameId> live;
      for (FrameId f : tree.frames()) {
        if (allow_root || !tree.is_root(f)) live.push_back(f);
      }
      if (live.empty()) return tree.root();
      return live[std::uniform_int_distribution<size_t>(0, live.size() - 1)(
          rng)];
    };
    for (int i = 0; i < 30; ++i) {
      ASSERT_TRUE(tree.AddFrame(Named("f", next_name++), random_frame(true),
                                RandomTransform(rng, kReach)));
    }
    std::map<FrameId, std::pair<uint64_t, Transform>> seen;
    auto snapshot = [&] {
      seen.clear();
      for (FrameId f : tree.frames()) {
        seen[f] = {tree.world_version(f), Recompute(tree, f)};
      }
    };
    snapshot();
    for (int step = 0; step < 400; ++step) {
      SCOPED_TRACE(Named("step ", step));
      const std::string before = DumpFrameTree(tree);
      const int op = std::uniform_int_distribution<int>(0, 9)(rng);
      bool expect_ok = true;
      bool ok = true;
      std::optional<std::pair<FrameId, Transform>> keeps_world;
      if (op <= 1) {
        ok = static_cast<bool>(tree.AddFrame(Named("f", next_name++),
                                             random_frame(true),
                                             RandomTransform(rng, kReach)));
      } else if (op <= 3) {
        ok = static_cast<bool>(tree.SetRelativePose(
            random_frame(false), RandomTransform(rng, kReach)));
        expect_ok = tree.num_frames() > 1;
      } else if (op == 4) {
        ok = static_cast<bool>(tree.SetWorldPose(random_frame(false),
                                                 RandomTransform(rng, kReach)));
        expect_ok = tree.num_frames() > 1;
      } else if (op <= 7) {
        const FrameId f = random_frame(false);
        const FrameId p = random_frame(true);
        const KeepPose keep =
            (op == 5) ? KeepPose::kWorld : KeepPose::kRelative;
        expect_ok = !tree.is_root(f) && p != f && !tree.IsAncestor(f, p);
        if (expect_ok && keep == KeepPose::kWorld) {
          keeps_world.emplace(f, Recompute(tree, f));
        }
        ok = static_cast<bool>(tree.Reparent(f, p, keep));
      } else if (op == 8) {
        // Removals are rarer than additions so the tree keeps growing a bit.
        if (std::uniform_int_distribution<int>(0, 2)(rng) == 0) {
          const FrameId f = random_frame(false);
          expect_ok = !tree.is_root(f);
          ok = static_cast<bool>(tree.RemoveSubtree(f));
        }
      } else {
        // A deliberately bad operation.
        Transform bad = RandomTransform(rng, kReach);
        bad.translation().y() = std::nan("");
        ok = static_cast<bool>(tree.SetRelativePose(random_frame(false), bad));
        expect_ok = false;
      }
      ASSERT_EQ(ok, expect_ok);
      if (!ok) {
        ASSERT_EQ(DumpFrameTree(tree), before);
      }
      // Read a random subset of world poses (fills the cache partially).
      for (FrameId f : tree.frames()) {
        if (std::uniform_int_distribution<int>(0, 3)(rng) == 0) {
          ASSERT_LT(PoseDistance(tree.world_pose(f), Recompute(tree, f)),
                    kPoseTolerance);
        }
      }
      if (keeps_world) {
        for (FrameId g : tree.Subtree(keeps_world->first)) {
          ASSERT_LT(PoseDistance(tree.world_pose(g), seen[g].second),
                    kPoseTolerance);
          ASSERT_EQ(tree.world_version(g), seen[g].first);
        }
      }
      for (FrameId f : tree.frames()) {
        auto it = seen.find(f);
        if (it == seen.end()) continue;  // new since the last snapshot
        const Transform now = Recompute(tree, f);
        if (PoseDistance(now, it->second.second) > kPoseTolerance) {
          ASSERT_NE(tree.world_version(f), it->second.first)
              << tree.name(f) << " moved without a version change";
        }
      }
      snapshot();
    }
    // Finally every cached pose matches.
    for (FrameId f : tree.frames()) {
      ASSERT_LT(PoseDistance(tree.world_pose(f), Recompute(tree, f)),
                kPoseTolerance);
    }
  }
}

}  // namespace
}  // namespace semap
