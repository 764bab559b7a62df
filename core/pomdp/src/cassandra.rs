//! Tony Cassandra's `.pomdp` text format: reader and writer.
//!
//! Supported: `discount:`, `values: reward|cost`, `states:`/`actions:`/`observations:` as a count or a list
//! of names, `start:` as a vector / `uniform` / a single state, `start include:` / `start exclude:` lists
//! (absent `start` = uniform), `T:` and `O:` per entry, per row, per matrix, `identity` and `uniform`,
//! `R:` per entry, per row and per matrix, `*` wildcards (later lines override earlier ones), `#` comments,
//! and any number notation Rust's `f64` parser accepts (including scientific).
//!
//! `values: cost` means the numbers in `R:` lines are costs: they are negated on reading, so the solver always
//! maximises reward. The writer always writes `values: reward`.
//!
//! R(s,a,s',o) is collapsed by expectation into R(s,a) = Σ_{s',o} T(s'|s,a) O(o|s',a) R(s,a,s',o), as SARSOP
//! does.

use crate::error::ParseError;
use crate::{Error, Pomdp, PomdpSpec};
use std::collections::BTreeMap;
use std::fmt::Write as _;

#[derive(Clone, Debug)]
struct Tok<'a> {
    text: &'a str,
    line: usize,
}

fn tokenize(src: &str) -> Vec<Tok<'_>> {
    let mut toks = Vec::new();
    for (ln, line) in src.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("");
        for word in line.split_whitespace() {
            let mut rest = word;
            while !rest.is_empty() {
                if let Some(pos) = rest.find(':') {
                    if pos > 0 {
                        toks.push(Tok {
                            text: &rest[..pos],
                            line: ln + 1,
                        });
                    }
                    toks.push(Tok {
                        text: ":",
                        line: ln + 1,
                    });
                    rest = &rest[pos + 1..];
                } else {
                    toks.push(Tok {
                        text: rest,
                        line: ln + 1,
                    });
                    break;
                }
            }
        }
    }
    toks
}

/// Largest accepted count of states, actions or observations.
const MAX_COUNT: usize = 10_000_000;
/// Largest accepted |A|·|S| and |S|·|O| (number of table rows, size of an observation matrix).
const MAX_TABLE: usize = 20_000_000;

const KEYWORDS: &[&str] = &[
    "discount",
    "values",
    "states",
    "actions",
    "observations",
    "start",
    "T",
    "O",
    "R",
];

/// One sparse probability row under construction (later assignments override earlier ones).
#[derive(Clone, Default)]
struct Row(BTreeMap<u32, f64>);

impl Row {
    fn set(&mut self, c: usize, v: f64) {
        if v == 0.0 {
            self.0.remove(&(c as u32));
        } else {
            self.0.insert(c as u32, v);
        }
    }
    fn to_list(&self) -> Vec<(usize, f64)> {
        self.0.iter().map(|(&c, &v)| (c as usize, v)).collect()
    }
}

struct RewardEntry {
    a: Option<usize>,
    s: Option<usize>,
    s2: Option<usize>,
    o: Option<usize>,
    value: f64,
}

struct Parser<'a> {
    file: &'a str,
    toks: Vec<Tok<'a>>,
    pos: usize,
    states: Vec<String>,
    actions: Vec<String>,
    observations: Vec<String>,
}

/// Which element set an index refers to.
#[derive(Clone, Copy)]
enum Kind {
    State,
    Action,
    Observation,
}

impl<'a> Parser<'a> {
    fn err<T>(&self, message: impl Into<String>) -> Result<T, ParseError> {
        let line = self
            .toks
            .get(self.pos)
            .or(self.toks.last())
            .map_or(0, |t| t.line);
        Err(ParseError {
            file: self.file.into(),
            line,
            message: message.into(),
        })
    }

