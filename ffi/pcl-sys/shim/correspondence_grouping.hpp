// correspondence_grouping.hpp: PCL's correspondence-grouping tutorial pipeline on a whole scene
// (pcl_shim_recognize), the benchmark's peer. Part of pcl_shim.cpp's translation unit (included once, after
// features.hpp).

namespace {

/// Refines every hypothesis by ICP (the model's keypoints to the scene's points) and checks it by the fraction of
/// the model's points that land within inlier_distance of a scene point. Returns the instances best first
/// (accepted, then by inlier fraction and correspondences), without those that cover the same points as a better
/// one (at least half of their moved keypoints within inlier_distance of the better one's moved model):
/// hypotheses from neighbouring Hough bins converge onto the same object.
std::vector<PclShimInstance> verify(const std::vector<Hypothesis> &hypotheses, const Cloud::ConstPtr &model,
                                    const Cloud::ConstPtr &model_keypoints, const Cloud::ConstPtr &scene,
                                    const PclShimRecognitionParams &params) {
  struct Verified {
    PclShimInstance instance;
    Pose pose;
  };
  std::vector<Verified, Eigen::aligned_allocator<Verified>> verified;
  if (hypotheses.empty()) return {};
  Tree::Ptr scene_tree(new Tree);
  ConsoleCapture console;  // ICP reports a hypothesis without close pairs as an error; it then keeps its pose
  scene_tree->setInputCloud(scene);
  for (const auto &hypothesis : hypotheses) {
    Verified v{};
    v.pose = refine<BoundedClosestPoints>(model_keypoints, scene, scene_tree, hypothesis.pose,
                                          params.icp_max_correspondence_distance, params.icp_max_iterations);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) v.instance.pose[4 * r + c] = v.pose(r, c);
    v.instance.correspondences = static_cast<uint32_t>(hypothesis.correspondences);
    Cloud moved;
    pcl::transformPointCloud(*model, moved, v.pose);
    v.instance.inlier_fraction = fraction_near(moved, *scene_tree, params.inlier_distance);
    v.instance.accepted = v.instance.inlier_fraction >= params.min_inlier_fraction ? 1 : 0;
    verified.push_back(v);
  }
  std::stable_sort(verified.begin(), verified.end(), [](const Verified &a, const Verified &b) {
    const auto &x = a.instance, &y = b.instance;
    if (x.accepted != y.accepted) return x.accepted > y.accepted;
    if (x.inlier_fraction != y.inlier_fraction) return x.inlier_fraction > y.inlier_fraction;
    return x.correspondences > y.correspondences;
  });
  std::vector<PclShimInstance> instances;
  std::vector<Tree::Ptr> kept;  // the moved model of every instance kept so far
  for (const auto &v : verified) {
    Cloud moved_keypoints;
    pcl::transformPointCloud(*model_keypoints, moved_keypoints, v.pose);
    const bool duplicate = std::any_of(kept.begin(), kept.end(), [&](const Tree::Ptr &tree) {
      return fraction_near(moved_keypoints, *tree, params.inlier_distance) >= 0.5f;
    });
    if (duplicate) continue;
    Cloud::Ptr moved(new Cloud);
    pcl::transformPointCloud(*model, *moved, v.pose);
    Tree::Ptr tree(new Tree);
    tree->setInputCloud(moved);
    kept.push_back(tree);
    instances.push_back(v.instance);
  }
  return instances;
}

/// Times the stages of one recognition into `stats` and reports their start and end to the caller's callback.
class Stages {
 public:
  Stages(PclShimStageCallback on_stage, void *user, PclShimRecognitionStats &stats)
      : on_stage_(on_stage), user_(user), stats_(stats) {}

  template <typename Body>
  void run(PclShimStage stage, Body body) {
    if (on_stage_ != nullptr) on_stage_(user_, stage, 0, 0.0);
    const auto start = std::chrono::steady_clock::now();
    body();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats_.seconds[stage] = seconds;
    if (on_stage_ != nullptr) on_stage_(user_, stage, 1, seconds);
  }

