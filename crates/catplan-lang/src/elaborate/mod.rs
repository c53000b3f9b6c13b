//! Elaboration: from the AST of a `.cat` file (and the files it imports) to `catplan-core`
//! values: schemas, labelled C-sets, DPO rules and problems, with every mistake reported as
//! a [`Diagnostic`](crate::Diagnostic) at its source.
//!
//! One concept a file: [`module`] (the result, the loader and the order of work), `schema`,
//! `presentation` (bodies to presentations, path insertion, `@label` pins), `instance`,
//! `rule`, `expr` (guards and computed values) and `problem`.

mod apart;
mod condition;
mod context;
mod cost;
mod derived;
mod expr;
mod forall;
mod instance;
mod invent;
mod merged;
pub mod module;
mod pins;
mod presentation;
mod problem;
mod rule;
mod schema;
mod vacuous;

pub use module::{
    elaborate_file, load, load_source, ForbidDecl, InstanceDef, ItemInfo, ItemKind, Loaded, Module, Pattern, Pin,
    ProblemDecl, RuleDef, SchemaDef,
};
