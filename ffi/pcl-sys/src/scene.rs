//! Paper A's 3D pipeline on a whole scene: NaN removal, a region of interest, removal of the dominant plane
//! (RANSAC), Euclidean clusters, then in every cluster each prepared [`Model`] by correspondence grouping (plus,
//! for models with an up axis, hypotheses stood upright on the plane: objsearch's addition), ICP and
//! verification by two fractions: of the model's points near the cluster and of the cluster's points near
//! the model.

use std::time::Duration;

use shim_support::{call, ShimError};

use crate::recognition::{Instance, RecognitionParams, Stage};
use crate::{sys, PointCloud};

/// How a [`Model`] is recognised and verified in a cluster.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelParams {
    /// Correspondence grouping, ICP and the model-side inlier check (`min_inlier_fraction`: of the model's
    /// points that lie near the cluster).
    pub recognition: RecognitionParams,
    /// A hypothesis is accepted only when at least this fraction of its cluster's points lie within
    /// `recognition.inlier_distance` of the moved model (in (0, 1]).
    pub min_explained_fraction: f32,
    /// When positive and the scene's plane was found: this many extra hypotheses per cluster that stand the
    /// model's +z on the plane's normal over the cluster, turned in equal steps (0: correspondence grouping only).
    pub plane_aligned_hypotheses: u32,
    /// When positive: the model's points become the centroids of its voxels of this edge (m), and a cluster's
    /// features are computed on its own voxel grid of this edge (ICP and verification use the cluster as
    /// segmented); 0 (the default of older model files): full resolution.
    #[serde(default)]
    pub voxel_leaf: f32,
}

impl ModelParams {
    /// For a model merged from rendered views all around an object (`train3d`): seen from one side, a fifth
    /// of its points suffices, but 80 % of the cluster must lie on it; keypoints 2 cm apart on both sides and
    /// wider descriptors (3 cm) for small clusters, 20 ICP iterations; 8 plane-aligned hypotheses (the
    /// model's +z is up); features on the 5 mm voxel grid of the perception notes; inliers within 5 mm
    /// (tuned on bench3d rendered seeds 1001..1025, against 8 mm: precision 0.90 instead of about 0.55, recall
    /// 0.76 instead of 0.85: clutter cylinders of a can's size were accepted as the can).
    pub fn rendered() -> ModelParams {
        ModelParams {
            recognition: RecognitionParams {
                model_sampling_radius: 0.02,
                scene_sampling_radius: 0.02,
                descriptor_radius: 0.03,
                reference_frame_radius: 0.03,
                icp_max_iterations: 20,
                inlier_distance: 0.005,
                min_inlier_fraction: 0.2,
                ..RecognitionParams::default()
            },
            min_explained_fraction: 0.8,
            plane_aligned_hypotheses: 8,
            voxel_leaf: 0.005,
        }
    }
}

impl Default for ModelParams {
    /// PCL's tutorial parameters (a single-view model such as the milk scan), without plane-aligned
    /// hypotheses; half the cluster must lie on the model; features on a 5 mm voxel grid (the perception
    /// notes' front end).
    fn default() -> Self {
        ModelParams {
            recognition: RecognitionParams::default(),
            min_explained_fraction: 0.5,
            plane_aligned_hypotheses: 0,
            voxel_leaf: 0.005,
        }
    }
}

/// A model prepared once (points, normals, keypoints, SHOT descriptors, BOARD frames) for [`recognize_scene`].
pub struct Model {
    raw: *mut sys::PclShimModel,
    points: usize,
}

// SAFETY: the prepared model is never changed after pcl_shim_model_new; the shim only reads it.
unsafe impl Send for Model {}

impl Model {
    /// Prepares `cloud` as a model; fails when it has no finite point, a parameter is out of its domain, or
    /// no keypoint or descriptor survives.
    pub fn new(cloud: &PointCloud, params: &ModelParams) -> Result<Model, ShimError> {
        let sys_params = sys::PclShimModelParams {
            recognition: params.recognition.to_sys()?,
            min_explained_fraction: params.min_explained_fraction,
            plane_aligned_hypotheses: i32::try_from(params.plane_aligned_hypotheses).map_err(
                |_| ShimError::invalid_argument("plane_aligned_hypotheses is too large"),
            )?,
            voxel_leaf: params.voxel_leaf,
        };
        let view = cloud.view();
        let mut raw = std::ptr::null_mut();
        call(|err| unsafe { sys::pcl_shim_model_new(&view, &sys_params, &mut raw, err) })?;
        Ok(Model {
            raw,
            points: cloud.finite_len(),
        })
    }

    /// The model's finite points.
    pub fn points(&self) -> usize {
        self.points
    }
}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: `raw` came from pcl_shim_model_new and is freed exactly once.
        unsafe { sys::pcl_shim_model_free(self.raw) }
    }
}

