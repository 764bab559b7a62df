//! `objsearch bench problog`: ProbLog 2.3.0 (`problog FILE`) and `objsearch problog FILE`, both as
//! subprocesses (process start included), on the same generated files in one run; then the
//! incremental evidence update measured in-process; and, beside ProbLog's, the start-up cost of the
//! `objsearch` program itself (`objsearch --version`: wall time and max RSS, [`spawn::measure`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use super::spawn::{self, Startup};
use problog::workload::{SemanticMap, PAPER_PROGRAM};

/// Arguments of `bench problog`.
#[derive(clap::Args)]
pub struct Args {
    /// ProbLog 2.3.0's `problog` executable (default: $OBJSEARCH_PROBLOG, else .venv/bin/problog).
    #[arg(long)]
    problog: Option<PathBuf>,
    /// Seconds ProbLog gets per program before it is stopped.
    #[arg(long, default_value_t = 150)]
    timeout: u64,
    /// Where the generated programs and the results (CSV) go.
    #[arg(long, default_value = "target/bench-problog")]
    out: PathBuf,
    /// Largest number of objects tried in the occlusion-coupled series.
    #[arg(long, default_value_t = 13)]
    max_coupled: usize,
    /// Leave out the plain semantic maps with more objects than this (e.g. 100: skip 400x50x4000).
    #[arg(long)]
    max_objects: Option<usize>,
    /// Only the small sizes (a quick check of the harness).
    #[arg(long)]
    quick: bool,
    /// Runs of `objsearch --version` and `problog --version` whose medians give the start-up figures.
    #[arg(long, default_value_t = 21)]
    startup_runs: usize,
}

/// Outcome of one timed run.
pub(super) struct Run {
    /// Wall time, start to exit.
    pub(super) seconds: f64,
    /// The printed output, or why there is none.
    pub(super) output: Result<String, String>,
}

/// Runs `cmd` once, or (when that took under a second) five times keeping the fastest, so that
/// millisecond runs are not dominated by scheduler noise on a shared machine.
fn run_best(mut make: impl FnMut() -> Command, timeout: Duration, log: &Path) -> Run {
    let first = run_timed(&mut make(), timeout, log);
    if first.seconds >= 1.0 || first.output.is_err() {
        return first;
    }
    let mut best = first;
    for _ in 0..4 {
        let r = run_timed(&mut make(), timeout, log);
        if r.output.is_ok() && r.seconds < best.seconds {
            best = r;
        }
    }
    best
}

/// Runs `cmd` once with its output to `log`, stopping it after `timeout`.
pub(super) fn run_timed(cmd: &mut Command, timeout: Duration, log: &Path) -> Run {
    let start = Instant::now();
    let out_file = match std::fs::File::create(log) {
        Ok(f) => f,
        Err(e) => {
            return Run {
                seconds: 0.0,
                output: Err(format!("cannot create {}: {e}", log.display())),
            }
        }
    };
    let child = cmd
        .stdout(Stdio::from(out_file))
        .stderr(Stdio::null())
        .stdin(Stdio::null())
        .spawn();
    let mut child = match child {
        Ok(c) => c,
        Err(e) => {
            return Run {
                seconds: 0.0,
                output: Err(format!("cannot start: {e}")),
            }
        }
    };
    loop {
        match child.try_wait() {
            Ok(Some(status)) => {
                let seconds = start.elapsed().as_secs_f64();
                let text = std::fs::read_to_string(log).unwrap_or_default();
                let output = if status.success() {
                    Ok(text)
                } else {
                    Err(text.lines().last().unwrap_or("failed").trim().to_string())
                };
                return Run { seconds, output };
            }
            Ok(None) => {
                if start.elapsed() > timeout {
                    let _ = child.kill();
                    let _ = child.wait();
                    return Run {
                        seconds: start.elapsed().as_secs_f64(),
                        output: Err(format!("timeout after {} s", timeout.as_secs())),
                    };
                }
                // Poll finely at first (short runs are what we time most precisely), then back off.
                let pause = (start.elapsed() / 20)
                    .clamp(Duration::from_micros(20), Duration::from_millis(5));
                std::thread::sleep(pause);
            }
            Err(e) => {
                return Run {
                    seconds: 0.0,
                    output: Err(format!("wait failed: {e}")),
                }
            }
        }
    }
}

