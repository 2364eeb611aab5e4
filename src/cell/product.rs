//! Products: components with a kind, a position and an axis-aligned size, checked on construction.

use nalgebra::{Matrix3, Point3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::fmt;
use thiserror::Error;

/// How far apart two faces may be and still touch, and how much two boxes may overlap before
/// they are said to intersect (in product units).
pub const TOUCH_TOLERANCE: f64 = 1e-6;

/// The largest coordinate magnitude accepted, so that quantised face keys cannot overflow.
pub const MAX_COORDINATE: f64 = 1e9;

/// The index of a component in its [`Product`] (0-based, in file or generator order).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct ComponentId(pub u32);

impl ComponentId {
    /// The index as `usize`, for indexing per-component tables.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for ComponentId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{}", self.0)
    }
}

/// One part of a product: an axis-aligned box in the product's frame.
///
/// For files, see [`crate::cell::file::ComponentDoc`] (nalgebra types are not serialised).
#[derive(Clone, Debug, PartialEq)]
pub struct Component {
    /// Unique name within the product (what rules and traces call it).
    pub name: String,
    /// The kind of part (e.g. `cube`, `brick-2x4`); supply and criteria refer to kinds.
    pub kind: String,
    /// The box's corner with the smallest coordinates; `z = 0` is the ground.
    pub min: Point3<f64>,
    /// The box's extent along x, y and z in the product frame (all positive).
    pub size: Vector3<f64>,
    /// The part's orientation, when the source carries one (kept for the robot; the box
    /// above is already in the product frame).
    pub orientation: Option<UnitQuaternion<f64>>,
    /// The part's mass in kg, when known (for MTM weight allowances and criteria).
    pub mass_kg: Option<f64>,
}

impl Component {
    /// A unit cube of kind `cube` whose smallest corner is at grid cell `(x, y, z)`.
    pub fn unit_cube(name: impl Into<String>, x: i64, y: i64, z: i64) -> Component {
        Component {
            name: name.into(),
            kind: "cube".into(),
            min: Point3::new(x as f64, y as f64, z as f64),
            size: Vector3::new(1.0, 1.0, 1.0),
            orientation: None,
            mass_kg: None,
        }
    }

    /// The corner with the largest coordinates.
    pub fn max(&self) -> Point3<f64> {
        self.min + self.size
    }

    /// The centre of the box.
    pub fn center(&self) -> Point3<f64> {
        self.min + self.size / 2.0
    }

    /// Whether the two boxes share volume (overlap by more than the tolerance on every axis).
    pub fn intersects(&self, other: &Component) -> bool {
        (0..3).all(|a| overlap_1d(self, other, a) > TOUCH_TOLERANCE)
    }
}

/// Length of the overlap of two components' extents along axis `a` (negative when apart).
pub(crate) fn overlap_1d(p: &Component, q: &Component, a: usize) -> f64 {
    (p.min[a] + p.size[a]).min(q.min[a] + q.size[a]) - p.min[a].max(q.min[a])
}

/// The world-frame extent of a box whose own-frame size is `size`, turned by `rotation`.
///
/// Only rotations that map axes onto axes keep a box axis-aligned; others are an error.
pub fn rotated_size(
    size: Vector3<f64>,
    rotation: &UnitQuaternion<f64>,
) -> Result<Vector3<f64>, String> {
    let m: Matrix3<f64> = *rotation.to_rotation_matrix().matrix();
    for v in m.iter() {
        let a = v.abs();
        if a > 1e-6 && (a - 1.0).abs() > 1e-6 {
            return Err(format!(
                "the rotation does not map axes onto axes (matrix entry {v:.4}); \
                 only multiples of 90 degrees about the axes keep a box axis-aligned"
            ));
        }
    }
    Ok(m.abs() * size)
}