/// How [`recognize_scene`] cuts the scene into object candidates. Lengths in the cloud's unit (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentationParams {
    /// Region of interest: the box from `roi_min` to `roi_max` in the cloud's frame.
    pub roi_min: [f32; 3],
    /// The far corner of the region of interest.
    pub roi_max: [f32; 3],
    /// When positive, the region's points are replaced by the centroids of its voxels of this edge (m) before
    /// the plane is sought; 0: full resolution.
    pub voxel_leaf: f32,
    /// The scene's up direction in the cloud's frame, when known: the plane must then be horizontal (within
    /// `plane_max_tilt`) and only what lies above it is kept. Unknown: any plane, the origin's side kept.
    pub up: Option<[f32; 3]>,
    /// Largest angle between the plane's normal and `up` (radians).
    pub plane_max_tilt: f32,
    /// RANSAC inlier distance of the plane.
    pub plane_distance: f32,
    /// RANSAC iterations.
    pub plane_iterations: u32,
    /// The plane is removed only when it holds at least this fraction of the region's points.
    pub min_plane_fraction: f32,
    /// Points closer than this join a cluster.
    pub cluster_tolerance: f32,
    /// Smaller clusters are dropped.
    pub min_cluster_points: u32,
    /// Larger clusters are dropped.
    pub max_cluster_points: u32,
}

impl Default for SegmentationParams {
    /// The whole cloud on a 5 mm voxel grid (the perception notes' front end), up unknown, a 1 cm plane from
    /// 200 RANSAC iterations holding at least 10 % of the points, clusters of 40 to 100,000 points 1 cm apart.
    fn default() -> Self {
        SegmentationParams {
            roi_min: [f32::NEG_INFINITY; 3],
            roi_max: [f32::INFINITY; 3],
            voxel_leaf: 0.005,
            up: None,
            plane_max_tilt: 0.2,
            plane_distance: 0.01,
            plane_iterations: 200,
            min_plane_fraction: 0.1,
            cluster_tolerance: 0.01,
            min_cluster_points: 40,
            max_cluster_points: 100_000,
        }
    }
}

impl SegmentationParams {
    /// For a cloud in a robot's base frame (+z up): objects on a horizontal surface from 0.2 to 2.5 m ahead,
    /// 1.5 m to either side, 0.2 to 2 m above the floor, on a 5 mm voxel grid; clusters of 100 to 50,000 points.
    pub fn tabletop_in_base() -> SegmentationParams {
        SegmentationParams {
            roi_min: [0.2, -1.5, 0.2],
            roi_max: [2.5, 1.5, 2.0],
            voxel_leaf: 0.005,
            up: Some([0.0, 0.0, 1.0]),
            plane_max_tilt: 0.15,
            min_plane_fraction: 0.05,
            min_cluster_points: 100,
            max_cluster_points: 50_000,
            ..SegmentationParams::default()
        }
    }

    fn to_sys(self) -> Result<sys::PclShimSegmentationParams, ShimError> {
        let count = |name: &str, v: u32| {
            i32::try_from(v).map_err(|_| {
                ShimError::invalid_argument(format!(
                    "segmentation parameter {name} must be below 2^31, got {v}"
                ))
            })
        };
        Ok(sys::PclShimSegmentationParams {
            roi_min: self.roi_min,
            roi_max: self.roi_max,
            voxel_leaf: self.voxel_leaf,
            up: self.up.unwrap_or([0.0; 3]),
            plane_max_tilt: self.plane_max_tilt,
            plane_distance: self.plane_distance,
            plane_iterations: count("plane_iterations", self.plane_iterations)?,
            min_plane_fraction: self.min_plane_fraction,
            cluster_tolerance: self.cluster_tolerance,
            min_cluster_points: count("min_cluster_points", self.min_cluster_points)?,
            max_cluster_points: count("max_cluster_points", self.max_cluster_points)?,
        })
    }
}

/// The segmentation stages of [`recognize_scene`], in the order they run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SceneStage {
    /// Dropping non-finite points.
    NanRemoval,
    /// The region-of-interest box.
    Region,
    /// The region's voxel grid.
    Downsampling,
    /// RANSAC of the dominant plane and removal of its points.
    Plane,
    /// Euclidean clustering.
    Clusters,
}

impl SceneStage {
    /// Every segmentation stage, in order.
    pub const ALL: [SceneStage; 5] = [
        SceneStage::NanRemoval,
        SceneStage::Region,
        SceneStage::Downsampling,
        SceneStage::Plane,
        SceneStage::Clusters,
    ];

    /// A short lower-case name ("plane removal").
    pub fn name(self) -> &'static str {
        match self {
            SceneStage::NanRemoval => "NaN removal",
            SceneStage::Region => "region of interest",
            SceneStage::Downsampling => "voxel grid",
            SceneStage::Plane => "plane removal",
            SceneStage::Clusters => "clustering",
        }
    }
}

/// The best hypothesis of one model in one cluster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneInstance {
    /// Index of the model in the slice given to [`recognize_scene`].
    pub model: usize,
    /// Index of the cluster, largest first.
    pub cluster: usize,
    /// Pose (model to the cloud's frame) after ICP, correspondences (0 for a plane-aligned start), the
    /// fraction of the model's points near the cluster, and whether both fractions reach their minimum.
    pub instance: Instance,
    /// Fraction of the cluster's points near the moved model.
    pub explained_fraction: f32,
}

