//! `objsearch bench pomdp`: per model, the time our solver needs to reach SARSOP's 60-second lower bound,
//! next to SARSOP's 60 s (reference values measured with `pomdpsol --timeout 60`, from the data README).

use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Options of the POMDP benchmark.
#[derive(clap::Args)]
pub struct Args {
    /// Folder holding the benchmark models (GPL data, not shipped with objsearch).
    #[arg(long, default_value = "../shared/data/pomdp")]
    data: PathBuf,
    /// Time limit per model in CPU seconds (the solver is single-threaded: one core).
    #[arg(long, default_value_t = 60.0)]
    timeout: f64,
    /// Only run the models whose file name contains this.
    #[arg(long)]
    only: Option<String>,
    /// Also write the results as CSV here.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also plot LB/UB against CPU time per model (with SARSOP's 60 s bounds) into this PNG.
    #[arg(long)]
    png: Option<PathBuf>,
}

/// One model's run: reference bounds and the (CPU seconds, LB, UB) trace.
struct Trace {
    name: String,
    sarsop_lb: f64,
    sarsop_ub: f64,
    points: Vec<(f64, f64, f64)>,
}

/// (file, SARSOP's lower bound at 60 s, SARSOP's upper bound at 60 s).
const REFERENCE: [(&str, f64, f64); 5] = [
    ("Tiger.pomdp", 19.3711, 19.3721),
    ("Hallway.pomdp", 0.9937, 1.2064),
    ("Hallway2.pomdp", 0.3588, 0.9042),
    ("TagAvoid.pomdp", -6.201, -1.937),
    ("RockSample_7_8.pomdpx", 21.142, 24.513),
];

/// Runs the benchmark (single-threaded solver, so it uses one core).
pub fn run(args: Args) -> Result<(), String> {
    if !args.data.is_dir() {
        return Err(format!(
            "{}: benchmark models not found (they are GPL data kept outside the repository; pass --data DIR)",
            args.data.display()
        ));
    }
    println!(
        "{:<24} {:>12} {:>10} {:>14} {:>12} {:>12} {:>9}",
        "model", "SARSOP LB", "SARSOP s", "ours: s to LB", "ours LB", "ours UB", "#alpha"
    );
    let mut traces = Vec::new();
    let mut csv = String::from("model,sarsop_lb_60s,sarsop_ub_60s,sarsop_seconds,our_seconds_to_sarsop_lb,our_lb,our_ub,our_alpha\n");
    for (file, lb, ub) in REFERENCE {
        if args
            .only
            .as_ref()
            .is_some_and(|o| !file.contains(o.as_str()))
        {
            continue;
        }
        let path = args.data.join(file);
        if !path.exists() {
            eprintln!("{}: missing, skipped", path.display());
            continue;
        }
        let t0 = Instant::now();
        let model = crate::pomdp::load_model(&path)?;
        let load = t0.elapsed().as_secs_f64();
        let opts = pomdp::SolverOptions {
            timeout: Duration::from_secs_f64(args.timeout),
            target_gap: 1e-6,
            target_lower: Some(lb),
            ..Default::default()
        };
        let mut points = Vec::new();
        let sol = pomdp::solve(&model, &opts, &mut |p| {
            eprintln!("{file}: {p}");
            points.push((p.elapsed, p.lower, p.upper));
        });
        traces.push(Trace {
            name: file.to_string(),
            sarsop_lb: lb,
            sarsop_ub: ub,
            points,
        });
        let reached = sol
            .reached_target_at
            .map_or(format!(">{:.0} (not reached)", args.timeout), |t| {
                format!("{t:.3}")
            });
        println!(
            "{:<24} {:>12.4} {:>10} {:>14} {:>12.4} {:>12.4} {:>9}",
            file, lb, "60", reached, sol.progress.lower, sol.progress.upper, sol.progress.n_alpha
        );
        eprintln!("{file}: model loaded in {load:.2}s (not counted)");
        csv.push_str(&format!(
            "{file},{lb},{ub},60,{},{},{},{}\n",
            sol.reached_target_at
                .map_or(String::new(), |t| format!("{t:.3}")),
            sol.progress.lower,
            sol.progress.upper,
            sol.progress.n_alpha
        ));
    }
    if let Some(p) = args.csv {
        std::fs::write(&p, csv).map_err(|e| format!("{}: {e}", p.display()))?;
    }
    if let Some(p) = args.png {
        plot(&p, &traces, args.timeout)?;
        eprintln!("plot written to {}", p.display());
    }
    Ok(())
}

/// The font plotters draws text with: DejaVu Sans from the system (Debian package fonts-dejavu-core).
const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// One panel per model: our LB and UB against CPU seconds, SARSOP's 60-second bounds as dashed lines.
fn plot(path: &std::path::Path, traces: &[Trace], timeout: f64) -> Result<(), String> {
    use plotters::prelude::*;
    let bytes =
        std::fs::read(FONT).map_err(|e| format!("{FONT}: {e} (needed to draw the plot's text)"))?;
    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
    plotters::style::register_font("sans-serif", FontStyle::Normal, bytes)
        .map_err(|_| format!("{FONT}: not a usable font"))?;
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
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
