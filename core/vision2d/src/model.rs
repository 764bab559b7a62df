//! Object models: the folder that describes an object (`models/NAME/object.yaml` beside its image) and the
//! trained model saved from it (features of all rotated and scaled training views, the colour histogram), read
//! and written with serde. Training itself runs on OpenCV (`ffi/vision2d-cv`); this module holds the format.

use crate::matching::Feature;
use crate::Error;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The name of the description file in an object's folder.
pub const DESCRIPTION_FILE: &str = "object.yaml";

/// How an object model is trained: the rotated and scaled copies of its image and their features.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrainParams {
    /// In-plane rotations per scale, evenly spaced over 360° (1 = upright only).
    pub rotations: usize,
    /// Scale factors of the copies (1.0 = the object image itself).
    pub scales: Vec<f64>,
    /// Strongest FAST corners kept per copy.
    pub keypoints_per_view: usize,
    /// FAST intensity threshold.
    pub fast_threshold: i32,
    /// σ of the Gaussian smoothing before the BRIEF tests.
    pub smoothing_sigma: f64,
    /// Seed of the BRIEF pattern (the scene must be described with the same pattern).
    pub pattern_seed: u64,
}

impl Default for TrainParams {
    fn default() -> Self {
        Self {
            rotations: 12,
            scales: vec![1.0, 0.75, 0.56, 0.42],
            keypoints_per_view: 120,
            fast_threshold: 20,
            smoothing_sigma: 2.0,
            pattern_seed: 2010,
        }
    }
}

impl TrainParams {
    /// Fails naming the parameter when one is out of range.
    pub fn validate(&self) -> Result<(), Error> {
        if self.rotations == 0
            || self.scales.is_empty()
            || self.scales.iter().any(|&s| !(s > 0.0 && s <= 4.0))
            || self.keypoints_per_view == 0
            || !(0..=255).contains(&self.fast_threshold)
            || !(self.smoothing_sigma >= 0.0 && self.smoothing_sigma < 10.0)
        {
            return Err(Error::InvalidParameter(format!(
                "training needs rotations ≥ 1, scales in (0, 4], keypoints_per_view ≥ 1, a FAST threshold in \
                 0..=255 and a smoothing σ in [0, 10), got {self:?}"
            )));
        }
        Ok(())
    }
}

/// A colour the object shows, by name, for people and for the annotated image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ColourHint {
    /// What it is called, e.g. "yellow".
    pub name: String,
    /// Its RGB value.
    pub rgb: [u8; 3],
}

/// What `models/NAME/object.yaml` says about an object.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectDescription {
    /// The instance name in the semantic map, e.g. "cereal".
    pub name: String,
    /// The object class, e.g. "cereal_box".
    pub class: String,
    /// The object image, relative to the folder.
    pub image: String,
    /// Physical size (m): the imaged face's width and height, and the object's depth behind that face (its
    /// centre is half the depth behind the face).
    pub size_m: [f64; 3],
    /// Its main colours (the first draws its box in the annotated image).
    #[serde(default)]
    pub colour_hints: Vec<ColourHint>,
    /// How its model is trained.
    #[serde(default)]
    pub training: TrainParams,
}

impl ObjectDescription {
    /// Reads `DIR/object.yaml` and returns it with the path of its image; fails naming the file and what is
    /// wrong (unreadable, malformed, a size that is not positive, bad training parameters).
    pub fn load(dir: &Path) -> Result<(ObjectDescription, PathBuf), Error> {
        let path = dir.join(DESCRIPTION_FILE);
        let err = |message: String| Error::ModelFile {
            path: path.clone(),
            message,
        };
        let text = std::fs::read_to_string(&path).map_err(|e| err(format!("cannot read: {e}")))?;
        let description: ObjectDescription =
            serde_yaml::from_str(&text).map_err(|e| err(e.to_string()))?;
        if description.name.is_empty() || description.class.is_empty() {
            return Err(err("name and class must not be empty".into()));
        }
        if !description
            .size_m
            .iter()
            .all(|&s| s.is_finite() && s >= 0.0)
            || description.size_m[0] <= 0.0
            || description.size_m[1] <= 0.0
        {
            return Err(err(format!(
                "size_m {:?}: width and height must be positive, depth at least 0",
                description.size_m
            )));
        }
        description
            .training
            .validate()
            .map_err(|e| err(e.to_string()))?;
        let image = dir.join(&description.image);
        Ok((description, image))
    }
}

/// An HSV hue × saturation histogram (OpenCV's 8-bit ranges: hue 0..180, saturation 0..256), normalised to
/// sum 1, row-major by hue.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColourHistogram {
    /// Hue bins.
    pub hue_bins: usize,
    /// Saturation bins.
    pub sat_bins: usize,
    /// `hue_bins × sat_bins` weights.
    pub bins: Vec<f32>,
}

/// A trained object model: its description, the object image's size, and the features of all training views
/// positioned in the original object image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectModel {
    /// What the object is.
    pub description: ObjectDescription,
    /// The object image's width and height (pixels).
    pub image_size: [usize; 2],
    /// How many training views the features come from.
    pub views: usize,
    /// Every training view's features, positioned in the object image.
    pub features: Vec<Feature>,
    /// The object image's colour histogram.
    pub histogram: ColourHistogram,
}

