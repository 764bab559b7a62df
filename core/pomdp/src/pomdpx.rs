//! The factored POMDPX (XML) format of SARSOP, read and flattened into a [`Pomdp`].
//!
//! Supported: `<Discount>`; `<StateVar>` (with `<ValueEnum>` or `<NumValues>`; `fullyObs` is accepted and
//! ignored: the model is flattened), one `<ActionVar>`, any number of `<ObsVar>`s, `<RewardVar>`;
//! `<InitialStateBelief>` with one `<CondProb>` per state variable and `<Parent>null</Parent>`;
//! `<StateTransitionFunction>` CondProbs whose parents are the action and previous-step state variables;
//! `<ObsFunction>` CondProbs whose parents are the action and current-step state variables; `<RewardFunction>`
//! `<Func>`s (summed) whose parents are the action and previous-step state variables. Parameters are
//! `type="TBL"` tables of `<Entry>`s with an `<Instance>` (value names, indices, `*` = every value with the same
//! number, `-` = every value, one number each, row-major) and a `<ProbTable>`/`<ValueTable>` (numbers, one
//! number broadcast, `identity` or `uniform`). Later entries override earlier ones.
//!
//! Variables marked `fullyObs="true"` become the model's observed classes
//! ([`Pomdp::with_observed_classes`]), which the solver uses to search fewer α-vectors.
//!
//! Flattening: the joint state index is mixed-radix over the state variables in declaration order (the first
//! one most significant); the joint observation likewise over the observation variables.

use crate::error::ParseError;
use crate::{Error, Pomdp, PomdpSpec};
use roxmltree::{Document, Node};

struct Var {
    prev: String,
    curr: String,
    values: Vec<String>,
    fully_observed: bool,
}

struct Named {
    name: String,
    values: Vec<String>,
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Ref {
    Action,
    Prev(usize),
    Curr(usize),
    Obs(usize),
}

/// A dense table over (parents..., child) or (parents...) for rewards.
struct Table {
    parents: Vec<Ref>,
    dims: Vec<usize>,
    data: Vec<f64>,
}

impl Table {
    fn index(&self, vals: &[usize]) -> usize {
        vals.iter()
            .zip(&self.dims)
            .fold(0, |acc, (&v, &d)| acc * d + v)
    }
}

struct Ctx<'a> {
    file: &'a str,
    doc: &'a Document<'a>,
}

impl<'a> Ctx<'a> {
    fn err<T>(&self, n: Node, message: impl Into<String>) -> Result<T, ParseError> {
        Err(ParseError {
            file: self.file.into(),
            line: self.doc.text_pos_at(n.range().start).row as usize,
            message: message.into(),
        })
    }

    fn child<'n>(&self, n: Node<'n, 'n>, tag: &str) -> Result<Node<'n, 'n>, ParseError> {
        match n.children().find(|c| c.has_tag_name(tag)) {
            Some(c) => Ok(c),
            None => self.err(
                n,
                format!(
                    "expected a <{tag}> element inside <{}>",
                    n.tag_name().name()
                ),
            ),
        }
    }

    fn values(&self, n: Node) -> Result<Vec<String>, ParseError> {
        if let Some(e) = n.children().find(|c| c.has_tag_name("ValueEnum")) {
            let v: Vec<String> = e
                .text()
                .unwrap_or("")
                .split_whitespace()
                .map(String::from)
                .collect();
            if v.is_empty() {
                return self.err(e, "expected at least one value in <ValueEnum>");
            }
            return Ok(v);
        }
        if let Some(e) = n.children().find(|c| c.has_tag_name("NumValues")) {
            return match e.text().unwrap_or("").trim().parse::<usize>() {
                Ok(k) if k > 0 => Ok((0..k).map(|i| format!("s{i}")).collect()),
                _ => self.err(e, "expected a positive integer in <NumValues>"),
            };
        }
        self.err(n, "expected <ValueEnum> or <NumValues>")
    }
}

struct Vars {
    state: Vec<Var>,
    obs: Vec<Named>,
    action: Named,
    reward: String,
}

impl Vars {
    fn lookup(&self, name: &str) -> Option<Ref> {
        if name == self.action.name {
            return Some(Ref::Action);
        }
        for (i, v) in self.state.iter().enumerate() {
            if v.prev == name {
                return Some(Ref::Prev(i));
            }
            if v.curr == name {
                return Some(Ref::Curr(i));
            }
        }
        self.obs.iter().position(|o| o.name == name).map(Ref::Obs)
    }

