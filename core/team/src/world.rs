//! The team experiments' simulated world, fixed by the rule of docs/models.md §5.3 before the
//! paper's Proposed method was run in it: the sensor's Eq. 3 constants in three sensitivity worlds
//! ([`SensorWorld`]: range 3, 5, 8 cells), and the sensing protocol every method shares
//! ([`LOOK_INTERVAL`], [`ANALYSIS_COST`]), the found threshold and Table 1's prior areas.

use vsearch::ObservationModel;

/// One of the three sensitivity worlds of docs/models.md §5.3: the same rule with sensor range R =
/// 3, 5 or 8 cells. Every constant follows from R: σ = R / √(2 ln 2) (detection halves at the range's edge),
/// η = 0.9, p_fp = 0.002, β_block = 0.05, location spread σ_loc(d) = 0.1 · d, 360° (the paper draws what
/// a robot observes as a disc, Fig. 6).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SensorWorld {
    /// Range 3 cells.
    Short,
    /// Range 5 cells, shorter than half the 15×15 map's side: the default ([`TEAM_SENSOR`]).
    Medium,
    /// Range 8 cells, above half the side: what a wide sensor does.
    Long,
}

impl SensorWorld {
    /// All three, shortest range first.
    pub const ALL: [SensorWorld; 3] = [SensorWorld::Short, SensorWorld::Medium, SensorWorld::Long];

    /// The name used on the command line and in tables.
    pub fn name(self) -> &'static str {
        match self {
            SensorWorld::Short => "short",
            SensorWorld::Medium => "medium",
            SensorWorld::Long => "long",
        }
    }

    /// The world's observation model.
    pub fn model(self) -> ObservationModel {
        let (range, sigma) = match self {
            SensorWorld::Short => (3.0, 2.548),
            SensorWorld::Medium => (TEAM_SENSOR.range, TEAM_SENSOR.sigma),
            SensorWorld::Long => (8.0, 6.795),
        };
        ObservationModel {
            range,
            sigma,
            ..TEAM_SENSOR
        }
    }
}

/// The Eq. 3 constants of the medium world (the team experiments' default: Table 1, Figs. 5–6, `bench
/// team`), used both to simulate detections and for the robots' belief updates: range R = 5 cells, σ =
/// R / √(2 ln 2) = 4.247 cells, η = 0.9, 360°, β_block = 0.05, false positives 0.002, location spread
/// σ_loc(d) = 0.1 · d cells at range d. Fixed by the rule of docs/models.md §5.3 (written before
/// any run of the paper's method in this world); no constant was chosen by looking at Table 1.
pub const TEAM_SENSOR: ObservationModel = ObservationModel {
    eta: 0.9,
    sigma: 4.247,
    range: 5.0,
    fov: std::f64::consts::TAU,
    beta_block: 0.05,
    false_positive: 0.002,
    locate_sigma: 0.0,
    locate_growth: 0.1,
};

/// A target counts as found when a robot's belief in one cell exceeds this: docs/models.md §4's "e.g. 0.8".
pub const FOUND_THRESHOLD: f64 = 0.8;

/// `k`, the cells between analyses on the way to a goal, the same for every method: 1, one low-resolution
/// analysis per cell entered (paper B: "the robot therefore periodically processes input images at
/// low-resolution" while moving), besides the analysis at the end of each action.
pub const LOOK_INTERVAL: usize = 1;

/// `c_a`, the distance-equivalent charged for every analysis, the same for every method (cells): processing
/// one low-resolution frame takes about a quarter of the time the robot needs to cross a cell.
pub const ANALYSIS_COST: f64 = 0.25;

/// Prior bumps besides the true cell's in Table 1 ([`crate::PriorSpec::decoys`]): the paper's "prior
/// belief was assigned to multiple areas in the map (including the target location)" read as three areas,
/// the true one and two decoys, each with Fig. 5's bump mass 0.2.
pub const TABLE1_DECOYS: usize = 2;
