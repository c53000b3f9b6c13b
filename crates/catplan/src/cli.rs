//! The command-line interface: subcommands and their options.

use clap::{Args, Parser, Subcommand};

mod db;
mod limit;
pub use db::*;
pub use limit::{CountLimit, TimeLimit};

/// Knowledge-based task planning over C-sets with DPO rewriting.
#[derive(Parser, Debug)]
#[command(
    name = "catplan",
    version,
    about,
    long_about = None,
    after_help = "The .cat language: docs/language.md in the catplan repository (error codes: docs/diagnostics.md)."
)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Parse and check `.cat` files; print a one-line summary per item.
    #[command(
        after_help = "Examples:\n  catplan check examples/kitchen/kitchen.cat\n  catplan check --json a.cat b.cat"
    )]
    Check(CheckArgs),
    /// Show a schema, an instance (one table per object type), a rule (its I, K, O and NACs)
    /// or a problem.
    #[command(
        after_help = "Examples:\n  catplan show examples/kitchen/kitchen.cat start\n  catplan show examples/kitchen/kitchen.cat move"
    )]
    Show(ShowArgs),
    /// List the valid matches of a rule in a state, or say why there is none (exit 3).
    #[command(after_help = "Example:\n  catplan match examples/kitchen/kitchen.cat --rule move --state start")]
    Match(MatchArgs),
    /// Apply a rule at one of its matches; print the new state and what changed.
    #[command(
        after_help = "Examples:\n  catplan apply examples/kitchen/kitchen.cat --rule move --state start\n  catplan apply examples/kitchen/kitchen.cat --rule move --state start -o after.cat"
    )]
    Apply(ApplyArgs),
    /// Export an item as Catlab JSON, Graphviz DOT, an SVG or PNG picture, or RDF (N-Triples,
    /// Turtle).
    #[command(
        after_help = "Examples:\n  catplan export examples/kitchen/kitchen.cat start --to turtle\n  catplan export examples/kitchen/kitchen.cat Kitchen --to dot -o kitchen.dot\n  catplan export examples/kitchen/kitchen.cat move --to svg -o move.svg\n  catplan export examples/kitchen/kitchen.cat start --to png --renderer graphviz -o start.png"
    )]
    Export(ExportArgs),
    /// Plan: search for a sequence of rule applications from the initial state to the goal.
    #[command(after_help = "Examples:
  catplan plan examples/kitchen/kitchen.cat
  catplan plan examples/hanoi/hanoi.cat --optimal --json
  catplan plan examples/blocksworld/blocksworld.cat --max-time 10 --plan-out plan.txt
  catplan plan --pddl domain.pddl problem.pddl --plan-out plan.ipc
  catplan plan examples/hanoi/hanoi.cat --search astar --heuristic hmax
  catplan plan --pddl domain.pddl problem.pddl --search lama --anytime --max-time 30 --plan-out plan.ipc

