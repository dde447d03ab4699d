// SPDX-License-Identifier: Apache-2.0
// Mesh file reading through CGAL's polygon-soup readers, with the checks
// CGAL 5.5 does not make on its own: file size and triangle limits before
// anything is allocated, binary-vs-ASCII STL decided by size (CGAL decides by
// a leading "solid" and, on a binary file whose header starts with "solid\t",
// keeps the garbage of its failed binary attempt), OBJ line elements (which
// CGAL rejects), PLY list counts wide enough to request gigabytes, OFF
// headers that claim more elements than the file can hold, indices out of
// range and non-finite coordinates. Binary STL is read here directly.
// COLLADA goes through assimp (its Collada importer only), flattened into one
// welded triangle mesh in the file's units converted to metres.
#include "core/geometry/mesh_io.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/error.h"

namespace semap {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Polygon = std::vector<std::size_t>;

// Bytes of one binary STL facet and of its header (80 bytes + count).
constexpr uint64_t kStlFacetBytes = 50;
constexpr uint64_t kStlHeaderBytes = 84;

[[noreturn]] void Fail(ErrorCode code, const std::string& path,
                       const std::string& message) {
  throw Error(code, path, message);
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(c));
  return s;
}

std::string ReadAll(const std::string& path, uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(ErrorCode::kFileNotFound, path, "cannot open mesh file");
  std::string data(size, '\0');
  in.read(data.data(), static_cast<std::streamsize>(size));
  if (static_cast<uint64_t>(in.gcount()) != size) {
    Fail(ErrorCode::kBadMesh, path, "could not read the whole file");
  }
  return data;
}

// Applies the triangle limit and refuses a mesh without triangles (`none`
// says why there are none).
void CheckTriangleCount(uint64_t num_triangles, const std::string& path,
                        const MeshLimits& limits, const std::string& none) {
  if (num_triangles > limits.max_triangles) {
    Fail(ErrorCode::kTooLarge, path,
         std::to_string(num_triangles) + " triangles exceed the limit of " +
             std::to_string(limits.max_triangles));
  }
  if (num_triangles == 0) Fail(ErrorCode::kBadMesh, path, none);
}

// Turns a polygon soup into a triangle mesh: fans polygons, checks indices
// and coordinates, applies the limits.
TriangleMesh SoupToMesh(const std::vector<Point>& points,
                        const std::vector<Polygon>& polygons,
                        const std::string& path, const MeshLimits& limits) {
  if (points.size() >= std::numeric_limits<uint32_t>::max()) {
    Fail(ErrorCode::kTooLarge, path,
         std::to_string(points.size()) + " vertices exceed 2^32 - 1");
  }
  uint64_t num_triangles = 0;
  for (const Polygon& p : polygons) {
    if (p.size() >= 3) num_triangles += p.size() - 2;
  }
  CheckTriangleCount(num_triangles, path, limits,
                     "mesh has no triangles (" + std::to_string(points.size()) +
                         " vertices, " + std::to_string(polygons.size()) +
                         " faces; a point cloud?)");
  TriangleMesh mesh;
  mesh.vertices.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 v(points[i].x(), points[i].y(), points[i].z());
    if (!v.allFinite()) {
      std::ostringstream os;
      os << "vertex " << i << " is not finite: [" << v.x() << ", " << v.y()
         << ", " << v.z() << "]";
      Fail(ErrorCode::kBadMesh, path, os.str());
    }
    mesh.vertices.push_back(v);
  }
  mesh.triangles.reserve(num_triangles);
  for (size_t f = 0; f < polygons.size(); ++f) {
    const Polygon& p = polygons[f];
    for (size_t idx : p) {
      if (idx >= points.size()) {
        // Negative OBJ indices arrive here wrapped around.
        Fail(ErrorCode::kBadMesh, path,
             "face " + std::to_string(f) + " refers to vertex " +
                 std::to_string(static_cast<int64_t>(idx)) +
                 " (0-based) but there are only " +
                 std::to_string(points.size()) + " vertices");
      }
    }
    for (size_t k = 2; k < p.size(); ++k) {
      mesh.triangles.push_back({static_cast<uint32_t>(p[0]),
                                static_cast<uint32_t>(p[k - 1]),
                                static_cast<uint32_t>(p[k])});
    }
  }
  return mesh;
}

