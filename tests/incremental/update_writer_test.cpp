// SPDX-License-Identifier: Apache-2.0
// WriteUpdateLines: a batch written as update-stream lines reads back as
// the same batch (every update kind, every optional field, numbers to the
// bit), recorded streams survive a write and a read unchanged, and each
// line is one JSON object that closes the batch only at its end.
#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "incremental/update_batch.h"

namespace semap::incremental {
namespace {

// A number with all its bits random-ish: shortest round-trip formatting must
// keep every one.
double AnyNumber(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  switch (rng() % 4) {
    case 0: return std::round(u(rng));  // integral: written as 3.0, not 3
    case 1: return u(rng) * 1e-9;
    default: return u(rng);
  }
}

PoseValue AnyPose(std::mt19937_64& rng) {
  PoseValue p;
  for (double& c : p.xyz) c = AnyNumber(rng);
  switch (rng() % 3) {
    case 0: p.quat = {AnyNumber(rng), AnyNumber(rng), AnyNumber(rng),
                      AnyNumber(rng)};
      break;
    case 1: p.rpy = {AnyNumber(rng), AnyNumber(rng), AnyNumber(rng)};
      break;
    default: break;  // identity rotation
  }
  return p;
}

JointValues AnyJoints(std::mt19937_64& rng) {
  JointValues q;
  const int n = static_cast<int>(rng() % 3);
  for (int i = 0; i < n; ++i) q["joint_" + std::to_string(i)] = AnyNumber(rng);
  return q;
}

// A valid spec of one of three families (each test takes its own
// parameters), every optional field set or not at random.
RelationSpecDesc AnyRelation(std::mt19937_64& rng) {
  RelationSpecDesc r;
  r.name = "spec_" + std::to_string(rng() % 100);
  r.subject.class_name = "Mug";
  if (rng() % 2) r.subject.geometry = GeometryKind::kHull3d;
  r.object.names = {"desk_1", "desk 2 \"quoted\""};
  auto maybe_value_params = [&] {
    switch (rng() % 3) {
      case 0: r.hysteresis_enter = r.hysteresis_exit = 0.25; break;
      case 1: r.hysteresis_enter = 0.1; r.hysteresis_exit = 0.3; break;
      default: break;
    }
    if (rng() % 2) r.threshold = std::abs(AnyNumber(rng));
  };
  auto maybe_frame = [&] {
    if (rng() % 2) r.scale = 0.5 + std::abs(AnyNumber(rng));
    if (rng() % 2) {
      r.frame = rng() % 2 ? FrameMode::kIntrinsic : FrameMode::kExtrinsic;
    }
  };
  switch (rng() % 3) {
    case 0:
      r.test = "within_range";
      r.range = std::abs(AnyNumber(rng));
      maybe_value_params();
      break;
    case 1:
      r.test = "left_of";
      if (rng() % 2) r.mode = rng() % 2 ? Mode::kStrict : Mode::kRelaxed;
      if (rng() % 2) {
        r.model = rng() % 2 ? DirectionModel::kProjection
                            : DirectionModel::kHalfSpace;
      }
      maybe_frame();
      break;
    default:
      r.test = "on";
      if (rng() % 2) r.gap = std::abs(AnyNumber(rng));
      maybe_frame();
      maybe_value_params();
      break;
  }
  if (rng() % 2) r.per_link = rng() % 2 == 0;
  if (rng() % 2) r.bind = rng() % 2 == 0;
  return r;
}

Update AnyUpdate(std::mt19937_64& rng) {
  Update u;
  switch (rng() % 7) {
    case 0: u.op = PoseUpdate{"mug_" + std::to_string(rng() % 9), AnyPose(rng)};
      break;
    case 1: u.op = JointsUpdate{"chair_1", AnyJoints(rng)}; break;
    case 2: {
      AddUpdate a;
      a.name = "mug_new";
      a.model = "mug";
      if (rng() % 2) a.parent = "desk_1";
      a.pose = AnyPose(rng);
      a.joints = AnyJoints(rng);
      u.op = a;
      break;
    }
    case 3: u.op = RemoveUpdate{"mug_3"}; break;
    case 4: u.op = ReparentUpdate{"mug_2", "tray_1",
                                  rng() % 2 ? KeepPose::kWorld
                                            : KeepPose::kRelative};
      break;
    case 5: u.op = AddRelationUpdate{AnyRelation(rng)}; break;
    default: u.op = RemoveRelationUpdate{"spec_7"}; break;
  }
  if (rng() % 2) u.t = std::abs(AnyNumber(rng));
  return u;
}

void ExpectSameUpdates(const UpdateBatch& want, const UpdateBatch& got) {
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) {
    EXPECT_TRUE(got.updates[i].op == want.updates[i].op) << "update " << i;
    EXPECT_EQ(got.updates[i].t, want.updates[i].t) << "update " << i;
  }
}

TEST(WriteUpdateLines, RandomBatchesReadBackAsTheSameBatch) {
  std::mt19937_64 rng(7);
  int kinds_seen = 0;
  for (int trial = 0; trial < 500; ++trial) {
    UpdateBatch batch;
    const int n = static_cast<int>(rng() % 5);
    for (int i = 0; i < n; ++i) batch.updates.push_back(AnyUpdate(rng));
    for (const Update& u : batch.updates) kinds_seen |= 1 << u.op.index();
    const std::string text = WriteUpdateLines(batch);
    auto parsed = ParseUpdateStream(text);
    ASSERT_TRUE(parsed.has_value()) << text;
    if (batch.empty()) {
      // One empty batch, or none: both apply nothing.
      ASSERT_LE(parsed->size(), 1u) << text;
      if (!parsed->empty()) {
        EXPECT_TRUE((*parsed)[0].empty());
      }
      continue;
    }
    ASSERT_EQ(parsed->size(), 1u) << text;
    ExpectSameUpdates(batch, (*parsed)[0]);
    // The lines of one batch also read back through a kCommit reader.
    UpdateStreamReader reader(BatchGrouping::kCommit);
    std::istringstream lines(text);
    std::string line;
    int closed = 0;
    while (std::getline(lines, line)) {
      auto r = reader.ReadLine(line);
      ASSERT_TRUE(r.has_value()) << line;
      if (r->has_value()) {
        ++closed;
        ExpectSameUpdates(batch, **r);
      }
    }
    EXPECT_EQ(closed, 1);
  }
  EXPECT_EQ(kinds_seen, (1 << 7) - 1);  // every kind was written
}

TEST(WriteUpdateLines, EachLineIsOneObjectAndOnlyTheLastCommits) {
  UpdateBatch batch;
  batch.Pose("mug_1", Transform::Identity())
      .Remove("mug_2")
      .Joints("chair_1", {{"swivel", 0.5}});
  const std::string text = WriteUpdateLines(batch);
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n');
  std::istringstream lines(text);
  std::string line;
  std::vector<nlohmann::json> objects;
  while (std::getline(lines, line)) objects.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(objects.size(), 3u);
  for (size_t i = 0; i < objects.size(); ++i) {
    ASSERT_TRUE(objects[i].is_object());
    EXPECT_EQ(objects[i].contains("commit"), i == 2) << objects[i].dump();
  }
  EXPECT_EQ(objects[1]["remove"], "mug_2");
  EXPECT_EQ(WriteUpdateLines(UpdateBatch()), "{\"commit\": true}\n");
}

TEST(WriteUpdateLines, RecordedStreamsSurviveAWriteAndARead) {
  for (const char* name : {"/examples/office/carry_mug.jsonl",
                           "/tests/dds/office_stream.jsonl"}) {
    std::ifstream in(std::string(SEMAP_SOURCE_DIR) + name);
    ASSERT_TRUE(in) << name;
    std::stringstream text;
    text << in.rdbuf();
    auto batches = ParseUpdateStream(text.str());
    ASSERT_TRUE(batches.has_value()) << name;
    ASSERT_GT(batches->size(), 1u) << name;
    std::string written;
    for (const UpdateBatch& b : *batches) written += WriteUpdateLines(b);
    auto again = ParseUpdateStream(written);
    ASSERT_TRUE(again.has_value()) << name;
    ASSERT_EQ(again->size(), batches->size()) << name;
    for (size_t i = 0; i < batches->size(); ++i) {
      ExpectSameUpdates((*batches)[i], (*again)[i]);
    }
  }
}

}  // namespace
}  // namespace semap::incremental
