//! The semantic map's knowledge base: the map's ProbLog program plus the accumulated perception evidence.
//!
//! Every perception result is one observation `(object, viewpoint, time, seen)`; evaluated at time `Now` it
//! becomes the ProbLog evidence `evidence(seen(Object, Viewpoint, Now, Time), seen)` (paper A §III-B:
//! `seen(X, Y, T1, T2)` with `T1 − T2` the age of the observation; the map's `seen/4` rules weaken old
//! evidence according to the object's mobility). Within a run all observations carry the run's time, so at
//! the end of a run the map's posterior is exactly the controller's final belief; the next run, later, starts
//! from that posterior with the old evidence aged.
//!
//! On disk the knowledge base is one valid ProbLog file: the map program verbatim, a marker line, `now(T).`
//! and one `evidence(seen(..), true|false).` line per observation. [`KnowledgeBase::save`] writes a new file
//! next to the old one and renames it over, so a crash never leaves a half-written knowledge base;
//! [`KnowledgeBase::load`] refuses a missing or corrupted file with a message naming file and line.
//!
//! The posteriors come from one ProbLog engine per knowledge base (`inference.rs`), built on the first
//! question and kept: later questions only bring its evidence up to date and re-evaluate what that changed.

use std::collections::HashMap;
use std::path::Path;
use std::sync::{Mutex, MutexGuard};

use problog::engine::QueryAtom;
use problog::{Engine, Term};

use crate::inference::{Inference, Seen};
use crate::Error;

/// The line separating the map program from the machine-written evidence in a saved knowledge base.
pub const EVIDENCE_MARKER: &str =
    "% ---- objsearch: accumulated perception evidence (machine-written below this line) ----";

/// One perception result: what a view of `object` from `viewpoint` at `time` showed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Observation {
    /// The object looked for.
    pub object: String,
    /// The waypoint the robot looked from.
    pub viewpoint: String,
    /// When (the run's time on the knowledge base's clock).
    pub time: i64,
    /// Whether the detector reported the object.
    pub seen: bool,
}

/// A semantic map: its program and the evidence accumulated so far.
pub struct KnowledgeBase {
    program: String,
    observations: Vec<Observation>,
    now: i64,
    /// The engine answering questions, once one was asked (a clone starts without).
    inference: Mutex<Option<Inference>>,
}

impl Clone for KnowledgeBase {
    fn clone(&self) -> KnowledgeBase {
        KnowledgeBase::new(self.program.clone(), self.observations.clone(), self.now)
    }
}

impl std::fmt::Debug for KnowledgeBase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("KnowledgeBase")
            .field("program", &self.program)
            .field("observations", &self.observations)
            .field("now", &self.now)
            .finish_non_exhaustive()
    }
}

impl KnowledgeBase {
    /// A knowledge base with no evidence yet, from the map program's text (checked by parsing it).
    pub fn from_program(program: &str) -> Result<KnowledgeBase, Error> {
        if program.contains(EVIDENCE_MARKER) {
            return Err(Error::Room(
                "the map program already contains accumulated evidence: load it with KnowledgeBase::load"
                    .into(),
            ));
        }
        // The saved file's `now(T).` records the clock; the reasoning sees the time only as seen/4's
        // third argument, so a map must not define or call now/1.
        let parsed = problog::program::Program::from_source(program)?;
        if parsed
            .pred_ids
            .contains_key(&(problog::term::Sym::new("now"), 1))
        {
            return Err(Error::Room(
                "the map program uses now/1, which is the knowledge base's clock in its saved file (the time \
                 reaches the map's rules as seen/4's third argument)"
                    .into(),
            ));
        }
        Ok(KnowledgeBase::new(program.to_string(), Vec::new(), 0))
    }

    fn new(program: String, observations: Vec<Observation>, now: i64) -> KnowledgeBase {
        KnowledgeBase {
            program,
            observations,
            now,
            inference: Mutex::new(None),
        }
    }

    /// Reads a map program file (e.g. `maps/kitchen.pl`, its `consult/1` directives expanded by
    /// [`read_map`]) as a knowledge base with no evidence.
    pub fn from_map_file(path: &Path) -> Result<KnowledgeBase, Error> {
        let text = read_map(path)?;
        problog::program::Program::from_source(&text).map_err(|e| Error::KbCorrupt {
            path: path.display().to_string(),
            line: 0,
            msg: e.to_string(),
        })?;
        KnowledgeBase::from_program(&text)
    }

