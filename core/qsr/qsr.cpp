// SPDX-License-Identifier: Apache-2.0
// The qualitative calculi of qsr.h. The box rules are written in exactly the
// floating-point form QSRlib evaluates (same operations, same order), so the
// answers match its recorded outputs bit for bit; the polygon rules use an
// exact orientation predicate (a floating-point filter backed by an exact
// expansion sum in the style of Shewchuk's robust predicates).
#include "core/qsr/qsr.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

namespace semap {
namespace {

// ---------------------------------------------------------------------------
// Labels
// ---------------------------------------------------------------------------

constexpr std::array<const char*, 8> kRcc8Labels = {
    "dc", "ec", "po", "tpp", "ntpp", "tppi", "ntppi", "eq"};
constexpr std::array<const char*, 5> kRcc5Labels = {"dr", "po", "pp", "ppi",
                                                    "eq"};
constexpr std::array<const char*, 4> kRcc4Labels = {"dc", "po", "pp", "ppi"};
constexpr std::array<const char*, 3> kRcc3Labels = {"dc", "po", "o"};
constexpr std::array<const char*, 2> kRcc2Labels = {"dc", "c"};
constexpr std::array<const char*, 9> kCardinalLabels = {
    "n", "ne", "e", "se", "s", "sw", "w", "nw", "eq"};
constexpr std::array<const char*, 13> kAllenLabels = {
    "<", ">", "m", "mi", "o", "oi", "s", "si", "d", "di", "f", "fi", "="};
constexpr std::array<const char*, 7> kCalculusNames = {
    "rcc2", "rcc3", "rcc4", "rcc5", "rcc8", "cardir", "ra"};

template <class Enum, std::size_t N>
std::optional<Enum> ParseLabel(const std::array<const char*, N>& labels,
                               std::string_view label) {
  for (std::size_t i = 0; i < N; ++i) {
    if (label == labels[i]) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

template <class Enum, std::size_t N>
const char* Label(const std::array<const char*, N>& labels, Enum e) {
  const auto i = static_cast<std::size_t>(e);
  SEMAP_DEMAND(i < N);
  return labels[i];
}

// ---------------------------------------------------------------------------
// QSRlib's RCC8 on boxes, for any number of axes
// ---------------------------------------------------------------------------

// Edges of one axis: [lo, hi] of A and of B.
struct AxisPair {
  double a_lo, a_hi, b_lo, b_hi;
};

template <std::size_t N>
Rcc8 QsrlibRcc8(const std::array<AxisPair, N>& axes, double q) {
  // 1. Exact equality of every coordinate.
  bool equal = true;
  for (const AxisPair& p : axes) {
    equal = equal && p.a_lo == p.b_lo && p.a_hi == p.b_hi;
  }
  if (equal) return Rcc8::kEq;

  // 2. Disconnected: a gap larger than 2q on some axis.
  for (const AxisPair& p : axes) {
    if (p.a_lo - q > p.b_hi + q || p.a_hi + q < p.b_lo - q) return Rcc8::kDc;
  }

  // 3. Containment (exact, without q) and the tangency test (with q).
  bool a_in_b = true;
  bool b_in_a = true;
  bool same_edge = false;
  for (const AxisPair& p : axes) {
    a_in_b = a_in_b && p.a_lo >= p.b_lo && p.a_hi <= p.b_hi;
    b_in_a = b_in_a && p.b_lo >= p.a_lo && p.b_hi <= p.a_hi;
    same_edge = same_edge || std::abs(p.a_lo - p.b_lo) <= q ||
                std::abs(p.a_lo - p.b_hi) <= q ||
                std::abs(p.a_hi - p.b_lo) <= q ||
                std::abs(p.a_hi - p.b_hi) <= q;
  }
  if (a_in_b && same_edge) return Rcc8::kTpp;
  if (b_in_a && same_edge) return Rcc8::kTppi;
  if (a_in_b) return Rcc8::kNtpp;
  if (b_in_a) return Rcc8::kNtppi;

  // 4. Externally connected, in QSRlib's floating-point form.
  for (const AxisPair& p : axes) {
    if ((p.b_lo - q <= p.a_hi + q && p.b_lo - q >= p.a_hi) ||
        (p.b_hi + q >= p.a_lo - q && p.b_hi + q <= p.a_lo)) {
      return Rcc8::kEc;
    }
  }
  // 5. Everything else.
  return Rcc8::kPo;
}

std::array<AxisPair, 2> Axes(const QsrBox2& a, const QsrBox2& b) {
  return {AxisPair{a.min.x(), a.max.x(), b.min.x(), b.max.x()},
          AxisPair{a.min.y(), a.max.y(), b.min.y(), b.max.y()}};
}

std::array<AxisPair, 3> Axes(const QsrBox3& a, const QsrBox3& b) {
  return {AxisPair{a.min.x(), a.max.x(), b.min.x(), b.max.x()},
          AxisPair{a.min.y(), a.max.y(), b.min.y(), b.max.y()},
          AxisPair{a.min.z(), a.max.z(), b.min.z(), b.max.z()}};
}

// QSRlib's rules 1-7 for (i1, i2); nullopt where it recurses on (i2, i1).
std::optional<AllenRelation> AllenForward(double s1, double e1, double s2,
                                          double e2) {
  if (e1 < s2) return AllenRelation::kBefore;
  if (e1 == s2) return AllenRelation::kMeets;
  if (s1 < s2 && s2 < e1 && s2 < e1 && e1 < e2) return AllenRelation::kOverlaps;
  if (s1 == s2 && e1 < e2) return AllenRelation::kStarts;
  if (s2 < s1 && s1 < e2 && s2 < e1 && e1 < e2) return AllenRelation::kDuring;
  if (s2 < s1 && s1 < e2 && e1 == e2) return AllenRelation::kFinishes;
  if (s1 == s2 && e1 == e2) return AllenRelation::kEquals;
  return std::nullopt;
}

// ---------------------------------------------------------------------------
// Exact orientation
// ---------------------------------------------------------------------------

// Shewchuk's epsilon (half an ulp of 1) and the error bound of the
// floating-point orientation filter (ccwerrboundA in predicates.c).
constexpr double kHalfUlp = std::numeric_limits<double>::epsilon() / 2.0;
constexpr double kOrientErrorBound = (3.0 + 16.0 * kHalfUlp) * kHalfUlp;

// x + y = a + b exactly.
inline void TwoSum(double a, double b, double& x, double& y) {
  x = a + b;
  const double b_virtual = x - a;
  const double a_virtual = x - b_virtual;
  y = (a - a_virtual) + (b - b_virtual);
}

// x + y = a * b exactly (fma is correctly rounded).
inline void TwoProduct(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// Sign of the exact sum of the terms, by growing a non-overlapping expansion
// (its largest non-zero component carries the sign).
template <std::size_t N>
int ExactSumSign(const std::array<double, N>& terms) {
  std::array<double, N> e{};
  std::size_t size = 0;
  for (double t : terms) {
    double q = t;
    for (std::size_t i = 0; i < size; ++i) {
      double sum, err;
      TwoSum(q, e[i], sum, err);
      e[i] = err;
      q = sum;
    }
    e[size++] = q;
  }
  for (std::size_t i = size; i-- > 0;) {
    if (e[i] > 0) return 1;
    if (e[i] < 0) return -1;
  }
  return 0;
}

int Sign(double v) {
  return v > 0 ? 1 : (v < 0 ? -1 : 0);
}

// ---------------------------------------------------------------------------
// Convex polygons
// ---------------------------------------------------------------------------

// Orientation of every vertex of `other` against each edge of `poly`.
struct EdgeTests {
  bool strictly_separated = false;  // some edge has all of `other` outside
  bool weakly_separated = false;    // some edge has all outside or on it
};

EdgeTests TestEdges(const std::vector<Vec2>& poly,
                    const std::vector<Vec2>& other) {
  EdgeTests result;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& p = poly[i];
    const Vec2& r = poly[(i + 1) % n];
    bool all_outside = true;
    bool all_outside_or_on = true;
    for (const Vec2& v : other) {
      const int s = internal::Orient2d(p, r, v);
      if (s >= 0) all_outside = false;
      if (s > 0) {
        all_outside_or_on = false;
        break;
      }
    }
    result.strictly_separated = result.strictly_separated || all_outside;
    result.weakly_separated = result.weakly_separated || all_outside_or_on;
    if (result.strictly_separated) break;
  }
  return result;
}

struct Containment {
  bool inside = false;   // every vertex of `inner` is in closed `outer`
  bool touches = false;  // and some vertex lies on outer's boundary
};

Containment TestContainment(const std::vector<Vec2>& inner,
                            const std::vector<Vec2>& outer) {
  Containment result{true, false};
  const std::size_t n = outer.size();
  for (const Vec2& v : inner) {
    for (std::size_t i = 0; i < n; ++i) {
      const int s = internal::Orient2d(outer[i], outer[(i + 1) % n], v);
      if (s < 0) return Containment{};
      if (s == 0) result.touches = true;
    }
  }
  return result;
}

std::string VertexMessage(const std::string& what, std::size_t index) {
  return what + " at vertex " + std::to_string(index);
}

}  // namespace

namespace internal {

int Orient2d(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double det_left = (a.x() - c.x()) * (b.y() - c.y());
  const double det_right = (a.y() - c.y()) * (b.x() - c.x());
  const double det = det_left - det_right;
  const double bound =
      kOrientErrorBound * (std::abs(det_left) + std::abs(det_right));
  if (det > bound || -det > bound) return Sign(det);
  // Exact: det = ax*by - ay*bx + bx*cy - by*cx + cx*ay - cy*ax.
  std::array<double, 12> t{};
  TwoProduct(a.x(), b.y(), t[0], t[1]);
  TwoProduct(-a.y(), b.x(), t[2], t[3]);
  TwoProduct(b.x(), c.y(), t[4], t[5]);
  TwoProduct(-b.y(), c.x(), t[6], t[7]);
  TwoProduct(c.x(), a.y(), t[8], t[9]);
  TwoProduct(-c.y(), a.x(), t[10], t[11]);
  return ExactSumSign(t);
}

}  // namespace internal

// ---------------------------------------------------------------------------
// Labels
// ---------------------------------------------------------------------------

const char* ToString(Rcc8 r) {
  return Label(kRcc8Labels, r);
}
const char* ToString(Rcc5 r) {
  return Label(kRcc5Labels, r);
}
const char* ToString(Rcc4 r) {
  return Label(kRcc4Labels, r);
}
const char* ToString(Rcc3 r) {
  return Label(kRcc3Labels, r);
}
const char* ToString(Rcc2 r) {
  return Label(kRcc2Labels, r);
}
const char* ToString(CardinalDirection d) {
  return Label(kCardinalLabels, d);
}
const char* ToString(AllenRelation r) {
  return Label(kAllenLabels, r);
}
const char* ToString(QsrCalculus c) {
  return Label(kCalculusNames, c);
}

std::string ToString(const RectangleRelation& r) {
  return std::string(ToString(r.x)) + "," + ToString(r.y);
}

std::string ToString(const BlockRelation& r) {
  return std::string(ToString(r.x)) + "," + ToString(r.y) + "," + ToString(r.z);
}

std::optional<Rcc8> ParseRcc8(std::string_view label) {
  return ParseLabel<Rcc8>(kRcc8Labels, label);
}
std::optional<Rcc5> ParseRcc5(std::string_view label) {
  return ParseLabel<Rcc5>(kRcc5Labels, label);
}
std::optional<Rcc4> ParseRcc4(std::string_view label) {
  return ParseLabel<Rcc4>(kRcc4Labels, label);
}
std::optional<Rcc3> ParseRcc3(std::string_view label) {
  return ParseLabel<Rcc3>(kRcc3Labels, label);
}
std::optional<Rcc2> ParseRcc2(std::string_view label) {
  return ParseLabel<Rcc2>(kRcc2Labels, label);
}
std::optional<CardinalDirection> ParseCardinalDirection(
    std::string_view label) {
  return ParseLabel<CardinalDirection>(kCardinalLabels, label);
}
std::optional<AllenRelation> ParseAllenRelation(std::string_view label) {
  return ParseLabel<AllenRelation>(kAllenLabels, label);
}
std::optional<QsrCalculus> ParseQsrCalculus(std::string_view name) {
  return ParseLabel<QsrCalculus>(kCalculusNames, name);
}

std::optional<RectangleRelation> ParseRectangleRelation(
    std::string_view label) {
  // Allen labels contain no comma, so the single comma splits the axes.
  const std::size_t comma = label.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  const auto x = ParseAllenRelation(label.substr(0, comma));
  const auto y = ParseAllenRelation(label.substr(comma + 1));
  if (!x || !y) return std::nullopt;
  return RectangleRelation{*x, *y};
}

// ---------------------------------------------------------------------------
// Coarsenings and converses
// ---------------------------------------------------------------------------

Rcc5 ToRcc5(Rcc8 r) {
  switch (r) {
    case Rcc8::kDc:
    case Rcc8::kEc:
      return Rcc5::kDr;
    case Rcc8::kPo:
      return Rcc5::kPo;
    case Rcc8::kTpp:
    case Rcc8::kNtpp:
      return Rcc5::kPp;
    case Rcc8::kTppi:
    case Rcc8::kNtppi:
      return Rcc5::kPpi;
    case Rcc8::kEq:
      return Rcc5::kEq;
  }
  SEMAP_DEMAND(false);
}

Rcc4 ToRcc4(Rcc8 r) {
  switch (r) {
    case Rcc8::kDc:
      return Rcc4::kDc;
    case Rcc8::kEc:
    case Rcc8::kPo:
      return Rcc4::kPo;
    case Rcc8::kTpp:
    case Rcc8::kNtpp:
    case Rcc8::kEq:  // QSRlib's choice: eq is reported as pp
      return Rcc4::kPp;
    case Rcc8::kTppi:
    case Rcc8::kNtppi:
      return Rcc4::kPpi;
  }
  SEMAP_DEMAND(false);
}

Rcc3 ToRcc3(Rcc8 r) {
  switch (r) {
    case Rcc8::kDc:
      return Rcc3::kDc;
    case Rcc8::kEc:
    case Rcc8::kPo:
      return Rcc3::kPo;
    case Rcc8::kTpp:
    case Rcc8::kNtpp:
    case Rcc8::kTppi:
    case Rcc8::kNtppi:
    case Rcc8::kEq:
      return Rcc3::kO;
  }
  SEMAP_DEMAND(false);
}

Rcc2 ToRcc2(Rcc8 r) {
  return r == Rcc8::kDc ? Rcc2::kDc : Rcc2::kC;
}

Rcc8 Converse(Rcc8 r) {
  switch (r) {
    case Rcc8::kTpp:
      return Rcc8::kTppi;
    case Rcc8::kTppi:
      return Rcc8::kTpp;
    case Rcc8::kNtpp:
      return Rcc8::kNtppi;
    case Rcc8::kNtppi:
      return Rcc8::kNtpp;
    default:
      return r;
  }
}

AllenRelation Converse(AllenRelation r) {
  using A = AllenRelation;
  switch (r) {
    case A::kBefore:
      return A::kAfter;
    case A::kAfter:
      return A::kBefore;
    case A::kMeets:
      return A::kMetBy;
    case A::kMetBy:
      return A::kMeets;
    case A::kOverlaps:
      return A::kOverlappedBy;
    case A::kOverlappedBy:
      return A::kOverlaps;
    case A::kStarts:
      return A::kStartedBy;
    case A::kStartedBy:
      return A::kStarts;
    case A::kDuring:
      return A::kContains;
    case A::kContains:
      return A::kDuring;
    case A::kFinishes:
      return A::kFinishedBy;
    case A::kFinishedBy:
      return A::kFinishes;
    case A::kEquals:
      return A::kEquals;
  }
  SEMAP_DEMAND(false);
}

CardinalDirection Converse(CardinalDirection d) {
  if (d == CardinalDirection::kEq) return d;
  // n ne e se s sw w nw: the opposite is four steps round.
  return static_cast<CardinalDirection>((static_cast<int>(d) + 4) % 8);
}

// ---------------------------------------------------------------------------
// Boxes
// ---------------------------------------------------------------------------

QsrBox2 QsrBoxFromCenterSize(const Vec2& center, const Vec2& size) {
  QsrBox2 box;
  for (int i = 0; i < 2; ++i) {
    box.min[i] = center[i] - size[i] / 2.0;
    box.max[i] = center[i] + size[i] / 2.0;
  }
  return box;
}

QsrBox3 QsrBoxFromCenterSize(const Vec3& center, const Vec3& size) {
  QsrBox3 box;
  for (int i = 0; i < 3; ++i) {
    box.min[i] = center[i] - size[i] / 2.0;
    box.max[i] = center[i] + size[i] / 2.0;
  }
  return box;
}

Rcc8 ComputeRcc8(const QsrBox2& a, const QsrBox2& b, double q) {
  return QsrlibRcc8(Axes(a, b), q);
}
Rcc5 ComputeRcc5(const QsrBox2& a, const QsrBox2& b, double q) {
  return ToRcc5(ComputeRcc8(a, b, q));
}
Rcc4 ComputeRcc4(const QsrBox2& a, const QsrBox2& b, double q) {
  return ToRcc4(ComputeRcc8(a, b, q));
}
Rcc3 ComputeRcc3(const QsrBox2& a, const QsrBox2& b, double q) {
  return ToRcc3(ComputeRcc8(a, b, q));
}
Rcc2 ComputeRcc2(const QsrBox2& a, const QsrBox2& b, double q) {
  return ToRcc2(ComputeRcc8(a, b, q));
}

Rcc8 ComputeRcc8(const QsrBox3& a, const QsrBox3& b, double q) {
  return QsrlibRcc8(Axes(a, b), q);
}
Rcc5 ComputeRcc5(const QsrBox3& a, const QsrBox3& b, double q) {
  return ToRcc5(ComputeRcc8(a, b, q));
}

// ---------------------------------------------------------------------------
// Convex polygons
// ---------------------------------------------------------------------------

Expected<ConvexPolygon2> ConvexPolygon2::Make(std::vector<Vec2> points,
                                              const std::string& location) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      return ErrorInfo{ErrorCode::kNotANumber, location,
                       VertexMessage("polygon coordinate is not finite", i)};
    }
  }
  // Drop consecutive duplicates, including a repeated closing vertex.
  std::vector<Vec2> p;
  p.reserve(points.size());
  for (const Vec2& v : points) {
    if (p.empty() || v != p.back()) p.push_back(v);
  }
  while (p.size() > 1 && p.front() == p.back()) p.pop_back();
  if (p.size() < 3) {
    return ErrorInfo{ErrorCode::kBadValue, location,
                     "a convex polygon needs at least 3 distinct vertices, "
                     "got " +
                         std::to_string(p.size())};
  }
  const std::size_t n = p.size();
  // Orientation from the turn signs: all turns must agree (zero allowed for
  // a collinear vertex that continues forward).
  int turn = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& prev = p[(i + n - 1) % n];
    const Vec2& cur = p[i];
    const Vec2& next = p[(i + 1) % n];
    const int s = internal::Orient2d(prev, cur, next);
    if (s == 0) {
      // Collinear: the direction must continue, not double back. The signs
      // of coordinate differences are exact.
      const int fwd_x = Sign(cur.x() - prev.x()) * Sign(next.x() - cur.x());
      const int fwd_y = Sign(cur.y() - prev.y()) * Sign(next.y() - cur.y());
      if (fwd_x < 0 || fwd_y < 0) {
        return ErrorInfo{ErrorCode::kBadValue, location,
                         VertexMessage("polygon boundary doubles back", i)};
      }
      continue;
    }
    if (turn == 0) {
      turn = s;
    } else if (s != turn) {
      return ErrorInfo{ErrorCode::kBadValue, location,
                       VertexMessage("polygon is not convex (reflex turn)", i)};
    }
  }
  if (turn == 0) {
    return ErrorInfo{ErrorCode::kBadValue, location,
                     "polygon has zero area (all vertices collinear)"};
  }
  // Turning once round: the sign of dx (and of dy) along the boundary may
  // change at most twice (excludes star polygons that wind several times).
  for (int axis = 0; axis < 2; ++axis) {
    int changes = 0;
    int last = 0;
    int first = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const int s = Sign(p[(i + 1) % n][axis] - p[i][axis]);
      if (s == 0) continue;
      if (first == 0) first = s;
      if (last != 0 && s != last) ++changes;
      last = s;
    }
    if (last != first) ++changes;
    if (changes > 2) {
      return ErrorInfo{ErrorCode::kBadValue, location,
                       "polygon boundary winds more than once, so it is not "
                       "convex"};
    }
  }
  if (turn < 0) std::reverse(p.begin(), p.end());
  return ConvexPolygon2(std::move(p));
}