float ReadFloatLe(const char* p) {
  uint32_t bits = static_cast<uint32_t>(static_cast<unsigned char>(p[0])) |
                  static_cast<uint32_t>(static_cast<unsigned char>(p[1])) << 8 |
                  static_cast<uint32_t>(static_cast<unsigned char>(p[2]))
                      << 16 |
                  static_cast<uint32_t>(static_cast<unsigned char>(p[3])) << 24;
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

uint32_t ReadU32Le(const char* p) {
  return static_cast<uint32_t>(static_cast<unsigned char>(p[0])) |
         static_cast<uint32_t>(static_cast<unsigned char>(p[1])) << 8 |
         static_cast<uint32_t>(static_cast<unsigned char>(p[2])) << 16 |
         static_cast<uint32_t>(static_cast<unsigned char>(p[3])) << 24;
}

// Binary STL; vertices with identical coordinates are welded (as CGAL does).
TriangleMesh ReadBinaryStl(const std::string& path, uint64_t n,
                           const MeshLimits& limits, uint64_t size) {
  if (n > limits.max_triangles) {
    Fail(ErrorCode::kTooLarge, path,
         "binary STL has " + std::to_string(n) +
             " triangles, more than the limit of " +
             std::to_string(limits.max_triangles));
  }
  if (n == 0) Fail(ErrorCode::kBadMesh, path, "binary STL has no triangles");
  const std::string data = ReadAll(path, size);
  struct KeyHash {
    size_t operator()(const std::array<float, 3>& k) const {
      uint32_t b[3];
      std::memcpy(b, k.data(), sizeof b);
      return (size_t{b[0]} * 73856093u) ^ (size_t{b[1]} * 19349663u) ^
             (size_t{b[2]} * 83492791u);
    }
  };
  std::unordered_map<std::array<float, 3>, uint32_t, KeyHash> index;
  index.reserve(n);
  TriangleMesh mesh;
  mesh.triangles.reserve(n);
  for (uint64_t t = 0; t < n; ++t) {
    const char* rec = data.data() + kStlHeaderBytes + t * kStlFacetBytes;
    std::array<uint32_t, 3> tri;
    for (int j = 0; j < 3; ++j) {
      std::array<float, 3> p;
      for (int c = 0; c < 3; ++c) {
        // + 0.0f folds -0 into 0 so that both weld.
        p[c] = ReadFloatLe(rec + 12 + 12 * j + 4 * c) + 0.0f;
      }
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) ||
          !std::isfinite(p[2])) {
        std::ostringstream os;
        os << "triangle " << t << " has a non-finite vertex [" << p[0] << ", "
           << p[1] << ", " << p[2] << "]";
        Fail(ErrorCode::kBadMesh, path, os.str());
      }
      auto [it, inserted] =
          index.emplace(p, static_cast<uint32_t>(mesh.vertices.size()));
      if (inserted) mesh.vertices.emplace_back(p[0], p[1], p[2]);
      tri[j] = it->second;
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

TriangleMesh ReadStl(const std::string& path, uint64_t size,
                     const MeshLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(ErrorCode::kFileNotFound, path, "cannot open mesh file");
  if (size >= kStlHeaderBytes) {
    char header[kStlHeaderBytes];
    in.read(header, kStlHeaderBytes);
    const uint64_t n = ReadU32Le(header + 80);
    if (kStlHeaderBytes + kStlFacetBytes * n == size) {
      return ReadBinaryStl(path, n, limits, size);
    }
    in.clear();
    in.seekg(0);
  }
  // Why it is not binary, for the messages below.
  std::string why = "file of " + std::to_string(size) + " bytes";
  if (size >= kStlHeaderBytes) {
    in.clear();
    in.seekg(80);
    char count[4];
    in.read(count, 4);
    const uint64_t n = ReadU32Le(count);
    why += " is not binary STL (its header claims " + std::to_string(n) +
           " triangles, which needs " +
           std::to_string(kStlHeaderBytes + kStlFacetBytes * n) + " bytes)";
  } else {
    why += " is too short for binary STL";
  }
  in.clear();
  in.seekg(0);
  std::string word;
  in >> word;
  if (word.rfind("solid", 0) != 0) {
    Fail(ErrorCode::kBadMesh, path,
         why + " and not ASCII STL (it does not begin with \"solid\")");
  }
  in.clear();
  in.seekg(0);
  std::vector<Point> points;
  std::vector<std::array<std::size_t, 3>> facets;
  // The ASCII parser itself: CGAL's read_STL would first try binary for a
  // "solid\t" start and keep what that attempt read.
  if (!CGAL::IO::internal::parse_ASCII_STL(in, points, facets, false)) {
    Fail(ErrorCode::kBadMesh, path,
         why +
             " and malformed as ASCII STL (expected solid/facet/vertex/"
             "endfacet/endsolid with 3 vertices per facet)");
  }
  std::vector<Polygon> polygons;
  polygons.reserve(facets.size());
  for (const auto& f : facets) polygons.push_back({f[0], f[1], f[2]});
  return SoupToMesh(points, polygons, path, limits);
}

// True when the text has at least one face line.
bool HasObjFaces(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    size_t i = line.find_first_not_of(" \t");
    if (i != std::string::npos && line.compare(i, 2, "f ") == 0) return true;
  }
  return false;
}

TriangleMesh ReadObj(const std::string& path, uint64_t size,
                     const MeshLimits& limits) {
  // CGAL's reader rejects `l` (polyline) lines and splits face corners at
  // spaces only: drop the former and turn tabs into spaces.
  std::string raw = ReadAll(path, size);
  std::string text;
  text.reserve(raw.size());
  std::istringstream lines(raw);
  std::string line;
  while (std::getline(lines, line)) {
    std::replace(line.begin(), line.end(), '\t', ' ');
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t i = line.find_first_not_of(' ');
    if (i != std::string::npos && line.compare(i, 2, "l ") == 0) continue;
    text += line;
    text += '\n';
  }
  raw.clear();
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  std::istringstream in(text);
  if (!CGAL::IO::read_OBJ(in, points, polygons)) {
    if (!HasObjFaces(text)) {
      Fail(ErrorCode::kBadMesh, path, "OBJ has no faces (a point cloud?)");
    }
    Fail(ErrorCode::kBadMesh, path,
         "malformed OBJ (an unknown statement, a bad vertex or a face index "
         "out of range)");
  }
  return SoupToMesh(points, polygons, path, limits);
}

// True when `token` is a decimal number below `bound` (digits only).
bool IsIndexBelow(const std::string& token, uint64_t bound) {
  if (token.empty() || token.size() > 19) return false;
  uint64_t v = 0;
  for (char c : token) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<uint64_t>(c - '0');
  }
  return v < bound;
}

