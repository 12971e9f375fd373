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

/// Largest grid any reader accepts (cells); larger headers are rejected before allocating.
constexpr long long kMaxMapCells = 1LL << 28;

}  // namespace holoplan::maps
