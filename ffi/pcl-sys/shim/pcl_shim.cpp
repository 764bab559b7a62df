// pcl_shim.cpp: the C ABI of pcl_shim.h over PCL 1.13. All templates, Eigen and Boost stay in this file.
//
// Error reporting (objsearch_shim_guard.hpp, shared with the other shims): PCL reports most failures by printing
// to the console (pcl::console::print writes to the C `stderr` stream, the *_STREAM macros to std::cerr) and
// returning -1. While PCL runs, both streams are captured into memory, so nothing reaches the terminal and the
// captured text becomes the error message. Warnings and info are silenced for good with setVerbosityLevel(L_ERROR).

#include "pcl_shim.h"

#include "objsearch_shim_guard.hpp"

// GCC 12 reports a false -Warray-bounds in Eigen's unaligned SSE loads once PCL's TransformationEstimationSVD (ICP)
// is inlined; the diagnostic state follows the headers' text, so it is silenced for PCL's headers only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/common/centroid.h>
#include <pcl/common/common.h>
#include <pcl/common/point_tests.h>
#include <pcl/common/transforms.h>
#include <pcl/console/print.h>
#include <pcl/correspondence.h>
#include <pcl/exceptions.h>
#include <pcl/features/board.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/features/shot_omp.h>
#include <pcl/filters/filter.h>
#include <pcl/filters/passthrough.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/recognition/cg/hough_3d.h>
#include <pcl/registration/correspondence_estimation.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>
#pragma GCC diagnostic pop

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <new>
#include <sstream>
#include <string>
#include <vector>

namespace {

using objsearch_shim::ConsoleCapture;
using objsearch_shim::fail;

/// Runs a shim body under the shared exception guard. PCL's warnings and info are silenced for good on first
/// use, so that only its errors reach the captured console text.
template <typename Body>
int32_t guarded(ObjsearchShimError *err, Body body) noexcept {
  static std::once_flag quiet;
  return objsearch_shim::guarded(err, "PCL", [&] {
    std::call_once(quiet, [] { pcl::console::setVerbosityLevel(pcl::console::L_ERROR); });
    body();
  });
}

/// The message of a PCL exception, without the ": " that PCL puts first when it has no file name.
const char *exception_text(const pcl::PCLException &e) noexcept {
  const char *text = e.what();
  while (*text == ':' || *text == ' ') ++text;
  return text;
}

void require_out(const void *out) {
  if (out == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "output pointer is NULL");
}

void check_view(const PclShimCloudView *view) {
  if (view == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "cloud pointer is NULL");
  if (static_cast<std::size_t>(view->width) * view->height != view->num_points)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "cloud has " + std::to_string(view->num_points) + " points but width " +
                                        std::to_string(view->width) + " x height " + std::to_string(view->height));
  if (view->num_points > 0 && view->xyz == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "cloud xyz buffer is NULL");
}

void set_xyz(pcl::PointXYZ &p, const float *xyz, const uint8_t *) {
  p.x = xyz[0];
  p.y = xyz[1];
  p.z = xyz[2];
}

void set_xyz(pcl::PointXYZRGBA &p, const float *xyz, const uint8_t *rgb) {
  p.x = xyz[0];
  p.y = xyz[1];
  p.z = xyz[2];
  p.r = rgb[0];
  p.g = rgb[1];
  p.b = rgb[2];
  p.a = 255;
}

template <typename PointT>
typename pcl::PointCloud<PointT>::Ptr to_pcl(const PclShimCloudView &view) {
  typename pcl::PointCloud<PointT>::Ptr cloud(new pcl::PointCloud<PointT>);
  cloud->resize(view.num_points);
  for (std::size_t i = 0; i < view.num_points; ++i)
    set_xyz((*cloud)[i], view.xyz + 3 * i, view.rgb == nullptr ? nullptr : view.rgb + 3 * i);
  cloud->width = view.width;
  cloud->height = view.height;
  cloud->is_dense = false;  // makes PCL check every point for NaNs
  return cloud;
}

/// Allocates the output buffers (malloc, freed by pcl_shim_cloud_release).
void allocate(PclShimCloud *out, std::size_t num_points, bool with_rgb, uint32_t width, uint32_t height) {
  std::memset(out, 0, sizeof *out);
  if (num_points > 0) {
    out->xyz = static_cast<float *>(std::malloc(num_points * 3 * sizeof(float)));
    if (out->xyz == nullptr) throw std::bad_alloc();
    if (with_rgb) {
      out->rgb = static_cast<uint8_t *>(std::malloc(num_points * 3));
      if (out->rgb == nullptr) {
        std::free(out->xyz);
        out->xyz = nullptr;
        throw std::bad_alloc();
      }
    }
  }
  out->has_rgb = with_rgb ? 1 : 0;
  out->num_points = num_points;
  out->width = width;
  out->height = height;
}