// A token for a message: at most 24 characters, unprintable ones as '?'.
std::string Printable(const std::string& token) {
  std::string out = token.substr(0, 24);
  for (char& c : out) {
    if (!std::isprint(static_cast<unsigned char>(c))) c = '?';
  }
  return out;
}

// Checks the PLY header for list counts that could request gigabytes.
void CheckPlyHeader(const std::string& path, uint64_t size) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
    Fail(ErrorCode::kBadMesh, path, "not a PLY file (no \"ply\" magic)");
  }
  bool has_element = false;
  for (int n = 0; std::getline(in, line) && n < 10000; ++n) {
    std::istringstream ls(line);
    std::string kw, type, count_type;
    ls >> kw;
    if (kw == "end_header") return;
    if (kw == "element") {
      // CGAL 5.5 loops over every item an element claims, even after the
      // data ran out: a file of S bytes holds fewer than S items.
      std::string name, count;
      ls >> name >> count;
      if (!IsIndexBelow(count, size)) {
        Fail(ErrorCode::kBadMesh, path,
             "PLY header line " + std::to_string(n + 2) + ": element \"" +
                 Printable(name) + "\" claims \"" + Printable(count) +
                 "\" items, not a number below the file's " +
                 std::to_string(size) + " bytes");
      }
      has_element = true;
    }
    if (kw != "property") continue;
    // CGAL 5.5 adds the property to the last element without checking that
    // there is one (undefined behaviour on an empty vector).
    if (!has_element) {
      Fail(ErrorCode::kBadMesh, path,
           "PLY header line " + std::to_string(n + 2) +
               " declares a property before any element");
    }
    ls >> type;
    if (type != "list") continue;
    ls >> count_type;
    static const char* const kSmall[] = {"uchar",  "uint8",  "char",  "int8",
                                         "ushort", "uint16", "short", "int16"};
    if (std::find(std::begin(kSmall), std::end(kSmall), count_type) ==
        std::end(kSmall)) {
      Fail(ErrorCode::kUnsupported, path,
           "PLY list count type \"" + count_type +
               "\" is not supported (use uchar or ushort)");
    }
  }
  Fail(ErrorCode::kBadMesh, path, "PLY header has no end_header");
}

