// features.hpp: the recognition building blocks shared by both pipelines (pcl_shim_recognize and
// pcl_shim_recognize_scene): parameter checks, finite clouds, normals, keypoints, SHOT descriptors, BOARD frames,
// descriptor matching, Hough3D grouping, inlier fractions and ICP. Part of pcl_shim.cpp's translation unit
// (included once, after its conversion helpers), in its anonymous namespace.

#include <cstdint>
#include <unordered_map>

// Named (not anonymous) because the prepared model, a global type, holds one.
namespace pcl_shim_detail {

/// The finite descriptors of a cloud as the columns of a matrix, with their squared norms and the index of each
/// column's descriptor, for exact nearest-neighbour matching by one matrix product.
struct DescriptorMatrix {
  Eigen::MatrixXf columns;
  Eigen::VectorXf squared_norms;
  std::vector<int> index;
};

}  // namespace pcl_shim_detail

namespace {


using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Normals = pcl::PointCloud<pcl::Normal>;
using Descriptors = pcl::PointCloud<pcl::SHOT352>;
using Frames = pcl::PointCloud<pcl::ReferenceFrame>;
using Pose = Eigen::Matrix4f;
using Poses = std::vector<Pose, Eigen::aligned_allocator<Pose>>;

/// A number as printed by iostreams (6 significant digits, scientific when small), for messages.
std::string number(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/// Fails with a library error naming `what`, with PCL's console text when it printed any.
void fail_library(const std::string &what, ConsoleCapture &console) {
  const std::string why = console.text();
  fail(OBJSEARCH_SHIM_LIBRARY, what + (why.empty() ? "" : ": " + why));
}

void check_params(const PclShimRecognitionParams &p) {
  if (p.normal_neighbours < 1)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "recognition parameter normal_neighbours must be at least 1, got " + std::to_string(p.normal_neighbours));
  if (p.icp_max_iterations < 1)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "recognition parameter icp_max_iterations must be at least 1, got " + std::to_string(p.icp_max_iterations));
  const std::pair<const char *, float> positive[] = {
      {"model_sampling_radius", p.model_sampling_radius},
      {"scene_sampling_radius", p.scene_sampling_radius},
      {"descriptor_radius", p.descriptor_radius},
      {"max_descriptor_distance_squared", p.max_descriptor_distance_squared},
      {"reference_frame_radius", p.reference_frame_radius},
      {"hough_bin_size", p.hough_bin_size},
      {"hough_threshold", p.hough_threshold},
      {"icp_max_correspondence_distance", p.icp_max_correspondence_distance},
      {"inlier_distance", p.inlier_distance},
      {"min_inlier_fraction", p.min_inlier_fraction},
  };
  for (const auto &param : positive)
    if (!(std::isfinite(param.second) && param.second > 0))
      fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string("recognition parameter ") + param.first +
                                                " must be finite and positive, got " + number(param.second));
  if (p.min_inlier_fraction > 1)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT,
         "recognition parameter min_inlier_fraction must be at most 1, got " + number(p.min_inlier_fraction));
}

/// The finite points of `view` as an unorganised cloud; fails when there are none.
Cloud::Ptr finite_cloud(const PclShimCloudView &view, const char *which) {
  Cloud::Ptr cloud(new Cloud);
  cloud->reserve(view.num_points);
  for (std::size_t i = 0; i < view.num_points; ++i) {
    const float *p = view.xyz + 3 * i;
    if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) cloud->push_back(pcl::PointXYZ(p[0], p[1], p[2]));
  }
  if (cloud->empty())
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string("the ") + which + " cloud has no finite point (" +
                                              std::to_string(view.num_points) + " points in all)");
  cloud->width = static_cast<uint32_t>(cloud->size());
  cloud->height = 1;
  cloud->is_dense = true;
  return cloud;
}

using Tree = pcl::search::KdTree<pcl::PointXYZ>;

