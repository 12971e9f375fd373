#include "octomap_io.hpp"

#include <octomap/AbstractOcTree.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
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

std::string line_ref(std::size_t index) { return "line " + std::to_string(index + 1); }

// OctoMap trusts its header: a voxel size outside the sane range, a node count the data cannot hold
// or a tree type it does not expect make it build trees whose iterators fail. So the header is read
// and checked here first, with the same grammar as AbstractOcTree::readHeader.
struct OctreeHeader {
  std::string id;
  long long size = -1;
  double res = 0.0;
  std::size_t data_offset = 0;  ///< first byte after the "data" line
};

OctreeHeader read_header(const std::string& bytes, const std::string& path) {
  OctreeHeader h;
  std::size_t start = bytes.find('\n');  // after the magic line
  bool have_res = false;
  for (std::size_t index = 1; start != std::string::npos; ++index) {
    ++start;
    const std::size_t end = bytes.find('\n', start);
    if (end == std::string::npos) break;
    std::string line = bytes.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    start = end;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string key, value, extra;
    in >> key;
    if (key == "data") {
      if (h.id.empty()) throw MapFileError(path, "header has no 'id' line");
      if (h.size < 0) throw MapFileError(path, "header has no 'size' line");
      if (!have_res) throw MapFileError(path, "header has no 'res' line");
      h.data_offset = end + 1;
      return h;
    }
    if (!(in >> value) || (in >> extra))
      throw MapFileError(path, line_ref(index) + ": expected '<key> <value>' in the header, got '" + line + "'");
    char* stop = nullptr;
    if (key == "id") {
      h.id = value;
    } else if (key == "size") {
      const long long v = std::strtoll(value.c_str(), &stop, 10);
      if (stop != value.c_str() + value.size() || value.size() > 12 || v < 0)
        throw MapFileError(path, line_ref(index) + ": size must be a node count >= 0, got '" + value + "'");
      h.size = v;
    } else if (key == "res") {
      const double v = std::strtod(value.c_str(), &stop);
      if (stop != value.c_str() + value.size() || !(v >= kMinMapResolution && v <= kMaxMapResolution))
        throw MapFileError(path, line_ref(index) + ": res must be a voxel size in [" + number_text(kMinMapResolution) +
                                     ", " + number_text(kMaxMapResolution) + "] m, got '" + value + "'");
      h.res = v;
      have_res = true;
    } else {
      throw MapFileError(path, line_ref(index) + ": unknown header key '" + key + "'");
    }
  }
  throw MapFileError(path, "header has no 'data' line: truncated or not an OctoMap file");
}

// An OcTree is 16 levels deep: the root is at depth 0 and nodes at depth 16 are leaves.
constexpr int kTreeDepth = 16;

// OctoMap reads node records recursively without checking the depth or the end of the stream; the
// data section is walked here first with the same grammar, counting nodes and bounding the depth.
class DataWalker {
 public:
  DataWalker(const std::string& bytes, std::size_t offset, const std::string& path)
      : bytes_(bytes), pos_(offset), path_(path) {}

  /// .bt: counts the nodes a record at `depth` adds (its children). A record has 2 bits per child:
  /// 00 none, 01 / 10 a leaf, 11 an inner node whose own record follows.
  void binary_node(int depth) {
    if (depth >= kTreeDepth)  // a record describes children one level down
      throw MapFileError(path_, "node record at byte " + std::to_string(pos_) + " lies below the 16 levels of an OcTree");
    check_room(2);
    const auto lo = static_cast<unsigned char>(bytes_[pos_]), hi = static_cast<unsigned char>(bytes_[pos_ + 1]);
    pos_ += 2;
    int inner = 0;
    for (int i = 0; i < 8; ++i) {
      const unsigned code = ((i < 4 ? lo : hi) >> (2 * (i % 4))) & 3u;
      nodes_ += code != 0;
      inner += code == 3;
    }
    for (int k = 0; k < inner; ++k) binary_node(depth + 1);
  }

  /// .ot: every node has a record, counted here: a float log-odds and a byte with one bit per child.
  void full_node(int depth) {
    check_room(sizeof(float) + 1);
    float log_odds;
    std::memcpy(&log_odds, bytes_.data() + pos_, sizeof log_odds);
    if (!(std::fabs(log_odds) <= kMaxLogOdds))
      throw MapFileError(path_, "node at byte " + std::to_string(pos_) + " has log-odds " +
                                    number_text(log_odds) + " (not a finite occupancy)");
    const auto children = static_cast<unsigned char>(bytes_[pos_ + sizeof(float)]);
    pos_ += sizeof(float) + 1;
    ++nodes_;
    if (children != 0 && depth >= kTreeDepth)
      throw MapFileError(path_, "node record at byte " + std::to_string(pos_) + " lies below the 16 levels of an OcTree");
    for (int i = 0; i < 8; ++i)
      if (children & (1u << i)) full_node(depth + 1);
  }

  long long nodes() const { return nodes_; }

 private:
  // Log-odds beyond this are no probability OctoMap writes (it clamps near +-4).
  static constexpr double kMaxLogOdds = 1000.0;

  void check_room(std::size_t n) {
    if (bytes_.size() - pos_ < n)
      throw MapFileError(path_, "truncated: the node data ends at byte " + std::to_string(bytes_.size()) +
                                    " inside a node");
  }

  const std::string& bytes_;
  std::size_t pos_;
  const std::string& path_;
  long long nodes_ = 0;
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
  const OctreeHeader header = read_header(bytes, path);
  if (header.id != "OcTree") throw MapFileError(path, "holds an octree of type '" + header.id + "', not OcTree");
  if (header.size == 0) throw MapFileError(path, "the octree is empty");
  DataWalker walker(bytes, header.data_offset, path);
  if (binary) walker.binary_node(0);
  else walker.full_node(0);
  const long long nodes = binary ? 1 + walker.nodes() : walker.nodes();  // a .bt has no record counting its root
  if (nodes != header.size)
    throw MapFileError(path, "header size " + std::to_string(header.size) + " disagrees with the " +
                                 std::to_string(nodes) + " nodes in the data");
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
  if (static_cast<long long>(tree->size()) != header.size)
    throw MapFileError(path, "header size " + std::to_string(header.size) + " disagrees with the " +
                                 std::to_string(tree->size()) + " nodes in the data (bad or truncated)");
  double lo[3], hi[3];
  tree->getMetricMin(lo[0], lo[1], lo[2]);
  tree->getMetricMax(hi[0], hi[1], hi[2]);
  for (int axis = 0; axis < 3; ++axis)
    if (!std::isfinite(lo[axis]) || !std::isfinite(hi[axis]) || !(lo[axis] < hi[axis]) ||
        std::fabs(lo[axis]) > kMaxMapExtent || std::fabs(hi[axis]) > kMaxMapExtent)
      throw MapFileError(path, "the octree's extent is not a finite box within " + number_text(kMaxMapExtent) + " m");
  return tree;
}

}  // namespace holoplan::maps::detail
