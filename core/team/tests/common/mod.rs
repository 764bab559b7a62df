//! What the team crate's integration tests share.

use team::{World, TEAM_SENSOR};
use vsearch::{ConvPolicy, Kernel, SearchGrid, TabularPolicy};

/// The team experiments' default world ([`TEAM_SENSOR`], docs/models.md §5) with a convolutional policy from a hand-made 5×5
/// baseline that looks where the belief is (W[s][a] falls off with the distance from s to a), so the tests
/// need no policy training.
pub fn world(grid: SearchGrid) -> World {
    let base = SearchGrid::open(5, 5).unwrap();
    let n = base.len();
    let w: Vec<f64> = (0..n * n)
        .map(|k| (-(base.cell_distance(k / n, k % n).powi(2)) / 0.5).exp())
        .collect();
    let kernel = Kernel::extract(&TabularPolicy::new(&base, w).unwrap(), 3, true).unwrap();
    let policy = ConvPolicy::new(&kernel, &grid).unwrap();
    World::new(grid, TEAM_SENSOR, policy).unwrap()
}
