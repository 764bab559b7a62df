// scene_recognition.hpp: paper A's pipeline on a whole scene (pcl_shim_recognize_scene and the prepared models
// of pcl_shim.h): after segmentation.hpp's clusters, each model in each cluster by correspondence grouping (plus
// its plane-aligned hypotheses), ICP and a two-sided inlier check. Part of pcl_shim.cpp's translation unit
// (included once, last).

#include <memory>

/// A prepared model (the C header's opaque type): everything about the model that does not depend on a scene.
struct PclShimModel {
  PclShimModelParams params;
  /// The finite points (on the voxel grid of params.voxel_leaf when it is positive).
  Cloud::Ptr cloud;
  Cloud::Ptr keypoints;
  Frames::Ptr frames;
  /// The finite SHOT descriptors (indices: the keypoints'), for exact matching.
  DescriptorMatrix descriptors;
  /// The model's points, for the explained fraction (cluster points moved into the model's frame).
  Tree point_tree;
  Eigen::Vector3f centroid;
  /// Largest distance of a model point from the centroid.
  float radius;
  float min_z;

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

namespace {

void check_model_params(const PclShimModelParams &p) {
  check_params(p.recognition);
  if (!(std::isfinite(p.min_explained_fraction) && p.min_explained_fraction > 0 && p.min_explained_fraction <= 1))
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "model parameter min_explained_fraction must be in (0, 1], got " + number(p.min_explained_fraction));
  if (!(std::isfinite(p.voxel_leaf) && p.voxel_leaf >= 0))
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "model parameter voxel_leaf must be finite and at least 0, got " + number(p.voxel_leaf));
  if (p.plane_aligned_hypotheses < 0 || p.plane_aligned_hypotheses > 360)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "model parameter plane_aligned_hypotheses must be in [0, 360], got " +
                                              std::to_string(p.plane_aligned_hypotheses));
}

/// Hypotheses that stand the model upright on the plane over the cluster, turned about the normal in `count`
/// equal steps: the model's +z along the normal, its centroid over the cluster's, its lowest point on the plane.
std::vector<Hypothesis> plane_aligned(const PclShimModel &model, const Cloud &cluster, const Plane &plane, int count) {
  std::vector<Hypothesis> hypotheses;
  if (!plane.found || count <= 0) return hypotheses;
  Eigen::Vector4f c4;
  pcl::compute3DCentroid(cluster, c4);
  const Eigen::Vector3f centre = c4.head<3>();
  const Eigen::Quaternionf upright = Eigen::Quaternionf::FromTwoVectors(Eigen::Vector3f::UnitZ(), plane.normal);
  for (int k = 0; k < count; ++k) {
    const float angle = 2.0f * static_cast<float>(M_PI) * static_cast<float>(k) / static_cast<float>(count);
    const Eigen::Matrix3f rotation = (Eigen::AngleAxisf(angle, plane.normal) * upright).toRotationMatrix();
    Eigen::Vector3f t = centre - rotation * model.centroid;
    // Lift so that the model's lowest point lies on the plane.
    const Eigen::Vector3f bottom = rotation * Eigen::Vector3f(model.centroid.x(), model.centroid.y(), model.min_z) + t;
    t -= plane.normal * (plane.normal.dot(bottom) + plane.offset);
    Pose pose = Pose::Identity();
    pose.topLeftCorner<3, 3>() = rotation;
    pose.topRightCorner<3, 1>() = t;
    hypotheses.push_back({pose, 0});
  }
  return hypotheses;
}

/// Fraction of the cluster's points within `distance` of the model moved by `pose`, found by moving the cluster
/// into the model's frame.
float explained(const Cloud &cluster, const PclShimModel &model, const Pose &pose, float distance) {
  Cloud local;
  const Pose inverse = pose.inverse();
  pcl::transformPointCloud(cluster, local, inverse);
  return fraction_near(local, const_cast<Tree &>(model.point_tree), distance);
}