void from_pcl(const pcl::PointCloud<pcl::PointXYZ> &cloud, PclShimCloud *out) {
  allocate(out, cloud.size(), false, cloud.width, cloud.height);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out->xyz[3 * i] = cloud[i].x;
    out->xyz[3 * i + 1] = cloud[i].y;
    out->xyz[3 * i + 2] = cloud[i].z;
  }
}

void from_pcl(const pcl::PointCloud<pcl::PointXYZRGBA> &cloud, PclShimCloud *out) {
  allocate(out, cloud.size(), true, cloud.width, cloud.height);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    out->xyz[3 * i] = cloud[i].x;
    out->xyz[3 * i + 1] = cloud[i].y;
    out->xyz[3 * i + 2] = cloud[i].z;
    out->rgb[3 * i] = cloud[i].r;
    out->rgb[3 * i + 1] = cloud[i].g;
    out->rgb[3 * i + 2] = cloud[i].b;
  }
}

/// Fails with an I/O error unless `path` names a readable regular file.
void check_readable_file(const std::string &path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) fail(OBJSEARCH_SHIM_IO, "cannot open '" + path + "': " + std::strerror(errno));
  if (S_ISDIR(info.st_mode)) fail(OBJSEARCH_SHIM_IO, "cannot read '" + path + "': it is a directory");
  if (!S_ISREG(info.st_mode)) fail(OBJSEARCH_SHIM_IO, "cannot read '" + path + "': not a regular file");
  std::ifstream probe(path, std::ios::binary);
  if (!probe) fail(OBJSEARCH_SHIM_IO, "cannot open '" + path + "' for reading: " + std::strerror(errno));
  if (info.st_size == 0) fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is empty, not a PCD file");
}

/// PCL's readHeader allocates POINTS x (bytes per point) before reading any data, so a corrupt header could
/// demand gigabytes. Scans the header's SIZE, COUNT, WIDTH, HEIGHT and POINTS lines and fails when the declared
/// data could not possibly fit in the file (allowing for 100:1 compression, more than LZF achieves).
void check_declared_size(const std::string &path) {
  std::ifstream file(path, std::ios::binary);
  std::string head(64 * 1024, '\0');
  file.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(file.gcount()));
  std::istringstream header(head);
  double point_step = 0, width = 0, height = 0, points = -1;
  std::vector<double> sizes, counts;
  std::string line;
  for (int n = 0; n < 64 && std::getline(header, line); ++n) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    std::vector<double> values;
    for (double v; words >> v;) values.push_back(v);
    if (key == "SIZE") sizes = values;
    if (key == "COUNT") counts = values;
    if (key == "WIDTH" && !values.empty()) width = values[0];
    if (key == "HEIGHT" && !values.empty()) height = values[0];
    if (key == "POINTS" && !values.empty()) points = values[0];
    if (key == "DATA") break;
  }
  for (std::size_t i = 0; i < sizes.size(); ++i) point_step += sizes[i] * (i < counts.size() ? counts[i] : 1);
  const double declared = point_step * std::max(points >= 0 ? points : 0.0, width * height);
  file.clear();
  file.seekg(0, std::ios::end);
  const double file_size = static_cast<double>(file.tellg());
  if (declared > 100 * file_size + (1 << 20)) {
    std::ostringstream text;
    text << "'" << path << "' is corrupt: its header declares " << declared << " bytes of point data but the file"
         << " has only " << file_size << " bytes";
    fail(OBJSEARCH_SHIM_FORMAT, text.str());
  }
}

std::string field_list(const pcl::PCLPointCloud2 &blob) {
  std::string names;
  for (const auto &field : blob.fields) names += (names.empty() ? "" : " ") + field.name;
  return names.empty() ? "none" : names;
}

const pcl::PCLPointField *find_field(const pcl::PCLPointCloud2 &blob, const std::string &name) {
  for (const auto &field : blob.fields)
    if (field.name == name) return &field;
  return nullptr;
}

/// The float coordinate field `name`, or a format error naming the file and what it has instead.
const pcl::PCLPointField &coordinate_field(const pcl::PCLPointCloud2 &blob, const std::string &name,
                                           const std::string &path) {
  const pcl::PCLPointField *field = find_field(blob, name);
  if (field == nullptr)
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' has no '" + name + "' field (fields: " + field_list(blob) + ")");
  if (field->datatype != pcl::PCLPointField::FLOAT32 || field->count != 1)
    fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "': field '" + name + "' is not a single 4-byte float (TYPE F, SIZE 4, COUNT 1)");
  return *field;
}

