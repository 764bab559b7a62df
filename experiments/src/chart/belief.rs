//! Paper A's Fig. 7: belief evolution, one panel per run, one line per object location.

use plotters::prelude::*;
use roomsearch::RunRecord;
use std::path::Path;

/// Draws one panel per run into a PNG: for every object and location, its belief at every step.
pub fn belief_evolution(path: &Path, title: &str, runs: &[RunRecord]) -> Result<(), String> {
    super::register_font();
    let err = super::failed(path);
    let width = 620 * runs.len().max(1) as u32;
    let root = BitMapBackend::new(path, (width, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| err(&e))?;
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
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("time step")
            .y_desc("belief")
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| err(&e))?;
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
                    .map_err(|e| err(&e))?
                    .label(format!("{object} @ {location}"))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], stroke));
                chart
                    .draw_series(points.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                    .map_err(|e| err(&e))?;
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::MiddleRight)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}