    /// Loads a knowledge base saved by [`KnowledgeBase::save`]. A missing file, a file without the evidence
    /// section, a malformed evidence line or a program ProbLog rejects is an error naming file and line.
    pub fn load(path: &Path) -> Result<KnowledgeBase, Error> {
        let text = read(path)?;
        let file = path.display().to_string();
        let corrupt = |line: usize, msg: String| Error::KbCorrupt {
            path: file.clone(),
            line,
            msg,
        };
        let Some(at) = text.find(EVIDENCE_MARKER) else {
            return Err(corrupt(
                0,
                "no accumulated-evidence section (not a saved knowledge base, or truncated)".into(),
            ));
        };
        let program = text[..at].to_string();
        let first_line = text[..at].lines().count() + 1;
        let mut now = None;
        let mut observations = Vec::new();
        for (k, raw) in text[at..].lines().enumerate().skip(1) {
            let line_no = first_line + k;
            let line = raw.trim();
            if line.is_empty() || line.starts_with('%') {
                continue;
            }
            let Some(body) = line.strip_suffix('.') else {
                return Err(corrupt(
                    line_no,
                    format!("expected a fact ending in '.': {line}"),
                ));
            };
            let (term, _) = problog::engine::parse_atom(body)
                .map_err(|e| corrupt(line_no, format!("{e}: {line}")))?;
            match term.functor().map(|(f, n)| (f.as_str(), n)) {
                Some(("now", 1)) => {
                    now = Some(int_arg(&term, 0).ok_or_else(|| {
                        corrupt(line_no, format!("now/1 needs an integer: {line}"))
                    })?)
                }
                Some(("evidence", 2)) => {
                    let obs = parse_evidence(&term)
                        .ok_or_else(|| corrupt(line_no, format!("expected evidence(seen(Object,Viewpoint,Now,Time),true|false): {line}")))?;
                    match now {
                        Some(n) if n == obs.0 => observations.push(obs.1),
                        _ => {
                            return Err(corrupt(
                                line_no,
                                format!("evidence evaluated at a time other than now/1: {line}"),
                            ))
                        }
                    }
                }
                _ => {
                    return Err(corrupt(
                        line_no,
                        format!("unexpected line in the evidence section: {line}"),
                    ))
                }
            }
        }
        let now = now.ok_or_else(|| corrupt(0, "the evidence section has no now/1 fact".into()))?;
        let kb = KnowledgeBase::new(program, observations, now);
        // The whole file must be a program ProbLog accepts, with consistent evidence (the engine that
        // checks it answers the first question).
        drop(
            kb.inference_at(now)
                .map_err(|e| corrupt(0, e.to_string()))?,
        );
        Ok(kb)
    }

    /// Writes the knowledge base (evaluated at its current time) to `path`: a new file in the same directory,
    /// flushed to disk, then renamed over the old one. On any failure the old file is left untouched.
    pub fn save(&self, path: &Path) -> Result<(), Error> {
        atomicfile::write_atomically(path, self.source(self.now).as_bytes()).map_err(|e| {
            Error::KbIo {
                path: path.display().to_string(),
                msg: e.to_string(),
            }
        })
    }

    /// The knowledge base as one ProbLog program, its evidence evaluated at time `now`. Evidence newer than
    /// `now` is evaluated at its own time (age 0: fresh), so the program is defined for any `now`.
    pub fn source(&self, now: i64) -> String {
        let mut s = self.program.clone();
        if !s.ends_with('\n') {
            s.push('\n');
        }
        s.push_str(EVIDENCE_MARKER);
        s.push('\n');
        s.push_str(&format!("now({now}).\n"));
        for o in &self.observations {
            s.push_str(&format!(
                "evidence(seen({},{},{},{}),{}).\n",
                o.object,
                o.viewpoint,
                now.max(o.time),
                o.time,
                o.seen
            ));
        }
        s
    }

    /// The map program without evidence.
    pub fn program(&self) -> &str {
        &self.program
    }

    /// The observations accumulated so far, oldest first.
    pub fn observations(&self) -> &[Observation] {
        &self.observations
    }

    /// The knowledge base's clock: the time of the latest run.
    pub fn now(&self) -> i64 {
        self.now
    }

    /// Advances the clock to `now` (a new run starts); the clock never goes back.
    pub fn set_now(&mut self, now: i64) -> Result<(), Error> {
        if now < self.now {
            return Err(Error::Room(format!(
                "time goes back: the knowledge base is at {}, asked for {now}",
                self.now
            )));
        }
        self.now = now;
        Ok(())
    }

    /// Records one perception result. A result for the same object, viewpoint and time as an earlier one
    /// replaces it (the detector's latest verdict on that view): `seen(Object, Viewpoint, Now, Time)` is one
    /// random variable, and giving it both values would make the evidence inconsistent.
    pub fn add_observation(&mut self, obs: Observation) {
        self.observations.retain(|o| {
            !(o.object == obs.object && o.viewpoint == obs.viewpoint && o.time == obs.time)
        });
        self.observations.push(obs);
    }

