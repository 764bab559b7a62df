//! `objsearch experiment team-table1`: paper B Table 1. Two robots localise two targets on an open 15×15
//! map, random robot and target cells per trial, each target's prior biased towards several areas, one of
//! them the true one; Random, Heuristic and Proposed at normalised covered distance 0.5, 1.0, 1.5, 2.0.

use super::{run_point, Baseline, TeamArgs};
use crate::chart::{self, Legend, LineChart, Scale, Series};
use crate::output::{create_out_dir, write_csv};
use std::path::PathBuf;
use team::Method;

/// The paper's Table 1, rows Random, Heuristic, Proposed.
pub const PAPER: [[f64; 4]; 3] = [
    [0.033, 0.171, 0.382, 0.537],
    [0.079, 0.334, 0.549, 0.817],
    [0.153, 0.544, 0.825, 0.957],
];

/// The normalised covered distances of Table 1.
pub const DISTANCES: [f64; 4] = [0.5, 1.0, 1.5, 2.0];

/// Flags of `experiment team-table1`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder for the CSV, PNG and the trained baseline.
    #[arg(long, default_value = "results/team-table1")]
    out: PathBuf,
    /// Side of the open square map.
    #[arg(long, default_value_t = 15)]
    side: usize,
    /// Rows to run, comma-separated (random, heuristic, proposed); the acceptance checks need all three.
    /// Calibrating the simulated world runs `--methods random,heuristic` only (see `team::TEAM_SENSOR`).
    #[arg(long, value_delimiter = ',', default_value = "random,heuristic,proposed", value_parser = parse_method)]
    methods: Vec<Method>,
    #[command(flatten)]
    team: TeamArgs,
}

/// Runs the experiment.
pub fn run(mut args: Args) -> Result<(), String> {
    create_out_dir(&args.out)?;
    args.team.decoys.get_or_insert(team::TABLE1_DECOYS);
    let baseline = Baseline::train(&args.team, &args.out)?;
    let world = baseline.open_world(args.side)?;
    let trials = args.team.trials_or(1000);
    let methods: Vec<Method> = Method::ALL
        .into_iter()
        .filter(|m| args.methods.contains(m))
        .collect();
    let configs = methods
        .iter()
        .map(|&method| args.team.config(method, 2, 2, DISTANCES.to_vec()))
        .collect::<Result<Vec<_>, _>>()?;
    let mut rows = Vec::new();
    let mut series = Vec::new();
    let mut ours = Vec::new();
    let mut wrong = Vec::new();
    println!(
        "Table 1: 2 robots, 2 targets, {0}x{0}, CSR {1}, {2} trials per row; accuracy = fraction of targets localised",
        args.side, args.team.csr, trials
    );
    println!(
        "{:<10} {:>8} {:>15} {:>15} {:>15} {:>15}",
        "algorithm", "secs", "0.5", "1.0", "1.5", "2.0"
    );
    for (&method, config) in methods.iter().zip(&configs) {
        let (summary, secs) =
            run_point(&world, config, None, trials, args.team.seed, method.name())?;
        let paper = paper_row(method);
        let cells: Vec<String> = summary
            .accuracy
            .iter()
            .zip(paper)
            .map(|(a, p)| format!("{a:.3} ({p:.3})"))
            .collect();
        println!(
            "{:<10} {:>8.1} {:>15} {:>15} {:>15} {:>15}",
            method.name(),
            secs,
            cells[0],
            cells[1],
            cells[2],
            cells[3]
        );
        for (k, (&d, &a)) in DISTANCES.iter().zip(&summary.accuracy).enumerate() {
            rows.push(vec![
                method.name().to_string(),
                d.to_string(),
                format!("{a:.4}"),
                paper[k].to_string(),
            ]);
        }
        ours.push(summary.accuracy.clone());
        wrong.push(format!("{} {:.3}", method.name(), summary.wrong));
        series.push(Series {
            label: format!("{} (ours)", method.name()),
            points: DISTANCES
                .iter()
                .copied()
                .zip(summary.accuracy.iter().copied())
                .collect(),
        });
        series.push(Series {
            label: format!("{} (paper)", method.name()),
            points: DISTANCES.iter().copied().zip(paper).collect(),
        });
    }
    println!("(in parentheses: the paper's numbers)");
    println!(
        "targets first discovered at a wrong cell (by 2.0): {}",
        wrong.join(", ")
    );
    if ours.len() == Method::ALL.len() {
        for line in acceptance(&ours) {
            println!("{line}");
        }
    } else {
        let fit = fit_to_paper(&methods, &ours);
        println!("sum of squared gaps to the paper over the rows run: {fit:.4}");
    }
    let csv = args.out.join("table1.csv");
    write_csv(&csv, &["algorithm", "distance", "accuracy", "paper"], &rows)?;
    let png = args.out.join("table1.png");
    chart::line_chart(
        &png,
        &LineChart {
            title: "Table 1: 2 robots, 2 targets, 15x15",
            x_label: "normalised covered distance",
            y_label: "fraction of targets localised",
            scale: Scale::Linear,
            legend: Legend::LowerRight,
        },
        &series,
    )?;
    println!("wrote {} and {}", csv.display(), png.display());
    Ok(())
}

