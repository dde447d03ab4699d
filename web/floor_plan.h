// SPDX-License-Identifier: Apache-2.0
// FloorPlan: what a picture of the map shows — every instance's footprint
// (its hull2d in the map frame) with its name, class and colour group —
// and RenderSvg, the SVG floor plan that `semap render` writes and the web
// view serves: rooms underneath, polygons coloured by group with a legend,
// the name and class on hover, y up (map frame) and a scale bar.
#pragma once

#include <string>
#include <vector>

#include "core/common/id.h"
#include "core/common/pose.h"
#include "core/world/taxonomy.h"
#include "core/world/world.h"

namespace semap::web {

/** One instance on the plan. Copyable value type. */
struct PlanItem {
  std::string name;
  std::string cls;    // the model's class ("" when it has none)
  std::string group;  // the colour group, see ColourGroup
  bool room = false;  // is-a Room: drawn underneath the objects
  /** hull2d in the map frame, counter-clockwise; empty when the instance
   * has no geometry (it is then not drawn). */
  std::vector<Vec2> footprint;

  friend bool operator==(const PlanItem&, const PlanItem&) = default;
};

/** The instances of a world, in drawing order (SortForDrawing). */
struct FloorPlan {
  std::vector<PlanItem> items;
};

/**
 * The class that colours `cls`: its ancestor just below its taxonomy root
 * (Mug -> Container under Object, Office -> Office under Room), the class
 * itself when it is a root or a child of one; "" for "".
 */
std::string ColourGroup(const Taxonomy& taxonomy, const std::string& cls);

/** A stable colour ("#rrggbb") for a group, from a hash of its name. */
std::string GroupColour(const std::string& group);

/** The plan item of a live instance. @pre world.contains(id) */
PlanItem MakePlanItem(const World& world, InstanceId id);

/** Rooms first, then larger footprints before smaller, then by name. */
void SortForDrawing(std::vector<PlanItem>& items);

/** Every instance of `world`, sorted for drawing. */
FloorPlan MakeFloorPlan(const World& world);

/**
 * The SVG document (UTF-8, standalone). Coordinates are the map frame's
 * metres: the plan group `<g id="plan" transform="scale(1,-1)">` holds one
 * `<polygon>` per item with a footprint, whose `points` are the footprint
 * as is (x,y pairs), with `data-name`, `data-class`, `data-group` and a
 * `<title>` "name (class)"; rooms in `<g id="rooms">`, objects in
 * `<g id="objects">`, an empty `<g id="overlay">` between them for a
 * navigation map. A legend of the groups and a scale bar sit outside the
 * plan group.
 */
std::string RenderSvg(const FloorPlan& plan);

/** Appends `text` with &, <, >, " and ' escaped for XML. */
void AppendXmlEscaped(const std::string& text, std::string& out);

/** A coordinate as the SVG writes it: at most 4 decimals, no "-0". */
std::string FormatCoordinate(double v);

}  // namespace semap::web