    /// The evidence atoms at time `now` (see [`KnowledgeBase::source`]), in observation order.
    fn evidence_at(&self, now: i64) -> Vec<(Seen, bool)> {
        self.observations
            .iter()
            .map(|o| {
                let atom = (
                    o.object.clone(),
                    o.viewpoint.clone(),
                    now.max(o.time),
                    o.time,
                );
                (atom, o.seen)
            })
            .collect()
    }

    /// The knowledge base's engine with the evidence evaluated at `now` (built when there is none yet, or
    /// when retracted evidence outweighs the current: every clock move retracts all aged observations).
    /// After an error the engine is dropped, and the next question builds a new one.
    fn inference_at(&self, now: i64) -> Result<MutexGuard<'_, Option<Inference>>, Error> {
        let mut cache = self.inference.lock().unwrap_or_else(|poisoned| {
            // A panic while answering may have left the engine half-updated: start over.
            let mut cache = poisoned.into_inner();
            *cache = None;
            self.inference.clear_poison();
            cache
        });
        let result = (|| {
            if cache.as_ref().is_none_or(Inference::is_stale) {
                *cache = Some(Inference::new(&self.program)?);
            }
            cache
                .as_mut()
                .expect("built")
                .set_evidence(self.evidence_at(now))
        })();
        match result {
            Ok(()) => Ok(cache),
            Err(e) => {
                *cache = None;
                Err(e)
            }
        }
    }

    /// The answers of the rule `Pattern :- Goal` at `now` with their probabilities, given to `f` (see
    /// [`Inference::with_goal`]).
    pub(crate) fn with_goal<R: Send>(
        &self,
        now: i64,
        rule: &str,
        f: impl FnOnce(&[(&QueryAtom, f64)]) -> Result<R, Error> + Send,
    ) -> Result<R, Error> {
        let mut cache = self.inference_at(now)?;
        let result = cache.as_mut().expect("built").with_goal(rule, f);
        if result.is_err() {
            *cache = None;
        }
        result
    }

    /// The ground answers of a deterministic query on the program alone (no evidence), e.g.
    /// `volume(X,V)`: the argument lists of every answer, in answer order.
    pub fn facts(&self, query: &str) -> Result<Vec<Vec<Term>>, Error> {
        let (atom, _) = problog::engine::parse_atom(query)?;
        let mut engine = Engine::from_source(&self.program)?;
        let ids = engine.add_query(&atom)?;
        let probs = engine.probabilities()?.to_vec();
        Ok(ids
            .into_iter()
            .filter(|&q| probs[q] > 0.0)
            .map(|q| engine.queries()[q].term.args().to_vec())
            .collect())
    }

    /// The joint posterior at `now` of the locations of `objects` as seen from `room`: for every combination
    /// of values (index = mixed radix over `values`, first object slowest), `P(object_i is at values[i])`.
    /// `values` are the room's places followed by `none` (not in this room).
    pub fn joint_location_posterior(
        &self,
        room: &str,
        objects: &[String],
        values: &[String],
        now: i64,
    ) -> Result<Vec<f64>, Error> {
        let (vars, body) = located_goals(objects, room);
        let rule = format!("s({}) :- {}", vars.join(","), body.join(", "));
        let combos = LocationCombos::new(values);
        let joint = self.with_goal(now, &rule, |answers| {
            let mut joint = vec![0.0; values.len().pow(objects.len() as u32)];
            for (q, p) in answers {
                let k = combos.index(q.term.args()).map_err(|bad| match bad {
                    BadLocation::NotAtom => {
                        Error::Room(format!("located/3 gave a non-atom location in {}", q.text))
                    }
                    BadLocation::Unknown(name) => {
                        Error::Room(format!("located/3 gave {name}, not a place of room {room}"))
                    }
                })?;
                joint[k] += p;
            }
            Ok(joint)
        })?;
        let total: f64 = joint.iter().sum();
        if (total - 1.0).abs() > 1e-6 {
            return Err(Error::Room(format!(
                "the locations of {objects:?} in room {room} sum to {total}, not 1: every object needs exactly one of located({room}, P) / located({room}, none)"
            )));
        }
        Ok(joint)
    }
}

/// Reads a semantic-map file and expands its `:- consult('file.pl').` directives (each on a line of its
/// own; the file is found relative to the consulting file, and may consult others) into one program text:
/// ProbLog 2's consult/1, done here because the ProbLog engine reads a single program text. Maps share their
/// common rules this way (maps/objects.pl), and a saved knowledge base holds the expanded program, so it
/// does not depend on the map directory. A missing consulted file, or one consulting itself, is an error
/// naming the consulting file and line.
pub fn read_map(path: &Path) -> Result<String, Error> {
    let mut stack = Vec::new();
    expand_consults(path, &mut stack)
}

