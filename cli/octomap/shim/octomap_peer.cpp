// octomap_peer.cpp: octomap's own insertion, called the way a C++ user of octomap calls it (see octomap_peer.h).

#include "octomap_peer.h"

#include "objsearch_shim_guard.hpp"

#include <octomap/OcTree.h>
#include <octomap/octomap.h>

#include <time.h>

#include <chrono>
#include <cmath>

namespace {
double thread_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}
}  // namespace

extern "C" int32_t octomap_peer_insert(const float *xyz, size_t num_points, const double *pose, double resolution,
                                       double max_range, int32_t discretize, int32_t lazy, double *wall_ms, double *cpu_ms,
                                       size_t *leaves, ObjsearchShimError *err) {
  return objsearch_shim::guarded(err, "octomap", [&] {
    if (xyz == nullptr || pose == nullptr || wall_ms == nullptr || cpu_ms == nullptr || leaves == nullptr)
      objsearch_shim::fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "a pointer argument is NULL");
    const octomap::pose6d frame(
        octomap::point3d(static_cast<float>(pose[0]), static_cast<float>(pose[1]), static_cast<float>(pose[2])),
        octomath::Quaternion(static_cast<float>(pose[3]), static_cast<float>(pose[4]), static_cast<float>(pose[5]),
                             static_cast<float>(pose[6])));
    octomap::OcTree tree(resolution);
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = thread_cpu_ms();
    octomap::Pointcloud cloud;
    cloud.reserve(num_points);
    for (size_t i = 0; i < num_points; ++i) {
      const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
      if (std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) cloud.push_back(x, y, z);
    }
    tree.insertPointCloud(cloud, octomap::point3d(0, 0, 0), frame, max_range, lazy != 0, discretize != 0);
    if (lazy != 0) {
      tree.updateInnerOccupancy();
      tree.prune();
    }
    *cpu_ms = thread_cpu_ms() - cpu_start;
    *wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    *leaves = tree.getNumLeafNodes();
  });
}
