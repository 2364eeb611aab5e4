//! LDraw models (`.ldr`, `.mpd`) as products: each brick, plate or tile becomes a box from
//! a table of known part sizes.
//!
//! Only type-1 lines matter (a sub-file reference with colour, position and rotation);
//! sub-models of an MPD file are expanded with their transforms composed. A part's box is
//! its body without studs: LDraw places a brick's origin at the centre of its top face, the
//! body reaching `height` LDU down (+y), ±10 LDU per stud along x (the long side) and z.
//! LDraw's −y is up; the product frame is x → x, z → y, −y → z, shifted so the lowest box
//! stands on z = 0 and the model starts at x = y = 0. Units stay LDU (0.4 mm, recorded as
//! [`Product::unit_mm`]). Parts not in the [`PartTable`] (wheels, axles, slopes, ...) are an
//! error naming file, line and part, or are skipped and listed with
//! [`LdrawOptions::skip_unknown`].
//!
//! # The shared LEGO models (`../shared/models/`)
//! - `ldraw/colored_8x8.ldr`: an 8x8 plate with two layers of sixteen 2x2 bricks; loads
//!   fully (33 components; 43,046,722 = 1 + 3^16 states under the basic rule: the empty
//!   state, then the plate with sixteen independent two-brick columns on it).
//! - `ldraw/quad_nested.mpd`: sub-models three deep (plate 8x8, four 4x4 plates, sixteen
//!   2x2 bricks, sixty-four 1x1 bricks); loads fully (85 components).
//! - `ldraw/tractor.mpd`: a small tractor; wheels, tyres, axle holders and a round brick are
//!   not boxes, so only the 8 chassis plates and bricks load with `skip_unknown`.
//! - `ldraw/8028-1_-_TIE_Fighter_-_Mini.mpd`: mostly Technic and round parts; 4 boxes load
//!   with `skip_unknown`.
//! - `stablelego/*.json` (StableLego): brick layouts as step → {x, y, z, brick_id, ori}
//!   with a human assembly order, and `lego_library.json` (brick footprints); not read
//!   here yet — the step order would make a reference sequence.

use super::product::{Component, Product, ProductError};
use nalgebra::{Matrix3, Point3, Rotation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use thiserror::Error;

/// Millimetres per LDraw unit.
pub const MM_PER_LDU: f64 = 0.4;

/// How deep sub-models may nest (real models nest a few levels; a cycle is found apart).
const MAX_DEPTH: usize = 32;

/// How many part and sub-model references a model may expand to: sub-models used several
/// times multiply what they hold, so a short file can describe billions; no assembly cell
/// handles more than this.
pub const MAX_PARTS: usize = 100_000;

/// The box of one LDraw part: footprint in studs and body height in LDU.
#[derive(Clone, Debug, PartialEq)]
pub struct PartShape {
    /// Studs along the part's x axis (the long side).
    pub studs_x: u32,
    /// Studs along the part's z axis.
    pub studs_z: u32,
    /// Body height in LDU (brick 24, plate and tile 8).
    pub height_ldu: f64,
    /// The product kind the part becomes, e.g. `brick-2x4`.
    pub kind: String,
}

/// Known part sizes, by part file name without `.dat`, lower case.
#[derive(Clone, Debug, Default)]
pub struct PartTable {
    parts: HashMap<String, PartShape>,
}

/// Built-in parts: (part numbers, long side, short side, height in LDU, kind prefix).
const BUILTIN: &[(&[&str], u32, u32, f64, &str)] = &[
    (&["3005"], 1, 1, 24.0, "brick"),
    (&["3004"], 2, 1, 24.0, "brick"),
    (&["3622"], 3, 1, 24.0, "brick"),
    (&["3010"], 4, 1, 24.0, "brick"),
    (&["3009"], 6, 1, 24.0, "brick"),
    (&["3008"], 8, 1, 24.0, "brick"),
    // 6223 is an LDraw alias of 3003; 300321 is the LEGO element number of 3003 in bright
    // red (its use in quad_nested.mpd matches a 2x2 brick).
    (&["3003", "6223", "300321"], 2, 2, 24.0, "brick"),
    (&["3002"], 3, 2, 24.0, "brick"),
    (&["3001"], 4, 2, 24.0, "brick"),
    (&["2456"], 6, 2, 24.0, "brick"),
    (&["3007"], 8, 2, 24.0, "brick"),
    (&["3024"], 1, 1, 8.0, "plate"),
    (&["3023"], 2, 1, 8.0, "plate"),
    (&["3623"], 3, 1, 8.0, "plate"),
    (&["3710"], 4, 1, 8.0, "plate"),
    (&["3666"], 6, 1, 8.0, "plate"),
    (&["3460"], 8, 1, 8.0, "plate"),
    (&["3022"], 2, 2, 8.0, "plate"),
    (&["3021"], 3, 2, 8.0, "plate"),
    (&["3020"], 4, 2, 8.0, "plate"),
    (&["3795"], 6, 2, 8.0, "plate"),
    (&["3034"], 8, 2, 8.0, "plate"),
    (&["3031"], 4, 4, 8.0, "plate"),
    (&["3032"], 6, 4, 8.0, "plate"),
    (&["3035"], 8, 4, 8.0, "plate"),
    (&["3958"], 6, 6, 8.0, "plate"),
    // 42534 is an LDraw alias of 41539
    (&["41539", "42534"], 8, 8, 8.0, "plate"),
    (&["3070b"], 1, 1, 8.0, "tile"),
    (&["3069b"], 2, 1, 8.0, "tile"),
    (&["3068b"], 2, 2, 8.0, "tile"),
];

impl PartTable {
    /// Common rectangular bricks, plates and tiles.
    pub fn builtin() -> PartTable {
        let mut t = PartTable::default();
        for &(names, x, z, h, prefix) in BUILTIN {
            for name in names {
                t.insert(
                    name,
                    PartShape {
                        studs_x: x,
                        studs_z: z,
                        height_ldu: h,
                        kind: format!("{prefix}-{z}x{x}"),
                    },
                );
            }
        }
        t
    }

    /// Add or replace a part (name with or without `.dat`, any case).
    pub fn insert(&mut self, name: &str, shape: PartShape) {
        self.parts.insert(part_key(name), shape);
    }

    /// The shape of a part, if known.
    pub fn get(&self, name: &str) -> Option<&PartShape> {
        self.parts.get(&part_key(name))
    }

    /// The number of part names known.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Whether the table is empty.
    pub fn is_empty(&self) -> bool {
        self.parts.is_empty()
    }
}

fn part_key(name: &str) -> String {
    let lower = name.trim().to_ascii_lowercase().replace('\\', "/");
    let base = lower.rsplit('/').next().unwrap_or(&lower);
    base.strip_suffix(".dat").unwrap_or(base).to_string()
}

/// How strictly to read a model.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LdrawOptions {
    /// Leave out parts that are not in the table (listed in [`LdrawModel::skipped`])
    /// instead of failing.
    pub skip_unknown: bool,
}