By default the search is satisficing: lazy greedy best-first with hFF, preferred operators and
landmarks (as LAMA), fast but not always cheapest. --optimal finds a cheapest plan (A* with hmax).
Searches: bfs, ucs, astar, gbfs, lazy-gbfs, lama (landmarks with a queue of their own), wastar, dfs
(the authors' depth-first baseline). --anytime improves the first plan until --max-time.
Heuristics: blind, goalcount, hmax, hadd, hff. Optimal: bfs (unit costs), ucs, astar with blind or hmax.
Problems whose rules only add and delete facts about named elements (every PDDL task) are searched on
their ground form, states as bit sets of facts: same states, millions a second (--no-ground: on C-sets).
Exit codes: 0 solved, 1 bad input, 3 unsolvable or a limit was reached (the statistics say which).")]
    Plan(PlanArgs),
    /// Replay a plan (one step a line, as `catplan plan` prints it) and check every step and the goal.
    #[command(
        after_help = "Example:\n  catplan plan examples/kitchen/kitchen.cat --plan-out plan.txt\n  catplan validate examples/kitchen/kitchen.cat --problem serve --plan plan.txt"
    )]
    Validate(ValidateArgs),
    /// Translate a PDDL domain and problem into a `.cat` file.
    #[command(after_help = "Example:\n  catplan import domain.pddl problem.pddl -o task.cat\n  catplan plan task.cat")]
    Import(ImportArgs),
    /// Find homomorphisms between two C-sets given as Catlab JSON.
    #[command(
        after_help = "Examples:\n  catplan hom --schema graph.json path3.json path4.json\n  catplan hom --schema graph.json --monic --count pattern.json world.json"
    )]
    Hom(HomArgs),
    /// Apply a DPO rewrite rule (AlgebraicRewriting JSON) to a C-set given as Catlab JSON.
    #[command(
        after_help = "Examples:\n  catplan rewrite --schema graph.json --rule rule.json state.json\n  catplan rewrite --schema graph.json --rule rule.json state.json --match m.json"
    )]
    Rewrite(RewriteArgs),
    /// The world in a database (SQLite file or PostgreSQL URL): init, load, show, export,
    /// apply a step as a transaction, execute a plan, the event log, check.
    #[command(after_help = "Examples:
  catplan db init world.db --schema examples/kitchen/kitchen.cat
  catplan db load world.db examples/kitchen/kitchen.cat start
  catplan plan --db world.db examples/kitchen/kitchen.cat --plan-out plan.txt
  catplan db execute world.db examples/kitchen/kitchen.cat plan.txt
  catplan db log world.db")]
    Db(DbArgs),
}

/// Options of `catplan plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// The `.cat` file holding the problem (or use `--pddl DOMAIN PROBLEM`).
    #[arg(required_unless_present = "pddl")]
    pub file: Option<String>,
    /// Plan a PDDL task instead: a domain file and a problem file. Plans print in IPC form,
    /// `(pick-up a)` a line, which VAL's `Validate` accepts.
    #[arg(long, num_args = 2, value_names = ["DOMAIN", "PROBLEM"], conflicts_with = "file")]
    pub pddl: Option<Vec<String>>,
    /// The problem to solve (may be left out when the file has one).
    #[arg(long)]
    pub problem: Option<String>,
    /// Plan from the world in this database (SQLite file or PostgreSQL URL) as it is now,
    /// instead of the problem's `init`.
    #[arg(long, value_name = "WORLD", conflicts_with = "pddl")]
    pub db: Option<String>,
    /// The search algorithm [default: lazy-gbfs; astar with --optimal, or with an admissible
    /// --heuristic].
    #[arg(long, value_parser = ["bfs", "ucs", "astar", "gbfs", "lazy-gbfs", "lama", "wastar", "dfs"])]
    pub search: Option<String>,
    /// The heuristic [default: hff; hmax with --optimal or --search astar; bfs, ucs and dfs
    /// read none].
    #[arg(long, value_parser = ["blind", "goalcount", "hmax", "hadd", "hff"])]
    pub heuristic: Option<String>,
    /// Find a cheapest plan (A* with hmax) instead of the first good one; the summary and the
    /// JSON say whether a plan is proven optimal either way.
    #[arg(long, conflicts_with_all = ["search", "heuristic"])]
    pub optimal: bool,
    /// The weight of weighted A* (a finite number of 0 or more).
    #[arg(long, default_value_t = 2.0, value_parser = limit::parse_weight)]
    pub weight: f64,
    /// The depth bound of the depth-first baseline.
    #[arg(long, default_value_t = 20)]
    pub depth_bound: u32,
    /// Do not use preferred operators from the relaxed plan in the greedy searches.
    #[arg(long)]
    pub no_preferred: bool,
    /// In lazy-gbfs with a relaxed heuristic, queue states by one estimate (with negative
    /// conditions) instead of taking turns between the estimates without and with them.
    #[arg(long)]
    pub no_alternate: bool,
    /// Search on C-sets even where the problem has a ground form (rules that only add and
    /// delete facts about named elements, as PDDL's do; there states are bit sets of facts).
    #[arg(long)]
    pub no_ground: bool,
    /// In lazy-gbfs with a relaxed heuristic, add the landmark count to the first estimate
    /// once this many states are expanded without a plan (0: from the start).
    #[arg(long, value_name = "N", default_value_t = catplan_plan::LANDMARKS_AFTER, conflicts_with = "no_landmarks")]
    pub landmarks_after: u64,
    /// In lazy-gbfs with a relaxed heuristic, never add the landmark count.
    #[arg(long)]
    pub no_landmarks: bool,
    /// Do not identify states up to isomorphism (compare exact ids instead).
    #[arg(long)]
    pub no_iso: bool,
    /// After the first plan, keep finding cheaper ones until --max-time (LAMA's restarted
    /// weighted A*, weights 5, 3, 2, 1): a line per better plan on stdout (with --json, all
    /// plans in `plans`), --plan-out rewritten with each; the summary says whether the last
    /// is proven optimal.
    #[arg(long, conflicts_with = "optimal")]
    pub anytime: bool,
    /// Stop after this many seconds (`inf`: no limit).
    #[arg(long, value_name = "SECONDS", value_parser = limit::parse_time)]
    pub max_time: Option<TimeLimit>,
    /// Stop after storing this many states (`inf`: no limit).
    #[arg(long, value_name = "N", value_parser = limit::parse_count)]
    pub max_states: Option<CountLimit>,
    /// Stop when the process uses more than this many megabytes (`inf`: no limit) [default:
    /// four fifths of the machine's memory].
    #[arg(long, value_name = "MB", value_parser = limit::parse_count)]
    pub max_memory: Option<CountLimit>,
    /// Write the plan to this file (one step a line), atomically.
    #[arg(long)]
    pub plan_out: Option<String>,
    /// Print each intermediate state.
    #[arg(long)]
    pub show_states: bool,
    /// Write an HTML report (problem, plan, states step by step, statistics) to this file.
    #[arg(long)]
    pub report: Option<String>,
    /// Print JSON: status, cost, steps, statistics.
    #[arg(long)]
    pub json: bool,
}