template <typename PointT>
void write_pcd(const std::string &path, const pcl::PointCloud<PointT> &cloud, int32_t format) {
  pcl::PCDWriter writer;
  ConsoleCapture console;
  int result = -1;
  switch (format) {
    case PCL_SHIM_PCD_ASCII:
      result = writer.writeASCII(path, cloud, std::numeric_limits<float>::max_digits10);
      break;
    case PCL_SHIM_PCD_BINARY:
      result = writer.writeBinary(path, cloud);
      break;
    case PCL_SHIM_PCD_BINARY_COMPRESSED:
      result = writer.writeBinaryCompressed(path, cloud);
      break;
    default:
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "unknown PCD format " + std::to_string(format));
  }
  if (result != 0) {
    std::string why = console.text();
    fail(OBJSEARCH_SHIM_IO, "cannot write '" + path + "'" + (why.empty() ? "" : ": " + why));
  }
  struct stat info {};
  if (format == PCL_SHIM_PCD_ASCII && ::stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode)) {
    // PCL's ASCII writer ignores stream errors (a full disk goes unnoticed), so read the file back.
    pcl::PCLPointCloud2 written;
    if (pcl::PCDReader().read(path, written) != 0 || written.width != cloud.width || written.height != cloud.height) {
      std::string why = console.text();
      fail(OBJSEARCH_SHIM_IO, "'" + path + "' was not written completely" + (why.empty() ? "" : ": " + why));
    }
  }
}

template <typename PointT>
void voxel_grid(const PclShimCloudView &view, float leaf_x, float leaf_y, float leaf_z, PclShimCloud *out) {
  auto cloud = to_pcl<PointT>(view);
  std::size_t finite = 0;
  for (const auto &p : *cloud) finite += pcl::isFinite(p) ? 1 : 0;
  pcl::PointCloud<PointT> filtered;
  if (finite > 0) {
    // PCL would only warn and return the input unchanged when the voxel indices overflow 32 bits.
    PointT lo, hi;
    pcl::getMinMax3D(*cloud, lo, hi);
    const double nx = std::floor(hi.x / leaf_x) - std::floor(lo.x / leaf_x) + 1;
    const double ny = std::floor(hi.y / leaf_y) - std::floor(lo.y / leaf_y) + 1;
    const double nz = std::floor(hi.z / leaf_z) - std::floor(lo.z / leaf_z) + 1;
    if (nx * ny * nz > static_cast<double>(std::numeric_limits<int32_t>::max()))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "leaf size too small for the cloud's extent: " + std::to_string(nx * ny * nz) +
                                          " voxels exceed PCL's 2^31 voxel-index limit");
    pcl::VoxelGrid<PointT> filter;
    filter.setInputCloud(cloud);
    filter.setLeafSize(leaf_x, leaf_y, leaf_z);
    filter.filter(filtered);
  }
  filtered.width = static_cast<uint32_t>(filtered.size());
  filtered.height = 1;
  from_pcl(filtered, out);
}

template <typename PointT>
void pass_through(const PclShimCloudView &view, const char *field, float min, float max, PclShimCloud *out) {
  auto cloud = to_pcl<PointT>(view);
  pcl::PointCloud<PointT> filtered;
  pcl::PassThrough<PointT> filter;
  filter.setInputCloud(cloud);
  filter.setFilterFieldName(field);
  filter.setFilterLimits(min, max);
  filter.filter(filtered);
  from_pcl(filtered, out);
}

template <typename PointT>
void remove_nans(const PclShimCloudView &view, PclShimCloud *out) {
  auto cloud = to_pcl<PointT>(view);
  pcl::PointCloud<PointT> filtered;
  pcl::Indices kept;
  pcl::removeNaNFromPointCloud(*cloud, filtered, kept);
  filtered.width = static_cast<uint32_t>(filtered.size());
  filtered.height = 1;
  from_pcl(filtered, out);
}

// ---- Recognition by correspondence grouping -------------------------------------------------------------------

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using Descriptors = pcl::PointCloud<pcl::SHOT352>;
using Frames = pcl::PointCloud<pcl::ReferenceFrame>;
using Pose = Eigen::Matrix4f;
using Poses = std::vector<Pose, Eigen::aligned_allocator<Pose>>;

/// A number as printed by iostreams (6 significant digits, scientific when small), for messages.
std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/// Fails with a library error naming `what`, with PCL's console text when it printed any.
void fail_library(const std::string &what, ConsoleCapture &console) {
  const std::string why = console.text();
  fail(OBJSEARCH_SHIM_LIBRARY, what + (why.empty() ? "" : ": " + why));
}

void check_params(const PclShimRecognitionParams &p) {
  if (p.normal_neighbours < 1)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "recognition parameter normal_neighbours must be at least 1, got " + std::to_string(p.normal_neighbours));
  if (p.icp_max_iterations < 1)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "recognition parameter icp_max_iterations must be at least 1, got " + std::to_string(p.icp_max_iterations));
  const std::pair<const char *, float> positive[] = {
      {"model_sampling_radius", p.model_sampling_radius},
      {"scene_sampling_radius", p.scene_sampling_radius},
      {"descriptor_radius", p.descriptor_radius},
      {"max_descriptor_distance_squared", p.max_descriptor_distance_squared},
      {"reference_frame_radius", p.reference_frame_radius},
      {"hough_bin_size", p.hough_bin_size},
      {"hough_threshold", p.hough_threshold},
      {"icp_max_correspondence_distance", p.icp_max_correspondence_distance},
      {"inlier_distance", p.inlier_distance},
      {"min_inlier_fraction", p.min_inlier_fraction},
  };
  for (const auto &param : positive)
    if (!(std::isfinite(param.second) && param.second > 0))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string("recognition parameter ") + param.first +
                                                " must be finite and positive, got " + number(param.second));
  if (p.min_inlier_fraction > 1)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "recognition parameter min_inlier_fraction must be at most 1, got " + number(p.min_inlier_fraction));
}

