//! How a command fails: bad input (exit 1) or no result (exit 3), with the message to show.

use std::fmt::Display;

/// A command's failure.
#[derive(Debug)]
pub enum Failure {
    /// The input is wrong: a file, a rule, a match. Exit code 1.
    Input(String),
    /// The command ran but found nothing (no match, no plan). Exit code 3.
    NoResult(String),
    /// The message was already printed (e.g. as JSON); just exit with this code.
    Reported(u8),
}

impl Failure {
    /// A bad-input failure about a file.
    pub fn in_file(file: &str, what: impl Display) -> Failure {
        Failure::Input(format!("{file}: {what}"))
    }
    /// The process exit code.
    pub fn exit_code(&self) -> u8 {
        match self {
            Failure::Input(_) => 1,
            Failure::NoResult(_) => 3,
            Failure::Reported(c) => *c,
        }
    }
    /// Prints the message on stderr.
    pub fn report(&self) {
        match self {
            Failure::Input(m) => eprintln!("error: {m}"),
            Failure::NoResult(m) => eprintln!("{m}"),
            Failure::Reported(_) => {}
        }
    }
}
