// SPDX-License-Identifier: Apache-2.0
// Text dumps of state for before/after comparisons in tests: everything
// observable about a frame tree or a world (exact to the bit, ids included),
// and a list of facts by name with value and label. Two dumps are equal
// exactly when the states are.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "core/frames/frame_tree.h"
#include "core/query/relation_spec.h"
#include "core/world/world.h"

namespace semap::test {

/** Every frame: id, name, parent, world version, children, X_PF (hex
 * floats) and what Find returns for its name. */
inline std::string DumpFrameTree(const FrameTree& tree) {
  std::ostringstream os;
  os << std::hexfloat << "num_frames " << tree.num_frames() << "\n";
  for (FrameId f : tree.frames()) {
    os << f << " " << tree.name(f) << " parent " << tree.parent(f)
       << " version " << tree.world_version(f) << " children";
    for (FrameId c : tree.children(f)) os << " " << c;
    os << " X_PF";
    const auto& M = tree.relative_pose(f).matrix();
    for (int i = 0; i < 16; ++i) os << " " << M(i);
    os << " find " << *tree.Find(tree.name(f)) << "\n";
  }
  return os.str();
}

/** The frame tree as DumpFrameTree, then every instance (id, name, model,
 * frame, link frames, joint positions, geometry version), the number of
 * models and the classes. */
inline std::string DumpWorld(const World& w) {
  std::ostringstream os;
  os << DumpFrameTree(w.frame_tree()) << std::hexfloat;
  os << "instances " << w.num_instances() << "\n";
  for (InstanceId id : w.instances()) {
    const Instance& inst = w.instance(id);
    os << id << " " << inst.name() << " model " << inst.model() << " "
       << w.model(inst.model()).name << " frame " << inst.frame() << " links";
    for (FrameId f : inst.link_frames()) os << " " << f;
    os << " q";
    for (double q : inst.joint_positions()) os << " " << q;
    os << " v " << w.geometry_version(id) << "\n";
  }
  os << "models " << w.num_models() << "\nclasses";
  for (const auto& c : w.taxonomy().classes()) os << " " << c;
  return os.str();
}

/** One line per fact: `subject -> object [= value] [label]`, names as
 * PartyName gives them, values with 17 significant digits (exact). */
inline std::string DumpFacts(const World& world,
                             const std::vector<PairFact>& facts) {
  std::ostringstream os;
  os.precision(17);
  for (const PairFact& f : facts) {
    os << "  " << PartyName(world, f.subject) << " -> "
       << PartyName(world, f.object);
    if (f.value) os << " = " << *f.value;
    if (!f.label.empty()) os << " " << f.label;
    os << "\n";
  }
  return os.str();
}

}  // namespace semap::test
