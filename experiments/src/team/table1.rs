//! `objsearch experiment team-table1`: paper B Table 1. Two robots localise two targets on an open 15×15
//! map, random robot and target cells per trial, each target's prior biased towards several areas, one of
//! them the true one; Random, Heuristic, the paper's Proposed and, as a separate row, Proposed + extensions
//! at normalised covered distance 0.5, 1.0, 1.5, 2.0, in one of the worlds of docs/models.md §5
//! (`--world`), with 95 % intervals, paired tests of the paper's ordering and an ablation of Proposed.

use super::{parse_method, run_point, Baseline, TeamArgs};
use crate::chart::{self, Legend, LineChart, Scale, Series};
use crate::output::{create_out_dir, write_csv};
use std::path::PathBuf;
use team::{Ablation, Method, Sharing, TeamConfig, World};
use vsearch::stats::{mean_ci95, paired, MeanCi};
use vsearch::Kernel;

/// The paper's Table 1, rows Random, Heuristic, Proposed.
pub const PAPER: [[f64; 4]; 3] = [
    [0.033, 0.171, 0.382, 0.537],
    [0.079, 0.334, 0.549, 0.817],
    [0.153, 0.544, 0.825, 0.957],
];

/// The normalised covered distances of Table 1.
pub const DISTANCES: [f64; 4] = [0.5, 1.0, 1.5, 2.0];

/// Level of the paired one-sided tests of Table 1's ordering.
const ALPHA: f64 = 0.05;

/// Flags of `experiment team-table1`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder for the CSV, PNG and the trained baseline.
    #[arg(long, default_value = "results/team-table1")]
    out: PathBuf,
    /// Side of the open square map.
    #[arg(long, default_value_t = 15)]
    side: usize,
    /// Rows to run, comma-separated (random, heuristic, proposed, extensions); the ordering check needs the
    /// first three.
    #[arg(long, value_delimiter = ',', default_value = "random,heuristic,proposed,extensions", value_parser = parse_method)]
    methods: Vec<Method>,
    /// Seeds of the trials, comma-separated: each runs --trials trials, pooled into one table (trial t of
    /// every row has the same scenario, so rows pair up). The reported tables use seeds 1-3; our own
    /// parameters were chosen on seeds 100-199. The baseline policy is trained with --seed.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    seeds: Vec<u64>,
    /// Leave out the ablation of Proposed (no hot spots, no merge, CSR 1, no second look in place).
    #[arg(long)]
    no_ablation: bool,
    #[command(flatten)]
    team: TeamArgs,
}

/// One row of the table: per trial (pooled over the seeds), the fraction of targets localised at each
/// distance.
struct Row {
    name: String,
    localised: Vec<Vec<f64>>,
    wrong: f64,
    policy_calls: usize,
}

impl Row {
    /// The per-trial values at distance index `k`.
    fn at(&self, k: usize) -> Vec<f64> {
        self.localised.iter().map(|t| t[k]).collect()
    }

    /// Mean and 95 % interval at each distance.
    fn accuracy(&self) -> Vec<MeanCi> {
        (0..DISTANCES.len())
            .map(|k| mean_ci95(&self.at(k)))
            .collect()
    }
}

