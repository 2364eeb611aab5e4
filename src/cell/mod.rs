//! The assembly cell: products, neighbours, model generators, conveyor, buffer, gripper, human operator.
//!
//! # Brief overview
//! The geometry part of the cell, shared by the cell's environment and the planner:
//! - [`Product`]: a set of [`Component`]s (name, kind, axis-aligned box), checked on
//!   construction; read from TOML/JSON files ([`file`]) or LDraw models ([`ldraw`]).
//! - [`Neighbours`]: the ±x/±y/±z neighbour relation derived from touching faces.
//! - [`supported`], [`adjacent_to_placed`], [`gripper_can_place`]: the placement rules of
//!   SPEC §2 as pure functions over (neighbours, placed set, component).
//! - [`ModelSpec`]: the study's generated models (`plane-16`, `tower-4`, ...).
//!
//! ```
//! use cognicell::cell::{ModelSpec, Neighbours, gripper_can_place, supported};
//! let product: cognicell::cell::Product = "slab-8".parse::<ModelSpec>().unwrap().generate();
//! let n = Neighbours::of(&product);
//! let top = product.find("c7").unwrap(); // first cube of the upper layer, on c1
//! assert_eq!(n.bottom(top), &[product.find("c1").unwrap()]);
//! let mut placed = vec![false; product.len()];
//! assert!(!supported(&n, &placed, top));
//! placed[0] = true;
//! assert!(supported(&n, &placed, top));
//! // c2 lies between c1 (placed, -x) and c3 (+x); along y only c5 (+y) touches it
//! assert!(gripper_can_place(&n, &placed, product.find("c2").unwrap()));
//! ```

pub mod advice;
pub mod assemble;
pub mod bench;
pub mod buffer;
pub mod conveyor;
pub mod effect;
pub mod env;
pub mod file;
mod generators;
pub mod ldraw;
pub mod levels;
pub mod motion;
mod neighbours;
mod product;
pub mod report;

pub use generators::{MAX_MODEL_SIZE, ModelNameError, ModelSpec, ModelType, study_models};
pub use neighbours::{
    Direction, Neighbours, PlacedSet, adjacent_to_placed, gripper_can_place,
    neighbours_brute_force, supported,
};
pub use product::{
    Component, ComponentId, MAX_COORDINATE, Product, ProductError, TOUCH_TOLERANCE, rotated_size,
};