 private:
  PclShimStageCallback on_stage_;
  void *user_;
  PclShimRecognitionStats &stats_;
};

}  // namespace

extern "C" {

int32_t pcl_shim_recognize(const PclShimCloudView *model_view, const PclShimCloudView *scene_view,
                           const PclShimRecognitionParams *params_ptr, PclShimStageCallback on_stage, void *user,
                           PclShimRecognition *out, ObjsearchShimError *err) {
  return guarded(err, [&] {
    require_out(out);
    std::memset(out, 0, sizeof *out);
    if (params_ptr == nullptr) fail(OBJSEARCH_SHIM_INVALID_ARGUMENT, "recognition parameters pointer is NULL");
    const PclShimRecognitionParams params = *params_ptr;
    check_params(params);
    check_view(model_view);
    check_view(scene_view);
    const Cloud::ConstPtr model = finite_cloud(*model_view, "model");
    const Cloud::ConstPtr scene = finite_cloud(*scene_view, "scene");
    PclShimRecognitionStats stats{};
    stats.model_points = model->size();
    stats.scene_points = scene->size();
    Stages stages(on_stage, user, stats);

    Normals::Ptr model_normals, scene_normals;
    stages.run(PCL_SHIM_STAGE_NORMALS, [&] {
      model_normals = estimate_normals(model, params.normal_neighbours, "model");
      scene_normals = estimate_normals(scene, params.normal_neighbours, "scene");
    });
    Cloud::Ptr model_keypoints, scene_keypoints;
    stages.run(PCL_SHIM_STAGE_KEYPOINTS, [&] {
      model_keypoints = uniform_keypoints(model, params.model_sampling_radius, "model");
      scene_keypoints = uniform_keypoints(scene, params.scene_sampling_radius, "scene");
    });
    stats.model_keypoints = model_keypoints->size();
    stats.scene_keypoints = scene_keypoints->size();
    Descriptors::Ptr model_descriptors, scene_descriptors;
    stages.run(PCL_SHIM_STAGE_DESCRIPTORS, [&] {
      model_descriptors = shot_descriptors(model_keypoints, model_normals, model, params.descriptor_radius, "model");
      scene_descriptors = shot_descriptors(scene_keypoints, scene_normals, scene, params.descriptor_radius, "scene");
    });
    pcl::Correspondences matches;
    stages.run(PCL_SHIM_STAGE_MATCHING, [&] {
      matches = match_descriptors(*model_descriptors, *scene_descriptors, params.max_descriptor_distance_squared);
    });
    stats.correspondences = matches.size();
    Frames::Ptr model_frames, scene_frames;
    stages.run(PCL_SHIM_STAGE_REFERENCE_FRAMES, [&] {
      model_frames = board_frames(model_keypoints, model_normals, model, params.reference_frame_radius, "model");
      scene_frames = board_frames(scene_keypoints, scene_normals, scene, params.reference_frame_radius, "scene");
    });
    std::vector<Hypothesis> hypotheses;
    stages.run(PCL_SHIM_STAGE_GROUPING, [&] {
      hypotheses = group(model_keypoints, model_frames, scene_keypoints, scene_frames, matches, params);
    });
    std::vector<PclShimInstance> instances;
    stages.run(PCL_SHIM_STAGE_VERIFICATION, [&] { instances = verify(hypotheses, model, model_keypoints, scene, params); });

    if (!instances.empty()) {
      out->instances = static_cast<PclShimInstance *>(std::malloc(instances.size() * sizeof(PclShimInstance)));
      if (out->instances == nullptr) throw std::bad_alloc();
      std::copy(instances.begin(), instances.end(), out->instances);
    }
    out->num_instances = instances.size();
    out->stats = stats;
  });
}

void pcl_shim_recognition_release(PclShimRecognition *recognition) {
  if (recognition == nullptr) return;
  std::free(recognition->instances);
  std::memset(recognition, 0, sizeof *recognition);
}

}  // extern "C"
