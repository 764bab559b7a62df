//! The build step every objsearch C++ shim crate shares (called from its `build.rs`).
//!
//! A shim crate keeps `shim/<name>.cpp` and `shim/<name>.h` and depends on `shim-support` (for the shared error
//! record and exception guard, whose include directory reaches the build script as
//! `DEP_OBJSEARCH_SHIM_SUPPORT_INCLUDE`). [`build`] compiles the shim as C++14 (never with `-ffast-math`: PCL and
//! Eigen need IEEE semantics; C++17 breaks Eigen's alignment with Debian's PCL) and writes the bindgen bindings
//! of its header to `$OUT_DIR/<name>_bindings.rs`, taking the error record from `shim_support::sys`; the crate
//! includes them with `shim_support::bindings!`.

use std::path::PathBuf;

/// One C++ shim and the names its C header exports.
pub struct Shim<'a> {
    /// `shim/<name>.cpp` and `shim/<name>.h`; also the static library's and the bindings' name.
    pub name: &'a str,
    /// Prefix of the header's functions (e.g. `pcl_shim_`).
    pub function_prefix: &'a str,
    /// Prefix of the header's types (e.g. `PclShim`).
    pub type_prefix: &'a str,
    /// Prefix of the header's constants and enumerators (e.g. `PCL_SHIM_`).
    pub constant_prefix: &'a str,
    /// Include directories of the wrapped library (from pkg-config).
    pub include_paths: &'a [PathBuf],
}

/// Compiles the shim and generates its bindings; panics (failing the build) with a message naming what is
/// missing.
pub fn build(shim: &Shim) {
    let cpp = format!("shim/{}.cpp", shim.name);
    let header = format!("shim/{}.h", shim.name);
    println!("cargo:rerun-if-changed={cpp}");
    println!("cargo:rerun-if-changed={header}");
    let support = PathBuf::from(std::env::var_os("DEP_OBJSEARCH_SHIM_SUPPORT_INCLUDE").expect(
        "DEP_OBJSEARCH_SHIM_SUPPORT_INCLUDE is not set: the shim crate must depend on shim-support",
    ));

    cc::Build::new()
        .cpp(true)
        .std("c++14")
        .file(&cpp)
        .include("shim")
        .include(&support)
        .includes(shim.include_paths)
        .compile(shim.name);

    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindgen::Builder::default()
        .header(header.as_str())
        .clang_arg(format!("-I{}", support.display()))
        .allowlist_function(format!("{}.*", shim.function_prefix))
        .allowlist_type(format!("{}.*", shim.type_prefix))
        .allowlist_var(format!("{}.*", shim.constant_prefix))
        .blocklist_type("ObjsearchShim.*")
        .raw_line("pub use shim_support::sys::ObjsearchShimError;")
        .default_enum_style(bindgen::EnumVariation::Consts)
        .generate()
        .unwrap_or_else(|e| {
            panic!("bindgen failed on {header}: {e} (needs libclang: apt-get install libclang-dev)")
        })
        .write_to_file(out.join(format!("{}_bindings.rs", shim.name)))
        .expect("cannot write the bindings to OUT_DIR");
}