/// A part left out of the product.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SkippedPart {
    /// The part file name as written.
    pub part: String,
    /// 1-based line of the reference (in the whole file).
    pub line: usize,
    /// Why: unknown part or rotation off the axes.
    pub reason: String,
}

/// A model read from an LDraw file.
#[derive(Clone, Debug)]
pub struct LdrawModel {
    /// The product.
    pub product: Product,
    /// For each component, the line of the part reference it came from.
    pub source_lines: Vec<usize>,
    /// Parts that were left out (only with [`LdrawOptions::skip_unknown`]).
    pub skipped: Vec<SkippedPart>,
}

/// Why an LDraw file could not be read as a product.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum LdrawError {
    /// A type-1 line is malformed.
    #[error("{file}:{line}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// What was wrong.
        message: String,
    },
    /// A part is neither a sub-model of the file nor in the part table.
    #[error(
        "{file}:{line}: unknown part `{part}` (not a sub-model of this file and not in the part table; add its size to the table or skip unknown parts)"
    )]
    UnknownPart {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// The part file name.
        part: String,
    },
    /// A part's rotation does not keep its box axis-aligned.
    #[error(
        "{file}:{line}: part `{part}` is rotated off the axes; only multiples of 90 degrees are supported"
    )]
    OffAxis {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// The part file name.
        part: String,
    },
    /// Sub-models refer to each other in a cycle.
    #[error("{file}:{line}: sub-model `{name}` refers to itself (directly or through others)")]
    Cycle {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// The sub-model.
        name: String,
    },
    /// Sub-models nest deeper than [`MAX_DEPTH`] (without a cycle).
    #[error("{file}:{line}: sub-model `{name}` nests more than {max} levels deep")]
    TooDeep {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// The sub-model referenced.
        name: String,
        /// The deepest nesting allowed.
        max: usize,
    },
    /// The model expands to more than [`MAX_PARTS`] part and sub-model references.
    #[error(
        "{file}:{line}: the model places more than {max} parts or sub-models (sub-models used several times multiply what they hold)"
    )]
    TooManyParts {
        /// The file.
        file: String,
        /// 1-based line of the reference that went over.
        line: usize,
        /// The most parts allowed.
        max: usize,
    },
    /// No part of the model could be used.
    #[error("{file}: the model contains no known parts")]
    Empty {
        /// The file.
        file: String,
    },
    /// The boxes do not form a valid product (e.g. two parts overlap).
    #[error("{file}:{line}: {source}")]
    Product {
        /// The file.
        file: String,
        /// 1-based line of the part the error is about.
        line: usize,
        /// What is wrong.
        source: Box<ProductError>,
    },
}

