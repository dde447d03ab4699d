// SPDX-License-Identifier: Apache-2.0
// Tests for Error, Expected and typed ids.
#include "core/common/error.h"

#include <unordered_set>

#include <gtest/gtest.h>

#include "core/common/id.h"

namespace semap {
namespace {

TEST(Error, MessageNamesLocationAndReason) {
  Error e(ErrorCode::kUnknownFrame, "office.yaml:12", "frame \"desk9\" is unknown");
  EXPECT_STREQ(e.what(), "office.yaml:12: frame \"desk9\" is unknown");
  EXPECT_EQ(e.code(), ErrorCode::kUnknownFrame);
  EXPECT_STREQ(ToString(e.code()), "unknown_frame");
}

TEST(Expected, HoldsValueOrErrors) {
  Expected<int> ok(3);
  ASSERT_TRUE(ok);
  EXPECT_EQ(*ok, 3);
  Expected<int> bad(ErrorInfo{ErrorCode::kBadValue, "a", "b"});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.errors().size(), 1u);
  EXPECT_THROW(bad.value(), Error);
}

TEST(Id, InvalidByDefaultDistinctAndHashable) {
  FrameId none;
  EXPECT_FALSE(none.is_valid());
  const FrameId a = FrameId::FromIndex(1, 0), b = FrameId::FromIndex(1, 1);
  EXPECT_NE(a, b);  // same slot, newer generation
  std::unordered_set<FrameId> set{a, b, a};
  EXPECT_EQ(set.size(), 2u);
}

}  // namespace
}  // namespace semap
