//! ProbLog 2 compatible exact inference in pure Rust.
//!
//! The pipeline mirrors ProbLog 2, each stage usable on its own:
//! [`parser`] (text → clause terms) → [`program`] (clause database) → [`ground`] (tabled,
//! relevance-driven grounding into a ground program) → [`compile`] (independent components, each
//! compiled to a BDD with positive cycles resolved by least-fixpoint iteration) → weighted model
//! counting in extended-exponent arithmetic ([`num`]), so that evidence of probability far below
//! 1e-308 still gives exact posteriors. [`Engine`] ties them together with incremental evidence.
//!
//! ```
//! use problog::{engine::parse_atom, Engine};
//!
//! let program = "object(coke). mobility(coke, 1).
//!     0.33::is_in(X,counter); 0.33::is_in(X,table); 0.33::is_in(X,bench) :- object(X).
//!     P::seen(X,Y,T1,T2) :- is_in(X,Y), mobility(X,M), P is 0.6+0.1*exp(-(T1-T2)/(10*M)).
//!     P::seen(X,Y,T1,T2) :- \\+is_in(X,Y), mobility(X,M), P is 0.3-0.1*exp(-(T1-T2)/(10*M)).";
//! let mut engine = Engine::from_source(program)?;
//! let ids = engine.add_query(&parse_atom("is_in(coke,X)")?.0)?; // counter, table, bench
//! engine.add_evidence_text("seen(coke,table,10,5)", true)?;
//! let table = ids[1];
//! assert!((engine.probabilities()?[table] - 0.57618449).abs() < 1e-8);
//! engine.retract_evidence(&parse_atom("seen(coke,table,10,5)")?.0)?;
//! assert!((engine.probability(table)? - 0.33).abs() < 1e-12);
//! # Ok::<(), problog::Error>(())
//! ```

pub mod bdd;
pub mod builtins;
pub mod compile;
pub mod engine;
pub mod error;
pub mod file;
pub mod ground;
pub mod library;
pub mod num;
pub mod output;
pub mod parser;
pub mod program;
pub mod propagate;
pub mod term;
pub mod workload;

pub use engine::{Engine, QueryId};
pub use error::Error;
pub use parser::Loc;
pub use term::{Show, Term};

/// Parses, grounds and evaluates a program's queries, returning ProbLog's `problog FILE` output text.
pub fn run_source(src: &str) -> Result<String, Error> {
    let mut engine = Engine::from_source(src)?;
    let results = engine.query_all()?;
    Ok(output::format_results(&results))
}