/// `problog FILE` output (`atom:\tp` lines) as a map.
pub(super) fn parse_output(text: &str) -> BTreeMap<String, f64> {
    text.lines()
        .filter_map(|l| {
            let (k, v) = l.rsplit_once(":\t")?;
            Some((k.trim().to_string(), v.trim().parse().ok()?))
        })
        .collect()
}

/// "identical", "same to 1e-7", or what differs.
fn agreement(ours: &str, theirs: &str) -> String {
    if ours == theirs {
        return "identical".into();
    }
    let a = parse_output(ours);
    let b = parse_output(theirs);
    if a.keys().ne(b.keys()) {
        return format!("DIFFERENT answers ({} vs {})", a.len(), b.len());
    }
    let worst = a.iter().map(|(k, p)| (p - b[k]).abs()).fold(0.0, f64::max);
    if worst <= 1e-7 {
        "same to 1e-7".into()
    } else {
        format!("DIFFERENT (max |diff| {worst:.2e})")
    }
}

struct Row {
    name: String,
    problog: Run,
    logspace: bool,
    ours: Run,
}

/// Runs the benchmark and prints the table.
pub fn run(args: Args) -> Result<(), String> {
    let problog = args
        .problog
        .clone()
        .or_else(|| std::env::var_os("OBJSEARCH_PROBLOG").map(PathBuf::from))
        .unwrap_or_else(|| PathBuf::from(".venv/bin/problog"));
    if !problog.exists() {
        return Err(format!(
            "ProbLog 2.3.0 not found at {} (run `make venv` or pass --problog)",
            problog.display()
        ));
    }
    std::fs::create_dir_all(&args.out).map_err(|e| format!("{}: {e}", args.out.display()))?;
    let me = std::env::current_exe().map_err(|e| format!("cannot find our own executable: {e}"))?;
    let timeout = Duration::from_secs(args.timeout);
    // First, while this process is still small (see `spawn`): the start-up of both programs.
    eprintln!(
        "start-up: objsearch --version, problog --version and /bin/true, {} runs each …",
        args.startup_runs
    );
    let ours_startup = spawn::measure(&me, &["--version"], args.startup_runs)?;
    let problog_startup = spawn::measure(&problog, &["--version"], args.startup_runs)?;
    let floor = spawn::measure(Path::new("/bin/true"), &[], args.startup_runs)?;

    let mut programs: Vec<(String, String)> = vec![("paper (Fig. 3)".into(), PAPER_PROGRAM.into())];
    let sizes: &[(usize, usize, usize)] = if args.quick {
        &[(10, 20, 40), (25, 20, 100)]
    } else {
        &[
            (10, 20, 40),
            (25, 20, 100),
            (50, 20, 200),
            (100, 20, 400),
            (400, 50, 4000),
        ]
    };
    for &(o, p, k) in sizes {
        if args.max_objects.is_some_and(|max| o > max) {
            continue;
        }
        let m = SemanticMap {
            objects: o,
            places: p,
            observations: k,
            coupled: false,
            seed: 1,
        };
        programs.push((format!("{o}x{p}x{k}"), m.program()));
    }
    let max_coupled = if args.quick { 4 } else { args.max_coupled };
    for n in 2..=max_coupled {
        let m = SemanticMap {
            objects: n,
            places: 3,
            observations: 2 * n,
            coupled: true,
            seed: 1,
        };
        programs.push((format!("coupled {n}x3x{}", 2 * n), m.program()));
    }

    let mut rows: Vec<Row> = Vec::new();
    let mut problog_gave_up = false;
    for (i, (name, src)) in programs.iter().enumerate() {
        let file = args.out.join(format!("prog{i:02}.pl"));
        std::fs::write(&file, src).map_err(|e| format!("{}: {e}", file.display()))?;
        eprintln!("[{}/{}] {name}: objsearch problog …", i + 1, programs.len());
        let ours = run_best(
            || {
                let mut c = Command::new(&me);
                c.arg("problog").arg(&file);
                c
            },
            timeout,
            &args.out.join(format!("prog{i:02}.ours.txt")),
        );
        let coupled = name.starts_with("coupled");
        let (theirs, logspace) = if coupled && problog_gave_up {
            (
                Run {
                    seconds: 0.0,
                    output: Err("skipped (a smaller coupled program already failed)".into()),
                },
                false,
            )
        } else {
            eprintln!(
                "[{}/{}] {name}: problog (timeout {} s) …",
                i + 1,
                programs.len(),
                args.timeout
            );
            let log = args.out.join(format!("prog{i:02}.problog.txt"));
            let r = run_best(
                || {
                    let mut c = Command::new(&problog);
                    c.arg(&file);
                    c
                },
                timeout,
                &log,
            );
            match &r.output {
                Err(e) if e.contains("InconsistentEvidence") => {
                    eprintln!(
                        "[{}/{}] {name}: problog --logspace (ordinary arithmetic underflowed) …",
                        i + 1,
                        programs.len()
                    );
                    (
                        run_timed(
                            Command::new(&problog).arg("--logspace").arg(&file),
                            timeout,
                            &log,
                        ),
                        true,
                    )
                }
                _ => (r, false),
            }
        };
        if coupled && theirs.output.is_err() {
            problog_gave_up = true;
        }
        rows.push(Row {
            name: name.clone(),
            problog: theirs,
            logspace,
            ours,
        });
    }

    let incremental = incremental_update()?;
    eprintln!("semantic map: readings, kept engine vs rebuilt vs ProbLog 2.3.0 …");
    let semantic_map = super::semantic_map::run(&problog, &args.out, timeout)?;

    println!("ProbLog 2.3.0 vs objsearch problog, end to end (process start included); runs under 1 s: best of 5");
    println!(
        "{:<24} {:>16} {:>12} {:>10}  answers",
        "program", "ProbLog 2.3.0 s", "ours s", "speed-up"
    );
    let mut csv = String::from(
        "program,problog_seconds,problog_status,ours_seconds,ours_status,speedup,agreement\n",
    );
    for r in &rows {
        let ours_s = format!("{:.3}", r.ours.seconds);
        let (theirs_s, speed, agree) = match (&r.problog.output, &r.ours.output) {
            (Ok(t), Ok(o)) => (
                format!(
                    "{:.2}{}",
                    r.problog.seconds,
                    if r.logspace { " (log)" } else { "" }
                ),
                format!("{:.0}x", r.problog.seconds / r.ours.seconds),
                agreement(o, t),
            ),
            (Err(e), Ok(_)) => (
                format!("{:.0} fail", r.problog.seconds),
                "-".into(),
                format!("ProbLog: {e}"),
            ),
            (_, Err(e)) => ("-".into(), "-".into(), format!("ours FAILED: {e}")),
        };
        println!(
            "{:<24} {:>16} {:>12} {:>10}  {}",
            r.name, theirs_s, ours_s, speed, agree
        );
        csv.push_str(&format!(
            "{},{:.4},{},{:.4},{},{},{}\n",
            r.name,
            r.problog.seconds,
            if r.problog.output.is_ok() {
                if r.logspace {
                    "ok-logspace"
                } else {
                    "ok"
                }
            } else {
                "failed"
            },
            r.ours.seconds,
            if r.ours.output.is_ok() {
                "ok"
            } else {
                "failed"
            },
            speed,
            agree.replace(',', ";")
        ));
    }
    println!();
    println!("{incremental}");
    println!();
    println!("{semantic_map}");
    println!();
    let startup_csv = print_startup(&[
        ("objsearch --version", ours_startup),
        ("ProbLog 2.3.0: problog --version", problog_startup),
        ("/bin/true (the machine's floor)", floor),
    ]);
    let csv_path = args.out.join("problog_bench.csv");
    std::fs::write(&csv_path, csv).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    let startup_path = args.out.join("problog_startup.csv");
    std::fs::write(&startup_path, startup_csv)
        .map_err(|e| format!("{}: {e}", startup_path.display()))?;
    let png = plot(&rows, &args.out)?;
    println!(
        "results: {}, {} and {}",
        csv_path.display(),
        startup_path.display(),
        png.join(", ")
    );
    Ok(())
}

