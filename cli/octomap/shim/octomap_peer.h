/*
 * octomap_peer.h: the benchmark's peer, octomap's own point-cloud insertion called directly from C++ (no
 * checks, no copies beyond octomap's own), behind a C ABI for objsearch-octomap. Returns an ObjsearchShimStatus
 * (objsearch_shim.h); no C++ exception leaves it.
 */
#ifndef OBJSEARCH_OCTOMAP_PEER_H
#define OBJSEARCH_OCTOMAP_PEER_H

#include <stddef.h>
#include <stdint.h>

#include "objsearch_shim.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * Into a new octomap::OcTree at `resolution`: the finite points of `xyz` (`num_points` float triples in the
 * sensor frame) pushed into an octomap::Pointcloud, then octomap::OcTree::insertPointCloud(cloud, (0, 0, 0),
 * frame, max_range, lazy != 0, discretize != 0) with `frame` the sensor's pose (pose[0..3] translation,
 * pose[3..7] quaternion w, x, y, z); with `lazy` != 0 (octomap's lazy_eval: leaves only) followed by
 * updateInnerOccupancy() and prune(), which the non-lazy call does as it goes. Writes the milliseconds of all
 * steps together, wall (`wall_ms`, steady_clock) and this thread's CPU (`cpu_ms`, CLOCK_THREAD_CPUTIME_ID), and
 * the tree's number of leaves (`leaves`).
 */
int32_t octomap_peer_insert(const float *xyz, size_t num_points, const double *pose, double resolution, double max_range,
                            int32_t discretize, int32_t lazy, double *wall_ms, double *cpu_ms, size_t *leaves,
                            ObjsearchShimError *err);

#ifdef __cplusplus
}
#endif

#endif
