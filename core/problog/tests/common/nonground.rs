//! Seeded random *non-ground* ProbLog programs: rule heads with variables that the body may or
//! may not bind, `=`, `==`, `\==`, `is`, type tests (`var/1`, `nonvar/1`, `ground/1`), negation
//! of non-ground goals over lower predicates, recursion, and non-ground queries. These are the
//! programs where answers depend on how calls are tabled and cached (issue #19: `fill/2`).

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const CONSTS: [&str; 4] = ["a", "b", "unknown", "1"];
const VARS: [&str; 3] = ["A", "B", "C"];

struct Gen {
    rng: ChaCha8Rng,
    out: String,
    /// Probabilistic 0-ary facts.
    flags: Vec<String>,
    /// Predicates p0, p1, … with their arities.
    arities: Vec<usize>,
}

impl Gen {
    fn pick<'a>(&mut self, xs: &'a [&'a str]) -> &'a str {
        xs.choose(&mut self.rng).expect("non-empty")
    }

    fn arg(&mut self, head_vars: usize) -> String {
        if self.rng.gen_bool(0.75) {
            VARS[self.rng.gen_range(0..head_vars.max(1))].to_string()
        } else {
            self.pick(&CONSTS).to_string()
        }
    }

    fn call(&mut self, pred: usize, head_vars: usize) -> String {
        let arity = self.arities[pred];
        if arity == 0 {
            return format!("p{pred}");
        }
        // No variable twice in one call: ProbLog 2.3.0 loses the aliasing between two argument
        // positions of a call when a clause head binds one of them (README, "Where we knowingly
        // differ").
        let mut args: Vec<String> = Vec::new();
        for _ in 0..arity {
            let a = self.arg(head_vars + 1);
            if args.contains(&a) {
                args.push(self.pick(&CONSTS).to_string());
            } else {
                args.push(a);
            }
        }
        format!("p{pred}({})", args.join(","))
    }

    /// One body goal of a clause of predicate `me` whose head has `hv` distinct variables.
    fn goal(&mut self, me: usize, hv: usize) -> String {
        let v = |g: &mut Gen| VARS[g.rng.gen_range(0..(hv + 1).min(VARS.len()))].to_string();
        match self.rng.gen_range(0..14) {
            0 | 1 => self.flags.choose(&mut self.rng).expect("flags").clone(),
            2 => format!("{} = {}", v(self), self.pick(&CONSTS)),
            3 => format!("{} = {}", v(self), v(self)),
            4 => format!("{} == {}", v(self), self.pick(&CONSTS)),
            5 => format!("{} \\== {}", v(self), self.pick(&CONSTS)),
            6 => format!("{} == {}", v(self), v(self)),
            7 => {
                let t = ["var", "nonvar", "ground"][self.rng.gen_range(0..3)];
                format!("{t}({})", v(self))
            }
            8 => format!("{} is {} + 1", v(self), self.rng.gen_range(0..3)),
            9 => format!("e({})", v(self)),
            10 if me > 0 => {
                let q = self.rng.gen_range(0..me);
                format!("\\+ {}", self.call(q, hv))
            }
            11 if self.rng.gen_bool(0.5) => {
                let q = self.rng.gen_range(0..self.arities.len());
                self.call(q, hv)
            }
            _ if me > 0 => {
                let q = self.rng.gen_range(0..me);
                self.call(q, hv)
            }
            _ => format!("{} = {}", v(self), self.pick(&CONSTS)),
        }
    }
}

/// The random non-ground program for `seed`.
pub fn program(seed: u64) -> String {
    let mut g = Gen {
        rng: ChaCha8Rng::seed_from_u64(seed),
        out: format!("% random non-ground program, seed {seed}\n"),
        flags: Vec::new(),
        arities: Vec::new(),
    };
    let probs = ["0.1", "0.2", "0.3", "0.5", "0.7", "0.8", "0.9"];
    for i in 0..g.rng.gen_range(2..4) {
        let p = g.pick(&probs).to_string();
        g.out.push_str(&format!("{p}::f{i}. "));
        g.flags.push(format!("f{i}"));
    }
    let pe = g.pick(&probs).to_string();
    let pe2 = g.pick(&probs).to_string();
    g.out
        .push_str(&format!("\n{pe}::e(a). {pe2}::e(unknown). e(1).\n"));
    let npreds = g.rng.gen_range(2..5);
    g.arities = (0..npreds).map(|_| g.rng.gen_range(0..3)).collect();
    for me in 0..npreds {
        let arity = g.arities[me];
        for _ in 0..g.rng.gen_range(1..4) {
            // Head: variables (possibly repeated) and constants.
            let hv = g.rng.gen_range(1..=arity.max(1));
            let head_args: Vec<String> = (0..arity)
                .map(|i| {
                    if i < hv && g.rng.gen_bool(0.85) {
                        VARS[i].to_string()
                    } else {
                        g.arg(hv)
                    }
                })
                .collect();
            let head = if arity == 0 {
                format!("p{me}")
            } else {
                format!("p{me}({})", head_args.join(","))
            };
            let n = g.rng.gen_range(1..4);
            let body: Vec<String> = (0..n).map(|_| g.goal(me, hv)).collect();
            g.out.push_str(&format!("{head} :- {}.\n", body.join(", ")));
        }
    }
    // One or two queries on distinct predicates, usually non-ground.
    let mut qs: Vec<usize> = (0..npreds).collect();
    qs.shuffle(&mut g.rng);
    for &q in qs.iter().take(g.rng.gen_range(1..3)) {
        let arity = g.arities[q];
        let atom = if arity == 0 {
            format!("p{q}")
        } else {
            let args: Vec<String> = (0..arity)
                .map(|i| {
                    if g.rng.gen_bool(0.8) {
                        ["X", "Y"][i.min(1)].to_string()
                    } else {
                        g.pick(&CONSTS).to_string()
                    }
                })
                .collect();
            format!("p{q}({})", args.join(","))
        };
        g.out.push_str(&format!("query({atom}).\n"));
    }
    if g.rng.gen_bool(0.2) {
        let f = g.flags[0].clone();
        let v = if g.rng.gen_bool(0.5) { "true" } else { "false" };
        g.out.push_str(&format!("evidence({f},{v}).\n"));
    }
    g.out
}
