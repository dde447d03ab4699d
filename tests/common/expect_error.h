// SPDX-License-Identifier: Apache-2.0
// Error checks shared by the test executables: a call that must throw
// semap::Error, or an Expected that must hold errors, with a given code, a
// location that contains a text and a message that matches a regex (the
// three parts CONVENTIONS asks error tests to check).
#pragma once

#include <functional>
#include <regex>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "core/common/error.h"

namespace semap::test {

/** `text` as a regex that matches it literally (for message patterns). */
inline std::string Literal(std::string_view text) {
  static const std::string kSpecial = R"(\^$.|?*+()[]{})";
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (kSpecial.find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

/**
 * Success when `error` has `code`, its location contains `location` and its
 * message contains a match of the ECMAScript regex `message_regex` (an empty
 * `location` or `message_regex` matches anything); otherwise a failure that
 * prints the whole error.
 */
inline ::testing::AssertionResult ErrorMatches(const ErrorInfo& error,
                                               ErrorCode code,
                                               std::string_view location,
                                               std::string_view message_regex) {
  std::string wrong;
  if (error.code != code) {
    wrong += std::string(" code ") + ToString(error.code) + " is not " +
             ToString(code) + ";";
  }
  if (error.location.find(location) == std::string::npos) {
    wrong += " location does not contain \"" + std::string(location) + "\";";
  }
  if (!std::regex_search(error.message,
                         std::regex(std::string(message_regex)))) {
    wrong += " message does not match /" + std::string(message_regex) + "/;";
  }
  if (wrong.empty()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "error {" << ToString(error.code) << ", location \""
         << error.location << "\", message \"" << error.message
         << "\"}:" << wrong;
}

/** Runs `fn` and returns the Error it throws; a test failure when it throws
 * none (the result is then an Error with an empty message). */
inline Error CatchError(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "expected a semap::Error, nothing was thrown";
  return Error(ErrorCode::kInvalidState, "", "");
}

/** Expects `fn` to throw an Error matching (code, location, message_regex)
 * as ErrorMatches says; returns it for further checks (an Error with an
 * empty message when nothing was thrown). */
inline Error ExpectError(const std::function<void()>& fn, ErrorCode code,
                         std::string_view location,
                         std::string_view message_regex) {
  try {
    fn();
  } catch (const Error& e) {
    EXPECT_TRUE(ErrorMatches(e.info(), code, location, message_regex));
    return e;
  }
  ADD_FAILURE() << "expected a semap::Error " << ToString(code)
                << ", nothing was thrown";
  return Error(ErrorCode::kInvalidState, "", "");
}

/** Expects `result` to hold errors, the first matching (code, location,
 * message_regex) as ErrorMatches says. */
template <class T>
void ExpectError(const Expected<T>& result, ErrorCode code,
                 std::string_view location, std::string_view message_regex) {
  if (result.has_value()) {
    ADD_FAILURE() << "expected errors, got a value";
    return;
  }
  ASSERT_FALSE(result.errors().empty());
  EXPECT_TRUE(
      ErrorMatches(result.errors().front(), code, location, message_regex));
}

}  // namespace semap::test
