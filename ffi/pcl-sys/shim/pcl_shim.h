/*
 * pcl_shim.h: the C ABI that objsearch's pcl-sys crate binds with bindgen.
 *
 * Every entry point returns an ObjsearchShimStatus (objsearch_shim.h); on failure it fills `err` with the status
 * and a NUL-terminated message (PCL's own diagnostic when PCL gave one). No C++ exception ever leaves the shim.
 * Clouds cross the boundary as flat buffers: `xyz` holds 3 floats per point, `rgb` (optional, may be NULL) 3 bytes per point,
 * row-major for organised clouds (height > 1).
 */
#ifndef OBJSEARCH_PCL_SHIM_H
#define OBJSEARCH_PCL_SHIM_H

#include <stddef.h>
#include <stdint.h>

#include "objsearch_shim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A borrowed input cloud: num_points == width * height. */
typedef struct PclShimCloudView {
  const float *xyz;
  const uint8_t *rgb;
  size_t num_points;
  uint32_t width;
  uint32_t height;
} PclShimCloudView;

/** An output cloud whose buffers belong to the shim: free them with pcl_shim_cloud_release. `has_rgb` says
 * whether the cloud has colour (`rgb` is NULL anyway when there are no points). */
typedef struct PclShimCloud {
  float *xyz;
  uint8_t *rgb;
  int32_t has_rgb;
  size_t num_points;
  uint32_t width;
  uint32_t height;
} PclShimCloud;

/** PCD data encodings. */
typedef enum PclShimPcdFormat {
  PCL_SHIM_PCD_ASCII = 0,
  PCL_SHIM_PCD_BINARY = 1,
  PCL_SHIM_PCD_BINARY_COMPRESSED = 2
} PclShimPcdFormat;

/** Coordinate axes a pass-through filter can test. */
typedef enum PclShimAxis { PCL_SHIM_AXIS_X = 0, PCL_SHIM_AXIS_Y = 1, PCL_SHIM_AXIS_Z = 2 } PclShimAxis;

/** Reads a PCD file (any encoding) that has float x, y, z fields, plus rgb or rgba when present. */
int32_t pcl_shim_read_pcd(const char *path, PclShimCloud *out, ObjsearchShimError *err);

/** Writes a cloud as a PCD file in the given PclShimPcdFormat (ASCII keeps full float precision). */
int32_t pcl_shim_write_pcd(const char *path, const PclShimCloudView *cloud, int32_t format,
                           ObjsearchShimError *err);

/** pcl::VoxelGrid: replaces the points in each leaf_x * leaf_y * leaf_z voxel by their centroid. */
int32_t pcl_shim_voxel_grid(const PclShimCloudView *cloud, float leaf_x, float leaf_y, float leaf_z,
                            PclShimCloud *out, ObjsearchShimError *err);

/** pcl::PassThrough: keeps the points whose coordinate on `axis` lies in [min, max] (drops NaN points). */
int32_t pcl_shim_pass_through(const PclShimCloudView *cloud, int32_t axis, float min, float max,
                              PclShimCloud *out, ObjsearchShimError *err);

/** pcl::removeNaNFromPointCloud: drops points with a non-finite coordinate (the result is unorganised). */
int32_t pcl_shim_remove_nans(const PclShimCloudView *cloud, PclShimCloud *out, ObjsearchShimError *err);

/** Frees the buffers of a cloud the shim filled and zeroes it; safe on a zeroed cloud. */
void pcl_shim_cloud_release(PclShimCloud *cloud);

#ifdef __cplusplus
}
#endif

#endif
