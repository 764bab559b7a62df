//! `objsearch experiment team-fig5`: paper B Fig. 5 on open maps with random robot and target cells:
//! (a) robots × targets combinations on 15×15, (b) prior bias levels, (c) communication success rate from
//! 0 to 1 (on 25×25, `--csr-side`), and (d) the same team on 4×4 … 25×25 maps. Accuracy = fraction of
//! targets localised at each normalised covered distance.

use super::{run_point, Baseline, TeamArgs};
use crate::chart::{self, Legend, LineChart, Scale, Series};
use crate::output::{create_out_dir, write_csv};
use std::path::{Path, PathBuf};
use team::{Method, Sharing, TeamConfig, World};

/// Flags of `experiment team-fig5`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Output folder for the CSVs, PNGs and the trained baseline.
    #[arg(long, default_value = "results/team-fig5")]
    out: PathBuf,
    /// Side of the open square map of (a) and (b).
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
    /// Side of the open square map of (c). The calibrated sensor (`team::TEAM_SENSOR`, range 8) sees most of
    /// a 15×15 map from anywhere, so there each of 3 robots localises both targets alone and the CSR shows
    /// only early on; on 25×25 the robots need each other's beliefs.
    #[arg(long, default_value_t = 25)]
    csr_side: usize,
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
    /// Panels to run, comma-separated (a, b, c, d).
    #[arg(long, value_delimiter = ',', default_value = "a,b,c,d", value_parser = ["a", "b", "c", "d"])]
    panels: Vec<String>,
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

/// One setting of a panel: its label, the world it runs in and the team configuration.
struct Setting<'w> {
    label: String,
    world: &'w World,
    config: TeamConfig,
}

impl<'w> Setting<'w> {
    /// The Proposed method with `team`'s settings, `robots` robots and `targets` targets on `world`.
    fn proposed(
        label: String,
        world: &'w World,
        team: &TeamArgs,
        (robots, targets): (usize, usize),
        distances: &[f64],
    ) -> Result<Self, String> {
        Ok(Setting {
            label,
            world,
            config: team.config(Method::Proposed, robots, targets, distances.to_vec())?,
        })
    }
}

/// What every panel shares: the distances, trials and seed, and the CSV rows of all panels.
struct Panels<'a> {
    distances: &'a [f64],
    trials: usize,
    seed: u64,
    csv: Vec<Vec<String>>,
}

impl Panels<'_> {
    /// Runs every setting of panel `letter` (progress bar each), prints its row under the header `what`
    /// (accuracy per distance, the 95 % confidence half-width at the last distance, then the fractions of
    /// trials completed and of targets discovered at a wrong cell), appends its CSV rows, and returns the
    /// accuracies, one vector per setting.
    fn run(
        &mut self,
        letter: &str,
        what: &str,
        settings: &[Setting],
    ) -> Result<Vec<Vec<f64>>, String> {
        println!(
            "{what:<24} {} {:>6} {:>6} {:>6}",
            self.distances
                .iter()
                .map(|x| format!("{x:>6}"))
                .collect::<String>(),
            "±95%",
            "done",
            "wrong"
        );
        let mut accuracy = Vec::with_capacity(settings.len());
        for s in settings {
            let label = format!("({letter}) {}", s.label);
            let (summary, _) = run_point(s.world, &s.config, None, self.trials, self.seed, &label)?;
            println!(
                "{:<24} {} {:>6.3} {:>6.3} {:>6.3}",
                s.label,
                summary
                    .accuracy
                    .iter()
                    .map(|a| format!("{a:>6.3}"))
                    .collect::<String>(),
                1.96 * summary.accuracy_se.last().copied().unwrap_or(0.0),
                summary.completed,
                summary.wrong
            );
            for ((x, a), se) in self
                .distances
                .iter()
                .zip(&summary.accuracy)
                .zip(&summary.accuracy_se)
            {
                self.csv.push(vec![
                    letter.into(),
                    s.label.clone(),
                    x.to_string(),
                    format!("{a:.4}"),
                    format!("{se:.4}"),
                    format!("{:.4}", summary.completed),
                    format!("{:.4}", summary.wrong),
                ]);
            }
            accuracy.push(summary.accuracy);
        }
        Ok(accuracy)
    }

    /// [`Panels::run`], then draws accuracy against distance, one line per setting, into `png`.
    fn run_and_chart(
        &mut self,
        letter: &str,
        what: &str,
        settings: &[Setting],
        title: &str,
        png: &Path,
    ) -> Result<(), String> {
        let accuracy = self.run(letter, what, settings)?;
        let series: Vec<Series> = settings
            .iter()
            .zip(&accuracy)
            .map(|(s, a)| Series {
                label: s.label.clone(),
                points: self
                    .distances
                    .iter()
                    .copied()
                    .zip(a.iter().copied())
                    .collect(),
            })
            .collect();
        chart::line_chart(
            png,
            &LineChart {
                title,
                x_label: "normalised covered distance",
                y_label: "fraction of targets localised",
                scale: Scale::Linear,
                legend: Legend::LowerRight,
            },
            &series,
        )
    }
}

