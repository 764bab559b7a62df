// scene_recognition.hpp: paper A's pipeline on a whole scene (pcl_shim_recognize_scene and the prepared models
// of pcl_shim.h). Part of pcl_shim.cpp's translation unit: included once at its end, it uses that file's
// recognition helpers (finite_cloud, estimate_normals, uniform_keypoints, shot_descriptors, board_frames,
// group, fraction_near) and keeps its own to the same anonymous namespace.

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#pragma GCC diagnostic pop

#include <cstdint>
#include <memory>
#include <unordered_map>

/// A prepared model (the C header's opaque type): everything about the model that does not depend on a scene.
struct PclShimModel {
  PclShimModelParams params;
  Cloud::Ptr cloud;
  Cloud::Ptr keypoints;
  Frames::Ptr frames;
  /// The finite SHOT descriptors, each with the index of its keypoint.
  Descriptors::Ptr descriptors;
  std::vector<int> descriptor_keypoint;
  pcl::KdTreeFLANN<pcl::SHOT352> descriptor_tree;
  /// The model's points, for the explained fraction (cluster points moved into the model's frame).
  pcl::search::KdTree<pcl::PointXYZ> point_tree;
  Eigen::Vector3f centroid;
  /// Largest distance of a model point from the centroid.
  float radius;
  float min_z;

  EIGEN_MAKE_ALIGNED_OPERATOR_NEW
};

namespace {

using Tree = pcl::search::KdTree<pcl::PointXYZ>;

void check_model_params(const PclShimModelParams &p) {
  check_params(p.recognition);
  if (!(std::isfinite(p.min_explained_fraction) && p.min_explained_fraction > 0 && p.min_explained_fraction <= 1))
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "model parameter min_explained_fraction must be in (0, 1], got " + number(p.min_explained_fraction));
  if (p.plane_aligned_hypotheses < 0 || p.plane_aligned_hypotheses > 360)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "model parameter plane_aligned_hypotheses must be in [0, 360], got " +
                                              std::to_string(p.plane_aligned_hypotheses));
}

void check_segmentation_params(const PclShimSegmentationParams &p) {
  for (int k = 0; k < 3; ++k) {
    if (!(std::isfinite(p.up[k])))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "segmentation parameter up must be finite");
    if (std::isnan(p.roi_min[k]) || std::isnan(p.roi_max[k]) || !(p.roi_min[k] <= p.roi_max[k]))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "segmentation parameter roi_min must be at most roi_max on every axis, got [" +
                                                number(p.roi_min[k]) + ", " + number(p.roi_max[k]) + "] on axis " +
                                                std::to_string(k));
  }
  const std::pair<const char *, float> positive[] = {{"plane_max_tilt", p.plane_max_tilt},
                                                     {"plane_distance", p.plane_distance},
                                                     {"cluster_tolerance", p.cluster_tolerance}};
  for (const auto &param : positive)
    if (!(std::isfinite(param.second) && param.second > 0))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string("segmentation parameter ") + param.first +
                                                " must be finite and positive, got " + number(param.second));
  if (!(p.min_plane_fraction >= 0 && p.min_plane_fraction <= 1))
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "segmentation parameter min_plane_fraction must be in [0, 1], got " + number(p.min_plane_fraction));
  if (p.plane_iterations < 1 || p.min_cluster_points < 1 || p.max_cluster_points < p.min_cluster_points)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "segmentation parameters need plane_iterations >= 1 and 1 <= min_cluster_points <= max_cluster_points, got " +
             std::to_string(p.plane_iterations) + ", " + std::to_string(p.min_cluster_points) + ", " +
             std::to_string(p.max_cluster_points));
}

/// The dominant plane: unit normal n (towards `up`, or towards the cloud's origin when up is unknown) and
/// offset d with n.p + d = 0, fitted by RANSAC on an even subsample of at most 20,000 points.
struct Plane {
  bool found = false;
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  float offset = 0;
};

