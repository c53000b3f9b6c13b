//! Derived facts along a plan: every state holds the least fixpoint of the problem's derived
//! relations ([`catplan_core::DerivedRelations`]), recomputed after each step from the facts
//! the step left. A step's record of what it changed then lists every derived fact of the
//! state before as deleted and every one of the state after as added, so that code following
//! parts through a step (relaxed facts, colours) treats the derived types as rewritten.

use catplan_core::{CSet, Closure, Rewritten};

/// Recomputes the derived facts of a rewrite of `parent`, and records them as replaced.
pub(crate) fn close_step(closure: &Closure<'_>, parent: &CSet, rw: &mut Rewritten) {
    let s = parent.schema().clone();
    let derived: Vec<_> = s.obs().filter(|&o| closure.relations().is_derived(o)).collect();
    for &o in &derived {
        rw.deleted.extend(parent.parts(o).map(|p| (o, p)));
    }
    closure.close(&mut rw.state);
    for &o in &derived {
        rw.added.retain(|a| a.0 != o);
        rw.added.extend(rw.state.parts(o).map(|p| (o, p)));
    }
}