TriangleMesh ReadPly(const std::string& path, uint64_t size,
                     const MeshLimits& limits) {
  CheckPlyHeader(path, size);
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(ErrorCode::kFileNotFound, path, "cannot open mesh file");
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  if (!CGAL::IO::read_PLY(in, points, polygons)) {
    Fail(ErrorCode::kBadMesh, path,
         "malformed PLY (bad header, truncated data or no vertex_indices)");
  }
  return SoupToMesh(points, polygons, path, limits);
}

// The non-empty lines of a text file with '#' comments removed, with their
// line numbers.
std::vector<std::pair<int, std::string>> DataLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::pair<int, std::string>> data;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    if (line.find_first_not_of(" \t\r\f\v") != std::string::npos) {
      data.emplace_back(n, line);
    }
  }
  return data;
}

// ASCII OFF, read here rather than by CGAL 5.5, which converts face indices
// through a double to an unsigned integer without a range check (undefined
// for a negative or huge index) and resizes a face to any corner count it
// reads. Each vertex and face starts on a line of its own; values after a
// record's numbers (colours, normals, texture coordinates) are ignored, as
// CGAL does.
TriangleMesh ReadAsciiOff(const std::string& path, uint64_t nv, uint64_t nf,
                          const MeshLimits& limits) {
  const std::vector<std::pair<int, std::string>> data = DataLines(path);
  // The counts follow the magic on its line or stand on the next one.
  size_t next = 1;
  {
    std::istringstream first(data.at(0).second);
    std::string magic, count;
    first >> magic;
    if (!(first >> count)) next = 2;
  }
  if (data.size() < next + nv + nf) {
    Fail(ErrorCode::kBadMesh, path,
         "truncated OFF: " + std::to_string(nv) + " vertices and " +
             std::to_string(nf) + " faces declared, " +
             std::to_string(data.size()) + " lines of data");
  }
  const auto bad = [&](size_t i, const std::string& what) {
    Fail(ErrorCode::kBadMesh, path,
         "OFF line " + std::to_string(data[i].first) + ": " + what);
  };
  std::vector<Point> points;
  points.reserve(nv);
  for (size_t i = next; i < next + nv; ++i) {
    std::istringstream ls(data[i].second);
    double c[3];
    for (double& x : c) {
      std::string token;
      ls >> token;
      char* end = nullptr;
      x = std::strtod(token.c_str(), &end);
      if (token.empty() || end != token.c_str() + token.size()) {
        bad(i, "vertex coordinate \"" + Printable(token) +
                   "\" is not a number");
      }
    }
    points.emplace_back(c[0], c[1], c[2]);
  }
  std::vector<Polygon> polygons;
  polygons.reserve(nf);
  for (size_t i = next + nv; i < next + nv + nf; ++i) {
    std::istringstream ls(data[i].second);
    std::string count;
    ls >> count;
    if (!IsIndexBelow(count, 1000)) {
      bad(i, "face corner count \"" + Printable(count) +
                 "\" is not a number below 1000");
    }
    Polygon polygon;
    for (int k = std::stoi(count); k > 0; --k) {
      std::string index;
      if (!(ls >> index)) bad(i, "fewer vertex indices than " + count);
      if (!IsIndexBelow(index, nv)) {
        bad(i, "vertex index \"" + Printable(index) +
                   "\" is not a number below " + std::to_string(nv));
      }
      polygon.push_back(std::stoull(index));
    }
    polygons.push_back(std::move(polygon));
  }
  return SoupToMesh(points, polygons, path, limits);
}