Expected<ConvexPolygon2> ConvexPolygon2::FromBox(const QsrBox2& box) {
  if (!(box.min.x() < box.max.x() && box.min.y() < box.max.y())) {
    return ErrorInfo{ErrorCode::kBadValue, "",
                     "box has zero extent, so it is not a polygon"};
  }
  return Make({box.min, Vec2(box.max.x(), box.min.y()), box.max,
               Vec2(box.min.x(), box.max.y())});
}

Rcc8 ComputeRcc8(const ConvexPolygon2& a, const ConvexPolygon2& b) {
  const Containment a_in_b = TestContainment(a.points(), b.points());
  const Containment b_in_a = TestContainment(b.points(), a.points());
  if (a_in_b.inside && b_in_a.inside) return Rcc8::kEq;
  const EdgeTests a_edges = TestEdges(a.points(), b.points());
  if (a_edges.strictly_separated) return Rcc8::kDc;
  const EdgeTests b_edges = TestEdges(b.points(), a.points());
  if (b_edges.strictly_separated) return Rcc8::kDc;
  if (a_in_b.inside) return a_in_b.touches ? Rcc8::kTpp : Rcc8::kNtpp;
  if (b_in_a.inside) return b_in_a.touches ? Rcc8::kTppi : Rcc8::kNtppi;
  if (a_edges.weakly_separated || b_edges.weakly_separated) return Rcc8::kEc;
  return Rcc8::kPo;
}

