// SPDX-License-Identifier: Apache-2.0
// The floor plan's items from a World and its SVG rendering.
#include "web/floor_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace semap::web {
namespace {

constexpr const char* kRoomClass = "Room";
// Pixels per metre of the SVG's width/height attributes, and their bounds.
constexpr double kPixelsPerMetre = 24.0;
constexpr double kMinPixels = 480.0;
constexpr double kMaxPixels = 1600.0;

double Area(const std::vector<Vec2>& p) {
  double twice = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2& a = p[i];
    const Vec2& b = p[(i + 1) % p.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return std::abs(twice) / 2.0;
}

struct Bounds {
  double min_x = std::numeric_limits<double>::infinity();
  double min_y = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();

  bool empty() const { return min_x > max_x; }
  double width() const { return max_x - min_x; }
  double height() const { return max_y - min_y; }
};

Bounds PlanBounds(const FloorPlan& plan) {
  Bounds b;
  for (const PlanItem& item : plan.items) {
    for (const Vec2& p : item.footprint) {
      b.min_x = std::min(b.min_x, p.x());
      b.min_y = std::min(b.min_y, p.y());
      b.max_x = std::max(b.max_x, p.x());
      b.max_y = std::max(b.max_y, p.y());
    }
  }
  if (b.empty()) b = Bounds{0.0, 0.0, 1.0, 1.0};
  // A plan of one point or one line still gets an area to show.
  if (b.width() <= 0.0) b.max_x = b.min_x + 1.0;
  if (b.height() <= 0.0) b.max_y = b.min_y + 1.0;
  return b;
}

// 1, 2 or 5 times a power of ten, the largest not above `target`.
double NiceLength(double target) {
  const double power = std::pow(10.0, std::floor(std::log10(target)));
  for (double step : {5.0, 2.0, 1.0}) {
    if (step * power <= target) return step * power;
  }
  return power;
}

void AppendPolygon(const PlanItem& item, std::string& out) {
  out += "<polygon class=\"";
  out += item.room ? "item room" : "item";
  out += "\" data-name=\"";
  AppendXmlEscaped(item.name, out);
  out += "\" data-class=\"";
  AppendXmlEscaped(item.cls, out);
  out += "\" data-group=\"";
  AppendXmlEscaped(item.group, out);
  out += "\" fill=\"" + GroupColour(item.group) + "\" points=\"";
  for (size_t i = 0; i < item.footprint.size(); ++i) {
    if (i > 0) out += ' ';
    out += FormatCoordinate(item.footprint[i].x());
    out += ',';
    out += FormatCoordinate(item.footprint[i].y());
  }
  out += "\"><title>";
  AppendXmlEscaped(item.name, out);
  if (!item.cls.empty()) {
    out += " (";
    AppendXmlEscaped(item.cls, out);
    out += ")";
  }
  out += "</title></polygon>\n";
}

// A text element at map point (x, y), upright (outside the flipped group).
void AppendText(double x, double y, double size, const std::string& text,
                std::string& out) {
  out += "<text x=\"" + FormatCoordinate(x) + "\" y=\"" +
         FormatCoordinate(-y) + "\" font-size=\"" + FormatCoordinate(size) +
         "\">";
  AppendXmlEscaped(text, out);
  out += "</text>\n";
}

}  // namespace

std::string ColourGroup(const Taxonomy& taxonomy, const std::string& cls) {
  std::string group = cls;
  std::optional<std::string> parent = taxonomy.parent(group);
  while (parent && taxonomy.parent(*parent)) {
    group = *parent;
    parent = taxonomy.parent(group);
  }
  return group;
}

std::string GroupColour(const std::string& group) {
  // FNV-1a, so the colour of a group never depends on the other groups.
  uint32_t hash = 2166136261u;
  for (unsigned char c : group) {
    hash ^= c;
    hash *= 16777619u;
  }
  const double hue = static_cast<double>(hash % 360u);
  const double saturation = 0.45 + 0.25 * ((hash >> 9) % 2);
  const double lightness = 0.5 + 0.1 * ((hash >> 10) % 2);
  // HSL to RGB.
  const double c = (1.0 - std::abs(2.0 * lightness - 1.0)) * saturation;
  const double h = hue / 60.0;
  const double x = c * (1.0 - std::abs(std::fmod(h, 2.0) - 1.0));
  double r = 0, g = 0, b = 0;
  if (h < 1) { r = c; g = x; }
  else if (h < 2) { r = x; g = c; }
  else if (h < 3) { g = c; b = x; }
  else if (h < 4) { g = x; b = c; }
  else if (h < 5) { r = x; b = c; }
  else { r = c; b = x; }
  const double m = lightness - c / 2.0;
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x",
                static_cast<int>(std::lround((r + m) * 255.0)),
                static_cast<int>(std::lround((g + m) * 255.0)),
                static_cast<int>(std::lround((b + m) * 255.0)));
  return text;
}

PlanItem MakePlanItem(const World& world, InstanceId id) {
  const Instance& instance = world.instance(id);
  PlanItem item;
  item.name = instance.name();
  item.cls = world.model(instance.model()).class_name;
  item.group = ColourGroup(world.taxonomy(), item.cls);
  item.room = world.IsA(id, kRoomClass);
  if (const GeometrySet* geometry = world.geometry(id)) {
    item.footprint = geometry->hull2.points;
  }
  return item;
}

