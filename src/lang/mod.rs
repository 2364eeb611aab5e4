//! The rule language: Soar production syntax parsed into an AST with spans, diagnostics,
//! pretty-printing and the checks Soar makes before loading.

pub mod ast;
