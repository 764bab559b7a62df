//! Belief-evolution plots (paper A, Fig. 7): one panel per run, one line per object location.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::FontStyle;
use roomsearch::RunRecord;

/// Draws one panel per run into a PNG: for every object and location, its belief at every step.
pub fn belief_evolution(path: &Path, title: &str, runs: &[RunRecord]) -> Result<(), String> {
    register_font();
    let err = |e: String| format!("{}: {e}", path.display());
    let width = 620 * runs.len().max(1) as u32;
    let root = BitMapBackend::new(path, (width, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let root = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| err(e.to_string()))?;
    let panels = root.split_evenly((1, runs.len().max(1)));
    let colours = [
        BLUE,
        RED,
        GREEN,
        MAGENTA,
        CYAN,
        BLACK,
        RGBColor(230, 140, 0),
        RGBColor(120, 70, 20),
    ];
    for (k, (run, panel)) in runs.iter().zip(panels.iter()).enumerate() {
        let n = run.steps.len();
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("run {} ({} steps)", k + 1, n), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0f64..(n.max(1)) as f64, 0f64..1.02f64)
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("time step")
            .y_desc("belief")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| err(e.to_string()))?;
        let mut c = 0;
        for (i, object) in run.objects.iter().enumerate() {
            for (l, location) in run.locations.iter().enumerate() {
                let colour = colours[c % colours.len()];
                c += 1;
                let points: Vec<(f64, f64)> = std::iter::once(&run.initial_beliefs)
                    .chain(run.steps.iter().map(|s| &s.beliefs))
                    .enumerate()
                    .map(|(t, b)| (t as f64, b[i][l]))
                    .collect();
                let stroke = if i % 2 == 0 {
                    colour.stroke_width(3)
                } else {
                    colour.stroke_width(1)
                };
                chart
                    .draw_series(LineSeries::new(points.iter().copied(), stroke))
                    .map_err(|e| err(e.to_string()))?
                    .label(format!("{object} @ {location}"))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], stroke));
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                    .map_err(|e| err(e.to_string()))?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::MiddleRight)
            .draw()
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))
}

/// Draws (x, y) series as lines with markers (log-scale y) into a PNG.
pub fn log_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String> {
    register_font();
    let err = |e: String| format!("{}: {e}", path.display());
    let xs = series.iter().flat_map(|s| s.1.iter().map(|p| p.0));
    let ys: Vec<f64> = series
        .iter()
        .flat_map(|s| s.1.iter().map(|p| p.1))
        .filter(|y| *y > 0.0)
        .collect();
    let (x0, x1) = xs.fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let y0 = ys.iter().copied().fold(f64::MAX, f64::min).max(1e-6) / 2.0;
    let y1 = ys.iter().copied().fold(f64::MIN, f64::max) * 2.0;
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80)
        .build_cartesian_2d(x0 - 0.2..x1 + 0.2, (y0..y1).log_scale())
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| err(e.to_string()))?;
    let colours = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];
    for (i, (label, pts)) in series.iter().enumerate() {
        let colour = colours[i % colours.len()];
        let pts: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.1 > 0.0).collect();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), colour.stroke_width(2)))
            .map_err(|e| err(e.to_string()))?
            .label(label.clone())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
            .map_err(|e| err(e.to_string()))?;
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))
}

/// Registers the bundled DejaVu Sans (cli/assets, Bitstream Vera licence) as plotters' "sans-serif", once.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/DejaVuSans.ttf");
        if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_err() {
            eprintln!("warning: the bundled font could not be loaded; plots will have no text");
        }
    });
}