/// The finite points of `view` as an unorganised cloud; fails when there are none.
Cloud::Ptr finite_cloud(const PclShimCloudView &view, const char *which) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(view.num_points);
  for (std::size_t i = 0; i < view.num_points; ++i) {
    const float *p = view.xyz + 3 * i;
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  }
  if (cloud->empty())
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string("the ") + which + " cloud has no finite point (" +
                                              std::to_string(view.num_points) + " points in all)");
  cloud->width = static_cast<uint32_t>(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

Normals::Ptr estimate_normals(const Cloud::ConstPtr &cloud, int neighbours, const char *which) {
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimation;
  estimation.setKSearch(neighbours);
  estimation.setInputCloud(cloud);
  Normals::Ptr normals(new Normals);
  ConsoleCapture console;
  estimation.compute(*normals);
  if (normals->size() != cloud->size()) fail_library(std::string("normal estimation of the ") + which + " failed", console);
  return normals;
}

Cloud::Ptr uniform_keypoints(const Cloud::ConstPtr &cloud, float radius, const char *which) {
  pcl::UniformSampling<pcl::PointXYZ> sampling;
  sampling.setInputCloud(cloud);
  sampling.setRadiusSearch(radius);
  Cloud::Ptr keypoints(new Cloud);
  ConsoleCapture console;
  sampling.filter(*keypoints);
  if (keypoints->empty()) {
    const std::string why = console.text();
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string("uniform sampling of the ") + which + " with radius " +
                                              number(radius) + " kept no keypoint" + (why.empty() ? "" : ": " + why));
  }
  return keypoints;
}

Descriptors::Ptr shot_descriptors(const Cloud::ConstPtr &keypoints, const Normals::ConstPtr &normals,
                                  const Cloud::ConstPtr &surface, float radius, const char *which) {
  pcl::SHOTEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> shot;
  shot.setRadiusSearch(radius);
  shot.setInputCloud(keypoints);
  shot.setInputNormals(normals);
  shot.setSearchSurface(surface);
  Descriptors::Ptr descriptors(new Descriptors);
  ConsoleCapture console;
  shot.compute(*descriptors);
  if (descriptors->size() != keypoints->size())
    fail_library(std::string("SHOT estimation of the ") + which + " failed", console);
  return descriptors;
}

Frames::Ptr board_frames(const Cloud::ConstPtr &keypoints, const Normals::ConstPtr &normals,
                         const Cloud::ConstPtr &surface, float radius, const char *which) {
  pcl::BOARDLocalReferenceFrameEstimation<pcl::PointXYZ, pcl::Normal, pcl::ReferenceFrame> board;
  board.setFindHoles(true);
  board.setRadiusSearch(radius);
  board.setInputCloud(keypoints);
  board.setInputNormals(normals);
  board.setSearchSurface(surface);
  Frames::Ptr frames(new Frames);
  ConsoleCapture console;
  board.compute(*frames);
  if (frames->size() != keypoints->size())
    fail_library(std::string("BOARD reference frames of the ") + which + " failed", console);
  return frames;
}

bool finite_descriptor(const pcl::SHOT352 &d) {
  return std::all_of(std::begin(d.descriptor), std::end(d.descriptor), [](float v) { return std::isfinite(v); });
}

bool finite_frame(const pcl::ReferenceFrame &f) {
  return std::all_of(std::begin(f.rf), std::end(f.rf), [](float v) { return std::isfinite(v); });
}

/// Pairs every scene descriptor with its nearest model descriptor (query = model keypoint, match = scene
/// keypoint) when their squared distance is below `max_squared`; non-finite descriptors take no part.
pcl::Correspondences match_descriptors(const Descriptors &model, const Descriptors &scene, float max_squared) {
  Descriptors::Ptr finite(new Descriptors);
  std::vector<int> model_index;
  for (std::size_t i = 0; i < model.size(); ++i)
    if (finite_descriptor(model[i])) {
      finite->push_back(model[i]);
      model_index.push_back(static_cast<int>(i));
    }
  pcl::Correspondences matches;
  if (finite->empty()) return matches;
  finite->width = static_cast<uint32_t>(finite->size());
  finite->height = 1;
  finite->is_dense = true;
  pcl::KdTreeFLANN<pcl::SHOT352> tree;
  ConsoleCapture console;
  tree.setInputCloud(finite);
  pcl::Indices nearest(1);
  std::vector<float> squared(1);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    if (!finite_descriptor(scene[i])) continue;
    if (tree.nearestKSearch(scene[i], 1, nearest, squared) == 1 && squared[0] < max_squared)
      matches.emplace_back(model_index[nearest[0]], static_cast<int>(i), squared[0]);
  }
  return matches;
}