/// Runs the experiment.
pub fn run(args: Args) -> Result<(), String> {
    create_out_dir(&args.out)?;
    let teams: Vec<(usize, usize)> = args
        .teams
        .iter()
        .map(|s| parse_team(s))
        .collect::<Result<_, _>>()?;
    let baseline = Baseline::train(&args.team, &args.out)?;
    let world = baseline.open_world(args.side)?;
    let d = &args.distances;
    let mut panels = Panels {
        distances: d,
        trials: args.team.trials_or(1000),
        seed: args.team.seed,
        csv: Vec::new(),
    };
    let runs = |panel: &str| args.panels.iter().any(|p| p == panel);
    let mut written = Vec::new();
    let with = |csr: f64, bias: f64| {
        let mut team = args.team.clone();
        (team.csr, team.bias) = (csr, bias);
        team
    };

    if runs("a") {
        println!(
            "Fig. 5(a): {0}x{0}, CSR {1}, bias {2}",
            args.side, args.team.csr, args.team.bias
        );
        let settings = teams
            .iter()
            .map(|&(r, k)| Setting::proposed(format!("{r}x{k}"), &world, &args.team, (r, k), d))
            .collect::<Result<Vec<_>, String>>()?;
        let png_a = args.out.join("fig5a.png");
        panels.run_and_chart(
            "a",
            "robots x targets",
            &settings,
            &format!("Fig. 5(a): team sizes ({0}x{0})", args.side),
            &png_a,
        )?;
        written.push(png_a);
    }

    if runs("b") {
        println!(
            "Fig. 5(b): {} robots, {} targets, bias levels",
            args.robots, args.targets
        );
        let settings = args
            .biases
            .iter()
            .map(|&b| {
                Setting::proposed(
                    format!("bias {b}"),
                    &world,
                    &with(args.team.csr, b),
                    (args.robots, args.targets),
                    d,
                )
            })
            .collect::<Result<Vec<_>, String>>()?;
        let png_b = args.out.join("fig5b.png");
        panels.run_and_chart("b", "bias", &settings, "Fig. 5(b): prior bias", &png_b)?;
        written.push(png_b);
    }

    if runs("c") {
        println!(
            "Fig. 5(c): {} robots, {} targets, {}x{}, bias {}, CSR (rows) x distance (columns); CSR 0 = independent \
             robots; packets carry the current beliefs (the paper) or, as an ablation, each robot's own evidence only",
            args.csr_robots, args.targets, args.csr_side, args.csr_side, args.csr_bias
        );
        let world_c = baseline.open_world(args.csr_side)?;
        let sharings = [
            (Sharing::Current, ""),
            (Sharing::OwnEvidence, " own evidence"),
        ];
        let settings = sharings
            .iter()
            .flat_map(|&(sharing, name)| args.csrs.iter().map(move |&c| (sharing, name, c)))
            .map(|(sharing, name, c)| {
                let mut setting = Setting::proposed(
                    format!("csr {c}{name}"),
                    &world_c,
                    &with(c, args.csr_bias),
                    (args.csr_robots, args.targets),
                    d,
                )?;
                setting.config.sharing = sharing;
                Ok(setting)
            })
            .collect::<Result<Vec<_>, String>>()?;
        let by_csr = panels.run("c", "CSR (packets carry)", &settings)?;
        let csrs = &args.csrs;
        let series: Vec<Series> = sharings
            .iter()
            .enumerate()
            .flat_map(|(m, &(_, name))| {
                let by_csr = &by_csr[m * csrs.len()..(m + 1) * csrs.len()];
                d.iter()
                    .enumerate()
                    .filter(|(_, &x)| [1.0, 2.0, 3.0].contains(&x))
                    .map(move |(k, &x)| Series {
                        label: format!("distance {x}{name}"),
                        points: csrs
                            .iter()
                            .copied()
                            .zip(by_csr.iter().map(|a| a[k]))
                            .collect(),
                    })
            })
            .collect();
        fig5c_check(csrs, &by_csr[..csrs.len()], d);
        let png_c = args.out.join("fig5c.png");
        let title = format!(
            "Fig. 5(c): communication success rate ({0}x{0}; CSR 0 = independent robots)",
            args.csr_side
        );
        chart::line_chart(
            &png_c,
            &LineChart {
                title: &title,
                x_label: "CSR",
                y_label: "fraction of targets localised",
                scale: Scale::Linear,
                legend: Legend::LowerRight,
            },
            &series,
        )?;
        written.push(png_c);
    }

    if runs("d") {
        println!(
            "Fig. 5(d): {} robots, {} targets, map sides",
            args.robots, args.targets
        );
        let worlds = args
            .sides
            .iter()
            .map(|&side| baseline.open_world(side))
            .collect::<Result<Vec<_>, String>>()?;
        let settings = args
            .sides
            .iter()
            .zip(&worlds)
            .map(|(&side, world)| {
                Setting::proposed(
                    format!("{side}x{side}"),
                    world,
                    &args.team,
                    (args.robots, args.targets),
                    d,
                )
            })
            .collect::<Result<Vec<_>, String>>()?;
        let png_d = args.out.join("fig5d.png");
        panels.run_and_chart("d", "side", &settings, "Fig. 5(d): map sizes", &png_d)?;
        written.push(png_d);
    }

    let csv_path = args.out.join("fig5.csv");
    write_csv(
        &csv_path,
        &[
            "panel",
            "setting",
            "distance",
            "accuracy",
            "accuracy_se",
            "completed",
            "wrong",
        ],
        &panels.csv,
    )?;
    written.push(csv_path);
    let names: Vec<String> = written.iter().map(|p| p.display().to_string()).collect();
    println!("wrote {}", names.join(", "));
    Ok(())
}

