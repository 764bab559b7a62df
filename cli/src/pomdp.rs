//! `objsearch pomdp …`: solve POMDPs offline and evaluate policies by simulation.

use clap::Subcommand;
use experiments::bench::pomdp::load_model;
use std::path::PathBuf;
use std::time::Duration;

/// POMDP tools.
#[derive(Subcommand)]
pub enum PomdpCommand {
    /// Solve a .pomdp or .pomdpx model with the point-based solver; progress on stderr, final `LB UB time`
    /// on stdout.
    Solve {
        /// The model (.pomdp = Cassandra format, .pomdpx = factored XML).
        model: PathBuf,
        /// Time limit in CPU seconds of the solver (SARSOP's convention; robust to a loaded machine).
        #[arg(long, default_value_t = 60.0)]
        timeout: f64,
        /// Stop when the gap UB − LB at the initial belief is at most this.
        #[arg(long, default_value_t = 1e-3)]
        precision: f64,
        /// Write the policy (SARSOP's alpha-vector XML) here.
        #[arg(short = 'o', long)]
        output: Option<PathBuf>,
    },
    /// Simulate a policy for N seeded episodes (in parallel) and print the mean discounted return ± 95% CI.
    Simulate {
        /// The model.
        model: PathBuf,
        /// The policy file (SARSOP's alpha-vector XML).
        #[arg(long)]
        policy: PathBuf,
        /// Number of episodes.
        #[arg(long, default_value_t = 1000)]
        runs: usize,
        /// Steps per episode.
        #[arg(long, default_value_t = 100)]
        steps: usize,
        /// Seed of the first episode (episode i uses seed + i).
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Take the maximal vector's action (SARSOP's executor) instead of a one-step lookahead on the
        /// vectors (the default, which earns the lower bound also from a pruned vector set).
        #[arg(long)]
        greedy: bool,
    },
}

/// Runs a pomdp subcommand.
pub fn run(cmd: PomdpCommand) -> Result<(), String> {
    match cmd {
        PomdpCommand::Solve {
            model,
            timeout,
            precision,
            output,
        } => {
            if !(timeout > 0.0 && timeout.is_finite()) {
                return Err(format!(
                    "--timeout must be a positive number of seconds, got {timeout}"
                ));
            }
            let m = load_model(&model)?;
            eprintln!(
                "{}: {} states, {} actions, {} observations, discount {}",
                model.display(),
                m.n_states(),
                m.n_actions(),
                m.n_observations(),
                m.discount()
            );
            let opts = pomdp::SolverOptions {
                timeout: Duration::from_secs_f64(timeout),
                target_gap: precision,
                ..Default::default()
            };
            let sol = pomdp::solve(&m, &opts, &mut |p| eprintln!("{p}"));
            if let Some(out) = output {
                let name = model
                    .file_name()
                    .map_or(String::new(), |n| n.to_string_lossy().into_owned());
                std::fs::write(&out, sol.policy.to_sarsop_xml(&name))
                    .map_err(|e| format!("{}: cannot write policy: {e}", out.display()))?;
                eprintln!(
                    "policy ({} alpha-vectors) written to {}",
                    sol.policy.vectors.len(),
                    out.display()
                );
            }
            println!(
                "{} {} {:.3}",
                sol.progress.lower, sol.progress.upper, sol.progress.elapsed
            );
            Ok(())
        }
        PomdpCommand::Simulate {
            model,
            policy,
            runs,
            steps,
            seed,
            greedy,
        } => {
            let m = load_model(&model)?;
            let text = std::fs::read_to_string(&policy)
                .map_err(|e| format!("{}: cannot read: {e}", policy.display()))?;
            let pol = pomdp::AlphaPolicy::from_sarsop_xml(&text, &policy.display().to_string())
                .map_err(|e| e.to_string())?;
            if pol.n_states != m.n_states() {
                return Err(format!(
                    "{}: the policy has vectors of length {}, the model has {} states",
                    policy.display(),
                    pol.n_states,
                    m.n_states()
                ));
            }
            if let Some(v) = pol.vectors.iter().find(|v| v.action >= m.n_actions()) {
                return Err(format!(
                    "{}: action {} out of range (the model has {} actions)",
                    policy.display(),
                    v.action,
                    m.n_actions()
                ));
            }
            if pol.vectors.is_empty() {
                return Err(format!(
                    "{}: the policy has no alpha-vectors",
                    policy.display()
                ));
            }
            let ev = if greedy {
                pomdp::simulate::evaluate(&m, &pol, runs, steps, seed)
            } else {
                pomdp::simulate::evaluate(&m, &pomdp::simulate::Lookahead(&pol), runs, steps, seed)
            };
            println!(
                "mean discounted return {:.4} ± {:.4} (95% CI, {} runs of {} steps, seed {}, {})",
                ev.mean,
                ev.ci95,
                ev.runs,
                steps,
                seed,
                if greedy {
                    "maximal vector's action"
                } else {
                    "one-step lookahead"
                }
            );
            Ok(())
        }
    }
}
