//! Grouped bar charts: one panel per metric, a group of bars per item (e.g. an image pair) and a colour per
//! method.

use plotters::prelude::*;
use std::path::Path;

/// One panel of [`grouped_bars`]: its caption, the y axis's unit and the value of a row (none: no bar).
pub struct BarMetric<'a, R> {
    /// The panel's caption.
    pub title: &'a str,
    /// The y axis's label.
    pub unit: &'a str,
    /// The bar's height for a row.
    pub value: fn(&R) -> Option<f64>,
}

/// Draws one panel per metric side by side into a PNG (1500×520); `group` and `method` name a row's group
/// (x position) and method (colour and legend), both in order of first appearance.
pub fn grouped_bars<R>(
    path: &Path,
    rows: &[R],
    group: fn(&R) -> &str,
    method: fn(&R) -> &str,
    metrics: &[BarMetric<R>],
) -> Result<(), String> {
    super::register_font();
    let err = super::failed(path);
    let first_seen = |name: fn(&R) -> &str| {
        rows.iter().fold(Vec::new(), |mut v: Vec<&str>, r| {
            if !v.contains(&name(r)) {
                v.push(name(r));
            }
            v
        })
    };
    let pairs = first_seen(group);
    let methods = first_seen(method);
    let colours = [
        RGBColor(40, 110, 200),
        RGBColor(150, 170, 200),
        RGBColor(220, 90, 40),
    ];
    let root = BitMapBackend::new(path, (1500, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let panels = root.split_evenly((1, metrics.len().max(1)));
    let width = 0.8 / methods.len().max(1) as f64;
    for (metric, area) in metrics.iter().zip(panels.iter()) {
        let top = rows
            .iter()
            .filter_map(metric.value)
            .fold(0.0f64, f64::max)
            .max(1.0)
            * 1.15;
        let names = pairs.clone();
        let mut chart = ChartBuilder::on(area)
            .caption(metric.title, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(30)
            .y_label_area_size(55)
            .build_cartesian_2d(0.0..pairs.len() as f64, 0.0..top)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .x_labels(2 * pairs.len() + 1)
            .x_label_formatter(&move |x| {
                let i = x.floor() as usize;
                if (x.fract() - 0.5).abs() < 1e-6 && i < names.len() {
                    names[i].to_string()
                } else {
                    String::new()
                }
            })
            .y_desc(metric.unit)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(|e| err(&e))?;
        for (k, name) in methods.iter().enumerate() {
            let colour = colours[k % colours.len()];
            let bars: Vec<_> = rows
                .iter()
                .filter(|r| method(r) == *name)
                .filter_map(|r| {
                    let g = pairs.iter().position(|p| *p == group(r))? as f64;
                    let x0 = g + 0.1 + k as f64 * width;
                    Some(Rectangle::new(
                        [(x0, 0.0), (x0 + 0.9 * width, (metric.value)(r)?)],
                        colour.filled(),
                    ))
                })
                .collect();
            chart
                .draw_series(bars)
                .map_err(|e| err(&e))?
                .label(*name)
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 12, y + 5)], colour.filled())
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))
}
