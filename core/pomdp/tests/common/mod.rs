//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The folder of the GPL benchmark models (`../shared/data/pomdp`, outside the repository), or `None` with a
/// counted SKIP line when it is absent; under `make test` or CI its absence fails the test.
pub fn data_dir(test: &str) -> Option<PathBuf> {
    let d = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/pomdp");
    test_prerequisites::require_path(
        test,
        &d,
        "the GPL benchmark models: put shared/ next to the repository",
    )
}

/// A Tiger model in Cassandra format, written for these tests.
pub const TIGER: &str = "# tiger, written for the tests
discount : 0.95
values: reward
states: tiger-left tiger-right
actions: listen open-left open-right
observations: obs-left obs-right
start: uniform
T: listen
identity
T: open-left
uniform
T: open-right
uniform
O: listen
0.85 0.15
0.15 0.85
O: open-left
uniform
O: open-right
uniform
R: listen : * : * : * -1
R: open-left : tiger-left : * : * -100
R: open-left : tiger-right : * : * 10
R: open-right : tiger-left : * : * 10
R: open-right : tiger-right : * : * -100
";
