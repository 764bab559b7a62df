//! The knowledge base's ProbLog engine, kept between questions, so that the semantic map answers at the
//! engine's incremental speed: the map program is parsed and grounded once; the perception evidence is
//! brought up to date by adding and retracting only the `seen/4` atoms that changed (a new observation, or
//! every aged one when the clock moves); each goal asked is grounded once, and later answered from the
//! engine's components, recompiled only where the evidence changed.

use std::collections::HashMap;

use problog::engine::QueryAtom;
use problog::term::Sym;
use problog::{Engine, QueryId, Term};

use crate::Error;

/// One evidence atom `seen(Object, Viewpoint, Now, Time)`: object, viewpoint, `Now`, `Time`.
pub(crate) type Seen = (String, String, i64, i64);

/// An engine over one map program with its current `seen/4` evidence and the goals asked so far.
pub(crate) struct Inference {
    engine: Engine,
    evidence: HashMap<Seen, bool>,
    /// Evidence atoms retracted since the engine was built (their ground atoms stay in it).
    retracted: usize,
    /// The queries of each goal asked, by its rule text `Pattern :- Goal`.
    goals: HashMap<String, Vec<QueryId>>,
}

// SAFETY: the engine's terms and program are reference-counted without atomics (`Rc`), which is what makes
// it `!Send`. Every `Rc` reachable from an `Inference` was made by its own calls, and none leaves it: the
// terms it builds are dropped before its methods return, and `with_goal` lends the answers only to a
// closure that is `Send` and returns a `Send` value, so neither can keep a term. Whichever thread owns the
// `Inference` is then the only one touching those reference counts. (Symbols are interned globally.)
unsafe impl Send for Inference {}

impl Inference {
    /// Loads and grounds the map program (without the knowledge base's evidence).
    pub(crate) fn new(program: &str) -> Result<Inference, Error> {
        Ok(Inference {
            engine: Engine::from_source(program)?,
            evidence: HashMap::new(),
            retracted: 0,
            goals: HashMap::new(),
        })
    }

    /// Whether more evidence atoms were retracted from the engine than it now holds: their ground atoms
    /// are dead weight, and a new engine is smaller (the clock moving retracts every aged observation).
    pub(crate) fn is_stale(&self) -> bool {
        self.retracted > self.evidence.len()
    }

    /// Makes `evidence` (in the knowledge base's order, each atom once) the engine's `seen/4` evidence,
    /// adding and retracting only what differs, and checks that it is consistent (of probability above 0).
    /// New atoms are grounded in the given order, so equal histories give equal engines.
    pub(crate) fn set_evidence(&mut self, evidence: Vec<(Seen, bool)>) -> Result<(), Error> {
        let wanted: HashMap<Seen, bool> = evidence.iter().cloned().collect();
        for key in self.evidence.keys() {
            if !wanted.contains_key(key) {
                self.engine.retract_evidence(&seen_atom(key))?;
                self.retracted += 1;
            }
        }
        for (key, value) in &evidence {
            if self.evidence.get(key) != Some(value) {
                self.engine.add_evidence(&seen_atom(key), *value)?;
            }
        }
        self.evidence = wanted;
        self.engine.probabilities()?;
        Ok(())
    }

    /// The answers of the rule `rule` (`Pattern :- Goal`, in ProbLog syntax) with their probabilities given
    /// the evidence, passed to `f` as the pattern instances with their probabilities, in the order found.
    pub(crate) fn with_goal<R: Send>(
        &mut self,
        rule: &str,
        f: impl FnOnce(&[(&QueryAtom, f64)]) -> Result<R, Error> + Send,
    ) -> Result<R, Error> {
        let ids = match self.goals.get(rule) {
            Some(ids) => ids.clone(),
            None => {
                let (clause, nvars) = problog::engine::parse_atom(rule)?;
                let ids = match clause.functor() {
                    Some((n, 2)) if n.as_str() == ":-" => {
                        let args = clause.args();
                        self.engine.add_goal_query(&args[0], &args[1], nvars)?
                    }
                    _ => return Err(Error::Room(format!("not a rule Pattern :- Goal: {rule}"))),
                };
                self.goals.insert(rule.to_string(), ids.clone());
                ids
            }
        };
        let probabilities = self.engine.probabilities()?.to_vec();
        let queries = self.engine.queries();
        let answers: Vec<(&QueryAtom, f64)> = ids
            .iter()
            .map(|&q| (&queries[q], probabilities[q]))
            .collect();
        f(&answers)
    }
}

fn seen_atom((object, viewpoint, now, time): &Seen) -> Term {
    Term::app(
        Sym::new("seen"),
        vec![
            Term::atom(object),
            Term::atom(viewpoint),
            Term::Int(*now),
            Term::Int(*time),
        ],
    )
}
