//! Paper A's room search (semantic map + POMDP-IR): `kitchen` (experiments A–D) and `house` (one POMDP-IR
//! per room against one flat model), and the flags they share ([`RoomArgs`]).

pub mod house;
pub mod kitchen;

use roomsearch::PlannerConfig;

/// The flags every room experiment has.
#[derive(clap::Args, Clone, Debug)]
pub struct RoomArgs {
    /// The world's seed (detector noise and occlusion).
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// POMDP-IR reward r_c of a final answer committing to the right location (given once, at the end).
    #[arg(long, default_value_t = PlannerConfig::default().commit_reward)]
    pub commit_reward: f64,
}
