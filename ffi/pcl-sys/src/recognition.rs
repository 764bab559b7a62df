//! 3D keypoint recognition: finds instances of a model cloud in a scene cloud by PCL's correspondence grouping
//! (normals, uniform-sampling keypoints, SHOT descriptors, KdTreeFLANN matching, BOARD reference frames, Hough3D
//! grouping), then refines every hypothesis by ICP and accepts it when enough of the model lies on the scene.

use std::any::Any;
use std::os::raw::c_void;
use std::panic::{catch_unwind, resume_unwind, AssertUnwindSafe};
use std::time::Duration;

use shim_support::{call, ShimError};

use crate::{sys, PointCloud};

/// Tuning of [`recognize`]. Lengths are in the clouds' unit (metres). The defaults are PCL's
/// correspondence-grouping tutorial on its milk-carton scene, followed by ICP and an inlier check at 5 mm.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecognitionParams {
    /// Neighbours per normal estimate (k-nearest).
    pub normal_neighbours: u32,
    /// Uniform-sampling radius of the model's keypoints.
    pub model_sampling_radius: f32,
    /// Uniform-sampling radius of the scene's keypoints.
    pub scene_sampling_radius: f32,
    /// Support radius of the SHOT descriptors.
    pub descriptor_radius: f32,
    /// A scene keypoint matches its nearest model descriptor when their squared SHOT distance is below this.
    pub max_descriptor_distance_squared: f32,
    /// Support radius of the BOARD local reference frames.
    pub reference_frame_radius: f32,
    /// Edge length of a Hough3D bin.
    pub hough_bin_size: f32,
    /// Minimum (interpolated) votes of a Hough3D bin to make it an instance hypothesis.
    pub hough_threshold: f32,
    /// Iterations of the ICP refinement of each hypothesis (the model's keypoints to the scene's points).
    pub icp_max_iterations: u32,
    /// ICP pairs model keypoints and scene points up to this distance.
    pub icp_max_correspondence_distance: f32,
    /// A model point is an inlier when a scene point lies within this distance of it (after ICP).
    pub inlier_distance: f32,
    /// A hypothesis is accepted when at least this fraction of the model's points are inliers (in (0, 1]).
    pub min_inlier_fraction: f32,
}

impl Default for RecognitionParams {
    fn default() -> Self {
        RecognitionParams {
            normal_neighbours: 10,
            model_sampling_radius: 0.01,
            scene_sampling_radius: 0.03,
            descriptor_radius: 0.02,
            max_descriptor_distance_squared: 0.25,
            reference_frame_radius: 0.015,
            hough_bin_size: 0.01,
            hough_threshold: 5.0,
            icp_max_iterations: 30,
            icp_max_correspondence_distance: 0.01,
            inlier_distance: 0.005,
            min_inlier_fraction: 0.9,
        }
    }
}

impl RecognitionParams {
    pub(crate) fn to_sys(self) -> Result<sys::PclShimRecognitionParams, ShimError> {
        let count = |name: &str, value: u32| {
            i32::try_from(value).map_err(|_| {
                ShimError::invalid_argument(format!(
                    "recognition parameter {name} must be below 2^31, got {value}"
                ))
            })
        };
        Ok(sys::PclShimRecognitionParams {
            normal_neighbours: count("normal_neighbours", self.normal_neighbours)?,
            model_sampling_radius: self.model_sampling_radius,
            scene_sampling_radius: self.scene_sampling_radius,
            descriptor_radius: self.descriptor_radius,
            max_descriptor_distance_squared: self.max_descriptor_distance_squared,
            reference_frame_radius: self.reference_frame_radius,
            hough_bin_size: self.hough_bin_size,
            hough_threshold: self.hough_threshold,
            icp_max_iterations: count("icp_max_iterations", self.icp_max_iterations)?,
            icp_max_correspondence_distance: self.icp_max_correspondence_distance,
            inlier_distance: self.inlier_distance,
            min_inlier_fraction: self.min_inlier_fraction,
        })
    }
}

/// The stages of [`recognize`], in the order they run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Surface normals of the model and the scene.
    Normals,
    /// Uniform-sampling keypoints of the model and the scene.
    Keypoints,
    /// SHOT descriptors at the keypoints.
    Descriptors,
    /// Nearest model descriptor of every scene descriptor (KdTreeFLANN).
    Matching,
    /// BOARD local reference frames at the keypoints.
    ReferenceFrames,
    /// Hough3D voting and clustering into instance hypotheses.
    Grouping,
    /// ICP refinement and the inlier-fraction check of every hypothesis.
    Verification,
}

