//! One run of the loop of paper A's Fig. 1 in one room: the semantic map's posterior is the prior of the
//! room's POMDP-IR, the controller perceives and moves until its policy says `doNothing`, and every new view
//! becomes `seen/4` evidence in the map.

use pomdp::ir::joint_action;
use pomdp::solver::Clock;
use pomdp::{solve, Belief, SolverOptions};
use semanticmap::{KnowledgeBase, Observation, RoomModel};
use serde::Serialize;
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};
use std::time::Duration;

use crate::model::{PlannerConfig, RoomAction, RoomPomdp};
use crate::world::Robot;
use crate::Error;

/// One step of a run.
#[derive(Clone, Debug, Serialize)]
pub struct StepRecord {
    /// The domain action taken (`move(w)`, `perceive`, `doNothing`).
    pub action: String,
    /// The robot's waypoint after the action.
    pub waypoint: String,
    /// For a new view: which objects the detector reported.
    pub detections: Option<Vec<bool>>,
    /// Each object's belief over the room's locations after the step.
    pub beliefs: Vec<Vec<f64>>,
}

/// Everything a run did and ended with.
#[derive(Clone, Debug, Serialize)]
pub struct RunRecord {
    /// The room searched.
    pub room: String,
    /// The run's time on the knowledge base's clock.
    pub time: i64,
    /// The objects, in belief order.
    pub objects: Vec<String>,
    /// The location values (the room's places, then `none`).
    pub locations: Vec<String>,
    /// Each object's belief at the start of the run (the map's posterior).
    pub initial_beliefs: Vec<Vec<f64>>,
    /// The steps (domain actions before `doNothing`).
    pub steps: Vec<StepRecord>,
    /// Waypoints visited, starting at the entrance.
    pub path: Vec<String>,
    /// The final committed answer per object (`None` = no location above β).
    pub answer: Vec<Option<String>>,
    /// Number of POMDP states.
    pub n_states: usize,
    /// CPU seconds of all the solves of this run's room model (from the initial belief and after every new
    /// view), each counted at its own cost even when another run already solved it and the cache served it:
    /// the planning time of the run on its own.
    pub solve_seconds: f64,
    /// Wall-clock seconds of those solves.
    pub solve_wall_seconds: f64,
    /// How many solves the run used.
    pub n_solves: usize,
    /// Solver bounds at the initial belief.
    pub bounds: (f64, f64),
    /// Every solve stopped at the target gap or after `max_trials` trials (a fixed amount of work,
    /// reproducible); false when the time cap stopped one first (the policy then depends on the machine's
    /// speed).
    pub within_work_limit: bool,
}

impl RunRecord {
    /// The belief of every object at the end of the run.
    pub fn final_beliefs(&self) -> &[Vec<f64>] {
        self.steps
            .last()
            .map_or(&self.initial_beliefs, |s| &s.beliefs)
    }

    /// P(object `object` is at `location`) at the end of the run.
    pub fn final_probability(&self, object: &str, location: &str) -> f64 {
        let (Some(i), Some(l)) = (
            self.objects.iter().position(|o| o == object),
            self.locations.iter().position(|x| x == location),
        ) else {
            return 0.0;
        };
        self.final_beliefs()[i][l]
    }

    /// The waypoints at which the robot perceived, in order.
    pub fn perceived_at(&self) -> Vec<&str> {
        self.steps
            .iter()
            .filter(|s| s.action == "perceive")
            .map(|s| s.waypoint.as_str())
            .collect()
    }
}

/// A solved room policy with its solver bounds and solve time.
struct Plan {
    policy: pomdp::AlphaPolicy,
    bounds: (f64, f64),
    seconds: f64,
    wall_seconds: f64,
    within_work_limit: bool,
}

/// A plan's key: the room, the exact prior and occlusion belief its model was built from, and the exact
/// belief it was solved from (bit patterns).
type PlanKey = (String, Vec<u64>);

/// Policies already computed, keyed by room, exact prior and the belief solved from: runs that reach the
/// same belief (every first run starts from the uniform prior) reuse one solve. Shareable between threads.
#[derive(Default)]
pub struct PlanCache {
    plans: Mutex<HashMap<PlanKey, Arc<OnceLock<Arc<Plan>>>>>,
}

impl PlanCache {
    /// An empty cache.
    pub fn new() -> PlanCache {
        PlanCache::default()
    }

