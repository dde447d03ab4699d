// SPDX-License-Identifier: Apache-2.0
// SSE messages and the JSON documents of the web view.
#include "web/sse.h"

#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/error.h"

namespace semap::web {
namespace {

// A coordinate rounded as the SVG writes it (4 decimals), so the plan and
// the events agree.
double Coordinate(double v) {
  const double rounded = std::round(v * 1e4) / 1e4;
  return rounded == 0.0 ? 0.0 : rounded;
}

}  // namespace

std::string FormatSseMessage(const std::string& event, const std::string& id,
                             const std::vector<std::string>& data) {
  std::string out = "event: " + event + "\n";
  if (!id.empty()) out += "id: " + id + "\n";
  if (data.empty()) out += "data: \n";
  for (const std::string& text : data) {
    size_t start = 0;
    while (true) {
      const size_t end = text.find_first_of("\r\n", start);
      out += "data: ";
      out.append(text, start, end == std::string::npos ? std::string::npos
                                                       : end - start);
      out += '\n';
      if (end == std::string::npos) break;
      start = end + 1;
      if (text[end] == '\r' && start < text.size() && text[start] == '\n') {
        ++start;
      }
    }
  }
  out += '\n';
  return out;
}

std::string FormatFeedEvent(const FeedEvent& event) {
  const std::string id = std::to_string(event.seq);
  std::string out;
  if (!event.changes.empty()) {
    std::vector<std::string> lines;
    lines.reserve(event.changes.size());
    for (const ChangeLine& line : event.changes) {
      lines.push_back(FormatChangeLine(line));
    }
    out += FormatSseMessage("changes", id, lines);
  }
  if (!event.moved.empty() || !event.removed.empty()) {
    std::vector<std::string> lines;
    for (const PlanItem& item : event.moved) lines.push_back(FootprintJson(item));
    for (const std::string& name : event.removed) {
      lines.push_back(nlohmann::json{{"name", name}, {"removed", true}}.dump());
    }
    out += FormatSseMessage("footprints", id, lines);
  }
  return out;
}

std::string FootprintJson(const PlanItem& item) {
  nlohmann::json points = nlohmann::json::array();
  for (const Vec2& p : item.footprint) {
    points.push_back({Coordinate(p.x()), Coordinate(p.y())});
  }
  nlohmann::json j = {{"name", item.name},
                      {"class", item.cls},
                      {"group", item.group},
                      {"room", item.room},
                      {"colour", GroupColour(item.group)},
                      {"points", std::move(points)}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string StateJson(const FeedState& state, bool navmap) {
  std::string out = "{\"seq\":" + std::to_string(state.seq) +
                    ",\"ready\":" + (state.ready ? "true" : "false") +
                    ",\"navmap\":" + (navmap ? "true" : "false") +
                    ",\"facts\":[";
  for (size_t i = 0; i < state.facts.size(); ++i) {
    if (i > 0) out += ',';
    out += FormatChangeLine(state.facts[i]);
  }
  out += "],\"items\":[";
  for (size_t i = 0; i < state.plan.items.size(); ++i) {
    if (i > 0) out += ',';
    out += FootprintJson(state.plan.items[i]);
  }
  out += "]}";
  return out;
}

std::string NavmapJson(const maps::OccupancyGrid& grid) {
  const uint64_t cells = static_cast<uint64_t>(grid.width) * grid.height;
  if (grid.data.size() != cells) {
    throw Error(ErrorCode::kBadValue, "navigation map",
                "the grid has " + std::to_string(grid.data.size()) +
                    " cells, but width x height is " + std::to_string(cells));
  }
  nlohmann::json rle = nlohmann::json::array();
  for (size_t i = 0; i < grid.data.size();) {
    size_t j = i;
    while (j < grid.data.size() && grid.data[j] == grid.data[i]) ++j;
    rle.push_back(static_cast<int>(grid.data[i]));
    rle.push_back(j - i);
    i = j;
  }
  nlohmann::json j = {
      {"frame_id", grid.frame_id},
      {"level", grid.level},
      {"resolution", grid.resolution},
      {"origin", {grid.origin_x, grid.origin_y, grid.origin_z}},
      {"width", grid.width},
      {"height", grid.height},
      {"rle", std::move(rle)}};
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace semap::web
