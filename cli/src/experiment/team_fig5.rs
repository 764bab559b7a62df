//! `objsearch experiment team-fig5`: paper B Fig. 5 on open maps with random robot and target cells:
//! (a) robots × targets combinations on 15×15, (b) prior bias levels, (c) communication success rate from
//! 0 to 1, and (d) the same team on 4×4 … 25×25 maps. Accuracy = fraction of targets localised at each
//! normalised covered distance.

use super::team_common::{self, Baseline, TeamArgs};
use super::vs_common::{self, Series};
use std::path::PathBuf;
use team::Method;
use vsearch::SearchGrid;

/// Flags of `experiment team-fig5`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder for the CSVs, PNGs and the trained baseline.
    #[arg(long, default_value = "results/team-fig5")]
    out: PathBuf,
    /// Side of the open square map of (a), (b) and (c).
    #[arg(long, default_value_t = 15)]
    side: usize,
    /// Robots x targets combinations of (a), e.g. 1x1,2x2.
    #[arg(long, value_delimiter = ',', default_value = "1x1,1x2,2x2,2x3,3x3,4x4")]
    teams: Vec<String>,
    /// Prior bias levels of (b).
    #[arg(long, value_delimiter = ',', default_value = "0,0.1,0.2,0.4,0.8")]
    biases: Vec<f64>,
    /// CSR values of (c).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,0.05,0.1,0.2,0.3,0.5,0.7,1"
    )]
    csrs: Vec<f64>,
    /// Robots of (c): communication matters most when several robots split an unknown map.
    #[arg(long, default_value_t = 3)]
    csr_robots: usize,
    /// Prior bias of (c) (0: no prior knowledge).
    #[arg(long, default_value_t = 0.0)]
    csr_bias: f64,
    /// Robots of (b) and (d).
    #[arg(long, default_value_t = 2)]
    robots: usize,
    /// Targets of (b), (c) and (d) (the paper's (c): "robot teams were asked to locate two targets").
    #[arg(long, default_value_t = 2)]
    targets: usize,
    /// Map sides of (d).
    #[arg(long, value_delimiter = ',', default_value = "4,7,10,15,20,25")]
    sides: Vec<usize>,
    /// Normalised covered distances at which accuracy is recorded.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0.25,0.5,0.75,1,1.25,1.5,2,2.5,3"
    )]
    distances: Vec<f64>,
    #[command(flatten)]
    team: TeamArgs,
}

/// Parses "RxK".
fn parse_team(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--teams: {s:?} is not ROBOTSxTARGETS (e.g. 2x2)");
    let (r, k) = s.split_once('x').ok_or_else(bad)?;
    let r: usize = r.trim().parse().map_err(|_| bad())?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    if r == 0 || k == 0 {
        return Err(bad());
    }
    Ok((r, k))
}

