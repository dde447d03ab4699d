// SPDX-License-Identifier: Apache-2.0
// The box oracle of box_oracle.h: interval arithmetic on closed boxes for the
// exact part, separating axes on convex prisms for the random part. Only the
// standard library is used.
#include "tests/core/box_oracle.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace semap::oracle {
namespace {

struct AxisSign {
  int axis;
  int sign;
};

AxisSign AxisOf(Dir d) {
  switch (d) {
    case Dir::kFront:
      return {0, 1};
    case Dir::kBehind:
      return {0, -1};
    case Dir::kLeft:
      return {1, 1};
    case Dir::kRight:
      return {1, -1};
    case Dir::kAbove:
      return {2, 1};
    case Dir::kBelow:
      return {2, -1};
  }
  return {0, 1};
}

// The region of a reference box in that box's own coordinates.
Box RegionOf(const Box& b, Dir d, const DirParams& p) {
  const AxisSign as = AxisOf(d);
  Box r = b;
  double largest = 0.0;
  for (int i = 0; i < 3; ++i) largest = std::max(largest, b.hi[i] - b.lo[i]);
  const double depth = p.halfspace ? p.scale * largest
                                   : p.scale * (b.hi[as.axis] - b.lo[as.axis]);
  if (p.halfspace) {
    for (int i = 0; i < 3; ++i) {
      r.lo[i] = b.lo[i] - depth;
      r.hi[i] = b.hi[i] + depth;
    }
  }
  if (as.sign > 0) {
    r.lo[as.axis] = b.hi[as.axis];
    r.hi[as.axis] = b.hi[as.axis] + depth;
  } else {
    r.lo[as.axis] = b.lo[as.axis] - depth;
    r.hi[as.axis] = b.lo[as.axis];
  }
  return r;
}

// Relative interiors of two intervals meet ((a, b) for a < b, {a} for a = b).
bool InteriorsMeet(double alo, double ahi, double blo, double bhi) {
  if (alo == ahi && blo == bhi) return alo == blo;
  if (alo == ahi) return blo < alo && alo < bhi;
  if (blo == bhi) return alo < blo && blo < ahi;
  return std::max(alo, blo) < std::min(ahi, bhi);
}

bool ClosedMeet(const Box& a, const Box& b, int dims) {
  for (int i = 0; i < dims; ++i) {
    if (std::max(a.lo[i], b.lo[i]) > std::min(a.hi[i], b.hi[i])) return false;
  }
  return true;
}

bool Within(const Box& a, const Box& b, int dims) {
  for (int i = 0; i < dims; ++i) {
    if (a.lo[i] < b.lo[i] || a.hi[i] > b.hi[i]) return false;
  }
  return true;
}

bool RelativeInteriorsMeet(const Box& a, const Box& b, int dims) {
  for (int i = 0; i < dims; ++i) {
    if (!InteriorsMeet(a.lo[i], a.hi[i], b.lo[i], b.hi[i])) return false;
  }
  return true;
}

// a lies in b and reaches b's boundary (on some axis it shares a face).
bool Tangential(const Box& a, const Box& b, int dims) {
  for (int i = 0; i < dims; ++i) {
    if (a.lo[i] == b.lo[i] || a.hi[i] == b.hi[i]) return true;
  }
  return false;
}

bool Equal(const Box& a, const Box& b, int dims) {
  for (int i = 0; i < dims; ++i) {
    if (a.lo[i] != b.lo[i] || a.hi[i] != b.hi[i]) return false;
  }
  return true;
}

}  // namespace

Box WorldBox(const PosedBox& object) {
  Box w;
  for (int i = 0; i < 3; ++i) {
    const int a = object.turn.axis[i];
    const double o = object.origin[a];
    if (object.turn.sign[i] > 0) {
      w.lo[a] = o + object.body.lo[i];
      w.hi[a] = o + object.body.hi[i];
    } else {
      w.lo[a] = o - object.body.hi[i];
      w.hi[a] = o - object.body.lo[i];
    }
  }
  return w;
}

Box DirectionalRegion(const PosedBox& object, Dir d, const DirParams& p) {
  if (p.extrinsic) return RegionOf(WorldBox(object), d, p);
  PosedBox region = object;
  region.body = RegionOf(object.body, d, p);
  return WorldBox(region);
}

bool InRegion(const Box& subject, const Box& region, bool strict, int dims) {
  if (!strict) return ClosedMeet(subject, region, dims);
  return Within(subject, region, dims) &&
         RelativeInteriorsMeet(subject, region, dims);
}

