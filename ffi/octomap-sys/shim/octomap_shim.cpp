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
#include <algorithm>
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
  // The insertion's working sets, kept between insertions so that their buckets and buffers stay allocated (as
  // octomap_server keeps its KeyRay): the cloud in the tree's frame, its distinct end voxels, the free and the
  // occupied voxels of one insertion, and one ray.
  octomap::Pointcloud cloud;
  octomap::KeySet end_keys, free_cells, occupied_cells;
  std::vector<octomap::OcTreeKey> ends;
  octomap::KeyRay ray;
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

/// Header fields of a .bt or .ot file, parsed the way octomap::AbstractOcTree::readHeader does.
struct FileHeader {
  std::string id;
  unsigned long long size = 0;
  double resolution = 0.0;
  std::size_t data_offset = 0;
};

const char *const kBinaryFileHeader = "# Octomap OcTree binary file";
const char *const kFullFileHeader = "# Octomap OcTree file";

FileHeader parse_header(const std::string &bytes, const std::string &path, int32_t format) {
  const bool binary = format == OCTO_SHIM_BINARY;
  const char *const expected = binary ? kBinaryFileHeader : kFullFileHeader;
  const std::string first_line = bytes.substr(0, bytes.find('\n'));
  if (first_line.compare(0, std::strlen(expected), expected) != 0)
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is not an OctoMap " + (binary ? "binary (.bt)" : "full (.ot)") +
                               " tree: its first line is not \"" + expected + "\"");
  std::istringstream s(bytes);
  std::string line;
  std::getline(s, line);
  FileHeader header;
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

/// Walks one node of the full (.ot) node stream (a 4-byte float log-odds value, then a byte with one bit per
/// existing child, then the children's records), counting nodes; fails on a short stream, a non-finite value or
/// too deep a tree.
void scan_full_node(const std::string &bytes, std::size_t &offset, unsigned depth, unsigned long long &nodes,
                    const std::string &path) {
  if (offset + sizeof(float) + 1 > bytes.size())
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is truncated: the node data ends after " + std::to_string(nodes) +
                               " nodes");
  float value;
  std::memcpy(&value, bytes.data() + offset, sizeof value);
  const unsigned char children = static_cast<unsigned char>(bytes[offset + sizeof value]);
  offset += sizeof value + 1;
  ++nodes;
  if (!std::isfinite(value))
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is corrupt: node " + std::to_string(nodes) + " has a non-finite value");
  if (children != 0 && depth >= 16)
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is corrupt: its nodes nest deeper than octomap's 16 levels");
  for (unsigned child = 0; child < 8; ++child)
    if (children & (1u << child)) scan_full_node(bytes, offset, depth + 1, nodes, path);
}

/// The number of nodes the node stream of a file of `format` holds from `offset` (checking it on the way).
unsigned long long scan_nodes(const std::string &bytes, std::size_t offset, int32_t format, bool empty,
                              const std::string &path) {
  unsigned long long nodes = 0;
  if (empty) return nodes;
  if (format == OCTO_SHIM_BINARY) {
    nodes = 1;  // the root
    scan_node(bytes, offset, 0, nodes, path);
  } else {
    scan_full_node(bytes, offset, 0, nodes, path);
  }
  return nodes;
}

void require_format(int32_t format) {
  if (format != OCTO_SHIM_BINARY && format != OCTO_SHIM_FULL)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "unknown file format " + std::to_string(format));
}

void check_probability(double p, const char *what) {
  if (!(p > 0.0 && p < 1.0))
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string(what) + " must lie strictly between 0 and 1, got " +
                                              std::to_string(p));
}

/// The pose as octomap's, after checking it is finite with a unit quaternion.
octomap::pose6d pose_of(const OctoShimPose &pose) {
  const double *t = pose.translation, *q = pose.rotation;
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(t[i]))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "sensor origin " + point_text(t[0], t[1], t[2]) + " is not finite");
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::isfinite(norm) && std::fabs(norm - 1.0) < 1e-3)) {
    std::ostringstream text;
    text << "sensor pose: rotation (w " << q[0] << ", x " << q[1] << ", y " << q[2] << ", z " << q[3]
         << ") is not a unit quaternion";
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, text.str());
  }
  return octomap::pose6d(octomap::point3d(static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2])),
                         octomath::Quaternion(static_cast<float>(q[0]), static_cast<float>(q[1]),
                                              static_cast<float>(q[2]), static_cast<float>(q[3])));
}

