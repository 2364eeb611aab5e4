//! The study's five model generators (plane, slab, block, stack, tower) and model names such
//! as `plane-16`.
//!
//! All layers use the same row width w = ⌈√(bottom layer size)⌉, are filled row-major from
//! the origin (cell i of a layer is at x = i mod w, y = i div w), and each upper layer
//! occupies the first cells of the layer under it, so every upper cube is supported.

use super::product::{Component, Product};
use serde::Serialize;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// The largest model size a generator accepts.
pub const MAX_MODEL_SIZE: usize = 100_000;

/// The five model types of the study, from the most to the least parallel state graph.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum ModelType {
    /// Type 1: one layer of n.
    Plane = 1,
    /// Type 2: two layers, the bottom ⌈3n/4⌉, the top the rest.
    Slab = 2,
    /// Type 3: two layers of n/2 (the bottom takes the odd one).
    Block = 3,
    /// Type 4: three layers as even as possible, lower ≥ upper.
    Stack = 4,
    /// Type 5: n layers of one.
    Tower = 5,
}

impl ModelType {
    /// All five, by type number.
    pub const ALL: [ModelType; 5] = [
        ModelType::Plane,
        ModelType::Slab,
        ModelType::Block,
        ModelType::Stack,
        ModelType::Tower,
    ];

    /// The type's name as used in model names.
    pub fn name(self) -> &'static str {
        match self {
            ModelType::Plane => "plane",
            ModelType::Slab => "slab",
            ModelType::Block => "block",
            ModelType::Stack => "stack",
            ModelType::Tower => "tower",
        }
    }

    /// The type number 1–5 of the paper.
    pub fn number(self) -> u8 {
        self as u8
    }

    /// Layer sizes from the bottom up (empty layers left out).
    pub fn layer_sizes(self, n: usize) -> Vec<usize> {
        let layers = match self {
            ModelType::Plane => vec![n],
            ModelType::Slab => {
                let bottom = (3 * n).div_ceil(4);
                vec![bottom, n - bottom]
            }
            ModelType::Block => vec![n.div_ceil(2), n / 2],
            ModelType::Stack => (0..3).map(|i| n / 3 + usize::from(i < n % 3)).collect(),
            ModelType::Tower => vec![1; n],
        };
        layers.into_iter().filter(|&s| s > 0).collect()
    }
}

/// A generated model: a type and a number of components, written `plane-16`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct ModelSpec {
    /// The model type.
    pub model_type: ModelType,
    /// The number of components (1 to [`MAX_MODEL_SIZE`]).
    pub size: usize,
}

/// Why a model name could not be read.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum ModelNameError {
    /// The name is not `<type>-<size>`.
    #[error(
        "model name `{0}`: expected <type>-<size> such as plane-16 (types: plane, slab, block, stack, tower)"
    )]
    Shape(String),
    /// The type is not one of the five.
    #[error(
        "model name `{name}`: unknown type `{kind}` (expected plane, slab, block, stack or tower)"
    )]
    UnknownType {
        /// The whole name.
        name: String,
        /// The type part.
        kind: String,
    },
    /// The size is not a whole number in range.
    #[error("model name `{name}`: size `{size}` must be a whole number from 1 to {max}")]
    BadSize {
        /// The whole name.
        name: String,
        /// The size part.
        size: String,
        /// The largest size accepted.
        max: usize,
    },
}

impl FromStr for ModelSpec {
    type Err = ModelNameError;
    fn from_str(name: &str) -> Result<ModelSpec, ModelNameError> {
        let trimmed = name.trim();
        let (kind, size) = trimmed
            .rsplit_once('-')
            .ok_or_else(|| ModelNameError::Shape(name.to_string()))?;
        let lower = kind.to_ascii_lowercase();
        let model_type = ModelType::ALL
            .into_iter()
            .find(|t| t.name() == lower || format!("type{}", t.number()) == lower)
            .ok_or_else(|| ModelNameError::UnknownType {
                name: name.to_string(),
                kind: kind.to_string(),
            })?;
        let bad_size = || ModelNameError::BadSize {
            name: name.to_string(),
            size: size.to_string(),
            max: MAX_MODEL_SIZE,
        };
        let size: usize = size.parse().map_err(|_| bad_size())?;
        if size == 0 || size > MAX_MODEL_SIZE {
            return Err(bad_size());
        }
        Ok(ModelSpec { model_type, size })
    }
}

impl fmt::Display for ModelSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}-{}", self.model_type.name(), self.size)
    }
}

impl ModelSpec {
    /// A model of `model_type` with `size` components.
    pub fn new(model_type: ModelType, size: usize) -> ModelSpec {
        ModelSpec { model_type, size }
    }

    /// The row width shared by all layers: ⌈√(bottom layer size)⌉.
    pub fn row_width(&self) -> usize {
        let bottom = self.model_type.layer_sizes(self.size)[0];
        let mut w = (bottom as f64).sqrt() as usize;
        while w * w < bottom {
            w += 1;
        }
        while w > 1 && (w - 1) * (w - 1) >= bottom {
            w -= 1;
        }
        w.max(1)
    }

    /// Build the product: unit cubes named `c1`..`cn` of kind `cube`, layer by layer from
    /// the bottom, each layer row-major from the origin.
    pub fn generate(&self) -> Product {
        let w = self.row_width();
        let mut components = Vec::with_capacity(self.size);
        for (z, &count) in self.model_type.layer_sizes(self.size).iter().enumerate() {
            for i in 0..count {
                let name = format!("c{}", components.len() + 1);
                components.push(Component::unit_cube(
                    name,
                    (i % w) as i64,
                    (i / w) as i64,
                    z as i64,
                ));
            }
        }
        Product::new(self.to_string(), components).expect("generated models are valid")
    }
}

/// The 30 models of the study: sizes 4, 8, ..., 24 of each of the five types, by size then type.
pub fn study_models() -> Vec<ModelSpec> {
    (1..=6)
        .flat_map(|s| ModelType::ALL.map(|t| ModelSpec::new(t, 4 * s)))
        .collect()
}
