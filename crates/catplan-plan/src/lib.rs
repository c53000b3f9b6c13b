//! Planning over attributed C-sets: world states are C-sets, actions are DPO rewrite rules
//! (catplan-core), goals are patterns that must embed. This crate holds the problem type, the
//! searches (breadth-first, uniform-cost, A*, weighted A*, greedy best-first eager and lazy,
//! and the depth-first baseline of the authors' AlgebraicPlanning.jl), the heuristics (blind,
//! goal-count, and hmax/hadd/hFF on the delete relaxation), a state store that identifies
//! states up to isomorphism, resource limits, statistics, and plan replay and validation.
//!
//! # Example: the paper's kitchen
//! ```
//! use catplan_core::{SchemaBuilder, Value, ValueType};
//! use catplan_plan::builder::{instance, Block, GoalBuilder, RuleBuilder};
//! use catplan_plan::{plan, validate, Algorithm, HeuristicKind, Problem, SearchConfig};
//! use std::sync::Arc;
//!
//! let mut b = SchemaBuilder::new();
//! let thing = b.add_ob("Thing").unwrap();
//! let loaf = b.add_ob("BreadLoaf").unwrap();
//! let stool = b.add_ob("Stool").unwrap();
//! let counter = b.add_ob("Countertop").unwrap();
//! let inon = b.add_ob("InOn").unwrap();
//! b.add_hom("loaf_is", loaf, thing).unwrap();
//! b.add_hom("stool_is", stool, thing).unwrap();
//! b.add_hom("counter_is", counter, thing).unwrap();
//! b.add_hom("above", inon, thing).unwrap();
//! b.add_hom("below", inon, thing).unwrap();
//! let s = Arc::new(b.build());
//!
//! let init = instance(&s, &Block::new()
//!     .gen("bread", "BreadLoaf").gen("counter", "Countertop").gen("stool", "Stool")
//!     .gen("r", "InOn").eq("r.above", "bread").eq("r.below", "counter")).unwrap();
//! let mv = RuleBuilder::new(&s, "move")
//!     .keep("loaf", "BreadLoaf").keep("from", "Thing").keep("to", "Thing")
//!     .delete("r", "InOn").eq("r.above", "loaf").eq("r.below", "from")
//!     .add("r2", "InOn").eq("r2.above", "loaf").eq("r2.below", "to")
//!     .forbid(Block::new().gen("x", "InOn").eq("x.below", "loaf"))
//!     .build().unwrap();
//! let goal = GoalBuilder::new(&s, Block::new()
//!     .gen("loaf", "BreadLoaf").gen("s", "Stool").gen("r", "InOn")
//!     .eq("r.above", "loaf").eq("r.below", "s")).pin("loaf", "bread").build().unwrap();
//! let problem = Problem::new(s.clone(), init, vec![mv], goal).unwrap()
//!     .with_generator_order(0, vec!["loaf".into(), "from".into(), "to".into(), "r".into()]).unwrap();
//!
//! let result = plan(&problem, &SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)).unwrap();
//! let found = result.plan().unwrap();
//! assert_eq!(found.to_string(), "move(loaf=bread, from=counter, to=stool)\n");
//! assert_eq!(found.cost, 1.0);
//! validate(&problem, &found.steps).unwrap();
//! ```
//!
//! # Identity of states
//! Two states are one search node when some isomorphism between them preserves attribute
//! values and the labels the goal pins (DESIGN §2.8). Other labels (generator names of the
//! initial state) are names for printing plans, not part of a state's identity: rules match
//! without looking at labels, and a goal looks only at its pins, so states that differ only in
//! unpinned labels have the same futures. (Respecting every label would keep "bread on the
//! counter" apart from the same fact re-created after moving the loaf away and back, and grow
//! the state space by a factor of up to two per initial fact.)
#![deny(missing_docs)]

mod avoid;
mod bits;
pub mod builder;
pub mod config;
mod derived;
pub mod goal;
pub mod ground;
pub mod heuristic;
pub mod limits;
pub mod outcome;
pub mod plan;
pub mod problem;
mod replay;
mod retype;
mod rows;
pub mod search;
pub mod stats;
pub mod store;
pub mod successor;
pub mod validate;

pub use goal::GoalChecker;
pub use heuristic::HeuristicKind;
pub use limits::{default_memory_ceiling_mb, LimitKind, Limits};
pub use plan::{parse_plan, Bindings, ParsePlanError, Plan, PlanStep};
pub use problem::{
    name_implied_parts, name_implied_parts_along, naming_hom_candidates, Forbid, Goal, Pin, Problem, ProblemError,
};
pub use search::{
    plan, plan_anytime, plan_with_progress, Algorithm, PlanError, Progress, SearchConfig, SearchResult, Status,
    ANYTIME_WEIGHTS, LANDMARKS_AFTER,
};
pub use stats::Stats;
pub use store::{Dedupe, Lookup, StateId, StateStore};
pub use successor::Successors;
pub use validate::{replay, validate, Replayer, Validation, ValidationError};
