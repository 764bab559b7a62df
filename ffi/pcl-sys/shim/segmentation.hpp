// segmentation.hpp: the front end of paper A's pipeline (pcl_shim_recognize_scene): NaN removal, region of
// interest, voxel grid, dominant plane removal and Euclidean clusters. Part of pcl_shim.cpp's translation unit
// (included once, after features.hpp).

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/ModelCoefficients.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#pragma GCC diagnostic pop

#include <time.h>

#include <chrono>
#include <unordered_map>

namespace {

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
  if (!(std::isfinite(p.voxel_leaf) && p.voxel_leaf >= 0))
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "segmentation parameter voxel_leaf must be finite and at least 0, got " + number(p.voxel_leaf));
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

/// The scene cut into object candidates.
struct Segmentation {
  std::size_t finite_points = 0, region_points = 0, downsampled_points = 0, plane_points = 0;
  Plane plane;
  std::vector<Cloud::Ptr> clusters;
};

/// CPU seconds used so far by every thread of the process.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Adds the wall-clock and process CPU seconds of a span to a stage's totals.
class StageTimer {
 public:
  StageTimer() : wall_(std::chrono::steady_clock::now()), cpu_(process_cpu_seconds()) {}
  void add_to(double &wall, double &cpu) const {
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count();
    cpu += process_cpu_seconds() - cpu_;
  }

 private:
  std::chrono::steady_clock::time_point wall_;
  double cpu_;
};

/// Cuts the scene into clusters; adds each stage's times to `out`'s segmentation times.
Segmentation segment(const PclShimCloudView &view, const PclShimSegmentationParams &p, PclShimSceneRecognition &out) {
  Segmentation s;
  const auto done = [&](const StageTimer &timer, PclShimSceneStage stage) {
    timer.add_to(out.seconds[stage], out.cpu_seconds[stage]);
  };
  StageTimer start;
  const Cloud::ConstPtr finite = finite_cloud(view, "scene");
  s.finite_points = finite->size();
  done(start, PCL_SHIM_SCENE_STAGE_NAN_REMOVAL);

  start = StageTimer();
  Cloud region;
  region.reserve(finite->size());
  for (const auto &q : *finite)
    if (q.x >= p.roi_min[0] && q.x <= p.roi_max[0] && q.y >= p.roi_min[1] && q.y <= p.roi_max[1] &&
        q.z >= p.roi_min[2] && q.z <= p.roi_max[2])
      region.push_back(q);
  s.region_points = region.size();
  done(start, PCL_SHIM_SCENE_STAGE_REGION);

  start = StageTimer();
  if (p.voxel_leaf > 0) region = *voxel_centroids(region, p.voxel_leaf);
  s.downsampled_points = region.size();
  done(start, PCL_SHIM_SCENE_STAGE_DOWNSAMPLING);

  start = StageTimer();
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
  done(start, PCL_SHIM_SCENE_STAGE_PLANE);

  start = StageTimer();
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
  done(start, PCL_SHIM_SCENE_STAGE_CLUSTERS);
  return s;
}

}  // namespace
