//! What the pcl-sys tests share: the bundled milk carton and the clouds of the shared directory.
//!
//! `tests/data/milk.pcd` is bundled; the 640×480 scene is read from `data/pcl` of the shared directory (the
//! repository's sibling `../shared`, or `$OBJSEARCH_SHARED_DIR` when set), and the tests that need it print a
//! message and return when it is absent.

use pcl_sys::PointCloud;
use std::path::PathBuf;

/// The bundled milk-carton model (13,704 points).
pub fn bundled_milk() -> PointCloud {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/milk.pcd");
    PointCloud::read_pcd(path).expect("bundled milk.pcd reads")
}

/// A file of `<shared>/data/pcl`, or `None` (with a counted SKIP line) when the shared data is not there; under
/// `make test` or CI its absence fails the test.
pub fn shared_pcl(test: &str, name: &str) -> Option<PathBuf> {
    let shared = std::env::var_os("OBJSEARCH_SHARED_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared"));
    test_prerequisites::require_path(
        test,
        &shared.join("data/pcl").join(name),
        "PCL's Kinect scans: set OBJSEARCH_SHARED_DIR or put shared/ next to the repository",
    )
}

/// The milk carton's 640×480 scene, or `None` when the shared data is not there (see [`shared_pcl`]).
pub fn scene(test: &str) -> Option<PointCloud> {
    shared_pcl(test, "milk_cartoon_all_small_clorox.pcd")
        .map(|p| PointCloud::read_pcd(p).expect("scene reads"))
}