/// What [`recognize_scene`] found, with the sizes and times of its stages.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneRecognition {
    /// The best hypothesis of every model in every cluster where it had one, accepted ones first.
    pub instances: Vec<SceneInstance>,
    /// Finite points of the scene.
    pub finite_points: usize,
    /// Points in the region of interest.
    pub region_points: usize,
    /// Points after the voxel grid (the region's points without one).
    pub downsampled_points: usize,
    /// Points of the removed plane (0 when no plane was removed).
    pub plane_points: usize,
    /// Points of every cluster kept, largest first.
    pub cluster_points: Vec<usize>,
    /// Wall-clock time of each segmentation stage.
    pub segmentation_times: [(SceneStage, Duration); 5],
    /// Wall-clock time of each recognition stage, summed over models and clusters.
    pub recognition_times: [(Stage, Duration); 7],
    /// CPU time (every thread of the process) of each segmentation stage: beside the wall-clock time, what a
    /// loaded machine does not inflate.
    pub segmentation_cpu_times: [(SceneStage, Duration); 5],
    /// CPU time (every thread of the process) of each recognition stage, summed over models and clusters.
    pub recognition_cpu_times: [(Stage, Duration); 7],
}

impl SceneRecognition {
    /// The accepted instances.
    pub fn accepted(&self) -> impl Iterator<Item = &SceneInstance> + '_ {
        self.instances.iter().filter(|i| i.instance.accepted)
    }

    /// The time of all stages together.
    pub fn total_time(&self) -> Duration {
        let seg: Duration = self.segmentation_times.iter().map(|(_, t)| *t).sum();
        seg + self
            .recognition_times
            .iter()
            .map(|(_, t)| *t)
            .sum::<Duration>()
    }

    /// The CPU time of all stages together.
    pub fn total_cpu_time(&self) -> Duration {
        let seg: Duration = self.segmentation_cpu_times.iter().map(|(_, t)| *t).sum();
        seg + self
            .recognition_cpu_times
            .iter()
            .map(|(_, t)| *t)
            .sum::<Duration>()
    }
}

/// Paper A's pipeline (see the module documentation) with every model in `models` on `scene`. Fails when the
/// scene has no finite point or a parameter is out of its domain; a scene without clusters finds nothing.
pub fn recognize_scene(
    models: &[&Model],
    scene: &PointCloud,
    params: &SegmentationParams,
) -> Result<SceneRecognition, ShimError> {
    let params = params.to_sys()?;
    let raws: Vec<*const sys::PclShimModel> = models.iter().map(|m| m.raw.cast_const()).collect();
    let view = scene.view();
    // SAFETY: plain data (pointers, integers, floats) for which all-zero is valid and empty.
    let mut out = RawScene(unsafe { std::mem::zeroed() });
    call(|err| unsafe {
        sys::pcl_shim_recognize_scene(raws.as_ptr(), raws.len(), &view, &params, &mut out.0, err)
    })?;
    let raw = &out.0;
    let instances = if raw.num_instances == 0 {
        &[][..]
    } else {
        // SAFETY: on success the shim filled `instances` with `num_instances` records, valid until drop.
        unsafe { std::slice::from_raw_parts(raw.instances, raw.num_instances) }
    };
    let secs = |s: f64| Duration::try_from_secs_f64(s).unwrap_or_default();
    Ok(SceneRecognition {
        instances: instances
            .iter()
            .map(|i| SceneInstance {
                model: i.model as usize,
                cluster: i.cluster as usize,
                instance: Instance {
                    pose: i.instance.pose,
                    correspondences: i.instance.correspondences,
                    inlier_fraction: i.instance.inlier_fraction,
                    accepted: i.instance.accepted != 0,
                },
                explained_fraction: i.explained_fraction,
            })
            .collect(),
        finite_points: raw.finite_points,
        region_points: raw.region_points,
        downsampled_points: raw.downsampled_points,
        plane_points: raw.plane_points,
        cluster_points: if raw.num_clusters == 0 {
            Vec::new()
        } else {
            // SAFETY: on success the shim filled `cluster_points` with `num_clusters` sizes, valid until drop.
            unsafe { std::slice::from_raw_parts(raw.cluster_points, raw.num_clusters) }.to_vec()
        },
        segmentation_times: SceneStage::ALL.map(|s| (s, secs(raw.seconds[s as usize]))),
        recognition_times: Stage::ALL.map(|s| (s, secs(raw.recognition_seconds[s as usize]))),
        segmentation_cpu_times: SceneStage::ALL.map(|s| (s, secs(raw.cpu_seconds[s as usize]))),
        recognition_cpu_times: Stage::ALL
            .map(|s| (s, secs(raw.recognition_cpu_seconds[s as usize]))),
    })
}

/// A scene recognition whose instance buffer the shim allocated; released on drop.
struct RawScene(sys::PclShimSceneRecognition);

impl Drop for RawScene {
    fn drop(&mut self) {
        // SAFETY: the buffer was allocated by the shim (or is NULL); release frees it exactly once.
        unsafe { sys::pcl_shim_scene_recognition_release(&mut self.0) }
    }
}