    /// The plan of room `room`'s model `rp` (built from the numbers `model_key`) solved from belief `b`.
    fn get_or_solve(
        &self,
        room: &str,
        model_key: &[f64],
        rp: &RoomPomdp,
        b: &Belief,
        cfg: &PlannerConfig,
    ) -> Result<Arc<Plan>, Error> {
        let key = (
            room.to_string(),
            model_key
                .iter()
                .map(|x| x.to_bits())
                .chain(b.idx.iter().map(|&s| s as u64))
                .chain(b.p.iter().map(|x| x.to_bits()))
                .collect::<Vec<_>>(),
        );
        // One slot per key, filled once: threads asking for the same plan wait for a single solve, while
        // different plans are solved in parallel.
        let slot = self
            .plans
            .lock()
            .expect("plan cache lock")
            .entry(key)
            .or_default()
            .clone();
        if let Some(plan) = slot.get() {
            return Ok(plan.clone());
        }
        let model = rp.with_belief(b)?;
        Ok(slot
            .get_or_init(|| Arc::new(solve_room(&model, cfg)))
            .clone())
    }
}

fn solve_room(rp: &RoomPomdp, cfg: &PlannerConfig) -> Plan {
    let opts = SolverOptions {
        timeout: Duration::from_secs_f64(cfg.solve_timeout),
        clock: Clock::ThreadCpu,
        target_gap: cfg.target_gap,
        target_lower: None,
        progress_interval: Duration::from_secs(3600),
        max_trials: Some(cfg.max_trials),
    };
    let solution = solve(&rp.model, &opts, &mut |_| {});
    let (lower, upper) = (solution.progress.lower, solution.progress.upper);
    Plan {
        policy: solution.policy,
        bounds: (lower, upper),
        seconds: solution.progress.elapsed,
        wall_seconds: solution.progress.wall,
        within_work_limit: upper - lower <= cfg.target_gap
            || solution.progress.n_trials >= cfg.max_trials,
    }
}

/// Solves the room's POMDP-IR from `kb`'s posterior at the current time and runs it on `robot` (a simulated
/// [`crate::World`] or a real robot); every new
/// view is added to `kb` as evidence (time = the knowledge base's clock). Policies come from `cache` when a
/// run with the same room and prior was solved before. Returns the run and the final
/// joint location belief (same layout as [`KnowledgeBase::joint_location_posterior`]).
pub fn run_room(
    kb: &mut KnowledgeBase,
    room_name: &str,
    robot: &mut dyn Robot,
    cfg: &PlannerConfig,
    cache: &PlanCache,
) -> Result<(RunRecord, Vec<f64>), Error> {
    let room = RoomModel::from_kb(kb, room_name)?;
    let names: Vec<String> = room.objects.iter().map(|o| o.name.clone()).collect();
    let prior = kb.joint_location_posterior(room_name, &names, &room.location_names(), kb.now())?;
    let hidden = kb.hidden_posterior(&room, kb.now())?;
    let rp = RoomPomdp::build_with_occlusion(&room, cfg, &prior, &hidden)?;
    // The model is fixed by the prior and the occlusion belief: both go into the plan's key.
    let model_key: Vec<f64> = prior.iter().chain(hidden.table()).copied().collect();
    let time = kb.now();
    let mut record_view = |viewpoint: &str, seen: &[bool]| {
        for (o, &s) in names.iter().zip(seen) {
            kb.add_observation(Observation {
                object: o.clone(),
                viewpoint: viewpoint.to_string(),
                time,
                seen: s,
            });
        }
    };
    let (mut record, joint) = execute(
        &rp,
        &mut |b: &Belief| cache.get_or_solve(room_name, &model_key, &rp, b, cfg),
        true,
        robot,
        cfg,
        &mut record_view,
    )?;
    record.time = time;
    Ok((record, joint))
}

/// Solves a POMDP-IR that is not tied to the knowledge base (e.g. one flat model over several rooms) once,
/// from its initial belief, and runs that one offline policy on `robot` (no re-solving after views: a flat
/// model's solve is the cost being measured). Returns the run and its final joint location belief.
pub fn solve_and_run(
    rp: &RoomPomdp,
    robot: &mut dyn Robot,
    cfg: &PlannerConfig,
) -> Result<(RunRecord, Vec<f64>), Error> {
    let plan = Arc::new(solve_room(rp, cfg));
    execute(
        rp,
        &mut |_| Ok(plan.clone()),
        false,
        robot,
        cfg,
        &mut |_, _| {},
    )
}

