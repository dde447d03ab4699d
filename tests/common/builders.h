// SPDX-License-Identifier: Apache-2.0
// Small builders the test executables share: numbered names, poses (plain
// translations and seeded random rigid transforms), primitive shapes and
// links, and the YAML of the little scenes several tests load.
#pragma once

#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/common/pose.h"
#include "core/model/model.h"

namespace semap::test {

/** prefix + number, built by appending (GCC 12 warns falsely on
 * "literal" + std::to_string(...)). */
inline std::string Named(const char* prefix, long i) {
  std::string s(prefix);
  s += std::to_string(i);
  return s;
}

/** X_PF = a translation by (x, y, z). */
inline Transform Translation(double x, double y, double z) {
  return MakeTransform(Vec3(x, y, z), Mat3::Identity());
}

/** A random rigid transform: uniform rotation-ish quaternion, translation
 * in [-reach, reach]^3. Draws from the caller's seeded generator. */
inline Transform RandomTransform(std::mt19937& rng, double reach) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Quaterniond q(u(rng), u(rng), u(rng), u(rng));
  if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
  q.normalize();
  return MakeTransform(Vec3(reach * u(rng), reach * u(rng), reach * u(rng)),
                       q.toRotationMatrix());
}

/** A box of `size` placed at `origin` in its link. */
inline Shape BoxShape(const Vec3& size,
                      const Transform& origin = Transform::Identity()) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.size = size;
  s.origin = origin;
  return s;
}

/** A box of `size` centred at `at` in its link. */
inline Shape BoxShape(const Vec3& size, const Vec3& at) {
  return BoxShape(size, MakeTransform(at, Mat3::Identity()));
}

/** A cylinder along z, centred at `origin` in its link. */
inline Shape CylinderShape(double radius, double length,
                           const Transform& origin = Transform::Identity()) {
  Shape s;
  s.kind = ShapeKind::kCylinder;
  s.radius = radius;
  s.length = length;
  s.origin = origin;
  return s;
}

/** A cylinder along z centred at `at` in its link. */
inline Shape CylinderShape(double radius, double length, const Vec3& at) {
  return CylinderShape(radius, length, MakeTransform(at, Mat3::Identity()));
}

/** A link with the given shapes. */
inline Link MakeLink(const std::string& name, std::vector<Shape> shapes = {}) {
  Link l;
  l.name = name;
  l.shapes = std::move(shapes);
  return l;
}

/** A finalized model. @throws Error as Model::Finalize. */
inline Model MakeModel(const std::string& name, const std::string& cls,
                       std::vector<Link> links, std::vector<Joint> joints = {}) {
  Model m;
  m.name = name;
  m.class_name = cls;
  m.links = std::move(links);
  m.joints = std::move(joints);
  m.Finalize();
  return m;
}

/**
 * The YAML of a one-link `mug` model of class Mug (a list item under
 * `models:`): link `body` holding a cylinder of radius 0.04 and length 0.1
 * standing on the link frame.
 */
inline constexpr const char* kMugModelYaml = R"(  - name: mug
    class: Mug
    links:
      - name: body
        geometry:
          - cylinder: {radius: 0.04, length: 0.1}
            origin: {xyz: [0, 0, 0.05]}
)";

/**
 * The YAML of a one-link model `name` of class `cls` (a list item under
 * `models:`): link `link` holding a box of `size` (`[x, y, z]`) whose centre
 * is `origin_z` above the link frame.
 */
inline std::string BoxModelYaml(const std::string& name, const std::string& cls,
                                const std::string& link,
                                const std::string& size,
                                const std::string& origin_z) {
  return "  - name: " + name + "\n    class: " + cls +
         "\n    links:\n      - name: " + link +
         "\n        geometry:\n          - box: {size: " + size +
         "}\n            origin: {xyz: [0, 0, " + origin_z + "]}\n";
}

/**
 * The start of a small scene (the header, a taxonomy of Object with Table,
 * Mug and Cabinet below it, and `models:`) with three models: `table` (link
 * `top`, a 1 x 0.8 x 0.75 box standing on its frame), `mug` (kMugModelYaml)
 * and `cabinet` (links `carcass`, `drawer` on the prismatic joint `slide`
 * along x with limits [0, 0.4], and `knob` fixed on the drawer by
 * `knob_fix`). Append more models, then `instances:`.
 */
inline const std::string kTableMugCabinetYaml =
    R"(
semap: 1
taxonomy:
  Object: null
  Table: Object
  Mug: Object
  Cabinet: Object
models:
)" + BoxModelYaml("table", "Table", "top", "[1.0, 0.8, 0.75]", "0.375") +
    kMugModelYaml + R"(  - name: cabinet
    class: Cabinet
    links:
      - name: carcass
        geometry:
          - box: {size: [0.5, 0.5, 0.6]}
            origin: {xyz: [0, 0, 0.3]}
      - name: drawer
        geometry:
          - box: {size: [0.45, 0.45, 0.2]}
      - name: knob
        geometry:
          - box: {size: [0.02, 0.05, 0.02]}
    joints:
      - name: slide
        type: prismatic
        parent: carcass
        child: drawer
        origin: {xyz: [0, 0, 0.4]}
        axis: [1, 0, 0]
        limits: {lower: 0, upper: 0.4}
      - name: knob_fix
        type: fixed
        parent: drawer
        child: knob
        origin: {xyz: [0.235, 0, 0]}
)";

}  // namespace semap::test
