//! The command-line interface: subcommands and their options.

use clap::{Args, Parser, Subcommand};

/// Knowledge-based task planning over C-sets with DPO rewriting.
#[derive(Parser, Debug)]
#[command(name = "catplan", version, about, long_about = None)]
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
    /// Export an item as Catlab JSON, Graphviz DOT, or RDF (N-Triples, Turtle).
    #[command(
        after_help = "Examples:\n  catplan export examples/kitchen/kitchen.cat start --to turtle\n  catplan export examples/kitchen/kitchen.cat Kitchen --to dot -o kitchen.dot"
    )]
    Export(ExportArgs),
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
    /// RDF N-Triples of a state's category of elements (or a schema's vocabulary).
    Ntriples,
    /// RDF Turtle, the same triples.
    Turtle,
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
    /// Write here (atomically) instead of stdout.
    #[arg(short, long)]
    pub output: Option<String>,
    /// Print a JSON report (the exported text as a string, or where it was written).
    #[arg(long)]
    pub json: bool,
}
