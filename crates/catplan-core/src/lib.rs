//! The categorical engine of catplan: schemas (small categories presented by generators and
//! path equations), attributed C-sets (world states as typed relational databases),
//! homomorphism search, limits and colimits, presentations, DPO rewriting, the category of
//! elements, and isomorphism testing.
//!
//! This crate does no I/O and knows nothing of the `.cat` language or PDDL; everything here
//! can be used from Rust directly. See `ARCHITECTURE.md` at the repository root for the map.
//!
//! # Example: the two ways a path of length 2 sits in a path of length 3
//! ```
//! use catplan_core::{schema::examples, CSet, count_homomorphisms, HomOptions};
//! use std::sync::Arc;
//! let g = Arc::new(examples::graph());
//! let path = |n: u32| {
//!     let mut x = CSet::new(g.clone());
//!     let (v, e) = (g.ob_by_name("V").unwrap(), g.ob_by_name("E").unwrap());
//!     let (src, tgt) = (g.hom_by_name("src").unwrap(), g.hom_by_name("tgt").unwrap());
//!     x.add_parts(v, n);
//!     for i in 0..n - 1 {
//!         let edge = x.add_part(e);
//!         x.set_subpart(edge, src, i);
//!         x.set_subpart(edge, tgt, i + 1);
//!     }
//!     x
//! };
//! assert_eq!(count_homomorphisms(&path(3), &path(4), &HomOptions::default()), 2);
//! ```
//!
//! References: Aguinaldo et al., "A Categorical Representation Language and Computational
//! System for Knowledge-Based Robotic Task Planning" (arXiv 2305.17208); Brown et al.,
//! "Computational category-theoretic rewriting" (ICGT 2022); Catlab.jl and
//! AlgebraicRewriting.jl.
#![deny(missing_docs)]
// Errors carry the names a user needs to see; they are built only on failure paths.
#![allow(clippy::result_large_err)]

pub mod amalgam;
mod applicable;
mod chunked;
pub mod colimit;
pub mod cset;
pub mod derived;
mod display;
mod dpo;
pub mod elements;
pub mod error;
pub mod expr;
mod extension;
pub mod hom;
pub mod iso;
pub mod limit;
pub mod morphism;
pub mod names;
pub mod present;
pub mod rewrite;
pub mod schema;
pub mod unionfind;
pub mod value;

pub use amalgam::ForallBlock;
pub use colimit::{coequalizer, colimit, colimit_in, coproduct, pushout, Colimit};
pub use cset::{CSet, Part, PathValue, UNDEF};
pub use derived::{Closure, Derivation, DerivedError, DerivedRelations};
pub use error::{CSetError, ColimitError, MorphismError, SchemaError};
pub use expr::{BinOp, Expr, UnOp};
pub use hom::{
    count_homomorphisms, homomorphism, homomorphism_extending, homomorphisms, is_homomorphic, HomOptions, ObSet,
    SearchPlan,
};
pub use iso::{invariant_hash, is_isomorphic, isomorphism, isomorphisms};
pub use limit::{equalizer, limit, limit_in, product, pullback, terminal, Limit};
pub use morphism::Morphism;
pub use present::{elaborate, representable, Elaborated, PresEquation, PresentError, Presentation, Rhs, Term};
pub use rewrite::{
    BlockCopy, CompiledRule, Element, Match, Nac, RewriteError, Rewritten, Rule, RuleError, Update, Violation,
};
pub use schema::{AttrId, AttrTypeId, HomId, ObId, Path, Schema, SchemaBuilder, ValueType};
pub use value::Value;
