//! cognicell: a cognitive control unit for human-robot assembly cells.
#![warn(missing_docs)]
