//! Options of `catplan db`: the world kept in a database (SQLite file or PostgreSQL URL).

use clap::{Args, Subcommand};

/// Options of `catplan db`.
#[derive(Args, Debug)]
pub struct DbArgs {
    /// The `db` subcommand.
    #[command(subcommand)]
    pub command: DbCommand,
}

/// The `db` subcommands. WORLD is an SQLite file path, or a `postgres://` /
/// `postgresql://` URL.
#[derive(Subcommand, Debug)]
pub enum DbCommand {
    /// Create a world's tables from a schema: a table per object type, a foreign key per
    /// morphism, a typed column per attribute; the schema is stored with the world.
    #[command(after_help = "Examples:
  catplan db init world.db --schema examples/kitchen/kitchen.cat
  catplan db init postgresql://robot@localhost/kitchen --schema kitchen.cat --schema-name Kitchen")]
    Init(DbInitArgs),
    /// Load an instance of a `.cat` file into an empty world (one transaction).
    #[command(after_help = "Example:\n  catplan db load world.db examples/kitchen/kitchen.cat start")]
    Load(DbLoadArgs),
    /// Print the world's tables, as `catplan show` prints an instance.
    #[command(after_help = "Example:\n  catplan db show world.db")]
    Show(DbWorldArgs),
    /// Write the world as a `.cat` instance or Catlab JSON.
    #[command(after_help = "Examples:
  catplan db export world.db --to cat --import kitchen.cat -o now.cat
  catplan db export world.db --to json")]
    Export(DbExportArgs),
    /// Apply one rule as one transaction: the match found or checked against the rows as they
    /// are, only the difference written, a log entry added. Exit 3 (nothing written) if the step
    /// no longer applies.
    #[command(after_help = "Examples:
  catplan db apply world.db examples/kitchen/kitchen.cat --rule move --bind loaf=bread --bind to=stool
  catplan db apply world.db examples/kitchen/kitchen.cat --rule move --match 2 --json

Exit codes: 0 applied, 1 bad input, 3 the step does not apply to the world as it is now.
For fault tests, CATPLAN_DB_PAUSE_BEFORE_COMMIT=MS pauses MS milliseconds before each commit
(MS@N: only before the N-th, in `execute` step N), saying so on stderr.")]
    Apply(DbApplyArgs),
    /// Apply a plan step by step, each step its own transaction, stopping at the first step
    /// that no longer applies (exit 3, saying why).
    #[command(after_help = "Example:
  catplan plan --db world.db examples/kitchen/kitchen.cat --plan-out plan.txt
  catplan db execute world.db examples/kitchen/kitchen.cat plan.txt")]
    Execute(DbExecuteArgs),
    /// Print the event log: every load and step, when, with what bindings, what it changed.
    #[command(after_help = "Example:\n  catplan db log world.db --json")]
    Log(DbWorldArgs),
    /// Check every constraint and equation of the world (exit 1 if one fails); given the
    /// `.cat` file, also that the rows of its derived relations are what they derive.
    #[command(after_help = "Examples:\n  catplan db check world.db\n  catplan db check world.db grid.cat")]
    Check(DbCheckArgs),
}

/// Options of `catplan db init`.
#[derive(Args, Debug)]
pub struct DbInitArgs {
    /// The world: an SQLite file to create, or a PostgreSQL URL.
    pub world: String,
    /// The `.cat` file that declares the schema.
    #[arg(long, value_name = "FILE.cat")]
    pub schema: String,
    /// Which schema of the file (may be left out when it has one).
    #[arg(long, value_name = "NAME")]
    pub schema_name: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan db load`.
#[derive(Args, Debug)]
pub struct DbLoadArgs {
    /// The world.
    pub world: String,
    /// The `.cat` file.
    pub file: String,
    /// The instance to load.
    pub instance: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of the `db` subcommands that read only the world.
#[derive(Args, Debug)]
pub struct DbWorldArgs {
    /// The world.
    pub world: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan db check`.
#[derive(Args, Debug)]
pub struct DbCheckArgs {
    /// The world.
    pub world: String,
    /// The `.cat` file whose schema's derived relations the rows must hold.
    pub file: Option<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// What `catplan db export` writes.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum DbExportFormat {
    /// A `.cat` instance.
    Cat,
    /// Catlab JSON.
    Json,
}

/// Options of `catplan db export`.
#[derive(Args, Debug)]
pub struct DbExportArgs {
    /// The world.
    pub world: String,
    /// The format.
    #[arg(long, value_enum)]
    pub to: DbExportFormat,
    /// With `--to cat`: the `.cat` file that declares the schema, written as `import "FILE"`.
    #[arg(long, value_name = "FILE.cat")]
    pub import: Option<String>,
    /// With `--to cat`: the instance's name.
    #[arg(long, default_value = "world")]
    pub name: String,
    /// Write here (atomically) instead of stdout.
    #[arg(short, long)]
    pub output: Option<String>,
}

/// Options of `catplan db apply`.
#[derive(Args, Debug)]
pub struct DbApplyArgs {
    /// The world.
    pub world: String,
    /// The `.cat` file with the rule.
    pub file: String,
    /// The rule.
    #[arg(long)]
    pub rule: String,
    /// Which match, counting from 1 in the order `catplan match` lists them [default: 1].
    #[arg(long = "match", value_name = "K", conflicts_with = "bind")]
    pub match_index: Option<usize>,
    /// Bind a generator of the rule to an element by name (`loaf=bread`); repeatable.
    #[arg(long, value_name = "GEN=NAME")]
    pub bind: Vec<String>,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

/// Options of `catplan db execute`.
#[derive(Args, Debug)]
pub struct DbExecuteArgs {
    /// The world.
    pub world: String,
    /// The `.cat` file with the rules.
    pub file: String,
    /// The plan: one step a line, as `catplan plan` prints it.
    pub plan: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}