/// Prints the start-up table (objsearch's target: under 10 ms and 10 MB) and returns it as CSV.
fn print_startup(programs: &[(&str, Startup)]) -> String {
    let runs = programs.first().map_or(0, |p| p.1.runs);
    println!(
        "start-up, spawn to exit (median of {runs} runs; objsearch's target: < 10 ms, < 10 MB max RSS):"
    );
    let mut csv = String::from("program,wall_ms,max_rss_mb,runs\n");
    for (name, s) in programs {
        println!(
            "  {name:<36} {:>9.2} ms {:>8.1} MB max RSS",
            s.wall_ms, s.max_rss_mb
        );
        csv.push_str(&format!(
            "{name},{:.3},{:.2},{}\n",
            s.wall_ms, s.max_rss_mb, s.runs
        ));
    }
    csv
}

/// Plots log10(milliseconds) of both engines: against log10(observations) for the semantic-map sizes,
/// and against the number of objects for the coupled series. Returns the PNG paths.
fn plot(rows: &[Row], out: &Path) -> Result<Vec<String>, String> {
    use crate::chart::{line_chart, Legend, LineChart, Scale, Series};
    let series = |pick: &dyn Fn(&str) -> Option<f64>| -> Vec<Series> {
        let mut theirs = Vec::new();
        let mut ours = Vec::new();
        for r in rows {
            let Some(x) = pick(&r.name) else { continue };
            if r.problog.output.is_ok() {
                theirs.push((x, (r.problog.seconds * 1e3).log10()));
            }
            if r.ours.output.is_ok() {
                ours.push((x, (r.ours.seconds * 1e3).log10()));
            }
        }
        vec![
            Series {
                label: "ProbLog 2.3.0".into(),
                points: theirs,
            },
            Series {
                label: "objsearch problog".into(),
                points: ours,
            },
        ]
    };
    let observations = |name: &str| -> Option<f64> {
        let k: f64 = name.rsplit('x').next()?.parse().ok()?;
        (!name.starts_with("coupled")).then(|| k.log10())
    };
    let objects = |name: &str| -> Option<f64> {
        name.strip_prefix("coupled ")?
            .split('x')
            .next()?
            .parse()
            .ok()
    };
    let a = out.join("problog_bench_semantic_map.png");
    let chart = |title, x_label| LineChart {
        title,
        x_label,
        y_label: "log10(milliseconds)",
        scale: Scale::Linear,
        legend: Legend::LowerRight,
    };
    line_chart(
        &a,
        &chart(
            "Semantic-map programs (all is_in queries), end to end",
            "log10(observations)  [objects x places x observations: 10x20x40 ... 400x50x4000]",
        ),
        &series(&observations),
    )?;
    let b = out.join("problog_bench_coupled.png");
    line_chart(
        &b,
        &chart(
            "Occlusion-coupled semantic map (3 places, 2 observations per object)",
            "objects",
        ),
        &series(&objects),
    )?;
    Ok(vec![a.display().to_string(), b.display().to_string()])
}

