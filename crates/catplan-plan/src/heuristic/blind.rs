//! The blind heuristic: 0 everywhere. Admissible and consistent; with it A* is uniform-cost
//! search.

/// The blind estimate.
pub(crate) fn blind() -> f64 {
    0.0
}
