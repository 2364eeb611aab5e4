//! Product files: TOML and JSON descriptions of components, read with errors that name the
//! file, line and field; LDraw models are read by [`super::ldraw`].
//!
//! ```toml
//! name = "two-cubes"
//! unit_mm = 32.0                 # optional: length of one unit in mm
//!
//! [[component]]
//! name = "base"
//! kind = "cube"                  # optional, default "cube"
//! position = [0, 0, 0]           # smallest corner; z = 0 is the ground
//! size = [1, 1, 1]               # optional, default [1, 1, 1]
//!
//! [[component]]
//! name = "top"
//! position = [0, 0, 1]
//! orientation = [1, 0, 0, 0]     # optional quaternion w, x, y, z; size is in the part's frame
//! mass_kg = 0.05                 # optional
//! ```
//! The JSON form has the same fields: `{"name": ..., "component": [{...}, ...]}`.

use super::ldraw::{self, LdrawError, PartTable};
use super::product::{Component, Product, ProductError, rotated_size};
use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// Why a product file could not be read.
#[derive(Debug, Error)]
pub enum FileError {
    /// The file could not be opened or read.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The file.
        file: String,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The extension is none of `.toml`, `.json`, `.ldr`, `.mpd`.
    #[error("{file}: unknown product format (expected .toml, .json, .ldr or .mpd)")]
    UnknownFormat {
        /// The file.
        file: String,
    },
    /// The text is not valid TOML or JSON, or a field has the wrong type or is missing.
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What was wrong, as the parser put it.
        message: String,
    },
    /// The file parsed but describes an invalid product (overlap, duplicate name, ...).
    #[error("{file}{}: {field}: {source}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Invalid {
        /// The file.
        file: String,
        /// 1-based line of the offending field, when the format records positions (TOML).
        line: Option<usize>,
        /// The field path, e.g. `component[3].size`.
        field: String,
        /// What is wrong.
        source: Box<ProductError>,
    },
    /// An orientation is not a rotation that keeps boxes axis-aligned.
    #[error("{file}{}: {field}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Orientation {
        /// The file.
        file: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// The field path.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// An LDraw model could not be turned into a product.
    #[error(transparent)]
    Ldraw(Box<LdrawError>),
}

impl From<LdrawError> for FileError {
    fn from(e: LdrawError) -> FileError {
        FileError::Ldraw(Box::new(e))
    }
}

/// One component as written in a file.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ComponentDoc {
    /// Unique name.
    pub name: String,
    /// Kind; `cube` when absent.
    #[serde(default = "default_kind")]
    pub kind: String,
    /// Smallest corner.
    pub position: [f64; 3],
    /// Size in the part's own frame; `[1, 1, 1]` when absent.
    #[serde(default = "unit_size")]
    pub size: [f64; 3],
    /// Orientation quaternion `[w, x, y, z]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation: Option<[f64; 4]>,
    /// Mass in kg.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
}

fn default_kind() -> String {
    "cube".into()
}

fn unit_size() -> [f64; 3] {
    [1.0, 1.0, 1.0]
}

/// A product file's contents.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProductDoc {
    /// Product name; the file stem when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Length of one unit in mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unit_mm: Option<f64>,
    /// The components.
    #[serde(default)]
    pub component: Vec<ComponentDoc>,
}

impl ProductDoc {
    /// The file form of a product. Sizes are written in the product frame, so orientations
    /// (already applied to the sizes) are not written.
    pub fn from_product(p: &Product) -> ProductDoc {
        ProductDoc {
            name: Some(p.name().to_string()),
            unit_mm: p.unit_mm(),
            component: p
                .components()
                .iter()
                .map(|c| ComponentDoc {
                    name: c.name.clone(),
                    kind: c.kind.clone(),
                    position: [c.min.x, c.min.y, c.min.z],
                    size: [c.size.x, c.size.y, c.size.z],
                    orientation: None,
                    mass_kg: c.mass_kg,
                })
                .collect(),
        }
    }
}

/// 1-based line and column of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

/// Line of `component[index].field` (or of the component table) in a TOML text.
fn toml_line(text: &str, index: Option<usize>, field: Option<&str>) -> Option<usize> {
    let doc = toml::de::DeTable::parse(text).ok()?;
    let comps = doc.get_ref().get("component")?;
    let span = match index {
        None => comps.span(),
        Some(i) => {
            let table = comps.get_ref().get(i)?;
            match field.and_then(|f| table.get_ref().as_table()?.get(f)) {
                Some(v) => v.span(),
                None => table.span(),
            }
        }
    };
    Some(line_col(text, span.start).0)
}