// Largest edge count of a binary OFF header (CGAL reads 2 x edges as an
// int).
constexpr uint64_t kMaxOffEdges = uint64_t{1} << 30;

// Reads the OFF counts and refuses those the file cannot hold, since the
// readers allocate them up front.
struct OffCounts {
  bool binary = false;
  uint64_t vertices = 0, faces = 0;
};

OffCounts CheckOffHeader(const std::string& path, uint64_t size,
                         const MeshLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  std::string token;
  auto next = [&]() -> bool {
    while (in >> token) {
      if (token[0] == '#') {
        std::string rest;
        std::getline(in, rest);
        continue;
      }
      return true;
    }
    return false;
  };
  if (!next() || token.size() < 3 ||
      token.compare(token.size() - 3, 3, "OFF") != 0) {
    Fail(ErrorCode::kBadMesh, path, "not an OFF file (no \"OFF\" magic)");
  }
  if (token.find('4') != std::string::npos || token[0] == 'n') {
    Fail(ErrorCode::kUnsupported, path,
         "OFF variant \"" + token + "\" is not supported (3D only)");
  }
  uint64_t nv = 0, nf = 0;
  const bool binary = next() && token == "BINARY";
  if (binary) {
    // Geomview's binary header is the line "OFF BINARY" (any of the
    // variants' letters before OFF); CGAL's reader parses any other layout
    // differently from this check, so refuse it.
    in.clear();
    in.seekg(0);
    std::string first;
    std::getline(in, first);  // leaves `in` at the counts
    if (first.size() < 10 ||
        first.compare(first.size() - 10, 10, "OFF BINARY") != 0 ||
        first.find_first_of(" \t#") != first.size() - 7) {
      Fail(ErrorCode::kBadMesh, path,
           "binary OFF must start with the line \"OFF BINARY\"");
    }
    // Three big-endian int32 counts: vertices, faces, edges.
    unsigned char b[12];
    in.read(reinterpret_cast<char*>(b), 12);
    if (in.gcount() != 12) Fail(ErrorCode::kBadMesh, path, "truncated OFF");
    const auto count = [&b](int i) {
      return uint64_t{b[i]} << 24 | uint64_t{b[i + 1]} << 16 |
             uint64_t{b[i + 2]} << 8 | b[i + 3];
    };
    nv = count(0);
    nf = count(4);
    // The edge count is not used, but CGAL's reader doubles it in an int
    // (found by fuzz_mesh_off): it must be a count a file could mean.
    if (count(8) > kMaxOffEdges) {
      Fail(ErrorCode::kBadMesh, path,
           "OFF header claims " + std::to_string(count(8)) +
               " edges, more than " + std::to_string(kMaxOffEdges));
    }
  } else {
    std::istringstream a(token);
    int64_t v = -1, f = -1;
    a >> v;
    in >> f;
    if (!a || !in || v < 0 || f < 0) {
      Fail(ErrorCode::kBadMesh, path, "OFF header has no valid counts");
    }
    nv = static_cast<uint64_t>(v);
    nf = static_cast<uint64_t>(f);
  }
  // Smallest records: "0 0 0\n" and "3 0 1 2\n".
  if (nv > size / 6 || nf > size / 8) {
    Fail(ErrorCode::kBadMesh, path,
         "OFF header claims " + std::to_string(nv) + " vertices and " +
             std::to_string(nf) + " faces, more than a file of " +
             std::to_string(size) + " bytes can hold");
  }
  if (nf > limits.max_triangles) {
    Fail(ErrorCode::kTooLarge, path,
         std::to_string(nf) + " faces exceed the limit of " +
             std::to_string(limits.max_triangles) + " triangles");
  }
  return {binary, nv, nf};
}

