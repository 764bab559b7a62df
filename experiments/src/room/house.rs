//! `objsearch experiment house`: the semantic map ranks the rooms and one POMDP-IR searches each, against one
//! flat POMDP-IR over the same rooms; houses of 1..n rooms show where the flat model stops being solvable.

use std::path::PathBuf;

use roomsearch::house::{search_flat, search_rooms, House, HouseSearch};
use roomsearch::{PlanCache, PlannerConfig, RoomPomdp, World};
use semanticmap::KnowledgeBase;
use serde::Serialize;

use super::RoomArgs;
use crate::chart::{self, Legend, LineChart, Scale, Series};
use crate::output::{create_out_dir, write_json};

/// Arguments of `objsearch experiment house`.
#[derive(clap::Args)]
pub struct Args {
    /// The house's semantic map.
    #[arg(long, default_value = "maps/house.pl")]
    map: PathBuf,
    /// Output directory (PNG, JSON).
    #[arg(long, default_value = "out/house")]
    out: PathBuf,
    /// Where the cereal box is (a place of the map, or "none").
    #[arg(long, default_value = "desk")]
    cereal: String,
    /// Where the coke can is (a place of the map, or "none").
    #[arg(long, default_value = "coffee_table")]
    coke: String,
    /// Solver time limit for a flat model, seconds (per-room models use the planner's default).
    #[arg(long, default_value_t = 20.0)]
    flat_timeout: f64,
    /// Largest flat model the builder accepts (states).
    #[arg(long, default_value_t = 200_000)]
    max_states: usize,
    /// Room ranking: score = P(room holds an object not found yet) / (1 + w · metres).
    #[arg(long, default_value_t = 0.1)]
    travel_weight: f64,
    #[command(flatten)]
    room: RoomArgs,
}

#[derive(Serialize)]
struct Row {
    rooms: usize,
    hierarchy: HouseSearch,
    flat_states: f64,
    flat: Result<HouseSearch, String>,
}

fn answer_text(s: &HouseSearch, objects: &[String]) -> String {
    objects
        .iter()
        .zip(&s.answer)
        .map(|(o, a)| format!("{o}={}", a.as_deref().unwrap_or("?")))
        .collect::<Vec<_>>()
        .join(" ")
}

/// Runs the comparison for houses made of the first 1, 2, … rooms of the map.
pub fn run(args: Args) -> Result<(), String> {
    let map = semanticmap::read_map(&args.map).map_err(|e| e.to_string())?;
    create_out_dir(&args.out)?;
    let kb0 = KnowledgeBase::from_program(&map).map_err(|e| e.to_string())?;
    let house = House::from_kb(&kb0).map_err(|e| e.to_string())?;
    let objects: Vec<String> = house.rooms[0]
        .objects
        .iter()
        .map(|o| o.name.clone())
        .collect();
    let place = |name: &str| {
        if name == "none" {
            None
        } else {
            Some(name.to_string())
        }
    };
    let truth: Vec<(String, Option<String>)> = objects
        .iter()
        .map(|o| {
            (
                o.clone(),
                place(if o == "cereal" {
                    &args.cereal
                } else if o == "coke" {
                    &args.coke
                } else {
                    "none"
                }),
            )
        })
        .collect();
    let truth_refs: Vec<(&str, Option<&str>)> = truth
        .iter()
        .map(|(o, p)| (o.as_str(), p.as_deref()))
        .collect();
    println!(
        "house {}: {} rooms; truth: {}",
        args.map.display(),
        house.rooms.len(),
        truth
            .iter()
            .map(|(o, p)| format!("{o}@{}", p.as_deref().unwrap_or("none")))
            .collect::<Vec<_>>()
            .join(" ")
    );
    println!(
        "{:>5} | {:>9} {:>7} {:>6} {:>7} {:<32} | {:>10} {:>8} {:>6} {:>7} {:<32}",
        "rooms",
        "per-room",
        "plan s",
        "steps",
        "walk m",
        "answer (hierarchy)",
        "flat",
        "plan s",
        "steps",
        "walk m",
        "answer (flat)"
    );
    let mut rows = Vec::new();
    for k in 1..=house.rooms.len() {
        // A fresh cache per house size: each hierarchy's planning time is its own.
        let cache = PlanCache::new();
        let mut planner = PlannerConfig {
            commit_reward: args.room.commit_reward,
            ..Default::default()
        };
        let mut kb = kb0.clone();
        let mut world = World::new(&truth_refs, args.room.seed);
        let hier = search_rooms(
            &mut kb,
            &house,
            k,
            &mut world,
            &planner,
            args.travel_weight,
            &cache,
        )
        .map_err(|e| e.to_string())?;
        planner.solve_timeout = args.flat_timeout;
        planner.max_states = args.max_states;
        let flat_room = house.flat_room(k);
        let flat_states = RoomPomdp::state_count(&flat_room);
        eprintln!("{k} room(s): flat model with {flat_states:.3e} states…");
        let mut world = World::new(&truth_refs, args.room.seed);
        let flat = search_flat(&kb0, &house, k, &mut world, &planner).map_err(|e| e.to_string());
        let flat_text = match &flat {
            Ok(f) => {
                let (lb, ub) = f.runs[0].bounds;
                format!(
                    "{:>10} {:>8.2} {:>6} {:>7.1} {:<32} (solver gap {:.2})",
                    f.largest_model,
                    f.planning_seconds,
                    f.steps,
                    f.travel,
                    answer_text(f, &objects),
                    ub - lb
                )
            }
            Err(e) => format!("{flat_states:>10.2e} not solvable: {e}"),
        };
        println!(
            "{k:>5} | {:>9} {:>7.2} {:>6} {:>7.1} {:<32} | {flat_text}",
            hier.largest_model,
            hier.planning_seconds,
            hier.steps,
            hier.travel,
            answer_text(&hier, &objects)
        );
        println!("      hierarchy searched {}", hier.rooms.join(" -> "));
        rows.push(Row {
            rooms: k,
            hierarchy: hier,
            flat_states,
            flat,
        });
    }
    let json = args.out.join("house.json");
    write_json(&json, &rows)?;
    let png = args.out.join("house_scaling.png");
    let series = |label: &str, points: Vec<(f64, f64)>| Series {
        label: label.to_string(),
        points,
    };
    let series = [
        series(
            "flat POMDP: states",
            rows.iter()
                .map(|r| (r.rooms as f64, r.flat_states))
                .collect(),
        ),
        series(
            "per-room POMDP: largest states",
            rows.iter()
                .map(|r| (r.rooms as f64, r.hierarchy.largest_model as f64))
                .collect(),
        ),
        series(
            "flat: planning s (solved only)",
            rows.iter()
                .filter_map(|r| {
                    r.flat
                        .as_ref()
                        .ok()
                        .map(|f| (r.rooms as f64, f.planning_seconds))
                })
                .collect(),
        ),
        series(
            "hierarchy: planning s",
            rows.iter()
                .map(|r| (r.rooms as f64, r.hierarchy.planning_seconds))
                .collect(),
        ),
    ];
    chart::line_chart(
        &png,
        &LineChart {
            title: "House: one POMDP per room vs one flat POMDP",
            x_label: "rooms",
            y_label: "states / seconds (log)",
            scale: Scale::Log,
            legend: Legend::UpperLeft,
        },
        &series,
    )?;
    println!("wrote {}, {}", json.display(), png.display());
    Ok(())
}