    fn peek(&self) -> Option<&'a str> {
        self.toks.get(self.pos).map(|t| t.text)
    }

    fn next(&mut self, what: &str) -> Result<&'a str, ParseError> {
        match self.toks.get(self.pos) {
            Some(t) => {
                self.pos += 1;
                Ok(t.text)
            }
            None => self.err(format!("unexpected end of file, expected {what}")),
        }
    }

    fn expect_colon(&mut self) -> Result<(), ParseError> {
        match self.peek() {
            Some(":") => {
                self.pos += 1;
                Ok(())
            }
            Some(t) => self.err(format!("expected ':', found '{t}'")),
            None => self.err("unexpected end of file, expected ':'"),
        }
    }

    fn number(&mut self, what: &str) -> Result<f64, ParseError> {
        let t = self.next(what)?;
        match t.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => {
                self.pos -= 1;
                self.err(format!("expected {what} (a number), found '{t}'"))
            }
        }
    }

    fn at_keyword(&self) -> bool {
        match (self.peek(), self.toks.get(self.pos + 1).map(|t| t.text)) {
            (Some(k), Some(":")) => KEYWORDS.contains(&k),
            (Some(k), Some("include")) | (Some(k), Some("exclude")) => k == "start",
            _ => false,
        }
    }

    fn names(&self, kind: Kind) -> &[String] {
        match kind {
            Kind::State => &self.states,
            Kind::Action => &self.actions,
            Kind::Observation => &self.observations,
        }
    }

    /// `*` → None, a name or an index → Some(i).
    fn element(&mut self, kind: Kind) -> Result<Option<usize>, ParseError> {
        let label = match kind {
            Kind::State => "a state",
            Kind::Action => "an action",
            Kind::Observation => "an observation",
        };
        let t = self.next(label)?;
        if t == "*" {
            return Ok(None);
        }
        let names = self.names(kind);
        let n = names.len();
        if let Some(i) = names.iter().position(|n| n == t) {
            return Ok(Some(i));
        }
        match t.parse::<usize>() {
            Ok(i) if i < n => Ok(Some(i)),
            _ => {
                self.pos -= 1;
                self.err(format!(
                    "expected {label} (name, index < {n} or '*'), found '{t}'"
                ))
            }
        }
    }

    fn name_list(&mut self, what: &str) -> Result<Vec<String>, ParseError> {
        let first = self.next(what)?;
        if let Ok(n) = first.parse::<usize>() {
            if n == 0 || n > MAX_COUNT {
                self.pos -= 1;
                return self.err(format!(
                    "{what}: the count must be between 1 and {MAX_COUNT}"
                ));
            }
            return Ok((0..n).map(|i| i.to_string()).collect());
        }
        let mut v = vec![first.to_string()];
        while self.peek().is_some() && !self.at_keyword() {
            v.push(self.next(what)?.to_string());
        }
        Ok(v)
    }

    fn numbers(&mut self, n: usize, what: &str) -> Result<Vec<f64>, ParseError> {
        (0..n).map(|_| self.number(what)).collect()
    }
}

fn range(x: Option<usize>, n: usize) -> std::ops::Range<usize> {
    match x {
        Some(i) => i..i + 1,
        None => 0..n,
    }
}

/// Parses a `.pomdp` text. `file` names the source in error messages.
pub fn parse(src: &str, file: &str) -> Result<Pomdp, Error> {
    parse_located(src, file).map_err(Error::from)
}

