//! How to search: the algorithm, the heuristic and the options of a search.

use crate::heuristic::HeuristicKind;
use crate::limits::Limits;
use crate::store::Dedupe;
use serde::{Deserialize, Serialize};

/// Which search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Breadth-first: fewest steps (optimal for unit costs); goal test at generation.
    Bfs,
    /// Uniform-cost (Dijkstra): optimal.
    Ucs,
    /// A*: optimal with an admissible heuristic (see [`HeuristicKind::admissible`]).
    #[default]
    Astar,
    /// Greedy best-first by the heuristic alone, eager evaluation.
    Gbfs,
    /// Greedy best-first with deferred evaluation: successors are queued with their parent's
    /// estimate and evaluated only when taken from the queue.
    LazyGbfs,
    /// LAMA's search (Richter and Westphal): lazy greedy best-first taking turns between an hFF
    /// queue and a landmark-count queue (RHW landmarks counted from the start, with their
    /// orderings), each with its preferred-operator queue, boosted on progress.
    Lama,
    /// Weighted A*, `f = g + w·h` ([`SearchConfig::weight`]).
    Wastar,
    /// The authors' baseline: depth-first up to [`SearchConfig::depth_bound`] steps, rules and
    /// matches in order, no repeated-state detection.
    Dfs,
}

impl Algorithm {
    /// Whether the search returns optimal plans (with an admissible heuristic for A*).
    pub fn optimal(self) -> bool {
        matches!(self, Algorithm::Ucs | Algorithm::Astar)
    }
    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Bfs => "bfs",
            Algorithm::Ucs => "ucs",
            Algorithm::Astar => "astar",
            Algorithm::Gbfs => "gbfs",
            Algorithm::LazyGbfs => "lazy-gbfs",
            Algorithm::Lama => "lama",
            Algorithm::Wastar => "wastar",
            Algorithm::Dfs => "dfs",
        }
    }
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Algorithm, String> {
        Ok(match s {
            "bfs" => Algorithm::Bfs,
            "ucs" => Algorithm::Ucs,
            "astar" | "a*" => Algorithm::Astar,
            "gbfs" => Algorithm::Gbfs,
            "lazy-gbfs" | "lazy_gbfs" | "lazy" => Algorithm::LazyGbfs,
            "lama" => Algorithm::Lama,
            "wastar" | "wa*" => Algorithm::Wastar,
            "dfs" => Algorithm::Dfs,
            _ => return Err(format!("unknown search `{s}` (bfs, ucs, astar, gbfs, lazy-gbfs, lama, wastar, dfs)")),
        })
    }
}

/// How many expansions the lazy greedy search makes without a plan before it adds the
/// landmark count (the default of [`SearchConfig::landmarks_after`]).
pub const LANDMARKS_AFTER: u64 = 10_000;

/// The weights of the anytime search's weighted A* iterations, in order; the last repeats
/// (LAMA's).
pub const ANYTIME_WEIGHTS: [f64; 4] = [5.0, 3.0, 2.0, 1.0];

/// How to search.
#[derive(Clone, Debug)]
pub struct SearchConfig {
    /// The search.
    pub algorithm: Algorithm,
    /// The heuristic (ignored by bfs, ucs and dfs).
    pub heuristic: HeuristicKind,
    /// The weight of weighted A* (default 2).
    pub weight: f64,
    /// The depth bound of the depth-first baseline (default 20).
    pub depth_bound: u32,
    /// Use the heuristic's preferred operators in the greedy searches (a second queue of
    /// preferred successors, taken in turn with the first); default on.
    pub preferred_operators: bool,
    /// In the lazy greedy search with a relaxed heuristic whose relaxation keeps negative
    /// conditions, queue states by two estimates taken in turn (as LAMA takes turns between
    /// FF and its landmarks): the estimate without negative conditions, and the sum of it and
    /// the estimate with them; default on. Counting the steps that clear the way (put the held
    /// item down before the next) guides Taskography v3 and v4, where the plain estimate
    /// plateaus; alone it misleads v2's greedy descent, where the plain estimate does not.
    pub alternate: bool,
    /// In the lazy greedy search with a relaxed heuristic, once it has expanded this many
    /// states without reaching the goal, add LAMA's landmark count to the first estimate: facts
    /// every plan reaches, counted as not reached yet on the path to a state, or reached but
    /// needed again by the goal (see `heuristic/landmarks.rs`). It finds what the delete
    /// relaxation misses where one item cannot serve two goals (Taskography v4: two bowls
    /// wanted, one bowl taken back out of the first receptacle). Default
    /// `Some(LANDMARKS_AFTER)` ([`LANDMARKS_AFTER`] = 10,000): searches the relaxed plan
    /// guides well end before (Taskography v2 and v3 in under 1,000 expansions, v4's harder
    /// problems in about 9,000), and counting from the start finds the same problems with plans
    /// a third longer; `None`: never.
    pub landmarks_after: Option<u64>,
    /// How states are identified (default: up to isomorphism).
    pub dedupe: Dedupe,
    /// Run breadth-first search on the problem's ground form where it has one (rules that
    /// only add and delete facts about elements that never change, as PDDL's do; see
    /// [`crate::ground`]): states become bit sets of facts and a duplicate one hash lookup.
    /// Same states, same plans; default on.
    pub ground: bool,
    /// After the first plan, keep improving it until a limit: restarted weighted A* with
    /// falling weights ([`ANYTIME_WEIGHTS`], the last repeated), each pruning paths that cost
    /// as much as the best plan so far, with plus-one costs in the heuristic where costs
    /// differ (LAMA's anytime loop). A search that exhausts its bounded space proves the best
    /// plan optimal. Default off.
    pub anytime: bool,
    /// Resource limits.
    pub limits: Limits,
    /// Call the progress callback every this many expansions (0: never).
    pub progress_every: u64,
}

