//! The speed benchmarks (`objsearch bench …`), one module each, every figure printed beside its peer: our
//! ProbLog engine beside ProbLog 2.3.0, the POMDP solver beside SARSOP, the grid search and the team
//! simulator beside their targets, the simulated RGB-D camera beside its 10 fps target, the mapper's OctoMap
//! insertion beside octomap's own (rendered here, timed by `objsearch-octomap`, cli/octomap).
//! (The 2D detector's benchmark links OpenCV and lives in `objsearch-vision2d`, cli/vision2d.)

pub mod octomap;
pub mod pomdp;
pub mod problog;
pub mod rgbd;
pub mod semantic_map;
pub mod spawn;
pub mod team;
pub mod vsearch;
