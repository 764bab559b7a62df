//! Compiles the C++ shim against Debian's octomap (found through pkg-config) and binds its C header with bindgen.

use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-changed=shim/octomap_shim.cpp");
    println!("cargo:rerun-if-changed=shim/octomap_shim.h");

    // pkg-config's `octomap` module links liboctomap and liboctomath, both of which the shim uses.
    let octomap = pkg_config::Config::new().probe("octomap").unwrap_or_else(|e| {
        panic!(
            "pkg-config cannot find octomap ({e}).\n\
             octomap-sys needs octomap 1.9's headers and libraries: install Debian's liboctomap-dev \
             (sudo apt-get install liboctomap-dev, or `make deps`)."
        )
    });

    // The shared error record and exception guard (ffi/shim-support).
    let support = PathBuf::from(
        std::env::var_os("DEP_OBJSEARCH_SHIM_SUPPORT_INCLUDE")
            .expect("shim-support exports its include directory"),
    );
    cc::Build::new()
        .cpp(true)
        .std("c++14")
        .file("shim/octomap_shim.cpp")
        .include("shim")
        .include(&support)
        .includes(&octomap.include_paths)
        .compile("octomap_shim");

    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindgen::Builder::default()
        .header("shim/octomap_shim.h")
        .clang_arg(format!("-I{}", support.display()))
        .allowlist_function("octo_shim_.*")
        .blocklist_type("ObjsearchShim.*")
        .raw_line("pub use shim_support::sys::ObjsearchShimError;")
        .allowlist_type("OctoShim.*")
        .allowlist_var("OCTO_SHIM_.*")
        .default_enum_style(bindgen::EnumVariation::Consts)
        .generate()
        .unwrap_or_else(|e| {
            panic!("bindgen failed on shim/octomap_shim.h: {e} (needs libclang: apt-get install libclang-dev)")
        })
        .write_to_file(out.join("octomap_shim_bindings.rs"))
        .expect("cannot write the bindings to OUT_DIR");
}