/// The best hypothesis of `model` in `cluster` (accepted first, then by the sum of both fractions), or none.
bool recognize_in_cluster(const PclShimModel &model, const Cloud::Ptr &cluster, const Plane &plane,
                          PclShimSceneInstance *best, PclShimSceneRecognition &out) {
  const PclShimRecognitionParams &params = model.params.recognition;
  {
    // A cluster wider than the whole model cannot be (only) this object: not worth a hypothesis.
    Eigen::Vector4f c4;
    pcl::compute3DCentroid(*cluster, c4);
    float radius = 0;
    for (const auto &q : *cluster) radius = std::max(radius, (q.getVector3fMap() - c4.head<3>()).norm());
    if (radius > 1.25f * model.radius + 0.01f) return false;
  }
  auto timed = [&](PclShimStage stage, auto body) {
    const StageTimer timer;
    body();
    timer.add_to(out.recognition_seconds[stage], out.recognition_cpu_seconds[stage]);
  };
  std::vector<Hypothesis> hypotheses;
  // Features on the model's voxel grid (the cluster's own points when the model has none); ICP and the
  // verification below use the cluster as segmented.
  Cloud::Ptr surface = cluster;
  timed(PCL_SHIM_STAGE_KEYPOINTS, [&] {
    if (model.params.voxel_leaf > 0) surface = voxel_centroids(*cluster, model.params.voxel_leaf);
  });
  const Tree::Ptr surface_tree(new Tree);
  if (surface->size() > static_cast<std::size_t>(params.normal_neighbours)) {
    surface_tree->setInputCloud(surface);  // one kd-tree for normals, SHOT and BOARD
    Normals::Ptr normals;
    timed(PCL_SHIM_STAGE_NORMALS,
          [&] { normals = estimate_normals(surface, params.normal_neighbours, "cluster", surface_tree); });
    Cloud::Ptr keypoints;
    timed(PCL_SHIM_STAGE_KEYPOINTS,
          [&] { keypoints = uniform_keypoints(surface, params.scene_sampling_radius, "cluster", true); });
    if (!keypoints->empty()) {
      Descriptors::Ptr descriptors;
      timed(PCL_SHIM_STAGE_DESCRIPTORS, [&] {
        descriptors = shot_descriptors(keypoints, normals, surface, params.descriptor_radius, "cluster", surface_tree);
      });
      pcl::Correspondences matches;
      timed(PCL_SHIM_STAGE_MATCHING, [&] {
        matches = match_exhaustively(model.descriptors, *descriptors, params.max_descriptor_distance_squared);
      });
      if (!matches.empty()) {
        Frames::Ptr frames;
        timed(PCL_SHIM_STAGE_REFERENCE_FRAMES, [&] {
          frames = board_frames(keypoints, normals, surface, params.reference_frame_radius, "cluster", surface_tree);
        });
        timed(PCL_SHIM_STAGE_GROUPING,
              [&] { hypotheses = group(model.keypoints, model.frames, keypoints, frames, matches, params); });
      }
    }
  }
  std::stable_sort(hypotheses.begin(), hypotheses.end(),
                   [](const Hypothesis &a, const Hypothesis &b) { return a.correspondences > b.correspondences; });
  if (hypotheses.size() > 10) hypotheses.resize(10);
  const std::size_t grouped = hypotheses.size();
  for (const auto &h : plane_aligned(model, *cluster, plane, model.params.plane_aligned_hypotheses)) hypotheses.push_back(h);
  if (hypotheses.empty()) return false;

  bool any = false;
  timed(PCL_SHIM_STAGE_VERIFICATION, [&] {
    Tree::Ptr tree = surface_tree;
    if (surface != cluster || surface->size() <= static_cast<std::size_t>(params.normal_neighbours)) {
      tree.reset(new Tree);
      tree->setInputCloud(cluster);
    }
    ConsoleCapture console;  // ICP reports a hypothesis without close pairs as an error; it then keeps its pose
    for (std::size_t h = 0; h < hypotheses.size(); ++h) {
      Pose pose = hypotheses[h].pose;
      if (h >= grouped)  // a plane-aligned start is centimetres off: a coarse pass first
        pose = refine<NearestClosestPoints>(model.keypoints, cluster, tree, pose, 4 * params.icp_max_correspondence_distance,
                      params.icp_max_iterations);
      pose = refine<NearestClosestPoints>(model.keypoints, cluster, tree, pose, params.icp_max_correspondence_distance,
                    params.icp_max_iterations);
      Cloud moved;
      pcl::transformPointCloud(*model.cloud, moved, pose);
      PclShimSceneInstance candidate{};
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) candidate.instance.pose[4 * r + c] = pose(r, c);
      candidate.instance.correspondences = static_cast<uint32_t>(hypotheses[h].correspondences);
      candidate.instance.inlier_fraction = fraction_near(moved, *tree, params.inlier_distance);
      candidate.explained_fraction = explained(*cluster, model, pose, params.inlier_distance);
      candidate.instance.accepted = candidate.instance.inlier_fraction >= params.min_inlier_fraction &&
                                    candidate.explained_fraction >= model.params.min_explained_fraction;
      const auto score = [](const PclShimSceneInstance &i) {
        return std::make_pair(i.instance.accepted, i.instance.inlier_fraction + i.explained_fraction);
      };
      if (!any || score(candidate) > score(*best)) *best = candidate;
      any = true;
    }
  });
  return any;
}

}  // namespace