TriangleMesh ReadOff(const std::string& path, uint64_t size,
                     const MeshLimits& limits) {
  const OffCounts counts = CheckOffHeader(path, size, limits);
  if (!counts.binary) {
    return ReadAsciiOff(path, counts.vertices, counts.faces, limits);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(ErrorCode::kFileNotFound, path, "cannot open mesh file");
  std::vector<Point> points;
  std::vector<Polygon> polygons;
  if (!CGAL::IO::read_OFF(in, points, polygons)) {
    Fail(ErrorCode::kBadMesh, path, "malformed OFF");
  }
  return SoupToMesh(points, polygons, path, limits);
}


// True when the first kilobytes hold a <COLLADA element (any case), so that
// assimp never falls back to guessing another format from the content.
bool LooksLikeCollada(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(in.gcount()));
  return Lower(head).find("<collada") != std::string::npos;
}

// Checks what assimp 5.2.5 trusts: an index list (<p>, <vcount>, <v>, <h>)
// holding anything but digits makes its parser stop advancing and append
// indices until memory runs out, and a count="N" attribute is reserved up
// front. A file of S bytes holds fewer than S numbers.
void CheckColladaLists(const std::string& path, const std::string& xml) {
  const auto at = [](size_t pos) { return " at byte " + std::to_string(pos); };
  for (size_t pos = xml.find('<'); pos != std::string::npos;
       pos = xml.find('<', pos + 1)) {
    size_t name_end = pos + 1;
    while (name_end < xml.size() && std::isalpha(
               static_cast<unsigned char>(xml[name_end]))) {
      ++name_end;
    }
    const std::string name = xml.substr(pos + 1, name_end - pos - 1);
    if (name != "p" && name != "vcount" && name != "v" && name != "h") continue;
    const size_t open_end = xml.find('>', name_end);
    if (open_end == std::string::npos || xml[open_end - 1] == '/') continue;
    const size_t close = xml.find('<', open_end);
    for (size_t i = open_end + 1; i < close && i < xml.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(xml[i]);
      // Skin weights (<v>) may name joint -1, the bind shape.
      if (!std::isdigit(c) && !std::isspace(c) && !(name == "v" && c == '-')) {
        Fail(ErrorCode::kBadMesh, path,
             "malformed COLLADA: <" + name + ">" + at(pos) +
                 " must hold indices only, found '" +
                 std::string(1, static_cast<char>(c)) + "'" + at(i));
      }
    }
  }
  const std::string key = "count=\"";
  for (size_t pos = xml.find(key); pos != std::string::npos;
       pos = xml.find(key, pos + 1)) {
    const size_t v = pos + key.size();
    const size_t end = xml.find('"', v);
    const std::string value = xml.substr(v, end == std::string::npos
                                                ? std::string::npos
                                                : end - v);
    if (!IsIndexBelow(value, xml.size())) {
      Fail(ErrorCode::kBadMesh, path,
           "malformed COLLADA: count=\"" + value.substr(0, 24) + "\"" +
               at(pos) + " is not a number below the file's " +
               std::to_string(xml.size()) + " bytes");
    }
  }
}

// The values of every attribute `name`="..." (or '...') in the text (an attribute
// name is preceded by whitespace, so `id` does not match `url_id`).
std::vector<std::string> AttributeValues(const std::string& text,
                                         const std::string& name) {
  std::vector<std::string> values;
  const std::string key = name + "=";
  for (size_t pos = text.find(key); pos != std::string::npos;
       pos = text.find(key, pos + 1)) {
    const size_t q = pos + key.size();
    if (pos == 0 || !std::isspace(static_cast<unsigned char>(text[pos - 1])) ||
        q >= text.size() || (text[q] != '"' && text[q] != '\'')) {
      continue;
    }
    const size_t end = text.find(text[q], q + 1);  // the same quote closes
    if (end == std::string::npos) break;
    values.push_back(text.substr(q + 1, end - q - 1));
  }
  return values;
}

