// SPDX-License-Identifier: Apache-2.0
// Transform construction and validation.
#include "core/common/pose.h"

#include <cmath>
#include <sstream>

namespace semap {

Mat3 RotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) *
          Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX()))
      .toRotationMatrix();
}

std::array<double, 3> RpyFromRotation(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  double roll, yaw;
  if (std::abs(std::cos(pitch)) > 1e-9) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: put everything into yaw.
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return {roll, pitch, yaw};
}

Transform MakeTransform(const Vec3& xyz, const Mat3& R) {
  Transform X = Transform::Identity();
  X.linear() = R;
  X.translation() = xyz;
  return X;
}

Transform MakeTransformRpy(const Vec3& xyz, const std::array<double, 3>& rpy) {
  return MakeTransform(xyz, RotationFromRpy(rpy[0], rpy[1], rpy[2]));
}

Expected<void> CheckFinite(const double* values, int n,
                           const std::string& location) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) {
      std::ostringstream os;
      os << "component " << i << " is " << values[i]
         << "; a finite number is required";
      return ErrorInfo{ErrorCode::kNotANumber, location, os.str()};
    }
  }
  return {};
}

Expected<Eigen::Quaterniond> NormalizeQuaternion(
    const std::array<double, 4>& xyzw, const std::string& location) {
  if (auto finite = CheckFinite(xyzw.data(), 4, location); !finite) {
    return finite.errors();
  }
  const double norm = std::sqrt(xyzw[0] * xyzw[0] + xyzw[1] * xyzw[1] +
                                xyzw[2] * xyzw[2] + xyzw[3] * xyzw[3]);
  if (norm < kMinQuaternionNorm ||
      std::abs(norm - 1.0) > kMaxQuaternionNormError) {
    std::ostringstream os;
    os << "quaternion norm " << norm << " cannot be normalised (accepted: 1 +- "
       << kMaxQuaternionNormError << ")";
    return ErrorInfo{ErrorCode::kBadQuaternion, location, os.str()};
  }
  Eigen::Quaterniond q(xyzw[3], xyzw[0], xyzw[1], xyzw[2]);
  q.normalize();
  return q;
}

bool IsValidTransform(const Transform& X) {
  if (!X.matrix().allFinite()) return false;
  const Mat3 R = X.linear();
  return (R * R.transpose() - Mat3::Identity()).norm() < 1e-6 &&
         R.determinant() > 0;
}

}  // namespace semap