/// CPU time this thread has used, in microseconds (`CLOCK_THREAD_CPUTIME_ID`): unlike wall time, it
/// leaves out the time the scheduler gives other processes on a loaded machine.
pub(super) fn thread_cpu_us() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid timespec for clock_gettime to fill.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e6 + ts.tv_nsec as f64 / 1e3
}

/// Involuntary context switches of this thread so far (`getrusage(RUSAGE_THREAD)`): the times the
/// scheduler took the CPU away from it.
fn preemptions() -> i64 {
    // SAFETY: an all-zero rusage is valid, and getrusage only fills it.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `usage` is a valid rusage for getrusage to fill.
    unsafe { libc::getrusage(libc::RUSAGE_THREAD, &mut usage) };
    usage.ru_nivcsw
}

/// Wall and thread-CPU time of one update, in microseconds, and whether the thread was preempted
/// during it.
struct UpdateTime {
    wall: Vec<f64>,
    cpu: Vec<f64>,
    preempted: Vec<bool>,
}

impl UpdateTime {
    fn new() -> Self {
        UpdateTime {
            wall: Vec::new(),
            cpu: Vec::new(),
            preempted: Vec::new(),
        }
    }

    /// Runs `f` and records its wall and CPU time.
    fn time<T>(&mut self, f: impl FnOnce() -> T) -> T {
        let (t, c, s) = (Instant::now(), thread_cpu_us(), preemptions());
        let out = f();
        self.cpu.push(thread_cpu_us() - c);
        self.wall.push(t.elapsed().as_secs_f64() * 1e6);
        self.preempted.push(preemptions() > s);
        out
    }