void SortForDrawing(std::vector<PlanItem>& items) {
  std::vector<std::pair<double, size_t>> order;
  order.reserve(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    order.emplace_back(Area(items[i].footprint), i);
  }
  std::sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    const PlanItem& x = items[a.second];
    const PlanItem& y = items[b.second];
    if (x.room != y.room) return x.room;
    if (a.first != b.first) return a.first > b.first;
    return x.name < y.name;
  });
  std::vector<PlanItem> sorted;
  sorted.reserve(items.size());
  for (const auto& entry : order) sorted.push_back(std::move(items[entry.second]));
  items = std::move(sorted);
}

FloorPlan MakeFloorPlan(const World& world) {
  FloorPlan plan;
  plan.items.reserve(world.num_instances());
  for (InstanceId id : world.instances()) {
    plan.items.push_back(MakePlanItem(world, id));
  }
  SortForDrawing(plan.items);
  return plan;
}

std::string RenderSvg(const FloorPlan& plan) {
  const Bounds b = PlanBounds(plan);
  const double extent = std::max(b.width(), b.height());
  const double font = std::max(extent / 60.0, 0.05);
  const double margin = 2.0 * font;
  std::map<std::string, std::string> groups;  // group -> colour, sorted
  for (const PlanItem& item : plan.items) {
    if (!item.footprint.empty()) groups.emplace(item.group, GroupColour(item.group));
  }
  size_t longest = 4;
  for (const auto& [group, colour] : groups) {
    longest = std::max(longest, group.size());
  }
  const double legend_width =
      groups.empty() ? 0.0 : margin + font * (2.0 + 0.6 * longest);
  const double legend_height = 1.5 * font * (groups.size() + 1);
  const double scale_height = 3.0 * font;
  // The view box in SVG user units, which are map metres with y negated.
  const double view_x = b.min_x - margin;
  const double view_y = -(b.max_y + margin);
  const double view_w = b.width() + 2.0 * margin + legend_width;
  const double view_h =
      std::max(b.height() + 2.0 * margin, legend_height + margin) +
      scale_height;
  double px_w = std::clamp(view_w * kPixelsPerMetre, kMinPixels, kMaxPixels);
  double px_h = px_w * view_h / view_w;

  std::string out;
  out.reserve(256 + plan.items.size() * 200);
  out += "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"" +
         FormatCoordinate(view_x) + " " + FormatCoordinate(view_y) + " " +
         FormatCoordinate(view_w) + " " + FormatCoordinate(view_h) +
         "\" width=\"" + FormatCoordinate(std::round(px_w)) +
         "\" height=\"" + FormatCoordinate(std::round(px_h)) +
         "\" font-family=\"sans-serif\">\n";
  out +=
      "<style>polygon{stroke:#333;stroke-width:1px;"
      "vector-effect:non-scaling-stroke;fill-opacity:0.8}"
      "polygon.room{fill-opacity:0.18;stroke:#555}"
      "line{stroke:#000;stroke-width:2px;vector-effect:non-scaling-stroke}"
      "</style>\n";
  out += "<rect x=\"" + FormatCoordinate(view_x) + "\" y=\"" +
         FormatCoordinate(view_y) + "\" width=\"" + FormatCoordinate(view_w) +
         "\" height=\"" + FormatCoordinate(view_h) + "\" fill=\"#fff\"/>\n";
  out += "<g id=\"plan\" transform=\"scale(1,-1)\">\n<g id=\"rooms\">\n";
  for (const PlanItem& item : plan.items) {
    if (item.room && !item.footprint.empty()) AppendPolygon(item, out);
  }
  out += "</g>\n<g id=\"overlay\"></g>\n<g id=\"objects\">\n";
  for (const PlanItem& item : plan.items) {
    if (!item.room && !item.footprint.empty()) AppendPolygon(item, out);
  }
  out += "</g>\n</g>\n";

  // Scale bar below the plan's lower-left corner.
  const double bar = NiceLength(std::max(b.width() / 5.0, 1e-3));
  const double bar_y = b.min_y - margin - 0.5 * font;
  out += "<g id=\"scale\">\n<line x1=\"" + FormatCoordinate(b.min_x) +
         "\" y1=\"" + FormatCoordinate(-bar_y) + "\" x2=\"" +
         FormatCoordinate(b.min_x + bar) + "\" y2=\"" +
         FormatCoordinate(-bar_y) + "\"/>\n";
  char label[32];
  std::snprintf(label, sizeof label, "%g m", bar);
  AppendText(b.min_x + bar + 0.5 * font, bar_y - 0.35 * font, font, label,
             out);
  out += "</g>\n";

  // Legend right of the plan: one swatch and name per group.
  out += "<g id=\"legend\">\n";
  const double legend_x = b.max_x + 2.0 * margin;
  double row_y = b.max_y;
  for (const auto& [group, colour] : groups) {
    out += "<rect x=\"" + FormatCoordinate(legend_x) + "\" y=\"" +
           FormatCoordinate(-row_y) + "\" width=\"" + FormatCoordinate(font) +
           "\" height=\"" + FormatCoordinate(font) + "\" fill=\"" + colour +
           "\" stroke=\"#333\" stroke-width=\"" +
           FormatCoordinate(font / 20.0) + "\"/>\n";
    AppendText(legend_x + 1.5 * font, row_y - 0.85 * font, font,
               group.empty() ? "(no class)" : group, out);
    row_y -= 1.5 * font;
  }
  out += "</g>\n</svg>\n";
  return out;
}

void AppendXmlEscaped(const std::string& text, std::string& out) {
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: {
        // XML 1.0 has no other control characters, not even escaped.
        const bool control = static_cast<unsigned char>(c) < 0x20 &&
                             c != '\t' && c != '\n' && c != '\r';
        out += control ? '?' : c;
      }
    }
  }
}

std::string FormatCoordinate(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.4f", v);
  std::string s = text;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

}  // namespace semap::web
