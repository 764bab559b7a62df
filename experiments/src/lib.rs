//! The papers' reproductions: every scenario, parameter sweep, table, plot and speed benchmark of
//! objsearch, grouped by paper, each experiment a module with its flags (`Args`, a `clap::Args`) and `run`.
//!
//! Where code lives (the rule of the whole repository): `core/*` hold the models, algorithms and simulators
//! (pure Rust); this crate holds what the papers do with them (scenarios, sweeps, tables, plots,
//! benchmarks); `cli/` (the `objsearch` program) only parses arguments and dispatches to this crate and
//! `core/*`; `nodes/*` are thin ROS wrappers; `ffi/*` are the C++ shims.
//!
//! - [`room`]: paper A, the semantic map and POMDP-IR (`kitchen`, `house`).
//! - [`grid`]: paper B's single-robot grid search (`cc-vs-baseline`, `cc-vs-heuristic`).
//! - [`team`]: paper B's multirobot search (`team-table1`, `team-fig5`, `team-fig6`, `office`).
//! - [`bench`]: the speed benchmarks, each beside its peer.
//! - [`chart`] and [`output`]: the one chart module and the CSV/JSON/progress helpers they all use.

pub mod bench;
pub mod chart;
pub mod grid;
pub mod output;
pub mod room;
pub mod team;
