// SPDX-License-Identifier: Apache-2.0
// What the random office streams of the checkpoint and store tests share:
// the change lines of a batch as text (to compare two maps' outputs), and
// the office's mugs, tables and table tops (where mugs are put).
#pragma once

#include <string>
#include <vector>

#include "core/geometry/mesh.h"
#include "core/query/relation_spec.h"
#include "core/world/world.h"

namespace semap::testing {

inline std::string ChangeText(const std::vector<ChangeLine>& lines) {
  std::string out;
  for (const ChangeLine& l : lines) out += FormatChangeLine(l) + "\n";
  return out;
}

/** The mugs and tables of a world, and a point just above each table top. */
struct OfficeSpots {
  std::vector<std::string> mugs, tables;
  std::vector<Vec3> tops;

  explicit OfficeSpots(const World& w) {
    for (InstanceId id : w.instances()) {
      const std::string& cls = w.model(w.instance(id).model()).class_name;
      const Aabb3& b = w.geometry(id)->aabb3;
      if (w.taxonomy().IsA(cls, "Mug")) mugs.push_back(w.instance(id).name());
      if (w.taxonomy().IsA(cls, "Table")) {
        tables.push_back(w.instance(id).name());
        tops.push_back(Vec3(0.5 * (b.min.x() + b.max.x()),
                            0.5 * (b.min.y() + b.max.y()), b.max.z() + 0.001));
      }
    }
  }
};

}  // namespace semap::testing