/// Why a set of components is not a valid product.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ProductError {
    /// A product needs at least one component.
    #[error("the product has no components")]
    Empty,
    /// Two components have the same name.
    #[error("component {second}: the name `{name}` is already used by component {first}")]
    DuplicateName {
        /// The repeated name.
        name: String,
        /// Index of the first component with that name.
        first: usize,
        /// Index of the second.
        second: usize,
    },
    /// A name or kind is empty or contains whitespace or control characters.
    #[error("component {index}: {field} `{value}` must be non-empty without spaces")]
    BadName {
        /// Component index.
        index: usize,
        /// `name` or `kind`.
        field: &'static str,
        /// The value given.
        value: String,
    },
    /// A coordinate, size or mass is not a finite number or outside the accepted range.
    #[error("component {index} (`{name}`): {field} {value} {expected}")]
    BadNumber {
        /// Component index.
        index: usize,
        /// Component name.
        name: String,
        /// `position`, `size` or `mass_kg`, with the axis (`size.z`).
        field: String,
        /// The value given.
        value: f64,
        /// What was expected, in words.
        expected: &'static str,
    },
    /// A box reaches below the ground plane z = 0.
    #[error("component {index} (`{name}`) starts at z = {z}, below the ground (z = 0)")]
    BelowGround {
        /// Component index.
        index: usize,
        /// Component name.
        name: String,
        /// Its lowest z.
        z: f64,
    },
    /// Two boxes share volume.
    #[error("components {first} (`{first_name}`) and {second} (`{second_name}`) overlap")]
    Overlap {
        /// Index of the first.
        first: usize,
        /// Its name.
        first_name: String,
        /// Index of the second.
        second: usize,
        /// Its name.
        second_name: String,
    },
}

impl ProductError {
    /// The index of the component the error is about (the later one for pairs), if any.
    pub fn component(&self) -> Option<usize> {
        match self {
            ProductError::Empty => None,
            ProductError::DuplicateName { second, .. } => Some(*second),
            ProductError::Overlap { second, .. } => Some(*second),
            ProductError::BadName { index, .. }
            | ProductError::BadNumber { index, .. }
            | ProductError::BelowGround { index, .. } => Some(*index),
        }
    }

    /// The file field the error is about (`name`, `position`, `size`, ...), if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            ProductError::Empty => Some("component"),
            ProductError::DuplicateName { .. } => Some("name"),
            ProductError::BadName { field, .. } => Some(field),
            ProductError::BadNumber { field, .. } => field.split('.').next(),
            ProductError::BelowGround { .. } | ProductError::Overlap { .. } => Some("position"),
        }
    }
}

/// An assembly product: a set of non-overlapping boxes standing on the ground plane.
///
/// Invariants (checked by [`Product::new`], the only constructor): at least one component,
/// unique names, finite coordinates, positive sizes, nothing below z = 0, no two boxes
/// sharing volume.
#[derive(Clone, Debug, PartialEq)]
pub struct Product {
    name: String,
    components: Vec<Component>,
    unit_mm: Option<f64>,
}

impl Product {
    /// Check the components and build the product.
    pub fn new(
        name: impl Into<String>,
        components: Vec<Component>,
    ) -> Result<Product, ProductError> {
        if components.is_empty() {
            return Err(ProductError::Empty);
        }
        let mut names = std::collections::HashMap::new();
        for (i, c) in components.iter().enumerate() {
            check_component(i, c)?;
            if let Some(&first) = names.get(c.name.as_str()) {
                return Err(ProductError::DuplicateName {
                    name: c.name.clone(),
                    first,
                    second: i,
                });
            }
            names.insert(c.name.as_str(), i);
        }
        if let Some((a, b)) = first_overlap(&components) {
            return Err(ProductError::Overlap {
                first: a,
                first_name: components[a].name.clone(),
                second: b,
                second_name: components[b].name.clone(),
            });
        }
        Ok(Product {
            name: name.into(),
            components,
            unit_mm: None,
        })
    }

    /// The same product with the length of one product unit in millimetres recorded.
    pub fn with_unit_mm(mut self, unit_mm: Option<f64>) -> Product {
        self.unit_mm = unit_mm.filter(|u| u.is_finite() && *u > 0.0);
        self
    }

