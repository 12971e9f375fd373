// libFuzzer target: OctoMap .bt / .ot files through holoplan's own loader (header and node checks,
// OctoMap's reader, the height-band slice) must give a grid or throw MapFileError, never crash.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "holoplan/maps/map_error.hpp"
#include "holoplan/maps/octomap_slice.hpp"

namespace {

std::string& dir_name() {
  static std::string name;
  return name;
}

void remove_fuzz_dir() {
  for (const char* file : {"/in.bt", "/in.ot"}) std::remove((dir_name() + file).c_str());
  ::rmdir(dir_name().c_str());
}

// The loader reads files: each input is written to one file in a folder made once per process.
const std::string& fuzz_dir() {
  static const std::string dir = [] {
    char pattern[] = "/tmp/holoplan_fuzz_octomap_XXXXXX";
    if (::mkdtemp(pattern) == nullptr) __builtin_trap();
    dir_name() = pattern;
    std::atexit(remove_fuzz_dir);
    return std::string(pattern);
  }();
  return dir;
}

void slice(const std::string& path, double z_min, double z_max) {
  holoplan::maps::OctomapSliceParams band;
  band.z_min = z_min;
  band.z_max = z_max;
  try {
    const holoplan::maps::OccupancyGrid g = holoplan::maps::load_octomap_slice(path, band);
    if (g.cells.size() != g.cell_count() || g.cells.empty()) __builtin_trap();
  } catch (const holoplan::maps::MapFileError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  const bool binary = bytes.rfind("# Octomap OcTree binary file", 0) == 0;
  const std::string path = fuzz_dir() + (binary ? "/in.bt" : "/in.ot");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) __builtin_trap();
  std::fclose(f);
  slice(path, 0.1, 1.0);
  slice(path, -5000.0, 5000.0);  // beyond any tree's address space: clamped
  return 0;
}
