//! Finds Debian's PCL through pkg-config, then compiles the C++ shim against it and binds its C header
//! (`shim_build`).

use std::path::PathBuf;

/// The PCL pkg-config modules whose libraries the shim calls into.
const PCL_MODULES: [&str; 10] = [
    "pcl_common",
    "pcl_io",
    "pcl_filters",
    "pcl_features",
    "pcl_kdtree",
    "pcl_search",
    "pcl_recognition",
    "pcl_registration",
    "pcl_sample_consensus",
    "pcl_segmentation",
];

fn main() {
    // Part of shim/pcl_shim.cpp's translation unit (shim_build watches the .cpp and the .h).
    for part in [
        "features",
        "correspondence_grouping",
        "segmentation",
        "scene_recognition",
    ] {
        println!("cargo:rerun-if-changed=shim/{part}.hpp");
    }
    let mut include_paths: Vec<PathBuf> = Vec::new();
    let mut link_paths: Vec<PathBuf> = Vec::new();
    for module in PCL_MODULES {
        // Include paths and link directories come from pkg-config; only the module's own library is linked
        // (the shared libraries pull in their own dependencies such as OpenNI).
        let library = pkg_config::Config::new()
            .cargo_metadata(false)
            .probe(module)
            .unwrap_or_else(|e| {
                panic!(
                    "pkg-config cannot find {module} ({e}).\n\
                     pcl-sys needs PCL 1.13's headers and libraries: install Debian's libpcl-dev \
                     (sudo apt-get install libpcl-dev, or `make deps`)."
                )
            });
        println!("cargo:rustc-link-lib=dylib={module}");
        for dir in library.link_paths {
            if !link_paths.contains(&dir) {
                println!("cargo:rustc-link-search=native={}", dir.display());
                link_paths.push(dir);
            }
        }
        for dir in library.include_paths {
            if !include_paths.contains(&dir) {
                include_paths.push(dir);
            }
        }
    }

    shim_build::build(&shim_build::Shim {
        name: "pcl_shim",
        function_prefix: "pcl_shim_",
        type_prefix: "PclShim",
        constant_prefix: "PCL_SHIM_",
        include_paths: &include_paths,
    });
}