// The opening tags `<name ...` of the document, with their byte offsets
// (`name` followed by a space, '>' or '/', so <p> is not <polylist>).
std::vector<std::pair<size_t, std::string>> OpeningTags(const std::string& xml,
                                                        const std::string& name) {
  std::vector<std::pair<size_t, std::string>> out;
  const std::string open = "<" + name;
  for (size_t pos = xml.find(open); pos != std::string::npos;
       pos = xml.find(open, pos + 1)) {
    const size_t after = pos + open.size();
    if (after < xml.size() && xml[after] != '>' && xml[after] != '/' &&
        !std::isspace(static_cast<unsigned char>(xml[after]))) {
      continue;
    }
    const size_t end = xml.find('>', pos);
    out.emplace_back(pos, xml.substr(pos, end == std::string::npos
                                              ? std::string::npos
                                              : end - pos));
  }
  return out;
}

// assimp 5.2.5 follows an <instance_geometry>, <instance_node>,
// <instance_controller> or <instance_visual_scene> without a url="#id"
// through a null pointer, and reads an array or accessor without its
// (schema-required) count through one too (both found by fuzz_mesh_dae):
// each reference must name an id of the document, each array and accessor
// must say its count.
void CheckColladaReferences(const std::string& path, const std::string& xml) {
  const std::vector<std::string> id_list = AttributeValues(xml, "id");
  const std::set<std::string> ids(id_list.begin(), id_list.end());
  for (const char* name : {"instance_geometry", "instance_node",
                           "instance_controller", "instance_visual_scene"}) {
    for (const auto& [pos, tag] : OpeningTags(xml, name)) {
      const std::vector<std::string> url = AttributeValues(tag, "url");
      if (url.empty() || url[0].size() < 2 || url[0][0] != '#' ||
          ids.count(url[0].substr(1)) == 0) {
        Fail(ErrorCode::kBadMesh, path,
             std::string("malformed COLLADA: ") + name + " at byte " +
                 std::to_string(pos) +
                 " must have url=\"#id\" naming an element of the file");
      }
    }
  }
  for (const char* name : {"float_array", "int_array", "bool_array",
                           "Name_array", "IDREF_array", "accessor"}) {
    for (const auto& [pos, tag] : OpeningTags(xml, name)) {
      if (AttributeValues(tag, "count").empty()) {
        Fail(ErrorCode::kBadMesh, path,
             std::string("malformed COLLADA: ") + name + " at byte " +
                 std::to_string(pos) + " must have a count attribute");
      }
    }
  }
}

