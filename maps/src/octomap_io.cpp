#include "octomap_io.hpp"

#include <octomap/AbstractOcTree.h>

#include <iostream>
#include <mutex>
#include <sstream>

#include "file_io.hpp"
#include "holoplan/maps/map_error.hpp"

namespace holoplan::maps::detail {

namespace {

// OctoMap's readers chat on std::cerr ("Reading octree type OcTree"); a library must not print, so the
// stream is muted while OctoMap reads. Only readers in this file take the lock.
class MuteCerr {
 public:
  MuteCerr() : lock_(mutex()), saved_(std::cerr.rdbuf(&sink_)) {}
  ~MuteCerr() { std::cerr.rdbuf(saved_); }
  MuteCerr(const MuteCerr&) = delete;
  MuteCerr& operator=(const MuteCerr&) = delete;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::lock_guard<std::mutex> lock_;
  std::stringbuf sink_;
  std::streambuf* saved_;
};

}  // namespace

std::unique_ptr<octomap::OcTree> read_octree(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext != ".bt" && ext != ".ot") throw MapFileError(path, "not an OctoMap file (expected .bt or .ot)");
  const std::string bytes = read_file_text(path);
  // OctoMap reports a wrong file on std::cerr only; check the header line first so the common mistakes
  // get our message instead.
  const std::string bt_magic = "# Octomap OcTree binary file";
  const std::string ot_magic = "# Octomap OcTree file";
  const bool binary = ext == ".bt";
  if (bytes.compare(0, (binary ? bt_magic : ot_magic).size(), binary ? bt_magic : ot_magic) != 0)
    throw MapFileError(path, std::string("bad magic: first line is not '") + (binary ? bt_magic : ot_magic) + "'");
  std::istringstream in(bytes);
  std::unique_ptr<octomap::OcTree> tree;
  const MuteCerr mute;
  if (binary) {
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(in)) throw MapFileError(path, "OctoMap could not read this .bt file (bad or truncated)");
  } else {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    if (!any) throw MapFileError(path, "OctoMap could not read this .ot file (bad or truncated)");
    auto* octree = dynamic_cast<octomap::OcTree*>(any.get());
    if (!octree) throw MapFileError(path, "holds an octree of type '" + any->getTreeType() + "', not OcTree");
    any.release();
    tree.reset(octree);
  }
  if (tree->size() == 0) throw MapFileError(path, "the octree is empty");
  return tree;
}

}  // namespace holoplan::maps::detail