/// Index range [first, last] of the cells along one axis whose centres lie in [lo, hi), clipped to [0, n); the
/// cell containing the middle when the interval holds no centre (a leaf smaller than a cell). Empty: first > last.
void cell_range(double lo, double hi, double origin, double resolution, long n, long &first, long &last) {
  first = static_cast<long>(std::ceil((lo - origin) / resolution - 0.5));
  last = static_cast<long>(std::ceil((hi - origin) / resolution - 0.5)) - 1;
  if (last < first) first = last = static_cast<long>(std::floor((0.5 * (lo + hi) - origin) / resolution));
  first = std::max(first, 0L);
  last = std::min(last, n - 1);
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

int32_t octo_shim_set_sensor_model(OctoShimTree *tree, const OctoShimSensorModel *model, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(model, "sensor model");
    const OctoShimSensorModel &m = *model;
    check_probability(m.prob_hit, "prob_hit");
    check_probability(m.prob_miss, "prob_miss");
    check_probability(m.clamping_min, "clamping_min");
    check_probability(m.clamping_max, "clamping_max");
    check_probability(m.occupancy_threshold, "occupancy_threshold");
    if (!(m.prob_miss < 0.5 && m.prob_hit > 0.5))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "prob_miss must be below 0.5 and prob_hit above it, got miss " +
                                                std::to_string(m.prob_miss) + ", hit " + std::to_string(m.prob_hit));
    if (!(m.clamping_min < m.occupancy_threshold && m.occupancy_threshold < m.clamping_max))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
           "need clamping_min < occupancy_threshold < clamping_max, got " + std::to_string(m.clamping_min) + ", " +
               std::to_string(m.occupancy_threshold) + ", " + std::to_string(m.clamping_max));
    tree->tree.setProbHit(m.prob_hit);
    tree->tree.setProbMiss(m.prob_miss);
    tree->tree.setClampingThresMin(m.clamping_min);
    tree->tree.setClampingThresMax(m.clamping_max);
    tree->tree.setOccupancyThres(m.occupancy_threshold);
  });
}

int32_t octo_shim_sensor_model(const OctoShimTree *tree, OctoShimSensorModel *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(out, "output pointer");
    const octomap::OcTree &t = tree->tree;
    *out = OctoShimSensorModel{t.getProbHit(), t.getProbMiss(), t.getClampingThresMin(), t.getClampingThresMax(),
                               t.getOccupancyThres()};
  });
}

