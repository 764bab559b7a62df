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

/** The sensor model of a tree: probabilities of the voxel update on a hit and a miss, clamping limits of the
 * occupancy probability, and the threshold from which a voxel counts as occupied. */
typedef struct OctoShimSensorModel {
  double prob_hit;
  double prob_miss;
  double clamping_min;
  double clamping_max;
  double occupancy_threshold;
} OctoShimSensorModel;

/** A rigid transform: translation (m) and unit quaternion (w, x, y, z). */
typedef struct OctoShimPose {
  double translation[3];
  double rotation[4];
} OctoShimPose;

/** An axis-aligned box (m): min <= max on every axis. */
typedef struct OctoShimBox {
  double min[3];
  double max[3];
} OctoShimBox;

/** A 2D grid in the tree's xy plane: `width` x `height` cells of edge `resolution`, cell (0, 0)'s corner at
 * (origin_x, origin_y), row-major from there (nav_msgs/OccupancyGrid's layout). */
typedef struct OctoShimGrid {
  double origin_x;
  double origin_y;
  double resolution;
  uint32_t width;
  uint32_t height;
} OctoShimGrid;

/** Sets the tree's sensor model: 0 < prob_miss < 0.5 < prob_hit < 1, 0 < clamping_min < occupancy_threshold
 * < clamping_max < 1. */
int32_t octo_shim_set_sensor_model(OctoShimTree *tree, const OctoShimSensorModel *model, ObjsearchShimError *err);

/** The tree's sensor model. */
int32_t octo_shim_sensor_model(const OctoShimTree *tree, OctoShimSensorModel *out, ObjsearchShimError *err);

/**
 * octomap::OcTree::insertPointCloud of `num_points` xyz float triples given in the sensor's frame, whose pose in
 * the tree's frame is `sensor` (octomap's Pointcloud::transform moves them, the ray origin is the sensor's
 * position): each ray marks the voxels it crosses free and its end voxel occupied (occupied wins). Non-finite
 * points are skipped; `max_range` < 0 means unlimited; `discretize` != 0 casts one ray per end voxel, to its
 * centre, instead of one per point (octomap's discretize option). The rays are octomap's computeUpdate into
 * key sets the tree keeps between insertions; the voxels are updated leaves first (octomap's lazy_eval), then,
 * unless `lazy` != 0, the inner nodes once (updateInnerOccupancy) and the tree pruned; `lazy` != 0 leaves that to
 * octo_shim_prune. `inserted` receives the number of points used. Fails, leaving the tree unchanged, when a
 * transformed point or the origin lies outside the tree's range.
 */
int32_t octo_shim_insert_point_cloud(OctoShimTree *tree, const float *xyz, size_t num_points, const OctoShimPose *sensor,
                                     double max_range, int32_t discretize, int32_t lazy, size_t *inserted,
                                     ObjsearchShimError *err);

/** Brings the inner nodes up to date (octomap::OcTree::updateInnerOccupancy, needed after lazy insertions) and
 * prunes the tree: merges every node whose eight children are equal leaves (octomap::OcTree::prune). */
int32_t octo_shim_prune(OctoShimTree *tree, ObjsearchShimError *err);

/** Occupancy of the voxel containing (x, y, z). */
int32_t octo_shim_query(const OctoShimTree *tree, double x, double y, double z, OctoShimOccupancy *out,
                        ObjsearchShimError *err);

/** The occupied leaves (pruned leaves are bigger than the resolution): all of them when `box` is NULL, else
 * those intersecting the box. */
int32_t octo_shim_occupied_leaves(const OctoShimTree *tree, const OctoShimBox *box, OctoShimLeaves *out,
                                  ObjsearchShimError *err);

/** Frees the array of octo_shim_occupied_leaves and zeroes it; safe on a zeroed value. */
void octo_shim_leaves_release(OctoShimLeaves *leaves);

/** Size figures of the tree. */
int32_t octo_shim_stats(const OctoShimTree *tree, OctoShimStats *out, ObjsearchShimError *err);

/**
 * Projects the leaves between heights z_min and z_max onto `grid`, writing width * height cells to `cells`:
 * 100 where an occupied leaf lies over the cell within the band, else 0 where a free one does, else -1
 * (never observed). z_min < z_max. On a grid coarser than the tree, nodes of up to the cell's size are taken
 * whole (octomap's inner occupancy, the maximum of the children), so the band is rounded out to that size.
 */
int32_t octo_shim_project(const OctoShimTree *tree, const OctoShimGrid *grid, double z_min, double z_max,
                          int8_t *cells, ObjsearchShimError *err);

/** OctoMap's two file formats: .bt (maximum-likelihood, each leaf free or occupied) and .ot (full
 * probabilities). */
typedef enum OctoShimFormat { OCTO_SHIM_BINARY = 0, OCTO_SHIM_FULL = 1 } OctoShimFormat;

/** Writes the tree as an OctoMap file of `format`; the tree is not modified. */
int32_t octo_shim_write_file(const OctoShimTree *tree, const char *path, int32_t format, ObjsearchShimError *err);

/** Reads an OctoMap file of `format` into a new tree, after checking its header and node stream (a sensor
 * model is not stored in either format: the tree gets octomap's defaults). */
int32_t octo_shim_read_file(const char *path, int32_t format, OctoShimTree **out, ObjsearchShimError *err);

#ifdef __cplusplus
}
#endif

#endif
