//! Compiles the C++ shim against Debian's PCL (found through pkg-config) and binds its C header with bindgen.

use std::path::PathBuf;

/// The PCL pkg-config modules whose libraries the shim calls into.
const PCL_MODULES: [&str; 3] = ["pcl_common", "pcl_io", "pcl_filters"];

fn main() {
    println!("cargo:rerun-if-changed=shim/pcl_shim.cpp");
    println!("cargo:rerun-if-changed=shim/pcl_shim.h");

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

    // The shared error record and exception guard (ffi/shim-support).
    let support = PathBuf::from(
        std::env::var_os("DEP_OBJSEARCH_SHIM_SUPPORT_INCLUDE")
            .expect("shim-support exports its include directory"),
    );
    cc::Build::new()
        .cpp(true)
        .std("c++14")
        .file("shim/pcl_shim.cpp")
        .include("shim")
        .include(&support)
        .includes(&include_paths)
        .compile("pcl_shim");

    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindgen::Builder::default()
        .header("shim/pcl_shim.h")
        .clang_arg(format!("-I{}", support.display()))
        .allowlist_function("pcl_shim_.*")
        .blocklist_type("ObjsearchShim.*")
        .raw_line("pub use shim_support::sys::ObjsearchShimError;")
        .allowlist_type("PclShim.*")
        .allowlist_var("PCL_SHIM_.*")
        .default_enum_style(bindgen::EnumVariation::Consts)
        .generate()
        .unwrap_or_else(|e| panic!("bindgen failed on shim/pcl_shim.h: {e} (needs libclang: apt-get install libclang-dev)"))
        .write_to_file(out.join("pcl_shim_bindings.rs"))
        .expect("cannot write the bindings to OUT_DIR");
}