int32_t octo_shim_insert_point_cloud(OctoShimTree *tree, const float *xyz, size_t num_points, const OctoShimPose *sensor,
                                     double max_range, int32_t discretize, int32_t lazy, size_t *inserted,
                                     ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(sensor, "sensor pose");
    require(inserted, "inserted count");
    *inserted = 0;
    if (num_points > 0) require(xyz, "xyz buffer");
    if (std::isnan(max_range)) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "max_range is NaN");
    const octomap::pose6d frame = pose_of(*sensor);
    const octomap::point3d origin = frame.trans();
    key_of(tree->tree, origin.x(), origin.y(), origin.z(), "sensor origin");
    octomap::OcTree &t = tree->tree;
    octomap::Pointcloud &scan = tree->cloud;
    scan.clear();
    scan.reserve(num_points);
    std::vector<std::size_t> index;  // input index of each kept point, for the error message
    index.reserve(num_points);
    for (std::size_t i = 0; i < num_points; ++i) {
      const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
      if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z))) continue;
      scan.push_back(x, y, z);
      index.push_back(i);
    }
    scan.transform(frame);
    // Every end point's key first (a point outside the tree's range fails before the tree changes); with
    // `discretize` one per end voxel, ending at the voxel's centre (octomap's computeDiscreteUpdate).
    octomap::KeySet &end_keys = tree->end_keys;
    std::vector<octomap::OcTreeKey> &ends = tree->ends;
    end_keys.clear();
    ends.clear();
    for (std::size_t j = 0; j < scan.size(); ++j) {
      const octomap::point3d &p = scan[j];
      const octomap::OcTreeKey key = key_of(t, p.x(), p.y(), p.z(), "point " + std::to_string(index[j]));
      if (discretize == 0) {
        ends.push_back(key);
      } else if (end_keys.insert(key).second) {
        ends.push_back(key);
        scan[ends.size() - 1] = t.keyToCoord(key);
      }
    }
    // The rays (octomap's computeUpdate): free voxels along each, the end voxel occupied unless the ray is cut at
    // max_range; occupied wins over free.
    octomap::KeySet &free_cells = tree->free_cells, &occupied_cells = tree->occupied_cells;
    free_cells.clear();
    occupied_cells.clear();
    for (std::size_t j = 0; j < ends.size(); ++j) {
      const octomap::point3d &p = scan[j];
      const bool within = max_range < 0.0 || (p - origin).norm() <= max_range;
      const octomap::point3d ray_end = within ? p : origin + (p - origin).normalized() * static_cast<float>(max_range);
      if (t.computeRayKeys(origin, ray_end, tree->ray)) free_cells.insert(tree->ray.begin(), tree->ray.end());
      if (within) occupied_cells.insert(ends[j]);
    }
    // The leaves only (octomap's lazy_eval), then, unless `lazy`, the inner nodes once for the whole insertion
    // and a prune instead of after every voxel.
    for (const octomap::OcTreeKey &key : free_cells)
      if (occupied_cells.find(key) == occupied_cells.end()) t.updateNode(key, false, true);
    for (const octomap::OcTreeKey &key : occupied_cells) t.updateNode(key, true, true);
    if (lazy == 0) {
      t.updateInnerOccupancy();
      t.prune();
    }
    *inserted = index.size();
  });
}

int32_t octo_shim_prune(OctoShimTree *tree, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    tree->tree.updateInnerOccupancy();
    tree->tree.prune();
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

int32_t octo_shim_occupied_leaves(const OctoShimTree *tree, const OctoShimBox *box, OctoShimLeaves *out,
                                  ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(out, "output pointer");
    *out = OctoShimLeaves{nullptr, 0};
    std::vector<OctoShimLeaf> leaves;
    const octomap::OcTree &t = tree->tree;
    auto keep = [&](const octomap::OcTreeNode &node, const octomap::point3d &centre, double size) {
      if (t.isNodeOccupied(node))
        leaves.push_back(OctoShimLeaf{centre.x(), centre.y(), centre.z(), size, node.getOccupancy()});
    };
    if (box == nullptr) {
      for (auto it = t.begin_leafs(), end = t.end_leafs(); it != end; ++it) keep(*it, it.getCoordinate(), it.getSize());
    } else {
      for (int i = 0; i < 3; ++i)
        if (!(box->min[i] <= box->max[i]))
          fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "bounding box: min " + point_text(box->min[0], box->min[1], box->min[2]) +
                                                    " is not below max " +
                                                    point_text(box->max[0], box->max[1], box->max[2]));
      const octomap::OcTreeKey lo = key_of(t, box->min[0], box->min[1], box->min[2], "bounding box corner");
      const octomap::OcTreeKey hi = key_of(t, box->max[0], box->max[1], box->max[2], "bounding box corner");
      for (auto it = t.begin_leafs_bbx(lo, hi), end = t.end_leafs_bbx(); it != end; ++it)
        keep(*it, it.getCoordinate(), it.getSize());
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

int32_t octo_shim_project(const OctoShimTree *tree, const OctoShimGrid *grid, double z_min, double z_max,
                          int8_t *cells, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(grid, "grid");
    const OctoShimGrid &g = *grid;
    if (g.width == 0 || g.height == 0) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "grid has no cells");
    require(cells, "cell buffer");
    if (!(std::isfinite(g.resolution) && g.resolution > 0))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "grid resolution must be finite and positive");
    if (!(z_min < z_max))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "height band: z_min " + std::to_string(z_min) + " is not below z_max " +
                                                std::to_string(z_max));
    const std::size_t n = static_cast<std::size_t>(g.width) * g.height;
    std::fill(cells, cells + n, static_cast<int8_t>(-1));
    const octomap::OcTree &t = tree->tree;
    if (t.getRoot() == nullptr) return;
    const double x_max = g.origin_x + g.width * g.resolution, y_max = g.origin_y + g.height * g.resolution;
    const octomap::OcTreeKey lo = key_of(t, g.origin_x, g.origin_y, z_min, "grid corner");
    const octomap::OcTreeKey hi = key_of(t, x_max, y_max, z_max, "grid corner");
    // Nodes no bigger than a grid cell suffice: an inner node's occupancy is its children's maximum, so it is
    // occupied when one of them is and free when all its known ones are (the band is rounded out to that size).
    unsigned depth = t.getTreeDepth();
    for (double size = t.getResolution(); depth > 1 && 2 * size <= g.resolution * (1 + 1e-6); size *= 2) --depth;
    for (auto it = t.begin_leafs_bbx(lo, hi, depth), end = t.end_leafs_bbx(); it != end; ++it) {
      const double half = 0.5 * it.getSize();
      const octomap::point3d c = it.getCoordinate();
      // octomap's bbx iterator also yields nodes that only touch the box: take only those reaching into the band.
      const double touch = 1e-3 * t.getResolution();
      if (c.z() + half <= z_min + touch || c.z() - half >= z_max - touch) continue;
      long i0, i1, j0, j1;
      cell_range(c.x() - half, c.x() + half, g.origin_x, g.resolution, g.width, i0, i1);
      cell_range(c.y() - half, c.y() + half, g.origin_y, g.resolution, g.height, j0, j1);
      const int8_t value = t.isNodeOccupied(*it) ? 100 : 0;
      for (long j = j0; j <= j1; ++j)
        for (long i = i0; i <= i1; ++i) {
          int8_t &cell = cells[static_cast<std::size_t>(j) * g.width + static_cast<std::size_t>(i)];
          if (value > cell) cell = value;
        }
    }
  });
}