Plane dominant_plane(const Cloud &region, const PclShimSegmentationParams &p) {
  Plane plane;
  if (region.size() < 3) return plane;
  Cloud::Ptr sample(new Cloud);
  const std::size_t step = std::max<std::size_t>(1, region.size() / 20000);
  for (std::size_t i = 0; i < region.size(); i += step) sample->push_back(region[i]);
  const Eigen::Vector3f up(p.up[0], p.up[1], p.up[2]);
  const bool up_known = up.norm() > 0;
  pcl::SACSegmentation<pcl::PointXYZ> ransac;
  ransac.setOptimizeCoefficients(true);
  ransac.setMethodType(pcl::SAC_RANSAC);
  ransac.setDistanceThreshold(p.plane_distance);
  ransac.setMaxIterations(p.plane_iterations);
  if (up_known) {
    ransac.setModelType(pcl::SACMODEL_PERPENDICULAR_PLANE);
    ransac.setAxis(up.normalized());
    ransac.setEpsAngle(p.plane_max_tilt);
  } else {
    ransac.setModelType(pcl::SACMODEL_PLANE);
  }
  ransac.setInputCloud(sample);
  pcl::PointIndices inliers;
  pcl::ModelCoefficients coefficients;
  {
    ConsoleCapture console;  // "Unable to find a solution" is an answer here, not an error
    ransac.segment(inliers, coefficients);
  }
  if (inliers.indices.empty() || coefficients.values.size() != 4) return plane;
  Eigen::Vector3f n(coefficients.values[0], coefficients.values[1], coefficients.values[2]);
  float d = coefficients.values[3];
  const float length = n.norm();
  if (!(length > 0) || !std::isfinite(d)) return plane;
  n /= length;
  d /= length;
  if (up_known ? n.dot(up) < 0 : d < 0) {
    n = -n;
    d = -d;
  }
  plane.found = true;
  plane.normal = n;
  plane.offset = d;
  return plane;
}

/// The voxel of edge `leaf` that `q` lies in, packed into 3 x 21 bits (unique within 2 km at 1 mm).
std::uint64_t voxel_key(const pcl::PointXYZ &q, float leaf) {
  const auto cell = [&](float v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / leaf)) & 0x1fffff);
  };
  return cell(q.x) | (cell(q.y) << 21) | (cell(q.z) << 42);
}

/// The scene cut into object candidates.
struct Segmentation {
  std::size_t finite_points = 0, region_points = 0, plane_points = 0;
  Plane plane;
  std::vector<Cloud::Ptr> clusters;
};