    /// `median, p99, max` of wall time, then of CPU time; then how many updates took over 1 ms of
    /// wall time, and how many of those were preempted.
    fn summary(&self) -> String {
        let stats = |v: &[f64]| {
            let mut v = v.to_vec();
            v.sort_by(|a, b| a.total_cmp(b));
            (v[v.len() / 2], v[v.len() * 99 / 100], v[v.len() - 1])
        };
        let (w50, w99, wmax) = stats(&self.wall);
        let (c50, c99, cmax) = stats(&self.cpu);
        let slow: Vec<usize> = (0..self.wall.len())
            .filter(|&i| self.wall[i] > 1000.0)
            .collect();
        let slow_preempted = slow.iter().filter(|&&i| self.preempted[i]).count();
        let slow_cpu = slow.iter().map(|&i| self.cpu[i]).fold(0.0, f64::max);
        format!(
            "wall median {w50:.1} us, p99 {w99:.1} us, max {wmax:.1} us; \
             thread CPU median {c50:.1} us, p99 {c99:.1} us, max {cmax:.1} us ({} updates);\n    \
             wall over 1 ms: {} updates, {slow_preempted} of them preempted (an involuntary context switch), \
             their CPU at most {slow_cpu:.1} us",
            self.wall.len(),
            slow.len()
        )
    }
}

/// Adds observations one at a time to the loaded 100x20x400 program and re-queries all objects.
/// Each update is timed by the wall clock and by this thread's CPU time: on a shared machine a
/// wall time of a few milliseconds is usually a scheduler time slice given to another process.
fn incremental_update() -> Result<String, String> {
    let m = SemanticMap {
        objects: 100,
        places: 20,
        observations: 400,
        coupled: false,
        seed: 1,
    };
    let t0 = Instant::now();
    let mut engine = problog::Engine::from_source(&m.program()).map_err(|e| e.to_string())?;
    let n_queries = engine.probabilities().map_err(|e| e.to_string())?.len();
    let load = t0.elapsed().as_secs_f64();
    let mut add = UpdateTime::new();
    let mut retract = UpdateTime::new();
    for k in 400..2400 {
        let o = m.observation(k);
        let (atom, _) = problog::engine::parse_atom(&o.atom()).map_err(|e| e.to_string())?;
        add.time(|| -> Result<(), problog::Error> {
            engine.add_evidence(&atom, o.seen)?;
            std::hint::black_box(engine.probabilities()?);
            Ok(())
        })
        .map_err(|e| e.to_string())?;
        if k % 2 == 0 {
            retract
                .time(|| -> Result<(), problog::Error> {
                    engine.retract_evidence(&atom)?;
                    std::hint::black_box(engine.probabilities()?);
                    Ok(())
                })
                .map_err(|e| e.to_string())?;
            engine
                .add_evidence(&atom, o.seen)
                .map_err(|e| e.to_string())?;
            engine.probabilities().map_err(|e| e.to_string())?;
        }
    }
    Ok(format!(
        "incremental evidence on 100x20x400 (in-process; load + first answer {load:.3} s, {n_queries} is_in queries):\n  \
         add one seen/4 observation + re-query all: {}\n  \
         retract one observation + re-query all:    {}",
        add.summary(),
        retract.summary()
    ))
}
