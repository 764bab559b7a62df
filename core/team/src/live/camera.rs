//! A simulated detector on the search grid (the oracle `vs_vision` stand-in of `grid_camera_sim`): Eq. 3
//! sampled from the targets' true cells exactly as the team experiments simulate an analysis
//! (`ObservationModel::sample_located`), each detection reported as a camera reports it, by range and bearing
//! from the sensor.

use super::reading::{
    nearest_free_cell, range_bearing_of_cell, replacement_cells, unit_cells, Place, Reading,
    Sighting,
};
use crate::error::{check, Error};
use gridmap::{OccupancyGrid, Pose2};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use vsearch::{ObservationModel, SearchGrid, SearchGridParams, Sensed, View};

/// The simulated detector: the map as search cells, the sensor's Eq. 3 constants and where the targets are.
pub struct GridCamera {
    params: SearchGridParams,
    /// The map's search cells (geometry in metres).
    geometry: SearchGrid,
    /// The same cells as unit cells, the grid Eq. 3 is sampled on (distances in cells).
    unit: SearchGrid,
    model: ObservationModel,
    targets: Vec<(String, usize)>,
    rng: ChaCha8Rng,
}

impl GridCamera {
    /// A detector on `map` (cells by `params`) with Eq. 3 `model`, the targets `targets` (name, x, y in the
    /// map frame) each on the free cell holding its point, drawing from `seed`. Fails for a target outside
    /// the map or in an obstacle cell, naming it.
    pub fn new(
        map: &OccupancyGrid,
        params: SearchGridParams,
        model: ObservationModel,
        targets: &[(String, f64, f64)],
        seed: u64,
    ) -> Result<Self, Error> {
        model.validate()?;
        let geometry = SearchGrid::from_occupancy(map, &params)?;
        let unit = unit_cells(&geometry)?;
        let mut placed = Vec::with_capacity(targets.len());
        for (name, x, y) in targets {
            let cell = geometry.cell_at_world(*x, *y);
            check(
                cell.is_some_and(|c| !geometry.is_blocked(c)),
                "targets",
                || format!("{name} at ({x}, {y}) is not on a free search cell of the map"),
            )?;
            placed.push((name.clone(), cell.expect("checked")));
        }
        Ok(GridCamera {
            params,
            geometry,
            unit,
            model,
            targets: placed,
            rng: ChaCha8Rng::seed_from_u64(seed),
        })
    }

    /// Takes a new map (a door closed or opened): line of sight follows it. Fails, leaving the camera as it
    /// was, for a map whose search grid has another size.
    pub fn set_map(&mut self, map: &OccupancyGrid) -> Result<(), Error> {
        let geometry = replacement_cells(map, &self.params, &self.geometry)?;
        self.unit = unit_cells(&geometry)?;
        self.geometry = geometry;
        Ok(())
    }

    /// The search cells (geometry in metres).
    pub fn geometry(&self) -> &SearchGrid {
        &self.geometry
    }

    /// One analysis from `sensor`: every target searched, each detected one reported by range and bearing
    /// from the sensor to the centre of the cell the detection is located in. `None` when the sensor is
    /// outside the map.
    pub fn read(&mut self, sensor: Pose2) -> Option<Reading> {
        let cell = nearest_free_cell(&self.geometry, sensor.x, sensor.y)?;
        let view = View {
            cell,
            heading: sensor.yaw,
        };
        let mut sightings = Vec::new();
        for (name, target) in &self.targets {
            if let Sensed::DetectedAt(at) =
                self.model
                    .sample_located(&self.unit, view, *target, &mut self.rng)
            {
                let (range, bearing) = range_bearing_of_cell(&self.geometry, sensor, at);
                sightings.push(Sighting {
                    name: name.clone(),
                    place: Place::RangeBearing { range, bearing },
                });
            }
        }
        Some(Reading {
            sensor,
            searched: self.targets.iter().map(|t| t.0.clone()).collect(),
            sightings,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::live::reading::cell_of_place;

    #[test]
    fn detections_come_from_the_target_in_range_and_a_wall_hides_it() {
        // 12 x 5 cells of 1 m (map cells 0.5 m); a wall across x = 6 m with no gap.
        let mut map = OccupancyGrid::filled(24, 10, 0.5, 0);
        for my in 0..10 {
            map.set(12, my, 100);
            map.set(13, my, 100);
        }
        let model = ObservationModel {
            eta: 1.0,
            beta_block: 0.0,
            false_positive: 1e-9,
            ..crate::TEAM_SENSOR
        };
        let params = SearchGridParams::default();
        let targets = vec![("coke".to_string(), 4.5, 2.5)];
        let mut camera = GridCamera::new(&map, params, model, &targets, 3).unwrap();
        let near = Pose2 {
            x: 4.8,
            y: 2.1,
            yaw: 1.0,
        };
        let reading = camera.read(near).unwrap();
        assert_eq!(reading.searched, vec!["coke".to_string()]);
        assert_eq!(reading.sightings.len(), 1, "{reading:?}");
        let at = cell_of_place(camera.geometry(), near, reading.sightings[0].place).unwrap();
        let target = camera.geometry().cell_at_world(4.5, 2.5).unwrap();
        assert_eq!(
            at,
            Some(target),
            "seen from its own cell, the target is located exactly"
        );
        let behind = Pose2 {
            x: 8.5,
            y: 2.5,
            yaw: 0.0,
        };
        assert!(camera.read(behind).unwrap().sightings.is_empty());
        assert!(camera
            .read(Pose2 {
                x: -4.0,
                y: 0.0,
                yaw: 0.0
            })
            .is_none());
        let bad = vec![("cereal".to_string(), 6.2, 2.5)];
        let err = GridCamera::new(&map, params, model, &bad, 3).err().unwrap();
        assert!(err.to_string().contains("cereal"), "{err}");
    }
}