fn expand_consults(path: &Path, stack: &mut Vec<std::path::PathBuf>) -> Result<String, Error> {
    let text = read(path)?;
    let here = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    stack.push(here);
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut out = String::with_capacity(text.len());
    for (k, line) in text.lines().enumerate() {
        let Some(file) = consulted_file(line) else {
            out.push_str(line);
            out.push('\n');
            continue;
        };
        let at = |msg: String| Error::KbCorrupt {
            path: path.display().to_string(),
            line: k + 1,
            msg,
        };
        let target = dir.join(file);
        let canonical = std::fs::canonicalize(&target)
            .map_err(|e| at(format!("consult({file}): {}: {e}", target.display())))?;
        if stack.contains(&canonical) {
            return Err(at(format!("consult({file}): the file consults itself")));
        }
        let body = expand_consults(&target, stack)?;
        out.push_str(&format!("% ---- consulted: {file} ----\n"));
        out.push_str(&body);
        out.push_str(&format!("% ---- end of {file} ----\n"));
    }
    stack.pop();
    Ok(out)
}

/// The file of a `:- consult(File).` directive line (`File` an atom, quoted or not).
fn consulted_file(line: &str) -> Option<&str> {
    let rest = line.trim().strip_prefix(":-")?.trim_start();
    let arg = rest.strip_prefix("consult(")?.strip_suffix(").")?.trim();
    let arg = arg
        .strip_prefix('\'')
        .and_then(|a| a.strip_suffix('\''))
        .unwrap_or(arg);
    (!arg.is_empty()).then_some(arg)
}

/// The variables `L0, L1, ...` of `objects`' locations and the goals `located(Object, Room, Li)` binding them.
pub(crate) fn located_goals(objects: &[String], room: &str) -> (Vec<String>, Vec<String>) {
    let vars: Vec<String> = (0..objects.len()).map(|i| format!("L{i}")).collect();
    let goals = objects
        .iter()
        .zip(&vars)
        .map(|(o, v)| format!("located({o},{room},{v})"))
        .collect();
    (vars, goals)
}

/// Why a location answer has no index.
pub(crate) enum BadLocation<'t> {
    /// The location is not an atom.
    NotAtom,
    /// The location is an atom that is not one of the values.
    Unknown(&'t str),
}

/// Maps one location per object (ProbLog answer arguments) to the mixed-radix index of the combination over
/// `values`, first object slowest: the layout of [`KnowledgeBase::joint_location_posterior`].
pub(crate) struct LocationCombos<'v> {
    index: HashMap<&'v str, usize>,
    n: usize,
}

impl<'v> LocationCombos<'v> {
    pub(crate) fn new(values: &'v [String]) -> Self {
        LocationCombos {
            index: values
                .iter()
                .enumerate()
                .map(|(i, v)| (v.as_str(), i))
                .collect(),
            n: values.len(),
        }
    }

    pub(crate) fn index<'t>(&self, locations: &'t [Term]) -> Result<usize, BadLocation<'t>> {
        locations.iter().try_fold(0, |k, a| {
            let name = atom_name(a).ok_or(BadLocation::NotAtom)?;
            let v = self.index.get(name).ok_or(BadLocation::Unknown(name))?;
            Ok(k * self.n + v)
        })
    }
}

fn read(path: &Path) -> Result<String, Error> {
    match std::fs::read_to_string(path) {
        Ok(t) => Ok(t),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Err(Error::KbMissing(path.display().to_string()))
        }
        Err(e) => Err(Error::KbIo {
            path: path.display().to_string(),
            msg: e.to_string(),
        }),
    }
}

/// The name of an atom term.
pub fn atom_name(t: &Term) -> Option<&'static str> {
    match t {
        Term::Atom(s) => Some(s.as_str()),
        _ => None,
    }
}

/// A number term as f64.
pub fn number(t: &Term) -> Option<f64> {
    match t {
        Term::Int(i) => Some(*i as f64),
        Term::Float(x) => Some(*x),
        _ => None,
    }
}

fn int_arg(t: &Term, i: usize) -> Option<i64> {
    match t.args().get(i)? {
        Term::Int(v) => Some(*v),
        _ => None,
    }
}

/// `evidence(seen(O, W, Now, T), B)` → (Now, observation).
fn parse_evidence(t: &Term) -> Option<(i64, Observation)> {
    let args = t.args();
    let seen = match atom_name(&args[1])? {
        "true" => true,
        "false" => false,
        _ => return None,
    };
    let s = &args[0];
    if s.functor().map(|(f, n)| (f.as_str(), n)) != Some(("seen", 4)) {
        return None;
    }
    Some((
        int_arg(s, 2)?,
        Observation {
            object: atom_name(&s.args()[0])?.to_string(),
            viewpoint: atom_name(&s.args()[1])?.to_string(),
            time: int_arg(s, 3)?,
            seen,
        },
    ))
}