    /// The product's name (a model name such as `plane-16`, or from the file).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Length of one product unit in mm, if the source said (LDraw: 0.4 mm per LDU).
    pub fn unit_mm(&self) -> Option<f64> {
        self.unit_mm
    }

    /// All components, indexed by [`ComponentId`].
    pub fn components(&self) -> &[Component] {
        &self.components
    }

    /// The number of components.
    pub fn len(&self) -> usize {
        self.components.len()
    }

    /// Always false: a product has at least one component.
    pub fn is_empty(&self) -> bool {
        self.components.is_empty()
    }

    /// One component.
    pub fn component(&self, id: ComponentId) -> &Component {
        &self.components[id.index()]
    }

    /// All ids, in order.
    pub fn ids(&self) -> impl Iterator<Item = ComponentId> + '_ {
        (0..self.components.len() as u32).map(ComponentId)
    }

    /// The id of the component with this name.
    pub fn find(&self, name: &str) -> Option<ComponentId> {
        self.components
            .iter()
            .position(|c| c.name == name)
            .map(|i| ComponentId(i as u32))
    }

    /// The distinct kinds, in order of first appearance.
    pub fn kinds(&self) -> Vec<&str> {
        let mut kinds: Vec<&str> = Vec::new();
        for c in &self.components {
            if !kinds.contains(&c.kind.as_str()) {
                kinds.push(&c.kind);
            }
        }
        kinds
    }
}

fn valid_word(s: &str) -> bool {
    !s.is_empty() && !s.chars().any(|c| c.is_whitespace() || c.is_control())
}

fn check_component(i: usize, c: &Component) -> Result<(), ProductError> {
    for (field, value) in [("name", &c.name), ("kind", &c.kind)] {
        if !valid_word(value) {
            return Err(ProductError::BadName {
                index: i,
                field,
                value: value.clone(),
            });
        }
    }
    let bad = |field: String, value: f64, expected| ProductError::BadNumber {
        index: i,
        name: c.name.clone(),
        field,
        value,
        expected,
    };
    for (a, axis) in ["x", "y", "z"].iter().enumerate() {
        let p = c.min[a];
        if !p.is_finite() || p.abs() > MAX_COORDINATE {
            return Err(bad(
                format!("position.{axis}"),
                p,
                "must be a finite number within ±1e9",
            ));
        }
        let s = c.size[a];
        if !s.is_finite() || s <= TOUCH_TOLERANCE || s > MAX_COORDINATE {
            return Err(bad(
                format!("size.{axis}"),
                s,
                "must be a positive finite number",
            ));
        }
    }
    if let Some(m) = c.mass_kg
        && !(m.is_finite() && m >= 0.0)
    {
        return Err(bad("mass_kg".into(), m, "must be a finite number >= 0"));
    }
    if c.min.z < -TOUCH_TOLERANCE {
        return Err(ProductError::BelowGround {
            index: i,
            name: c.name.clone(),
            z: c.min.z,
        });
    }
    Ok(())
}

/// The first pair of components sharing volume (lowest later index), by a sweep along x.
fn first_overlap(components: &[Component]) -> Option<(usize, usize)> {
    let mut order: Vec<usize> = (0..components.len()).collect();
    order.sort_by(|&a, &b| components[a].min.x.total_cmp(&components[b].min.x));
    let mut active: Vec<usize> = Vec::new();
    let mut found: Option<(usize, usize)> = None;
    for &i in &order {
        let c = &components[i];
        active.retain(|&j| components[j].max().x > c.min.x + TOUCH_TOLERANCE);
        for &j in &active {
            if c.intersects(&components[j]) {
                let pair = (i.min(j), i.max(j));
                if found.is_none_or(|f| (pair.1, pair.0) < (f.1, f.0)) {
                    found = Some(pair);
                }
            }
        }
        active.push(i);
    }
    found
}