/// One `0 FILE` block (or the whole text of an `.ldr`): its lines with their numbers.
struct SubFile<'a> {
    lines: Vec<(usize, &'a str)>,
}

fn split_files(text: &str) -> (Vec<SubFile<'_>>, HashMap<String, usize>) {
    let mut files: Vec<SubFile> = Vec::new();
    let mut names = HashMap::new();
    let mut current: Option<usize> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        let mut words = line.split_whitespace();
        if words.next() == Some("0") {
            let rest: Vec<&str> = words.collect();
            if rest.first() == Some(&"FILE") {
                let name = line
                    .splitn(3, char::is_whitespace)
                    .nth(2)
                    .unwrap_or("")
                    .trim();
                names.insert(name.to_ascii_lowercase(), files.len());
                files.push(SubFile { lines: Vec::new() });
                current = Some(files.len() - 1);
                continue;
            }
            if rest.first() == Some(&"NOFILE") {
                current = None;
                continue;
            }
        }
        let idx = match current {
            Some(c) => c,
            None if files.is_empty() => {
                files.push(SubFile { lines: Vec::new() });
                current = Some(0);
                0
            }
            None => continue,
        };
        files[idx].lines.push((i + 1, line));
    }
    (files, names)
}

/// A parsed type-1 line: transform and referenced file name.
struct Reference<'a> {
    offset: Vector3<f64>,
    matrix: Matrix3<f64>,
    name: &'a str,
}

fn parse_reference<'a>(
    line: &'a str,
    file: &str,
    number: usize,
) -> Result<Reference<'a>, LdrawError> {
    let syntax = |message: String| LdrawError::Syntax {
        file: file.to_string(),
        line: number,
        message,
    };
    let mut rest = line;
    let mut values = [0.0f64; 13];
    for (k, v) in values.iter_mut().enumerate() {
        rest = rest.trim_start();
        let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let word = &rest[..end];
        if word.is_empty() {
            return Err(syntax(
                "a type-1 line needs colour, x y z, nine matrix entries and a file name".into(),
            ));
        }
        *v = if k == 0 && word.starts_with("0x") {
            0.0 // direct colour; not used
        } else {
            word.parse()
                .map_err(|_| syntax(format!("expected a number, found `{word}`")))?
        };
        rest = &rest[end..];
    }
    let name = rest.trim();
    if name.is_empty() {
        return Err(syntax("the type-1 line has no file name".into()));
    }
    let m = &values[4..13];
    Ok(Reference {
        offset: Vector3::new(values[1], values[2], values[3]),
        matrix: Matrix3::new(m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]),
        name,
    })
}

/// A part's box in the LDraw frame, with its kind, rotation and source line.
struct PartBox {
    kind: String,
    lo: Vector3<f64>,
    hi: Vector3<f64>,
    rotation: Matrix3<f64>,
    line: usize,
}

struct Walker<'a> {
    file: &'a str,
    files: Vec<SubFile<'a>>,
    names: HashMap<String, usize>,
    parts: &'a PartTable,
    options: LdrawOptions,
    boxes: Vec<PartBox>,
    skipped: Vec<SkippedPart>,
    /// The sub-models being walked, outermost first (a reference to one is a cycle).
    open: Vec<usize>,
    /// References (parts and sub-models) expanded so far.
    expanded: usize,
}

fn axis_aligned(m: &Matrix3<f64>) -> bool {
    m.iter()
        .all(|v| v.abs() < 1e-6 || (v.abs() - 1.0).abs() < 1e-6)
}

