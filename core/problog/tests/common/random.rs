//! Seeded random ProbLog programs covering the supported fragment: probabilistic facts,
//! annotated disjunctions with and without bodies, flexible probabilities, negation, positive
//! cycles, arithmetic, lists, evidence true/false, ground and non-ground queries.

use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const CONSTS: [&str; 4] = ["a", "b", "c", "d"];

struct Gen {
    rng: ChaCha8Rng,
    out: String,
    /// Defined predicates over the constants: (name, arity, probabilistic).
    preds: Vec<(String, usize, bool)>,
    /// Probabilistic ground facts written so far (likely-consistent evidence targets).
    facts: Vec<String>,
}

impl Gen {
    fn prob(&mut self) -> String {
        let choices = [
            "0.1", "0.2", "0.25", "0.3", "0.4", "0.5", "0.6", "0.7", "0.75", "0.8", "0.9", "1.0",
            "0.0", "0.05", "0.95", "0.33",
        ];
        choices.choose(&mut self.rng).expect("choice").to_string()
    }

    fn konst(&mut self) -> &'static str {
        CONSTS[self.rng.gen_range(0..CONSTS.len())]
    }

    fn line(&mut self, s: &str) {
        self.out.push_str(s);
        self.out.push('\n');
    }

    fn ground_atom(&mut self, name: &str, arity: usize) -> String {
        if arity == 0 {
            name.to_string()
        } else {
            let args: Vec<&str> = (0..arity).map(|_| self.konst()).collect();
            format!("{name}({})", args.join(","))
        }
    }

    /// A literal over a defined predicate, with `X` as first argument when `with_x`.
    fn literal(&mut self, pool: &[(String, usize, bool)], with_x: bool) -> Option<String> {
        let cands: Vec<&(String, usize, bool)> =
            pool.iter().filter(|p| !with_x || p.1 >= 1).collect();
        let (name, arity, _) = (*cands.choose(&mut self.rng)?).clone();
        if arity == 0 {
            return Some(name);
        }
        let mut args = Vec::new();
        for i in 0..arity {
            let a = if i == 0 && with_x {
                "X".to_string()
            } else {
                match self.rng.gen_range(0..3) {
                    0 => "X".to_string(),
                    1 => "Y".to_string(),
                    _ => self.konst().to_string(),
                }
            };
            args.push(a);
        }
        Some(format!("{name}({})", args.join(",")))
    }
}

