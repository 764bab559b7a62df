//! The per-room POMDP-IR (paper A §III-C; spec/models.md §2), built from a [`RoomModel`].
//!
//! State: the robot's waypoint × which viewpoints were already looked from in this run × whether the last
//! action was a new view × one location variable per object (the room's places ∪ {none}). Transitions are
//! deterministic. Actions: `move(w)` per waypoint (cost 0.5), `perceive` (cost 0.1), `doNothing` (cost 0;
//! the run ends). Every object adds POMDP-IR commit/null actions with β = r_i/(r_c + r_i) (default 0.9),
//! chosen greedily per belief point by the `pomdp` crate's backup.
//!
//! The episode (interpretation of paper A's "doNothing indicates the end of a searching episode"): the run
//! ends with `doNothing`, which is the model's final action (`Pomdp::with_final_actions`), and the commit
//! choices it carries are the run's answer, rewarded once: +r_c per object committed to its true location,
//! −r_i per wrong commit. Moves and views earn no information reward. So a run's return is
//! −(costs of its moves and views) + γ^T·(the answer's expected reward), and a view is worth taking iff it
//! raises the answer's expected reward by more than it costs. (Plain POMDP-IR rewards the commits at every
//! step; with `doNothing` a zero-cost self-loop that is r_c/(1 − γ) = 20 r_c for the final answer, which
//! makes any extra certainty worth far more than the moves and views that buy it: the robot over-searches
//! once its beliefs are past β. It also slows the solver, whose bounds at that self-loop close only by
//! a factor γ per backup.) r_c sets how much a certain answer is worth against the costs; see
//! [`PlannerConfig::commit_reward`].
//!
//! Observation model (interpretation): a view of a place from a viewpoint is persistent within a run — the
//! same view shows the same thing — so only the first `perceive` at a viewpoint is informative; a second
//! one returns the "nothing new" observation. A view reports each object independently: an object at the
//! viewed place is reported with the detector's true-positive rate unless a larger object at the same place
//! hides it, in which case, or when it is elsewhere, it is reported at the false-positive rate. Occlusion is
//! a property of the arrangement and the viewpoint: the map's `hides(Z, X, W)` has no time, its prior is
//! `occlusion_max·(1 − V_small/V_large)`, and the opposite viewpoint is a separate draw, which is what makes
//! the planner walk around a table. Because it persists across runs, the map learns it: a view where the
//! cereal box was seen and the coke was not makes "the coke is hidden from there" more likely, and the next
//! run's model uses, per viewpoint k, object i and location combination c, the map's posterior
//! P(i hidden from k | c, evidence) ([`HiddenBelief`], [`semanticmap::KnowledgeBase::hidden_posterior`]) as the
//! occlusion probability of its first view from k. That keeps the controller's belief equal to the map's
//! posterior exactly: a run views each viewpoint once, and given the locations the occlusions of different
//! viewpoints are independent. (The detector's errors, in contrast, are drawn afresh in every run.)
//!
//! The robot's waypoint, the set of views taken and the fresh bit are always known to the robot. The
//! waypoint is declared to the solver as its observed class (SARSOP's MOMDP grouping of α-vectors).

use pomdp::{Belief, InfoVariable, Pomdp, PomdpSpec};
use semanticmap::{HiddenBelief, RoomModel};

use crate::Error;

/// The planner's free constants.
#[derive(Clone, Debug)]
pub struct PlannerConfig {
    /// Cost of a `move` action (paper: 0.5).
    pub move_cost: f64,
    /// Cost of a `perceive` action (paper: 0.1).
    pub perceive_cost: f64,
    /// r_c: reward of a final answer committing to an object's true location (given once, with
    /// `doNothing`; a wrong commit costs r_i = r_c·β/(1 − β)). Default 2.4: a certain answer about one
    /// object is worth one sweep of a room with four viewpoints (4 × (move 0.5 + perceive 0.1)), i.e. the
    /// robot would look from every viewpoint of a paper-sized room once to settle one object, not more.
    pub commit_reward: f64,
    /// β: commit(l) is chosen iff b(l) > β (paper: 0.9); r_i = r_c·β/(1 − β).
    pub beta: f64,
    /// Discount factor γ.
    pub discount: f64,
    /// Largest model the builder accepts (number of states).
    pub max_states: usize,
    /// Safety cap on one solve (CPU seconds of the solving thread). Room solves stop after `max_trials`
    /// trials or at `target_gap`, a fixed amount of work, so they are reproducible; only a solve stopped by
    /// this cap (reported as `within_work_limit = false`) depends on the machine's speed.
    pub solve_timeout: f64,
    /// The solver stops when its bounds at the initial belief are this close.
    pub target_gap: f64,
    /// The solver stops after this many sampling trials (a fixed amount of work: runs are reproducible).
    /// Default 1500: a kitchen solve then takes ≈0.1–0.25 s CPU, and all the solves of one run (one from
    /// the prior and one after every new view) stay under 1 s.
    pub max_trials: usize,
    /// Longest run (domain actions) the controller executes before stopping.
    pub max_steps: usize,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        PlannerConfig {
            move_cost: 0.5,
            perceive_cost: 0.1,
            commit_reward: 2.4,
            beta: 0.9,
            discount: 0.95,
            max_states: 200_000,
            solve_timeout: 10.0,
            target_gap: 0.01,
            max_trials: 1500,
            max_steps: 40,
        }
    }
}