/// What `catplan import` reads.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImportFormat {
    /// A PDDL domain and problem.
    Pddl,
    /// A Spark-DSG scene graph in its JSON form (as Hydra writes it).
    SparkDsg,
    /// A Taskography v2 rearrangement or v3 courier problem (PDDL), as an instance of taskography.cat.
    Taskography,
}

/// Options of `catplan import`.
#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The PDDL domain file, the scene graph's JSON file with `--from spark-dsg`, or the
    /// problem file with `--from taskography`.
    pub domain: String,
    /// The PDDL problem file.
    #[arg(required_if_eq("from", "pddl"))]
    pub problem: Option<String>,
    /// What the input is.
    #[arg(long, value_enum, default_value = "pddl")]
    pub from: ImportFormat,
    /// With `--from spark-dsg`: write `import "ONTOLOGY"` (a path to dsg.cat, written relative
    /// to the output file) instead of a copy of the ontology.
    #[arg(long)]
    pub ontology: Option<String>,
    /// With `--from spark-dsg`: the name of the instance.
    #[arg(long, default_value = "scene")]
    pub name: String,
    /// Write the `.cat` file here (atomically) instead of stdout.
    #[arg(short, long)]
    pub output: Option<String>,
    /// Print a JSON report.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan validate`.
#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// The `.cat` file holding the problem.
    pub file: String,
    /// The problem (may be left out when the file has one).
    #[arg(long)]
    pub problem: Option<String>,
    /// The plan file: one step a line, `move(loaf=bread, from=counter, to=stool)`.
    #[arg(long)]
    pub plan: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan hom`.
#[derive(Args, Debug)]
pub struct HomArgs {
    /// The schema, as ACSets.jl schema JSON.
    #[arg(long)]
    pub schema: String,
    /// The domain C-set (the pattern).
    pub dom: String,
    /// The codomain C-set (the world).
    pub codom: String,
    /// Only injective maps, on every object.
    #[arg(long, conflicts_with = "monic_on")]
    pub monic: bool,
    /// Only maps injective on these objects (comma-separated).
    #[arg(long, value_delimiter = ',')]
    pub monic_on: Vec<String>,
    /// Only isomorphisms.
    #[arg(long)]
    pub iso: bool,
    /// Only surjective maps.
    #[arg(long)]
    pub epic: bool,
    /// Print the number of homomorphisms instead of listing them.
    #[arg(long)]
    pub count: bool,
    /// Stop after this many.
    #[arg(long)]
    pub limit: Option<usize>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan rewrite`.