/// Runs the experiment.
pub fn run(args: Args) -> Result<(), String> {
    vs_common::create_out_dir(&args.out)?;
    let teams: Vec<(usize, usize)> = args
        .teams
        .iter()
        .map(|s| parse_team(s))
        .collect::<Result<_, _>>()?;
    let baseline = Baseline::train(&args.team, &args.out)?;
    let world =
        baseline.world(SearchGrid::open(args.side, args.side).map_err(|e| e.to_string())?)?;
    let d = &args.distances;
    let header_d: Vec<String> = d.iter().map(|x| format!("{x}")).collect();
    let print_header = |what: &str| {
        println!(
            "{what:<14} {}",
            header_d
                .iter()
                .map(|h| format!("{h:>6}"))
                .collect::<String>()
        );
    };
    let row = |label: &str, acc: &[f64]| {
        println!(
            "{label:<14} {}",
            acc.iter().map(|a| format!("{a:>6.3}")).collect::<String>()
        );
    };
    let mut csv = Vec::new();
    let seed = args.team.seed;
    let trials = args.team.trials_or(1000);

    // (a) robots x targets.
    println!(
        "Fig. 5(a): {0}x{0}, CSR {1}, bias {2}",
        args.side, args.team.csr, args.team.bias
    );
    print_header("robots x targets");
    let mut series = Vec::new();
    for &(r, k) in &teams {
        let config = args.team.config(Method::Proposed, r, k, d.clone())?;
        let (s, _) =
            team_common::run_point(&world, &config, None, trials, seed, &format!("(a) {r}x{k}"))?;
        let label = format!("{r} robots x {k} targets");
        row(&format!("{r}x{k}"), &s.accuracy);
        push_rows(&mut csv, "a", &format!("{r}x{k}"), d, &s.accuracy);
        series.push(Series {
            label,
            points: d.iter().copied().zip(s.accuracy.iter().copied()).collect(),
        });
    }
    let png_a = args.out.join("fig5a.png");
    vs_common::line_chart(
        &png_a,
        "Fig. 5(a): team sizes (15x15)",
        "normalised covered distance",
        "fraction of targets localised",
        &series,
        false,
    )?;

    // (b) prior bias.
    println!(
        "Fig. 5(b): {} robots, {} targets, bias levels",
        args.robots, args.targets
    );
    print_header("bias");
    let mut series = Vec::new();
    for &b in &args.biases {
        let mut team_args = args.team.clone();
        team_args.bias = b;
        let config = team_args.config(Method::Proposed, args.robots, args.targets, d.clone())?;
        let (s, _) = team_common::run_point(
            &world,
            &config,
            None,
            trials,
            seed,
            &format!("(b) bias {b}"),
        )?;
        row(&format!("{b}"), &s.accuracy);
        push_rows(&mut csv, "b", &format!("bias {b}"), d, &s.accuracy);
        series.push(Series {
            label: format!("bias {b}"),
            points: d.iter().copied().zip(s.accuracy.iter().copied()).collect(),
        });
    }
    let png_b = args.out.join("fig5b.png");
    vs_common::line_chart(
        &png_b,
        "Fig. 5(b): prior bias",
        "normalised covered distance",
        "fraction of targets localised",
        &series,
        false,
    )?;

    // (c) CSR.
    println!(
        "Fig. 5(c): {} robots, {} targets, bias {}, CSR (rows) x distance (columns); CSR 0 = independent robots",
        args.csr_robots, args.targets, args.csr_bias
    );
    print_header("CSR");
    let mut by_csr: Vec<Vec<f64>> = Vec::new();
    for &c in &args.csrs {
        let mut team_args = args.team.clone();
        team_args.csr = c;
        team_args.bias = args.csr_bias;
        let config =
            team_args.config(Method::Proposed, args.csr_robots, args.targets, d.clone())?;
        let (s, _) =
            team_common::run_point(&world, &config, None, trials, seed, &format!("(c) CSR {c}"))?;
        row(&format!("{c}"), &s.accuracy);
        push_rows(&mut csv, "c", &format!("csr {c}"), d, &s.accuracy);
        by_csr.push(s.accuracy);
    }
    let series: Vec<Series> = d
        .iter()
        .enumerate()
        .filter(|(_, &x)| [1.0, 2.0, 3.0].contains(&x))
        .map(|(k, &x)| Series {
            label: format!("distance {x}"),
            points: args
                .csrs
                .iter()
                .copied()
                .zip(by_csr.iter().map(|a| a[k]))
                .collect(),
        })
        .collect();
    let png_c = args.out.join("fig5c.png");
    vs_common::line_chart(
        &png_c,
        "Fig. 5(c): communication success rate (CSR 0 = independent robots)",
        "CSR",
        "fraction of targets localised",
        &series,
        false,
    )?;

    // (d) map sizes.
    println!(
        "Fig. 5(d): {} robots, {} targets, map sides",
        args.robots, args.targets
    );
    print_header("side");
    let mut series = Vec::new();
    for &side in &args.sides {
        let world = baseline.world(SearchGrid::open(side, side).map_err(|e| e.to_string())?)?;
        let config = args
            .team
            .config(Method::Proposed, args.robots, args.targets, d.clone())?;
        let (s, _) = team_common::run_point(
            &world,
            &config,
            None,
            trials,
            seed,
            &format!("(d) {side}x{side}"),
        )?;
        row(&format!("{side}x{side}"), &s.accuracy);
        push_rows(&mut csv, "d", &format!("{side}x{side}"), d, &s.accuracy);
        series.push(Series {
            label: format!("{side}x{side}"),
            points: d.iter().copied().zip(s.accuracy.iter().copied()).collect(),
        });
    }
    let png_d = args.out.join("fig5d.png");
    vs_common::line_chart(
        &png_d,
        "Fig. 5: map sizes",
        "normalised covered distance",
        "fraction of targets localised",
        &series,
        false,
    )?;

    let csv_path = args.out.join("fig5.csv");
    vs_common::write_csv(
        &csv_path,
        &["panel", "setting", "distance", "accuracy"],
        &csv,
    )?;
    println!(
        "wrote {}, {}, {}, {}, {}",
        csv_path.display(),
        png_a.display(),
        png_b.display(),
        png_c.display(),
        png_d.display()
    );
    Ok(())
}

/// Appends one CSV row per distance.
fn push_rows(
    csv: &mut Vec<Vec<String>>,
    panel: &str,
    setting: &str,
    distances: &[f64],
    accuracy: &[f64],
) {
    for (x, a) in distances.iter().zip(accuracy) {
        csv.push(vec![
            panel.into(),
            setting.into(),
            x.to_string(),
            format!("{a:.4}"),
        ]);
    }
}