Rcc5 ComputeRcc5(const ConvexPolygon2& a, const ConvexPolygon2& b) {
  return ToRcc5(ComputeRcc8(a, b));
}

// ---------------------------------------------------------------------------
// Cardinal direction and rectangle algebra
// ---------------------------------------------------------------------------

CardinalDirection ComputeCardinalDirection(const Vec2& a, const Vec2& b) {
  const double dx = b.x() - a.x();
  const double dy = b.y() - a.y();
  if (dx == 0 && dy == 0) return CardinalDirection::kEq;
  // QSRlib: angle = atan2(dx, dy) * (180 / pi) + 22.5, wrapped to [0, 360).
  double angle = std::atan2(dx, dy) * (180.0 / std::numbers::pi) + 22.5;
  if (angle < 0.0) angle = 360.0 + angle;
  int k = static_cast<int>(std::floor(angle / 45.0));
  // 360 + (-tiny) can round to 360: QSRlib gives None there; the true
  // bearing is just below -22.5 degrees, sector se.
  if (k > 7) k = 7;
  constexpr std::array<CardinalDirection, 8> kSectors = {
      CardinalDirection::kS,  CardinalDirection::kSw, CardinalDirection::kW,
      CardinalDirection::kNw, CardinalDirection::kN,  CardinalDirection::kNe,
      CardinalDirection::kE,  CardinalDirection::kSe};
  return kSectors[static_cast<std::size_t>(k)];
}

