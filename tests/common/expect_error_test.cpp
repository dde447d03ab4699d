// SPDX-License-Identifier: Apache-2.0
// Tests of the shared error checks: each part (code, location, message)
// that does not match fails the check, as does a call that throws nothing
// or an Expected that holds a value.
#include "tests/common/expect_error.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

namespace semap::test {
namespace {

void Throw() {
  throw Error(ErrorCode::kUnknownFrame, "office.yaml:12, frame \"desk9\"",
              "frame \"desk9\" (x 1.5) is unknown");
}

TEST(ExpectError, PassesWhenCodeLocationAndMessageMatch) {
  const Error e = ExpectError(Throw, ErrorCode::kUnknownFrame, "office.yaml:12",
                              Literal("(x 1.5)") + " is unknown$");
  EXPECT_EQ(e.code(), ErrorCode::kUnknownFrame);
  ExpectError(Throw, ErrorCode::kUnknownFrame, "", "");
  const Expected<int> bad(ErrorInfo{ErrorCode::kBadValue, "update 3", "x"});
  ExpectError(bad, ErrorCode::kBadValue, "update 3", "^x$");
}

TEST(ExpectError, FailsOnEachPartThatDiffers) {
  EXPECT_NONFATAL_FAILURE(ExpectError(Throw, ErrorCode::kCycle, "", ""),
                          "code unknown_frame is not cycle");
  EXPECT_NONFATAL_FAILURE(
      ExpectError(Throw, ErrorCode::kUnknownFrame, "scene.yaml", ""),
      "location does not contain \"scene.yaml\"");
  // The location is not searched for the message, nor the message for the
  // location.
  EXPECT_NONFATAL_FAILURE(
      ExpectError(Throw, ErrorCode::kUnknownFrame, "", "office"),
      "message does not match /office/");
  EXPECT_NONFATAL_FAILURE(
      ExpectError(Throw, ErrorCode::kUnknownFrame, "is unknown", ""),
      "location does not contain");
}

TEST(ExpectError, FailsWhenNothingIsThrownOrAValueIsHeld) {
  EXPECT_NONFATAL_FAILURE(ExpectError([] {}, ErrorCode::kBadValue, "", ""),
                          "nothing was thrown");
  EXPECT_NONFATAL_FAILURE(
      ExpectError(Expected<int>(3), ErrorCode::kBadValue, "", ""),
      "expected errors, got a value");
}

TEST(Literal, EscapesRegexCharacters) {
  const std::string text = R"(a.b*c+d?e(f)g[h]i{j}k|l^m$n\o)";
  EXPECT_TRUE(std::regex_search("x" + text + "y", std::regex(Literal(text))));
  EXPECT_FALSE(std::regex_search("aXb", std::regex(Literal("a.b"))));
}

}  // namespace
}  // namespace semap::test