extern "C" {

int32_t pcl_shim_model_new(const PclShimCloudView *cloud, const PclShimModelParams *params, PclShimModel **out,
                           ObjsearchShimError *err) {
  return guarded(err, [&] {
    if (out == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "output pointer is NULL");
    *out = nullptr;
    if (params == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "model parameters pointer is NULL");
    check_model_params(*params);
    check_view(cloud);
    std::unique_ptr<PclShimModel> model(new PclShimModel);
    model->params = *params;
    const PclShimRecognitionParams &p = params->recognition;
    model->cloud = finite_cloud(*cloud, "model");
    if (params->voxel_leaf > 0) model->cloud = voxel_centroids(*model->cloud, params->voxel_leaf);
    const Normals::Ptr normals = estimate_normals(model->cloud, p.normal_neighbours, "model");
    model->keypoints = uniform_keypoints(model->cloud, p.model_sampling_radius, "model");
    const Descriptors::Ptr all = shot_descriptors(model->keypoints, normals, model->cloud, p.descriptor_radius, "model");
    model->frames = board_frames(model->keypoints, normals, model->cloud, p.reference_frame_radius, "model");
    model->descriptors = descriptor_matrix(*all);
    if (model->descriptors.index.empty())
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "the model has no finite SHOT descriptor (too few points within descriptor_radius " +
                                                number(p.descriptor_radius) + " of its keypoints)");
    model->point_tree.setInputCloud(model->cloud);
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid(*model->cloud, centroid);
    model->centroid = centroid.head<3>();
    pcl::PointXYZ lo, hi;
    pcl::getMinMax3D(*model->cloud, lo, hi);
    model->min_z = lo.z;
    model->radius = 0;
    for (const auto &q : *model->cloud) model->radius = std::max(model->radius, (q.getVector3fMap() - model->centroid).norm());
    *out = model.release();
  });
}

void pcl_shim_model_free(PclShimModel *model) { delete model; }

int32_t pcl_shim_recognize_scene(const PclShimModel *const *models, size_t num_models, const PclShimCloudView *scene,
                                 const PclShimSegmentationParams *params, PclShimSceneRecognition *out,
                                 ObjsearchShimError *err) {
  return guarded(err, [&] {
    require_out(out);
    std::memset(out, 0, sizeof *out);
    if (params == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "segmentation parameters pointer is NULL");
    if (num_models > 0 && models == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "models pointer is NULL");
    for (std::size_t m = 0; m < num_models; ++m)
      if (models[m] == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "model " + std::to_string(m) + " is NULL");
    check_segmentation_params(*params);
    check_view(scene);
    const Segmentation s = segment(*scene, *params, *out);
    std::vector<PclShimSceneInstance> instances;
    for (std::size_t c = 0; c < s.clusters.size(); ++c)
      for (std::size_t m = 0; m < num_models; ++m) {
        PclShimSceneInstance best{};
        if (recognize_in_cluster(*models[m], s.clusters[c], s.plane, &best, *out)) {
          best.model = static_cast<uint32_t>(m);
          best.cluster = static_cast<uint32_t>(c);
          instances.push_back(best);
        }
      }
    std::stable_sort(instances.begin(), instances.end(), [](const PclShimSceneInstance &a, const PclShimSceneInstance &b) {
      return a.instance.accepted > b.instance.accepted;
    });
    if (!instances.empty()) {
      out->instances = static_cast<PclShimSceneInstance *>(std::malloc(instances.size() * sizeof(PclShimSceneInstance)));
      if (out->instances == nullptr) throw std::bad_alloc();
      std::copy(instances.begin(), instances.end(), out->instances);
    }
    out->num_instances = instances.size();
    out->finite_points = s.finite_points;
    out->region_points = s.region_points;
    out->downsampled_points = s.downsampled_points;
    out->plane_points = s.plane_points;
    out->num_clusters = s.clusters.size();
    if (!s.clusters.empty()) {
      out->cluster_points = static_cast<size_t *>(std::malloc(s.clusters.size() * sizeof(size_t)));
      if (out->cluster_points == nullptr) throw std::bad_alloc();
      for (std::size_t c = 0; c < s.clusters.size(); ++c) out->cluster_points[c] = s.clusters[c]->size();
    }
  });
}

void pcl_shim_scene_recognition_release(PclShimSceneRecognition *recognition) {
  if (recognition == nullptr) return;
  std::free(recognition->instances);
  std::free(recognition->cluster_points);
  std::memset(recognition, 0, sizeof *recognition);
}

}  // extern "C"
