//! The front end of catplan's `.cat` language: spans, lexer, parser, AST and diagnostics.
//!
//! A `.cat` file holds schemas (finitely presented categories with attributes), instances
//! (C-sets given by generators and equations), rules (DPO rewrite rules given as `keep`,
//! `delete` and `add` blocks) and planning problems. This crate turns the text into an
//! [`ast::File`] and a list of [`Diagnostic`]s; it resolves no names. Elaborating the AST into
//! schemas, C-sets and rules happens downstream.
//!
//! The entry point is [`parse`]. It never fails and never panics: on a mistake it reports a
//! diagnostic, leaves an `Error` node and goes on, so one run reports many mistakes. Render a
//! diagnostic with [`render()`]; print an AST back to canonical text with [`print()`].
//!
//! # Examples
//!
//! ```
//! use catplan_lang::{parse, render, SourceMap, ast::Item};
//!
//! let src = "schema Graph {\n  ob E, V\n  hom src, tgt : E -> V\n}\n";
//! let mut sources = SourceMap::new();
//! let file = sources.add("graph.cat", src);
//! let (ast, diagnostics) = parse(file, src);
//! assert!(diagnostics.is_empty());
//! let Item::Schema(schema) = &ast.items[0] else { panic!() };
//! assert_eq!(schema.name.text, "Graph");
//!
//! let bad = "schema Graph {\n  hom src : E V\n}\n";
//! let file = sources.add("bad.cat", bad);
//! let (_, diagnostics) = parse(file, bad);
//! assert!(render(&sources, &diagnostics[0]).starts_with("error[E0102]: expected `->`"));
//! ```
//!
//! The language itself is described in the project's DESIGN.md §4; the diagnostic codes are
//! listed in this crate's `docs/diagnostics.md`.

#![deny(missing_docs)]

pub mod ast;
pub mod diagnostic;
pub mod lexer;
pub mod parser;
pub mod print;
pub mod render;
pub mod span;
pub mod suggest;
pub mod token;

pub use diagnostic::{codes, has_errors, Diagnostic, Label, Severity};
pub use print::print;
pub use render::{render, render_all};
pub use span::{FileId, LineCol, SourceFile, SourceMap, Span};
pub use suggest::did_you_mean;

/// Parses the text of one `.cat` file into its AST and the diagnostics found on the way.
///
/// Never fails and never panics. Every span in the result and in the diagnostics refers to
/// `file` and to byte offsets of `src`. The diagnostics are sorted by where they point.
pub fn parse(file: FileId, src: &str) -> (ast::File, Vec<Diagnostic>) {
    let (tokens, mut diagnostics) = lexer::lex(file, src);
    let (ast, parse_diagnostics) = parser::parse_tokens(file, tokens);
    diagnostics.extend(parse_diagnostics);
    diagnostics.sort_by_key(|d| d.primary.span.start);
    (ast, diagnostics)
}