// COLLADA through assimp: node transforms and <unit meter="..."> are baked
// into the vertices (aiProcess_PreTransformVertices), polygons are
// triangulated, points and lines are dropped. <up_axis> is not applied: as
// RViz, MoveIt's geometric_shapes and Gazebo do, the file's coordinates are
// the link's coordinates (ROS meshes exported Y_UP, like the PR2 fingers in
// urdf_tutorial, are modelled in the link frame regardless). Identical
// positions are welded, as for binary STL.
TriangleMesh ReadDae(const std::string& path, uint64_t size,
                     const MeshLimits& limits) {
  if (!LooksLikeCollada(path)) {
    Fail(ErrorCode::kBadMesh, path,
         "not a COLLADA file (no <COLLADA> element at the start)");
  }
  const std::string xml = ReadAll(path, size);
  CheckColladaLists(path, xml);
  CheckColladaReferences(path, xml);
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Only geometry is wanted; skip what the importer would otherwise keep.
  importer.SetPropertyInteger(
      AI_CONFIG_PP_RVC_FLAGS,
      aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
          aiComponent_COLORS | aiComponent_TEXCOORDS |
          aiComponent_BONEWEIGHTS | aiComponent_ANIMATIONS |
          aiComponent_TEXTURES | aiComponent_LIGHTS | aiComponent_CAMERAS |
          aiComponent_MATERIALS);
  const unsigned flags = aiProcess_ValidateDataStructure |
                         aiProcess_RemoveComponent | aiProcess_Triangulate |
                         aiProcess_PreTransformVertices |
                         aiProcess_SortByPType;
  const aiScene* scene = importer.ReadFile(path, flags);
  if (scene == nullptr) {
    Fail(ErrorCode::kBadMesh, path,
         std::string("malformed COLLADA: ") + importer.GetErrorString());
  }
  uint64_t num_triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      if (mesh->mFaces[f].mNumIndices == 3) ++num_triangles;
    }
  }
  CheckTriangleCount(num_triangles, path, limits,
                     "COLLADA file has no triangles (" +
                         std::to_string(scene->mNumMeshes) + " meshes)");
  struct KeyHash {
    size_t operator()(const std::array<double, 3>& k) const {
      size_t h = 0;
      for (double c : k) h = h * 1000003u ^ std::hash<double>()(c);
      return h;
    }
  };
  std::unordered_map<std::array<double, 3>, uint32_t, KeyHash> index;
  TriangleMesh out;
  out.triangles.reserve(num_triangles);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    std::vector<uint32_t> welded(mesh->mNumVertices);
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& v = mesh->mVertices[i];
      // + 0.0 folds -0 into 0 so that both weld.
      const std::array<double, 3> p = {double{v.x} + 0.0, double{v.y} + 0.0,
                                       double{v.z} + 0.0};
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) ||
          !std::isfinite(p[2])) {
        std::ostringstream os;
        os << "mesh " << m << " vertex " << i << " is not finite: [" << p[0]
           << ", " << p[1] << ", " << p[2] << "]";
        Fail(ErrorCode::kBadMesh, path, os.str());
      }
      auto [it, inserted] =
          index.emplace(p, static_cast<uint32_t>(out.vertices.size()));
      if (inserted) out.vertices.emplace_back(p[0], p[1], p[2]);
      welded[i] = it->second;
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // a point or a line
      std::array<uint32_t, 3> tri;
      for (int k = 0; k < 3; ++k) {
        // aiProcess_ValidateDataStructure has checked the range.
        tri[k] = welded[face.mIndices[k]];
      }
      out.triangles.push_back(tri);
    }
  }
  return out;
}

}  // namespace

TriangleMesh ReadMeshFile(const std::string& path, const MeshLimits& limits) {
  namespace fs = std::filesystem;
  const std::string ext = Lower(fs::path(path).extension().string());
  if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off" &&
      ext != ".dae") {
    Fail(ErrorCode::kUnsupported, path,
         "unsupported mesh extension \"" + ext +
             "\" (expected .stl, .obj, .ply, .off or .dae)");
  }
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    Fail(ErrorCode::kFileNotFound, path, "mesh file does not exist");
  }
  if (!fs::is_regular_file(st)) {
    Fail(ErrorCode::kFileNotFound, path, "mesh path is not a regular file");
  }
  const uint64_t size = fs::file_size(path, ec);
  if (ec) Fail(ErrorCode::kFileNotFound, path, "cannot read the file size");
  if (size > limits.max_file_bytes) {
    Fail(ErrorCode::kTooLarge, path,
         "file of " + std::to_string(size) + " bytes exceeds the limit of " +
             std::to_string(limits.max_file_bytes) + " bytes");
  }
  if (size == 0) Fail(ErrorCode::kBadMesh, path, "mesh file is empty");
  try {
    if (ext == ".stl") return ReadStl(path, size, limits);
    if (ext == ".obj") return ReadObj(path, size, limits);
    if (ext == ".ply") return ReadPly(path, size, limits);
    if (ext == ".dae") return ReadDae(path, size, limits);
    return ReadOff(path, size, limits);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    Fail(ErrorCode::kBadMesh, path,
         std::string("mesh reader failed: ") + e.what());
  }
}

void WriteOffFile(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path);
  if (!out) Fail(ErrorCode::kFileNotFound, path, "cannot open for writing");
  out.precision(17);
  out << "OFF\n"
      << mesh.vertices.size() << ' ' << mesh.triangles.size() << " 0\n";
  for (const Vec3& v : mesh.vertices) {
    out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  }
  for (const auto& t : mesh.triangles) {
    out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  out.flush();
  if (!out) Fail(ErrorCode::kBadValue, path, "writing the OFF file failed");
}

}  // namespace semap
