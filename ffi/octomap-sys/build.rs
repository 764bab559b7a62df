//! Finds Debian's octomap through pkg-config, then compiles the C++ shim against it and binds its C header
//! (`shim_build`).

fn main() {
    // pkg-config's `octomap` module links liboctomap and liboctomath, both of which the shim uses.
    let octomap = pkg_config::Config::new().probe("octomap").unwrap_or_else(|e| {
        panic!(
            "pkg-config cannot find octomap ({e}).\n\
             octomap-sys needs octomap 1.9's headers and libraries: install Debian's liboctomap-dev \
             (sudo apt-get install liboctomap-dev, or `make deps`)."
        )
    });

    shim_build::build(&shim_build::Shim {
        name: "octomap_shim",
        function_prefix: "octo_shim_",
        type_prefix: "OctoShim",
        constant_prefix: "OCTO_SHIM_",
        include_paths: &octomap.include_paths,
    });
}
