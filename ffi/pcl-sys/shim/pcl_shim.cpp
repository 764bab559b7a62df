// pcl_shim.cpp: the C ABI of pcl_shim.h over PCL 1.13: point-cloud conversion, PCD input and output and the
// filters here; recognition in the headers included at the end (one translation unit, so all templates, Eigen and
// Boost stay inside the shim): features.hpp (the building blocks), correspondence_grouping.hpp (PCL's tutorial
// pipeline), segmentation.hpp and scene_recognition.hpp (paper A's pipeline).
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

void pcl_shim_cloud_release(PclShimCloud *cloud) {
  if (cloud == nullptr) return;
  std::free(cloud->xyz);
  std::free(cloud->rgb);
  std::memset(cloud, 0, sizeof *cloud);
}

}  // extern "C"

#include "features.hpp"
#include "correspondence_grouping.hpp"
#include "segmentation.hpp"
#include "scene_recognition.hpp"