/// Runs the experiment.
pub fn run(mut args: Args) -> Result<(), String> {
    create_out_dir(&args.out)?;
    args.team.decoys.get_or_insert(team::TABLE1_DECOYS);
    if args.seeds.is_empty() {
        return Err("--seeds: give at least one seed".into());
    }
    let baseline = Baseline::train(&args.team, &args.out)?;
    let world = baseline.open_world(args.side)?;
    let kernel = Kernel::extract(
        &baseline.policy,
        args.team.kernel.min(args.team.baseline_side),
        true,
    )
    .map_err(|e| e.to_string())?;
    let k = kernel.weights();
    let (lo, hi) = k
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &w| (l.min(w), h.max(w)));
    println!(
        "kernel ({0}x{0}, from the {1}x{1} baseline): largest / smallest weight {2:.2}, centre / mean {3:.2}",
        kernel.size(),
        args.team.baseline_side,
        hi / lo,
        k[k.len() / 2] * k.len() as f64 / k.iter().sum::<f64>()
    );
    let trials = args.team.trials_or(1000);
    let methods: Vec<Method> = Method::WITH_EXTENSIONS
        .into_iter()
        .filter(|m| args.methods.contains(m))
        .collect();
    let model = &world.model;
    println!(
        "Table 1: 2 robots, 2 targets, {0}x{0}, CSR {1}, world {2} (range {3}, sigma {4}, eta {5}, location \
         spread {6} + {7} x range), an analysis every {8} cell(s) and at each goal, {9} cells per analysis; \
         {10} trials x seeds {11:?}; accuracy = fraction of targets localised, mean ± 95 % interval",
        args.side,
        args.team.csr,
        args.team.sensor.world.name(),
        model.range,
        model.sigma,
        model.eta,
        model.locate_sigma,
        model.locate_growth,
        args.team.look_interval,
        args.team.analysis_cost,
        trials,
        args.seeds
    );
    let mut rows = Vec::new();
    for &method in &methods {
        let config = args.team.config(method, 2, 2, DISTANCES.to_vec())?;
        rows.push(run_row(
            &world,
            &config,
            method.name(),
            trials,
            &args.seeds,
        )?);
    }
    print_table(&rows, &methods);
    let mut csv_rows = Vec::new();
    let mut series = Vec::new();
    for (row, &method) in rows.iter().zip(&methods) {
        let paper = paper_row(method);
        let acc = row.accuracy();
        for (k, a) in acc.iter().enumerate() {
            csv_rows.push(vec![
                row.name.clone(),
                DISTANCES[k].to_string(),
                format!("{:.4}", a.mean),
                format!("{:.4}", a.half_width),
                paper.map_or(String::new(), |p| p[k].to_string()),
            ]);
        }
        series.push(Series {
            label: format!("{} (ours)", row.name),
            points: DISTANCES
                .iter()
                .copied()
                .zip(acc.iter().map(|a| a.mean))
                .collect(),
        });
        if let Some(p) = paper {
            series.push(Series {
                label: format!("{} (paper)", row.name),
                points: DISTANCES.iter().copied().zip(p).collect(),
            });
        }
    }
    let find = |m: Method| methods.iter().position(|&x| x == m).map(|i| &rows[i]);
    let ordering = match (
        find(Method::Random),
        find(Method::Heuristic),
        find(Method::Proposed),
    ) {
        (Some(r), Some(h), Some(p)) => {
            let check = ordering_check(r, h, p);
            for line in &check.lines {
                println!("{line}");
            }
            Some(check)
        }
        _ => None,
    };
    if let (Some(h), Some(e)) = (find(Method::Heuristic), find(Method::ProposedExtensions)) {
        println!("(not a check of the paper) {}", compare(e, h));
    }
    if let (Some(p), false) = (find(Method::Proposed), args.no_ablation) {
        let ablations = run_ablations(&world, &args, trials)?;
        println!("Ablation of Proposed (difference to Proposed, paired, mean ± 95 % interval):");
        for a in &ablations {
            println!("  {}", compare(a, p));
            for (k, c) in a.accuracy().iter().enumerate() {
                csv_rows.push(vec![
                    a.name.clone(),
                    DISTANCES[k].to_string(),
                    format!("{:.4}", c.mean),
                    format!("{:.4}", c.half_width),
                    String::new(),
                ]);
            }
        }
        if let Some(check) = ordering.as_ref().filter(|c| !c.proposed_beats_heuristic) {
            println!("{}", explain(p, &ablations, &check.lost_at));
        }
    }
    let csv = args.out.join("table1.csv");
    write_csv(
        &csv,
        &["row", "distance", "accuracy", "ci95", "paper"],
        &csv_rows,
    )?;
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

/// Runs `config` for `trials` trials on each of `seeds`, pooling the per-trial outcomes.
fn run_row(
    world: &World,
    config: &TeamConfig,
    name: &str,
    trials: usize,
    seeds: &[u64],
) -> Result<Row, String> {
    let mut row = Row {
        name: name.to_string(),
        localised: Vec::new(),
        wrong: 0.0,
        policy_calls: 0,
    };
    for &seed in seeds {
        let (summary, _) = run_point(world, config, None, trials, seed, name)?;
        row.localised.extend(summary.localised);
        row.wrong += summary.wrong / seeds.len() as f64;
        row.policy_calls += summary.policy_calls;
    }
    Ok(row)
}

