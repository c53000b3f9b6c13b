//! LAMA's anytime loop ([`SearchConfig::anytime`](super::SearchConfig::anytime)): after the
//! first plan, lazy weighted A* ([`lazy`], with the relaxed plan's and the landmarks' queues
//! and preferred operators) starts over from the initial state with falling weights
//! ([`ANYTIME_WEIGHTS`], the last repeated), each following only paths cheaper than the best
//! plan so far, with plus-one costs in the estimates where the rules' costs differ. Each plan
//! found is cheaper than the one before. A search that runs out of states shows that no
//! cheaper plan exists: the best one is then optimal (whatever the weight, since only the
//! bound prunes and cheaper paths reopen states).

use super::{lazy, Engine, Outcome};
use crate::config::ANYTIME_WEIGHTS;
use crate::limits::LimitKind;
use crate::outcome::PlanError;
use crate::plan::Plan;

/// How the improving ended: the best plan, whether it is proven optimal, and the limit that
/// stopped it otherwise.
pub(crate) struct Improved {
    pub(crate) best: Plan,
    pub(crate) proven: bool,
    pub(crate) limit: Option<LimitKind>,
}

/// Improves `first` until a limit or a proof, calling `improved` with each cheaper plan and
/// the seconds since the search started.
pub(crate) fn improve(
    e: &mut Engine<'_, '_>,
    first: Plan,
    improved: &mut dyn FnMut(&Plan, f64),
) -> Result<Improved, PlanError> {
    let mut best = first;
    e.use_plus_one_costs();
    let last = ANYTIME_WEIGHTS[ANYTIME_WEIGHTS.len() - 1];
    let mut weights = ANYTIME_WEIGHTS.into_iter();
    loop {
        if best.steps.is_empty() {
            return Ok(Improved { best, proven: true, limit: None });
        }
        e.restart(best.cost);
        let outcome = lazy::search(e, Some(weights.next().unwrap_or(last)));
        match e.settled(outcome) {
            Outcome::Solved(id) => {
                let plan = e.extract(id)?;
                if plan.cost >= best.cost {
                    // (Only rounding could make a path under the bound replay at its cost.)
                    return Ok(Improved { best, proven: false, limit: None });
                }
                improved(&plan, e.budget.elapsed().as_secs_f64());
                best = plan;
            }
            Outcome::Unsolvable => return Ok(Improved { best, proven: true, limit: None }),
            Outcome::Limit(k) => return Ok(Improved { best, proven: false, limit: Some(k) }),
        }
    }
}