/// The voxel of edge `leaf` that `q` lies in, packed into 3 x 21 bits (unique within 2 km at 1 mm).
std::uint64_t voxel_key(const pcl::PointXYZ &q, float leaf) {
  const auto cell = [&](float v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / leaf)) & 0x1fffff);
  };
  return cell(q.x) | (cell(q.y) << 21) | (cell(q.z) << 42);
}

/// One point per occupied voxel of edge `leaf`: the centroid of the voxel's points (pcl::VoxelGrid's result,
/// without its 2^31-voxel limit on the cloud's extent), in the order the voxels are first met.
Cloud::Ptr voxel_centroids(const Cloud &cloud, float leaf) {
  std::unordered_map<std::uint64_t, std::size_t> voxel_of_key;
  std::vector<Eigen::Vector3d> sums;
  std::vector<std::size_t> counts;
  for (const auto &q : cloud) {
    const auto inserted = voxel_of_key.emplace(voxel_key(q, leaf), sums.size());
    if (inserted.second) {
      sums.emplace_back(Eigen::Vector3d::Zero());
      counts.push_back(0);
    }
    sums[inserted.first->second] += q.getVector3fMap().cast<double>();
    ++counts[inserted.first->second];
  }
  Cloud::Ptr centroids(new Cloud);
  centroids->reserve(sums.size());
  for (std::size_t v = 0; v < sums.size(); ++v) {
    const Eigen::Vector3f c = (sums[v] / static_cast<double>(counts[v])).cast<float>();
    centroids->push_back(pcl::PointXYZ(c.x(), c.y(), c.z()));
  }
  centroids->width = static_cast<uint32_t>(centroids->size());
  centroids->height = 1;
  centroids->is_dense = true;
  return centroids;
}

/// Normals from the `neighbours` nearest points. `tree`, when given, already searches `cloud` (PCL then reuses
/// it instead of building its own).
Normals::Ptr estimate_normals(const Cloud::ConstPtr &cloud, int neighbours, const char *which,
                              const Tree::Ptr &tree = nullptr) {
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimation;
  if (tree) estimation.setSearchMethod(tree);
  estimation.setKSearch(neighbours);
  estimation.setInputCloud(cloud);
  Normals::Ptr normals(new Normals);
  ConsoleCapture console;
  estimation.compute(*normals);
  if (normals->size() != cloud->size()) fail_library(std::string("normal estimation of the ") + which + " failed", console);
  return normals;
}

/// Uniform-sampling keypoints; fails when none is kept unless `allow_none`.
Cloud::Ptr uniform_keypoints(const Cloud::ConstPtr &cloud, float radius, const char *which, bool allow_none = false) {
  pcl::UniformSampling<pcl::PointXYZ> sampling;
  sampling.setInputCloud(cloud);
  sampling.setRadiusSearch(radius);
  Cloud::Ptr keypoints(new Cloud);
  ConsoleCapture console;
  sampling.filter(*keypoints);
  if (keypoints->empty() && !allow_none) {
    const std::string why = console.text();
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, std::string("uniform sampling of the ") + which + " with radius " +
                                              number(radius) + " kept no keypoint" + (why.empty() ? "" : ": " + why));
  }
  return keypoints;
}

/// Runs a PCL feature estimator that describes each of `keypoints` from its neighbourhood in `surface` within
/// `radius` (and `surface`'s search tree when given, see estimate_normals): one output per keypoint, or an error
/// naming `what` of the `which` cloud.
template <typename Estimator, typename Output>
typename Output::Ptr at_keypoints(Estimator &estimator, const Cloud::ConstPtr &keypoints,
                                  const Normals::ConstPtr &normals, const Cloud::ConstPtr &surface, float radius,
                                  const char *what, const char *which, const Tree::Ptr &tree) {
  if (tree) estimator.setSearchMethod(tree);
  estimator.setRadiusSearch(radius);
  estimator.setInputCloud(keypoints);
  estimator.setInputNormals(normals);
  estimator.setSearchSurface(surface);
  typename Output::Ptr out(new Output);
  ConsoleCapture console;
  estimator.compute(*out);
  if (out->size() != keypoints->size())
    fail_library(std::string(what) + " of the " + which + " failed", console);
  return out;
}

