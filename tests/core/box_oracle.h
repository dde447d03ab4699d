// SPDX-License-Identifier: Apache-2.0
// An oracle for the directional tests, `on`, RCC8 and the cardinal
// direction on boxes, written from their definitions (DESIGN section 3,
// docs/qsr.md, the region definitions documented with ProjectionBox and
// HalfSpaceBox) and sharing no code with core/spatial or core/qsr. Exact
// part: closed axis-aligned boxes whose body frame is an axis permutation,
// compared exactly (coordinates on a dyadic grid). Random part: boxes yawed
// about z (prisms over convex polygons), decided with a margin; a case
// inside the margin is undecided and skipped.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace semap::oracle {

using P3 = std::array<double, 3>;

/** A closed axis-aligned box; lo == hi on an axis is flat (a point when on
 * every axis). */
struct Box {
  P3 lo{};
  P3 hi{};
};

/** A rotation taking every axis onto an axis: body axis i points along
 * world axis `axis[i]`, with sign `sign[i]`. */
struct AxisTurn {
  std::array<int, 3> axis{0, 1, 2};
  std::array<int, 3> sign{1, 1, 1};
};

/** front (+x), behind (-x), left (+y), right (-y), above (+z), below (-z)
 * of the reference box's own axes. */
enum class Dir { kFront, kBehind, kLeft, kRight, kAbove, kBelow };

struct DirParams {
  bool halfspace = false;  // model: projection or halfspace
  bool strict = true;      // mode: inside the region, or meeting it
  double scale = 1.0;
  bool extrinsic = false;  // frame: world axes instead of the object's
};

/** A posed object: its box in its own frame and the pose body -> world. */
struct PosedBox {
  Box body;
  AxisTurn turn;
  P3 origin{};  // world position of the body frame's origin
};

/** The object's box in world coordinates. */
Box WorldBox(const PosedBox& object);

/** The directional region (projection or half-space box) of the object,
 * in world coordinates. */
Box DirectionalRegion(const PosedBox& object, Dir d, const DirParams& p);

/**
 * Whether the subject box lies in the region: strict = inside with the
 * DE-9IM rule (contained, and the relative interiors meet: a point or a
 * flat box on the region's boundary is not inside), relaxed = the closed
 * sets meet. `dims` 2 compares the footprints (x, y) only.
 */
bool InRegion(const Box& subject, const Box& region, bool strict, int dims);

/** The dimension of the common part of two closed boxes that meet (dims
 * minus the axes on which they only touch); -1 when they do not meet. */
int ContactDimension(const Box& a, const Box& b, int dims);

/** A directional test on a subject box (a point for position kinds). */
bool Directional(const Box& subject, const PosedBox& object, Dir d,
                 const DirParams& p, int dims);

struct OnAnswer {
  bool holds = false;
  double gap = 0.0;  // subject bottom - object top, along the object's up
};

/**
 * `on` in the object's own frame: when its up axis is world up, strictly
 * inside the prism above the object's top face (the projection of `above`
 * made tall enough for the subject) with the gap at most `max_gap`; an
 * object turned over (its up axis sideways or down) carries nothing. The
 * gap is measured along the object's up axis on `body`, the subject's body
 * box, whatever the kind. With `literal`, the projection keeps the height
 * `scale` times the object's (DESIGN's text read word for word).
 */
OnAnswer On(const Box& subject, const Box& body, const PosedBox& object,
            double max_gap, double scale, bool literal);

/** RCC8 of closed boxes (dims 2: footprints), QSRlib labels. */
std::string Rcc8(const Box& a, const Box& b, int dims);
/** RCC5 from RCC8. */
std::string Rcc5(const std::string& rcc8);
/** Cardinal direction of a's footprint centre as seen from b's. */
std::string Cardinal(const Box& a, const Box& b);

// ---- Yawed boxes (random part) -------------------------------------------

struct V2 {
  double x = 0.0;
  double y = 0.0;
};

/** A convex polygon (counter-clockwise, or one point) times [zlo, zhi]. */
struct Prism {
  std::vector<V2> xy;
  double zlo = 0.0;
  double zhi = 0.0;
  bool planar = false;  // a footprint: z is ignored
};

/** The box of half extents `half` centred at `center`, yawed by `yaw`. */
Prism YawedBox(const P3& center, const P3& half, double yaw);
/** The axis-aligned box around a prism. */
Box Bounds(const Prism& p);
/** The prism in a frame turned by -yaw about `pivot` (into a yawed
 * object's own axes). */
Prism ToFrame(const Prism& p, const P3& pivot, double yaw);
Prism FromBox(const Box& b);

/** Closed sets meet; nullopt within `margin` of the decision. */
std::optional<bool> Meet(const Prism& a, const Prism& b, double margin);
/** a lies in b (solids: a's vertices in closed b); nullopt within margin. */
std::optional<bool> Inside(const Prism& a, const Prism& b, double margin);
/** RCC8 in general position (dc, po, ntpp, ntppi); nullopt near a
 * boundary case. */
std::optional<std::string> Rcc8General(const Prism& a, const Prism& b,
                                       double margin);
/** Cardinal of a as seen from b by centres; nullopt near a sector edge. */
std::optional<std::string> CardinalGeneral(const Box& a, const Box& b,
                                           double margin);

}  // namespace semap::oracle
