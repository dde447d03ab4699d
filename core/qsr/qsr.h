// SPDX-License-Identifier: Apache-2.0
// Qualitative spatial calculi for downstream reasoners (DESIGN section 3):
// RCC8 and its coarsenings RCC5/4/3/2, cardinal directions and the rectangle
// algebra on axis-aligned 2D boxes, with exactly QSRlib's definitions,
// labels and quantisation factor (the answers match QSRlib's own test data,
// see docs/qsr.md); and the semap extensions RCC8/RCC5 on 3D axis-aligned
// boxes, the block algebra (rectangle algebra in 3D) and RCC8/RCC5 on convex
// polygons (footprint hulls), decided with exact orientation predicates.
// Everything here is a pure function of its inputs; only the standard
// library and Eigen are used.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/common/error.h"
#include "core/common/pose.h"

namespace semap {

// ---------------------------------------------------------------------------
// Relation labels
// ---------------------------------------------------------------------------

/**
 * Region Connection Calculus, 8 base relations. "A R B" reads with A, the
 * first argument, as the subject: kTpp means A is a tangential proper part
 * of B. ToString gives QSRlib's labels: dc, ec, po, tpp, ntpp, tppi, ntppi,
 * eq.
 */
enum class Rcc8 { kDc, kEc, kPo, kTpp, kNtpp, kTppi, kNtppi, kEq };

/** RCC5: dr (discrete: dc or ec), po, pp, ppi, eq. */
enum class Rcc5 { kDr, kPo, kPp, kPpi, kEq };

/**
 * QSRlib's RCC4: dc, po (ec or po), pp (tpp, ntpp and, as QSRlib chooses,
 * eq), ppi.
 */
enum class Rcc4 { kDc, kPo, kPp, kPpi };

/** QSRlib's RCC3: dc, po (ec or po), o (any part-of relation or eq). */
enum class Rcc3 { kDc, kPo, kO };

/** RCC2: dc, c (connected: anything but dc). */
enum class Rcc2 { kDc, kC };

/**
 * Cardinal direction of the first object as seen from the second, +y north
 * and +x east: n, ne, e, se, s, sw, w, nw, and eq when the centres coincide.
 */
enum class CardinalDirection { kN, kNe, kE, kSe, kS, kSw, kW, kNw, kEq };

/**
 * Allen's 13 interval relations, first interval as subject, with QSRlib's
 * labels: < > m mi o oi s si d di f fi =.
 */
enum class AllenRelation {
  kBefore,        // <
  kAfter,         // >
  kMeets,         // m
  kMetBy,         // mi
  kOverlaps,      // o
  kOverlappedBy,  // oi
  kStarts,        // s
  kStartedBy,     // si
  kDuring,        // d
  kContains,      // di
  kFinishes,      // f
  kFinishedBy,    // fi
  kEquals,        // =
};

/** Rectangle algebra: one Allen relation per axis; written "x,y". */
struct RectangleRelation {
  AllenRelation x = AllenRelation::kEquals;
  AllenRelation y = AllenRelation::kEquals;
  bool operator==(const RectangleRelation&) const = default;
};

/** Block algebra (rectangle algebra in 3D, as QSRlib's 3D `ra`): "x,y,z". */
struct BlockRelation {
  AllenRelation x = AllenRelation::kEquals;
  AllenRelation y = AllenRelation::kEquals;
  AllenRelation z = AllenRelation::kEquals;
  bool operator==(const BlockRelation&) const = default;
};

/** QSRlib's label of each value (`tppi`, `ppi`, `nw`, `mi`, ...). */
const char* ToString(Rcc8 r);
const char* ToString(Rcc5 r);
const char* ToString(Rcc4 r);
const char* ToString(Rcc3 r);
const char* ToString(Rcc2 r);
const char* ToString(CardinalDirection d);
const char* ToString(AllenRelation r);
/** `"<x>,<y>"`, e.g. `mi,<`. */
std::string ToString(const RectangleRelation& r);
/** `"<x>,<y>,<z>"`. */
std::string ToString(const BlockRelation& r);

/** Inverse of ToString; std::nullopt for any other text (case matters). */
std::optional<Rcc8> ParseRcc8(std::string_view label);
std::optional<Rcc5> ParseRcc5(std::string_view label);
std::optional<Rcc4> ParseRcc4(std::string_view label);
std::optional<Rcc3> ParseRcc3(std::string_view label);
std::optional<Rcc2> ParseRcc2(std::string_view label);
std::optional<CardinalDirection> ParseCardinalDirection(std::string_view label);
std::optional<AllenRelation> ParseAllenRelation(std::string_view label);
/** Parses `"<x>,<y>"`. */
std::optional<RectangleRelation> ParseRectangleRelation(std::string_view label);

/** The coarsenings of RCC8 (the table in docs/qsr.md; RCC4 maps eq to pp). */
Rcc5 ToRcc5(Rcc8 r);
Rcc4 ToRcc4(Rcc8 r);
Rcc3 ToRcc3(Rcc8 r);
Rcc2 ToRcc2(Rcc8 r);

/**
 * The converse relation: R(A, B) gives Converse(R)(B, A). tpp <-> tppi,
 * ntpp <-> ntppi; dc, ec, po, eq are symmetric.
 */
Rcc8 Converse(Rcc8 r);
/** < <-> >, m <-> mi, o <-> oi, s <-> si, d <-> di, f <-> fi, = fixed. */
AllenRelation Converse(AllenRelation r);
/** n <-> s, ne <-> sw, e <-> w, se <-> nw, eq fixed. */
CardinalDirection Converse(CardinalDirection d);

// ---------------------------------------------------------------------------
// Geometry
// ---------------------------------------------------------------------------

/**
 * Closed axis-aligned rectangle [min.x(), max.x()] x [min.y(), max.y()].
 * A zero extent is allowed (a segment or a point, as QSRlib's boxes of
 * objects without a size). @pre min <= max on each axis, all finite.
 */
struct QsrBox2 {
  Vec2 min = Vec2::Zero();
  Vec2 max = Vec2::Zero();
};

/** Closed axis-aligned box, the 3D counterpart of QsrBox2. */
struct QsrBox3 {
  Vec3 min = Vec3::Zero();
  Vec3 max = Vec3::Zero();
};

/**
 * QSRlib's box of an object given by its centre and total sizes:
 * min = centre - size/2.0 and max = centre + size/2.0, evaluated in exactly
 * this floating-point form (corner + size would change answers).
 */
QsrBox2 QsrBoxFromCenterSize(const Vec2& center, const Vec2& size);
/** The 3D counterpart of QsrBoxFromCenterSize. */
QsrBox3 QsrBoxFromCenterSize(const Vec3& center, const Vec3& size);

/**
 * A convex polygon with positive area, counter-clockwise, without repeated
 * vertices (collinear vertices are kept). Build it with Make(), which
 * validates. Copyable and movable.
 */
class ConvexPolygon2 {
 public:
  ConvexPolygon2(const ConvexPolygon2&) = default;
  ConvexPolygon2& operator=(const ConvexPolygon2&) = default;
  ConvexPolygon2(ConvexPolygon2&&) = default;
  ConvexPolygon2& operator=(ConvexPolygon2&&) = default;

