// SPDX-License-Identifier: Apache-2.0
// semap-office-gen: writes the office scene of the paper's evaluation data set
// (section 3.7: one floor, 18 rooms, 35 object models, 300 instances) as a
// semap scene file (docs/scene-format.md), in YAML or JSON, and scales it up
// to a million instances by adding floors and buildings that reuse the same
// 18 room models and 35 object models. It owns the model catalogue (meshes of
// several links or several geometries, some articulated), the floor plan, the
// random but deterministic placement (std::mt19937_64 with our own mapping to
// [0, 1), numbers printed with four fixed decimals), the maintained relation
// specs, and the streaming writer: instances are written floor by floor and
// never held all at once. It uses the standard library and CLI11 only.
//
// Named instances (always on the first floor of the first building; every
// other instance is called <model>_<k>, rooms room_<k>):
//   teapot_hover            teapot 0.5 m above conference_table_fig8: above
//                           the table, but not on it (paper Fig. 8 b). It is
//                           the only hovering object of the scene.
//   conference_table_fig8   conference table in room_4 (ConferenceRoom).
//   conference_chair_away   chair at the table's +x side facing away from it:
//                           the table is behind it (paper Fig. 8 a, chair 116).
//   conference_chair_opposite  chair on the table's -x side, on the same line,
//                           facing the table (and so facing chair_away's
//                           back): the table is in front of it (chair 180).
//   conference_chair_under  conference chair pushed under the table's +x edge.
//   desk_fig11              desk in room_1 (yaw 0.25) with the Fig. 11 set:
//   chair_under_desk        office chair pushed under desk_fig11 (swivel 0):
//                           the whole-body boxes (aabb3d) intersect, no pair
//                           of links does (paper Fig. 11 f, Chair570).
//   teapot_on_desk          teapot resting on desk_fig11: on it, and inside
//                           its 2D hull, but not inside its 3D box (Teapot572).
//   mug_fig11               mug resting on desk_fig11.
//   plant_straddle          plant on the wall between room_1 and the corridor
//                           room_10: intersects both rooms, inside neither.
//   bin_straddle            bin on the wall between room_13 and room_10.
//   shelf_straddle          shelf across the wall between room_2 and room_3.
// Every object standing on something (mugs, monitors, laptops, keyboards,
// teapots, ... on tables; books and binders on shelf boards) has z equal to
// the supporting surface's height exactly; with --bind they are written with
// `parent: <support>` and a pose relative to it. Chairs at tables are either
// clear of the table or pushed under it (about a third of them). No two
// objects' parts (boxes, cylinders, spheres, meshes) interpenetrate; whole-body
// boxes do overlap: chairs under tables, books inside their shelf's box, and
// turned neighbours whose world-axis boxes grow. Only the three straddlers
// reach out of their room.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace semap::examples {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRoomHeight = 3.0;
constexpr double kFloorHeight = 3.5;
constexpr double kWallHalf = 0.1;        // rooms are inset by this
constexpr double kWallMargin = 0.05;     // objects keep this far from walls
constexpr double kClearance = 0.05;      // between objects on the floor
constexpr double kSurfaceClearance = 0.02;  // between objects on a surface
constexpr double kBuildingPitchX = 60.0;
constexpr double kBuildingPitchY = 30.0;

// ---------------------------------------------------------------------------
// Deterministic randomness: mt19937_64's output is specified by the standard,
// the distributions are not, so the mapping to [0, 1) is ours.

uint64_t SplitMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double U() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double U(double a, double b) { return a + (b - a) * U(); }
  bool Chance(double p) { return U() < p; }
  int Pick(int n) { return std::min(n - 1, static_cast<int>(U() * n)); }
  int Between(int a, int b) { return a + Pick(b - a + 1); }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------
// Number formatting: four fixed decimals, trailing zeros trimmed, no "-0".

void AppendNum(std::string& out, double v) {
  double r = std::round(v * 1e4) / 1e4;
  if (r == 0.0) r = 0.0;
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), r, std::chars_format::fixed,
                           4);
  char* end = res.ptr;
  while (end > buf && end[-1] == '0') --end;
  if (end > buf && end[-1] == '.') --end;
  out.append(buf, end);
}

std::string NumText(double v) {
  std::string s;
  AppendNum(s, v);
  return s;
}

double NormalizeAngle(double a) {
  a = std::fmod(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  if (a > kPi) a -= 2 * kPi;
  return a;
}

// ---------------------------------------------------------------------------
// A small document tree for the parts of the file that are small (taxonomy,
// models, relations), written as YAML or JSON. Instances are streamed.

enum class Format { kYaml, kJson };

struct Node {
  enum class Kind { kNull, kNumber, kString, kList, kMap };
  Kind kind = Kind::kNull;
  std::string text;
  std::vector<Node> items;
  // A map's keys and values, in order (two vectors: a pair of an
  // incomplete Node does not compile with clang and libstdc++).
  std::vector<std::string> keys;
  std::vector<Node> values;
  bool flow = false;

  Node& Add(std::string key, Node value) {
    keys.push_back(std::move(key));
    values.push_back(std::move(value));
    return *this;
  }
  Node& Push(Node value) {
    items.push_back(std::move(value));
    return *this;
  }
};

Node Null() { return Node{}; }
Node Num(double v) {
  Node n;
  n.kind = Node::Kind::kNumber;
  n.text = NumText(v);
  return n;
}
Node Int(long long v) {
  Node n;
  n.kind = Node::Kind::kNumber;
  n.text = std::to_string(v);
  return n;
}
Node Str(std::string s) {
  Node n;
  n.kind = Node::Kind::kString;
  n.text = std::move(s);
  return n;
}
Node List(bool flow) {
  Node n;
  n.kind = Node::Kind::kList;
  n.flow = flow;
  return n;
}
Node Map(bool flow) {
  Node n;
  n.kind = Node::Kind::kMap;
  n.flow = flow;
  return n;
}
Node Vec(std::initializer_list<double> values) {
  Node n = List(true);
  for (double v : values) n.Push(Num(v));
  return n;
}

bool IsPlainYaml(const std::string& s) {
  static const char* const kReserved[] = {
      "y", "n", "yes", "no", "on", "off", "true", "false", "null", "~"};
  if (s.empty()) return false;
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* r : kReserved) {
    if (lower == r) return false;
  }
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) {
    return false;
  }
  for (char c : s) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
          c == '.' || c == '/' || c == '-')) {
      return false;
    }
  }
  return true;
}

void AppendQuoted(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  out += '"';
}

void AppendString(std::string& out, const std::string& s, Format f) {
  if (f == Format::kYaml && IsPlainYaml(s)) {
    out += s;
  } else {
    AppendQuoted(out, s);
  }
}

void AppendKey(std::string& out, const std::string& key, Format f) {
  AppendString(out, key, f);
  out += ": ";
}

class TreeWriter {
 public:
  TreeWriter(std::string& out, Format f) : out_(out), f_(f) {}

  void Flow(const Node& n) {
    switch (n.kind) {
      case Node::Kind::kNull:
        out_ += "null";
        break;
      case Node::Kind::kNumber:
        out_ += n.text;
        break;
      case Node::Kind::kString:
        AppendString(out_, n.text, f_);
        break;
      case Node::Kind::kList:
        out_ += '[';
        for (size_t i = 0; i < n.items.size(); ++i) {
          if (i) out_ += ", ";
          Flow(n.items[i]);
        }
        out_ += ']';
        break;
      case Node::Kind::kMap:
        out_ += '{';
        for (size_t i = 0; i < n.keys.size(); ++i) {
          if (i) out_ += ", ";
          AppendKey(out_, n.keys[i], f_);
          Flow(n.values[i]);
        }
        out_ += '}';
        break;
    }
  }

  // Writes a block map or list whose first line starts at the current
  // position and whose further lines are indented by `indent`.
  void Block(const Node& n, int indent) {
    if (f_ == Format::kYaml) {
      YamlBlock(n, indent, false);
    } else {
      JsonBlock(n, indent);
    }
  }

 private:
  static bool Inline(const Node& n) {
    return n.flow || n.kind == Node::Kind::kNull ||
           n.kind == Node::Kind::kNumber || n.kind == Node::Kind::kString ||
           (n.kind == Node::Kind::kList && n.items.empty()) ||
           (n.kind == Node::Kind::kMap && n.keys.empty());
  }
  void Pad(int indent) { out_.append(static_cast<size_t>(indent), ' '); }

  // YAML: a map's fields at `indent`, a list's dashes at `indent`. When
  // `first_inline`, the first line is already indented (after "- ").
  void YamlBlock(const Node& n, int indent, bool first_inline) {
    if (n.kind == Node::Kind::kMap) {
      for (size_t i = 0; i < n.keys.size(); ++i) {
        if (i || !first_inline) Pad(indent);
        AppendString(out_, n.keys[i], f_);
        out_ += ':';
        const Node& v = n.values[i];
        if (Inline(v)) {
          out_ += ' ';
          Flow(v);
          out_ += '\n';
        } else {
          out_ += '\n';
          YamlBlock(v, indent + 2, false);
        }
      }
    } else {
      for (size_t i = 0; i < n.items.size(); ++i) {
        if (i || !first_inline) Pad(indent);
        out_ += "- ";
        const Node& v = n.items[i];
        if (Inline(v)) {
          Flow(v);
          out_ += '\n';
        } else {
          YamlBlock(v, indent + 2, true);
        }
      }
    }
  }

  void JsonBlock(const Node& n, int indent) {
    if (Inline(n)) {
      Flow(n);
      return;
    }
    const bool map = n.kind == Node::Kind::kMap;
    out_ += map ? "{\n" : "[\n";
    const size_t count = map ? n.keys.size() : n.items.size();
    for (size_t i = 0; i < count; ++i) {
      Pad(indent + 2);
      if (map) AppendKey(out_, n.keys[i], f_);
      JsonBlock(map ? n.values[i] : n.items[i], indent + 2);
      out_ += i + 1 < count ? ",\n" : "\n";
    }
    Pad(indent);
    out_ += map ? '}' : ']';
  }

  std::string& out_;
  Format f_;
};

// ---------------------------------------------------------------------------
// Meshes for the non-box parts.

struct Mesh {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<int, 3>> t;
};

// Revolves a closed profile of (r, z) points about the z axis. The profile
// starts and ends on the axis (r = 0), so the solid is closed; triangles are
// wound counter-clockwise seen from outside.
Mesh Revolve(const std::vector<std::array<double, 2>>& profile, int segments) {
  Mesh m;
  std::vector<std::vector<int>> index(profile.size());
  for (size_t i = 0; i < profile.size(); ++i) {
    const double r = profile[i][0], z = profile[i][1];
    if (r == 0.0) {
      index[i].assign(static_cast<size_t>(segments),
                      static_cast<int>(m.v.size()));
      m.v.push_back({0.0, 0.0, z});
    } else {
      for (int j = 0; j < segments; ++j) {
        const double phi = 2 * kPi * j / segments;
        index[i].push_back(static_cast<int>(m.v.size()));
        m.v.push_back({r * std::cos(phi), r * std::sin(phi), z});
      }
    }
  }
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    for (int j = 0; j < segments; ++j) {
      const int jn = (j + 1) % segments;
      const int a = index[i][j], b = index[i][jn];
      const int c = index[i + 1][jn], d = index[i + 1][j];
      if (a != b) m.t.push_back({a, b, d});
      if (c != d) m.t.push_back({b, c, d});
    }
  }
  return m;
}