/// Hough3DGrouping allocates one double per bin of the box spanning the votes, without checking the count. The
/// votes lie within the model's keypoint radius of the scene's keypoints: fail before PCL would allocate more
/// than 5e7 bins (400 MB).
void check_hough_space(const Cloud &model_keypoints, const Cloud &scene_keypoints, float bin_size) {
  Eigen::Vector4f centroid;
  pcl::compute3DCentroid(model_keypoints, centroid);
  double radius = 0;
  for (const auto &p : model_keypoints)
    radius = std::max(radius, static_cast<double>((p.getVector3fMap() - centroid.head<3>()).norm()));
  Eigen::Vector4f min, max;
  pcl::getMinMax3D(scene_keypoints, min, max);
  double bins = 1;
  for (int k = 0; k < 3; ++k) bins *= std::ceil((max[k] - min[k] + 2 * radius) / bin_size) + 1;
  const double limit = 5e7;
  if (bins > limit)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "recognition parameter hough_bin_size " + number(bin_size) +
                                              " is too small for these clouds: the Hough space would have " +
                                              number(bins) + " bins (at most " + number(limit) + ")");
}

struct Hypothesis {
  Pose pose;
  std::size_t correspondences;
};

/// Number of the correspondences whose model keypoint lands within `tolerance` of its scene keypoint under `pose`.
std::size_t agreeing(const pcl::Correspondences &cluster, const Pose &pose, const Cloud &model_keypoints,
                     const Cloud &scene_keypoints, float tolerance) {
  std::size_t count = 0;
  for (const auto &c : cluster) {
    const Eigen::Vector3f moved = pose.topLeftCorner<3, 3>() * model_keypoints[c.index_query].getVector3fMap() +
                                  pose.topRightCorner<3, 1>();
    if ((moved - scene_keypoints[c.index_match].getVector3fMap()).norm() <= tolerance) ++count;
  }
  return count;
}

/// Hough3D voting over the correspondences whose keypoints both have a finite reference frame. Hough3D's RANSAC
/// returns the identity and all of a cluster's correspondences when it finds no pose, so each pose is checked
/// against its cluster: a hypothesis needs at least 3 correspondences (the fewest that fix a rigid pose) that agree
/// with it to within a Hough bin, and counts only those.
std::vector<Hypothesis> group(const Cloud::ConstPtr &model_keypoints, const Frames::ConstPtr &model_frames,
                              const Cloud::ConstPtr &scene_keypoints, const Frames::ConstPtr &scene_frames,
                              const pcl::Correspondences &matches, const PclShimRecognitionParams &params) {
  pcl::CorrespondencesPtr usable(new pcl::Correspondences);
  for (const auto &m : matches)
    if (finite_frame((*model_frames)[m.index_query]) && finite_frame((*scene_frames)[m.index_match])) usable->push_back(m);
  std::vector<Hypothesis> hypotheses;
  if (usable->empty()) return hypotheses;
  check_hough_space(*model_keypoints, *scene_keypoints, params.hough_bin_size);

  pcl::Hough3DGrouping<pcl::PointXYZ, pcl::PointXYZ, pcl::ReferenceFrame, pcl::ReferenceFrame> hough;
  hough.setHoughBinSize(params.hough_bin_size);
  hough.setHoughThreshold(params.hough_threshold);
  hough.setUseInterpolation(true);
  hough.setUseDistanceWeight(false);
  hough.setInputCloud(model_keypoints);
  hough.setInputRf(model_frames);
  hough.setSceneCloud(scene_keypoints);
  hough.setSceneRf(scene_frames);
  hough.setModelSceneCorrespondences(usable);
  Poses poses;
  std::vector<pcl::Correspondences> clusters;
  {
    // recognize() is false both when no bin reaches the threshold and when an input is missing (never: all are set).
    ConsoleCapture console;
    hough.recognize(poses, clusters);
  }
  for (std::size_t i = 0; i < poses.size() && i < clusters.size(); ++i) {
    if (!poses[i].allFinite()) continue;
    const std::size_t support =
        agreeing(clusters[i], poses[i], *model_keypoints, *scene_keypoints, params.hough_bin_size);
    if (support >= 3) hypotheses.push_back({poses[i], support});
  }
  return hypotheses;
}

/// Fraction of `points` that have a point of `tree` within `distance`. The search is bounded by the distance:
/// an unbounded nearest-neighbour query visits most of the kd-tree for a point far from its cloud.
float fraction_near(const Cloud &points, pcl::search::KdTree<pcl::PointXYZ> &tree, float distance) {
  pcl::Indices nearest(1);
  std::vector<float> squared(1);
  std::size_t near = 0;
  for (const auto &p : points)
    if (tree.radiusSearch(p, distance, nearest, squared, 1) > 0) ++near;
  return points.empty() ? 0.0f : static_cast<float>(near) / static_cast<float>(points.size());
}