/// The random program for `seed`.
pub fn program(seed: u64) -> String {
    let mut g = Gen {
        rng: ChaCha8Rng::seed_from_u64(seed),
        out: format!("% random program, seed {seed}\n"),
        preds: Vec::new(),
        facts: Vec::new(),
    };
    g.line("dom(a). dom(b). dom(c). dom(d).");
    g.preds.push(("dom".into(), 1, false));

    // Probabilistic facts.
    for i in 0..g.rng.gen_range(1..4) {
        let arity = g.rng.gen_range(0..3);
        let name = format!("pf{i}");
        for _ in 0..g.rng.gen_range(1..4) {
            let p = g.prob();
            let a = g.ground_atom(&name, arity);
            g.line(&format!("{p}::{a}."));
            if p != "0.0" && p != "1.0" {
                g.facts.push(a);
            }
        }
        g.preds.push((name, arity, true));
    }
    // Deterministic facts.
    if g.rng.gen_bool(0.5) {
        for _ in 0..g.rng.gen_range(1..4) {
            let a = g.ground_atom("df", 1);
            g.line(&format!("{a}."));
        }
        g.preds.push(("df".into(), 1, false));
    }
    // Annotated disjunction without body.
    if g.rng.gen_bool(0.5) {
        let n = g.rng.gen_range(2..4);
        let total: f64 = if g.rng.gen_bool(0.3) {
            1.0
        } else {
            g.rng.gen_range(0.3..1.0)
        };
        let mut heads = Vec::new();
        for (i, c) in CONSTS.iter().take(n).enumerate() {
            let p = (total / n as f64 * 1000.0).floor() / 1000.0;
            let p = if i == n - 1 && total == 1.0 {
                1.0 - p * (n - 1) as f64
            } else {
                p
            };
            heads.push(format!("{}::adf({c})", round3(p)));
        }
        g.line(&format!("{}.", heads.join("; ")));
        g.preds.push(("adf".into(), 1, true));
    }
    // Annotated disjunction with a body (one choice per ground body substitution).
    if g.rng.gen_bool(0.6) {
        let pool = g.preds.clone();
        let body = g.literal(&pool, true).expect("pool");
        let p1 = g.rng.gen_range(1..5) as f64 / 10.0;
        let p2 = g.rng.gen_range(1..5) as f64 / 10.0;
        g.line(&format!("{p1}::adb(X,a); {p2}::adb(X,b) :- {body}."));
        g.preds.push(("adb".into(), 2, true));
    }
    // Probabilistic clause with body-only variables.
    if g.rng.gen_bool(0.4) {
        let pool = g.preds.clone();
        let body = g.literal(&pool, true).expect("pool");
        let p = g.prob();
        g.line(&format!("{p}::pc(X) :- {body}, dom(Y), Y \\= X."));
        g.preds.push(("pc".into(), 1, true));
    }
    // Flexible probabilities.
    if g.rng.gen_bool(0.5) {
        g.line("w(a,0.2). w(b,0.7). w(c,0.5).");
        g.line("P::flex(X) :- w(X,P).");
        g.preds.push(("flex".into(), 1, true));
    }
    if g.rng.gen_bool(0.5) {
        g.line("num(1). num(2). num(3).");
        g.line("P::flexn(X) :- num(X), P is X/4.");
        g.line("odd(X) :- flexn(X), X mod 2 =:= 1.");
        g.line("big(Y) :- num(X), flexn(X), Y is X*2+1, Y >= 5.");
        let q = ["odd(X)", "big(Y)", "flexn(2)"]
            .choose(&mut g.rng)
            .expect("q")
            .to_string();
        g.line(&format!("query({q})."));
    }
    // Positive cycles: reachability over a random graph with probabilistic edges.
    if g.rng.gen_bool(0.6) {
        for _ in 0..g.rng.gen_range(3..7) {
            let (x, y) = (g.konst(), g.konst());
            let p = g.prob();
            g.line(&format!("{p}::edge({x},{y})."));
        }
        g.line("path(X,Y) :- edge(X,Y).");
        g.line("path(X,Y) :- edge(X,Z), path(Z,Y).");
        g.preds.push(("path".into(), 2, true));
    }
    // Lists.
    if g.rng.gen_bool(0.4) {
        g.line(":- use_module(library(lists)).");
        let pool: Vec<(String, usize, bool)> =
            g.preds.iter().filter(|p| p.1 == 1).cloned().collect();
        let lit = g.literal(&pool, true).expect("dom is unary");
        g.line(&format!("inl(X) :- member(X,[a,c,d]), {lit}."));
        g.line("lst(N) :- append(L1,L2,[a,b,c]), length(L1,N), N > 0, L2 \\== [].");
        g.preds.push(("inl".into(), 1, true));
        g.line("query(lst(N)).");
    }
    // Random rules, in strata; rules of one stratum may call each other (positive cycles),
    // negation only refers to earlier strata.
    let strata = g.rng.gen_range(1..4);
    let mut rule_id = 0;
    for _ in 0..strata {
        let lower = g.preds.clone();
        let n = g.rng.gen_range(1..4);
        let group: Vec<(String, usize, bool)> = (0..n)
            .map(|k| (format!("r{}", rule_id + k), g.rng.gen_range(0..2), true))
            .collect();
        rule_id += n;
        for (name, arity, _) in &group {
            for _ in 0..g.rng.gen_range(1..3) {
                let with_x = *arity == 1;
                let mut lits = vec![g.literal(&lower, with_x).expect("pool")];
                if g.rng.gen_bool(0.4) {
                    let mut pool = lower.clone();
                    pool.extend(group.iter().cloned());
                    lits.push(g.literal(&pool, false).expect("pool"));
                }
                if g.rng.gen_bool(0.3) {
                    // Positive reference within the stratum: cycles.
                    lits.push(g.literal(&group, false).expect("group"));
                }
                if g.rng.gen_bool(0.4) {
                    let l = g.literal(&lower, false).expect("pool");
                    let l = if with_x { l } else { l.replace('X', "a") };
                    lits.push(format!("\\+ {}", l.replace('Y', "b")));
                }
                let head = if with_x {
                    format!("{name}(X)")
                } else {
                    name.clone()
                };
                // Variables of negated literals must be bound: rename unbound Y (only in \+).
                g.line(&format!("{head} :- {}.", lits.join(", ")));
            }
        }
        g.preds.extend(group);
    }
    // Evidence.
    let probabilistic: Vec<(String, usize, bool)> =
        g.preds.iter().filter(|p| p.2).cloned().collect();
    for _ in 0..g.rng.gen_range(0..3) {
        // Mostly facts that exist; evidence on rule heads is mostly `false` (they may be
        // underivable, and `true` evidence on those is inconsistent on both sides).
        let (a, p_true) = if !g.facts.is_empty() && g.rng.gen_bool(0.6) {
            (g.facts.choose(&mut g.rng).expect("facts").clone(), 0.6)
        } else {
            let (name, arity, _) = probabilistic
                .choose(&mut g.rng)
                .expect("probabilistic")
                .clone();
            (g.ground_atom(&name, arity), 0.3)
        };
        let v = if g.rng.gen_bool(p_true) {
            "true"
        } else {
            "false"
        };
        g.line(&format!("evidence({a},{v})."));
    }
    // Queries.
    for _ in 0..g.rng.gen_range(1..5) {
        let (name, arity, _) = g.preds.choose(&mut g.rng).expect("preds").clone();
        let q = if arity > 0 && g.rng.gen_bool(0.5) {
            let args: Vec<&str> = (0..arity).map(|i| if i == 0 { "X" } else { "_" }).collect();
            format!("{name}({})", args.join(","))
        } else {
            g.ground_atom(&name, arity)
        };
        g.line(&format!("query({q})."));
    }
    g.out
}

fn round3(x: f64) -> String {
    let s = format!("{x:.3}");
    let s = s.trim_end_matches('0');
    if s.ends_with('.') {
        format!("{s}0")
    } else {
        s.to_string()
    }
}
