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

/* ---- Recognition in a segmented scene (paper A's pipeline) ------------------------------------------------- */

/** A model prepared once for pcl_shim_recognize_scene: its finite points, normals, keypoints, SHOT descriptors
 * and BOARD frames, with its recognition parameters. Opaque; free it with pcl_shim_model_free. */
typedef struct PclShimModel PclShimModel;

/** How a prepared model is recognised and verified in one cluster of a scene. */
typedef struct PclShimModelParams {
  /** The correspondence-grouping, ICP and inlier parameters (min_inlier_fraction: of the model's points). */
  PclShimRecognitionParams recognition;
  /** A hypothesis is accepted only when at least this fraction of its cluster's points lie within
   * inlier_distance of the moved model (in (0, 1]). */
  float min_explained_fraction;
  /** When positive, and the scene's plane was found, this many extra hypotheses per cluster stand the model's
   * +z axis on the plane's normal, its centroid over the cluster's, turned about the normal in equal steps
   * (objsearch's addition for models with an up axis, such as rendered ones); 0: correspondence grouping only. */
  int32_t plane_aligned_hypotheses;
  /** When positive, the model's points are replaced by the centroids of its voxels of this edge, and a cluster's
   * features (normals, keypoints, SHOT, BOARD) are computed on its own voxel grid of this edge (ICP and the
   * verification use the cluster as segmented); 0: full resolution. */
  float voxel_leaf;
} PclShimModelParams;

/** Prepares `cloud` as a model (see PclShimModel). Fails when the cloud has no finite point, a parameter is out
 * of its domain, or no keypoint survives. */
int32_t pcl_shim_model_new(const PclShimCloudView *cloud, const PclShimModelParams *params, PclShimModel **out,
                           ObjsearchShimError *err);

/** Frees a model from pcl_shim_model_new; safe on NULL. */
void pcl_shim_model_free(PclShimModel *model);

/** How pcl_shim_recognize_scene cuts the scene into object candidates. Lengths in the cloud's unit (metres). */
typedef struct PclShimSegmentationParams {
  /** Region of interest: the box [roi_min, roi_max] of the cloud's frame (min <= max on every axis). */
  float roi_min[3];
  float roi_max[3];
  /** When positive, the region's points are replaced by the centroids of its voxels of this edge before the
   * plane is sought (the perception notes' front end: 5 mm); 0: full resolution. */
  float voxel_leaf;
  /** The scene's up direction in the cloud's frame, or all zero when unknown. When given, the dominant plane
   * must be within plane_max_tilt of perpendicular to it and only points above the plane are kept; when
   * unknown, any plane is taken and the points on the cloud origin's side of it are kept. */
  float up[3];
  /** Largest angle between the plane's normal and `up` (radians). */
  float plane_max_tilt;
  /** RANSAC inlier distance of the dominant plane. */
  float plane_distance;
  /** RANSAC iterations. */
  int32_t plane_iterations;
  /** The plane is removed only when it holds at least this fraction of the region's points (in [0, 1]). */
  float min_plane_fraction;
  /** Euclidean clustering: points closer than this join a cluster. */
  float cluster_tolerance;
  /** Clusters with fewer or more points are dropped. */
  int32_t min_cluster_points;
  int32_t max_cluster_points;
} PclShimSegmentationParams;

/** The segmentation stages of pcl_shim_recognize_scene (indices into PclShimSceneRecognition.seconds). */
typedef enum PclShimSceneStage {
  /** Dropping non-finite points. */
  PCL_SHIM_SCENE_STAGE_NAN_REMOVAL = 0,
  /** The region-of-interest box. */
  PCL_SHIM_SCENE_STAGE_REGION = 1,
  /** The voxel grid of the region (nothing when voxel_leaf is 0). */
  PCL_SHIM_SCENE_STAGE_DOWNSAMPLING = 2,
  /** RANSAC of the dominant plane and removal of its points (and of those beneath it). */
  PCL_SHIM_SCENE_STAGE_PLANE = 3,
  /** Euclidean clustering of what is left. */
  PCL_SHIM_SCENE_STAGE_CLUSTERS = 4,
  /** Number of segmentation stages. */
  PCL_SHIM_SCENE_STAGE_COUNT = 5
} PclShimSceneStage;

/** One accepted or rejected hypothesis of a model in a cluster. */
typedef struct PclShimSceneInstance {
  /** Index of the model in the array given to pcl_shim_recognize_scene. */
  uint32_t model;
  /** Index of the cluster (largest first). */
  uint32_t cluster;
  /** Pose (model to the cloud's frame), correspondences (0 for a plane-aligned hypothesis), the fraction of
   * the model's points near the cluster, and whether both fractions reach their minimum. */
  PclShimInstance instance;
  /** Fraction of the cluster's points within inlier_distance of the moved model. */
  float explained_fraction;
} PclShimSceneInstance;

/** The result of pcl_shim_recognize_scene. Instances (the best one per model and cluster, accepted first)
 * and cluster sizes belong to the shim: free them with pcl_shim_scene_recognition_release. */
typedef struct PclShimSceneRecognition {
  PclShimSceneInstance *instances;
  size_t num_instances;
  /** Finite points, points in the region, points after the voxel grid, points of the removed plane, clusters
   * kept. */
  size_t finite_points;
  size_t region_points;
  size_t downsampled_points;
  size_t plane_points;
  size_t num_clusters;
  /** Points of every cluster kept (num_clusters of them, largest first; NULL when there are none). */
  size_t *cluster_points;
  /** Wall-clock seconds of each PclShimSceneStage. */
  double seconds[PCL_SHIM_SCENE_STAGE_COUNT];
  /** CPU seconds (every thread of the process) of each PclShimSceneStage. */
  double cpu_seconds[PCL_SHIM_SCENE_STAGE_COUNT];
  /** Wall-clock seconds of each PclShimStage, summed over every model and cluster. */
  double recognition_seconds[PCL_SHIM_STAGE_COUNT];
  /** CPU seconds (every thread of the process) of each PclShimStage, summed over every model and cluster. */
  double recognition_cpu_seconds[PCL_SHIM_STAGE_COUNT];
} PclShimSceneRecognition;

/** Paper A's pipeline: NaN removal, region of interest, dominant plane removal (RANSAC), Euclidean clusters,
 * then in every cluster each model by correspondence grouping (plus its plane-aligned hypotheses), ICP and
 * verification. Fails when the scene has no finite point or a parameter is out of its domain; a scene without
 * clusters gives no instance. */
int32_t pcl_shim_recognize_scene(const PclShimModel *const *models, size_t num_models, const PclShimCloudView *scene,
                                 const PclShimSegmentationParams *params, PclShimSceneRecognition *out,
                                 ObjsearchShimError *err);

/** Frees the instances of a scene recognition the shim filled and zeroes it; safe on a zeroed one. */
void pcl_shim_scene_recognition_release(PclShimSceneRecognition *recognition);

/** Frees the buffers of a cloud the shim filled and zeroes it; safe on a zeroed cloud. */
void pcl_shim_cloud_release(PclShimCloud *cloud);

#ifdef __cplusplus
}
#endif

#endif