impl ObjectModel {
    /// The object image's corners: top-left, top-right, bottom-right, bottom-left.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (w, h) = (self.image_size[0] as f64, self.image_size[1] as f64);
        [[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]]
    }

    /// Metres per object-image pixel along the image's width.
    pub fn metres_per_pixel(&self) -> f64 {
        self.description.size_m[0] / self.image_size[0] as f64
    }

    /// Writes the model as JSON (atomically: a reader never sees half a file).
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        let bytes = serde_json::to_vec(self).map_err(|e| Error::ModelFile {
            path: path.to_path_buf(),
            message: e.to_string(),
        })?;
        atomicfile::write_atomically(path, &bytes).map_err(|e| Error::ModelFile {
            path: path.to_path_buf(),
            message: format!("cannot write: {e}"),
        })
    }

    /// Reads a model written by [`ObjectModel::save`]; fails naming the file when it is unreadable, malformed
    /// or inconsistent (no features, a histogram of the wrong length).
    pub fn load(path: &Path) -> Result<ObjectModel, Error> {
        let err = |message: String| Error::ModelFile {
            path: path.to_path_buf(),
            message,
        };
        let bytes = std::fs::read(path).map_err(|e| err(format!("cannot read: {e}")))?;
        let model: ObjectModel = serde_json::from_slice(&bytes).map_err(|e| err(e.to_string()))?;
        let h = &model.histogram;
        if model.features.len() < 4 || h.bins.len() != h.hue_bins * h.sat_bins {
            return Err(err(format!(
                "{} features (need 4) and a histogram of {} bins for {}×{}",
                model.features.len(),
                h.bins.len(),
                h.hue_bins,
                h.sat_bins
            )));
        }
        Ok(model)
    }
}

/// The detector's confidence in [0, 1] for a located object: the inlier evidence
/// `1 − exp(−(inliers − min_inliers + 1) / 10)` times the colour agreement `1 − d`, `d` the Bhattacharyya
/// distance between the model's and the located region's histograms (0 below `min_inliers`).
pub fn confidence(inliers: usize, min_inliers: usize, colour_distance: f64) -> f64 {
    if inliers < min_inliers {
        return 0.0;
    }
    let evidence = 1.0 - (-((inliers - min_inliers + 1) as f64) / 10.0).exp();
    evidence * (1.0 - colour_distance.clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Descriptor;

    fn description() -> ObjectDescription {
        ObjectDescription {
            name: "cereal".into(),
            class: "cereal_box".into(),
            image: "front.png".into(),
            size_m: [0.19, 0.27, 0.07],
            colour_hints: vec![ColourHint {
                name: "yellow".into(),
                rgb: [240, 175, 30],
            }],
            training: TrainParams::default(),
        }
    }

    #[test]
    fn a_model_survives_save_and_load() {
        let dir = std::env::temp_dir().join(format!("vision2d-model-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let model = ObjectModel {
            description: description(),
            image_size: [128, 192],
            views: 2,
            features: (0..5)
                .map(|i| Feature {
                    position: [i as f32, 2.0 * i as f32],
                    descriptor: Descriptor([i, u64::MAX, 3, 1 << 63]),
                })
                .collect(),
            histogram: ColourHistogram {
                hue_bins: 2,
                sat_bins: 2,
                bins: vec![0.25; 4],
            },
        };
        let path = dir.join("cereal.json");
        model.save(&path).unwrap();
        assert_eq!(ObjectModel::load(&path).unwrap(), model);
        let mut broken = model.clone();
        broken.histogram.bins.pop();
        broken.save(&path).unwrap();
        let err = ObjectModel::load(&path).unwrap_err().to_string();
        assert!(
            err.contains("cereal.json") && err.contains("histogram"),
            "{err}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn descriptions_are_checked() {
        let dir = std::env::temp_dir().join(format!("vision2d-desc-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let good = serde_yaml::to_string(&description()).unwrap();
        std::fs::write(dir.join(DESCRIPTION_FILE), &good).unwrap();
        let (d, image) = ObjectDescription::load(&dir).unwrap();
        assert_eq!(d, description());
        assert_eq!(image, dir.join("front.png"));
        let bad = good.replace("- 0.19", "- -0.19");
        std::fs::write(dir.join(DESCRIPTION_FILE), bad).unwrap();
        let err = ObjectDescription::load(&dir).unwrap_err().to_string();
        assert!(
            err.contains("object.yaml") && err.contains("size_m"),
            "{err}"
        );
        std::fs::write(
            dir.join(DESCRIPTION_FILE),
            "name: x\nclass: y\nimage: z\nsize_m: [1, 1, 0]\ncolour: 3\n",
        )
        .unwrap();
        assert!(ObjectDescription::load(&dir).is_err(), "unknown field");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn confidence_grows_with_inliers_and_falls_with_colour_distance() {
        assert_eq!(confidence(9, 10, 0.0), 0.0);
        assert!(confidence(10, 10, 0.0) > 0.0);
        assert!(confidence(40, 10, 0.0) > confidence(15, 10, 0.0));
        assert!(confidence(40, 10, 0.2) > confidence(40, 10, 0.6));
        assert!(confidence(1000, 10, 0.0) <= 1.0);
        assert_eq!(confidence(40, 10, 1.5), 0.0);
    }
}