/// SHOT descriptors at `keypoints` over `surface` (and its search tree when given, see estimate_normals).
Descriptors::Ptr shot_descriptors(const Cloud::ConstPtr &keypoints, const Normals::ConstPtr &normals,
                                  const Cloud::ConstPtr &surface, float radius, const char *which,
                                  const Tree::Ptr &tree = nullptr) {
  pcl::SHOTEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> shot;
  return at_keypoints<decltype(shot), Descriptors>(shot, keypoints, normals, surface, radius, "SHOT estimation",
                                                   which, tree);
}

/// BOARD reference frames at `keypoints` over `surface` (and its search tree when given, see estimate_normals).
Frames::Ptr board_frames(const Cloud::ConstPtr &keypoints, const Normals::ConstPtr &normals,
                         const Cloud::ConstPtr &surface, float radius, const char *which,
                         const Tree::Ptr &tree = nullptr) {
  pcl::BOARDLocalReferenceFrameEstimation<pcl::PointXYZ, pcl::Normal, pcl::ReferenceFrame> board;
  board.setFindHoles(true);
  return at_keypoints<decltype(board), Frames>(board, keypoints, normals, surface, radius, "BOARD reference frames",
                                               which, tree);
}

bool finite_descriptor(const pcl::SHOT352 &d) {
  return std::all_of(std::begin(d.descriptor), std::end(d.descriptor), [](float v) { return std::isfinite(v); });
}

bool finite_frame(const pcl::ReferenceFrame &f) {
  return std::all_of(std::begin(f.rf), std::end(f.rf), [](float v) { return std::isfinite(v); });
}

/// Pairs every scene descriptor with its nearest model descriptor (query = model keypoint, match = scene
/// keypoint) when their squared distance is below `max_squared`; non-finite descriptors take no part.
pcl::Correspondences match_descriptors(const Descriptors &model, const Descriptors &scene, float max_squared) {
  Descriptors::Ptr finite(new Descriptors);
  std::vector<int> model_index;
  for (std::size_t i = 0; i < model.size(); ++i)
    if (finite_descriptor(model[i])) {
      finite->push_back(model[i]);
      model_index.push_back(static_cast<int>(i));
    }
  pcl::Correspondences matches;
  if (finite->empty()) return matches;
  finite->width = static_cast<uint32_t>(finite->size());
  finite->height = 1;
  finite->is_dense = true;
  pcl::KdTreeFLANN<pcl::SHOT352> tree;
  ConsoleCapture console;
  tree.setInputCloud(finite);
  pcl::Indices nearest(1);
  std::vector<float> squared(1);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    if (!finite_descriptor(scene[i])) continue;
    if (tree.nearestKSearch(scene[i], 1, nearest, squared) == 1 && squared[0] < max_squared)
      matches.emplace_back(model_index[nearest[0]], static_cast<int>(i), squared[0]);
  }
  return matches;
}

using pcl_shim_detail::DescriptorMatrix;

DescriptorMatrix descriptor_matrix(const Descriptors &descriptors) {
  DescriptorMatrix m;
  for (std::size_t i = 0; i < descriptors.size(); ++i)
    if (finite_descriptor(descriptors[i])) m.index.push_back(static_cast<int>(i));
  const Eigen::Index dims = static_cast<Eigen::Index>(pcl::SHOT352::descriptorSize());
  m.columns.resize(dims, static_cast<Eigen::Index>(m.index.size()));
  for (std::size_t c = 0; c < m.index.size(); ++c)
    m.columns.col(static_cast<Eigen::Index>(c)) =
        Eigen::Map<const Eigen::VectorXf>(descriptors[m.index[c]].descriptor, dims);
  m.squared_norms = m.columns.colwise().squaredNorm().transpose();
  return m;
}