/// The ablations of Proposed: one component left out at a time.
fn run_ablations(world: &World, args: &Args, trials: usize) -> Result<Vec<Row>, String> {
    let base = args
        .team
        .config(Method::Proposed, 2, 2, DISTANCES.to_vec())?;
    let variants = [
        (
            "no hot spots",
            TeamConfig {
                ablation: Ablation::NoHotSpots,
                ..base.clone()
            },
        ),
        (
            "no merge (flags only)",
            TeamConfig {
                sharing: Sharing::FlagsOnly,
                ..base.clone()
            },
        ),
        (
            "CSR 1",
            TeamConfig {
                csr: 1.0,
                ..base.clone()
            },
        ),
        (
            "no second look in place",
            TeamConfig {
                ablation: Ablation::NoSecondLook,
                ..base.clone()
            },
        ),
    ];
    variants
        .iter()
        .map(|(name, config)| {
            run_row(
                world,
                config,
                &format!("Proposed, {name}"),
                trials,
                &args.seeds,
            )
        })
        .collect()
}

/// Prints the rows with their intervals beside the paper's numbers.
fn print_table(rows: &[Row], methods: &[Method]) {
    println!(
        "{:<24} {:>21} {:>21} {:>21} {:>21}",
        "algorithm", "0.5", "1.0", "1.5", "2.0"
    );
    for (row, &method) in rows.iter().zip(methods) {
        let paper = paper_row(method);
        let cells: Vec<String> = row
            .accuracy()
            .iter()
            .enumerate()
            .map(|(k, a)| {
                let p = paper.map_or("  -  ".to_string(), |p| format!("{:.3}", p[k]));
                format!("{:.3} ±{:.3} ({p})", a.mean, a.half_width)
            })
            .collect();
        println!(
            "{:<24} {:>21} {:>21} {:>21} {:>21}",
            row.name, cells[0], cells[1], cells[2], cells[3]
        );
    }
    println!("(in parentheses: the paper's numbers; the extensions row has none)");
    let wrong: Vec<String> = rows
        .iter()
        .map(|r| format!("{} {:.3}", r.name, r.wrong))
        .collect();
    println!(
        "targets first discovered at a wrong cell (by 2.0): {}",
        wrong.join(", ")
    );
    let calls: Vec<String> = rows
        .iter()
        .map(|r| format!("{} {}", r.name, r.policy_calls))
        .collect();
    println!("calls of the convolutional policy: {}", calls.join(", "));
}

/// The result of Table 1's check.
struct OrderingCheck {
    lines: Vec<String>,
    proposed_beats_heuristic: bool,
    lost_at: Vec<usize>,
}

/// "Proposed > Heuristic > Random at each distance (paired test, p < 0.05)": one-sided paired tests on the
/// same trials at every distance.
fn ordering_check(random: &Row, heuristic: &Row, proposed: &Row) -> OrderingCheck {
    let verdict = |ok: bool| if ok { "pass" } else { "FAIL" };
    let mut lines = Vec::new();
    let mut all = true;
    let mut lost_at = Vec::new();
    for (k, d) in DISTANCES.iter().enumerate() {
        let ph = paired(&proposed.at(k), &heuristic.at(k));
        let hr = paired(&heuristic.at(k), &random.at(k));
        let ok_ph = ph.p_greater < ALPHA;
        let ok_hr = hr.p_greater < ALPHA;
        if !ok_ph {
            lost_at.push(k);
        }
        all &= ok_ph && ok_hr;
        lines.push(format!(
            "  distance {d}: Proposed - Heuristic {:+.3} ±{:.3} (p = {:.3}), Heuristic - Random {:+.3} ±{:.3} (p = {:.3})",
            ph.difference.mean, ph.difference.half_width, ph.p_greater,
            hr.difference.mean, hr.difference.half_width, hr.p_greater
        ));
    }
    lines.insert(
        0,
        format!(
            "check: Proposed > Heuristic > Random at each distance (paired one-sided test, p < {ALPHA}): {}",
            verdict(all)
        ),
    );
    OrderingCheck {
        lines,
        proposed_beats_heuristic: lost_at.is_empty(),
        lost_at,
    }
}

/// `a` against `b` at every distance: the paired difference with its 95 % interval.
fn compare(a: &Row, b: &Row) -> String {
    let cells: Vec<String> = (0..DISTANCES.len())
        .map(|k| {
            let t = paired(&a.at(k), &b.at(k));
            format!(
                "{}: {:.3} ({:+.3} ±{:.3})",
                DISTANCES[k],
                mean_ci95(&a.at(k)).mean,
                t.difference.mean,
                t.difference.half_width
            )
        })
        .collect();
    format!("{} vs {}: {}", a.name, b.name, cells.join(", "))
}

