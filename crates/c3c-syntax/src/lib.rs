//! Syntax: source files, spans, the s-expression tree (pest, `grammar/c3.pest`) and the reader
//! that turns the tree into the AST of a domain or a problem.
//!
//! Invariant: nothing in this layer knows what a name means; it only records what was written
//! and where. Every AST node carries the span it came from.

pub mod ast;
pub mod diagnostics;
pub mod format;
pub mod pddl;
pub mod reader;
pub mod sexp;
pub mod span;

pub use span::{FileId, SourceFile, SourceMap, Span};
