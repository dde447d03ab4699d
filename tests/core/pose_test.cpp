// SPDX-License-Identifier: Apache-2.0
// Tests for transform construction and validation.
#include "core/common/pose.h"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace semap {
namespace {

TEST(Pose, RpyRoundTripsThroughRotation) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  std::uniform_real_distribution<double> pitch(-1.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    const double r = angle(rng), p = pitch(rng), y = angle(rng);
    const Mat3 R = RotationFromRpy(r, p, y);
    const auto rpy = RpyFromRotation(R);
    EXPECT_TRUE(R.isApprox(RotationFromRpy(rpy[0], rpy[1], rpy[2]), 1e-9));
  }
}

TEST(Pose, RpyFollowsUrdfConvention) {
  // Yaw of 90 degrees maps x forward to y left.
  const Mat3 R = RotationFromRpy(0, 0, M_PI / 2);
  EXPECT_TRUE((R * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-12));
  // Roll is applied first, then pitch, then yaw (fixed axes).
  const Mat3 R2 = RotationFromRpy(M_PI / 2, 0, M_PI / 2);
  EXPECT_TRUE((R2 * Vec3::UnitY()).isApprox(Vec3::UnitZ(), 1e-12));
}

TEST(Pose, QuaternionIsNormalised) {
  auto q = NormalizeQuaternion({0, 0, 0, 1.05}, "here");
  ASSERT_TRUE(q.has_value());
  EXPECT_NEAR(q->norm(), 1.0, 1e-12);
}

TEST(Pose, QuaternionFarFromUnitIsRejectedWithItsNorm) {
  auto q = NormalizeQuaternion({0, 0, 0, 0.42}, "update line 41");
  ASSERT_FALSE(q.has_value());
  EXPECT_EQ(q.errors()[0].code, ErrorCode::kBadQuaternion);
  EXPECT_NE(q.errors()[0].ToString().find("0.42"), std::string::npos);
  EXPECT_NE(q.errors()[0].ToString().find("update line 41"), std::string::npos);
}

TEST(Pose, NanIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto q = NormalizeQuaternion({0, nan, 0, 1}, "x");
  ASSERT_FALSE(q.has_value());
  EXPECT_EQ(q.errors()[0].code, ErrorCode::kNotANumber);
  const double v[3] = {1, std::numeric_limits<double>::infinity(), 0};
  EXPECT_FALSE(CheckFinite(v, 3, "x").has_value());
}

TEST(Pose, ValidTransformDetectsShear) {
  Transform X = MakeTransformRpy(Vec3(1, 2, 3), {0.1, 0.2, 0.3});
  EXPECT_TRUE(IsValidTransform(X));
  X.linear()(0, 1) += 0.5;
  EXPECT_FALSE(IsValidTransform(X));
}

}  // namespace
}  // namespace semap
