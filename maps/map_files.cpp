// SPDX-License-Identifier: Apache-2.0
// The PGM and YAML writers of map_files.h and the all-or-nothing write of a
// map's files.
#include "maps/map_files.h"

#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/common/error.h"

namespace semap::maps {
namespace {

// Shortest text that reads back to the same double.
std::string Number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// map_saver's trinary rule, with its thresholds in percent.
unsigned char Pixel(int8_t cell) {
  const int free_max = static_cast<int>(kFreeThresh * 100.0 + 0.5);
  const int occupied_min = static_cast<int>(kOccupiedThresh * 100.0 + 0.5);
  if (cell < 0 || cell > 100) return kPgmUnknown;
  if (cell <= free_max) return kPgmFree;
  if (cell >= occupied_min) return kPgmOccupied;
  return kPgmUnknown;
}

void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw Error(ErrorCode::kFileNotFound, path, "cannot open for writing");
  }
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw Error(ErrorCode::kFileNotFound, path, "cannot write");
}

}  // namespace

std::string ToPgm(const OccupancyGrid& grid) {
  std::string out = "P5\n" + std::to_string(grid.width) + " " +
                    std::to_string(grid.height) + "\n255\n";
  const size_t header = out.size();
  out.resize(header + static_cast<size_t>(grid.width) * grid.height);
  size_t k = header;
  for (uint32_t y = 0; y < grid.height; ++y) {
    const uint32_t row = grid.height - 1 - y;
    for (uint32_t col = 0; col < grid.width; ++col) {
      out[k++] = static_cast<char>(Pixel(grid.at(col, row)));
    }
  }
  return out;
}

std::string ToMapYaml(const OccupancyGrid& grid, const std::string& image) {
  return "image: " + image + "\nmode: trinary\nresolution: " +
         Number(grid.resolution) + "\norigin: [" + Number(grid.origin_x) +
         ", " + Number(grid.origin_y) + ", 0]\nnegate: 0\noccupied_thresh: " +
         Number(kOccupiedThresh) + "\nfree_thresh: " + Number(kFreeThresh) +
         "\n";
}

std::string MapFileStem(const OccupancyGrid& grid, bool several_levels) {
  if (!several_levels) return "map";
  std::string stem = "map_";
  for (char c : grid.level) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                       (c >= '0' && c <= '9') || c == '-' || c == '_';
    stem += plain ? c : '_';
  }
  return stem;
}

std::vector<std::string> WriteMapFiles(const std::vector<OccupancyGrid>& grids,
                                       const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(ErrorCode::kFileNotFound, dir, "is not a directory");
  }
  const bool several = grids.size() > 1;
  std::set<std::string> stems;
  std::vector<std::pair<std::string, std::string>> files;  // path, bytes
  for (const OccupancyGrid& grid : grids) {
    const std::string stem = MapFileStem(grid, several);
    if (!stems.insert(stem).second) {
      throw Error(ErrorCode::kDuplicateName, "level " + grid.level,
                  "two levels give the file name " + stem);
    }
    const std::string base = (fs::path(dir) / stem).string();
    files.emplace_back(base + ".pgm", ToPgm(grid));
    files.emplace_back(base + ".yaml", ToMapYaml(grid, stem + ".pgm"));
  }
  std::vector<std::string> written;
  try {
    for (const auto& [path, bytes] : files) {
      WriteFile(path + ".part", bytes);
      written.push_back(path);
    }
  } catch (...) {
    for (const auto& [path, bytes] : files) fs::remove(path + ".part", ec);
    throw;
  }
  for (const std::string& path : written) {
    fs::rename(path + ".part", path, ec);
    if (ec) {
      throw Error(ErrorCode::kFileNotFound, path,
                  "cannot rename into place: " + ec.message());
    }
  }
  return written;
}

}  // namespace semap::maps