/// The same pairs as match_descriptors (every scene descriptor with its nearest model descriptor, kept below
/// `max_squared`), found exactly by brute force: |m - s|^2 = |m|^2 - 2 m.s + |s|^2 for all pairs at once by a
/// matrix product, the winner's distance then computed directly. In SHOT's 352 dimensions a kd-tree visits most
/// of its leaves anyway; the product is several times faster.
pcl::Correspondences match_exhaustively(const DescriptorMatrix &model, const Descriptors &scene, float max_squared) {
  pcl::Correspondences matches;
  const DescriptorMatrix queries = descriptor_matrix(scene);
  if (model.index.empty() || queries.index.empty()) return matches;
  const Eigen::MatrixXf dots = model.columns.transpose() * queries.columns;
  for (Eigen::Index q = 0; q < dots.cols(); ++q) {
    Eigen::Index best = 0;
    (model.squared_norms - 2.0f * dots.col(q)).minCoeff(&best);
    const float squared = (model.columns.col(best) - queries.columns.col(q)).squaredNorm();
    if (squared < max_squared) matches.emplace_back(model.index[best], queries.index[q], squared);
  }
  return matches;
}

/// Hough3DGrouping allocates one double per bin of the box spanning the votes, without checking the count. The
/// votes lie within the model's keypoint radius of the scene's keypoints: fail before PCL would allocate more
/// than 5e7 bins (400 MB).
void check_hough_space(const Cloud &model_keypoints, const Cloud &scene_keypoints, float bin_size) {
  Eigen::Vector4f centroid;
  pcl::compute3DCentroid(model_keypoints, centroid);
  double radius = 0;
  for (const auto &p : model_keypoints)
    radius = std::max(radius, static_cast<double>((p.getVector3fMap() - centroid.head<3>()).norm()));
  Eigen::Vector4f min, max;
  pcl::getMinMax3D(scene_keypoints, min, max);
  double bins = 1;
  for (int k = 0; k < 3; ++k) bins *= std::ceil((max[k] - min[k] + 2 * radius) / bin_size) + 1;
  const double limit = 5e7;
  if (bins > limit)
    fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "recognition parameter hough_bin_size " + number(bin_size) +
                                              " is too small for these clouds: the Hough space would have " +
                                              number(bins) + " bins (at most " + number(limit) + ")");
}

struct Hypothesis {
  Pose pose;
  std::size_t correspondences;
};

/// Number of the correspondences whose model keypoint lands within `tolerance` of its scene keypoint under `pose`.
std::size_t agreeing(const pcl::Correspondences &cluster, const Pose &pose, const Cloud &model_keypoints,
                     const Cloud &scene_keypoints, float tolerance) {
  std::size_t count = 0;
  for (const auto &c : cluster) {
    const Eigen::Vector3f moved = pose.topLeftCorner<3, 3>() * model_keypoints[c.index_query].getVector3fMap() +
                                  pose.topRightCorner<3, 1>();
    if ((moved - scene_keypoints[c.index_match].getVector3fMap()).norm() <= tolerance) ++count;
  }
  return count;
}