/// Read a product from TOML text; `file` names it in errors.
pub fn parse_toml(text: &str, file: &str) -> Result<Product, FileError> {
    let doc: ProductDoc = toml::from_str(text).map_err(|e| {
        let (line, column) = line_col(text, e.span().map_or(0, |s| s.start));
        FileError::Syntax {
            file: file.to_string(),
            line,
            column,
            message: e.message().trim().to_string(),
        }
    })?;
    build(doc, file, |i, f| toml_line(text, i, f))
}

/// Read a product from JSON text; `file` names it in errors (semantic errors carry the field
/// path but no line, as JSON parsing keeps no positions).
pub fn parse_json(text: &str, file: &str) -> Result<Product, FileError> {
    let doc: ProductDoc = serde_json::from_str(text).map_err(|e| FileError::Syntax {
        file: file.to_string(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    build(doc, file, |_, _| None)
}

fn file_stem(file: &str) -> String {
    Path::new(file).file_stem().map_or_else(
        || "product".to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

fn build(
    doc: ProductDoc,
    file: &str,
    locate: impl Fn(Option<usize>, Option<&str>) -> Option<usize>,
) -> Result<Product, FileError> {
    let mut components = Vec::with_capacity(doc.component.len());
    for (i, c) in doc.component.iter().enumerate() {
        let mut size = Vector3::from(c.size);
        let orientation = match c.orientation {
            None => None,
            Some([w, x, y, z]) => {
                let q = Quaternion::new(w, x, y, z);
                let bad = |message: String| FileError::Orientation {
                    file: file.to_string(),
                    line: locate(Some(i), Some("orientation")),
                    field: format!("component[{i}].orientation"),
                    message,
                };
                // The length is checked too: finite components can square past f64's
                // range ([1e308, 1e308, 0, 0]), and normalising by an infinite length
                // gave a NaN box that was then blamed on the size.
                let norm = q.norm();
                if !q.coords.iter().all(|v| v.is_finite()) || !norm.is_finite() || norm < 1e-9 {
                    return Err(bad(
                        "expected a non-zero quaternion [w, x, y, z] of finite length".into(),
                    ));
                }
                let q = UnitQuaternion::from_quaternion(q);
                size = rotated_size(size, &q).map_err(bad)?;
                Some(q)
            }
        };
        components.push(Component {
            name: c.name.clone(),
            kind: c.kind.clone(),
            min: Point3::from(c.position),
            size,
            orientation,
            mass_kg: c.mass_kg,
        });
    }
    let name = doc.name.clone().unwrap_or_else(|| file_stem(file));
    Product::new(name, components)
        .map(|p| p.with_unit_mm(doc.unit_mm))
        .map_err(|source| {
            let index = source.component();
            let field_name = source.field();
            FileError::Invalid {
                file: file.to_string(),
                line: locate(index, field_name),
                field: match (index, field_name) {
                    (Some(i), Some(f)) => format!("component[{i}].{f}"),
                    (Some(i), None) => format!("component[{i}]"),
                    (None, Some(f)) => f.to_string(),
                    (None, None) => "product".into(),
                },
                source: Box::new(source),
            }
        })
}

/// Read a product file, choosing the format by extension (`.toml`, `.json`, `.ldr`,
/// `.mpd`); LDraw files use the built-in part table.
pub fn load_product(path: &Path) -> Result<Product, FileError> {
    let file = path.display().to_string();
    let text = crate::input::read_to_string(path).map_err(|source| FileError::Io {
        file: file.clone(),
        source,
    })?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    match ext.as_str() {
        "toml" => parse_toml(&text, &file),
        "json" => parse_json(&text, &file),
        "ldr" | "mpd" => Ok(ldraw::parse(&text, &file, &PartTable::builtin())?.product),
        _ => Err(FileError::UnknownFormat { file }),
    }
}

/// A product in the TOML file format (what [`parse_toml`] reads back).
pub fn to_toml(product: &Product) -> String {
    toml::to_string(&ProductDoc::from_product(product)).unwrap_or_default()
}