int32_t octo_shim_write_file(const OctoShimTree *tree, const char *path, int32_t format, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(tree, "tree");
    require(path, "path");
    require_format(format);
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    if (!file) fail(OBJSEARCH_SHIM_IO, std::string("cannot open '") + path + "' for writing: " + std::strerror(errno));
    ConsoleCapture console;
    const bool written = format == OCTO_SHIM_BINARY ? tree->tree.writeBinaryConst(file) : tree->tree.write(file);
    file.close();
    if (!written || file.fail()) {
      const std::string why = console.text();
      fail(OBJSEARCH_SHIM_IO, std::string("cannot write '") + path + "'" + (why.empty() ? "" : ": " + why));
    }
  });
}

int32_t octo_shim_read_file(const char *path_c, int32_t format, OctoShimTree **out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require(path_c, "path");
    require(out, "output pointer");
    require_format(format);
    *out = nullptr;
    const std::string path(path_c);
    const std::string bytes = read_whole_file(path);
    const FileHeader header = parse_header(bytes, path, format);
    const unsigned long long nodes = scan_nodes(bytes, header.data_offset, format, header.size == 0, path);
    if (nodes != header.size)
      fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is corrupt: its header declares " + std::to_string(header.size) +
                                 " nodes, the data holds " + std::to_string(nodes));
    std::unique_ptr<OctoShimTree> tree(new OctoShimTree(header.resolution));
    ConsoleCapture console;
    std::istringstream stream(bytes);
    bool read;
    if (format == OCTO_SHIM_BINARY) {
      read = tree->tree.readBinary(stream);
    } else {
      stream.seekg(static_cast<std::streamoff>(header.data_offset));
      read = header.size == 0 || tree->tree.readData(stream);
    }
    if (!read) {
      const std::string why = console.text();
      fail(OBJSEARCH_SHIM_FORMAT, "octomap rejected '" + path + "'" + (why.empty() ? "" : ": " + why));
    }
    *out = tree.release();
  });
}

}  // extern "C"
