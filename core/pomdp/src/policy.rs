//! α-vector policies and SARSOP's XML policy format (`<Policy>` / `<AlphaVector>` / `<Vector>`).

use crate::error::ParseError;
use crate::{Belief, Error};
use std::fmt::Write as _;

/// One α-vector: a linear lower bound on the value function, with the action that achieves it.
#[derive(Clone, Debug, PartialEq)]
pub struct AlphaVector {
    /// The domain action to take where this vector is maximal.
    pub action: usize,
    /// Values over states (length |S|).
    pub values: Vec<f64>,
}

/// A policy given by a set of α-vectors: act with the vector maximal at the current belief.
#[derive(Clone, Debug, PartialEq)]
pub struct AlphaPolicy {
    /// Number of states the vectors are defined over.
    pub n_states: usize,
    /// The vectors.
    pub vectors: Vec<AlphaVector>,
}

impl AlphaPolicy {
    /// The best vector at `b`: `(index, value)`; `None` if the policy is empty.
    pub fn best(&self, b: &Belief) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (i, v) in self.vectors.iter().enumerate() {
            let x = b.dot(&v.values);
            if best.is_none_or(|(_, bv)| x > bv) {
                best = Some((i, x));
            }
        }
        best
    }

    /// The lower-bound value at `b` (−∞ for an empty policy).
    pub fn value(&self, b: &Belief) -> f64 {
        self.best(b).map_or(f64::NEG_INFINITY, |(_, v)| v)
    }

    /// The action to take at `b`.
    pub fn action(&self, b: &Belief) -> Option<usize> {
        self.best(b).map(|(i, _)| self.vectors[i].action)
    }

    /// Serialises in SARSOP's policy format (dense `<Vector>` rows, `obsValue="0"` for flat models).
    pub fn to_sarsop_xml(&self, model_name: &str) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n");
        let _ = writeln!(
            s,
            "<Policy version=\"0.1\" type=\"value\" model=\"{}\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\"policyx.xsd\">",
            xml_escape(model_name)
        );
        let _ = writeln!(
            s,
            "<AlphaVector vectorLength=\"{}\" numObsValue=\"1\" numVectors=\"{}\">",
            self.n_states,
            self.vectors.len()
        );
        for v in &self.vectors {
            let _ = write!(s, "<Vector action=\"{}\" obsValue=\"0\">", v.action);
            for x in &v.values {
                let _ = write!(s, "{x} ");
            }
            s.push_str("</Vector>\n");
        }
        s.push_str("</AlphaVector>\n</Policy>\n");
        s
    }

    /// Parses SARSOP's policy format (`<Vector>` dense rows and `<SparseVector>` with `<Entry>i v</Entry>`).
    /// `file` names the source in error messages.
    pub fn from_sarsop_xml(text: &str, file: &str) -> Result<AlphaPolicy, Error> {
        let doc = roxmltree::Document::parse(text).map_err(|e| ParseError {
            file: file.into(),
            line: e.pos().row as usize,
            message: format!("malformed XML: {e}"),
        })?;
        let line = |n: roxmltree::Node| doc.text_pos_at(n.range().start).row as usize;
        let err = |n: roxmltree::Node, m: String| {
            Error::from(ParseError {
                file: file.into(),
                line: line(n),
                message: m,
            })
        };
        let root = doc.root_element();
        if root.tag_name().name() != "Policy" {
            return Err(err(root, "expected a <Policy> root element".into()));
        }
        let av = root
            .children()
            .find(|n| n.has_tag_name("AlphaVector"))
            .ok_or_else(|| err(root, "expected an <AlphaVector> element".into()))?;
        let len: usize = av
            .attribute("vectorLength")
            .and_then(|x| x.trim().parse().ok())
            .ok_or_else(|| err(av, "expected attribute vectorLength=\"N\"".into()))?;
        let mut vectors: Vec<AlphaVector> = Vec::new();
        for n in av.children().filter(|n| n.is_element()) {
            let action: usize = n
                .attribute("action")
                .and_then(|x| x.trim().parse().ok())
                .ok_or_else(|| err(n, "expected attribute action=\"INDEX\"".into()))?;
            if (vectors.len() + 1).saturating_mul(len) > MAX_POLICY_VALUES {
                return Err(err(
                    n,
                    format!(
                        "{} vectors of vectorLength {len} exceed the {MAX_POLICY_VALUES} values a \
                         policy may hold",
                        vectors.len() + 1
                    ),
                ));
            }
            let values = match n.tag_name().name() {
                "Vector" => {
                    let text = n.text().unwrap_or("");
                    let nums: Result<Vec<f64>, _> =
                        text.split_whitespace().map(str::parse::<f64>).collect();
                    let nums = nums.map_err(|_| err(n, "expected numbers in <Vector>".into()))?;
                    if nums.len() != len {
                        return Err(err(
                            n,
                            format!("expected {len} numbers in <Vector>, found {}", nums.len()),
                        ));
                    }
                    nums
                }
                "SparseVector" => {
                    let mut values = vec![0.0; len];
                    for e in n.children().filter(|c| c.has_tag_name("Entry")) {
                        let t: Vec<&str> = e.text().unwrap_or("").split_whitespace().collect();
                        let parsed = (t.len() == 2)
                            .then(|| Some((t[0].parse::<usize>().ok()?, t[1].parse::<f64>().ok()?)))
                            .flatten();
                        match parsed {
                            Some((i, x)) if i < len => values[i] = x,
                            _ => {
                                return Err(err(
                                    e,
                                    format!(
                                        "expected <Entry>INDEX VALUE</Entry> with INDEX < {len}"
                                    ),
                                ))
                            }
                        }
                    }
                    values
                }
                other => {
                    return Err(err(
                        n,
                        format!("expected <Vector> or <SparseVector>, found <{other}>"),
                    ))
                }
            };
            vectors.push(AlphaVector { action, values });
        }
        Ok(AlphaPolicy {
            n_states: len,
            vectors,
        })
    }
}

/// The most values (vectors × vectorLength) a policy file may declare: 2^27 (1 GiB of f64), far above any
/// policy objsearch solves, so that a corrupt length is an error instead of an allocation the machine cannot
/// make.
const MAX_POLICY_VALUES: usize = 1 << 27;

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}
