//! Search statistics, as the CLI prints them.

use serde::{Deserialize, Serialize};

/// What a search did.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    /// States expanded (their successors generated).
    pub expanded: u64,
    /// Successor states generated (rewrites carried out).
    pub generated: u64,
    /// States whose heuristic value was computed.
    pub evaluated: u64,
    /// Generated states pruned as duplicates of stored ones.
    pub duplicates: u64,
    /// Of those, duplicates only up to isomorphism: the tables differed (anonymous elements
    /// had other ids) and the isomorphism test identified them.
    pub iso_duplicates: u64,
    /// Distinct states stored.
    pub stored: u64,
    /// Stored states reached again more cheaply and queued again.
    pub reopened: u64,
    /// States the heuristic recognised as dead ends (infinite estimate), pruned.
    pub dead_ends: u64,
    /// Exact isomorphism tests run by the store.
    pub iso_tests: u64,
    /// Tests that found two states with equal hashes different.
    pub hash_collisions: u64,
    /// Matches of rules found (successor candidates), summed over expansions.
    pub matches: u64,
    /// Wall-clock time in seconds.
    pub time_secs: f64,
    /// Expanded states per second.
    pub states_per_second: f64,
    /// Peak resident memory of the process in MB, as sampled during the search.
    pub peak_memory_mb: f64,
    /// The heuristic value of the initial state (where a heuristic was used).
    pub initial_h: Option<f64>,
    /// The depth of the deepest node generated.
    pub max_depth: u32,
    /// Facts and ground actions of the delete relaxation (relaxed-plan heuristics only).
    pub relaxed_size: Option<(usize, usize)>,
    /// Ground actions, when the search ran on the problem's ground form (states as bit sets
    /// of facts; see [`SearchConfig::ground`](crate::SearchConfig::ground)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ground_actions: Option<u64>,
    /// Landmarks the lazy greedy search counted, once it did (see
    /// [`SearchConfig::landmarks_after`](crate::SearchConfig::landmarks_after)).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub landmarks: Option<u64>,
}