impl Walker<'_> {
    fn walk(
        &mut self,
        sub: usize,
        offset: Vector3<f64>,
        matrix: Matrix3<f64>,
        depth: usize,
    ) -> Result<(), LdrawError> {
        let lines = self.files[sub].lines.clone();
        for (number, line) in lines {
            if !line.starts_with('1') || !line[1..].starts_with(char::is_whitespace) {
                continue;
            }
            let r = parse_reference(&line[1..], self.file, number)?;
            self.expanded += 1;
            if self.expanded > MAX_PARTS {
                return Err(LdrawError::TooManyParts {
                    file: self.file.to_string(),
                    line: number,
                    max: MAX_PARTS,
                });
            }
            let world_offset = offset + matrix * r.offset;
            let world_matrix = matrix * r.matrix;
            if let Some(&child) = self.names.get(&r.name.to_ascii_lowercase()) {
                if child == sub || self.open.contains(&child) {
                    return Err(LdrawError::Cycle {
                        file: self.file.to_string(),
                        line: number,
                        name: r.name.to_string(),
                    });
                }
                if depth >= MAX_DEPTH {
                    return Err(LdrawError::TooDeep {
                        file: self.file.to_string(),
                        line: number,
                        name: r.name.to_string(),
                        max: MAX_DEPTH,
                    });
                }
                self.open.push(sub);
                let walked = self.walk(child, world_offset, world_matrix, depth + 1);
                self.open.pop();
                walked?;
                continue;
            }
            let Some(shape) = self.parts.get(r.name) else {
                self.skip_or_fail(r.name, number, "unknown part", true)?;
                continue;
            };
            if !axis_aligned(&world_matrix) {
                self.skip_or_fail(r.name, number, "rotated off the axes", false)?;
                continue;
            }
            let (hx, hz) = (10.0 * shape.studs_x as f64, 10.0 * shape.studs_z as f64);
            let mut lo = Vector3::repeat(f64::INFINITY);
            let mut hi = Vector3::repeat(f64::NEG_INFINITY);
            for corner in 0..8 {
                let local = Vector3::new(
                    if corner & 1 == 0 { -hx } else { hx },
                    if corner & 2 == 0 {
                        0.0
                    } else {
                        shape.height_ldu
                    },
                    if corner & 4 == 0 { -hz } else { hz },
                );
                let p = world_offset + world_matrix * local;
                lo = lo.inf(&p);
                hi = hi.sup(&p);
            }
            self.boxes.push(PartBox {
                kind: shape.kind.clone(),
                lo,
                hi,
                rotation: world_matrix,
                line: number,
            });
        }
        Ok(())
    }

    fn skip_or_fail(
        &mut self,
        part: &str,
        line: usize,
        reason: &str,
        unknown: bool,
    ) -> Result<(), LdrawError> {
        if self.options.skip_unknown {
            self.skipped.push(SkippedPart {
                part: part.to_string(),
                line,
                reason: reason.to_string(),
            });
            return Ok(());
        }
        let (file, part) = (self.file.to_string(), part.to_string());
        Err(if unknown {
            LdrawError::UnknownPart { file, line, part }
        } else {
            LdrawError::OffAxis { file, line, part }
        })
    }
}

/// LDraw frame (−y up) to product frame (z up).
fn to_product_frame(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.x, v.z, -v.y)
}

/// Read an LDraw model with the given part table, failing on unknown parts.
pub fn parse(text: &str, file: &str, parts: &PartTable) -> Result<LdrawModel, LdrawError> {
    parse_with(text, file, parts, LdrawOptions::default())
}

/// Read an LDraw model with the given part table and options.
pub fn parse_with(
    text: &str,
    file: &str,
    parts: &PartTable,
    options: LdrawOptions,
) -> Result<LdrawModel, LdrawError> {
    let (files, names) = split_files(text);
    let mut walker = Walker {
        file,
        files,
        names,
        parts,
        options,
        boxes: Vec::new(),
        skipped: Vec::new(),
        open: Vec::new(),
        expanded: 0,
    };
    if !walker.files.is_empty() {
        walker.walk(0, Vector3::zeros(), Matrix3::identity(), 0)?;
    }
    if walker.boxes.is_empty() {
        return Err(LdrawError::Empty {
            file: file.to_string(),
        });
    }
    let mut origin = Vector3::repeat(f64::INFINITY);
    let converted: Vec<(Vector3<f64>, Vector3<f64>)> = walker
        .boxes
        .iter()
        .map(|b| {
            let (a, b) = (to_product_frame(&b.lo), to_product_frame(&b.hi));
            let (min, max) = (a.inf(&b), a.sup(&b));
            origin = origin.inf(&min);
            (min, max)
        })
        .collect();
    let axes = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0);
    let mut counts: HashMap<&str, usize> = HashMap::new();
    let mut components = Vec::with_capacity(converted.len());
    for (part, (min, max)) in walker.boxes.iter().zip(&converted) {
        let (kind, rot) = (&part.kind, &part.rotation);
        let k = counts.entry(kind.as_str()).or_default();
        *k += 1;
        let r = axes * rot * axes.transpose();
        let orientation = (r.determinant() > 0.0)
            .then(|| UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)));
        components.push(Component {
            name: format!("{kind}-{k}"),
            kind: kind.clone(),
            min: Point3::from(min - origin),
            size: max - min,
            orientation,
            mass_kg: None,
        });
    }
    let source_lines: Vec<usize> = walker.boxes.iter().map(|b| b.line).collect();
    let stem = std::path::Path::new(file)
        .file_stem()
        .map_or_else(|| "ldraw".to_string(), |s| s.to_string_lossy().into_owned());
    let product = Product::new(stem, components).map_err(|source| LdrawError::Product {
        file: file.to_string(),
        line: source.component().map_or(0, |i| source_lines[i]),
        source: Box::new(source),
    })?;
    Ok(LdrawModel {
        product: product.with_unit_mm(Some(MM_PER_LDU)),
        source_lines,
        skipped: walker.skipped,
    })
}
