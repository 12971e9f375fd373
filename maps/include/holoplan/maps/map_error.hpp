#pragma once
/// \file map_error.hpp
/// The one exception type every map, image and stations reader throws for a bad file.

#include <stdexcept>
#include <string>

namespace holoplan::maps {

/// A file could not be read as a map, image, scenario or stations file. what() reads
/// "<file>: <problem>" and names the key, line or value at fault.
class MapFileError : public std::runtime_error {
 public:
  MapFileError(const std::string& file, const std::string& problem)
      : std::runtime_error(file + ": " + problem), file_(file), problem_(problem) {}
  const std::string& file() const { return file_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::string problem_;
};

/// Largest grid any reader or the generator accepts (cells, 2^26: e.g. 8192 x 8192, a 410 m square
/// floor at 5 cm). Readers check a file's header against it before allocating anything.
constexpr long long kMaxMapCells = 1LL << 26;
/// "the limit of 2^26 = 67108864 cells": the wording every reader's size error ends with.
inline std::string map_cells_limit_text() {
  return "the limit of 2^26 = " + std::to_string(kMaxMapCells) + " cells";
}

/// Metres per cell any map (and any OctoMap's voxel size) may have: 1 mm .. 10 m, so that the
/// footprint of a vehicle spans a sensible number of cells.
constexpr double kMinMapResolution = 1e-3;
constexpr double kMaxMapResolution = 10.0;
/// Largest distance (metres) a map's origin may lie from 0 along an axis, and largest side of a map.
constexpr double kMaxMapExtent = 1e5;

}  // namespace holoplan::maps