/// The paper's Table 1 row of `method`.
fn paper_row(method: Method) -> [f64; 4] {
    let m = Method::ALL.iter().position(|&a| a == method);
    PAPER[m.expect("Method::ALL holds every method")]
}

/// Parses a Table 1 row name (case-insensitive).
fn parse_method(name: &str) -> Result<Method, String> {
    Method::ALL
        .into_iter()
        .find(|m| m.name().eq_ignore_ascii_case(name))
        .ok_or_else(|| format!("unknown method '{name}' (random, heuristic, proposed)"))
}

/// Σ (ours − paper)² over every distance of the rows `methods` (our accuracies `ours`, in that order):
/// the calibration's goodness of fit.
fn fit_to_paper(methods: &[Method], ours: &[Vec<f64>]) -> f64 {
    methods
        .iter()
        .zip(ours)
        .map(|(&method, row)| {
            row.iter()
                .zip(paper_row(method))
                .map(|(a, p)| (a - p).powi(2))
                .sum::<f64>()
        })
        .sum()
}

/// The acceptance lines for Table 1, from our rows `ours` (Random, Heuristic, Proposed): Proposed
/// at least the paper's and our Heuristic at every distance; Random and Heuristic within ±0.1 of the paper's.
fn acceptance(ours: &[Vec<f64>]) -> Vec<String> {
    let verdict = |ok: bool| if ok { "pass" } else { "FAIL" };
    let proposed = &ours[2];
    let mut lines = vec![
        format!(
            "check: Proposed >= paper at every distance: {}",
            verdict(proposed.iter().zip(PAPER[2]).all(|(a, p)| *a >= p))
        ),
        format!(
            "check: Proposed >= our Heuristic at every distance: {}",
            verdict(proposed.iter().zip(&ours[1]).all(|(a, h)| a >= h))
        ),
    ];
    for (m, method) in [Method::Random, Method::Heuristic].into_iter().enumerate() {
        let worst = ours[m]
            .iter()
            .zip(PAPER[m])
            .map(|(a, p)| (a - p).abs())
            .fold(0.0, f64::max);
        lines.push(format!(
            "check: {} within ±0.1 of the paper at every distance: {} (largest gap {worst:.3})",
            method.name(),
            verdict(worst <= 0.1)
        ));
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acceptance_passes_the_papers_rows_and_names_a_gap() {
        let paper: Vec<Vec<f64>> = PAPER.iter().map(|r| r.to_vec()).collect();
        assert!(acceptance(&paper).iter().all(|l| l.contains("pass")));
        let mut ours = paper.clone();
        ours[0][3] -= 0.25;
        ours[2][0] -= 0.01;
        let lines = acceptance(&ours);
        assert!(
            lines[0].contains("FAIL") && lines[1].contains("pass"),
            "{lines:?}"
        );
        assert!(
            lines[2].contains("FAIL") && lines[2].contains("0.250"),
            "{lines:?}"
        );
        assert!(lines[3].contains("pass"), "{lines:?}");
    }

    #[test]
    fn methods_parse_by_name_and_the_fit_sums_squared_gaps() {
        assert_eq!(parse_method("Random").unwrap(), Method::Random);
        assert_eq!(parse_method("proposed").unwrap(), Method::Proposed);
        assert!(parse_method("greedy").unwrap_err().contains("greedy"));
        let mut random = PAPER[0].to_vec();
        assert_eq!(fit_to_paper(&[Method::Random], &[random.clone()]), 0.0);
        random[1] += 0.1;
        random[3] -= 0.2;
        let fit = fit_to_paper(&[Method::Random], &[random]);
        assert!((fit - 0.05).abs() < 1e-12, "{fit}");
        let heuristic = PAPER[1].to_vec();
        assert_eq!(fit_to_paper(&[Method::Heuristic], &[heuristic]), 0.0);
    }
}
