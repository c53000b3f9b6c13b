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