int ContactDimension(const Box& a, const Box& b, int dims) {
  if (!ClosedMeet(a, b, dims)) return -1;
  int d = dims;
  for (int i = 0; i < dims; ++i) {
    if (std::max(a.lo[i], b.lo[i]) == std::min(a.hi[i], b.hi[i])) --d;
  }
  return d;
}

bool Directional(const Box& subject, const PosedBox& object, Dir d,
                 const DirParams& p, int dims) {
  return InRegion(subject, DirectionalRegion(object, d, p), p.strict, dims);
}

OnAnswer On(const Box& subject, const Box& body, const PosedBox& object,
            double max_gap, double scale, bool literal) {
  const Box w = WorldBox(object);
  // The object's up axis (body axis z) is world axis a, pointing along s.
  const int a = object.turn.axis[2];
  const double s = object.turn.sign[2];
  OnAnswer out;
  out.gap = s > 0 ? body.lo[a] - w.hi[a] : w.lo[a] - body.hi[a];
  if (a != 2 || s < 0) return out;  // turned over: no top face faces up
  Box prism = w;
  prism.lo[2] = w.hi[2];
  prism.hi[2] = literal ? w.hi[2] + scale * (w.hi[2] - w.lo[2])
                        : std::numeric_limits<double>::infinity();
  out.holds = out.gap <= max_gap && InRegion(subject, prism, true, 3);
  return out;
}

std::string Rcc8(const Box& a, const Box& b, int dims) {
  if (Equal(a, b, dims)) return "eq";
  if (!ClosedMeet(a, b, dims)) return "dc";
  if (Within(a, b, dims)) return Tangential(a, b, dims) ? "tpp" : "ntpp";
  if (Within(b, a, dims)) return Tangential(b, a, dims) ? "tppi" : "ntppi";
  return RelativeInteriorsMeet(a, b, dims) ? "po" : "ec";
}

std::string Rcc5(const std::string& rcc8) {
  if (rcc8 == "dc" || rcc8 == "ec") return "dr";
  if (rcc8 == "tpp" || rcc8 == "ntpp") return "pp";
  if (rcc8 == "tppi" || rcc8 == "ntppi") return "ppi";
  return rcc8;  // po, eq
}

namespace {

// The eight compass labels with their directions (+y north, +x east).
struct Compass {
  const char* label;
  double x, y;
};
constexpr double kDiag = 0.70710678118654752;
constexpr Compass kCompass[] = {
    {"n", 0, 1},  {"ne", kDiag, kDiag},   {"e", 1, 0},  {"se", kDiag, -kDiag},
    {"s", 0, -1}, {"sw", -kDiag, -kDiag}, {"w", -1, 0}, {"nw", -kDiag, kDiag}};

// The compass label nearest to direction (x, y), and how much nearer it is
// than the runner-up (0 on a sector edge).
std::pair<std::string, double> NearestCompass(double x, double y) {
  const double n = std::hypot(x, y);
  double best = -2, second = -2;
  const char* label = "";
  for (const Compass& c : kCompass) {
    const double dot = (c.x * x + c.y * y) / n;
    if (dot > best) {
      second = best;
      best = dot;
      label = c.label;
    } else if (dot > second) {
      second = dot;
    }
  }
  return {label, best - second};
}

V2 Center2(const Box& b) {
  return {(b.lo[0] + b.hi[0]) / 2.0, (b.lo[1] + b.hi[1]) / 2.0};
}

}  // namespace

std::string Cardinal(const Box& a, const Box& b) {
  const V2 ca = Center2(a), cb = Center2(b);
  if (ca.x == cb.x && ca.y == cb.y) return "eq";
  return NearestCompass(ca.x - cb.x, ca.y - cb.y).first;
}

std::optional<std::string> CardinalGeneral(const Box& a, const Box& b,
                                           double margin) {
  const V2 ca = Center2(a), cb = Center2(b);
  if (std::hypot(ca.x - cb.x, ca.y - cb.y) < margin) return std::nullopt;
  const auto [label, lead] = NearestCompass(ca.x - cb.x, ca.y - cb.y);
  if (lead < margin) return std::nullopt;
  return label;
}

// ---- Prisms
// ------------------------------------------------------------------