/// What an action does, decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RoomAction {
    /// Go to waypoint `w`.
    Move(usize),
    /// Look at the place in view.
    Perceive,
    /// End the run.
    DoNothing,
}

/// A decoded state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RoomState {
    /// The robot's waypoint.
    pub waypoint: usize,
    /// Bit k set: viewpoint k (index into [`RoomModel::viewpoints`]) was already looked from.
    pub viewed: u32,
    /// The last action was a new view (its observation is informative).
    pub fresh: bool,
    /// Location index of every object.
    pub locations: Vec<usize>,
}

/// A room's POMDP-IR with its state encoding.
#[derive(Clone)]
pub struct RoomPomdp {
    /// The model (with its information-reward variables and initial belief).
    pub model: Pomdp,
    /// The room it was built from.
    pub room: RoomModel,
    codec: StateCodec,
}

impl RoomPomdp {
    /// Number of states the room's model would have (checked before building).
    pub fn state_count(room: &RoomModel) -> f64 {
        let v = room.viewpoints().len() as f64;
        room.waypoints.len() as f64
            * 2f64.powf(v)
            * 2.0
            * ((room.places.len() + 1) as f64).powi(room.objects.len() as i32)
    }

    /// Builds the POMDP-IR of `room` with the robot at the entrance, nothing viewed yet, the object
    /// locations distributed as `joint_prior` (mixed radix over [`RoomModel::location_names`], first object
    /// slowest, as [`semanticmap::KnowledgeBase::joint_location_posterior`] returns it) and the occlusions at their
    /// prior probabilities (nothing learnt about them yet).
    pub fn build(
        room: &RoomModel,
        cfg: &PlannerConfig,
        joint_prior: &[f64],
    ) -> Result<RoomPomdp, Error> {
        Self::build_with_occlusion(room, cfg, joint_prior, &HiddenBelief::prior(room))
    }