template <typename Clock>
double seconds_since(const Clock &start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Segmentation segment(const PclShimCloudView &view, const PclShimSegmentationParams &p, double *seconds) {
  Segmentation s;
  auto start = std::chrono::steady_clock::now();
  const Cloud::ConstPtr finite = finite_cloud(view, "scene");
  s.finite_points = finite->size();
  seconds[PCL_SHIM_SCENE_STAGE_NAN_REMOVAL] = seconds_since(start);

  start = std::chrono::steady_clock::now();
  Cloud region;
  region.reserve(finite->size());
  for (const auto &q : *finite)
    if (q.x >= p.roi_min[0] && q.x <= p.roi_max[0] && q.y >= p.roi_min[1] && q.y <= p.roi_max[1] &&
        q.z >= p.roi_min[2] && q.z <= p.roi_max[2])
      region.push_back(q);
  s.region_points = region.size();
  seconds[PCL_SHIM_SCENE_STAGE_REGION] = seconds_since(start);

  start = std::chrono::steady_clock::now();
  Cloud::Ptr objects(new Cloud);
  s.plane = dominant_plane(region, p);
  if (s.plane.found) {
    std::size_t on_plane = 0;
    for (const auto &q : region) on_plane += std::abs(s.plane.normal.dot(q.getVector3fMap()) + s.plane.offset) <= p.plane_distance;
    if (static_cast<float>(on_plane) < p.min_plane_fraction * static_cast<float>(region.size())) s.plane.found = false;
  }
  if (s.plane.found) {
    for (const auto &q : region) {
      const float height = s.plane.normal.dot(q.getVector3fMap()) + s.plane.offset;
      if (height > p.plane_distance)
        objects->push_back(q);
      else if (height >= -p.plane_distance)
        ++s.plane_points;
    }
  } else {
    *objects = region;
  }
  objects->width = static_cast<uint32_t>(objects->size());
  objects->height = 1;
  objects->is_dense = true;
  seconds[PCL_SHIM_SCENE_STAGE_PLANE] = seconds_since(start);

  start = std::chrono::steady_clock::now();
  if (!objects->empty()) {
    // Clusters are grown over one point per occupied voxel of a third of the tolerance (a Kinect's points
    // lie a millimetre apart, so the search would otherwise visit hundreds of neighbours per point), then every
    // point joins its voxel's cluster.
    const float leaf = p.cluster_tolerance / 3;
    std::unordered_map<std::uint64_t, int> voxel_of_key;
    std::vector<int> voxel_of_point(objects->size());
    Cloud::Ptr voxels(new Cloud);
    std::vector<int> voxel_count;
    for (std::size_t i = 0; i < objects->size(); ++i) {
      const auto &q = (*objects)[i];
      const std::uint64_t key = voxel_key(q, leaf);
      const auto inserted = voxel_of_key.emplace(key, static_cast<int>(voxels->size()));
      if (inserted.second) {
        voxels->push_back(q);
        voxel_count.push_back(0);
      }
      voxel_of_point[i] = inserted.first->second;
      ++voxel_count[inserted.first->second];
    }
    voxels->width = static_cast<uint32_t>(voxels->size());
    voxels->height = 1;
    voxels->is_dense = true;
    Tree::Ptr tree(new Tree);
    tree->setInputCloud(voxels);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
    extraction.setClusterTolerance(p.cluster_tolerance);
    extraction.setMinClusterSize(1);
    extraction.setMaxClusterSize(std::numeric_limits<int>::max());
    extraction.setSearchMethod(tree);
    extraction.setInputCloud(voxels);
    std::vector<pcl::PointIndices> found;
    extraction.extract(found);
    std::vector<int> cluster_of_voxel(voxels->size(), -1);
    std::vector<std::size_t> sizes(found.size(), 0);
    for (std::size_t c = 0; c < found.size(); ++c)
      for (const auto v : found[c].indices) {
        cluster_of_voxel[v] = static_cast<int>(c);
        sizes[c] += static_cast<std::size_t>(voxel_count[v]);
      }
    std::vector<Cloud::Ptr> clusters(found.size());
    for (std::size_t c = 0; c < found.size(); ++c)
      if (sizes[c] >= static_cast<std::size_t>(p.min_cluster_points) &&
          sizes[c] <= static_cast<std::size_t>(p.max_cluster_points)) {
        clusters[c].reset(new Cloud);
        clusters[c]->reserve(sizes[c]);
      }
    for (std::size_t i = 0; i < objects->size(); ++i) {
      const int c = cluster_of_voxel[voxel_of_point[i]];
      if (c >= 0 && clusters[c]) clusters[c]->push_back((*objects)[i]);
    }
    for (auto &cluster : clusters)
      if (cluster) {
        cluster->width = static_cast<uint32_t>(cluster->size());
        cluster->height = 1;
        cluster->is_dense = true;
        s.clusters.push_back(cluster);
      }
    std::stable_sort(s.clusters.begin(), s.clusters.end(),
                     [](const Cloud::Ptr &a, const Cloud::Ptr &b) { return a->size() > b->size(); });
  }
  seconds[PCL_SHIM_SCENE_STAGE_CLUSTERS] = seconds_since(start);
  return s;
}

/// ICP's closest-point pairing by a nearest-neighbour query, kept when within the pairing distance. Within a
/// cluster (small, and the hypotheses over it) this beats the bounded radius search, which visits every point
/// within the pairing distance: thousands in a Kinect cloud at the coarse pass's 4 cm.
class NearestClosestPoints : public pcl::registration::CorrespondenceEstimation<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  void determineCorrespondences(pcl::Correspondences &pairs, double max_distance) override {
    if (!initCompute()) return;
    pairs.clear();
    pairs.reserve(indices_->size());
    pcl::Indices nearest(1);
    std::vector<float> squared(1);
    const double max_squared = max_distance * max_distance;
    for (const auto i : *indices_)
      if (tree_->nearestKSearch((*input_)[i], 1, nearest, squared) > 0 && squared[0] <= max_squared)
        pairs.emplace_back(i, nearest[0], squared[0]);
    deinitCompute();
  }

  pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr clone() const override {
    return pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr(
        new NearestClosestPoints(*this));
  }
};

