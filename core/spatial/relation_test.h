// SPDX-License-Identifier: Apache-2.0
// The catalogue of spatial tests (DESIGN section 3) behind one call:
// Evaluate(kind, params, subject, object) says whether the relation holds
// and, where the test measures something, the value (the distance for metric
// tests, the vertical gap for `on`) or the label (qualitative calculi). The
// directional tests and `on` live here; metric and topological tests
// delegate to metric.h and topology.h.
#pragma once

#include <optional>
#include <string>

#include "core/spatial/operand.h"
#include "core/spatial/topology.h"

namespace semap {

enum class TestKind {
  kMinDistance,       // holds always (value = distance); with range: <= range
  kMaxDistance,       // holds always (value = max distance)
  kWithinRange,       // min distance <= range
  kFullyWithinRange,  // max distance <= range
  kShortestLine,      // holds always (value = length)
  kInside,
  kContains,
  kIntersects,
  kTouches,
  kEquals,
  kInFrontOf,
  kBehind,
  kLeftOf,
  kRightOf,
  kAbove,
  kBelow,
  kOn,
  kIn,
  kRcc8,
  kRcc5,
  kCardinal,
  kRectangle,
};

const char* ToString(TestKind kind);
std::optional<TestKind> ParseTestKind(const std::string& name);
/** Tests whose value is a distance. */
bool IsMetric(TestKind kind);
/** Tests whose outcome is a label (rcc8, rcc5, cardinal, rectangle). */
bool IsCalculus(TestKind kind);

/** `model` of the directional tests. */
enum class DirectionModel { kProjection, kHalfSpace };
/** `frame` of the directional tests: the object's own axes or the world's. */
enum class FrameMode { kIntrinsic, kExtrinsic };

/** `strict`, `relaxed`; `projection`, `halfspace`; `intrinsic`, `extrinsic`. */
const char* ToString(Mode mode);
const char* ToString(DirectionModel model);
const char* ToString(FrameMode frame);

/** Default vertical gap of `on` (metres). */
inline constexpr double kDefaultOnGap = 0.02;

struct TestParams {
  std::optional<double> range;  // within_range, fully_within_range
  double gap = kDefaultOnGap;   // on
  Mode mode = Mode::kStrict;    // topological and directional
  DirectionModel model = DirectionModel::kProjection;
  double scale = 1.0;           // directional extrusion
  FrameMode frame = FrameMode::kIntrinsic;
};

struct TestOutcome {
  bool holds = false;
  std::optional<double> value;  // distance or gap
  std::string label;            // calculi only
};

/**
 * Runs one test on one ordered pair (subject, object).
 * @throws Error kBadValue for a missing required parameter (range), a 2D
 * operand with above/below, mixed 2D/3D operands, or a calculus on a kind it
 * is not defined for.
 */
TestOutcome Evaluate(TestKind kind, const TestParams& params,
                     const Operand& subject, const Operand& object);

}  // namespace semap
