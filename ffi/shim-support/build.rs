//! Binds the shared C error record with bindgen and hands the include directory to the shim crates
//! (`DEP_OBJSEARCH_SHIM_SUPPORT_INCLUDE` in their build scripts).

use std::path::PathBuf;

fn main() {
    println!("cargo:rerun-if-changed=include/objsearch_shim.h");
    println!("cargo:rerun-if-changed=include/objsearch_shim_guard.hpp");
    let include = PathBuf::from(
        std::env::var_os("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"),
    )
    .join("include");
    println!("cargo:include={}", include.display());

    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));
    bindgen::Builder::default()
        .header(include.join("objsearch_shim.h").to_string_lossy())
        .allowlist_type("ObjsearchShim.*")
        .allowlist_var("OBJSEARCH_SHIM_.*")
        .default_enum_style(bindgen::EnumVariation::Consts)
        .generate()
        .unwrap_or_else(|e| {
            panic!("bindgen failed on include/objsearch_shim.h: {e} (needs libclang: apt-get install libclang-dev)")
        })
        .write_to_file(out.join("objsearch_shim_bindings.rs"))
        .expect("cannot write the bindings to OUT_DIR");
}