    /// As [`RoomPomdp::build`], with what is known about the occlusions: a view from viewpoint k hides
    /// object i (if at the viewed place) with probability `hidden.get(k, i, c)` for location combination c
    /// (the map's posterior, [`semanticmap::KnowledgeBase::hidden_posterior`]).
    pub fn build_with_occlusion(
        room: &RoomModel,
        cfg: &PlannerConfig,
        joint_prior: &[f64],
        hidden: &HiddenBelief,
    ) -> Result<RoomPomdp, Error> {
        let n = Self::state_count(room);
        if n > cfg.max_states as f64 {
            return Err(Error::Pomdp(format!(
                "room {}: {n:.3e} states exceed the limit of {} (max_states)",
                room.name, cfg.max_states
            )));
        }
        if !(cfg.beta > 0.0 && cfg.beta < 1.0) || cfg.commit_reward <= 0.0 {
            return Err(Error::Pomdp(format!(
                "need 0 < beta < 1 and commit_reward > 0 (beta {}, commit_reward {})",
                cfg.beta, cfg.commit_reward
            )));
        }
        let viewpoints = room.viewpoints();
        if viewpoints.len() > 24 {
            return Err(Error::Pomdp(format!(
                "room {}: too many viewpoints ({})",
                room.name,
                viewpoints.len()
            )));
        }
        let n_loc = room.places.len() + 1;
        let m = room.objects.len();
        let n_combos = n_loc.pow(m as u32);
        if joint_prior.len() != n_combos {
            return Err(Error::Pomdp(format!(
                "prior has {} entries, the room needs {n_combos}",
                joint_prior.len()
            )));
        }
        if hidden.table().len() != viewpoints.len() * m * n_combos {
            return Err(Error::Pomdp(format!(
                "occlusion belief has {} entries, the room needs {}",
                hidden.table().len(),
                viewpoints.len() * m * n_combos
            )));
        }
        let codec = StateCodec {
            viewpoints,
            n_loc,
            n_combos,
            n_objects: m,
        };
        let ns = n as usize;
        let n_obs = (1usize << m) + 1;
        let nothing_new = n_obs - 1;
        let mut actions: Vec<String> = room
            .waypoints
            .iter()
            .map(|w| format!("move({})", w.name))
            .collect();
        actions.push("perceive".into());
        actions.push("doNothing".into());
        let mut observations: Vec<String> = (0..(1usize << m))
            .map(|bits| {
                let seen: Vec<&str> = (0..m)
                    .filter(|i| bits >> i & 1 == 1)
                    .map(|i| room.objects[i].name.as_str())
                    .collect();
                format!("seen[{}]", seen.join(","))
            })
            .collect();
        observations.push("nothing_new".into());
        let states: Vec<String> = (0..ns).map(|s| state_name(room, &codec, s)).collect();
        let decoded: Vec<RoomState> = (0..ns).map(|s| codec.decode(s)).collect();
        let mut transitions = Vec::with_capacity(actions.len());
        let mut observation_probs = Vec::with_capacity(actions.len());
        let mut rewards = Vec::with_capacity(actions.len());
        for a in 0..actions.len() {
            let act = decode_action(room, a);
            let mut t = Vec::with_capacity(ns);
            let mut o = Vec::with_capacity(ns);
            for st in &decoded {
                let mut next = st.clone();
                next.fresh = false;
                match act {
                    RoomAction::Move(w) => next.waypoint = w,
                    RoomAction::Perceive => {
                        if let Some(k) = codec.viewpoints.iter().position(|&v| v == st.waypoint) {
                            if st.viewed >> k & 1 == 0 {
                                next.viewed |= 1 << k;
                                next.fresh = true;
                            }
                        }
                    }
                    RoomAction::DoNothing => {}
                }
                t.push(vec![(codec.encode(&next), 1.0)]);
                // O(o | s' = st, a).
                let view = room.waypoints[st.waypoint].views.filter(|_| st.fresh);
                if let (RoomAction::Perceive, Some(place)) = (act, view) {
                    let k = codec
                        .viewpoints
                        .iter()
                        .position(|&v| v == st.waypoint)
                        .expect("a waypoint that views a place is a viewpoint");
                    let combo = codec.combo(&st.locations);
                    let p: Vec<f64> = (0..m)
                        .map(|i| {
                            let h = hidden.get(k, i, combo);
                            room.detection_probability(i, place, &st.locations, h)
                        })
                        .collect();
                    let row: Vec<(usize, f64)> = (0..(1usize << m))
                        .map(|bits| {
                            let q: f64 = (0..m)
                                .map(|i| if bits >> i & 1 == 1 { p[i] } else { 1.0 - p[i] })
                                .product();
                            (bits, q)
                        })
                        .filter(|&(_, q)| q > 0.0)
                        .collect();
                    o.push(row);
                } else {
                    o.push(vec![(nothing_new, 1.0)]);
                }
            }
            let cost = match act {
                RoomAction::Move(_) => -cfg.move_cost,
                RoomAction::Perceive => -cfg.perceive_cost,
                RoomAction::DoNothing => 0.0,
            };
            transitions.push(t);
            observation_probs.push(o);
            rewards.push(vec![cost; ns]);
        }
        let n_actions = actions.len();
        let spec = PomdpSpec {
            states,
            actions,
            observations,
            discount: cfg.discount,
            transitions,
            observation_probs,
            rewards,
            initial: None,
        };
        let penalty = cfg.commit_reward * cfg.beta / (1.0 - cfg.beta);
        let info: Vec<InfoVariable> = (0..m)
            .map(|i| InfoVariable {
                name: room.objects[i].name.clone(),
                value_names: room.location_names(),
                state_value: decoded.iter().map(|s| s.locations[i] as u32).collect(),
                reward_correct: cfg.commit_reward,
                penalty_incorrect: penalty,
            })
            .collect();
        let start = RoomState {
            waypoint: room.entrance,
            viewed: 0,
            fresh: false,
            locations: vec![0; m],
        };
        let mut dense = vec![0.0; ns];
        for (c, &p) in joint_prior.iter().enumerate() {
            let mut st = start.clone();
            st.locations = codec.combo_locations(c);
            dense[codec.encode(&st)] = p;
        }
        let initial = Belief::from_dense(&dense)
            .ok_or_else(|| Error::Pomdp("the prior is all zero".into()))?;
        // The robot always knows its waypoint: one observed class per waypoint.
        let classes: Vec<u32> = (0..ns).map(|s| codec.decode(s).waypoint as u32).collect();
        let model = Pomdp::new(spec)
            .and_then(|p| p.with_info_variables(info))
            .and_then(|p| p.with_observed_classes(classes))
            // The run ends with doNothing, and the commits it carries are the run's answer.
            .and_then(|p| {
                p.with_final_actions(
                    (0..n_actions)
                        .map(|a| decode_action(room, a) == RoomAction::DoNothing)
                        .collect(),
                )
            })
            .and_then(|p| p.with_initial(initial))
            .map_err(|e| Error::Pomdp(e.to_string()))?;
        Ok(RoomPomdp {
            model,
            room: room.clone(),
            codec,
        })
    }

