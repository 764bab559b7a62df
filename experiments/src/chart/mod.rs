//! Every chart the experiments and benchmarks draw, in one place: the bundled font, one [`Series`] type, one
//! line chart (linear or logarithmic y), and the few special drawings (belief evolution, cell maps, solver
//! bounds, grouped bars). Every function writes a PNG and returns the error message naming the file.

mod bars;
mod belief;
mod bounds;
mod cells;

pub use bars::{grouped_bars, BarMetric};
pub use belief::belief_evolution;
pub use bounds::{bounds_over_time, BoundTrace};
pub use cells::{grid_with_paths, visit_heat_map, CellPaths};

use plotters::coord::ranged1d::ValueFormatter;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;

/// One curve of a line chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label.
    pub label: String,
    /// (x, y) points, in x order.
    pub points: Vec<(f64, f64)>,
}

/// Where a line chart's legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Legend {
    /// The upper left corner.
    UpperLeft,
    /// The upper right corner.
    UpperRight,
    /// The lower right corner.
    LowerRight,
}

/// The y axis of a line chart.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Linear, padded by 8 % of the data's range (never below 0).
    Linear,
    /// Logarithmic from half the smallest positive value to twice the largest; points at y ≤ 0 are left out.
    Log,
}

/// The texts and layout of a line chart.
#[derive(Clone, Copy, Debug)]
pub struct LineChart<'a> {
    /// Caption above the chart.
    pub title: &'a str,
    /// Label of the x axis.
    pub x_label: &'a str,
    /// Label of the y axis.
    pub y_label: &'a str,
    /// The y axis.
    pub scale: Scale,
    /// Where the legend goes.
    pub legend: Legend,
}

/// The colours of successive series.
const PALETTE: [RGBColor; 6] = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];

/// Registers the bundled DejaVu Sans (experiments/assets, Bitstream Vera licence) as plotters'
/// "sans-serif", once; every chart calls it before drawing text.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let bytes: &'static [u8] = include_bytes!("../../assets/DejaVuSans.ttf");
        if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_err() {
            eprintln!("warning: the bundled font could not be loaded; plots will have no text");
        }
    });
}

/// The error message of a drawing error on the PNG `path`.
fn failed(path: &Path) -> impl Fn(&dyn std::fmt::Display) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

/// Draws `series` as lines with markers into a PNG at `path` (900×600).
pub fn line_chart(path: &Path, chart: &LineChart, series: &[Series]) -> Result<(), String> {
    register_font();
    let err = failed(path);
    let visible = |p: &(f64, f64)| chart.scale == Scale::Linear || p.1 > 0.0;
    let points = || {
        series
            .iter()
            .flat_map(|s| s.points.iter())
            .filter(|p| visible(p))
    };
    let (x0, x1) = points().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (y0, y1) = points().fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(chart.title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(70);
    match chart.scale {
        Scale::Linear => {
            let pad = ((y1 - y0) * 0.08).max(1e-3);
            let mut c = builder
                .build_cartesian_2d(x0..x1, (y0 - pad).max(0.0)..y1 + pad)
                .map_err(|e| err(&e))?;
            draw_lines(&mut c, chart, series, &visible).map_err(|e| err(&e))?;
        }
        Scale::Log => {
            let (y0, y1) = (y0.max(1e-6) / 2.0, y1 * 2.0);
            let mut c = builder
                .build_cartesian_2d(x0 - 0.2..x1 + 0.2, (y0..y1).log_scale())
                .map_err(|e| err(&e))?;
            draw_lines(&mut c, chart, series, &visible).map_err(|e| err(&e))?;
        }
    }
    root.present().map_err(|e| err(&e))
}

/// The mesh, one line with markers per series and the legend, on a built chart of either y scale.
fn draw_lines<'a, Y>(
    c: &mut ChartContext<
        'a,
        BitMapBackend<'a>,
        Cartesian2d<plotters::coord::types::RangedCoordf64, Y>,
    >,
    chart: &LineChart,
    series: &[Series],
    visible: &dyn Fn(&(f64, f64)) -> bool,
) -> Result<(), DrawingAreaErrorKind<<BitMapBackend<'a> as DrawingBackend>::ErrorType>>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    c.configure_mesh()
        .x_desc(chart.x_label)
        .y_desc(chart.y_label)
        .label_style(("sans-serif", 16))
        .draw()?;
    for (i, s) in series.iter().enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let points: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| visible(p)).collect();
        c.draw_series(LineSeries::new(
            points.iter().copied(),
            colour.stroke_width(2),
        ))?
        .label(s.label.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        c.draw_series(points.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .position(match chart.legend {
            Legend::UpperLeft => SeriesLabelPosition::UpperLeft,
            Legend::UpperRight => SeriesLabelPosition::UpperRight,
            Legend::LowerRight => SeriesLabelPosition::LowerRight,
        })
        .draw()
}