CardinalDirection ComputeCardinalDirection(const QsrBox2& a, const QsrBox2& b) {
  const Vec2 ca((a.min.x() + a.max.x()) / 2.0, (a.min.y() + a.max.y()) / 2.0);
  const Vec2 cb((b.min.x() + b.max.x()) / 2.0, (b.min.y() + b.max.y()) / 2.0);
  return ComputeCardinalDirection(ca, cb);
}

AllenRelation ComputeAllenRelation(double s1, double e1, double s2, double e2) {
  if (const auto r = AllenForward(s1, e1, s2, e2)) return *r;
  const auto swapped = AllenForward(s2, e2, s1, e1);
  // Unreachable for valid intervals (s <= e, not NaN): one order matches.
  SEMAP_DEMAND(swapped.has_value());
  return Converse(*swapped);
}

RectangleRelation ComputeRectangleRelation(const QsrBox2& a, const QsrBox2& b) {
  return {ComputeAllenRelation(a.min.x(), a.max.x(), b.min.x(), b.max.x()),
          ComputeAllenRelation(a.min.y(), a.max.y(), b.min.y(), b.max.y())};
}

BlockRelation ComputeBlockRelation(const QsrBox3& a, const QsrBox3& b) {
  return {ComputeAllenRelation(a.min.x(), a.max.x(), b.min.x(), b.max.x()),
          ComputeAllenRelation(a.min.y(), a.max.y(), b.min.y(), b.max.y()),
          ComputeAllenRelation(a.min.z(), a.max.z(), b.min.z(), b.max.z())};
}

// ---------------------------------------------------------------------------
// By name
// ---------------------------------------------------------------------------

std::string ComputeQsrLabel(QsrCalculus c, const QsrBox2& a, const QsrBox2& b,
                            double q) {
  switch (c) {
    case QsrCalculus::kRcc2:
      return ToString(ComputeRcc2(a, b, q));
    case QsrCalculus::kRcc3:
      return ToString(ComputeRcc3(a, b, q));
    case QsrCalculus::kRcc4:
      return ToString(ComputeRcc4(a, b, q));
    case QsrCalculus::kRcc5:
      return ToString(ComputeRcc5(a, b, q));
    case QsrCalculus::kRcc8:
      return ToString(ComputeRcc8(a, b, q));
    case QsrCalculus::kCardir:
      return ToString(ComputeCardinalDirection(a, b));
    case QsrCalculus::kRa:
      return ToString(ComputeRectangleRelation(a, b));
  }
  SEMAP_DEMAND(false);
}

}  // namespace semap