#[derive(Args, Debug)]
pub struct RewriteArgs {
    /// The schema, as ACSets.jl schema JSON.
    #[arg(long)]
    pub schema: String,
    /// The rule: {"L","K","R","l","r"} as AlgebraicRewriting names them.
    #[arg(long)]
    pub rule: String,
    /// The state to rewrite.
    pub state: String,
    /// The match L -> state, as `catplan hom` prints it; default: the first valid match.
    #[arg(long = "match")]
    pub match_file: Option<String>,
    /// Look only for injective matches.
    #[arg(long)]
    pub monic: bool,
    /// Write the result here instead of stdout.
    #[arg(short, long)]
    pub output: Option<String>,
    /// Print a JSON report (result and what changed) instead of the bare C-set.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// The files to check.
    #[arg(required = true)]
    pub files: Vec<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan show`.
#[derive(Args, Debug)]
pub struct ShowArgs {
    /// The `.cat` file.
    pub file: String,
    /// The schema, instance, rule or problem to show.
    pub item: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan match`.
#[derive(Args, Debug)]
pub struct MatchArgs {
    /// The `.cat` file.
    pub file: String,
    /// The rule.
    #[arg(long)]
    pub rule: String,
    /// The state: an instance of the file.
    #[arg(long)]
    pub state: String,
    /// List at most this many matches.
    #[arg(long, default_value_t = 100)]
    pub limit: usize,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan apply`.
#[derive(Args, Debug)]
pub struct ApplyArgs {
    /// The `.cat` file.
    pub file: String,
    /// The rule.
    #[arg(long)]
    pub rule: String,
    /// The state: an instance of the file.
    #[arg(long)]
    pub state: String,
    /// Which match, counting from 1 in the order `catplan match` lists them.
    #[arg(long = "match", default_value_t = 1)]
    pub match_index: usize,
    /// Write the new state here: `.cat` (an instance that imports FILE) or `.json` (Catlab).
    #[arg(short, long)]
    pub output: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// What `catplan export` writes.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExportFormat {
    /// Catlab/ACSets JSON (schemas, instances, rules).
    Json,
    /// Graphviz DOT: a schema's graph, or a state's category of elements.
    Dot,
    /// An SVG picture: a schema as an ontology diagram, a state as its category of elements
    /// (grouped by type), a rule as three panels I <- K -> O.
    Svg,
    /// The same picture as PNG (needs rsvg-convert or chromium, or `--renderer graphviz`).
    Png,
    /// RDF N-Triples of a state's category of elements (or a schema's vocabulary).
    Ntriples,
    /// RDF Turtle, the same triples.
    Turtle,
    /// A problem as a PDDL domain and problem (with `-o PREFIX`: `PREFIX-domain.pddl` and
    /// `PREFIX-problem.pddl`; on stdout: the domain, then the problem).
    Pddl,
    /// An instance of `examples/scenegraph/dsg.cat` as a Spark-DSG scene graph (JSON).
    SparkDsg,
}

/// Who draws the pictures of `catplan export --to svg|png`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Renderer {
    /// catplan's own layout, no Graphviz needed.
    Builtin,
    /// Graphviz's `dot` program (Debian's `graphviz` package).
    Graphviz,
}

/// Options of `catplan export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The `.cat` file.
    pub file: String,
    /// The item to export.
    pub item: String,
    /// The format.
    #[arg(long = "to", value_enum)]
    pub to: ExportFormat,
    /// Who draws SVG and PNG pictures: catplan itself, or Graphviz's `dot` (when installed).
    #[arg(long, value_enum, default_value = "builtin")]
    pub renderer: Renderer,
    /// Write here (atomically) instead of stdout.
    #[arg(short, long)]
    pub output: Option<String>,
    /// Print a JSON report (the exported text as a string, or where it was written).
    #[arg(long)]
    pub json: bool,
}
