//! Compiles the peer (`shim/octomap_peer.cpp`: octomap's own insertion, called directly from C++) against
//! Debian's octomap, found through pkg-config, and binds its C header (`shim_build`).

fn main() {
    let octomap = pkg_config::Config::new().probe("octomap").unwrap_or_else(|e| {
        panic!(
            "pkg-config cannot find octomap ({e}): install Debian's liboctomap-dev (or `make deps`)."
        )
    });
    shim_build::build(&shim_build::Shim {
        name: "octomap_peer",
        function_prefix: "octomap_peer_",
        type_prefix: "OctomapPeer",
        constant_prefix: "OCTOMAP_PEER_",
        include_paths: &octomap.include_paths,
    });
}