/// ICP's closest-point pairing, with the search bounded by the pairing distance. PCL's own pairing runs an
/// unbounded nearest-neighbour query per point, which took seconds per wrong hypothesis (its model far from the
/// scene's points).
class BoundedClosestPoints : public pcl::registration::CorrespondenceEstimation<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  void determineCorrespondences(pcl::Correspondences &pairs, double max_distance) override {
    if (!initCompute()) return;
    pairs.clear();
    pairs.reserve(indices_->size());
    pcl::Indices nearest(1);
    std::vector<float> squared(1);
    for (const auto i : *indices_)
      if (tree_->radiusSearch((*input_)[i], max_distance, nearest, squared, 1) > 0)
        pairs.emplace_back(i, nearest[0], squared[0]);
    deinitCompute();
  }

  pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr clone() const override {
    return pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr(
        new BoundedClosestPoints(*this));
  }
};

/// Refines every hypothesis by ICP (the model's keypoints to the scene's points) and checks it by the fraction of
/// the model's points that land within inlier_distance of a scene point. Returns the instances best first
/// (accepted, then by inlier fraction and correspondences), without those that cover the same points as a better
/// one (at least half of their moved keypoints within inlier_distance of the better one's moved model):
/// hypotheses from neighbouring Hough bins converge onto the same object.
std::vector<PclShimInstance> verify(const std::vector<Hypothesis> &hypotheses, const Cloud::ConstPtr &model,
                                    const Cloud::ConstPtr &model_keypoints, const Cloud::ConstPtr &scene,
                                    const PclShimRecognitionParams &params) {
  using Tree = pcl::search::KdTree<pcl::PointXYZ>;
  struct Verified {
    PclShimInstance instance;
    Pose pose;
  };
  std::vector<Verified, Eigen::aligned_allocator<Verified>> verified;
  if (hypotheses.empty()) return {};
  Tree::Ptr scene_tree(new Tree);
  ConsoleCapture console;  // ICP reports a hypothesis without close pairs as an error; it then keeps its pose
  scene_tree->setInputCloud(scene);
  for (const auto &hypothesis : hypotheses) {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    icp.setCorrespondenceEstimation(
        pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr(new BoundedClosestPoints));
    icp.setInputSource(model_keypoints);
    icp.setInputTarget(scene);
    icp.setSearchMethodTarget(scene_tree, true);
    icp.setMaximumIterations(params.icp_max_iterations);
    icp.setMaxCorrespondenceDistance(params.icp_max_correspondence_distance);
    icp.setTransformationEpsilon(1e-12);
    Cloud aligned;
    icp.align(aligned, hypothesis.pose);
    Verified v{};
    v.pose = icp.hasConverged() && icp.getFinalTransformation().allFinite() ? icp.getFinalTransformation()
                                                                             : hypothesis.pose;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) v.instance.pose[4 * r + c] = v.pose(r, c);
    v.instance.correspondences = static_cast<uint32_t>(hypothesis.correspondences);
    Cloud moved;
    pcl::transformPointCloud(*model, moved, v.pose);
    v.instance.inlier_fraction = fraction_near(moved, *scene_tree, params.inlier_distance);
    v.instance.accepted = v.instance.inlier_fraction >= params.min_inlier_fraction ? 1 : 0;
    verified.push_back(v);
  }
  std::stable_sort(verified.begin(), verified.end(), [](const Verified &a, const Verified &b) {
    const auto &x = a.instance, &y = b.instance;
    if (x.accepted != y.accepted) return x.accepted > y.accepted;
    if (x.inlier_fraction != y.inlier_fraction) return x.inlier_fraction > y.inlier_fraction;
    return x.correspondences > y.correspondences;
  });
  std::vector<PclShimInstance> instances;
  std::vector<Tree::Ptr> kept;  // the moved model of every instance kept so far
  for (const auto &v : verified) {
    Cloud moved_keypoints;
    pcl::transformPointCloud(*model_keypoints, moved_keypoints, v.pose);
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const Tree::Ptr &tree) {
      return fraction_near(moved_keypoints, *tree, params.inlier_distance) >= 0.5f;
    });
    if (duplicate) continue;
    Cloud::Ptr moved(new Cloud);
    pcl::transformPointCloud(*model, *moved, v.pose);
    Tree::Ptr tree(new Tree);
    tree->setInputCloud(moved);
    kept.push_back(tree);
    instances.push_back(v.instance);
  }
  return instances;
}

/// Times the stages of one recognition into `stats` and reports their start and end to the caller's callback.
class Stages {
 public:
  Stages(PclShimStageCallback on_stage, void *user, PclShimRecognitionStats &stats)
      : on_stage_(on_stage), user_(user), stats_(stats) {}

  template <typename Body>
  void run(PclShimStage stage, Body body) {
    if (on_stage_ != nullptr) on_stage_(user_, stage, 0, 0.0);
    const auto start = std::chrono::steady_clock::now();
    body();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats_.seconds[stage] = seconds;
    if (on_stage_ != nullptr) on_stage_(user_, stage, 1, seconds);
  }

 private:
  PclShimStageCallback on_stage_;
  void *user_;
  PclShimRecognitionStats &stats_;
};

}  // namespace