    /// The same model with `b` as its initial belief (to solve it again from where a run has got to).
    pub fn with_belief(&self, b: &Belief) -> Result<RoomPomdp, Error> {
        let mut rp = self.clone();
        rp.model = rp
            .model
            .with_initial(b.clone())
            .map_err(|e| Error::Pomdp(e.to_string()))?;
        Ok(rp)
    }

    /// Decodes an action index.
    pub fn action(&self, a: usize) -> RoomAction {
        decode_action(&self.room, a)
    }

    /// The observation index of a view's detections (`seen[i]` = object i reported).
    pub fn observation_index(seen: &[bool]) -> usize {
        seen.iter()
            .enumerate()
            .filter(|(_, &s)| s)
            .map(|(i, _)| 1usize << i)
            .sum()
    }

    /// The "nothing new" observation (after moves, doNothing and repeated views).
    pub fn nothing_new(&self) -> usize {
        1usize << self.room.objects.len()
    }

    /// Index of waypoint `w` among the viewpoints, if it views a place.
    pub fn viewpoint_index(&self, w: usize) -> Option<usize> {
        self.codec.viewpoints.iter().position(|&v| v == w)
    }

    /// The state index of a decoded state.
    pub fn encode(&self, s: &RoomState) -> usize {
        self.codec.encode(s)
    }

    /// Decodes a state index.
    pub fn decode(&self, s: usize) -> RoomState {
        self.codec.decode(s)
    }

    /// The marginal of object `i`'s location under belief `b` (over [`RoomModel::location_names`]).
    pub fn marginal(&self, b: &Belief, i: usize) -> Vec<f64> {
        self.model.info_variables()[i].marginal(b)
    }

    /// The joint distribution of the object locations under `b` (same layout as the prior).
    pub fn joint_locations(&self, b: &Belief) -> Vec<f64> {
        let mut j = vec![0.0; self.codec.n_combos];
        for (&s, &p) in b.idx.iter().zip(&b.p) {
            j[s as usize % self.codec.n_combos] += p;
        }
        j
    }
}

fn decode_action(room: &RoomModel, a: usize) -> RoomAction {
    let nw = room.waypoints.len();
    if a < nw {
        RoomAction::Move(a)
    } else if a == nw {
        RoomAction::Perceive
    } else {
        RoomAction::DoNothing
    }
}

/// The mixed-radix state layout: ((waypoint, viewed bits), fresh bit), then the location combination.
#[derive(Clone)]
struct StateCodec {
    viewpoints: Vec<usize>,
    n_loc: usize,
    n_combos: usize,
    n_objects: usize,
}

impl StateCodec {
    fn combo(&self, locations: &[usize]) -> usize {
        locations.iter().fold(0, |acc, &l| acc * self.n_loc + l)
    }

    fn combo_locations(&self, mut c: usize) -> Vec<usize> {
        let m = self.n_objects;
        let mut l = vec![0; m];
        for i in (0..m).rev() {
            l[i] = c % self.n_loc;
            c /= self.n_loc;
        }
        l
    }

    fn encode(&self, s: &RoomState) -> usize {
        let combo = self.combo(&s.locations);
        ((s.waypoint << self.viewpoints.len() | s.viewed as usize) * 2 + s.fresh as usize)
            * self.n_combos
            + combo
    }

    fn decode(&self, s: usize) -> RoomState {
        let combo = s % self.n_combos;
        let rest = s / self.n_combos;
        let fresh = rest % 2 == 1;
        let rest = rest / 2;
        let nv = self.viewpoints.len();
        RoomState {
            waypoint: rest >> nv,
            viewed: (rest & ((1 << nv) - 1)) as u32,
            fresh,
            locations: self.combo_locations(combo),
        }
    }
}

fn state_name(room: &RoomModel, codec: &StateCodec, s: usize) -> String {
    let st = codec.decode(s);
    let locs = room.location_names();
    let l: Vec<String> = st
        .locations
        .iter()
        .zip(&room.objects)
        .map(|(&x, o)| format!("{}={}", o.name, locs[x]))
        .collect();
    format!(
        "at={} viewed={:b} fresh={} {}",
        room.waypoints[st.waypoint].name,
        st.viewed,
        st.fresh as u8,
        l.join(" ")
    )
}
