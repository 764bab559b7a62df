//! `bench pomdp`'s chart: a point-based solver's lower and upper bounds over CPU time beside SARSOP's.

use plotters::prelude::*;
use std::path::Path;

/// One model's run: SARSOP's reference bounds at 60 s and our (CPU seconds, LB, UB) trace.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundTrace {
    /// The model's file name (the panel's caption).
    pub name: String,
    /// SARSOP's lower bound at 60 s.
    pub sarsop_lb: f64,
    /// SARSOP's upper bound at 60 s.
    pub sarsop_ub: f64,
    /// Our solver's progress: (CPU seconds, lower bound, upper bound).
    pub points: Vec<(f64, f64, f64)>,
}

/// One panel per model (at most six, 2×3): our LB and UB against CPU seconds up to `timeout` (at least 60),
/// SARSOP's 60-second bounds as dashed lines.
pub fn bounds_over_time(path: &Path, traces: &[BoundTrace], timeout: f64) -> Result<(), String> {
    super::register_font();
    let err = super::failed(path);
    let root = BitMapBackend::new(path, (1500, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let panels = root.split_evenly((2, 3));
    for (t, area) in traces.iter().zip(panels.iter()) {
        let (mut lo, mut hi) = (t.sarsop_lb.min(t.sarsop_ub), t.sarsop_lb.max(t.sarsop_ub));
        for &(_, l, u) in &t.points {
            if l.is_finite() {
                lo = lo.min(l);
            }
            if u.is_finite() {
                hi = hi.max(u);
            }
        }
        let pad = 0.05 * (hi - lo).max(1e-6);
        let x_max = timeout.max(60.0);
        let mut chart = ChartBuilder::on(area)
            .caption(&t.name, ("sans-serif", 22))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..x_max, (lo - pad)..(hi + pad))
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc("CPU seconds")
            .y_desc("value at b0")
            .draw()
            .map_err(|e| err(&e))?;
        let ours = |sel: fn(&(f64, f64, f64)) -> f64| -> Vec<(f64, f64)> {
            t.points
                .iter()
                .map(|p| (p.0, sel(p)))
                .filter(|p| p.1.is_finite())
                .collect()
        };
        chart
            .draw_series(LineSeries::new(ours(|p| p.1), BLUE.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label("our lower bound")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
        chart
            .draw_series(LineSeries::new(ours(|p| p.2), RED.stroke_width(2)))
            .map_err(|e| err(&e))?
            .label("our upper bound")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
        for (sel, color) in [(1usize, BLUE), (2, RED)] {
            let pts: Vec<(f64, f64)> = t
                .points
                .iter()
                .map(|p| (p.0, if sel == 1 { p.1 } else { p.2 }))
                .filter(|p| p.1.is_finite())
                .collect();
            chart
                .draw_series(pts.into_iter().map(|p| Circle::new(p, 3, color.filled())))
                .map_err(|e| err(&e))?;
        }
        for (v, color, label) in [
            (t.sarsop_lb, GREEN, "SARSOP LB at 60 s"),
            (t.sarsop_ub, MAGENTA, "SARSOP UB at 60 s"),
        ] {
            let dashes: Vec<(f64, f64)> = (0..60).map(|k| (k as f64 * x_max / 60.0, v)).collect();
            chart
                .draw_series(
                    dashes
                        .chunks(2)
                        .map(|c| PathElement::new(c.to_vec(), color)),
                )
                .map_err(|e| err(&e))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 14))
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