// An icosahedron with radii (rx, ry, rz), shifted so its lowest vertex is at
// z = 0: a blob for foliage and the computer mouse.
Mesh Blob(double rx, double ry, double rz) {
  const double p = (1 + std::sqrt(5.0)) / 2;
  const double raw[12][3] = {{-1, p, 0}, {1, p, 0},  {-1, -p, 0}, {1, -p, 0},
                             {0, -1, p}, {0, 1, p},  {0, -1, -p}, {0, 1, -p},
                             {p, 0, -1}, {p, 0, 1},  {-p, 0, -1}, {-p, 0, 1}};
  const int tri[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10},
                          {0, 10, 11}, {1, 5, 9}, {5, 11, 4},  {11, 10, 2},
                          {10, 7, 6}, {7, 1, 8},  {3, 9, 4},   {3, 4, 2},
                          {3, 2, 6},  {3, 6, 8},  {3, 8, 9},   {4, 9, 5},
                          {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  Mesh m;
  const double norm = std::sqrt(1 + p * p);
  double zmin = 0;
  for (const auto& r : raw) {
    m.v.push_back({r[0] / norm * rx, r[1] / norm * ry, r[2] / norm * rz});
    zmin = std::min(zmin, m.v.back()[2]);
  }
  for (auto& v : m.v) v[2] -= zmin;
  for (const auto& t : tri) {
    std::array<int, 3> f = {t[0], t[1], t[2]};
    // Wind outwards: the normal points away from the centre.
    const auto& a = m.v[f[0]];
    const auto& b = m.v[f[1]];
    const auto& c = m.v[f[2]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
    const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz,
                 nz = ux * vy - uy * vx;
    const double cx = (a[0] + b[0] + c[0]) / 3, cy = (a[1] + b[1] + c[1]) / 3,
                 cz = (a[2] + b[2] + c[2]) / 3 + zmin;
    if (nx * cx + ny * cy + nz * cz < 0) std::swap(f[1], f[2]);
    m.t.push_back(f);
  }
  return m;
}

// ---------------------------------------------------------------------------
// Models: the document node plus what placement needs to know.

struct Rect2 {
  double x0, x1, y0, y1;
  double area() const { return (x1 - x0) * (y1 - y0); }
};

// A horizontal surface that carries objects, in the model frame: its height,
// its extent (rectangles, or a disc when radius > 0) and the free height
// above it (the next shelf board).
struct Surface {
  double z = 0;
  std::vector<Rect2> rects;
  double radius = 0;
  double clearance = 1e9;
};

struct ModelInfo {
  std::string name;
  std::string cls;
  Node node;
  Rect2 foot{};     // footprint in the model frame, joints' sweep included
  double height = 0;
  std::vector<Surface> surfaces;
  std::vector<std::string> joints;  // movable joints, in instance order
};

Node Origin(double x, double y, double z, double r, double p, double w) {
  Node o = Map(true);
  o.Add("xyz", Vec({x, y, z}));
  o.Add("rpy", Vec({r, p, w}));
  return o;
}

class ModelBuilder {
 public:
  ModelBuilder(std::string name, std::string cls) {
    info_.name = std::move(name);
    info_.cls = std::move(cls);
  }

  ModelBuilder& Link(const std::string& name) {
    Node link = Map(false);
    link.Add("name", Str(name));
    link.Add("geometry", List(false));
    links_.push_back(std::move(link));
    return *this;
  }
  ModelBuilder& Box(double sx, double sy, double sz, double x, double y,
                    double z, double r = 0, double p = 0, double w = 0) {
    Node shape = Map(true);
    shape.Add("size", Vec({sx, sy, sz}));
    return Geometry("box", std::move(shape), x, y, z, r, p, w);
  }
  ModelBuilder& Cylinder(double radius, double length, double x, double y,
                         double z, double r = 0, double p = 0, double w = 0) {
    Node shape = Map(true);
    shape.Add("radius", Num(radius));
    shape.Add("length", Num(length));
    return Geometry("cylinder", std::move(shape), x, y, z, r, p, w);
  }
  ModelBuilder& Sphere(double radius, double x, double y, double z) {
    Node shape = Map(true);
    shape.Add("radius", Num(radius));
    return Geometry("sphere", std::move(shape), x, y, z, 0, 0, 0);
  }
  ModelBuilder& MeshGeom(const Mesh& mesh, double x, double y, double z,
                         double r = 0, double p = 0, double w = 0) {
    Node vertices = List(true);
    for (const auto& v : mesh.v) vertices.Push(Vec({v[0], v[1], v[2]}));
    Node triangles = List(true);
    for (const auto& t : mesh.t) {
      Node tri = List(true);
      for (int i : t) tri.Push(Int(i));
      triangles.Push(std::move(tri));
    }
    Node shape = Map(true);
    shape.Add("vertices", std::move(vertices));
    shape.Add("triangles", std::move(triangles));
    return Geometry("mesh", std::move(shape), x, y, z, r, p, w);
  }
  ModelBuilder& Polygon(const std::vector<std::array<double, 2>>& points,
                        double height) {
    Node pts = List(true);
    for (const auto& p : points) pts.Push(Vec({p[0], p[1]}));
    Node shape = Map(true);
    shape.Add("points", std::move(pts));
    shape.Add("height", Num(height));
    return Geometry("polygon", std::move(shape), 0, 0, 0, 0, 0, 0);
  }
  ModelBuilder& Joint(const std::string& name, const std::string& type,
                      const std::string& parent, const std::string& child,
                      std::array<double, 3> xyz = {0, 0, 0},
                      std::array<double, 3> axis = {0, 0, 1},
                      double lower = 0, double upper = 0) {
    Node j = Map(true);
    j.Add("name", Str(name));
    j.Add("type", Str(type));
    j.Add("parent", Str(parent));
    j.Add("child", Str(child));
    j.Add("origin", Origin(xyz[0], xyz[1], xyz[2], 0, 0, 0));
    if (type != "fixed") {
      j.Add("axis", Vec({axis[0], axis[1], axis[2]}));
      info_.joints.push_back(name);
    }
    if (type == "revolute" || type == "prismatic") {
      Node limits = Map(true);
      limits.Add("lower", Num(lower));
      limits.Add("upper", Num(upper));
      j.Add("limits", std::move(limits));
    }
    joints_.push_back(std::move(j));
    return *this;
  }
  ModelBuilder& Fixed(const std::string& parent, const std::string& child) {
    return Joint(parent + "_to_" + child, "fixed", parent, child);
  }
  ModelBuilder& Footprint(double x0, double x1, double y0, double y1,
                          double height) {
    info_.foot = {x0, x1, y0, y1};
    info_.height = height;
    return *this;
  }
  ModelBuilder& Top(double z, std::vector<Rect2> rects,
                    double clearance = 1e9) {
    info_.surfaces.push_back({z, std::move(rects), 0, clearance});
    return *this;
  }
  ModelBuilder& Disc(double z, double radius) {
    info_.surfaces.push_back({z, {}, radius, 1e9});
    return *this;
  }

  ModelInfo Build() {
    Node n = Map(false);
    n.Add("name", Str(info_.name));
    n.Add("class", Str(info_.cls));
    Node links = List(false);
    for (auto& l : links_) links.Push(std::move(l));
    n.Add("links", std::move(links));
    if (!joints_.empty()) {
      Node joints = List(false);
      for (auto& j : joints_) joints.Push(std::move(j));
      n.Add("joints", std::move(joints));
    }
    info_.node = std::move(n);
    return std::move(info_);
  }

 private:
  ModelBuilder& Geometry(const char* key, Node shape, double x, double y,
                         double z, double r, double p, double w) {
    Node g = Map(true);
    g.Add(key, std::move(shape));
    if (x != 0 || y != 0 || z != 0 || r != 0 || p != 0 || w != 0) {
      g.Add("origin", Origin(x, y, z, r, p, w));
    }
    links_.back().values.back().Push(std::move(g));
    return *this;
  }

  ModelInfo info_;
  std::vector<Node> links_;
  std::vector<Node> joints_;
};

// A table: a top link and one link per leg (so per-link tests see the legs
// apart), legs given by their centres.
ModelInfo MakeTable(const std::string& name, const std::string& cls,
                    const std::vector<Rect2>& tops, double top_z,
                    double thickness, double leg,
                    const std::vector<std::array<double, 2>>& legs) {
  ModelBuilder b(name, cls);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (size_t i = 0; i < tops.size(); ++i) {
    const Rect2& t = tops[i];
    b.Link(tops.size() == 1 ? "top" : (i == 0 ? "top" : "top_wing"));
    b.Box(t.x1 - t.x0, t.y1 - t.y0, thickness, (t.x0 + t.x1) / 2,
          (t.y0 + t.y1) / 2, top_z - thickness / 2);
    x0 = std::min(x0, t.x0);
    x1 = std::max(x1, t.x1);
    y0 = std::min(y0, t.y0);
    y1 = std::max(y1, t.y1);
  }
  const double leg_h = top_z - thickness;
  for (size_t i = 0; i < legs.size(); ++i) {
    b.Link("leg_" + std::to_string(i + 1));
    b.Box(leg, leg, leg_h, legs[i][0], legs[i][1], leg_h / 2);
  }
  if (tops.size() > 1) b.Fixed("top", "top_wing");
  for (size_t i = 0; i < legs.size(); ++i) {
    b.Fixed("top", "leg_" + std::to_string(i + 1));
  }
  b.Footprint(x0, x1, y0, y1, top_z);
  b.Top(top_z, tops);
  return b.Build();
}

std::vector<ModelInfo> ObjectModels() {
  std::vector<ModelInfo> m;
  // --- Tables (6). Fronts (+x) are where people sit.
  m.push_back(MakeTable("desk", "DeskTable", {{-0.4, 0.4, -0.8, 0.8}}, 0.75,
                        0.03, 0.05,
                        {{0.35, 0.75}, {0.35, -0.75}, {-0.35, 0.75},
                         {-0.35, -0.75}}));
  m.push_back(MakeTable(
      "desk_l", "DeskTable", {{-0.4, 0.4, -0.8, 0.8}, {0.4, 1.2, 0.2, 0.8}},
      0.75, 0.03, 0.05,
      {{-0.35, -0.75}, {-0.35, 0.75}, {0.35, -0.75}, {1.15, 0.75},
       {1.15, 0.25}, {0.45, 0.25}}));
  m.push_back(MakeTable("conference_table", "ConferenceTable",
                        {{-0.6, 0.6, -1.5, 1.5}}, 0.74, 0.03, 0.06,
                        {{0.52, 1.42}, {0.52, -1.42}, {-0.52, 1.42},
                         {-0.52, -1.42}}));
  {
    ModelBuilder b("round_table", "RoundTable");
    b.Link("top").Cylinder(0.5, 0.03, 0, 0, 0.735);
    b.Link("pedestal").Cylinder(0.3, 0.03, 0, 0, 0.015).Cylinder(
        0.04, 0.69, 0, 0, 0.375);
    b.Fixed("top", "pedestal");
    b.Footprint(-0.5, 0.5, -0.5, 0.5, 0.75).Disc(0.75, 0.5);
    m.push_back(b.Build());
  }
  m.push_back(MakeTable("coffee_table", "CoffeeTable",
                        {{-0.3, 0.3, -0.5, 0.5}}, 0.45, 0.03, 0.04,
                        {{0.25, 0.45}, {0.25, -0.45}, {-0.25, 0.45},
                         {-0.25, -0.45}}));
  m.push_back(MakeTable("kitchen_table", "KitchenTable",
                        {{-0.4, 0.4, -0.6, 0.6}}, 0.76, 0.03, 0.05,
                        {{0.35, 0.55}, {0.35, -0.55}, {-0.35, 0.55},
                         {-0.35, -0.55}}));
  // --- Seating (5).
  {
    // Office chair: a five-star base, and above a continuous swivel the seat
    // with backrest and armrests, each its own link (paper Fig. 11).
    ModelBuilder b("office_chair", "OfficeChair");
    b.Link("base");
    for (int k = 0; k < 5; ++k) {
      const double a = 2 * kPi * k / 5;
      b.Box(0.32, 0.05, 0.04, 0.16 * std::cos(a), 0.16 * std::sin(a), 0.08, 0,
            0, a);
      b.Sphere(0.03, 0.30 * std::cos(a), 0.30 * std::sin(a), 0.03);
    }
    b.Cylinder(0.03, 0.34, 0, 0, 0.27);
    b.Link("seat").Box(0.48, 0.48, 0.07, 0.02, 0, 0.035);
    b.Link("backrest")
        .Box(0.05, 0.44, 0.5, 0, 0, 0.30)
        .Box(0.03, 0.06, 0.06, 0.01, 0, 0.03);
    b.Link("armrest_left")
        .Box(0.04, 0.04, 0.14, 0, 0, 0.07)
        .Box(0.26, 0.06, 0.03, 0, 0, 0.155);
    b.Link("armrest_right")
        .Box(0.04, 0.04, 0.14, 0, 0, 0.07)
        .Box(0.26, 0.06, 0.03, 0, 0, 0.155);
    b.Joint("swivel", "continuous", "base", "seat", {0, 0, 0.44});
    b.Joint("seat_to_backrest", "fixed", "seat", "backrest",
            {-0.26, 0, 0.07});
    b.Joint("seat_to_armrest_left", "fixed", "seat", "armrest_left",
            {0, 0.26, 0.07});
    b.Joint("seat_to_armrest_right", "fixed", "seat", "armrest_right",
            {0, -0.26, 0.07});
    // The swivel turns the upper part: the footprint is its bounding disc.
    b.Footprint(-0.38, 0.38, -0.38, 0.38, 1.06);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("conference_chair", "ConferenceChair");
    b.Link("seat").Box(0.45, 0.45, 0.04, 0, 0, 0.44);
    b.Link("backrest").Box(0.03, 0.43, 0.45, -0.21, 0, 0.685);
    const char* legs[] = {"leg_fl", "leg_fr", "leg_bl", "leg_br"};
    const double lx[] = {0.19, 0.19, -0.19, -0.19};
    const double ly[] = {0.19, -0.19, 0.19, -0.19};
    for (int i = 0; i < 4; ++i) {
      b.Link(legs[i]).Box(0.03, 0.03, 0.42, lx[i], ly[i], 0.21);
    }
    b.Fixed("seat", "backrest");
    for (const char* l : legs) b.Fixed("seat", l);
    b.Footprint(-0.225, 0.225, -0.225, 0.225, 0.91);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("stool", "Stool");
    b.Link("body").Cylinder(0.17, 0.04, 0, 0, 0.63);
    for (int k = 0; k < 3; ++k) {
      const double a = 2 * kPi * k / 3;
      b.Cylinder(0.015, 0.61, 0.12 * std::cos(a), 0.12 * std::sin(a), 0.305);
    }
    b.Footprint(-0.18, 0.18, -0.18, 0.18, 0.65);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("sofa", "Sofa");
    b.Link("frame")
        .Box(0.7, 1.8, 0.42, 0.1, 0, 0.21)
        .Box(0.2, 2.0, 0.85, -0.35, 0, 0.425)
        .Box(0.7, 0.1, 0.62, 0.1, 0.95, 0.31)
        .Box(0.7, 0.1, 0.62, 0.1, -0.95, 0.31);
    b.Link("cushions")
        .Box(0.6, 0.88, 0.1, 0.12, 0.45, 0.47)
        .Box(0.6, 0.88, 0.1, 0.12, -0.45, 0.47);
    b.Fixed("frame", "cushions");
    b.Footprint(-0.45, 0.45, -1.0, 1.0, 0.85);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("armchair", "Armchair");
    b.Link("frame")
        .Box(0.6, 0.7, 0.42, 0.1, 0, 0.21)
        .Box(0.2, 0.9, 0.85, -0.3, 0, 0.425)
        .Box(0.6, 0.1, 0.62, 0.1, 0.4, 0.31)
        .Box(0.6, 0.1, 0.62, 0.1, -0.4, 0.31);
    b.Link("cushion").Box(0.55, 0.68, 0.1, 0.12, 0, 0.47);
    b.Fixed("frame", "cushion");
    b.Footprint(-0.4, 0.4, -0.45, 0.45, 0.85);
    m.push_back(b.Build());
  }
  // --- Storage (6).
  auto shelf = [](const std::string& name, double width, double height,
                  const std::vector<double>& boards) {
    ModelBuilder b(name, "Shelf");
    const double hw = width / 2;
    b.Link("frame")
        .Box(0.02, width, height, -0.19, 0, height / 2)
        .Box(0.4, 0.02, height, 0, hw - 0.01, height / 2)
        .Box(0.4, 0.02, height, 0, -(hw - 0.01), height / 2)
        .Box(0.38, width - 0.04, 0.02, 0.01, 0, height - 0.01);
    for (size_t k = 0; k < boards.size(); ++k) {
      b.Link("board_" + std::to_string(k));
      b.Box(0.38, width - 0.04, 0.02, 0.01, 0, boards[k] - 0.01);
    }
    for (size_t k = 0; k < boards.size(); ++k) {
      b.Fixed("frame", "board_" + std::to_string(k));
    }
    b.Footprint(-0.2, 0.2, -hw, hw, height);
    for (size_t k = 0; k < boards.size(); ++k) {
      const double next =
          (k + 1 < boards.size() ? boards[k + 1] : height) - 0.02;
      b.Top(boards[k], {{-0.18, 0.2, -(hw - 0.02), hw - 0.02}},
            next - boards[k]);
    }
    b.Top(height, {{-0.2, 0.2, -hw, hw}});
    return b.Build();
  };
  m.push_back(shelf("shelf", 0.8, 1.8, {0.10, 0.52, 0.94, 1.36}));
  m.push_back(shelf("shelf_wide", 1.6, 1.2, {0.08, 0.45, 0.82}));
  {
    // Cabinet: a carcass and a door on a revolute hinge at the front left
    // edge; positive angles open it outwards.
    ModelBuilder b("cabinet", "Cabinet");
    b.Link("body")
        .Box(0.02, 0.8, 1.0, -0.24, 0, 0.5)
        .Box(0.48, 0.02, 1.0, 0.01, 0.39, 0.5)
        .Box(0.48, 0.02, 1.0, 0.01, -0.39, 0.5)
        .Box(0.48, 0.76, 0.02, 0.01, 0, 0.99)
        .Box(0.48, 0.76, 0.02, 0.01, 0, 0.01);
    b.Link("door").Box(0.02, 0.8, 1.0, 0.01, -0.4, 0.5);
    b.Joint("door_hinge", "revolute", "body", "door", {0.25, 0.4, 0},
            {0, 0, 1}, 0, 1.6);
    b.Footprint(-0.25, 1.07, -0.42, 0.42, 1.0);
    b.Top(1.0, {{-0.25, 0.25, -0.4, 0.4}});
    m.push_back(b.Build());
  }
  {
    // Drawer cabinet: a carcass with a fixed lower front and a drawer on a
    // prismatic joint that slides forwards (+x).
    ModelBuilder b("drawer_cabinet", "Cabinet");
    b.Link("body")
        .Box(0.02, 0.45, 0.7, -0.24, 0, 0.35)
        .Box(0.48, 0.02, 0.7, 0.01, 0.215, 0.35)
        .Box(0.48, 0.02, 0.7, 0.01, -0.215, 0.35)
        .Box(0.48, 0.41, 0.02, 0.01, 0, 0.69)
        .Box(0.48, 0.41, 0.02, 0.01, 0, 0.01)
        .Box(0.02, 0.41, 0.33, 0.24, 0, 0.18);
    b.Link("drawer")
        .Box(0.02, 0.41, 0.3, 0.24, 0, 0.5)
        .Box(0.44, 0.39, 0.01, 0.02, 0, 0.36)
        .Box(0.01, 0.39, 0.2, -0.2, 0, 0.46);
    b.Joint("drawer_slide", "prismatic", "body", "drawer", {0, 0, 0},
            {1, 0, 0}, 0, 0.35);
    b.Footprint(-0.25, 0.62, -0.23, 0.23, 0.7);
    b.Top(0.7, {{-0.25, 0.25, -0.225, 0.225}});
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("fridge", "Fridge");
    b.Link("body")
        .Box(0.02, 0.6, 1.8, -0.29, 0, 0.9)
        .Box(0.58, 0.02, 1.8, 0.01, 0.29, 0.9)
        .Box(0.58, 0.02, 1.8, 0.01, -0.29, 0.9)
        .Box(0.58, 0.56, 0.02, 0.01, 0, 1.79)
        .Box(0.58, 0.56, 0.02, 0.01, 0, 0.01);
    b.Link("door").Box(0.04, 0.6, 1.78, 0.02, -0.3, 0.9);
    b.Joint("door_hinge", "revolute", "body", "door", {0.3, 0.3, 0},
            {0, 0, 1}, 0, 1.6);
    b.Footprint(-0.3, 0.95, -0.35, 0.35, 1.8);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("kitchen_counter", "Counter");
    b.Link("base").Box(0.58, 1.8, 0.88, 0, 0, 0.44);
    b.Link("worktop").Box(0.62, 1.84, 0.04, 0.01, 0, 0.9);
    b.Fixed("base", "worktop");
    b.Footprint(-0.3, 0.32, -0.92, 0.92, 0.92);
    b.Top(0.92, {{-0.3, 0.32, -0.92, 0.92}});
    m.push_back(b.Build());
  }
  // --- Devices (9). Screens and fronts face +x.
  {
    ModelBuilder b("monitor", "Monitor");
    b.Link("stand")
        .Box(0.18, 0.22, 0.015, 0, 0, 0.0075)
        .Box(0.03, 0.05, 0.3, -0.03, 0, 0.165);
    b.Link("screen").Box(0.025, 0.56, 0.34, 0, 0, 0.42);
    b.Fixed("stand", "screen");
    b.Footprint(-0.09, 0.09, -0.28, 0.28, 0.59);
    m.push_back(b.Build());
  }
  {
    // Laptop: the lid turns about the back edge of the base; 0 is closed.
    ModelBuilder b("laptop", "Laptop");
    b.Link("base").Box(0.24, 0.34, 0.02, 0, 0, 0.01);
    b.Link("lid").Box(0.24, 0.34, 0.008, 0.12, 0, 0.004);
    b.Joint("lid_hinge", "revolute", "base", "lid", {-0.12, 0, 0.02},
            {0, -1, 0}, 0, 2.0);
    b.Footprint(-0.23, 0.12, -0.17, 0.17, 0.27);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("keyboard", "Keyboard");
    b.Link("body")
        .Box(0.15, 0.44, 0.015, 0, 0, 0.0075)
        .Box(0.11, 0.40, 0.012, 0, 0, 0.021);
    b.Footprint(-0.075, 0.075, -0.22, 0.22, 0.027);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("mouse", "Mouse");
    b.Link("body")
        .MeshGeom(Blob(0.055, 0.032, 0.018), 0, 0, 0)
        .Cylinder(0.006, 0.008, 0.03, 0, 0.034, kPi / 2, 0, 0);
    b.Footprint(-0.055, 0.055, -0.032, 0.032, 0.04);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("phone", "Phone");
    b.Link("base").Box(0.18, 0.18, 0.05, 0, 0, 0.025);
    b.Link("handset").Box(0.06, 0.2, 0.04, -0.04, 0, 0.07);
    b.Fixed("base", "handset");
    b.Footprint(-0.09, 0.09, -0.1, 0.1, 0.09);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("desk_lamp", "DeskLamp");
    b.Link("body")
        .Cylinder(0.08, 0.02, 0, 0, 0.01)
        .Box(0.02, 0.02, 0.4, 0.05, 0, 0.2, 0, 0.3, 0)
        .MeshGeom(Revolve({{0, 0}, {0.07, 0}, {0.03, 0.1}, {0, 0.1}}, 12),
                  0.14, 0, 0.23);
    b.Footprint(-0.08, 0.21, -0.08, 0.08, 0.4);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("printer", "Printer");
    b.Link("body")
        .Box(0.45, 0.45, 0.25, 0, 0, 0.125)
        .Box(0.42, 0.42, 0.06, 0, 0, 0.28)
        .Box(0.15, 0.3, 0.02, 0.3, 0, 0.12);
    b.Footprint(-0.225, 0.375, -0.225, 0.225, 0.31);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("coffee_machine", "CoffeeMachine");
    b.Link("body")
        .Box(0.3, 0.25, 0.03, 0, 0, 0.015)
        .Box(0.12, 0.25, 0.38, -0.09, 0, 0.19)
        .Box(0.3, 0.25, 0.08, 0, 0, 0.34);
    b.Link("carafe").Cylinder(0.06, 0.15, 0.06, 0, 0.105);
    b.Fixed("body", "carafe");
    b.Footprint(-0.15, 0.15, -0.125, 0.125, 0.38);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("pc", "PC");
    b.Link("body")
        .Box(0.44, 0.19, 0.43, 0, 0, 0.235)
        .Box(0.44, 0.03, 0.02, 0, 0.07, 0.01)
        .Box(0.44, 0.03, 0.02, 0, -0.07, 0.01);
    b.Footprint(-0.22, 0.22, -0.1, 0.1, 0.45);
    m.push_back(b.Build());
  }
  // --- Containers (4): revolved profiles.
  {
    ModelBuilder b("mug", "Mug");
    b.Link("body")
        .MeshGeom(Revolve({{0, 0},
                           {0.04, 0},
                           {0.04, 0.1},
                           {0.035, 0.1},
                           {0.035, 0.008},
                           {0, 0.008}},
                          16),
                  0, 0, 0)
        .Box(0.02, 0.012, 0.06, -0.05, 0, 0.05);
    b.Footprint(-0.06, 0.04, -0.04, 0.04, 0.1);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("teapot", "Teapot");
    b.Link("body")
        .MeshGeom(Revolve({{0, 0},
                           {0.06, 0},
                           {0.085, 0.03},
                           {0.095, 0.07},
                           {0.085, 0.11},
                           {0.06, 0.135},
                           {0.035, 0.145},
                           {0, 0.145}},
                          16),
                  0, 0, 0)
        .MeshGeom(Revolve({{0, 0}, {0.018, 0}, {0.009, 0.1}, {0, 0.1}}, 10),
                  0.075, 0, 0.05, 0, 0.9, 0)
        .Box(0.02, 0.02, 0.08, -0.105, 0, 0.075)
        .Sphere(0.015, 0, 0, 0.155);
    b.Footprint(-0.115, 0.165, -0.095, 0.095, 0.17);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("bottle", "Bottle");
    b.Link("body").MeshGeom(Revolve({{0, 0},
                                     {0.035, 0},
                                     {0.035, 0.17},
                                     {0.015, 0.21},
                                     {0.013, 0.25},
                                     {0, 0.25}},
                                    16),
                            0, 0, 0);
    b.Link("cap").Cylinder(0.014, 0.02, 0, 0, 0.26);
    b.Fixed("body", "cap");
    b.Footprint(-0.035, 0.035, -0.035, 0.035, 0.27);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("bin", "Bin");
    b.Link("body").MeshGeom(Revolve({{0, 0},
                                     {0.13, 0},
                                     {0.16, 0.35},
                                     {0.15, 0.35},
                                     {0.12, 0.012},
                                     {0, 0.012}},
                                    16),
                            0, 0, 0);
    b.Footprint(-0.16, 0.16, -0.16, 0.16, 0.35);
    m.push_back(b.Build());
  }
  // --- Miscellaneous (5).
  {
    ModelBuilder b("plant", "Plant");
    b.Link("pot").MeshGeom(
        Revolve({{0, 0}, {0.12, 0}, {0.16, 0.3}, {0, 0.3}}, 16), 0, 0, 0);
    b.Link("foliage").MeshGeom(Blob(0.3, 0.3, 0.4), 0, 0, 0.29);
    b.Fixed("pot", "foliage");
    b.Footprint(-0.3, 0.3, -0.3, 0.3, 1.0);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("small_plant", "Plant");
    b.Link("pot").MeshGeom(
        Revolve({{0, 0}, {0.05, 0}, {0.065, 0.1}, {0, 0.1}}, 12), 0, 0, 0);
    b.Link("foliage").MeshGeom(Blob(0.1, 0.1, 0.12), 0, 0, 0.095);
    b.Fixed("pot", "foliage");
    b.Footprint(-0.1, 0.1, -0.1, 0.1, 0.3);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("book", "Book");
    b.Link("body")
        .Box(0.17, 0.026, 0.24, 0.005, 0, 0.12)
        .Box(0.18, 0.004, 0.24, 0, 0.015, 0.12)
        .Box(0.18, 0.004, 0.24, 0, -0.015, 0.12);
    b.Footprint(-0.09, 0.09, -0.017, 0.017, 0.24);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("binder", "Binder");
    b.Link("body")
        .Box(0.28, 0.05, 0.32, 0, 0, 0.16)
        .Cylinder(0.01, 0.3, -0.14, 0, 0.16);
    b.Footprint(-0.15, 0.14, -0.03, 0.03, 0.32);
    m.push_back(b.Build());
  }
  {
    ModelBuilder b("whiteboard", "Whiteboard");
    b.Link("stand")
        .Box(0.5, 0.06, 0.04, 0, 0.85, 0.02)
        .Box(0.5, 0.06, 0.04, 0, -0.85, 0.02)
        .Cylinder(0.02, 1.88, 0, 0.85, 0.98)
        .Cylinder(0.02, 1.88, 0, -0.85, 0.98);
    b.Link("board").Box(0.03, 1.6, 1.0, 0, 0, 1.35);
    b.Fixed("stand", "board");
    b.Footprint(-0.25, 0.25, -0.88, 0.88, 1.92);
    m.push_back(b.Build());
  }
  return m;
}

// ---------------------------------------------------------------------------
// The floor plan (18 rooms) in floor coordinates, before the walls are taken
// off: a south row of nine rooms, a corridor, and a north row of eight rooms
// of which three are L-shaped: room_n1 and room_n2 interlock (each one's 2D
// box and hull reach into the other), room_n8 wraps an open courtyard.

enum class G {
  kWorkstation, kLabDesk, kConference, kSeminarDesk, kRound, kKitchenTable,
  kCounter, kFridge, kLounge, kShelf, kShelfWide, kCabinet, kDrawer, kPlant,
  kBin, kWhiteboard, kPrinter, kSofa, kArmchair
};

struct RoomLayout {
  const char* model;
  const char* cls;
  std::vector<std::array<double, 2>> plan;  // counter-clockwise
  std::vector<Rect2> cells;                 // union = plan
  std::vector<G> groups;                    // furnishing, in order
};

std::vector<RoomLayout> FloorPlan() {
  using enum G;
  const std::vector<G> office = {kWorkstation, kShelf,   kWorkstation,
                                 kDrawer,      kPlant,   kBin,
                                 kCabinet,     kShelfWide, kWhiteboard,
                                 kPlant};
  auto rect = [](double x0, double x1, double y0, double y1) {
    return std::vector<std::array<double, 2>>{
        {x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  };
  std::vector<RoomLayout> r;
  r.push_back({"room_s1", "Office", rect(0, 5, 0, 7), {{0, 5, 0, 7}}, office});
  r.push_back({"room_s2", "Office", rect(5, 10, 0, 7), {{5, 10, 0, 7}},
               office});
  r.push_back({"room_s3", "Office", rect(10, 15, 0, 7), {{10, 15, 0, 7}},
               office});
  r.push_back({"room_s4", "ConferenceRoom", rect(15, 25, 0, 7),
               {{15, 25, 0, 7}},
               {kConference, kWhiteboard, kPlant, kCabinet, kBin, kDrawer,
                kPlant, kShelf}});
  r.push_back({"room_s5", "Office", rect(25, 30, 0, 7), {{25, 30, 0, 7}},
               office});
  r.push_back({"room_s6", "Kitchen", rect(30, 36, 0, 7), {{30, 36, 0, 7}},
               {kCounter, kFridge, kKitchenTable, kBin, kPlant, kShelf,
                kCabinet, kKitchenTable}});
  r.push_back({"room_s7", "Office", rect(36, 41, 0, 7), {{36, 41, 0, 7}},
               office});
  r.push_back({"room_s8", "PrinterRoom", rect(41, 44, 0, 7), {{41, 44, 0, 7}},
               {kPrinter, kShelf, kCabinet, kShelf, kDrawer, kBin, kShelf}});
  r.push_back({"room_s9", "Office", rect(44, 48, 0, 7), {{44, 48, 0, 7}},
               office});
  r.push_back({"room_corridor", "Corridor", rect(0, 48, 7, 10),
               {{0, 48, 7, 10}},
               {kPlant, kBin, kPlant, kWhiteboard, kBin, kPlant, kSofa,
                kPlant, kBin, kArmchair}});
  r.push_back({"room_n1", "ComputerLab",
               {{0, 10}, {8, 10}, {8, 14}, {5, 14}, {5, 18}, {0, 18}},
               {{0, 8, 10, 14}, {0, 5, 14, 18}},
               {kLabDesk, kLabDesk, kLabDesk, kBin, kLabDesk, kLabDesk,
                kShelf, kLabDesk, kPlant, kDrawer, kLabDesk}});
  r.push_back({"room_n2", "Office",
               {{8, 10}, {13, 10}, {13, 18}, {5, 18}, {5, 14}, {8, 14}},
               {{8, 13, 10, 18}, {5, 8, 14, 18}},
               office});
  r.push_back({"room_n3", "Office", rect(13, 18, 10, 18), {{13, 18, 10, 18}},
               office});
  r.push_back({"room_n4", "SeminarRoom", rect(18, 26, 10, 18),
               {{18, 26, 10, 18}},
               {kWhiteboard, kRound, kSeminarDesk, kSeminarDesk, kSeminarDesk,
                kSeminarDesk, kSeminarDesk, kSeminarDesk, kBin,
                kPlant, kShelf, kSeminarDesk}});
  r.push_back({"room_n5", "Office", rect(26, 31, 10, 18), {{26, 31, 10, 18}},
               office});
  r.push_back({"room_n6", "Office", rect(31, 36, 10, 18), {{31, 36, 10, 18}},
               office});
  r.push_back({"room_n7", "Office", rect(36, 40, 10, 18), {{36, 40, 10, 18}},
               office});
  r.push_back({"room_n8", "Lounge",
               {{40, 10}, {48, 10}, {48, 14}, {44, 14}, {44, 18}, {40, 18}},
               {{40, 48, 10, 14}, {40, 44, 14, 18}},
               {kLounge, kShelfWide, kPlant, kBin, kCabinet, kRound}});
  return r;
}

// Moves every edge of a rectilinear counter-clockwise polygon inwards by d.
std::vector<std::array<double, 2>> Inset(
    const std::vector<std::array<double, 2>>& poly, double d) {
  std::vector<std::array<double, 2>> out;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const auto& prev = poly[(i + n - 1) % n];
    const auto& cur = poly[i];
    const auto& next = poly[(i + 1) % n];
    auto inward = [](const std::array<double, 2>& a,
                     const std::array<double, 2>& b) {
      const double dx = b[0] - a[0], dy = b[1] - a[1];
      const double len = std::hypot(dx, dy);
      return std::array<double, 2>{-dy / len, dx / len};
    };
    const auto n1 = inward(prev, cur);
    const auto n2 = inward(cur, next);
    out.push_back({cur[0] + d * (n1[0] + n2[0]), cur[1] + d * (n1[1] + n2[1])});
  }
  return out;
}

struct RoomModel {
  ModelInfo info;
  double ox, oy;  // room frame origin in floor coordinates
  std::vector<Rect2> cells;  // placement cells in floor coordinates
};

std::vector<RoomModel> RoomModels(const std::vector<RoomLayout>& plan) {
  std::vector<RoomModel> out;
  for (const RoomLayout& r : plan) {
    const auto poly = Inset(r.plan, kWallHalf);
    double ox = 1e9, oy = 1e9;
    for (const auto& p : poly) {
      ox = std::min(ox, p[0]);
      oy = std::min(oy, p[1]);
    }
    std::vector<std::array<double, 2>> local;
    for (const auto& p : poly) local.push_back({p[0] - ox, p[1] - oy});
    ModelBuilder b(r.model, r.cls);
    b.Link("space").Polygon(local, kRoomHeight);
    RoomModel m{b.Build(), ox, oy, {}};
    for (const Rect2& c : r.cells) {
      m.cells.push_back({c.x0 + kWallHalf, c.x1 - kWallHalf,
                         c.y0 + kWallHalf, c.y1 - kWallHalf});
    }
    out.push_back(std::move(m));
  }
  return out;
}

// ---------------------------------------------------------------------------
// Planar placement.

struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, a.yaw + b.yaw};
}

struct Obb2 {
  double cx, cy, c, s, hx, hy;
};

Obb2 MakeObb(const Rect2& r, const Pose2& p) {
  const Pose2 centre =
      Compose(p, {(r.x0 + r.x1) / 2, (r.y0 + r.y1) / 2, 0});
  return {centre.x, centre.y, std::cos(p.yaw), std::sin(p.yaw),
          (r.x1 - r.x0) / 2, (r.y1 - r.y0) / 2};
}

Rect2 Bounds(const Obb2& o) {
  const double ex = o.hx * std::abs(o.c) + o.hy * std::abs(o.s);
  const double ey = o.hx * std::abs(o.s) + o.hy * std::abs(o.c);
  return {o.cx - ex, o.cx + ex, o.cy - ey, o.cy + ey};
}

// Separating axis test; boxes closer than `gap` count as overlapping.
bool Overlap(const Obb2& a, const Obb2& b, double gap) {
  const double dx = b.cx - a.cx, dy = b.cy - a.cy;
  const double axes[4][2] = {{a.c, a.s}, {-a.s, a.c}, {b.c, b.s}, {-b.s, b.c}};
  for (const auto& ax : axes) {
    auto radius = [&](const Obb2& o) {
      return o.hx * std::abs(o.c * ax[0] + o.s * ax[1]) +
             o.hy * std::abs(-o.s * ax[0] + o.c * ax[1]);
    };
    const double d = std::abs(dx * ax[0] + dy * ax[1]);
    if (d > radius(a) + radius(b) + gap) return false;
  }
  return true;
}

bool Within(const Rect2& inner, const Rect2& outer, double margin) {
  return inner.x0 >= outer.x0 + margin && inner.x1 <= outer.x1 - margin &&
         inner.y0 >= outer.y0 + margin && inner.y1 <= outer.y1 - margin;
}

// ---------------------------------------------------------------------------
// The catalogue: all models, looked up by name once.

struct Catalogue {
  std::vector<ModelInfo> objects;
  std::vector<RoomModel> rooms;
  std::vector<RoomLayout> plan;
  std::map<std::string, int> by_name;

  int operator[](const std::string& name) const {
    auto it = by_name.find(name);
    if (it == by_name.end()) throw std::logic_error("no model " + name);
    return it->second;
  }
  const ModelInfo& model(int i) const {
    return objects[static_cast<size_t>(i)];
  }
};

Catalogue MakeCatalogue() {
  Catalogue c;
  c.objects = ObjectModels();
  if (c.objects.size() != 35) {
    throw std::logic_error("expected 35 object models, have " +
                           std::to_string(c.objects.size()));
  }
  for (size_t i = 0; i < c.objects.size(); ++i) {
    c.by_name[c.objects[i].name] = static_cast<int>(i);
  }
  c.plan = FloorPlan();
  c.rooms = RoomModels(c.plan);
  return c;
}

// ---------------------------------------------------------------------------
// One floor's generation.

struct Item {
  std::string name;
  int model = -1;
  Pose2 pose;          // world
  double z = 0;        // world
  int support = -1;    // index into Floor::supports, when on a surface
  Pose2 local;         // relative to the support
  double local_z = 0;
  std::vector<double> joints;
};

struct Support {
  int item;
  int model;
  Pose2 pose;
  double z;
  std::vector<std::vector<Obb2>> occupied;  // per surface, support frame
};

struct RoomState {
  std::string name;
  double ox, oy, oz;
  std::vector<Rect2> cells;  // world
  std::vector<Obb2> occupied;
  std::vector<int> supports;
  std::vector<G> queue;  // furnishing still to place, from next_group on
  size_t next_group = 0;
};

struct Member {
  int model;
  Pose2 local;
  std::vector<double> joints;
  std::string name;
};

// Where on a surface an object goes: a band of the surface's x extent
// (fractions), a yaw range relative to the support, optional name and a
// height above the surface (only teapot_hover has one).
struct Fill {
  int member = 0;
  int surface = 0;
  int model = -1;
  double fx0 = 0, fx1 = 1;
  double yaw0 = 0, spread = kPi;
  std::string name = {};
  double hover = 0;
};

struct GroupPlan {
  std::vector<Member> members;
  std::vector<Fill> fills;
  bool fixed_yaw = false;
  double yaw = 0;
  int attempts = 60;
};

class FloorGenerator {
 public:
  FloorGenerator(const Catalogue& cat, uint64_t seed, long long floor_index,
                 double fx, double fy, double fz,
                 std::vector<long long>& counters)
      : cat_(cat), rng_(SplitMix(seed ^ SplitMix(static_cast<uint64_t>(
                                             floor_index) + 1))),
        floor_index_(floor_index), counters_(counters) {
    for (size_t r = 0; r < cat.rooms.size(); ++r) {
      const RoomModel& m = cat.rooms[r];
      RoomState s;
      s.name = "room_" + std::to_string(floor_index * 18 +
                                        static_cast<long long>(r) + 1);
      s.ox = fx + m.ox;
      s.oy = fy + m.oy;
      s.oz = fz;
      for (const Rect2& c : m.cells) {
        s.cells.push_back({c.x0 + fx, c.x1 + fx, c.y0 + fy, c.y1 + fy});
      }
      rooms_.push_back(std::move(s));
    }
    fx_ = fx;
    fy_ = fy;
    fz_ = fz;
  }

  const std::vector<RoomState>& rooms() const { return rooms_; }
  const std::vector<Item>& items() const { return items_; }
  const std::vector<Support>& supports() const { return supports_; }

  // Fills the floor with `quota` objects (fewer if it runs out of room).
  void Generate(size_t quota) {
    // Offices start with a workstation; the rest of their list is shuffled
    // so that no two offices look alike.
    for (size_t r = 0; r < rooms_.size(); ++r) {
      std::vector<G>& q = rooms_[r].queue;
      q = cat_.plan[r].groups;
      if (std::string(cat_.plan[r].cls) != "Office") continue;
      for (size_t i = q.size() - 1; i > 1; --i) {
        const size_t j =
            1 + static_cast<size_t>(rng_.Pick(static_cast<int>(i)));
        std::swap(q[i], q[j]);
      }
    }
    if (floor_index_ == 0) PlaceSpecials();
    if (items_.size() > quota) {
      throw std::runtime_error(
          "--objects is too small for the named instances of the first "
          "floor");
    }
    // Round robin over the rooms' furnishing lists.
    bool progress = true;
    while (items_.size() < quota && progress) {
      progress = false;
      for (size_t r = 0; r < rooms_.size() && items_.size() < quota; ++r) {
        RoomState& room = rooms_[r];
        const auto& groups = room.queue;
        if (room.next_group >= groups.size()) continue;
        progress = true;
        const G g = groups[room.next_group++];
        PlaceGroup(r, Plan(g));
      }
    }
    // Then small objects on free surfaces and plants and bins on free floor.
    int idle_rounds = 0;
    for (int round = 0; items_.size() < quota && idle_rounds < 3; ++round) {
      bool placed = false;
      for (size_t r = 0; r < rooms_.size() && items_.size() < quota; ++r) {
        placed |= (round % 2 == 0) ? FillSurface(r) : FillFloor(r);
      }
      idle_rounds = placed ? 0 : idle_rounds + 1;
    }
    if (items_.size() > quota) items_.resize(quota);
  }

 private:
  const ModelInfo& M(int i) const { return cat_.model(i); }
  int Id(const char* name) const { return cat_[name]; }

  std::string NextName(int model) {
    return M(model).name + "_" +
           std::to_string(++counters_[static_cast<size_t>(model)]);
  }

  std::vector<double> DefaultJoints(int model) {
    const std::string& n = M(model).name;
    if (n == "office_chair") return {rng_.U(-0.6, 0.6)};
    if (n == "laptop") return {rng_.U(1.6, 1.95)};
    if (n == "cabinet") {
      return {rng_.Chance(0.3) ? rng_.U(0.3, 1.5) : 0.0};
    }
    if (n == "fridge") return {rng_.Chance(0.3) ? rng_.U(0.2, 1.2) : 0.0};
    if (n == "drawer_cabinet") {
      return {rng_.Chance(0.4) ? rng_.U(0.05, 0.3) : 0.0};
    }
    return {};
  }

  Member Mem(int model, double x, double y, double yaw,
             std::string name = {}) {
    return {model, {x, y, yaw}, DefaultJoints(model), std::move(name)};
  }

  void AddFill(GroupPlan& p, int member, int surface, const char* model,
               double prob, Fill spec = {}) {
    if (!rng_.Chance(prob)) return;
    spec.member = member;
    spec.surface = surface;
    spec.model = Id(model);
    p.fills.push_back(std::move(spec));
  }

  // Desk items of a workstation, in the desk frame (front = +x).
  void DeskItems(GroupPlan& p, bool keyboard_ok) {
    const bool monitor = rng_.Chance(0.75);
    if (monitor) {
      AddFill(p, 0, 0, "monitor", 1.0, {.fx0 = 0, .fx1 = 0.35, .spread = 0.3});
      if (keyboard_ok) {
        AddFill(p, 0, 0, "keyboard", 0.85,
                {.fx0 = 0.55, .fx1 = 1, .spread = 0.2});
      }
    }
    AddFill(p, 0, 0, "mouse", 0.6);
    AddFill(p, 0, 0, "laptop", monitor ? 0.2 : 0.6);
    AddFill(p, 0, 0, "mug", 0.7);
    AddFill(p, 0, 0, "desk_lamp", 0.3);
    AddFill(p, 0, 0, "phone", 0.3);
    AddFill(p, 0, 0, "bottle", 0.2);
    AddFill(p, 0, 0, "small_plant", 0.2);
    AddFill(p, 0, 0, "teapot", 0.1);
  }

  // An office chair at a desk's front: pushed under it (swivel 0, yaw pi) or
  // clear of it (the swivel's disc stays out of the desk's footprint).
  // At an L-shaped desk (y = -0.3) the chair stays clear of the wing.
  Member OfficeChairAt(double y, bool under, std::string name = {}) {
    const int chair = Id("office_chair");
    if (under) return {chair, {0.52, y, kPi}, {0.0}, std::move(name)};
    const double dy_max = y < 0 ? 0.05 : 0.15;
    return {chair,
            {rng_.U(0.9, 1.05), y + rng_.U(-0.15, dy_max),
             kPi + rng_.U(-0.3, 0.3)},
            {rng_.U(-0.6, 0.6)},
            std::move(name)};
  }

  // A conference chair facing +x (yaw 0) at the table's -x side or facing
  // -x at its +x side; `under` pushes the seat 0.15 m under the top.
  Member ConferenceChairAt(double table_half_x, double y, int side,
                           bool under, double gap_max,
                           std::string name = {}) {
    const double gap = under ? -0.15 : rng_.U(0.1, gap_max);
    const double x = side * (table_half_x + 0.225 + gap);
    const double yaw = (side > 0 ? kPi : 0.0) +
                       (under ? 0.0 : rng_.U(-0.12, 0.12));
    return {Id("conference_chair"),
            {x, y + (under ? 0.0 : rng_.U(-0.04, 0.04)), yaw},
            {},
            std::move(name)};
  }

  GroupPlan Plan(G g) {
    GroupPlan p;
    switch (g) {
      case G::kWorkstation: {
        const bool l_shape = rng_.Chance(0.3);
        const bool under = rng_.Chance(0.3);
        p.members.push_back(Mem(Id(l_shape ? "desk_l" : "desk"), 0, 0, 0));
        p.members.push_back(OfficeChairAt(l_shape ? -0.3 : 0.0, under));
        if (rng_.Chance(0.5)) {
          p.members.push_back(Mem(Id("pc"), 0, -1.05, 0));
        }
        DeskItems(p, true);
        break;
      }
      case G::kLabDesk: {
        p.members.push_back(Mem(Id("desk"), 0, 0, 0));
        p.members.push_back(OfficeChairAt(0.0, rng_.Chance(0.5)));
        if (rng_.Chance(0.9)) p.members.push_back(Mem(Id("pc"), 0, -1.05, 0));
        AddFill(p, 0, 0, "monitor", 1.0,
                {.fx0 = 0, .fx1 = 0.35, .spread = 0.2});
        AddFill(p, 0, 0, "keyboard", 1.0,
                {.fx0 = 0.55, .fx1 = 1, .spread = 0.15});
        AddFill(p, 0, 0, "mouse", 0.9);
        AddFill(p, 0, 0, "mug", 0.3);
        break;
      }
      case G::kConference:
        ConferenceTable(p, false);
        break;
      case G::kSeminarDesk: {
        p.members.push_back(Mem(Id("desk"), 0, 0, 0));
        for (double y : {-0.4, 0.4}) {
          if (rng_.Chance(0.9)) {
            p.members.push_back(
                ConferenceChairAt(0.4, y, +1, rng_.Chance(0.2), 0.3));
          }
        }
        AddFill(p, 0, 0, "laptop", 0.4);
        AddFill(p, 0, 0, "laptop", 0.3);
        AddFill(p, 0, 0, "mug", 0.4);
        AddFill(p, 0, 0, "bottle", 0.3);
        AddFill(p, 0, 0, "book", 0.2);
        break;
      }
      case G::kRound: {
        p.members.push_back(Mem(Id("round_table"), 0, 0, 0));
        const int n = rng_.Between(3, 4);
        const double offset = rng_.U(0, 2 * kPi);
        for (int k = 0; k < n; ++k) {
          const double a = offset + 2 * kPi * k / n;
          const double r = 0.5 + 0.225 + rng_.U(0.1, 0.2);
          p.members.push_back(Mem(Id("conference_chair"), r * std::cos(a),
                                  r * std::sin(a), a + kPi));
        }
        const int mugs = rng_.Between(1, 3);
        for (int k = 0; k < mugs; ++k) AddFill(p, 0, 0, "mug", 1.0);
        AddFill(p, 0, 0, "bottle", 0.5);
        AddFill(p, 0, 0, "small_plant", 0.3);
        AddFill(p, 0, 0, "teapot", 0.2);
        break;
      }
      case G::kKitchenTable: {
        p.members.push_back(Mem(Id("kitchen_table"), 0, 0, 0));
        for (int side : {-1, 1}) {
          for (double y : {-0.3, 0.3}) {
            if (!rng_.Chance(0.7)) continue;
            const bool under = rng_.Chance(0.3);
            const double x = side * (0.4 + 0.18 + (under ? -0.12
                                                         : rng_.U(0.1, 0.2)));
            p.members.push_back(
                Mem(Id("stool"), x, y, rng_.U(-kPi, kPi)));
          }
        }
        const int mugs = rng_.Between(1, 3);
        for (int k = 0; k < mugs; ++k) AddFill(p, 0, 0, "mug", 1.0);
        AddFill(p, 0, 0, "teapot", 0.5);
        AddFill(p, 0, 0, "bottle", 0.4);
        AddFill(p, 0, 0, "small_plant", 0.2);
        break;
      }
      case G::kCounter: {
        p.members.push_back(Mem(Id("kitchen_counter"), 0, 0, 0));
        AddFill(p, 0, 0, "coffee_machine", 1.0,
                {.fx0 = 0, .fx1 = 0.6, .spread = 0.2});
        const int mugs = rng_.Between(1, 4);
        for (int k = 0; k < mugs; ++k) AddFill(p, 0, 0, "mug", 1.0);
        AddFill(p, 0, 0, "bottle", 0.5);
        break;
      }
      case G::kFridge:
        p.members.push_back(Mem(Id("fridge"), 0, 0, 0));
        break;
      case G::kLounge: {
        p.members.push_back(Mem(Id("coffee_table"), 0, 0, 0));
        p.members.push_back(Mem(Id("sofa"), -1.0, 0, 0));
        p.members.push_back(Mem(Id("armchair"), 0.2, 1.2, -kPi / 2));
        if (rng_.Chance(0.5)) {
          p.members.push_back(Mem(Id("armchair"), 0.2, -1.2, kPi / 2));
        }
        const int mugs = rng_.Between(0, 3);
        for (int k = 0; k < mugs; ++k) AddFill(p, 0, 0, "mug", 1.0);
        AddFill(p, 0, 0, "small_plant", 0.4);
        AddFill(p, 0, 0, "bottle", 0.3);
        AddFill(p, 0, 0, "laptop", 0.3);
        break;
      }
      case G::kShelf:
      case G::kShelfWide: {
        const int shelf = Id(g == G::kShelf ? "shelf" : "shelf_wide");
        p.members.push_back(Mem(shelf, 0, 0, 0));
        const auto& surfaces = M(shelf).surfaces;
        for (size_t s = 0; s + 1 < surfaces.size(); ++s) {
          const int n = rng_.Between(0, g == G::kShelf ? 2 : 3);
          for (int k = 0; k < n; ++k) {
            const double u = rng_.U();
            const char* what = u < 0.55   ? "book"
                               : u < 0.85 ? "binder"
                               : u < 0.93 ? "small_plant"
                                          : "mug";
            AddFill(p, 0, static_cast<int>(s), what, 1.0,
                    {.spread = (u < 0.85 ? 0.08 : kPi)});
          }
        }
        AddFill(p, 0, static_cast<int>(surfaces.size() - 1), "small_plant",
                0.3);
        break;
      }
      case G::kCabinet:
        p.members.push_back(Mem(Id("cabinet"), 0, 0, 0));
        AddFill(p, 0, 0, "small_plant", 0.4);
        AddFill(p, 0, 0, "printer", 0.15, {.yaw0 = kPi / 2, .spread = 0.03});
        AddFill(p, 0, 0, "binder", 0.3, {.spread = 0.1});
        break;
      case G::kDrawer:
        p.members.push_back(Mem(Id("drawer_cabinet"), 0, 0, 0));
        AddFill(p, 0, 0, "phone", 0.3);
        AddFill(p, 0, 0, "small_plant", 0.3);
        AddFill(p, 0, 0, "mug", 0.2);
        break;
      case G::kPlant:
        p.members.push_back(Mem(Id("plant"), 0, 0, rng_.U(-kPi, kPi)));
        break;
      case G::kBin:
        p.members.push_back(Mem(Id("bin"), 0, 0, rng_.U(-kPi, kPi)));
        break;
      case G::kWhiteboard:
        p.members.push_back(Mem(Id("whiteboard"), 0, 0, 0));
        break;
      case G::kPrinter:
        p.members.push_back(Mem(Id("printer"), 0, 0, 0));
        break;
      case G::kSofa:
        p.members.push_back(Mem(Id("sofa"), 0, 0, 0));
        break;
      case G::kArmchair:
        p.members.push_back(Mem(Id("armchair"), 0, 0, 0));
        break;
    }
    return p;
  }

  // A conference table with chairs along both long sides and at the ends.
  // The special one carries the named chairs and teapot_hover (Fig. 8).
  void ConferenceTable(GroupPlan& p, bool special) {
    p.members.push_back(Mem(Id("conference_table"), 0, 0, 0,
                            special ? "conference_table_fig8" : ""));
    for (int side : {1, -1}) {
      for (double y : {-1.05, -0.35, 0.35, 1.05}) {
        if (special && y == 0.35) {
          // Both face +x: the away chair has its back to the table, the
          // opposite chair looks at the table (and at the away chair's back).
          Member m = ConferenceChairAt(0.6, y, side, false, 0.15,
                                       side > 0 ? "conference_chair_away"
                                                : "conference_chair_opposite");
          m.local.x = side * (0.6 + 0.225 + 0.15);
          m.local.y = y;
          m.local.yaw = 0;
          p.members.push_back(std::move(m));
          continue;
        }
        if (special && side > 0 && y == -0.35) {
          p.members.push_back(ConferenceChairAt(0.6, y, side, true, 0.25,
                                                "conference_chair_under"));
          continue;
        }
        if (!rng_.Chance(0.85)) continue;
        p.members.push_back(
            ConferenceChairAt(0.6, y, side, rng_.Chance(0.3), 0.25));
      }
    }
    for (int end : {1, -1}) {
      if (!rng_.Chance(0.6)) continue;
      const double y = end * (1.5 + 0.225 + rng_.U(0.1, 0.25));
      p.members.push_back(Mem(Id("conference_chair"), rng_.U(-0.05, 0.05), y,
                              -end * kPi / 2 + rng_.U(-0.1, 0.1)));
    }
    if (special) {
      AddFill(p, 0, 0, "teapot", 1.0,
              {.fx0 = 0.3, .fx1 = 0.7, .name = "teapot_hover", .hover = 0.5});
    }
    const int mugs = rng_.Between(2, 5);
    for (int k = 0; k < mugs; ++k) AddFill(p, 0, 0, "mug", 1.0);
    const int bottles = rng_.Between(1, 3);
    for (int k = 0; k < bottles; ++k) AddFill(p, 0, 0, "bottle", 1.0);
    AddFill(p, 0, 0, "laptop", 0.5);
    AddFill(p, 0, 0, "laptop", 0.3);
    AddFill(p, 0, 0, "phone", 0.4);
    if (!special) AddFill(p, 0, 0, "teapot", 0.4);
    AddFill(p, 0, 0, "small_plant", 0.3);
  }

  // The named instances of the first floor (see the file comment).
  void PlaceSpecials() {
    // Straddlers, centred on walls, first, so nothing is in their way.
    PlaceFixed(Id("plant"), {2.5, 7.0, 0.3}, "plant_straddle", {0, 9});
    PlaceFixed(Id("bin"), {15.5, 10.0, 0.0}, "bin_straddle", {12, 9});
    PlaceFixed(Id("shelf"), {10.0, 3.5, 0.0}, "shelf_straddle", {1, 2});

    GroupPlan fig11;
    fig11.fixed_yaw = true;
    fig11.yaw = 0.25;
    fig11.attempts = 1000;
    fig11.members.push_back(Mem(Id("desk"), 0, 0, 0, "desk_fig11"));
    fig11.members.push_back(OfficeChairAt(0.0, true, "chair_under_desk"));
    AddFill(fig11, 0, 0, "teapot", 1.0, {.name = "teapot_on_desk"});
    AddFill(fig11, 0, 0, "mug", 1.0, {.name = "mug_fig11"});
    AddFill(fig11, 0, 0, "laptop", 1.0);
    if (!PlaceGroup(0, fig11, true)) {
      throw std::logic_error("could not place desk_fig11");
    }
    rooms_[0].next_group = 1;

    GroupPlan fig8;
    fig8.attempts = 1000;
    ConferenceTable(fig8, true);
    if (!PlaceGroup(3, fig8, true)) {
      throw std::logic_error("could not place conference_table_fig8");
    }
    rooms_[3].next_group = 1;
  }

  void PlaceFixed(int model, Pose2 floor_pose, std::string name,
                  std::vector<int> rooms) {
    Item it;
    it.name = std::move(name);
    it.model = model;
    it.pose = {floor_pose.x + fx_, floor_pose.y + fy_, floor_pose.yaw};
    it.z = fz_;
    it.joints = DefaultJoints(model);
    const Obb2 o = MakeObb(M(model).foot, it.pose);
    for (int r : rooms) rooms_[static_cast<size_t>(r)].occupied.push_back(o);
    AddItem(std::move(it), rooms.front());
  }

  void AddItem(Item it, int room) {
    const int index = static_cast<int>(items_.size());
    const ModelInfo& m = M(it.model);
    if (!m.surfaces.empty() && it.support < 0) {
      Support s{index, it.model, it.pose, it.z, {}};
      s.occupied.resize(m.surfaces.size());
      rooms_[static_cast<size_t>(room)].supports.push_back(
          static_cast<int>(supports_.size()));
      supports_.push_back(std::move(s));
      support_of_item_[index] = static_cast<int>(supports_.size()) - 1;
    }
    items_.push_back(std::move(it));
  }

  bool FitsRoom(const RoomState& room, const Obb2& o) const {
    const Rect2 b = Bounds(o);
    for (const Rect2& c : room.cells) {
      if (Within(b, c, kWallMargin)) {
        for (const Obb2& other : room.occupied) {
          if (Overlap(o, other, kClearance)) return false;
        }
        return true;
      }
    }
    return false;
  }

  bool PlaceGroup(size_t r, const GroupPlan& plan, bool all_fills = false) {
    RoomState& room = rooms_[r];
    double total = 0;
    for (const Rect2& c : room.cells) total += c.area();
    std::vector<Obb2> boxes(plan.members.size());
    for (int attempt = 0; attempt < plan.attempts; ++attempt) {
      // A cell by area, a position in it, a yaw near a quarter turn.
      double pick = rng_.U() * total;
      const Rect2* cell = &room.cells.back();
      for (const Rect2& c : room.cells) {
        if (pick < c.area()) {
          cell = &c;
          break;
        }
        pick -= c.area();
      }
      const Pose2 anchor{
          rng_.U(cell->x0, cell->x1), rng_.U(cell->y0, cell->y1),
          plan.fixed_yaw ? plan.yaw
                         : NormalizeAngle(rng_.Pick(4) * kPi / 2 +
                                          rng_.U(-0.2, 0.2))};
      bool ok = true;
      for (size_t i = 0; i < plan.members.size() && ok; ++i) {
        const Member& m = plan.members[i];
        boxes[i] = MakeObb(M(m.model).foot, Compose(anchor, m.local));
        ok = FitsRoom(room, boxes[i]);
      }
      if (!ok) continue;
      std::vector<int> member_item(plan.members.size());
      for (size_t i = 0; i < plan.members.size(); ++i) {
        const Member& m = plan.members[i];
        Item it;
        it.name = m.name.empty() ? NextName(m.model) : m.name;
        it.model = m.model;
        it.pose = Compose(anchor, m.local);
        it.pose.yaw = NormalizeAngle(it.pose.yaw);
        it.z = room.oz;
        it.joints = m.joints;
        member_item[i] = static_cast<int>(items_.size());
        AddItem(std::move(it), static_cast<int>(r));
      }
      for (const Obb2& b : boxes) room.occupied.push_back(b);
      for (const Fill& f : plan.fills) {
        const int item = member_item[static_cast<size_t>(f.member)];
        const bool placed = PlaceOnSurface(support_of_item_.at(item), f);
        if (!placed && all_fills && !f.name.empty()) {
          throw std::logic_error("could not place " + f.name);
        }
      }
      return true;
    }
    return false;
  }

  bool PlaceOnSurface(int support_index, const Fill& f, int attempts = 30) {
    Support& sup = supports_[static_cast<size_t>(support_index)];
    const Surface& s = M(sup.model).surfaces[static_cast<size_t>(f.surface)];
    const ModelInfo& m = M(f.model);
    if (m.height + f.hover > s.clearance - 0.005) return false;
    std::vector<Obb2>& occ = sup.occupied[static_cast<size_t>(f.surface)];
    for (int attempt = 0; attempt < attempts; ++attempt) {
      Rect2 rect;
      if (s.radius > 0) {
        rect = {-s.radius, s.radius, -s.radius, s.radius};
      } else {
        double total = 0;
        for (const Rect2& r : s.rects) total += r.area();
        double pick = rng_.U() * total;
        rect = s.rects.back();
        for (const Rect2& r : s.rects) {
          if (pick < r.area()) {
            rect = r;
            break;
          }
          pick -= r.area();
        }
      }
      const double w = rect.x1 - rect.x0;
      const Pose2 local{rng_.U(rect.x0 + w * f.fx0, rect.x0 + w * f.fx1),
                        rng_.U(rect.y0, rect.y1),
                        f.yaw0 + rng_.U(-f.spread, f.spread)};
      const Obb2 o = MakeObb(m.foot, local);
      if (s.radius > 0) {
        bool inside = true;
        for (int cx : {-1, 1}) {
          for (int cy : {-1, 1}) {
            const double px = o.cx + cx * o.hx * o.c - cy * o.hy * o.s;
            const double py = o.cy + cx * o.hx * o.s + cy * o.hy * o.c;
            inside &= std::hypot(px, py) <= s.radius - 0.01;
          }
        }
        if (!inside) continue;
      } else if (!Within(Bounds(o), rect, 0.01)) {
        continue;
      }
      bool free = true;
      for (const Obb2& other : occ) {
        if (Overlap(o, other, kSurfaceClearance)) {
          free = false;
          break;
        }
      }
      if (!free) continue;
      occ.push_back(o);
      Item it;
      it.name = f.name.empty() ? NextName(f.model) : f.name;
      it.model = f.model;
      it.support = support_index;
      it.local = {local.x, local.y, NormalizeAngle(local.yaw)};
      it.local_z = s.z + f.hover;
      it.pose = Compose(sup.pose, local);
      it.pose.yaw = NormalizeAngle(it.pose.yaw);
      it.z = sup.z + it.local_z;
      it.joints = DefaultJoints(f.model);
      items_.push_back(std::move(it));
      return true;
    }
    return false;
  }

  bool FillSurface(size_t r) {
    const RoomState& room = rooms_[r];
    if (room.supports.empty()) return false;
    const int sup = room.supports[static_cast<size_t>(
        rng_.Pick(static_cast<int>(room.supports.size())))];
    const ModelInfo& m = M(supports_[static_cast<size_t>(sup)].model);
    Fill f;
    f.surface = rng_.Pick(static_cast<int>(m.surfaces.size()));
    const bool shelf = m.cls == "Shelf";
    const double u = rng_.U();
    f.model = Id(shelf ? (u < 0.6 ? "book" : "binder")
                       : (u < 0.5 ? "mug" : u < 0.8 ? "bottle" : "phone"));
    if (shelf) f.spread = 0.08;
    return PlaceOnSurface(sup, f, 10);
  }

  bool FillFloor(size_t r) {
    GroupPlan p = Plan(rng_.Chance(0.5) ? G::kPlant : G::kBin);
    p.attempts = 20;
    return PlaceGroup(r, p);
  }

  const Catalogue& cat_;
  Rng rng_;
  long long floor_index_;
  std::vector<long long>& counters_;
  double fx_ = 0, fy_ = 0, fz_ = 0;
  std::vector<RoomState> rooms_;
  std::vector<Item> items_;
  std::vector<Support> supports_;
  std::map<int, int> support_of_item_;
};

// ---------------------------------------------------------------------------
// Relations: the maintained specs a user of an office map wants.

Node Bool(bool v) {
  Node n;
  n.kind = Node::Kind::kNumber;  // written verbatim, like a number
  n.text = v ? "true" : "false";
  return n;
}

Node Selector(const char* key, const char* value, const char* geometry) {
  Node s = Map(true);
  s.Add(key, Str(value));
  s.Add("geometry", Str(geometry));
  return s;
}

Node Spec(const char* name, const char* test, Node subject, Node object,
          std::vector<std::pair<const char*, Node>> params = {}) {
  Node n = Map(false);
  n.Add("name", Str(name));
  n.Add("test", Str(test));
  n.Add("subject", std::move(subject));
  n.Add("object", std::move(object));
  for (auto& [k, v] : params) n.Add(k, std::move(v));
  return n;
}

Node Relations(bool bind_specs) {
  Node r = List(false);
  auto cls = [](const char* c, const char* g) {
    return Selector("class", c, g);
  };
  // Room inventory, as in the paper's Table 4 (BB2D in BB2D), and in 3D
  // against the room's extruded polygon (exact for the L-shaped rooms).
  r.Push(Spec("object_in_room", "in", cls("Object", "aabb2d"),
              cls("Room", "aabb2d"), {{"mode", Str("strict")}}));
  r.Push(Spec("object_in_room_3d", "inside", cls("Object", "aabb3d"),
              cls("Room", "body"), {{"mode", Str("strict")}}));
  // Straddlers: they intersect two rooms and are inside none.
  r.Push(Spec("object_intersects_room", "intersects", cls("Object", "obb3d"),
              cls("Room", "body")));
  r.Push(Spec("room_contains_plant", "contains", cls("Room", "hull2d"),
              cls("Plant", "hull2d"), {{"mode", Str("strict")}}));
  // Support: the paper's is-on (strict above plus a gap), Fig. 15.
  r.Push(Spec("object_on_table", "on", cls("Object", "aabb3d"),
              cls("Table", "aabb3d"), {{"gap", Num(0.02)}}));
  r.Push(Spec("mug_on_table", "on", cls("Mug", "aabb3d"),
              cls("Table", "aabb3d"), {{"gap", Num(0.02)}}));
  r.Push(Spec("monitor_on_desk", "on", cls("Monitor", "aabb3d"),
              cls("DeskTable", "aabb3d"), {{"gap", Num(0.02)}}));
  r.Push(Spec("laptop_on_table", "on", cls("Laptop", "aabb3d"),
              cls("Table", "aabb3d"), {{"gap", Num(0.02)}}));
  r.Push(Spec("teapot_on_table", "on", cls("Teapot", "aabb3d"),
              cls("Table", "aabb3d"), {{"gap", Num(0.02)}}));
  r.Push(Spec("teapot_above_table", "above", cls("Teapot", "aabb3d"),
              cls("Table", "aabb3d"),
              {{"model", Str("projection")},
               {"mode", Str("strict")},
               {"scale", Num(1.0)}}));
  // Shelf boards are links: per-link evaluation finds the board under a book.
  r.Push(Spec("item_on_shelf_board", "on", cls("Object", "aabb3d"),
              cls("Shelf", "aabb3d"),
              {{"gap", Num(0.02)}, {"per_link", Bool(true)}}));
  // Chairs and tables (Fig. 8 and Fig. 11).
  r.Push(Spec("chair_near_table", "within_range", cls("Chair", "position2d"),
              cls("Table", "hull2d"), {{"range", Num(1.0)}}));
  r.Push(Spec("chair_in_front_of_table", "in_front_of", cls("Chair", "obb2d"),
              cls("Table", "obb2d"),
              {{"model", Str("projection")},
               {"mode", Str("relaxed")},
               {"scale", Num(1.0)}}));
  r.Push(Spec("table_behind_chair", "behind", cls("Table", "obb2d"),
              cls("Chair", "obb2d"),
              {{"model", Str("projection")},
               {"mode", Str("relaxed")},
               {"scale", Num(1.0)}}));
  r.Push(Spec("chair_table_boxes_intersect", "intersects",
              cls("Chair", "obb3d"), cls("Table", "obb3d")));
  r.Push(Spec("chair_table_links_intersect", "intersects",
              cls("Chair", "obb3d"), cls("Table", "obb3d"),
              {{"per_link", Bool(true)}}));
  // The paper's Fig. 6 query (chairs and mugs on 3D hulls), kept as a range.
  r.Push(Spec("mug_near_office_chair", "within_range", cls("Mug", "hull3d"),
              cls("OfficeChair", "hull3d"), {{"range", Num(1.0)}}));
  if (!bind_specs) return r;
  // Topological restructuring (paper 4.2, Figs. 14-15): what stands on a
  // table or on a cabinet or shelf rides with it, and what is inside a
  // cabinet's or shelf's box (books and binders on the boards) moves with it.
  r.Push(Spec("rides_on_table", "on", cls("Object", "aabb3d"),
              cls("Table", "aabb3d"), {{"gap", Num(0.02)}, {"bind", Bool(true)}}));
  r.Push(Spec("rides_on_storage", "on", cls("Object", "aabb3d"),
              cls("Storage", "aabb3d"),
              {{"gap", Num(0.02)}, {"bind", Bool(true)}}));
  r.Push(Spec("stored_in_storage", "inside", cls("Object", "aabb3d"),
              cls("Storage", "aabb3d"),
              {{"mode", Str("strict")}, {"bind", Bool(true)}}));
  return r;
}

Node Taxonomy(const Catalogue& cat) {
  Node t = Map(false);
  const std::pair<const char*, const char*> classes[] = {
      {"Object", nullptr},        {"Furniture", "Object"},
      {"Table", "Furniture"},     {"DeskTable", "Table"},
      {"ConferenceTable", "Table"}, {"RoundTable", "Table"},
      {"CoffeeTable", "Table"},   {"KitchenTable", "Table"},
      {"Seat", "Furniture"},      {"Chair", "Seat"},
      {"OfficeChair", "Chair"},   {"ConferenceChair", "Chair"},
      {"Stool", "Chair"},         {"Sofa", "Seat"},
      {"Armchair", "Seat"},       {"Storage", "Furniture"},
      {"Shelf", "Storage"},       {"Cabinet", "Storage"},
      {"Counter", "Furniture"},   {"Device", "Object"},
      {"Monitor", "Device"},      {"Laptop", "Device"},
      {"Keyboard", "Device"},     {"Mouse", "Device"},
      {"Phone", "Device"},        {"PC", "Device"},
      {"Printer", "Device"},      {"Lamp", "Device"},
      {"DeskLamp", "Lamp"},       {"Appliance", "Device"},
      {"Fridge", "Appliance"},    {"CoffeeMachine", "Appliance"},
      {"Container", "Object"},    {"Mug", "Container"},
      {"Teapot", "Container"},    {"Bottle", "Container"},
      {"Bin", "Container"},       {"Plant", "Object"},
      {"Book", "Object"},         {"Binder", "Object"},
      {"Whiteboard", "Object"},   {"Room", nullptr},
      {"Office", "Room"},         {"ConferenceRoom", "Room"},
      {"Kitchen", "Room"},        {"Corridor", "Room"},
      {"ComputerLab", "Room"},    {"SeminarRoom", "Room"},
      {"PrinterRoom", "Room"},    {"Lounge", "Room"}};
  std::map<std::string, bool> known;
  for (const auto& [c, parent] : classes) {
    t.Add(c, parent ? Str(parent) : Null());
    known[c] = true;
  }
  for (const auto& m : cat.objects) {
    if (!known.count(m.cls)) throw std::logic_error("class " + m.cls);
  }
  for (const auto& m : cat.rooms) {
    if (!known.count(m.info.cls)) throw std::logic_error("class " + m.info.cls);
  }
  return t;
}

// ---------------------------------------------------------------------------
// The streaming writer.

class Output {
 public:
  explicit Output(std::FILE* f) : file_(f) { buf_.reserve(kChunk + 4096); }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  std::string& buf() { return buf_; }
  void MaybeFlush() {
    if (buf_.size() >= kChunk) Flush();
  }
  void Flush() {
    if (!buf_.empty() &&
        std::fwrite(buf_.data(), 1, buf_.size(), file_) != buf_.size()) {
      throw std::runtime_error("write failed");
    }
    bytes_ += buf_.size();
    buf_.clear();
  }
  size_t bytes() const { return bytes_ + buf_.size(); }

 private:
  static constexpr size_t kChunk = 1 << 20;
  std::FILE* file_;
  std::string buf_;
  size_t bytes_ = 0;
};

struct Options {
  uint64_t seed = 1;
  long long objects = 300;
  std::string output = "-";
  std::string format;
  long long per_floor = 300;
  long long floors_per_building = 10;
  bool bind = false;
  bool bind_specs = false;
  bool progress = true;
};

class SceneWriter {
 public:
  SceneWriter(const Catalogue& cat, const Options& opt, Format f, Output& out)
      : cat_(cat), opt_(opt), f_(f), out_(out) {}

  void Write() {
    std::string& b = out_.buf();
    TreeWriter tw(b, f_);
    const bool y = f_ == Format::kYaml;
    if (y) {
      b += "# Office scene of semap (the paper's section 3.7 data set), "
           "written by\n# semap-office-gen --seed " +
           std::to_string(opt_.seed) + " --objects " +
           std::to_string(opt_.objects) + (opt_.bind ? " --bind" : "") +
           (opt_.bind_specs ? " --bind-specs" : "") +
           ". Named instances: see\n# examples/office/README.md "
           "(teapot_hover, conference_chair_away, chair_under_desk, "
           "...).\nsemap: 1\ntaxonomy:\n";
      tw.Block(Taxonomy(cat_), 2);
      b += "models:\n";
    } else {
      b += "{\n  \"semap\": 1,\n  \"taxonomy\": ";
      tw.Block(Taxonomy(cat_), 2);
      b += ",\n  \"models\": ";
    }
    Node models = List(false);
    for (const auto& m : cat_.rooms) models.Push(m.info.node);
    for (const auto& m : cat_.objects) models.Push(m.node);
    tw.Block(models, 2);
    b += y ? "instances:\n" : ",\n  \"instances\": [\n";
    out_.MaybeFlush();
    WriteInstances();
    b += y ? "relations:\n" : "\n  ],\n  \"relations\": ";
    tw.Block(Relations(opt_.bind_specs), 2);
    WriteRules(y);
    out_.Flush();
  }

  long long written() const { return written_; }

  // The office rules (docs/rules.md): rooms classified by their contents,
  // workplaces and free desks, in_room through `on` chains.
  static const std::vector<std::string>& OfficeRules() {
    static const std::vector<std::string> kRules = {
        "ComputerLab(r) :- Room(r), count(p : object_in_room(p, r), PC(p)) >= 3.",
        "Office(r) :- Room(r), object_in_room(d, r), DeskTable(d), not ComputerLab(r).",
        "ConferenceRoom(r) :- Room(r), object_in_room(t, r), ConferenceTable(t), "
        "count(c : object_in_room(c, r), Chair(c)) >= 4.",
        "Kitchen(r) :- Room(r), object_in_room(f, r), Fridge(f).",
        "StorageRoom(r) :- Room(r), object_in_room(s, r), Storage(s), not Office(r), "
        "not ComputerLab(r), not ConferenceRoom(r), not Kitchen(r).",
        "Workplace(d) :- DeskTable(d), chair_near_table(c, d), monitor_on_desk(m, d).",
        "in_room(x, r) :- object_in_room(x, r).",
        "in_room(x, r) :- object_on_table(x, t), in_room(t, r).",
        "occupied(d) :- DeskTable(d), laptop_on_table(l, d).",
        "free_desk(d, r) :- Workplace(d), in_room(d, r), not occupied(d).",
    };
    return kRules;
  }

  void WriteRules(bool yaml) {
    std::string& b = out_.buf();
    if (yaml) {
      b += "rules:\n";
      for (const std::string& r : OfficeRules()) b += "  - '" + r + "'\n";
      return;
    }
    b += ",\n  \"rules\": [";
    for (size_t i = 0; i < OfficeRules().size(); ++i) {
      b += std::string(i ? "," : "") + "\n    \"" + OfficeRules()[i] + "\"";
    }
    b += "\n  ]\n}\n";
  }
  long long floors() const { return floors_; }

 private:
  void WriteInstances() {
    const long long n = opt_.objects;
    const long long per = opt_.per_floor;
    const long long planned = std::max(1LL, (n + per - 1) / per);
    const long long buildings =
        (planned + opt_.floors_per_building - 1) / opt_.floors_per_building;
    const long long grid = static_cast<long long>(
        std::ceil(std::sqrt(static_cast<double>(buildings))));
    std::vector<long long> counters(cat_.objects.size(), 0);
    const bool show = opt_.progress && isatty(STDERR_FILENO);
    long long remaining = n;
    for (long long g = 0; remaining > 0; ++g) {
      const long long left = std::max(1LL, planned - g);
      if (remaining < 19) {
        throw std::runtime_error(
            "cannot place the last " + std::to_string(remaining) +
            " instances: a floor needs its 18 rooms and at least one object");
      }
      const long long objects = std::min(
          remaining - 18,
          std::max(1LL, (remaining - 18 * left + left - 1) / left));
      const long long b = g / opt_.floors_per_building;
      const long long f = g % opt_.floors_per_building;
      FloorGenerator floor(cat_, opt_.seed, g,
                           static_cast<double>(b % grid) * kBuildingPitchX,
                           static_cast<double>(b / grid) * kBuildingPitchY,
                           static_cast<double>(f) * kFloorHeight, counters);
      floor.Generate(static_cast<size_t>(objects));
      for (size_t r = 0; r < floor.rooms().size(); ++r) {
        const RoomState& room = floor.rooms()[r];
        WriteInstance(room.name, cat_.rooms[r].info.name, nullptr, room.ox,
                      room.oy, room.oz, 0, nullptr);
      }
      for (const Item& it : floor.items()) {
        const ModelInfo& m = cat_.model(it.model);
        if (opt_.bind && it.support >= 0) {
          const Support& s =
              floor.supports()[static_cast<size_t>(it.support)];
          const std::string& parent =
              floor.items()[static_cast<size_t>(s.item)].name;
          WriteInstance(it.name, m.name, &parent, it.local.x, it.local.y,
                        it.local_z, it.local.yaw, &it);
        } else {
          WriteInstance(it.name, m.name, nullptr, it.pose.x, it.pose.y, it.z,
                        it.pose.yaw, &it);
        }
      }
      remaining -= 18 + static_cast<long long>(floor.items().size());
      ++floors_;
      if (show && (g % 16 == 0 || remaining == 0)) {
        std::fprintf(stderr, "\rsemap-office-gen: %lld / %lld instances",
                     written_, n);
        if (remaining == 0) std::fprintf(stderr, "\n");
      }
    }
  }

  void WriteInstance(const std::string& name, const std::string& model,
                     const std::string* parent, double x, double y, double z,
                     double yaw, const Item* item) {
    std::string& b = out_.buf();
    const bool yml = f_ == Format::kYaml;
    if (yml) {
      b += "  - {";
    } else {
      if (written_ > 0) b += ",\n";
      b += "    {";
    }
    AppendKey(b, "name", f_);
    AppendString(b, name, f_);
    b += ", ";
    AppendKey(b, "model", f_);
    AppendString(b, model, f_);
    if (parent) {
      b += ", ";
      AppendKey(b, "parent", f_);
      AppendString(b, *parent, f_);
    }
    b += ", ";
    AppendKey(b, "pose", f_);
    b += '{';
    AppendKey(b, "xyz", f_);
    b += '[';
    AppendNum(b, x);
    b += ", ";
    AppendNum(b, y);
    b += ", ";
    AppendNum(b, z);
    b += "], ";
    AppendKey(b, "rpy", f_);
    b += "[0, 0, ";
    AppendNum(b, yaw);
    b += "]}";
    if (item && !item->joints.empty()) {
      const ModelInfo& m = cat_.model(item->model);
      b += ", ";
      AppendKey(b, "joints", f_);
      b += '{';
      for (size_t j = 0; j < item->joints.size(); ++j) {
        if (j) b += ", ";
        AppendKey(b, m.joints[j], f_);
        AppendNum(b, item->joints[j]);
      }
      b += '}';
    }
    b += yml ? "}\n" : "}";
    ++written_;
    out_.MaybeFlush();
  }

  const Catalogue& cat_;
  const Options& opt_;
  Format f_;
  Output& out_;
  long long written_ = 0;
  long long floors_ = 0;
};

int Run(int argc, char** argv) {
  Options opt;
  CLI::App app{
      "Writes the office scene of semap's examples (18 rooms a floor, 35 "
      "object models) as a YAML or JSON scene file."};
  app.add_option("--seed", opt.seed, "random seed")->capture_default_str();
  app.add_option("--objects", opt.objects,
                 "number of instances, rooms included (300: one floor)")
      ->capture_default_str()
      ->check(CLI::Range(60LL, 100000000LL));
  app.add_option("--output,-o", opt.output,
                 "output file, .yaml/.yml or .json; - for stdout")
      ->capture_default_str();
  app.add_option("--format", opt.format,
                 "yaml or json (default: from the file name; yaml for -)")
      ->check(CLI::IsMember({"yaml", "json"}));
  app.add_option("--per-floor", opt.per_floor,
                 "instances a floor holds at most, its 18 rooms included")
      ->capture_default_str()
      ->check(CLI::Range(60LL, 400LL));
  app.add_option("--floors-per-building", opt.floors_per_building,
                 "floors of a building before the next building starts")
      ->capture_default_str()
      ->check(CLI::Range(1LL, 1000LL));
  app.add_flag("--bind", opt.bind,
               "write objects that stand on a table or shelf with that as "
               "their parent frame (pose relative to it)");
  app.add_flag("--bind-specs", opt.bind_specs,
               "add relation specs with `bind: true` (rides_on_table, "
               "rides_on_storage, stored_in_storage) that re-parent what "
               "stands on or is stored in furniture under it");
  bool no_progress = false;
  app.add_flag("--no-progress", no_progress,
               "no progress on stderr (shown only when it is a terminal)");
  CLI11_PARSE(app, argc, argv);
  opt.progress = !no_progress;

  Format format = Format::kYaml;
  std::string fmt = opt.format;
  if (fmt.empty() && opt.output != "-") {
    auto ends = [&](const char* suffix) {
      const std::string s = suffix;
      return opt.output.size() >= s.size() &&
             opt.output.compare(opt.output.size() - s.size(), s.size(), s) ==
                 0;
    };
    if (ends(".json")) {
      fmt = "json";
    } else if (ends(".yaml") || ends(".yml")) {
      fmt = "yaml";
    } else {
      std::fprintf(stderr,
                   "semap-office-gen: --output %s: cannot tell the format "
                   "from the name; use .yaml, .yml or .json, or --format\n",
                   opt.output.c_str());
      return 2;
    }
  }
  if (fmt == "json") format = Format::kJson;

  std::FILE* file = stdout;
  if (opt.output != "-") {
    file = std::fopen(opt.output.c_str(), "wb");
    if (!file) {
      std::fprintf(stderr, "semap-office-gen: --output %s: cannot open: %s\n",
                   opt.output.c_str(), std::strerror(errno));
      return 1;
    }
  }
  try {
    const Catalogue cat = MakeCatalogue();
    Output out(file);
    SceneWriter writer(cat, opt, format, out);
    writer.Write();
    out.Flush();
    if (file != stdout && std::fclose(file) != 0) {
      throw std::runtime_error("closing the output failed");
    }
    if (writer.written() != opt.objects) {
      throw std::logic_error("wrote " + std::to_string(writer.written()) +
                             " instances, not " +
                             std::to_string(opt.objects));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "semap-office-gen: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace
}  // namespace semap::examples

int main(int argc, char** argv) { return semap::examples::Run(argc, argv); }
