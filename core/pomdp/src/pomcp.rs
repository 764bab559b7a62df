//! POMCP (Silver & Veness 2010): online Monte-Carlo tree search over a generative model, with a particle
//! belief at the root, UCB1 action selection and random rollouts. For models too large to solve offline.

use crate::Error;
use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

/// A generative model: sample a start state, and a step (s, a) → (s', o, r).
pub trait Generative {
    /// The state type.
    type State: Clone;
    /// Number of actions.
    fn n_actions(&self) -> usize;
    /// Discount γ.
    fn discount(&self) -> f64;
    /// Samples a state from the initial belief.
    fn sample_initial(&self, rng: &mut ChaCha8Rng) -> Self::State;
    /// Samples (s', o, r) for doing `a` in `s`; o is an observation index.
    fn step(&self, s: &Self::State, a: usize, rng: &mut ChaCha8Rng) -> (Self::State, usize, f64);
    /// The action of the rollout (default) policy in state `s`; uniformly random unless overridden with
    /// domain knowledge.
    fn rollout_action(&self, _s: &Self::State, rng: &mut ChaCha8Rng) -> usize {
        rng.gen_range(0..self.n_actions())
    }
}

impl Generative for crate::Pomdp {
    type State = usize;
    fn n_actions(&self) -> usize {
        crate::Pomdp::n_actions(self)
    }
    fn discount(&self) -> f64 {
        crate::Pomdp::discount(self)
    }
    fn sample_initial(&self, rng: &mut ChaCha8Rng) -> usize {
        self.initial().sample(rng)
    }
    fn step(&self, s: &usize, a: usize, rng: &mut ChaCha8Rng) -> (usize, usize, f64) {
        crate::Pomdp::step(self, *s, a, rng)
    }
}

/// POMCP settings.
#[derive(Clone, Debug)]
pub struct PomcpOptions {
    /// Simulations per decision.
    pub simulations: usize,
    /// UCB1 exploration constant (in reward units; roughly the range of returns).
    pub exploration: f64,
    /// Search and rollout depth.
    pub max_depth: usize,
    /// RNG seed.
    pub seed: u64,
}

impl Default for PomcpOptions {
    fn default() -> Self {
        PomcpOptions {
            simulations: 1000,
            exploration: 10.0,
            max_depth: 60,
            seed: 0,
        }
    }
}

#[derive(Default)]
struct ActionNode {
    visits: u32,
    value: f64,
    children: HashMap<usize, usize>,
}

struct BeliefNode<S> {
    visits: u32,
    actions: Vec<ActionNode>,
    particles: Vec<S>,
}

/// An online POMCP planner holding the search tree and the particle belief of the current history.
pub struct Pomcp<'g, G: Generative> {
    model: &'g G,
    opts: PomcpOptions,
    rng: ChaCha8Rng,
    nodes: Vec<BeliefNode<G::State>>,
    root: usize,
}

impl<'g, G: Generative> Pomcp<'g, G> {
    /// A planner at the initial belief (particles are drawn as simulations run).
    pub fn new(model: &'g G, opts: PomcpOptions) -> Self {
        let rng = ChaCha8Rng::seed_from_u64(opts.seed);
        let mut p = Pomcp {
            model,
            opts,
            rng,
            nodes: Vec::new(),
            root: 0,
        };
        p.root = p.new_node();
        p
    }

    fn new_node(&mut self) -> usize {
        let na = self.model.n_actions();
        self.nodes.push(BeliefNode {
            visits: 0,
            actions: (0..na).map(|_| ActionNode::default()).collect(),
            particles: Vec::new(),
        });
        self.nodes.len() - 1
    }

    /// Runs the simulations from the current belief and returns the action with the best value estimate.
    pub fn search(&mut self) -> usize {
        let fresh = self.nodes[self.root].particles.is_empty();
        for _ in 0..self.opts.simulations {
            let s = if fresh {
                self.model.sample_initial(&mut self.rng)
            } else {
                let ps = &self.nodes[self.root].particles;
                ps[self.rng.gen_range(0..ps.len())].clone()
            };
            let root = self.root;
            self.simulate(s, root, 0);
        }
        self.best_action(self.root, false)
    }

    fn best_action(&mut self, node: usize, explore: bool) -> usize {
        let n = &self.nodes[node];
        let logn = (n.visits.max(1) as f64).ln();
        let mut best = (f64::NEG_INFINITY, 0);
        let mut ties = 0;
        for (a, an) in n.actions.iter().enumerate() {
            let score = if an.visits == 0 {
                if explore {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                }
            } else if explore {
                an.value + self.opts.exploration * (logn / an.visits as f64).sqrt()
            } else {
                an.value
            };
            if score > best.0 {
                best = (score, a);
                ties = 1;
            } else if score == best.0 {
                ties += 1;
                if self.rng.gen_range(0..ties) == 0 {
                    best = (score, a);
                }
            }
        }
        best.1
    }

    fn rollout(&mut self, mut s: G::State, depth: usize) -> f64 {
        let (mut total, mut disc) = (0.0, 1.0);
        for _ in depth..self.opts.max_depth {
            let a = self.model.rollout_action(&s, &mut self.rng);
            let (s2, _, r) = self.model.step(&s, a, &mut self.rng);
            total += disc * r;
            disc *= self.model.discount();
            s = s2;
        }
        total
    }

    fn simulate(&mut self, s: G::State, node: usize, depth: usize) -> f64 {
        if depth >= self.opts.max_depth {
            return 0.0;
        }
        if depth > 0 {
            self.nodes[node].particles.push(s.clone());
        }
        let a = self.best_action(node, true);
        let (s2, o, r) = self.model.step(&s, a, &mut self.rng);
        let child = self.nodes[node].actions[a].children.get(&o).copied();
        let future = match child {
            Some(c) => self.simulate(s2, c, depth + 1),
            None => {
                let c = self.new_node();
                self.nodes[node].actions[a].children.insert(o, c);
                self.nodes[c].particles.push(s2.clone());
                self.rollout(s2, depth + 1)
            }
        };
        let q = r + self.model.discount() * future;
        let n = &mut self.nodes[node];
        n.visits += 1;
        let an = &mut n.actions[a];
        an.visits += 1;
        an.value += (q - an.value) / an.visits as f64;
        q
    }

    /// Moves the root to the history extended by (`action`, `observation`), keeping that subtree. If the
    /// subtree has no particles, it is refilled by rejection sampling from the old root's particles.
    pub fn update(&mut self, action: usize, observation: usize) -> Result<(), Error> {
        let next = self.nodes[self.root].actions[action]
            .children
            .get(&observation)
            .copied();
        let old_particles = std::mem::take(&mut self.nodes[self.root].particles);
        let node = match next {
            Some(c) => c,
            None => self.new_node(),
        };
        if self.nodes[node].particles.is_empty() {
            let source: Vec<G::State> = if old_particles.is_empty() {
                (0..self.opts.simulations.max(100))
                    .map(|_| self.model.sample_initial(&mut self.rng))
                    .collect()
            } else {
                old_particles
            };
            for _ in 0..source.len() * 20 {
                let s = &source[self.rng.gen_range(0..source.len())];
                let (s2, o, _) = self.model.step(s, action, &mut self.rng);
                if o == observation {
                    self.nodes[node].particles.push(s2);
                    if self.nodes[node].particles.len() >= self.opts.simulations.max(100) {
                        break;
                    }
                }
            }
            if self.nodes[node].particles.is_empty() {
                return Err(Error::ParticleDepletion {
                    action,
                    observation,
                });
            }
        }
        self.root = node;
        Ok(())
    }
}