/// The note when Proposed does not beat Heuristic: which ablation changes Proposed most at the distances
/// where it lost, and whether that change is significant (its paired 95 % interval excludes 0); when none
/// is, the shortfall lies in what every variant shares, the convolutional policy's action weights.
fn explain(proposed: &Row, ablations: &[Row], lost_at: &[usize]) -> String {
    let at: Vec<String> = lost_at.iter().map(|&k| DISTANCES[k].to_string()).collect();
    // The mean over the lost distances of the paired gain, and the smallest lower end of its interval.
    let gain = |a: &Row| -> (f64, f64) {
        let t: Vec<_> = lost_at
            .iter()
            .map(|&k| paired(&a.at(k), &proposed.at(k)).difference)
            .collect();
        let n = t.len().max(1) as f64;
        let mean = t.iter().map(|d| d.mean).sum::<f64>() / n;
        let low = t
            .iter()
            .map(|d| d.mean - d.half_width)
            .fold(f64::INFINITY, f64::min);
        (mean, low)
    };
    let best = ablations
        .iter()
        .max_by(|a, b| gain(a).0.total_cmp(&gain(b).0));
    match best {
        Some(b) if gain(b).1 > 0.0 => format!(
            "note: Proposed does not beat Heuristic at distance {}; of the ablations, \"{}\" helps most \
             ({:+.3} on average, significant at every such distance): the component it changes explains the \
             shortfall.",
            at.join(", "),
            b.name,
            gain(b).0
        ),
        Some(b) => format!(
            "note: Proposed does not beat Heuristic at distance {}; no ablation helps significantly (the best, \
             \"{}\", {:+.3} on average): the shortfall lies in what every variant shares, the goals the \
             convolutional policy's action weights give (see the kernel's contrast above).",
            at.join(", "),
            b.name,
            gain(b).0
        ),
        None => format!("note: Proposed does not beat Heuristic at distance {}", at.join(", ")),
    }
}

/// The paper's Table 1 row of `method` (none for the extensions row).
fn paper_row(method: Method) -> Option<[f64; 4]> {
    Method::ALL
        .iter()
        .position(|&a| a == method)
        .map(|m| PAPER[m])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, values: &[[f64; 4]]) -> Row {
        Row {
            name: name.into(),
            localised: values.iter().map(|v| v.to_vec()).collect(),
            wrong: 0.0,
            policy_calls: 0,
        }
    }

    #[test]
    fn the_ordering_check_needs_every_paired_difference_significant() {
        // 60 trials: Random localises nothing, Heuristic half the targets in half the trials, Proposed all.
        let r = row("Random", &[[0.0; 4]; 60]);
        let h: Vec<[f64; 4]> = (0..60)
            .map(|t| [if t % 2 == 0 { 0.5 } else { 0.0 }; 4])
            .collect();
        let h = row("Heuristic", &h);
        let p = row("Proposed", &[[1.0; 4]; 60]);
        let check = ordering_check(&r, &h, &p);
        assert!(check.lines[0].ends_with("pass"), "{:?}", check.lines);
        assert!(check.proposed_beats_heuristic);
        // Proposed equal to Heuristic at every distance: the check fails and names every distance.
        let check = ordering_check(&r, &h, &h);
        assert!(check.lines[0].ends_with("FAIL"), "{:?}", check.lines);
        assert_eq!(check.lost_at, vec![0, 1, 2, 3]);
        // The note names the ablation that gains most where Proposed lost.
        let worse = row("Proposed, a", &[[0.0; 4]; 60]);
        let better = row("Proposed, b", &[[1.0; 4]; 60]);
        let note = explain(&h, &[worse, better], &check.lost_at);
        assert!(note.contains("\"Proposed, b\" helps"), "{note}");
        let note = explain(&h, &[row("Proposed, c", &[[0.0; 4]; 60])], &check.lost_at);
        assert!(note.contains("no ablation helps significantly"), "{note}");
    }

    #[test]
    fn methods_parse_by_name_and_only_the_papers_rows_have_paper_numbers() {
        assert_eq!(parse_method("Random").unwrap(), Method::Random);
        assert_eq!(parse_method("proposed").unwrap(), Method::Proposed);
        assert_eq!(
            parse_method("extensions").unwrap(),
            Method::ProposedExtensions
        );
        assert!(parse_method("greedy").unwrap_err().contains("greedy"));
        assert_eq!(paper_row(Method::Heuristic), Some(PAPER[1]));
        assert_eq!(paper_row(Method::ProposedExtensions), None);
    }
}
