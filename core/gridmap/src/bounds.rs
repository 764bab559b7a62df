//! Sane bounds for a grid's geometry, the one check every reader of a map applies (map_server's map files
//! through [`crate::load_map`], base_sim's `nav_msgs/OccupancyGrid` messages): a map outside them is refused
//! with the reason instead of freezing its consumer (an inflation kernel grows as (radius / resolution)²).

/// The smallest cell side accepted (m): 1 mm.
pub const MIN_RESOLUTION: f64 = 1e-3;
/// The largest cell side accepted (m).
pub const MAX_RESOLUTION: f64 = 100.0;
/// The most cells accepted (2^27, 128 MiB of cells: a 11 km × 11 km floor at 1 m, 580 m × 580 m at 5 cm).
pub const MAX_CELLS: usize = 1 << 27;

/// Checks a grid's size and cell side against the bounds above; the error names the value and the bound.
pub fn check_grid_geometry(width: usize, height: usize, resolution: f64) -> Result<(), String> {
    if !(resolution.is_finite() && (MIN_RESOLUTION..=MAX_RESOLUTION).contains(&resolution)) {
        return Err(format!(
            "resolution {resolution} m/cell is outside [{MIN_RESOLUTION}, {MAX_RESOLUTION}]"
        ));
    }
    if width == 0 || height == 0 {
        return Err(format!("a {width} x {height} grid has no cells"));
    }
    match width.checked_mul(height) {
        Some(n) if n <= MAX_CELLS => Ok(()),
        _ => Err(format!(
            "a {width} x {height} grid has more than {MAX_CELLS} cells"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tiny_or_huge_cells_and_empty_or_huge_grids_are_refused() {
        assert!(check_grid_geometry(120, 100, 0.05).is_ok());
        for (w, h, r, what) in [
            (10, 10, 1e-9, "resolution 0.000000001"),
            (10, 10, 0.0, "resolution 0"),
            (10, 10, f64::NAN, "resolution NaN"),
            (10, 10, 1e30, "resolution 1000000000000000000000000000000"),
            (0, 10, 0.05, "0 x 10"),
            (usize::MAX, 2, 0.05, "more than"),
            (1 << 14, 1 << 14, 0.05, "more than"),
        ] {
            let err = check_grid_geometry(w, h, r).unwrap_err();
            assert!(err.contains(what), "{err}");
        }
    }
}