impl Stage {
    /// Every stage, in the order they run.
    pub const ALL: [Stage; 7] = [
        Stage::Normals,
        Stage::Keypoints,
        Stage::Descriptors,
        Stage::Matching,
        Stage::ReferenceFrames,
        Stage::Grouping,
        Stage::Verification,
    ];

    /// A short lower-case name ("reference frames").
    pub fn name(self) -> &'static str {
        match self {
            Stage::Normals => "normals",
            Stage::Keypoints => "keypoints",
            Stage::Descriptors => "descriptors",
            Stage::Matching => "matching",
            Stage::ReferenceFrames => "reference frames",
            Stage::Grouping => "grouping",
            Stage::Verification => "verification",
        }
    }

    fn from_index(index: i32) -> Option<Stage> {
        usize::try_from(index)
            .ok()
            .and_then(|i| Stage::ALL.get(i))
            .copied()
    }
}

impl std::fmt::Display for Stage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Progress of [`recognize_with_progress`]: a stage started, or finished after the given wall-clock time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StageEvent {
    /// The stage started.
    Started(Stage),
    /// The stage finished after this long.
    Finished(Stage, Duration),
}

/// One instance hypothesis of the model in the scene, after ICP.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instance {
    /// Row-major 4×4 rigid transform taking model coordinates to scene coordinates.
    pub pose: [f32; 16],
    /// Model-scene keypoint correspondences of the hypothesis's Hough3D cluster that agree with its Hough pose
    /// to within [`RecognitionParams::hough_bin_size`] (at least 3).
    pub correspondences: u32,
    /// Fraction of the model's points that have a scene point within [`RecognitionParams::inlier_distance`].
    pub inlier_fraction: f32,
    /// Whether `inlier_fraction` reaches [`RecognitionParams::min_inlier_fraction`].
    pub accepted: bool,
}

impl Instance {
    /// The rotation part of [`Instance::pose`], row by row.
    pub fn rotation(&self) -> [[f32; 3]; 3] {
        let p = &self.pose;
        [[p[0], p[1], p[2]], [p[4], p[5], p[6]], [p[8], p[9], p[10]]]
    }

    /// The translation part of [`Instance::pose`].
    pub fn translation(&self) -> [f32; 3] {
        [self.pose[3], self.pose[7], self.pose[11]]
    }
}

/// What [`recognize`] found, with the sizes and timings of its stages.
#[derive(Clone, Debug, PartialEq)]
pub struct Recognition {
    /// The verified hypotheses of Hough3D grouping, accepted or not, best first (accepted, then by inlier
    /// fraction, then by correspondences). Of hypotheses that cover the same points (at least half of one's
    /// moved model within [`RecognitionParams::inlier_distance`] of a better one's), only the best is kept.
    pub instances: Vec<Instance>,
    /// Finite points of the model.
    pub model_points: usize,
    /// Finite points of the scene.
    pub scene_points: usize,
    /// Uniform-sampling keypoints of the model.
    pub model_keypoints: usize,
    /// Uniform-sampling keypoints of the scene.
    pub scene_keypoints: usize,
    /// Scene keypoints that matched a model descriptor.
    pub correspondences: usize,
    /// Wall-clock time of every stage, in [`Stage::ALL`] order.
    pub stage_times: [(Stage, Duration); 7],
}

impl Recognition {
    /// The accepted instances.
    pub fn accepted(&self) -> impl Iterator<Item = &Instance> + '_ {
        self.instances.iter().filter(|i| i.accepted)
    }

    /// The time of all stages together.
    pub fn total_time(&self) -> Duration {
        self.stage_times.iter().map(|(_, t)| *t).sum()
    }
}

/// Finds instances of `model` in `scene` (see the module documentation); non-finite points of either cloud are
/// ignored, colour is not used. Fails with [`crate::ShimErrorKind::InvalidArgument`] when a cloud has no finite
/// point or a parameter is out of its domain (not finite, not positive, `min_inlier_fraction` above 1, a Hough
/// bin so small that its space would not fit in memory). Takes seconds on a full Kinect frame.
pub fn recognize(
    model: &PointCloud,
    scene: &PointCloud,
    params: &RecognitionParams,
) -> Result<Recognition, ShimError> {
    recognize_with_progress(model, scene, params, &mut |_| {})
}

