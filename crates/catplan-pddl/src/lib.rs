//! PDDL syntax for catplan: a lexer and parser for domain and problem files that keeps a byte
//! [`Span`] on every node, a typed syntax tree ([`Domain`], [`Problem`]), a writer back to
//! PDDL text, and IPC plan files.
//!
//! This crate knows nothing of C-sets or rules: it gives the translator (which turns a
//! domain's actions into DPO rules, DESIGN.md §5) a clean tree, and keeps every construct it
//! recognises, even those a STRIPS translation refuses (`or`, `forall`, conditional effects
//! `when`, numeric effects, `:derived`, `:durative-action`), so that the refusal can name the
//! construct and its place. [`LineIndex`] turns a span into a line and column.
//!
//! # Brief overview
//!
//! - [`parse_domain`], [`parse_problem`] and [`parse_file`] parse text; they never panic, and
//!   every [`ParseError`] says what was expected, what was found, and where.
//! - [`write_domain`] and [`write_problem`] write a tree back to text that parses to the same
//!   tree up to spans ([`Domain::without_spans`]).
//! - [`parse_plan`] and [`write_plan`] read and write IPC plan files (`(pick-up a)` a line,
//!   `; cost = N (unit cost)`), as VAL's `Validate` accepts them.
//!
//! Names are case-insensitive: a [`Name`] keeps its original spelling (for output) and its
//! lowercase form (for comparison). Untyped entries of typed lists get the type `object`.
//!
//! # Examples
//!
//! ```
//! use catplan_pddl::{parse_domain, Effect, LineIndex};
//!
//! let src = "(define (domain switch)
//!   (:predicates (on ?x) (off ?x))
//!   (:action flip :parameters (?x)
//!     :precondition (off ?x)
//!     :effect (when (off ?x) (and (on ?x) (not (off ?x))))))";
//! let domain = parse_domain(src).unwrap();
//! let flip = domain.action("flip").unwrap();
//! let Some(Effect::When { span, .. }) = &flip.effect else { panic!() };
//! let at = LineIndex::new(src).line_col(span.start);
//! assert_eq!((at.line, at.column), (5, 13));
//! ```
//!
//! The tests in `tests/` parse the IPC instances in `tests/data/` and the Taskography
//! benchmark in `shared/benchmarks/`, and check the round trip and that no input panics.

#![deny(missing_docs)]

mod ast;
mod error;
mod lexer;
mod parser;
mod plan_file;
mod sexpr;
mod span;
mod writer;

pub use ast::{
    Action, ArithmeticOp, Atom, Comparison, Condition, DerivedRule, Domain, Effect, FunctionDecl, FunctionTerm,
    InitElement, Metric, Name, NumExpr, Number, NumericOp, Optimization, PddlFile, PredicateDecl, Problem, Term, Type,
    TypedName, Unsupported, UnsupportedKind,
};
pub use error::{ErrorKind, ParseError};
pub use lexer::{tokenize, Token, TokenKind};
pub use parser::{parse_domain, parse_file, parse_problem};
pub use plan_file::{parse_plan, write_plan, CostKind, Plan, PlanCost, PlanStep};
pub use span::{LineCol, LineIndex, Span};
pub use writer::{write_domain, write_problem};