/// Runs the controller on `robot` until its policy says doNothing; `on_view(viewpoint, detections)` is
/// called for every new view. `plan_at(b)` solves the room's model from belief `b`: once at the start, and,
/// if `replan`, again after every new view (receding horizon), so every decision comes from a policy solved
/// at the belief where it is taken. An offline policy's quality is good near the beliefs its solve sampled
/// and poor far from them, and a run soon reaches beliefs a fixed-work solve from the prior never sampled.
fn execute(
    rp: &RoomPomdp,
    plan_at: &mut dyn FnMut(&Belief) -> Result<Arc<Plan>, Error>,
    replan: bool,
    robot: &mut dyn Robot,
    cfg: &PlannerConfig,
    on_view: &mut dyn FnMut(&str, &[bool]),
) -> Result<(RunRecord, Vec<f64>), Error> {
    let room = &rp.room;
    let names: Vec<String> = room.objects.iter().map(|o| o.name.clone()).collect();
    let locations = room.location_names();
    robot.start_run();
    let marginals = |b: &pomdp::Belief| {
        (0..names.len())
            .map(|i| rp.marginal(b, i))
            .collect::<Vec<_>>()
    };
    let mut b = rp.model.initial().clone();
    let mut plan = plan_at(&b)?;
    let mut record = RunRecord {
        room: room.name.clone(),
        time: 0,
        objects: names.clone(),
        locations: locations.clone(),
        initial_beliefs: marginals(&b),
        steps: Vec::new(),
        path: vec![room.waypoints[room.entrance].name.clone()],
        answer: Vec::new(),
        n_states: rp.model.n_states(),
        solve_seconds: plan.seconds,
        solve_wall_seconds: plan.wall_seconds,
        n_solves: 1,
        bounds: plan.bounds,
        within_work_limit: plan.within_work_limit,
    };
    let mut at = room.entrance;
    let mut viewed = 0u32;
    let mut last = None;
    for _ in 0..cfg.max_steps {
        let a = plan
            .policy
            .action(&b)
            .ok_or_else(|| Error::Pomdp("the solver returned an empty policy".into()))?;
        last = Some(a);
        let mut detections = None;
        let o = match rp.action(a) {
            RoomAction::DoNothing => break,
            // An action that changes nothing leaves the belief where it is, so a stationary policy would
            // repeat it forever: it means the same as doNothing, and the run ends.
            RoomAction::Move(w) if w == at => break,
            RoomAction::Move(w) => {
                robot.move_to(room, w)?;
                at = w;
                record.path.push(room.waypoints[w].name.clone());
                rp.nothing_new()
            }
            RoomAction::Perceive => {
                let Some(k) = rp.viewpoint_index(at).filter(|&k| viewed >> k & 1 == 0) else {
                    // A repeated view (or none) shows nothing new.
                    break;
                };
                viewed |= 1 << k;
                let seen = robot
                    .view(room, at)?
                    .ok_or_else(|| Error::Room("a viewpoint views no place".into()))?;
                on_view(&room.waypoints[at].name, &seen);
                let o = RoomPomdp::observation_index(&seen);
                detections = Some(seen);
                o
            }
        };
        b = rp
            .model
            .update(&b, a, o)
            .ok_or_else(|| Error::Pomdp("an observation of probability zero".into()))?
            .0;
        if replan && detections.is_some() {
            plan = plan_at(&b)?;
            record.solve_seconds += plan.seconds;
            record.solve_wall_seconds += plan.wall_seconds;
            record.n_solves += 1;
            record.within_work_limit &= plan.within_work_limit;
        }
        record.steps.push(StepRecord {
            action: rp.model.action_names()[a].clone(),
            waypoint: room.waypoints[at].name.clone(),
            detections,
            beliefs: marginals(&b),
        });
    }
    let commits = joint_action(&rp.model, last.unwrap_or(0), &b).commits;
    record.answer = commits
        .iter()
        .map(|c| c.map(|l| locations[l].clone()))
        .collect();
    let joint = rp.joint_locations(&b);
    Ok((record, joint))
}
