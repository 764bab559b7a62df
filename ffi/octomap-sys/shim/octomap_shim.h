/*
 * octomap_shim.h: the C ABI that objsearch's octomap-sys crate binds with bindgen.
 *
 * An OctoShimTree is an opaque octomap::OcTree. Every entry point returns an ObjsearchShimStatus
 * (objsearch_shim.h); on failure it fills
 * `err` with the status and a NUL-terminated message. No C++ exception ever leaves the shim.
 */
#ifndef OBJSEARCH_OCTOMAP_SHIM_H
#define OBJSEARCH_OCTOMAP_SHIM_H

#include <stddef.h>
#include <stdint.h>

#include "objsearch_shim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** An opaque octomap::OcTree. */
typedef struct OctoShimTree OctoShimTree;

/** Occupancy states of a queried point. */
typedef enum OctoShimState { OCTO_SHIM_UNKNOWN = 0, OCTO_SHIM_FREE = 1, OCTO_SHIM_OCCUPIED = 2 } OctoShimState;

/** Result of a point query: state and occupancy probability (0 when unknown). */
typedef struct OctoShimOccupancy {
  int32_t state;
  double probability;
} OctoShimOccupancy;

/** A leaf voxel: centre, edge length and occupancy probability. */
typedef struct OctoShimLeaf {
  double x;
  double y;
  double z;
  double size;
  double probability;
} OctoShimLeaf;

/** An array of leaves owned by the shim: free with octo_shim_leaves_release. */
typedef struct OctoShimLeaves {
  OctoShimLeaf *leaves;
  size_t count;
} OctoShimLeaves;

/** Size figures of a tree. */
typedef struct OctoShimStats {
  double resolution;
  uint32_t depth;
  size_t num_nodes;
  size_t num_leaf_nodes;
  size_t memory_usage;
} OctoShimStats;

/** Creates an empty tree with the given leaf resolution (metres, finite and positive). */
int32_t octo_shim_tree_new(double resolution, OctoShimTree **out, ObjsearchShimError *err);

/** Frees a tree; NULL is ignored. */
void octo_shim_tree_free(OctoShimTree *tree);

/**
 * octomap::OcTree::insertPointCloud: casts a ray from `origin` (3 doubles) to each of the `num_points` xyz float
 * triples, marking the traversed voxels free and the end points occupied. Non-finite points are skipped;
 * `max_range` < 0 means unlimited. `inserted` receives the number of points used.
 */
int32_t octo_shim_insert_point_cloud(OctoShimTree *tree, const float *xyz, size_t num_points,
                                     const double *origin, double max_range, size_t *inserted,
                                     ObjsearchShimError *err);

/** Occupancy of the voxel containing (x, y, z). */
int32_t octo_shim_query(const OctoShimTree *tree, double x, double y, double z, OctoShimOccupancy *out,
                        ObjsearchShimError *err);

/** All occupied leaves (pruned leaves are bigger than the resolution). */
int32_t octo_shim_occupied_leaves(const OctoShimTree *tree, OctoShimLeaves *out, ObjsearchShimError *err);

/** Frees the array of octo_shim_occupied_leaves and zeroes it; safe on a zeroed value. */
void octo_shim_leaves_release(OctoShimLeaves *leaves);

/** Size figures of the tree. */
int32_t octo_shim_stats(const OctoShimTree *tree, OctoShimStats *out, ObjsearchShimError *err);

/** Writes the tree's maximum-likelihood map as an OctoMap binary file (.bt); the tree is not modified. */
int32_t octo_shim_write_binary(const OctoShimTree *tree, const char *path, ObjsearchShimError *err);

/** Reads an OctoMap binary file (.bt) into a new tree, after checking its header and node stream. */
int32_t octo_shim_read_binary(const char *path, OctoShimTree **out, ObjsearchShimError *err);

#ifdef __cplusplus
}
#endif

#endif