fn parse_located(src: &str, file: &str) -> Result<Pomdp, ParseError> {
    let mut p = Parser {
        file,
        toks: tokenize(src),
        pos: 0,
        states: Vec::new(),
        actions: Vec::new(),
        observations: Vec::new(),
    };
    let mut discount = None;
    let mut cost = false;
    let mut start: Option<Vec<f64>> = None;
    // Preamble.
    while p.at_keyword() {
        let key = p.peek().unwrap_or("");
        if matches!(key, "T" | "O" | "R") {
            break;
        }
        p.pos += 1;
        match key {
            "discount" => {
                p.expect_colon()?;
                discount = Some(p.number("the discount")?);
            }
            "values" => {
                p.expect_colon()?;
                match p.next("'reward' or 'cost'")? {
                    "reward" => cost = false,
                    "cost" => cost = true,
                    t => {
                        p.pos -= 1;
                        return p.err(format!("expected 'reward' or 'cost', found '{t}'"));
                    }
                }
            }
            "states" => {
                p.expect_colon()?;
                p.states = p.name_list("states")?;
            }
            "actions" => {
                p.expect_colon()?;
                p.actions = p.name_list("actions")?;
            }
            "observations" => {
                p.expect_colon()?;
                p.observations = p.name_list("observations")?;
            }
            "start" => {
                if p.states.is_empty() {
                    return p.err("'start' must come after 'states'");
                }
                let ns = p.states.len();
                match p.peek() {
                    Some("include") | Some("exclude") => {
                        let include = p.next("include")? == "include";
                        p.expect_colon()?;
                        let mut listed = vec![false; ns];
                        let mut any = false;
                        while p.peek().is_some() && !p.at_keyword() {
                            match p.element(Kind::State)? {
                                Some(s) => listed[s] = true,
                                None => return p.err("expected a state name or index, found '*'"),
                            }
                            any = true;
                        }
                        if !any {
                            return p
                                .err("expected at least one state after 'start include/exclude:'");
                        }
                        let v: Vec<f64> = listed
                            .iter()
                            .map(|&l| if l == include { 1.0 } else { 0.0 })
                            .collect();
                        if v.iter().all(|&x| x == 0.0) {
                            return p.err("start exclude: every state is excluded");
                        }
                        start = Some(v);
                    }
                    _ => {
                        p.expect_colon()?;
                        match p.peek() {
                            Some("uniform") => {
                                p.pos += 1;
                                start = Some(vec![1.0; ns]);
                            }
                            Some(t) if t.parse::<f64>().is_err() => {
                                let s = p.element(Kind::State)?;
                                match s {
                                    Some(s) => {
                                        let mut v = vec![0.0; ns];
                                        v[s] = 1.0;
                                        start = Some(v);
                                    }
                                    None => return p.err("expected a start state, found '*'"),
                                }
                            }
                            _ => {
                                // Either a vector of |S| probabilities, or a single state index.
                                let save = p.pos;
                                let first = p.next("start")?;
                                let is_single = first.parse::<usize>().is_ok()
                                    && !first.contains('.')
                                    && (p.peek().is_none() || p.at_keyword());
                                if is_single && ns > 1 {
                                    let s: usize = first.parse().unwrap_or(0);
                                    if s >= ns {
                                        p.pos = save;
                                        return p.err(format!(
                                            "start state index {s} out of range (< {ns})"
                                        ));
                                    }
                                    let mut v = vec![0.0; ns];
                                    v[s] = 1.0;
                                    start = Some(v);
                                } else {
                                    p.pos = save;
                                    let v = p.numbers(ns, "a start probability")?;
                                    if v.iter().any(|&x| x < 0.0) {
                                        p.pos = save;
                                        return p.err("start: probabilities must be ≥ 0");
                                    }
                                    let sum: f64 = v.iter().sum();
                                    if sum <= 0.0 {
                                        p.pos = save;
                                        return p.err("start: probabilities sum to 0");
                                    }
                                    start = Some(v);
                                }
                            }
                        }
                    }
                }
            }
            _ => unreachable!("at_keyword only accepts known keywords"),
        }
    }
    let discount = match discount {
        Some(d) => d,
        None => return p.err("expected 'discount: VALUE' in the preamble"),
    };
    for (what, v) in [
        ("states", &p.states),
        ("actions", &p.actions),
        ("observations", &p.observations),
    ] {
        if v.is_empty() {
            return p.err(format!("expected '{what}:' in the preamble"));
        }
    }
    let (ns, na, no) = (p.states.len(), p.actions.len(), p.observations.len());
    if na.saturating_mul(ns) > MAX_TABLE || ns.saturating_mul(no) > MAX_TABLE {
        return p.err(format!(
            "model too large: {ns} states, {na} actions, {no} observations (limit {MAX_TABLE} table entries)"
        ));
    }
    let mut trans = vec![Row::default(); na * ns];
    let mut obs = vec![Row::default(); na * ns];
    let mut rewards: Vec<RewardEntry> = Vec::new();
    while let Some(key) = p.peek() {
        let line_start = p.pos;
        if !matches!(key, "T" | "O" | "R") || p.toks.get(p.pos + 1).map(|t| t.text) != Some(":") {
            return p.err(format!(
                "expected 'T:', 'O:' or 'R:' (or a preamble line before them), found '{key}'"
            ));
        }
        p.pos += 2;
        let a = p.element(Kind::Action)?;
        match key {
            "T" | "O" => {
                let (k2, n2) = if key == "T" {
                    (Kind::State, ns)
                } else {
                    (Kind::Observation, no)
                };
                let table = if key == "T" { &mut trans } else { &mut obs };
                if p.peek() == Some(":") {
                    p.pos += 1;
                    let s = p.element(Kind::State)?;
                    if p.peek() == Some(":") {
                        p.pos += 1;
                        let c = p.element(k2)?;
                        let v = p.number("a probability")?;
                        for a in range(a, na) {
                            for s in range(s, ns) {
                                let row = &mut table[a * ns + s];
                                match c {
                                    None if v == 0.0 => row.0.clear(),
                                    _ => {
                                        for c in range(c, n2) {
                                            row.set(c, v);
                                        }
                                    }
                                }
                            }
                        }
                    } else {
                        let row = if p.peek() == Some("uniform") {
                            p.pos += 1;
                            vec![1.0 / n2 as f64; n2]
                        } else {
                            p.numbers(n2, &format!("a row of {n2} probabilities"))?
                        };
                        for a in range(a, na) {
                            for s in range(s, ns) {
                                for (c, &v) in row.iter().enumerate() {
                                    table[a * ns + s].set(c, v);
                                }
                            }
                        }
                    }
                } else {
                    match p.peek() {
                        Some("uniform") => {
                            p.pos += 1;
                            let row = Row((0..n2 as u32).map(|c| (c, 1.0 / n2 as f64)).collect());
                            for a in range(a, na) {
                                for s in 0..ns {
                                    table[a * ns + s] = row.clone();
                                }
                            }
                        }
                        Some("identity") => {
                            p.pos += 1;
                            if n2 != ns {
                                p.pos = line_start;
                                return p.err(format!(
                                    "'identity' needs a square matrix, but there are {ns} states and {n2} columns"
                                ));
                            }
                            for a in range(a, na) {
                                for s in 0..ns {
                                    table[a * ns + s] =
                                        Row([(s as u32, 1.0)].into_iter().collect());
                                }
                            }
                        }
                        _ => {
                            if ns.saturating_mul(n2) > MAX_TABLE {
                                return p.err(format!(
                                    "a {ns}x{n2} matrix is too large; use per-entry lines"
                                ));
                            }
                            let matrix = p.numbers(
                                ns * n2,
                                &format!("a {ns}x{n2} matrix of probabilities"),
                            )?;
                            for a in range(a, na) {
                                for s in 0..ns {
                                    table[a * ns + s] = Row((0..n2)
                                        .filter(|&c| matrix[s * n2 + c] != 0.0)
                                        .map(|c| (c as u32, matrix[s * n2 + c]))
                                        .collect());
                                }
                            }
                        }
                    }
                }
            }
            _ => {
                // R: a : s : s' : o value | R: a : s : s' row(o) | R: a : s matrix(s' × o)
                p.expect_colon()?;
                let s = p.element(Kind::State)?;
                let sign = if cost { -1.0 } else { 1.0 };
                if p.peek() == Some(":") {
                    p.pos += 1;
                    let s2 = p.element(Kind::State)?;
                    if p.peek() == Some(":") {
                        p.pos += 1;
                        let o = p.element(Kind::Observation)?;
                        let value = sign * p.number("a reward value")?;
                        rewards.push(RewardEntry { a, s, s2, o, value });
                    } else {
                        let row = p.numbers(no, &format!("a row of {no} rewards"))?;
                        for (o, v) in row.into_iter().enumerate() {
                            rewards.push(RewardEntry {
                                a,
                                s,
                                s2,
                                o: Some(o),
                                value: sign * v,
                            });
                        }
                    }
                } else {
                    let m = p.numbers(ns * no, &format!("a {ns}x{no} matrix of rewards"))?;
                    for (k, v) in m.into_iter().enumerate() {
                        rewards.push(RewardEntry {
                            a,
                            s,
                            s2: Some(k / no),
                            o: Some(k % no),
                            value: sign * v,
                        });
                    }
                }
            }
        }
    }
    let ferr = |message: String| ParseError {
        file: file.into(),
        line: 0,
        message,
    };
    let transitions: Vec<Vec<Vec<(usize, f64)>>> = (0..na)
        .map(|a| (0..ns).map(|s| trans[a * ns + s].to_list()).collect())
        .collect();
    let observation_probs: Vec<Vec<Vec<(usize, f64)>>> = (0..na)
        .map(|a| (0..ns).map(|s| obs[a * ns + s].to_list()).collect())
        .collect();
    let mut r = vec![vec![0.0; ns]; na];
    for (a, ra) in r.iter_mut().enumerate() {
        let for_a: Vec<&RewardEntry> = rewards
            .iter()
            .filter(|e| e.a.is_none_or(|x| x == a))
            .collect();
        for (s, rs) in ra.iter_mut().enumerate() {
            let entries: Vec<&&RewardEntry> = for_a
                .iter()
                .filter(|e| e.s.is_none_or(|x| x == s))
                .collect();
            let Some(last) = entries.last() else { continue };
            if last.s2.is_none() && last.o.is_none() {
                *rs = last.value;
                continue;
            }
            let mut total = 0.0;
            for &(s2, pt) in &transitions[a][s] {
                for &(o, po) in &observation_probs[a][s2] {
                    let v = entries
                        .iter()
                        .rev()
                        .find(|e| e.s2.is_none_or(|x| x == s2) && e.o.is_none_or(|x| x == o))
                        .map_or(0.0, |e| e.value);
                    total += pt * po * v;
                }
            }
            *rs = total;
        }
    }
    let spec = PomdpSpec {
        states: p.states,
        actions: p.actions,
        observations: p.observations,
        discount,
        transitions,
        observation_probs,
        rewards: r,
        initial: start,
    };
    Pomdp::new(spec).map_err(|e| ferr(format!("invalid model: {e}")))
}

