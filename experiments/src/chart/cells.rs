//! Drawings of search grids cell by cell: visit heat maps (paper B Fig. 6) and a map with robot paths (the
//! office floor).

use plotters::prelude::*;
use std::path::Path;
use vsearch::SearchGrid;

/// A grid with robot paths, as [`grid_with_paths`] draws it.
pub struct CellPaths<'a> {
    /// The caption at the top.
    pub title: &'a str,
    /// The grid.
    pub grid: &'a SearchGrid,
    /// The fill colour (RGB) of each cell.
    pub colour: &'a dyn Fn(usize) -> (u8, u8, u8),
    /// Each robot's start cell and the cells it reached, in order.
    pub paths: Vec<(usize, &'a [usize])>,
    /// The target's cell.
    pub target: usize,
}

/// Draws a grid with paths into a PNG (20 px cells): every cell in its colour, the robots' paths blue,
/// magenta, … (a dot per cell reached), the starts green dots, the target a red one.
pub fn grid_with_paths(path: &Path, map: &CellPaths) -> Result<(), String> {
    super::register_font();
    let err = super::failed(path);
    let g = map.grid;
    let cell = 20i32;
    let (w, h) = (g.width() as i32, g.height() as i32);
    let root = BitMapBackend::new(path, ((w * cell + 40) as u32, (h * cell + 80) as u32))
        .into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    root.draw(&Text::new(map.title, (20, 10), ("sans-serif", 16)))
        .map_err(|e| err(&e))?;
    let centre = |c: usize| {
        let (x, y) = g.coords(c);
        (
            20 + x as i32 * cell + cell / 2,
            50 + (h - 1 - y as i32) * cell + cell / 2,
        )
    };
    for c in 0..g.len() {
        let (r, gr, b) = (map.colour)(c);
        let (px, py) = centre(c);
        root.draw(&Rectangle::new(
            [
                (px - cell / 2, py - cell / 2),
                (px + cell / 2 - 1, py + cell / 2 - 1),
            ],
            RGBColor(r, gr, b).filled(),
        ))
        .map_err(|e| err(&e))?;
    }
    let colours = [BLUE, MAGENTA, CYAN, BLACK];
    for (r, &(from, cells)) in map.paths.iter().enumerate() {
        let colour = colours[r % colours.len()];
        let mut points = vec![centre(from)];
        points.extend(cells.iter().map(|&c| centre(c)));
        for &p in &points {
            root.draw(&Circle::new(p, 3, colour.filled()))
                .map_err(|e| err(&e))?;
        }
        root.draw(&PathElement::new(points, colour))
            .map_err(|e| err(&e))?;
        root.draw(&Circle::new(centre(from), 6, RGBColor(0, 160, 0).filled()))
            .map_err(|e| err(&e))?;
    }
    root.draw(&Circle::new(
        centre(map.target),
        6,
        RGBColor(200, 0, 0).filled(),
    ))
    .map_err(|e| err(&e))?;
    root.present().map_err(|e| err(&e))
}

/// Draws one visit heat map per robot side by side into a PNG: obstacles dark blue, targets dark red, robot
/// starts red, every other cell coloured from blue (never visited) to red (most visited) along the spectrum,
/// on a logarithmic scale (the target cells, where robots look again and again, would swamp a linear one).
pub fn visit_heat_map(
    path: &Path,
    title: &str,
    grid: &SearchGrid,
    visits: &[Vec<u64>],
    starts: &[usize],
    targets: &[usize],
) -> Result<(), String> {
    super::register_font();
    let err = super::failed(path);
    let cell = 24i32;
    let (w, h) = (grid.width() as i32, grid.height() as i32);
    let panel = (w * cell + 40, h * cell + 70);
    let size = ((panel.0 * visits.len() as i32) as u32, panel.1 as u32 + 40);
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 22))
        .map_err(|e| err(&e))?;
    let panels = root.split_evenly((1, visits.len()));
    for (r, (area, counts)) in panels.iter().zip(visits).enumerate() {
        let max = counts.iter().copied().max().unwrap_or(0).max(1) as f64;
        area.draw(&Text::new(
            format!("robot {} (max {} visits)", r + 1, max as u64),
            (20, 5),
            ("sans-serif", 18),
        ))
        .map_err(|e| err(&e))?;
        for (j, &count) in counts.iter().enumerate() {
            let (x, y) = grid.coords(j);
            let (px, py) = (20 + x as i32 * cell, 35 + (h - 1 - y as i32) * cell);
            let colour = if grid.is_blocked(j) {
                RGBColor(0, 0, 110)
            } else if targets.contains(&j) {
                RGBColor(120, 0, 0)
            } else if starts.get(r) == Some(&j) {
                RGBColor(255, 40, 40)
            } else {
                spectrum((1.0 + count as f64).ln() / (1.0 + max).ln())
            };
            area.draw(&Rectangle::new(
                [(px, py), (px + cell - 1, py + cell - 1)],
                colour.filled(),
            ))
            .map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))
}

/// Blue (0) → cyan → green → yellow → red (1).
fn spectrum(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.25 {
        (0.0, 4.0 * t, 1.0)
    } else if t < 0.5 {
        (0.0, 1.0, 1.0 - 4.0 * (t - 0.25))
    } else if t < 0.75 {
        (4.0 * (t - 0.5), 1.0, 0.0)
    } else {
        (1.0, 1.0 - 4.0 * (t - 0.75), 0.0)
    };
    RGBColor((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}
