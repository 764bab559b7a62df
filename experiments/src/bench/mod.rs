//! The speed benchmarks (`objsearch bench …`), one module each, every figure printed beside its peer: our
//! ProbLog engine beside ProbLog 2.3.0, the POMDP solver beside SARSOP, the grid search and the team
//! simulator beside their targets, the 2D detector beside OpenCV's ORB.

pub mod pomdp;
pub mod problog;
pub mod team;
pub mod vision2d;
pub mod vsearch;
