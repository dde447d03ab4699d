// SPDX-License-Identifier: Apache-2.0
// Errors for bad input: a code per failure kind, where it happened and a
// sentence naming what is wrong and the offending value. `Error` is thrown by
// failed construction or load; `Expected<T>` is returned by operations that
// validate input (batches, API arguments) and must leave state unchanged.
#pragma once

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace semap {

enum class ErrorCode {
  kParse,            // malformed file or document syntax
  kMissingField,     // a required field is absent
  kBadValue,         // a field has the wrong type or an out-of-range value
  kNotANumber,       // NaN or infinity where a finite number is required
  kBadQuaternion,    // quaternion that cannot be normalised
  kUnknownFrame,     // a frame name or id that does not exist
  kUnknownModel,     // a model name that does not exist
  kUnknownInstance,  // an instance name that does not exist
  kUnknownJoint,     // a joint name that does not exist
  kUnknownLink,      // a link name that does not exist
  kUnknownClass,     // a class name absent from the taxonomy
  kUnknownRelation,  // a relation (spec) name that does not exist
  kDuplicateName,    // a name defined twice
  kCycle,            // a parent chain that would loop
  kFileNotFound,     // a file that cannot be opened
  kBadMesh,          // empty, degenerate or unreadable mesh
  kTooLarge,         // a size beyond the configured limits
  kUnsupported,      // a valid construct that semap does not handle
  kInvalidState,     // an operation not allowed in the current state
};

const char* ToString(ErrorCode code);

/** One failure: what kind, where (file, element, line) and why. */
struct ErrorInfo {
  ErrorCode code = ErrorCode::kBadValue;
  std::string location;  // e.g. `office.yaml:41 instances[3].pose`
  std::string message;   // full sentence, includes the value

  /** `location: message` (or just the message when there is no location). */
  std::string ToString() const;
};

/** Thrown by failed construction or load; carries the same struct. */
class Error : public std::runtime_error {
 public:
  explicit Error(ErrorInfo info);
  Error(ErrorCode code, std::string location, std::string message);

  const ErrorInfo& info() const { return info_; }
  ErrorCode code() const { return info_.code; }

 private:
  ErrorInfo info_;
};

/** A value or the list of errors that prevented it. */
template <class T>
class Expected {
 public:
  Expected(T value) : state_(std::move(value)) {}
  Expected(ErrorInfo error) : state_(std::vector<ErrorInfo>{std::move(error)}) {}
  Expected(std::vector<ErrorInfo> errors) : state_(std::move(errors)) {}

  bool has_value() const { return state_.index() == 0; }
  explicit operator bool() const { return has_value(); }

  const T& value() const& {
    if (!has_value()) throw Error(errors().front());
    return std::get<0>(state_);
  }
  T& value() & {
    if (!has_value()) throw Error(errors().front());
    return std::get<0>(state_);
  }
  const T& operator*() const& { return value(); }
  const T* operator->() const { return &value(); }

  const std::vector<ErrorInfo>& errors() const { return std::get<1>(state_); }

 private:
  std::variant<T, std::vector<ErrorInfo>> state_;
};

/** Expected<void>. */
template <>
class Expected<void> {
 public:
  Expected() = default;
  Expected(ErrorInfo error) : errors_{std::move(error)} {}
  Expected(std::vector<ErrorInfo> errors) : errors_(std::move(errors)) {}
  bool has_value() const { return errors_.empty(); }
  explicit operator bool() const { return has_value(); }
  const std::vector<ErrorInfo>& errors() const { return errors_; }

 private:
  std::vector<ErrorInfo> errors_;
};

namespace internal {
[[noreturn]] void DemandFailed(const char* condition, const char* file,
                               int line);
}  // namespace internal

}  // namespace semap

/** Aborts with the condition, file and line: a bug in semap, not bad input. */
#define SEMAP_DEMAND(cond)                                         \
  do {                                                             \
    if (!(cond)) ::semap::internal::DemandFailed(#cond, __FILE__, __LINE__); \
  } while (0)

#ifdef NDEBUG
#define SEMAP_ASSERT(cond) \
  do {                     \
  } while (0)
#else
#define SEMAP_ASSERT(cond) SEMAP_DEMAND(cond)
#endif