/// Reads and parses a `.pomdp` file.
pub fn read(path: &std::path::Path) -> Result<Pomdp, Error> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ParseError {
        file: name.clone(),
        line: 0,
        message: format!("cannot read: {e}"),
    })?;
    parse(&text, &name)
}

/// Writes a model in `.pomdp` format (names, per-entry T and O, R(s,a) as `R: a : s : * : *`, start vector).
/// Information-reward variables and belief-dependent rewards are not representable and are not written.
pub fn write(m: &Pomdp) -> String {
    let mut s = String::new();
    let names = |v: &[String]| -> Vec<String> {
        v.iter()
            .enumerate()
            .map(|(i, n)| {
                let ok = !n.is_empty()
                    && n.chars()
                        .all(|c| c.is_ascii_alphanumeric() || "_-.".contains(c))
                    && n.parse::<f64>().is_err();
                if ok {
                    n.clone()
                } else {
                    format!(
                        "n{i}_{}",
                        n.replace(|c: char| !c.is_ascii_alphanumeric(), "_")
                    )
                }
            })
            .collect()
    };
    let (st, ac, ob) = (
        names(m.state_names()),
        names(m.action_names()),
        names(m.observation_names()),
    );
    let _ = writeln!(s, "discount: {}", m.discount());
    s.push_str("values: reward\n");
    let _ = writeln!(s, "states: {}", st.join(" "));
    let _ = writeln!(s, "actions: {}", ac.join(" "));
    let _ = writeln!(s, "observations: {}", ob.join(" "));
    s.push_str("start:");
    for x in m.initial().to_dense(m.n_states()) {
        let _ = write!(s, " {x}");
    }
    s.push('\n');
    for (a, an) in ac.iter().enumerate() {
        let t = m.transitions(a);
        for (i, name) in st.iter().enumerate() {
            let (ci, cv) = t.row(i);
            for (&j, &v) in ci.iter().zip(cv) {
                let _ = writeln!(s, "T: {} : {} : {} {}", an, name, st[j as usize], v);
            }
        }
        let o = m.observation_rows(a);
        for (i, name) in st.iter().enumerate() {
            let (ci, cv) = o.row(i);
            for (&j, &v) in ci.iter().zip(cv) {
                let _ = writeln!(s, "O: {} : {} : {} {}", an, name, ob[j as usize], v);
            }
        }
        for (i, &r) in m.reward(a).iter().enumerate() {
            if r != 0.0 {
                let _ = writeln!(s, "R: {} : {} : * : * {}", an, st[i], r);
            }
        }
    }
    s
}