    fn domain(&self, r: Ref) -> &[String] {
        match r {
            Ref::Action => &self.action.values,
            Ref::Prev(i) | Ref::Curr(i) => &self.state[i].values,
            Ref::Obs(i) => &self.obs[i].values,
        }
    }
}

/// Reads a `<CondProb>` or `<Func>` into a dense table. `child` is the variable the table is for (None for
/// rewards, whose `<Var>` is the reward variable).
fn read_table(
    cx: &Ctx,
    vars: &Vars,
    n: Node,
    allowed: &dyn Fn(Ref) -> bool,
    is_reward: bool,
) -> Result<(Option<Ref>, Table), ParseError> {
    let var_node = cx.child(n, "Var")?;
    let var_name = var_node.text().unwrap_or("").trim().to_string();
    let child = if is_reward {
        if var_name != vars.reward {
            return cx.err(
                var_node,
                format!(
                    "expected the reward variable '{}', found '{var_name}'",
                    vars.reward
                ),
            );
        }
        None
    } else {
        match vars.lookup(&var_name) {
            Some(r) => Some(r),
            None => return cx.err(var_node, format!("unknown variable '{var_name}'")),
        }
    };
    let parent_node = cx.child(n, "Parent")?;
    let ptext = parent_node.text().unwrap_or("").trim();
    let mut parents = Vec::new();
    if ptext != "null" {
        for p in ptext.split_whitespace() {
            match vars.lookup(p) {
                Some(r) if allowed(r) => parents.push(r),
                Some(_) => return cx.err(parent_node, format!("parent '{p}' is not supported here (transitions: action and previous-step state variables; observations: action and current-step state variables; rewards: action and previous-step state variables)")),
                None => return cx.err(parent_node, format!("unknown parent variable '{p}'")),
            }
        }
    }
    let mut refs = parents.clone();
    if let Some(c) = child {
        refs.push(c);
    }
    let dims: Vec<usize> = refs.iter().map(|&r| vars.domain(r).len()).collect();
    let size: usize = dims.iter().product();
    if size > 200_000_000 {
        return cx.err(
            n,
            format!("table of {size} entries is too large to flatten"),
        );
    }
    let mut table = Table {
        parents: refs.clone(),
        dims: dims.clone(),
        data: vec![0.0; size],
    };
    let param = cx.child(n, "Parameter")?;
    if let Some(t) = param.attribute("type") {
        if t.trim() != "TBL" {
            return cx.err(
                param,
                format!("only Parameter type=\"TBL\" is supported, found '{t}'"),
            );
        }
    }
    let table_tag = if is_reward { "ValueTable" } else { "ProbTable" };
    for entry in param.children().filter(|c| c.is_element()) {
        if !entry.has_tag_name("Entry") {
            return cx.err(
                entry,
                format!("expected <Entry>, found <{}>", entry.tag_name().name()),
            );
        }
        let inst = cx.child(entry, "Instance")?;
        let toks: Vec<&str> = inst.text().unwrap_or("").split_whitespace().collect();
        if toks.len() != refs.len() {
            return cx.err(
                inst,
                format!(
                    "expected {} items in <Instance> (one per variable: {}), found {}",
                    refs.len(),
                    refs.len(),
                    toks.len()
                ),
            );
        }
        // Per position: Fixed(v), Star, Dash.
        let mut fixed: Vec<Option<usize>> = Vec::with_capacity(toks.len());
        let mut dash = Vec::new();
        for (k, &t) in toks.iter().enumerate() {
            match t {
                "*" => fixed.push(None),
                "-" => {
                    fixed.push(None);
                    dash.push(k);
                }
                _ => {
                    let dom = vars.domain(refs[k]);
                    let v = dom
                        .iter()
                        .position(|x| x == t)
                        .or_else(|| t.parse::<usize>().ok().filter(|&i| i < dom.len()));
                    match v {
                        Some(v) => fixed.push(Some(v)),
                        None => {
                            return cx.err(
                                inst,
                                format!(
                                    "'{t}' is not a value of variable {k} (expected one of: {})",
                                    dom.join(" ")
                                ),
                            )
                        }
                    }
                }
            }
        }
        let tnode = cx.child(entry, table_tag)?;
        let ttext = tnode.text().unwrap_or("").trim();
        let n_dash: usize = dash.iter().map(|&k| dims[k]).product();
        enum Vals {
            List(Vec<f64>),
            One(f64),
            Identity,
            Uniform(f64),
        }
        let vals = match ttext {
            "identity" => {
                if dash.len() < 2 || dims[dash[dash.len() - 1]] != dims[dash[dash.len() - 2]] {
                    return cx.err(tnode, "'identity' needs the last two '-' positions to have the same number of values");
                }
                Vals::Identity
            }
            "uniform" => {
                match child {
                    Some(c) if toks.last() == Some(&"-") || toks.last() == Some(&"*") => {
                        Vals::Uniform(1.0 / vars.domain(c).len() as f64)
                    }
                    _ => return cx.err(
                        tnode,
                        "'uniform' needs the last position (the variable itself) to be '-' or '*'",
                    ),
                }
            }
            _ => {
                let nums: Result<Vec<f64>, _> =
                    ttext.split_whitespace().map(str::parse::<f64>).collect();
                let nums = match nums {
                    Ok(v) if v.iter().all(|x| x.is_finite()) => v,
                    _ => {
                        return cx.err(
                            tnode,
                            format!("expected numbers, 'identity' or 'uniform' in <{table_tag}>"),
                        )
                    }
                };
                if nums.len() == 1 {
                    Vals::One(nums[0])
                } else if nums.len() == n_dash {
                    Vals::List(nums)
                } else {
                    return cx.err(tnode, format!("expected {n_dash} numbers in <{table_tag}> (one per combination of the '-' positions) or one, found {}", nums.len()));
                }
            }
        };
        // Enumerate every matching cell.
        let free: Vec<usize> = (0..refs.len()).filter(|&k| fixed[k].is_none()).collect();
        let mut cur: Vec<usize> = fixed.iter().map(|f| f.unwrap_or(0)).collect();
        let combos: usize = free.iter().map(|&k| dims[k]).product();
        for combo in 0..combos {
            let mut c = combo;
            for &k in free.iter().rev() {
                cur[k] = c % dims[k];
                c /= dims[k];
            }
            let dash_idx = dash.iter().fold(0, |acc, &k| acc * dims[k] + cur[k]);
            let v = match &vals {
                Vals::List(l) => l[dash_idx],
                Vals::One(x) | Vals::Uniform(x) => *x,
                Vals::Identity => {
                    let (a, b) = (dash[dash.len() - 1], dash[dash.len() - 2]);
                    if cur[a] == cur[b] {
                        1.0
                    } else {
                        0.0
                    }
                }
            };
            let idx = table.index(&cur);
            table.data[idx] = v;
        }
    }
    Ok((child, table))
}

