//! The semantic map as the `semantic_map` node uses it, beside ProbLog 2.3.0 (part of `objsearch bench
//! problog`): a stream of readings, each recorded as evidence and followed by the marginals of every object
//! in every room (what the node publishes after a reading). Three ways answer each reading on the same
//! knowledge base: ours as the knowledge base does it (one engine kept and updated), ours rebuilt from
//! scratch per question (a new engine per object and room, as the knowledge base did before it kept one),
//! and ProbLog 2.3.0 (`problog FILE` on the saved knowledge base with one `located/3` query per object and
//! room, process start included: one run per reading, fewer than the rebuild's engines).

use std::path::Path;
use std::time::{Duration, Instant};

use semanticmap::{KnowledgeBase, Observation, RoomModel};

use super::problog::{parse_output, run_timed, thread_cpu_us};

/// Readings per map; the clock moves one unit every `READINGS_PER_UNIT` readings.
const READINGS: usize = 24;
const READINGS_PER_UNIT: usize = 4;

/// The maps benchmarked, relative to the repository root.
const MAPS: [&str; 2] = ["maps/kitchen.pl", "maps/house.pl"];

/// Median and maximum of a sample, in milliseconds.
fn median_max(v: &[f64]) -> (f64, f64) {
    let mut v = v.to_vec();
    v.sort_by(|a, b| a.total_cmp(b));
    (v[v.len() / 2], v[v.len() - 1])
}

/// The marginals of every object in every room at `now` (the node's `object_beliefs`), as
/// `(located(Object,Room,Place), P)` rows: from the knowledge base's kept engine.
fn marginals(
    kb: &KnowledgeBase,
    rooms: &[RoomModel],
    now: i64,
) -> Result<Vec<(String, f64)>, String> {
    let mut rows = Vec::new();
    for room in rooms {
        let values = room.location_names();
        for o in &room.objects {
            let p = kb
                .joint_location_posterior(&room.name, std::slice::from_ref(&o.name), &values, now)
                .map_err(|e| e.to_string())?;
            for (v, p) in values.iter().zip(p) {
                rows.push((format!("located({},{},{v})", o.name, room.name), p));
            }
        }
    }
    Ok(rows)
}

/// The same marginals with a new engine per object and room (the saved program plus a query rule).
fn marginals_rebuilt(kb: &KnowledgeBase, rooms: &[RoomModel], now: i64) -> Result<(), String> {
    for room in rooms {
        for o in &room.objects {
            let src = format!(
                "{}room_state_query(L0) :- located({},{},L0).\nquery(room_state_query(_)).\n",
                kb.source(now),
                o.name,
                room.name
            );
            let mut engine = problog::Engine::from_source(&src).map_err(|e| e.to_string())?;
            std::hint::black_box(engine.probabilities().map_err(|e| e.to_string())?);
        }
    }
    Ok(())
}

/// One map's stream of readings; returns its report lines.
fn bench_map(map: &Path, problog: &Path, out: &Path, timeout: Duration) -> Result<String, String> {
    let program = semanticmap::read_map(map).map_err(|e| e.to_string())?;
    let mut kb = KnowledgeBase::from_program(&program).map_err(|e| e.to_string())?;
    let rooms = RoomModel::all_from_kb(&kb).map_err(|e| e.to_string())?;
    let viewpoints: Vec<(usize, &str)> = rooms
        .iter()
        .enumerate()
        .flat_map(|(r, room)| {
            room.waypoints
                .iter()
                .filter(|w| w.views.is_some())
                .map(move |w| (r, w.name.as_str()))
        })
        .collect();
    let n_objects: usize = rooms.iter().map(|r| r.objects.len()).sum();
    let (mut kept_wall, mut kept_cpu, mut rebuilt_wall, mut problog_wall) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut worst_diff = 0.0f64;
    let file = out.join("semantic_map_kb.pl");
    let log = out.join("semantic_map_kb.problog.txt");
    for k in 0..READINGS {
        let now = (k / READINGS_PER_UNIT) as i64;
        let (r, viewpoint) = viewpoints[k % viewpoints.len()];
        let readings: Vec<Observation> = rooms[r]
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| Observation {
                object: o.name.clone(),
                viewpoint: viewpoint.to_string(),
                time: now,
                seen: (k * 31 + i * 17) % 5 < 2,
            })
            .collect();
        let (t, c) = (Instant::now(), thread_cpu_us());
        kb.set_now(now).map_err(|e| e.to_string())?;
        for o in readings {
            kb.add_observation(o);
        }
        let ours = marginals(&kb, &rooms, now)?;
        kept_cpu.push((thread_cpu_us() - c) / 1e3);
        kept_wall.push(t.elapsed().as_secs_f64() * 1e3);

        let t = Instant::now();
        marginals_rebuilt(&kb, &rooms, now)?;
        rebuilt_wall.push(t.elapsed().as_secs_f64() * 1e3);

        let mut src = kb.source(now);
        for room in &rooms {
            for o in &room.objects {
                src.push_str(&format!("query(located({},{},_)).\n", o.name, room.name));
            }
        }
        std::fs::write(&file, src).map_err(|e| format!("{}: {e}", file.display()))?;
        let run = run_timed(
            std::process::Command::new(problog).arg(&file),
            timeout,
            &log,
        );
        let theirs = parse_output(
            &run.output
                .map_err(|e| format!("ProbLog 2.3.0 on {}: {e}", file.display()))?,
        );
        problog_wall.push(run.seconds * 1e3);
        for (atom, p) in &ours {
            let q = theirs
                .get(atom)
                .ok_or_else(|| format!("ProbLog 2.3.0 gave no answer {atom}"))?;
            worst_diff = worst_diff.max((p - q).abs());
        }
    }
    let (kw, kw_max) = median_max(&kept_wall);
    let (kc, kc_max) = median_max(&kept_cpu);
    let (rw, _) = median_max(&rebuilt_wall);
    let (pw, _) = median_max(&problog_wall);
    Ok(format!(
        "  {} ({} rooms, {n_objects} objects, {READINGS} readings, clock +1 every {READINGS_PER_UNIT}):\n    \
         ours, engine kept:       wall median {kw:.2} ms (max {kw_max:.2}), thread CPU median {kc:.2} ms (max {kc_max:.2})\n    \
         ours, rebuilt per query: wall median {rw:.2} ms  ({:.0}x the kept engine)\n    \
         ProbLog 2.3.0:           wall median {pw:.0} ms  ({:.0}x the kept engine); max |diff| {worst_diff:.1e}",
        map.display(),
        rooms.len(),
        rw / kw,
        pw / kw
    ))
}

/// Runs the stream on every map of [`MAPS`]; returns the report.
pub(super) fn run(problog: &Path, out: &Path, timeout: Duration) -> Result<String, String> {
    let mut report = String::from(
        "semantic map, per reading: record it and answer every object's marginals in every room (in-process; ProbLog: problog FILE, start included):",
    );
    for map in MAPS {
        report.push('\n');
        report.push_str(&bench_map(Path::new(map), problog, out, timeout)?);
    }
    Ok(report)
}