extern "C" {

int32_t pcl_shim_read_pcd(const char *path_c, PclShimCloud *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require_out(out);
    std::memset(out, 0, sizeof *out);
    if (path_c == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "path is NULL");
    const std::string path(path_c);
    check_readable_file(path);
    check_declared_size(path);

    pcl::PCDReader reader;
    pcl::PCLPointCloud2 blob;
    {
      ConsoleCapture console;
      Eigen::Vector4f origin;
      Eigen::Quaternionf orientation;
      int version = 0, data_type = 0;
      unsigned int data_index = 0;
      if (reader.readHeader(path, blob, origin, orientation, version, data_type, data_index) != 0) {
        std::string why = console.text();
        fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' has no valid PCD header" + (why.empty() ? "" : ": " + why));
      }
    }
    if (blob.fields.empty())
      fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' is not a PCD file: its header declares no FIELDS");
    const auto &fx = coordinate_field(blob, "x", path);
    const auto &fy = coordinate_field(blob, "y", path);
    const auto &fz = coordinate_field(blob, "z", path);
    {
      ConsoleCapture console;
      if (reader.read(path, blob) != 0) {
        std::string why = console.text();
        fail(OBJSEARCH_SHIM_FORMAT, "cannot read the points of '" + path + "'" + (why.empty() ? "" : ": " + why));
      }
    }
    const std::size_t num_points = static_cast<std::size_t>(blob.width) * blob.height;
    if (blob.data.size() < num_points * blob.point_step)
      fail(OBJSEARCH_SHIM_FORMAT, "'" + path + "' holds " + std::to_string(blob.data.size()) + " bytes of point data, " +
                                std::to_string(num_points * blob.point_step) + " expected");
    const pcl::PCLPointField *colour = find_field(blob, "rgb");
    if (colour == nullptr) colour = find_field(blob, "rgba");
    if (colour != nullptr && (pcl::getFieldSize(colour->datatype) != 4 || colour->count != 1)) colour = nullptr;

    allocate(out, num_points, colour != nullptr, blob.width, blob.height);
    for (std::size_t i = 0; i < num_points; ++i) {
      const uint8_t *point = blob.data.data() + i * blob.point_step;
      std::memcpy(out->xyz + 3 * i, point + fx.offset, sizeof(float));
      std::memcpy(out->xyz + 3 * i + 1, point + fy.offset, sizeof(float));
      std::memcpy(out->xyz + 3 * i + 2, point + fz.offset, sizeof(float));
      if (colour != nullptr) {
        uint32_t packed = 0;  // 0xAARRGGBB, the same bits for "rgb" (packed float) and "rgba"
        std::memcpy(&packed, point + colour->offset, sizeof packed);
        out->rgb[3 * i] = static_cast<uint8_t>(packed >> 16);
        out->rgb[3 * i + 1] = static_cast<uint8_t>(packed >> 8);
        out->rgb[3 * i + 2] = static_cast<uint8_t>(packed);
      }
    }
  });
}

int32_t pcl_shim_write_pcd(const char *path, const PclShimCloudView *cloud, int32_t format, ObjsearchShimError *err) {
  return guarded(err, [&] {
    if (path == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "path is NULL");
    check_view(cloud);
    if (cloud->num_points == 0) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "cannot write an empty cloud as PCD");
    if (!std::ofstream(path, std::ios::binary | std::ios::trunc))
      fail(OBJSEARCH_SHIM_IO, std::string("cannot open '") + path + "' for writing: " + std::strerror(errno));
    try {
      if (cloud->rgb != nullptr)
        write_pcd(path, *to_pcl<pcl::PointXYZRGBA>(*cloud), format);
      else
        write_pcd(path, *to_pcl<pcl::PointXYZ>(*cloud), format);
    } catch (const pcl::PCLException &e) {
      fail(OBJSEARCH_SHIM_LIBRARY, std::string("cannot write '") + path + "': PCL exception: " + exception_text(e));
    }
  });
}

int32_t pcl_shim_voxel_grid(const PclShimCloudView *cloud, float leaf_x, float leaf_y, float leaf_z,
                            PclShimCloud *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require_out(out);
    std::memset(out, 0, sizeof *out);
    check_view(cloud);
    for (float leaf : {leaf_x, leaf_y, leaf_z})
      if (!(std::isfinite(leaf) && leaf > 0))
        fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "voxel leaf size must be finite and positive, got " + std::to_string(leaf));
    ConsoleCapture console;
    if (cloud->rgb != nullptr)
      voxel_grid<pcl::PointXYZRGBA>(*cloud, leaf_x, leaf_y, leaf_z, out);
    else
      voxel_grid<pcl::PointXYZ>(*cloud, leaf_x, leaf_y, leaf_z, out);
  });
}

