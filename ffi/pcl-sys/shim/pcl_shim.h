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

/** Tuning of pcl_shim_recognize (the correspondence-grouping pipeline). Lengths are in the clouds' unit
 * (metres); every value must be finite and positive, and min_inlier_fraction at most 1. */
typedef struct PclShimRecognitionParams {
  /** Neighbours per normal estimate (pcl::NormalEstimationOMP, k-nearest). */
  int32_t normal_neighbours;
  /** Uniform-sampling radius of the model's keypoints. */
  float model_sampling_radius;
  /** Uniform-sampling radius of the scene's keypoints. */
  float scene_sampling_radius;
  /** Support radius of the SHOT descriptors. */
  float descriptor_radius;
  /** A scene keypoint matches its nearest model descriptor when their squared SHOT distance is below this. */
  float max_descriptor_distance_squared;
  /** Support radius of the BOARD local reference frames. */
  float reference_frame_radius;
  /** Edge length of a Hough3D bin. */
  float hough_bin_size;
  /** Minimum (interpolated) votes of a Hough3D bin to make it an instance hypothesis. */
  float hough_threshold;
  /** Iterations of the ICP refinement of each hypothesis (the model's keypoints to the scene's points). */
  int32_t icp_max_iterations;
  /** ICP pairs model keypoints and scene points up to this distance. */
  float icp_max_correspondence_distance;
  /** A model point is an inlier when a scene point lies within this distance of it (after ICP). */
  float inlier_distance;
  /** A hypothesis is accepted when at least this fraction of the model's points are inliers. */
  float min_inlier_fraction;
} PclShimRecognitionParams;

/** The stages of pcl_shim_recognize, in order (indices into PclShimRecognitionStats.seconds). */
typedef enum PclShimStage {
  /** Surface normals of the model and the scene. */
  PCL_SHIM_STAGE_NORMALS = 0,
  /** Uniform-sampling keypoints of the model and the scene. */
  PCL_SHIM_STAGE_KEYPOINTS = 1,
  /** SHOT descriptors at the keypoints. */
  PCL_SHIM_STAGE_DESCRIPTORS = 2,
  /** Nearest model descriptor of every scene descriptor (KdTreeFLANN). */
  PCL_SHIM_STAGE_MATCHING = 3,
  /** BOARD local reference frames at the keypoints. */
  PCL_SHIM_STAGE_REFERENCE_FRAMES = 4,
  /** Hough3D voting and clustering into instance hypotheses. */
  PCL_SHIM_STAGE_GROUPING = 5,
  /** ICP refinement and the inlier-fraction check of every hypothesis. */
  PCL_SHIM_STAGE_VERIFICATION = 6,
  /** Number of stages. */
  PCL_SHIM_STAGE_COUNT = 7
} PclShimStage;

/** Called when a stage starts (finished == 0, seconds == 0) and when it ends (finished == 1, seconds it took).
 * It runs on the calling thread and must not call back into the shim. */
typedef void (*PclShimStageCallback)(void *user, int32_t stage, int32_t finished, double seconds);

/** One instance hypothesis of the model in the scene. */
typedef struct PclShimInstance {
  /** Row-major 4x4 rigid transform taking model coordinates to scene coordinates (after ICP). */
  float pose[16];
  /** Model-scene keypoint correspondences of the hypothesis's Hough3D cluster that agree with its Hough pose to
   * within a Hough bin (at least 3). */
  uint32_t correspondences;
  /** Fraction of the model's points with a scene point within inlier_distance, under `pose`. */
  float inlier_fraction;
  /** 1 when inlier_fraction >= min_inlier_fraction. */
  int32_t accepted;
} PclShimInstance;

/** Sizes and timings of one pcl_shim_recognize run. */
typedef struct PclShimRecognitionStats {
  /** Finite points of the model and the scene. */
  size_t model_points;
  size_t scene_points;
  /** Uniform-sampling keypoints of the model and the scene. */
  size_t model_keypoints;
  size_t scene_keypoints;
  /** Scene keypoints that matched a model descriptor. */
  size_t correspondences;
  /** Wall-clock seconds of each PclShimStage. */
  double seconds[PCL_SHIM_STAGE_COUNT];
} PclShimRecognitionStats;

/** The result of pcl_shim_recognize: the verified hypotheses, best first (accepted, then by inlier fraction and
 * correspondences), without those that cover the same points as a better one. The instances belong to the shim:
 * free them with pcl_shim_recognition_release. */
typedef struct PclShimRecognition {
  PclShimInstance *instances;
  size_t num_instances;
  PclShimRecognitionStats stats;
} PclShimRecognition;

/** Finds instances of `model` in `scene` by correspondence grouping (PCL's tutorial pipeline): normals, uniform
 * sampling, SHOT, descriptor matching, BOARD frames, Hough3D grouping, then ICP and an inlier-fraction check of
 * each hypothesis. Non-finite points of either cloud are ignored. `on_stage` may be NULL. Fails when a cloud has no
 * finite point or a parameter is out of its domain. */
int32_t pcl_shim_recognize(const PclShimCloudView *model, const PclShimCloudView *scene,
                           const PclShimRecognitionParams *params, PclShimStageCallback on_stage, void *user,
                           PclShimRecognition *out, ObjsearchShimError *err);

/** Frees the instances of a recognition the shim filled and zeroes it; safe on a zeroed one. */
void pcl_shim_recognition_release(PclShimRecognition *recognition);

/** Frees the buffers of a cloud the shim filled and zeroes it; safe on a zeroed cloud. */
void pcl_shim_cloud_release(PclShimCloud *cloud);

#ifdef __cplusplus
}
#endif

#endif