  /**
   * Validates and normalises a convex polygon.
   * @param points the vertices in boundary order, clockwise or
   *   counter-clockwise, without the closing repeat. Consecutive duplicates
   *   are dropped; collinear vertices on an edge are allowed.
   * @param location names the polygon in error messages.
   * @returns the polygon (counter-clockwise), or kNotANumber when a
   *   coordinate is not finite, kBadValue when fewer than 3 distinct
   *   vertices remain, the area is zero, or the boundary is not convex
   *   (a reflex vertex, a spike that doubles back, or a boundary that winds
   *   more than once); the message names the offending vertex index.
   */
  static Expected<ConvexPolygon2> Make(std::vector<Vec2> points,
                                       const std::string& location = "");

  /**
   * The rectangle of a box as a polygon.
   * @returns kBadValue when the box has zero extent on an axis.
   */
  static Expected<ConvexPolygon2> FromBox(const QsrBox2& box);

  /** Counter-clockwise vertices. */
  const std::vector<Vec2>& points() const { return points_; }
  int num_points() const { return static_cast<int>(points_.size()); }

 private:
  explicit ConvexPolygon2(std::vector<Vec2> points)
      : points_(std::move(points)) {}
  std::vector<Vec2> points_;
};

// ---------------------------------------------------------------------------
// RCC on boxes (QSRlib's definition)
// ---------------------------------------------------------------------------

/**
 * RCC8 of box A relative to box B, exactly as QSRlib's rcc8 computes it
 * (plain IEEE comparisons, no tolerance). The first rule that holds wins:
 *  1. eq: all coordinates equal.
 *  2. dc: on some axis the gap between A and B exceeds 2q
 *     (`a.min - q > b.max + q` or `a.max + q < b.min - q`).
 *  3. containment, tested exactly without q: A in B and some edge of A is
 *     within q of some edge of B on the same axis (each min or max of A
 *     against each min or max of B, `|.| <= q`) gives tpp, B in A likewise
 *     tppi, else ntpp / ntppi.
 *  4. ec: on some axis, `b.min - q` lies in `[a.max, a.max + q]` or
 *     `b.max + q` in `[a.min - q, a.min]`.
 *  5. po.
 * With q = 0 this is RCC8 on closed boxes: touching (an edge, a face or a
 * corner) is ec, never po; a contained box sharing an edge line is tpp.
 * With q > 0, gaps up to q count as po and gaps in [q, 2q] as ec (QSRlib's
 * quirk, kept so that its answers are reproduced).
 * @param q quantisation factor (QSRlib's `quantisation_factor`, default 0);
 *   expected >= 0, used as given in the formulas above.
 */
Rcc8 ComputeRcc8(const QsrBox2& a, const QsrBox2& b, double q = 0.0);
/** ToRcc5(ComputeRcc8(a, b, q)). */
Rcc5 ComputeRcc5(const QsrBox2& a, const QsrBox2& b, double q = 0.0);
/** ToRcc4(ComputeRcc8(a, b, q)). */
Rcc4 ComputeRcc4(const QsrBox2& a, const QsrBox2& b, double q = 0.0);
/** ToRcc3(ComputeRcc8(a, b, q)). */
Rcc3 ComputeRcc3(const QsrBox2& a, const QsrBox2& b, double q = 0.0);
/** ToRcc2(ComputeRcc8(a, b, q)). */
Rcc2 ComputeRcc2(const QsrBox2& a, const QsrBox2& b, double q = 0.0);

/**
 * RCC8 of 3D box A relative to B: the rules of the 2D ComputeRcc8 with z as
 * a third axis everywhere (eq: all six coordinates; dc: a gap on x, y or z;
 * tpp: contained and an edge within q on x, y or z; ec: the ec test on any
 * of the three axes). With q = 0 a box resting on the floor of a room box
 * is tpp; boxes sharing only a face, an edge or a corner are ec.
 */
Rcc8 ComputeRcc8(const QsrBox3& a, const QsrBox3& b, double q = 0.0);
/** ToRcc5(ComputeRcc8(a, b, q)) on 3D boxes. */
Rcc5 ComputeRcc5(const QsrBox3& a, const QsrBox3& b, double q = 0.0);

// ---------------------------------------------------------------------------
// RCC on convex polygons (exact)
// ---------------------------------------------------------------------------

/**
 * RCC8 of convex polygon A relative to B, both closed sets, decided with
 * exact orientation predicates (no tolerance, no rounding):
 *  - eq: A and B are the same point set (each contains the other).
 *  - dc: some edge line of A has every vertex of B strictly outside it, or
 *    some edge line of B has every vertex of A strictly outside it
 *    (separating-axis theorem; exact for convex polygons).
 *  - tpp / ntpp: every vertex of A lies in B (closed), and tpp when some
 *    vertex of A lies on B's boundary. tppi / ntppi: the same with A and B
 *    swapped.
 *  - ec: not dc, but some edge line has the other polygon's vertices all
 *    outside or on it (interiors disjoint, boundaries meet).
 *  - po: otherwise (the interiors overlap, neither contains the other).
 * The rules are applied in the order eq, dc, tpp, tppi, ntpp, ntppi, ec,
 * po. For rectangles the answer equals ComputeRcc8 on the boxes with q = 0.
 * There is no quantisation factor.
 */
Rcc8 ComputeRcc8(const ConvexPolygon2& a, const ConvexPolygon2& b);
/** ToRcc5(ComputeRcc8(a, b)) on convex polygons. */
Rcc5 ComputeRcc5(const ConvexPolygon2& a, const ConvexPolygon2& b);

// ---------------------------------------------------------------------------
// Cardinal direction and rectangle algebra (QSRlib's definition)
// ---------------------------------------------------------------------------

/**
 * Cardinal direction of point A as seen from point B (QSRlib's cardir on
 * centres). With d = b - a: eq when d is exactly zero; otherwise the
 * bearing theta = atan2(d.x, d.y) in degrees (the direction of B seen from
 * A, 0 = +y, growing towards +x) falls in a 45-degree sector, lower bound
 * included: s [-22.5, 22.5), sw [22.5, 67.5), w [67.5, 112.5),
 * nw [112.5, 157.5), n [157.5, 180] and (-180, -157.5), ne [-157.5, -112.5),
 * e [-112.5, -67.5), se [-67.5, -22.5). Computed as QSRlib does:
 * k = floor(((theta + 22.5) mod 360) / 45). Where rounding gives k = 8
 * (a bearing a hair below -22.5), QSRlib returns None; semap returns se,
 * the sector of the true bearing.
 */
CardinalDirection ComputeCardinalDirection(const Vec2& a, const Vec2& b);

/**
 * Cardinal direction of box A as seen from box B, on the centres
 * (min + max) / 2.0 as QSRlib computes them. QSRlib's cardir has no
 * quantisation factor.
 */
CardinalDirection ComputeCardinalDirection(const QsrBox2& a, const QsrBox2& b);

/**
 * Allen relation of closed interval [s1, e1] relative to [s2, e2], as
 * QSRlib decides it (exact comparisons, first match wins):
 * `e1 < s2` <, `e1 == s2` m, `s1 < s2 < e1 < e2` o, `s1 == s2 && e1 < e2` s,
 * `s2 < s1 && e1 < e2` (both strictly inside) d, `s2 < s1 < e2 && e1 == e2`
 * f, `s1 == s2 && e1 == e2` =; otherwise the converse of the relation of
 * the swapped pair. For points (s == e) two equal points give m, not =,
 * in both orders: the only case where swapping the intervals does not give
 * the converse.
 * @pre s1 <= e1, s2 <= e2, all finite (otherwise SEMAP_DEMAND may abort).
 */
AllenRelation ComputeAllenRelation(double s1, double e1, double s2, double e2);

/** QSRlib's ra: the Allen relation of the x intervals and of the y ones. */
RectangleRelation ComputeRectangleRelation(const QsrBox2& a, const QsrBox2& b);
/** QSRlib's 3D ra: Allen relations on x, y and z. */
BlockRelation ComputeBlockRelation(const QsrBox3& a, const QsrBox3& b);

// ---------------------------------------------------------------------------
// By name, as QSRlib requests and writes them
// ---------------------------------------------------------------------------

/** The box calculi, by QSRlib's unique ids. */
enum class QsrCalculus { kRcc2, kRcc3, kRcc4, kRcc5, kRcc8, kCardir, kRa };

/** `rcc2`, `rcc3`, `rcc4`, `rcc5`, `rcc8`, `cardir`, `ra`. */
const char* ToString(QsrCalculus c);
std::optional<QsrCalculus> ParseQsrCalculus(std::string_view name);

/**
 * The value of one calculus for box A relative to box B, as QSRlib writes
 * it (`tpp`, `ne`, `mi,<`).
 * @param q quantisation factor; used by the rcc calculi, ignored by cardir
 *   and ra (as in QSRlib).
 */
std::string ComputeQsrLabel(QsrCalculus c, const QsrBox2& a, const QsrBox2& b,
                            double q = 0.0);

namespace internal {
/**
 * Sign (+1, 0, -1) of the orientation of (a, b, c): +1 when c is left of
 * the directed line a->b. Exact for finite inputs whose products neither
 * overflow nor underflow (a floating-point filter, then an exact expansion
 * sum).
 */
int Orient2d(const Vec2& a, const Vec2& b, const Vec2& c);
}  // namespace internal

}  // namespace semap
