// octomap_shim.cpp: the C ABI of octomap_shim.h over octomap 1.9.
//
// octomap reports problems by printing (OCTOMAP_ERROR to the C `stderr` stream, OCTOMAP_*_STR to std::cerr) and
// returning false, and it trusts .bt files blindly: a truncated node stream makes readBinaryNode read
// uninitialised bytes. So the shim checks arguments and files itself before handing them to octomap, and
// captures octomap's console output (objsearch_shim_guard.hpp, shared with the other shims) so that it reaches the
// error message instead of the terminal.

#include "octomap_shim.h"

#include "objsearch_shim_guard.hpp"

#include <octomap/OcTree.h>
#include <octomap/octomap.h>

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <vector>

struct OctoShimTree {
  explicit OctoShimTree(double resolution) : tree(resolution) {}
  octomap::OcTree tree;
};

namespace {

using objsearch_shim::ConsoleCapture;
using objsearch_shim::fail;

/// Runs a shim body under the shared exception guard.
template <typename Body>
int32_t guarded(ObjsearchShimError *err, Body body) noexcept {
  return objsearch_shim::guarded(err, "octomap", body);
}

void require(const void *pointer, const char *what) {
  if (pointer == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string(what) + " is NULL");
}

std::string point_text(double x, double y, double z) {
  std::ostringstream text;
  text << "(" << x << ", " << y << ", " << z << ")";
  return text.str();
}

/// The key of a point, or an invalid-argument failure when it lies outside the tree's addressable cube.
octomap::OcTreeKey key_of(const octomap::OcTree &tree, double x, double y, double z, const std::string &what) {
  octomap::OcTreeKey key;
  if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) || !tree.coordToKeyChecked(x, y, z, key)) {
    const double half_extent = tree.getResolution() * 32768.0;
    std::ostringstream text;
    text << what << " " << point_text(x, y, z) << " is outside the octree's range (|coordinate| < " << half_extent
         << " m at resolution " << tree.getResolution() << " m)";
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, text.str());
  }
  return key;
}

/// Header fields of a .bt file, parsed the way octomap::AbstractOcTree::readHeader does.
struct BinaryHeader {
  std::string id;
  unsigned long long size = 0;
  double resolution = 0.0;
  std::size_t data_offset = 0;
};

const char *const kBinaryFileHeader = "# Octomap OcTree binary file";

BinaryHeader parse_binary_header(const std::string &bytes, const std::string &path) {
  const std::string first_line = bytes.substr(0, bytes.find('\n'));
  if (first_line.compare(0, std::strlen(kBinaryFileHeader), kBinaryFileHeader) != 0)
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is not an OctoMap binary tree: its first line is not \"" +
                               kBinaryFileHeader + "\"");
  std::istringstream s(bytes);
  std::string line;
  std::getline(s, line);
  BinaryHeader header;
  bool data_found = false, size_found = false;
  std::string token;
  while (!data_found && (s >> token)) {
    if (token == "data") {
      data_found = true;
      s.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    } else if (token == "id") {
      s >> header.id;
    } else if (token == "res") {
      if (!(s >> header.resolution)) fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "': header line 'res' has no number");
    } else if (token == "size") {
      if (!(s >> header.size)) fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "': header line 'size' has no number");
      size_found = true;
    } else {  // comments and unknown keywords: skip the rest of the line
      s.ignore(std::numeric_limits<std::streamsize>::max(), '\n');
    }
  }
  if (!data_found) fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "': header has no 'data' line");
  if (header.id != "OcTree")
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' holds a tree of type '" + header.id + "', expected 'OcTree'");
  if (!size_found) fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "': header has no 'size' line");
  if (!(std::isfinite(header.resolution) && header.resolution > 0))
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "': header resolution must be positive, got " +
                               std::to_string(header.resolution));
  if (!s.eof()) {
    header.data_offset = static_cast<std::size_t>(s.tellg());
  } else {
    header.data_offset = bytes.size();
  }
  return header;
}

/// Walks one node of the binary node stream (2 bytes: 2 bits per child; 01 occupied leaf, 10 free leaf,
/// 11 inner node whose own record follows), counting nodes; fails on a short stream or too deep a tree.
void scan_node(const std::string &bytes, std::size_t &offset, unsigned depth, unsigned long long &nodes,
               const std::string &path) {
  if (offset + 2 > bytes.size())
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is truncated: the node data ends after " + std::to_string(nodes) +
                               " nodes");
  const unsigned char codes[2] = {static_cast<unsigned char>(bytes[offset]),
                                  static_cast<unsigned char>(bytes[offset + 1])};
  offset += 2;
  unsigned inner = 0;
  for (unsigned child = 0; child < 8; ++child) {
    const unsigned code = (codes[child / 4] >> (2 * (child % 4))) & 3u;
    if (code != 0) ++nodes;
    if (code == 3) ++inner;
  }
  if (inner > 0 && depth + 1 >= 16)
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is corrupt: its nodes nest deeper than octomap's 16 levels");
  for (unsigned i = 0; i < inner; ++i) scan_node(bytes, offset, depth + 1, nodes, path);
}

std::string read_whole_file(const std::string &path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) fail(OBJSEARCH_SHIM_IO, "cannot open '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) fail(OBJSEARCH_SHIM_IO, "cannot read '" + path + "': it is a directory");
  if (!S_ISREG(info.st_mode)) fail(OBJSEARCH_SHIM_IO, "cannot read '" + path + "': not a regular file");
  std::ifstream file(path, std::ios::binary);
  if (!file) fail(OBJSEARCH_SHIM_IO, "cannot open '" + path + "': " + std::strerror(errno));
  std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) fail(OBJSEARCH_SHIM_IO, "cannot read '" + path + "': " + std::strerror(errno));
  return bytes;
}

}  // namespace