/// Hough3D voting over the correspondences whose keypoints both have a finite reference frame. Hough3D's RANSAC
/// returns the identity and all of a cluster's correspondences when it finds no pose, so each pose is checked
/// against its cluster: a hypothesis needs at least 3 correspondences (the fewest that fix a rigid pose) that agree
/// with it to within a Hough bin, and counts only those.
std::vector<Hypothesis> group(const Cloud::ConstPtr &model_keypoints, const Frames::ConstPtr &model_frames,
                              const Cloud::ConstPtr &scene_keypoints, const Frames::ConstPtr &scene_frames,
                              const pcl::Correspondences &matches, const PclShimRecognitionParams &params) {
  pcl::CorrespondencesPtr usable(new pcl::Correspondences);
  for (const auto &m : matches)
    if (finite_frame((*model_frames)[m.index_query]) && finite_frame((*scene_frames)[m.index_match])) usable->push_back(m);
  std::vector<Hypothesis> hypotheses;
  if (usable->empty()) return hypotheses;
  check_hough_space(*model_keypoints, *scene_keypoints, params.hough_bin_size);

  pcl::Hough3DGrouping<pcl::PointXYZ, pcl::PointXYZ, pcl::ReferenceFrame, pcl::ReferenceFrame> hough;
  hough.setHoughBinSize(params.hough_bin_size);
  hough.setHoughThreshold(params.hough_threshold);
  hough.setUseInterpolation(true);
  hough.setUseDistanceWeight(false);
  hough.setInputCloud(model_keypoints);
  hough.setInputRf(model_frames);
  hough.setSceneCloud(scene_keypoints);
  hough.setSceneRf(scene_frames);
  hough.setModelSceneCorrespondences(usable);
  Poses poses;
  std::vector<pcl::Correspondences> clusters;
  {
    // recognize() is false both when no bin reaches the threshold and when an input is missing (never: all are set).
    ConsoleCapture console;
    hough.recognize(poses, clusters);
  }
  for (std::size_t i = 0; i < poses.size() && i < clusters.size(); ++i) {
    if (!poses[i].allFinite()) continue;
    const std::size_t support =
        agreeing(clusters[i], poses[i], *model_keypoints, *scene_keypoints, params.hough_bin_size);
    if (support >= 3) hypotheses.push_back({poses[i], support});
  }
  return hypotheses;
}

/// Fraction of `points` that have a point of `tree` within `distance`. The search is bounded by the distance:
/// an unbounded nearest-neighbour query visits most of the kd-tree for a point far from its cloud.
float fraction_near(const Cloud &points, Tree &tree, float distance) {
  pcl::Indices nearest(1);
  std::vector<float> squared(1);
  std::size_t near = 0;
  for (const auto &p : points)
    if (tree.radiusSearch(p, distance, nearest, squared, 1) > 0) ++near;
  return points.empty() ? 0.0f : static_cast<float>(near) / static_cast<float>(points.size());
}

/// ICP's closest-point pairing, with the search bounded by the pairing distance. PCL's own pairing runs an
/// unbounded nearest-neighbour query per point, which took seconds per wrong hypothesis (its model far from the
/// scene's points).
class BoundedClosestPoints : public pcl::registration::CorrespondenceEstimation<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  void determineCorrespondences(pcl::Correspondences &pairs, double max_distance) override {
    if (!initCompute()) return;
    pairs.clear();
    pairs.reserve(indices_->size());
    pcl::Indices nearest(1);
    std::vector<float> squared(1);
    for (const auto i : *indices_)
      if (tree_->radiusSearch((*input_)[i], max_distance, nearest, squared, 1) > 0)
        pairs.emplace_back(i, nearest[0], squared[0]);
    deinitCompute();
  }

  pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr clone() const override {
    return pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr(
        new BoundedClosestPoints(*this));
  }
};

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

/// ICP of `source` onto `target` (searched by `target_tree`) from `pose`, pairing points up to `distance` with
/// the closest-point pairing `Pairing`; the start pose when ICP does not converge. Run under a ConsoleCapture:
/// ICP reports a hypothesis without close pairs as an error, and then keeps its pose.
template <typename Pairing>
Pose refine(const Cloud::ConstPtr &source, const Cloud::ConstPtr &target, const Tree::Ptr &target_tree,
            const Pose &pose, float distance, int iterations) {
  pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
  icp.setCorrespondenceEstimation(
      pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ>::Ptr(new Pairing));
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setSearchMethodTarget(target_tree, true);
  icp.setMaximumIterations(iterations);
  icp.setMaxCorrespondenceDistance(distance);
  icp.setTransformationEpsilon(1e-12);
  Cloud aligned;
  icp.align(aligned, pose);
  return icp.hasConverged() && icp.getFinalTransformation().allFinite() ? Pose(icp.getFinalTransformation()) : pose;
}

}  // namespace