/// [`recognize`], calling `on_stage` on the calling thread when each stage starts and ends. A panic in
/// `on_stage` is held until the pipeline returns and then resumed.
pub fn recognize_with_progress(
    model: &PointCloud,
    scene: &PointCloud,
    params: &RecognitionParams,
    on_stage: &mut dyn FnMut(StageEvent),
) -> Result<Recognition, ShimError> {
    let params = params.to_sys()?;
    let (model_view, scene_view) = (model.view(), scene.view());
    let mut progress = Progress {
        on_stage,
        panic: None,
    };
    let mut out = ShimRecognition::empty();
    let result = call(|err| unsafe {
        sys::pcl_shim_recognize(
            &model_view,
            &scene_view,
            &params,
            Some(report_stage),
            (&mut progress as *mut Progress).cast::<c_void>(),
            &mut out.0,
            err,
        )
    });
    if let Some(panic) = progress.panic {
        resume_unwind(panic);
    }
    result?;
    Ok(out.to_recognition())
}

/// The caller's stage callback and a panic it raised, passed through the shim as `user`.
struct Progress<'a> {
    on_stage: &'a mut dyn FnMut(StageEvent),
    panic: Option<Box<dyn Any + Send>>,
}

/// The shim's stage callback: forwards to [`Progress::on_stage`], catching a panic (it must not unwind into C++).
unsafe extern "C" fn report_stage(user: *mut c_void, stage: i32, finished: i32, seconds: f64) {
    // SAFETY: `user` is the `Progress` that `recognize_with_progress` passed, alive and exclusive for the call.
    let progress = unsafe { &mut *user.cast::<Progress>() };
    let Some(stage) = Stage::from_index(stage) else {
        return;
    };
    if progress.panic.is_some() {
        return;
    }
    let event = if finished == 0 {
        StageEvent::Started(stage)
    } else {
        StageEvent::Finished(
            stage,
            Duration::try_from_secs_f64(seconds).unwrap_or_default(),
        )
    };
    if let Err(panic) = catch_unwind(AssertUnwindSafe(|| (progress.on_stage)(event))) {
        progress.panic = Some(panic);
    }
}

/// A recognition whose instance buffer the shim allocated; released on drop.
struct ShimRecognition(sys::PclShimRecognition);

impl ShimRecognition {
    fn empty() -> Self {
        // SAFETY: the struct is plain data (pointers, integers, floats) for which all-zero is valid and empty.
        ShimRecognition(unsafe { std::mem::zeroed() })
    }

    fn to_recognition(&self) -> Recognition {
        let raw = &self.0;
        let instances = if raw.num_instances == 0 {
            &[][..]
        } else {
            // SAFETY: on success the shim filled `instances` with `num_instances` records, valid until drop.
            unsafe { std::slice::from_raw_parts(raw.instances, raw.num_instances) }
        };
        let stats = &raw.stats;
        Recognition {
            instances: instances
                .iter()
                .map(|i| Instance {
                    pose: i.pose,
                    correspondences: i.correspondences,
                    inlier_fraction: i.inlier_fraction,
                    accepted: i.accepted != 0,
                })
                .collect(),
            model_points: stats.model_points,
            scene_points: stats.scene_points,
            model_keypoints: stats.model_keypoints,
            scene_keypoints: stats.scene_keypoints,
            correspondences: stats.correspondences,
            stage_times: Stage::ALL.map(|stage| {
                let seconds = stats.seconds[stage as usize];
                (
                    stage,
                    Duration::try_from_secs_f64(seconds).unwrap_or_default(),
                )
            }),
        }
    }
}

impl Drop for ShimRecognition {
    fn drop(&mut self) {
        // SAFETY: the buffer was allocated by the shim (or is NULL); release frees it exactly once.
        unsafe { sys::pcl_shim_recognition_release(&mut self.0) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_follow_the_shim_enum() {
        let shim = [
            sys::PclShimStage_PCL_SHIM_STAGE_NORMALS,
            sys::PclShimStage_PCL_SHIM_STAGE_KEYPOINTS,
            sys::PclShimStage_PCL_SHIM_STAGE_DESCRIPTORS,
            sys::PclShimStage_PCL_SHIM_STAGE_MATCHING,
            sys::PclShimStage_PCL_SHIM_STAGE_REFERENCE_FRAMES,
            sys::PclShimStage_PCL_SHIM_STAGE_GROUPING,
            sys::PclShimStage_PCL_SHIM_STAGE_VERIFICATION,
        ];
        assert_eq!(
            Stage::ALL.len(),
            sys::PclShimStage_PCL_SHIM_STAGE_COUNT as usize
        );
        for (stage, index) in Stage::ALL.into_iter().zip(shim) {
            assert_eq!(stage as usize, index as usize, "{stage}");
            assert_eq!(Stage::from_index(index as i32), Some(stage));
        }
        assert_eq!(Stage::from_index(7), None);
        assert_eq!(Stage::from_index(-1), None);
    }
}