Prism YawedBox(const P3& center, const P3& half, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Prism p;
  for (const auto& [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const double x = u * half[0], y = v * half[1];
    p.xy.push_back({center[0] + c * x - s * y, center[1] + s * x + c * y});
  }
  p.zlo = center[2] - half[2];
  p.zhi = center[2] + half[2];
  return p;
}

Box Bounds(const Prism& p) {
  Box b;
  b.lo = {std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity(), p.zlo};
  b.hi = {-std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(), p.zhi};
  for (const V2& v : p.xy) {
    b.lo[0] = std::min(b.lo[0], v.x);
    b.lo[1] = std::min(b.lo[1], v.y);
    b.hi[0] = std::max(b.hi[0], v.x);
    b.hi[1] = std::max(b.hi[1], v.y);
  }
  return b;
}

Prism ToFrame(const Prism& p, const P3& pivot, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Prism out;
  for (const V2& v : p.xy) {
    const double x = v.x - pivot[0], y = v.y - pivot[1];
    out.xy.push_back({c * x + s * y, -s * x + c * y});
  }
  out.zlo = p.zlo - pivot[2];
  out.zhi = p.zhi - pivot[2];
  return out;
}

Prism FromBox(const Box& b) {
  Prism p;
  p.xy = {{b.lo[0], b.lo[1]},
          {b.hi[0], b.lo[1]},
          {b.hi[0], b.hi[1]},
          {b.lo[0], b.hi[1]}};
  p.zlo = b.lo[2];
  p.zhi = b.hi[2];
  return p;
}

namespace {

// Outward unit normals of a counter-clockwise polygon's edges.
std::vector<V2> EdgeNormals(const std::vector<V2>& xy) {
  std::vector<V2> out;
  if (xy.size() < 3) return out;
  for (size_t i = 0; i < xy.size(); ++i) {
    const V2& p = xy[i];
    const V2& q = xy[(i + 1) % xy.size()];
    const double dx = q.x - p.x, dy = q.y - p.y, n = std::hypot(dx, dy);
    out.push_back({dy / n, -dx / n});
  }
  return out;
}

// Overlap test of two intervals with a margin: the signed gap between them.
double Gap(double alo, double ahi, double blo, double bhi) {
  return std::max(alo, blo) - std::min(ahi, bhi);
}

// Tracks a decision that may come too close to call.
struct Verdict {
  bool decided_false = false;
  bool close = false;
  void Check(double violation, double margin) {
    if (violation > margin)
      decided_false = true;
    else if (violation > -margin)
      close = true;
  }
  std::optional<bool> Result() const {
    if (decided_false) return false;
    if (close) return std::nullopt;
    return true;
  }
};

}  // namespace

std::optional<bool> Meet(const Prism& a, const Prism& b, double margin) {
  Verdict v;
  if (!a.planar && !b.planar) v.Check(Gap(a.zlo, a.zhi, b.zlo, b.zhi), margin);
  std::vector<V2> axes = EdgeNormals(a.xy);
  const std::vector<V2> nb = EdgeNormals(b.xy);
  axes.insert(axes.end(), nb.begin(), nb.end());
  for (const V2& n : axes) {
    double alo = 1e300, ahi = -1e300, blo = 1e300, bhi = -1e300;
    for (const V2& p : a.xy) {
      alo = std::min(alo, n.x * p.x + n.y * p.y);
      ahi = std::max(ahi, n.x * p.x + n.y * p.y);
    }
    for (const V2& p : b.xy) {
      blo = std::min(blo, n.x * p.x + n.y * p.y);
      bhi = std::max(bhi, n.x * p.x + n.y * p.y);
    }
    v.Check(Gap(alo, ahi, blo, bhi), margin);
  }
  return v.Result();
}

std::optional<bool> Inside(const Prism& a, const Prism& b, double margin) {
  Verdict v;
  if (!a.planar && !b.planar) {
    v.Check(b.zlo - a.zlo, margin);
    v.Check(a.zhi - b.zhi, margin);
  }
  const std::vector<V2> normals = EdgeNormals(b.xy);
  for (const V2& p : a.xy) {
    for (size_t i = 0; i < normals.size(); ++i) {
      const V2& q = b.xy[i];
      v.Check(normals[i].x * (p.x - q.x) + normals[i].y * (p.y - q.y), margin);
    }
  }
  return v.Result();
}

std::optional<std::string> Rcc8General(const Prism& a, const Prism& b,
                                       double margin) {
  const std::optional<bool> meet = Meet(a, b, margin);
  if (!meet) return std::nullopt;
  if (!*meet) return "dc";
  const std::optional<bool> a_in_b = Inside(a, b, margin);
  const std::optional<bool> b_in_a = Inside(b, a, margin);
  if (!a_in_b || !b_in_a || (*a_in_b && *b_in_a)) return std::nullopt;
  if (*a_in_b) return "ntpp";
  if (*b_in_a) return "ntppi";
  return "po";
}

}  // namespace semap::oracle