/// Parses POMDPX text and flattens it. `file` names the source in error messages.
pub fn parse(text: &str, file: &str) -> Result<Pomdp, Error> {
    parse_located(text, file).map_err(Error::from)
}

fn parse_located(text: &str, file: &str) -> Result<Pomdp, ParseError> {
    let doc = Document::parse(text).map_err(|e| ParseError {
        file: file.into(),
        line: e.pos().row as usize,
        message: format!("malformed XML: {e}"),
    })?;
    let cx = Ctx { file, doc: &doc };
    let root = doc.root_element();
    if !root.has_tag_name("pomdpx") {
        return cx.err(root, "expected a <pomdpx> root element");
    }
    let dnode = cx.child(root, "Discount")?;
    let discount: f64 = match dnode.text().unwrap_or("").trim().parse() {
        Ok(d) => d,
        Err(_) => return cx.err(dnode, "expected a number in <Discount>"),
    };
    let vnode = cx.child(root, "Variable")?;
    let mut state = Vec::new();
    let mut obs = Vec::new();
    let mut action = None;
    let mut reward = None;
    for c in vnode.children().filter(|c| c.is_element()) {
        let attr = |name: &str| -> Result<String, ParseError> {
            match c.attribute(name) {
                Some(v) => Ok(v.trim().to_string()),
                None => cx.err(c, format!("expected attribute {name}=\"...\"")),
            }
        };
        match c.tag_name().name() {
            "StateVar" => state.push(Var {
                prev: attr("vnamePrev")?,
                curr: attr("vnameCurr")?,
                values: cx.values(c)?,
                fully_observed: c.attribute("fullyObs").is_some_and(|v| v.trim() == "true"),
            }),
            "ObsVar" => obs.push(Named {
                name: attr("vname")?,
                values: cx.values(c)?,
            }),
            "ActionVar" => {
                if action.is_some() {
                    return cx.err(c, "only one <ActionVar> is supported");
                }
                action = Some(Named {
                    name: attr("vname")?,
                    values: cx.values(c)?,
                });
            }
            "RewardVar" => reward = Some(attr("vname")?),
            other => return cx.err(c, format!("unexpected <{other}> in <Variable>")),
        }
    }
    if state.is_empty() || obs.is_empty() {
        return cx.err(vnode, "expected at least one <StateVar> and one <ObsVar>");
    }
    let Some(action) = action else {
        return cx.err(vnode, "expected an <ActionVar>");
    };
    let Some(reward) = reward else {
        return cx.err(vnode, "expected a <RewardVar>");
    };
    let vars = Vars {
        state,
        obs,
        action,
        reward,
    };
    let nv = vars.state.len();
    let radix: Vec<usize> = vars.state.iter().map(|v| v.values.len()).collect();
    let ns: usize = radix.iter().product();
    let orad: Vec<usize> = vars.obs.iter().map(|v| v.values.len()).collect();
    let no: usize = orad.iter().product();
    let na = vars.action.values.len();
    if ns > 5_000_000 {
        return cx.err(vnode, format!("{ns} joint states are too many to flatten"));
    }
    // Initial belief.
    let ib = cx.child(root, "InitialStateBelief")?;
    let mut prior: Vec<Option<Vec<f64>>> = (0..nv).map(|_| None).collect();
    for cp in ib.children().filter(|c| c.has_tag_name("CondProb")) {
        let (child, t) = read_table(&cx, &vars, cp, &|_| false, false)?;
        match child {
            Some(Ref::Prev(i)) => prior[i] = Some(t.data),
            _ => {
                return cx.err(
                    cp,
                    "expected a previous-step state variable (vnamePrev) in <Var>",
                )
            }
        }
    }
    // Transitions.
    let stf = cx.child(root, "StateTransitionFunction")?;
    let mut tcpt: Vec<Option<Table>> = (0..nv).map(|_| None).collect();
    for cp in stf.children().filter(|c| c.has_tag_name("CondProb")) {
        let (child, t) = read_table(
            &cx,
            &vars,
            cp,
            &|r| matches!(r, Ref::Action | Ref::Prev(_)),
            false,
        )?;
        match child {
            Some(Ref::Curr(i)) => tcpt[i] = Some(t),
            _ => {
                return cx.err(
                    cp,
                    "expected a current-step state variable (vnameCurr) in <Var>",
                )
            }
        }
    }
    let of = cx.child(root, "ObsFunction")?;
    let mut ocpt: Vec<Option<Table>> = (0..vars.obs.len()).map(|_| None).collect();
    for cp in of.children().filter(|c| c.has_tag_name("CondProb")) {
        let (child, t) = read_table(
            &cx,
            &vars,
            cp,
            &|r| matches!(r, Ref::Action | Ref::Curr(_)),
            false,
        )?;
        match child {
            Some(Ref::Obs(i)) => ocpt[i] = Some(t),
            _ => return cx.err(cp, "expected an observation variable in <Var>"),
        }
    }
    let rf = cx.child(root, "RewardFunction")?;
    let mut rfuncs = Vec::new();
    for f in rf.children().filter(|c| c.has_tag_name("Func")) {
        rfuncs.push(
            read_table(
                &cx,
                &vars,
                f,
                &|r| matches!(r, Ref::Action | Ref::Prev(_)),
                true,
            )?
            .1,
        );
    }
    let missing = |what: &str, name: &str| ParseError {
        file: file.into(),
        line: 0,
        message: format!("no {what} given for variable '{name}'"),
    };
    let prior: Vec<Vec<f64>> = prior
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            p.ok_or_else(|| missing("<InitialStateBelief> CondProb", &vars.state[i].prev))
        })
        .collect::<Result<_, _>>()?;
    let tcpt: Vec<Table> = tcpt
        .into_iter()
        .enumerate()
        .map(|(i, t)| t.ok_or_else(|| missing("transition CondProb", &vars.state[i].curr)))
        .collect::<Result<_, _>>()?;
    let ocpt: Vec<Table> = ocpt
        .into_iter()
        .enumerate()
        .map(|(i, t)| t.ok_or_else(|| missing("observation CondProb", &vars.obs[i].name)))
        .collect::<Result<_, _>>()?;

    let decode = |mut s: usize, out: &mut [usize]| {
        for k in (0..nv).rev() {
            out[k] = s % radix[k];
            s /= radix[k];
        }
    };
    // Reads the child distribution of a CPT given (action, prev values or curr values).
    let row = |t: &Table, a: usize, vals: &[usize], buf: &mut Vec<usize>| -> usize {
        buf.clear();
        for r in &t.parents[..t.parents.len() - 1] {
            buf.push(match *r {
                Ref::Action => a,
                Ref::Prev(i) | Ref::Curr(i) => vals[i],
                Ref::Obs(_) => 0,
            });
        }
        buf.push(0);
        t.index(buf)
    };
    let mut vals = vec![0usize; nv];
    let mut buf = Vec::new();
    let mut transitions = vec![vec![Vec::new(); ns]; na];
    let mut observation_probs = vec![vec![Vec::new(); ns]; na];
    let mut rewards = vec![vec![0.0; ns]; na];
    for s in 0..ns {
        decode(s, &mut vals);
        for a in 0..na {
            // Joint transition: product of per-variable rows.
            let mut joint: Vec<(usize, f64)> = vec![(0, 1.0)];
            for (i, t) in tcpt.iter().enumerate() {
                let base = row(t, a, &vals, &mut buf);
                let d = radix[i];
                let mut next = Vec::with_capacity(joint.len());
                for &(idx, p) in &joint {
                    for v in 0..d {
                        let q = t.data[base + v];
                        if q != 0.0 {
                            next.push((idx * d + v, p * q));
                        }
                    }
                }
                joint = next;
            }
            transitions[a][s] = joint;
            let mut ojoint: Vec<(usize, f64)> = vec![(0, 1.0)];
            for (j, t) in ocpt.iter().enumerate() {
                let base = row(t, a, &vals, &mut buf);
                let d = orad[j];
                let mut next = Vec::with_capacity(ojoint.len());
                for &(idx, p) in &ojoint {
                    for v in 0..d {
                        let q = t.data[base + v];
                        if q != 0.0 {
                            next.push((idx * d + v, p * q));
                        }
                    }
                }
                ojoint = next;
            }
            observation_probs[a][s] = ojoint;
            let mut r = 0.0;
            for f in &rfuncs {
                buf.clear();
                for rf in &f.parents {
                    buf.push(match *rf {
                        Ref::Action => a,
                        Ref::Prev(i) | Ref::Curr(i) => vals[i],
                        Ref::Obs(_) => 0,
                    });
                }
                r += f.data[f.index(&buf)];
            }
            rewards[a][s] = r;
        }
    }
    let mut initial = vec![0.0; ns];
    for (s, x) in initial.iter_mut().enumerate() {
        decode(s, &mut vals);
        *x = (0..nv).map(|i| prior[i][vals[i]]).product();
    }
    let joint_names =
        |rad: &[usize], names: &dyn Fn(usize, usize) -> String, n: usize| -> Vec<String> {
            (0..n)
                .map(|mut s| {
                    let mut parts = vec![String::new(); rad.len()];
                    for k in (0..rad.len()).rev() {
                        parts[k] = names(k, s % rad[k]);
                        s /= rad[k];
                    }
                    parts.join(",")
                })
                .collect()
        };
    let spec = PomdpSpec {
        states: joint_names(&radix, &|k, v| vars.state[k].values[v].clone(), ns),
        actions: vars.action.values.clone(),
        observations: joint_names(&orad, &|k, v| vars.obs[k].values[v].clone(), no),
        discount,
        transitions,
        observation_probs,
        rewards,
        initial: Some(initial),
    };
    let invalid = |e: Error| ParseError {
        file: file.into(),
        line: 0,
        message: format!("invalid model after flattening: {e}"),
    };
    let model = Pomdp::new(spec).map_err(invalid)?;
    if !vars.state.iter().any(|v| v.fully_observed) {
        return Ok(model);
    }
    // Class = joint value of the fully observed variables.
    let classes: Vec<u32> = (0..ns)
        .map(|s| {
            decode(s, &mut vals);
            (0..nv)
                .filter(|&i| vars.state[i].fully_observed)
                .fold(0usize, |acc, i| acc * radix[i] + vals[i]) as u32
        })
        .collect();
    model.with_observed_classes(classes).map_err(invalid)
}

/// Reads and parses a `.pomdpx` file.
pub fn read(path: &std::path::Path) -> Result<Pomdp, Error> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ParseError {
        file: name.clone(),
        line: 0,
        message: format!("cannot read: {e}"),
    })?;
    parse(&text, &name)
}
