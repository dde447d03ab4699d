// SPDX-License-Identifier: Apache-2.0
// Error codes, messages and the abort path for SEMAP_DEMAND.
#include "core/common/error.h"

#include <cstdio>

namespace semap {

const char* ToString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kParse: return "parse";
    case ErrorCode::kMissingField: return "missing_field";
    case ErrorCode::kBadValue: return "bad_value";
    case ErrorCode::kNotANumber: return "not_a_number";
    case ErrorCode::kBadQuaternion: return "bad_quaternion";
    case ErrorCode::kUnknownFrame: return "unknown_frame";
    case ErrorCode::kUnknownModel: return "unknown_model";
    case ErrorCode::kUnknownInstance: return "unknown_instance";
    case ErrorCode::kUnknownJoint: return "unknown_joint";
    case ErrorCode::kUnknownLink: return "unknown_link";
    case ErrorCode::kUnknownClass: return "unknown_class";
    case ErrorCode::kUnknownRelation: return "unknown_relation";
    case ErrorCode::kDuplicateName: return "duplicate_name";
    case ErrorCode::kCycle: return "cycle";
    case ErrorCode::kFileNotFound: return "file_not_found";
    case ErrorCode::kBadMesh: return "bad_mesh";
    case ErrorCode::kTooLarge: return "too_large";
    case ErrorCode::kUnsupported: return "unsupported";
    case ErrorCode::kInvalidState: return "invalid_state";
  }
  return "unknown";
}

std::string ErrorInfo::ToString() const {
  if (location.empty()) return message;
  return location + ": " + message;
}

Error::Error(ErrorInfo info)
    : std::runtime_error(info.ToString()), info_(std::move(info)) {}

Error::Error(ErrorCode code, std::string location, std::string message)
    : Error(ErrorInfo{code, std::move(location), std::move(message)}) {}

namespace internal {
void DemandFailed(const char* condition, const char* file, int line) {
  std::fprintf(stderr, "semap: internal check failed: %s at %s:%d\n",
               condition, file, line);
  std::abort();
}
}  // namespace internal

}  // namespace semap