/// Prints the Fig. 5(c) acceptance check on the rows with the paper's packets (`by_csr[c][k]`: accuracy at
/// CSR `csrs[c]`, distance `d[k]`), at distances 2 and 3 (the localisation capability once the search has
/// run its course): accuracy falls at low CSR (CSR 0.3 gains on CSR 0) and flattens above (the gain from
/// CSR 0.3 to 1 is under half the gain from 0 to 0.3).
fn fig5c_check(csrs: &[f64], by_csr: &[Vec<f64>], d: &[f64]) {
    let at = |csr: f64, k: usize| csrs.iter().position(|&c| c == csr).map(|c| by_csr[c][k]);
    for (k, &x) in d.iter().enumerate().filter(|(_, &x)| x == 2.0 || x == 3.0) {
        let (Some(none), Some(low), Some(high)) = (at(0.0, k), at(0.3, k), at(1.0, k)) else {
            println!("check at distance {x}: needs CSR 0, 0.3 and 1 among --csrs");
            continue;
        };
        let (rise, rest) = (low - none, high - low);
        let pass = rise > 0.0 && rest < rise / 2.0;
        println!(
            "check at distance {x}: CSR 0 -> 0.3 gains {rise:+.3}, 0.3 -> 1 gains {rest:+.3}: falls at low CSR and flattens above: {}",
            if pass { "pass" } else { "FAIL" }
        );
    }
}
