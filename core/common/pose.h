// SPDX-License-Identifier: Apache-2.0
// Rigid transforms and their construction from the external forms (xyz plus
// roll-pitch-yaw as URDF defines it, or xyz plus quaternion [x,y,z,w]), with
// the validation every input path shares: finite values, normalisable
// quaternions.
#pragma once

#include <array>
#include <string>

#include <Eigen/Geometry>

#include "core/common/error.h"

namespace semap {

/** A rigid transform; X_AB maps points in B to points in A. */
using Transform = Eigen::Isometry3d;
using Vec3 = Eigen::Vector3d;
using Vec2 = Eigen::Vector2d;
using Mat3 = Eigen::Matrix3d;

/** Quaternions whose norm is below this cannot be normalised. */
inline constexpr double kMinQuaternionNorm = 1e-6;
/** Quaternions farther than this from unit norm are rejected. */
inline constexpr double kMaxQuaternionNormError = 0.1;

/** R = Rz(yaw) * Ry(pitch) * Rx(roll), as URDF and ROS define rpy. */
Mat3 RotationFromRpy(double roll, double pitch, double yaw);
/** Inverse of RotationFromRpy (pitch in [-pi/2, pi/2]). */
std::array<double, 3> RpyFromRotation(const Mat3& R);

Transform MakeTransform(const Vec3& xyz, const Mat3& R);
Transform MakeTransformRpy(const Vec3& xyz, const std::array<double, 3>& rpy);

/**
 * Validates and normalises a quaternion given as [x, y, z, w].
 * @returns the unit quaternion, or kNotANumber / kBadQuaternion (the message
 * gives the norm) when it is not finite or its norm is too far from 1.
 */
Expected<Eigen::Quaterniond> NormalizeQuaternion(
    const std::array<double, 4>& xyzw, const std::string& location);

/** kNotANumber naming the location when any value is not finite. */
Expected<void> CheckFinite(const double* values, int n,
                           const std::string& location);

/** True when the rotation part is orthonormal and everything is finite. */
bool IsValidTransform(const Transform& X);

/**
 * The largest coordinate magnitude (metres) of a position, a translation or
 * a shape vertex that semap accepts: far beyond any map (the Earth's radius
 * is 6.4e6 m), and far below where the exact geometry kernels' products of
 * coordinates overflow a double. Inputs beyond it are refused (kTooLarge).
 */
inline constexpr double kMaxCoordinate = 1e9;

/** Whether every coordinate of p lies within +-kMaxCoordinate. */
inline bool WithinCoordinateLimit(const Vec3& p) {
  return (p.array().abs() <= kMaxCoordinate).all();
}

}  // namespace semap
