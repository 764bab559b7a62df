//! `objsearch bench pomdp`: per model, the time our solver needs to reach SARSOP's 60-second lower bound,
//! next to SARSOP's 60 s (reference values measured with `pomdpsol --timeout 60`, from the data README).

use crate::chart::{self, BoundTrace};
use std::path::{Path, PathBuf};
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
        let model = load_model(&path)?;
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
        traces.push(BoundTrace {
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
        chart::bounds_over_time(&p, &traces, args.timeout)?;
        eprintln!("plot written to {}", p.display());
    }
    Ok(())
}

/// Loads a POMDP model, choosing the format by the file extension (.pomdpx: factored XML, else Cassandra's
/// .pomdp format).
pub fn load_model(path: &Path) -> Result<pomdp::Pomdp, String> {
    if path.extension().is_some_and(|e| e == "pomdpx") {
        pomdp::pomdpx::read(path).map_err(|e| e.to_string())
    } else {
        pomdp::cassandra::read(path).map_err(|e| e.to_string())
    }
}