impl Default for SearchConfig {
    fn default() -> SearchConfig {
        SearchConfig {
            algorithm: Algorithm::Astar,
            heuristic: HeuristicKind::Blind,
            weight: 2.0,
            depth_bound: 20,
            preferred_operators: true,
            alternate: true,
            landmarks_after: Some(LANDMARKS_AFTER),
            dedupe: Dedupe::Isomorphism,
            ground: true,
            anytime: false,
            limits: Limits::default(),
            progress_every: 1000,
        }
    }
}

impl SearchConfig {
    /// A configuration with this search and heuristic, the rest default.
    pub fn new(algorithm: Algorithm, heuristic: HeuristicKind) -> SearchConfig {
        SearchConfig { algorithm, heuristic, ..SearchConfig::default() }
    }

    /// The configuration `catplan plan` uses when given no search: lazy greedy best-first
    /// search with hFF, preferred operators and, after [`LANDMARKS_AFTER`] expansions, the
    /// landmark count (LAMA's recipe; plans are not proven optimal).
    pub fn satisficing() -> SearchConfig {
        SearchConfig::new(Algorithm::LazyGbfs, HeuristicKind::HFF)
    }

    /// The configuration of `--optimal`: A* with hmax, which returns a cheapest plan.
    pub fn optimal() -> SearchConfig {
        SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax)
    }

    /// [`SearchConfig::choose`] from names as the command line writes them (`lazy-gbfs`,
    /// `hff`); an unknown name is an error that lists the known ones.
    pub fn choose_named(search: Option<&str>, heuristic: Option<&str>, optimal: bool) -> Result<SearchConfig, String> {
        let search = search.map(str::parse).transpose()?;
        let heuristic = heuristic.map(str::parse).transpose()?;
        Ok(SearchConfig::choose(search, heuristic, optimal))
    }

    /// The configuration for a search and a heuristic a user may leave out: neither gives
    /// [`SearchConfig::satisficing`], or [`SearchConfig::optimal`] when `optimal`; a search
    /// alone gets hFF if it is greedy (gbfs, lazy-gbfs, lama, wastar), hmax if it is A*, and none
    /// otherwise (bfs, ucs and dfs read none); a heuristic alone gets A* if it is admissible,
    /// lazy greedy search otherwise.
    pub fn choose(search: Option<Algorithm>, heuristic: Option<HeuristicKind>, optimal: bool) -> SearchConfig {
        let greedy =
            |s: Algorithm| matches!(s, Algorithm::Gbfs | Algorithm::LazyGbfs | Algorithm::Lama | Algorithm::Wastar);
        match (search, heuristic) {
            (None, None) if optimal => SearchConfig::optimal(),
            (None, None) => SearchConfig::satisficing(),
            (Some(s), None) if greedy(s) => SearchConfig::new(s, HeuristicKind::HFF),
            (Some(Algorithm::Astar), None) => SearchConfig::new(Algorithm::Astar, HeuristicKind::HMax),
            (Some(s), None) => SearchConfig::new(s, HeuristicKind::Blind),
            (None, Some(h)) if h.admissible() => SearchConfig::new(Algorithm::Astar, h),
            (None, Some(h)) => SearchConfig::new(Algorithm::LazyGbfs, h),
            (Some(s), Some(h)) => SearchConfig::new(s, h),
        }
    }

    /// Whether a plan this search returns for `problem` is a cheapest one: uniform-cost
    /// search; A* and weighted A* with weight at most 1 under an admissible heuristic;
    /// breadth-first search where every rule costs the same.
    pub fn proves_optimal(&self, problem: &crate::Problem) -> bool {
        let admissible = self.heuristic.admissible();
        match self.algorithm {
            Algorithm::Ucs => true,
            Algorithm::Astar => admissible,
            Algorithm::Wastar => admissible && self.weight <= 1.0,
            Algorithm::Bfs => {
                problem.rules.iter().all(|r| r.has_fixed_cost())
                    && problem.rules.windows(2).all(|w| w[0].cost == w[1].cost)
            }
            Algorithm::Gbfs | Algorithm::LazyGbfs | Algorithm::Lama | Algorithm::Dfs => false,
        }
    }
}
