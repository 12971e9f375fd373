#pragma once
// Internal (not installed): reading an OctoMap OcTree from .bt or .ot, shared by the floor-plane slice
// and the 3-D FCL checker.

#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace holoplan::maps::detail {

/// Reads a .bt (binary) or .ot (full) OcTree file. Throws MapFileError naming `path` when the file is
/// missing, is not an OcTree of that kind, or holds no nodes.
std::unique_ptr<octomap::OcTree> read_octree(const std::string& path);

}  // namespace holoplan::maps::detail