int32_t pcl_shim_pass_through(const PclShimCloudView *cloud, int32_t axis, float min, float max,
                              PclShimCloud *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require_out(out);
    std::memset(out, 0, sizeof *out);
    check_view(cloud);
    static const char *const fields[] = {"x", "y", "z"};
    if (axis < PCL_SHIM_AXIS_X || axis > PCL_SHIM_AXIS_Z)
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "unknown axis " + std::to_string(axis));
    if (!(min <= max))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
           "pass-through limits must satisfy min <= max, got [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    ConsoleCapture console;
    if (cloud->rgb != nullptr)
      pass_through<pcl::PointXYZRGBA>(*cloud, fields[axis], min, max, out);
    else
      pass_through<pcl::PointXYZ>(*cloud, fields[axis], min, max, out);
  });
}

int32_t pcl_shim_remove_nans(const PclShimCloudView *cloud, PclShimCloud *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require_out(out);
    std::memset(out, 0, sizeof *out);
    check_view(cloud);
    ConsoleCapture console;
    if (cloud->rgb != nullptr)
      remove_nans<pcl::PointXYZRGBA>(*cloud, out);
    else
      remove_nans<pcl::PointXYZ>(*cloud, out);
  });
}

int32_t pcl_shim_recognize(const PclShimCloudView *model_view, const PclShimCloudView *scene_view,
                           const PclShimRecognitionParams *params_ptr, PclShimStageCallback on_stage, void *user,
                           PclShimRecognition *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require_out(out);
    std::memset(out, 0, sizeof *out);
    if (params_ptr == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "recognition parameters pointer is NULL");
    const PclShimRecognitionParams params = *params_ptr;
    check_params(params);
    check_view(model_view);
    check_view(scene_view);
    const Cloud::ConstPtr model = finite_cloud(*model_view, "model");
    const Cloud::ConstPtr scene = finite_cloud(*scene_view, "scene");
    PclShimRecognitionStats stats{};
    stats.model_points = model->size();
    stats.scene_points = scene->size();
    Stages stages(on_stage, user, stats);

    Normals::Ptr model_normals, scene_normals;
    stages.run(PCL_SHIM_STAGE_NORMALS, [&] {
      model_normals = estimate_normals(model, params.normal_neighbours, "model");
      scene_normals = estimate_normals(scene, params.normal_neighbours, "scene");
    });
    Cloud::Ptr model_keypoints, scene_keypoints;
    stages.run(PCL_SHIM_STAGE_KEYPOINTS, [&] {
      model_keypoints = uniform_keypoints(model, params.model_sampling_radius, "model");
      scene_keypoints = uniform_keypoints(scene, params.scene_sampling_radius, "scene");
    });
    stats.model_keypoints = model_keypoints->size();
    stats.scene_keypoints = scene_keypoints->size();
    Descriptors::Ptr model_descriptors, scene_descriptors;
    stages.run(PCL_SHIM_STAGE_DESCRIPTORS, [&] {
      model_descriptors = shot_descriptors(model_keypoints, model_normals, model, params.descriptor_radius, "model");
      scene_descriptors = shot_descriptors(scene_keypoints, scene_normals, scene, params.descriptor_radius, "scene");
    });
    pcl::Correspondences matches;
    stages.run(PCL_SHIM_STAGE_MATCHING, [&] {
      matches = match_descriptors(*model_descriptors, *scene_descriptors, params.max_descriptor_distance_squared);
    });
    stats.correspondences = matches.size();
    Frames::Ptr model_frames, scene_frames;
    stages.run(PCL_SHIM_STAGE_REFERENCE_FRAMES, [&] {
      model_frames = board_frames(model_keypoints, model_normals, model, params.reference_frame_radius, "model");
      scene_frames = board_frames(scene_keypoints, scene_normals, scene, params.reference_frame_radius, "scene");
    });
    std::vector<Hypothesis> hypotheses;
    stages.run(PCL_SHIM_STAGE_GROUPING, [&] {
      hypotheses = group(model_keypoints, model_frames, scene_keypoints, scene_frames, matches, params);
    });
    std::vector<PclShimInstance> instances;
    stages.run(PCL_SHIM_STAGE_VERIFICATION, [&] { instances = verify(hypotheses, model, model_keypoints, scene, params); });

    if (!instances.empty()) {
      out->instances = static_cast<PclShimInstance *>(std::malloc(instances.size() * sizeof(PclShimInstance)));
      if (out->instances == nullptr) throw std::bad_alloc();
      std::copy(instances.begin(), instances.end(), out->instances);
    }
    out->num_instances = instances.size();
    out->stats = stats;
  });
}

void pcl_shim_recognition_release(PclShimRecognition *recognition) {
  if (recognition == nullptr) return;
  std::free(recognition->instances);
  std::memset(recognition, 0, sizeof *recognition);
}

void pcl_shim_cloud_release(PclShimCloud *cloud) {
  if (cloud == nullptr) return;
  std::free(cloud->xyz);
  std::free(cloud->rgb);
  std::memset(cloud, 0, sizeof *cloud);
}

}  // extern "C"

// Paper A's pipeline on a segmented scene, over the recognition helpers above.
#include "scene_recognition.hpp"