/// ICP of the model's keypoints onto `target` from `pose`, pairing points up to `distance`; the start pose
/// when ICP does not converge.
Pose refine(const Cloud::ConstPtr &keypoints, const Cloud::ConstPtr &target, const Tree::Ptr &target_tree,
            const Pose &pose, float distance, int iterations) {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setCorrespondenceEstimation(
      pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr(new NearestClosestPoints));
  icp.setInputSource(keypoints);
  icp.setInputTarget(target);
  icp.setSearchMethodTarget(target_tree, true);
  icp.setMaximumIterations(iterations);
  icp.setMaxCorrespondenceDistance(distance);
  icp.setTransformationEpsilon(1e-12);
  Cloud aligned;
  icp.align(aligned, pose);
  return icp.hasConverged() && icp.getFinalTransformation().allFinite() ? Pose(icp.getFinalTransformation()) : pose;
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
                          PclShimSceneInstance *best, double *seconds) {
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
    const auto start = std::chrono::steady_clock::now();
    body();
    seconds[stage] += seconds_since(start);
  };
  std::vector<Hypothesis> hypotheses;
  if (cluster->size() > static_cast<std::size_t>(params.normal_neighbours)) {
    Normals::Ptr normals;
    timed(PCL_SHIM_STAGE_NORMALS, [&] { normals = estimate_normals(cluster, params.normal_neighbours, "cluster"); });
    Cloud::Ptr keypoints(new Cloud);
    timed(PCL_SHIM_STAGE_KEYPOINTS, [&] {
      pcl::UniformSampling<pcl::PointXYZ> sampling;
      sampling.setInputCloud(cluster);
      sampling.setRadiusSearch(params.scene_sampling_radius);
      ConsoleCapture console;
      sampling.filter(*keypoints);
    });
    if (!keypoints->empty()) {
      Descriptors::Ptr descriptors;
      timed(PCL_SHIM_STAGE_DESCRIPTORS,
            [&] { descriptors = shot_descriptors(keypoints, normals, cluster, params.descriptor_radius, "cluster"); });
      pcl::Correspondences matches;
      timed(PCL_SHIM_STAGE_MATCHING, [&] {
        pcl::Indices nearest(1);
        std::vector<float> squared(1);
        for (std::size_t i = 0; i < descriptors->size(); ++i) {
          if (!finite_descriptor((*descriptors)[i])) continue;
          if (model.descriptor_tree.nearestKSearch((*descriptors)[i], 1, nearest, squared) == 1 &&
              squared[0] < params.max_descriptor_distance_squared)
            matches.emplace_back(model.descriptor_keypoint[nearest[0]], static_cast<int>(i), squared[0]);
        }
      });
      if (!matches.empty()) {
        Frames::Ptr frames;
        timed(PCL_SHIM_STAGE_REFERENCE_FRAMES,
              [&] { frames = board_frames(keypoints, normals, cluster, params.reference_frame_radius, "cluster"); });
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
    Tree::Ptr tree(new Tree);
    tree->setInputCloud(cluster);
    ConsoleCapture console;  // ICP reports a hypothesis without close pairs as an error; it then keeps its pose
    for (std::size_t h = 0; h < hypotheses.size(); ++h) {
      Pose pose = hypotheses[h].pose;
      if (h >= grouped)  // a plane-aligned start is centimetres off: a coarse pass first
        pose = refine(model.keypoints, cluster, tree, pose, 4 * params.icp_max_correspondence_distance,
                      params.icp_max_iterations);
      pose = refine(model.keypoints, cluster, tree, pose, params.icp_max_correspondence_distance,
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
    const Normals::Ptr normals = estimate_normals(model->cloud, p.normal_neighbours, "model");
    model->keypoints = uniform_keypoints(model->cloud, p.model_sampling_radius, "model");
    const Descriptors::Ptr all = shot_descriptors(model->keypoints, normals, model->cloud, p.descriptor_radius, "model");
    model->frames = board_frames(model->keypoints, normals, model->cloud, p.reference_frame_radius, "model");
    model->descriptors.reset(new Descriptors);
    for (std::size_t i = 0; i < all->size(); ++i)
      if (finite_descriptor((*all)[i])) {
        model->descriptors->push_back((*all)[i]);
        model->descriptor_keypoint.push_back(static_cast<int>(i));
      }
    if (model->descriptors->empty())
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "the model has no finite SHOT descriptor (too few points within descriptor_radius " +
                                                number(p.descriptor_radius) + " of its keypoints)");
    model->descriptors->width = static_cast<uint32_t>(model->descriptors->size());
    model->descriptors->height = 1;
    model->descriptors->is_dense = true;
    {
      ConsoleCapture console;
      model->descriptor_tree.setInputCloud(model->descriptors);
    }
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
    double seconds[PCL_SHIM_SCENE_STAGE_COUNT] = {};
    double recognition_seconds[PCL_SHIM_STAGE_COUNT] = {};
    const Segmentation s = segment(*scene, *params, seconds);
    std::vector<PclShimSceneInstance> instances;
    for (std::size_t c = 0; c < s.clusters.size(); ++c)
      for (std::size_t m = 0; m < num_models; ++m) {
        PclShimSceneInstance best{};
        if (recognize_in_cluster(*models[m], s.clusters[c], s.plane, &best, recognition_seconds)) {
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
    out->plane_points = s.plane_points;
    out->num_clusters = s.clusters.size();
    if (!s.clusters.empty()) {
      out->cluster_points = static_cast<size_t *>(std::malloc(s.clusters.size() * sizeof(size_t)));
      if (out->cluster_points == nullptr) throw std::bad_alloc();
      for (std::size_t c = 0; c < s.clusters.size(); ++c) out->cluster_points[c] = s.clusters[c]->size();
    }
    std::copy(std::begin(seconds), std::end(seconds), out->seconds);
    std::copy(std::begin(recognition_seconds), std::end(recognition_seconds), out->recognition_seconds);
  });
}

void pcl_shim_scene_recognition_release(PclShimSceneRecognition *recognition) {
  if (recognition == nullptr) return;
  std::free(recognition->instances);
  std::free(recognition->cluster_points);
  std::memset(recognition, 0, sizeof *recognition);
}

}  // extern "C"
