//! The model file of 3D recognition (JSON): every object the recogniser knows, by instance and class, with
//! its points in its own frame and the parameters it is recognised with. `objsearch train3d` writes it
//! (models rendered from a world's solids, and real scans such as PCL's milk carton); `object_recognition_3d`
//! and the 3D benchmark read it.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::scene::{Model, ModelParams};
use crate::PointCloud;

/// One object of a model file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectModel {
    /// The knowledge base's instance name (e.g. `cereal`), or the scan's name.
    pub instance: String,
    /// Its class (e.g. `cereal_box`); empty when unknown.
    #[serde(default)]
    pub class: String,
    /// Where the points come from (e.g. `rendered from maps/kitchen.world.yaml, 24 views`).
    pub source: String,
    /// How it is recognised.
    pub params: ModelParams,
    /// Its points (m) in its own frame.
    pub points: Vec<[f32; 3]>,
}

impl ObjectModel {
    /// The points as a cloud.
    pub fn cloud(&self) -> PointCloud {
        PointCloud::from_xyz(self.points.iter().flatten().copied().collect())
            .expect("3 floats per point")
    }

    /// Prepares the model for `recognize_scene`.
    pub fn prepare(&self) -> Result<Model, String> {
        Model::new(&self.cloud(), &self.params).map_err(|e| format!("model {}: {e}", self.instance))
    }
}

/// A model file: the objects, in the order detections refer to them.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// The objects.
    pub models: Vec<ObjectModel>,
}

impl ModelFile {
    /// Reads a model file; fails naming the file and what is wrong (no models, an empty one, a repeated name).
    pub fn load(path: &Path) -> Result<ModelFile, String> {
        let name = path.display();
        let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {name}: {e}"))?;
        let file: ModelFile = serde_json::from_str(&text)
            .map_err(|e| format!("{name} is not a 3D model file: {e}"))?;
        if file.models.is_empty() {
            return Err(format!("{name} holds no model"));
        }
        for (i, m) in file.models.iter().enumerate() {
            if m.points.is_empty() {
                return Err(format!("{name}: model {} has no point", m.instance));
            }
            if file.models[..i].iter().any(|o| o.instance == m.instance) {
                return Err(format!("{name}: model {} appears twice", m.instance));
            }
        }
        Ok(file)
    }

    /// Writes the file (compact JSON, one model per line).
    pub fn save(&self, path: &Path) -> Result<(), String> {
        let mut text = String::from("{\"models\": [\n");
        for (i, m) in self.models.iter().enumerate() {
            let line = serde_json::to_string(m).map_err(|e| e.to_string())?;
            text += &line;
            text += if i + 1 < self.models.len() {
                ",\n"
            } else {
                "\n"
            };
        }
        text += "]}\n";
        std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn model(name: &str, points: Vec<[f32; 3]>) -> ObjectModel {
        ObjectModel {
            instance: name.into(),
            class: String::new(),
            source: "test".into(),
            params: ModelParams::rendered(),
            points,
        }
    }

    #[test]
    fn a_model_file_reads_back_and_bad_ones_are_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.json");
        let file = ModelFile {
            models: vec![
                model("coke", vec![[0.0, 0.1, 0.2]]),
                model("cereal", vec![[1.0; 3]]),
            ],
        };
        file.save(&path).unwrap();
        assert_eq!(ModelFile::load(&path).unwrap(), file);
        for (bad, why) in [
            (ModelFile::default(), "holds no model"),
            (
                ModelFile {
                    models: vec![model("coke", vec![])],
                },
                "coke has no point",
            ),
            (
                ModelFile {
                    models: vec![model("coke", vec![[0.0; 3]]), model("coke", vec![[0.0; 3]])],
                },
                "coke appears twice",
            ),
        ] {
            bad.save(&path).unwrap();
            let err = ModelFile::load(&path).unwrap_err();
            assert!(err.contains(why), "{err}");
        }
        std::fs::write(&path, "{\"models\": 3}").unwrap();
        assert!(ModelFile::load(&path)
            .unwrap_err()
            .contains("is not a 3D model file"));
    }
}
