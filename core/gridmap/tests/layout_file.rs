//! `layout_file::draw_and_save`: the shipped kitchen layout drawn and saved is the shipped kitchen map, and an
//! invalid layout is an error naming its file.

use std::path::{Path, PathBuf};

fn maps() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("layout_file");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn the_kitchen_layout_draws_the_shipped_kitchen_map() {
    let yaml = scratch("kitchen.yaml");
    let (layout, grid) =
        gridmap::layout_file::draw_and_save(&maps().join("kitchen.layout.yaml"), &yaml).unwrap();
    assert!(!layout.rooms.is_empty());
    let (saved, _) = gridmap::load_map(&yaml).unwrap();
    let (shipped, _) = gridmap::load_map(&maps().join("kitchen.yaml")).unwrap();
    assert_eq!((saved.width, saved.height), (grid.width, grid.height));
    assert_eq!(saved.data, shipped.data);
}

#[test]
fn an_invalid_layout_is_an_error_naming_its_file() {
    let text = std::fs::read_to_string(maps().join("kitchen.layout.yaml")).unwrap();
    let bad = scratch("bad.layout.yaml");
    std::fs::write(&bad, text.replacen("resolution:", "resolution: -1.0 #", 1)).unwrap();
    let err = gridmap::layout_file::draw_and_save(&bad, &scratch("bad.yaml"))
        .unwrap_err()
        .to_string();
    assert!(err.starts_with(&bad.display().to_string()), "{err}");
    assert!(!scratch("bad.yaml").exists());
}