extern "C" {

int32_t octo_shim_tree_new(double resolution, OctoShimTree **out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(out, "output pointer");
    *out = nullptr;
    if (!(std::isfinite(resolution) && resolution > 0))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "resolution must be finite and positive, got " + std::to_string(resolution));
    *out = new OctoShimTree(resolution);
  });
}

void octo_shim_tree_free(OctoShimTree *tree) { delete tree; }

int32_t octo_shim_insert_point_cloud(OctoShimTree *tree, const float *xyz, size_t num_points,
                                     const double *origin, double max_range, size_t *inserted,
                                     ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(origin, "origin");
    require(inserted, "inserted count");
    *inserted = 0;
    if (num_points > 0) require(xyz, "xyz buffer");
    if (std::isnan(max_range)) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "max_range is NaN");
    key_of(tree->tree, origin[0], origin[1], origin[2], "sensor origin");
    octomap::Pointcloud scan;
    scan.reserve(num_points);
    for (std::size_t i = 0; i < num_points; ++i) {
      const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
      if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) continue;
      key_of(tree->tree, x, y, z, "point " + std::to_string(i));
      scan.push_back(x, y, z);
    }
    ConsoleCapture console;
    tree->tree.insertPointCloud(scan, octomap::point3d(static_cast<float>(origin[0]), static_cast<float>(origin[1]),
                                                       static_cast<float>(origin[2])),
                                max_range);
    *inserted = scan.size();
  });
}

int32_t octo_shim_query(const OctoShimTree *tree, double x, double y, double z, OctoShimOccupancy *out,
                        ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(out, "output pointer");
    *out = OctoShimOccupancy{OCTO_SHIM_UNKNOWN, 0.0};
    const octomap::OcTreeKey key = key_of(tree->tree, x, y, z, "query point");
    const octomap::OcTreeNode *node = tree->tree.search(key);
    if (node == nullptr) return;
    out->state = tree->tree.isNodeOccupied(node) ? OCTO_SHIM_OCCUPIED : OCTO_SHIM_FREE;
    out->probability = node->getOccupancy();
  });
}

int32_t octo_shim_occupied_leaves(const OctoShimTree *tree, OctoShimLeaves *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(out, "output pointer");
    *out = OctoShimLeaves{nullptr, 0};
    std::vector<OctoShimLeaf> leaves;
    for (auto it = tree->tree.begin_leafs(), end = tree->tree.end_leafs(); it != end; ++it) {
      if (!tree->tree.isNodeOccupied(*it)) continue;
      const octomap::point3d centre = it.getCoordinate();
      leaves.push_back(OctoShimLeaf{centre.x(), centre.y(), centre.z(), it.getSize(), it->getOccupancy()});
    }
    if (leaves.empty()) return;
    out->leaves = static_cast<OctoShimLeaf *>(std::malloc(leaves.size() * sizeof(OctoShimLeaf)));
    if (out->leaves == nullptr) throw std::bad_alloc();
    std::memcpy(out->leaves, leaves.data(), leaves.size() * sizeof(OctoShimLeaf));
    out->count = leaves.size();
  });
}

void octo_shim_leaves_release(OctoShimLeaves *leaves) {
  if (leaves == nullptr) return;
  std::free(leaves->leaves);
  *leaves = OctoShimLeaves{nullptr, 0};
}

int32_t octo_shim_stats(const OctoShimTree *tree, OctoShimStats *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(out, "output pointer");
    out->resolution = tree->tree.getResolution();
    out->depth = tree->tree.getTreeDepth();
    out->num_nodes = tree->tree.size();
    out->num_leaf_nodes = tree->tree.getNumLeafNodes();
    out->memory_usage = tree->tree.memoryUsage();
  });
}

int32_t octo_shim_write_binary(const OctoShimTree *tree, const char *path, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(path, "path");
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) fail(OBJSEARCH_SHIM_IO, std::string("cannot open '") + path + "' for writing: " + std::strerror(errno));
    ConsoleCapture console;
    const bool written = tree->tree.writeBinaryConst(file);
    file.close();
    if (!written || file.fail()) {
      const std::string why = console.text();
      fail(OBJSEARCH_SHIM_IO, std::string("cannot write '") + path + "'" + (why.empty() ? "" : ": " + why));
    }
  });
}

int32_t octo_shim_read_binary(const char *path_c, OctoShimTree **out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(path_c, "path");
    require(out, "output pointer");
    *out = nullptr;
    const std::string path(path_c);
    const std::string bytes = read_whole_file(path);
    const BinaryHeader header = parse_binary_header(bytes, path);
    unsigned long long nodes = 0;
    std::size_t offset = header.data_offset;
    if (header.size > 0) {
      nodes = 1;  // the root
      scan_node(bytes, offset, 0, nodes, path);
    }
    if (nodes != header.size)
      fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is corrupt: its header declares " + std::to_string(header.size) +
                                 " nodes, the data holds " + std::to_string(nodes));
    std::unique_ptr<OctoShimTree> tree(new OctoShimTree(header.resolution));
    std::istringstream stream(bytes);
    ConsoleCapture console;
    if (!tree->tree.readBinary(stream)) {
      const std::string why = console.text();
      fail(OBJSEARCH_SHIM_FORMAT, "octomap rejected '" + path + "'" + (why.empty() ? "" : ": " + why));
    }
    *out = tree.release();
  });
}

}  // extern "C"
