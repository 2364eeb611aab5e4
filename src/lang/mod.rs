//! The rule language: Soar production syntax parsed into an AST with spans, diagnostics,
//! pretty-printing and the checks Soar makes before loading.
//!
//! # Brief overview
//! - [`parse_str`] turns a rule file's text into [`ast::Item`]s and a list of
//!   [`Diagnostic`]s; it never stops at the first problem and never panics.
//! - [`load::load_file`] follows `source`, `pushd` and `popd`, and turns commands into typed
//!   [`directive::Directive`]s; [`check::check`] makes the checks Soar makes before it adds a
//!   production (every condition linked to a state, RHS variables bound, known functions...).
//! - [`print`] writes an AST back as canonical Soar text; `parse(print(ast)) == ast`.
//!
//! ```
//! use cognicell::lang::{self, ast::Item};
//! let (items, diagnostics) = lang::parse_str(
//!     "sp {hello (state <s> ^superstate nil) --> (write |Hello|) (halt)}",
//! );
//! assert!(diagnostics.is_empty());
//! let Item::Production(p) = &items[0] else { panic!() };
//! assert_eq!(p.name, "hello");
//! assert_eq!(p.actions.len(), 2);
//! ```
//!
//! `lang/` knows nothing of working memory, the RETE or the decision cycle: it produces ASTs,
//! directives and diagnostics, and the kernel decides what they mean at run time.

pub mod ast;
pub mod bench;
pub mod check;
pub mod diagnostic;
pub mod directive;
mod expect;
mod fast;
pub mod functions;
mod gp;
pub mod load;
pub mod parser;
pub(crate) mod prescan;
pub mod print;
mod remap;
mod split;

pub use diagnostic::{Diagnostic, FileId, Severity, SourceMap};
pub use parser::{BodyParser, parse_body_with, parse_in_file, parse_production_body, parse_str};
