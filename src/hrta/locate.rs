//! Turning a field path (`tasks[2].skills[1].object`) or a byte offset into a line and column
//! of the workplace file, so that validation errors point at the offending text.
//!
//! Validation works on plain deserialized structs and only knows field paths; this file maps
//! them back to source spans with the toml crate's spanned document tree.

use super::error::Location;
use std::path::Path;
use toml::de::{DeTable, DeValue};

/// One step of a field path: a table key or a 0-based array index.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Seg {
    /// A key in a table.
    Key(&'static str),
    /// A dynamic key in a table (an id used as key).
    Name(String),
    /// A 0-based index in an array (displayed 1-based).
    Index(usize),
}

/// A field path from the document root.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct FieldPath(pub Vec<Seg>);

impl FieldPath {
    /// The root of the document.
    pub fn root() -> Self {
        Self(Vec::new())
    }

    /// This path extended by a key.
    pub fn key(&self, k: &'static str) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Key(k));
        p
    }

    /// This path extended by a dynamic key.
    pub fn name(&self, k: &str) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Name(k.to_string()));
        p
    }

    /// This path extended by a 0-based array index.
    pub fn index(&self, i: usize) -> Self {
        let mut p = self.clone();
        p.0.push(Seg::Index(i));
        p
    }
}

impl std::fmt::Display for FieldPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (i, s) in self.0.iter().enumerate() {
            match s {
                Seg::Key(k) if i == 0 => write!(f, "{k}")?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Name(k) if i == 0 => write!(f, "{k}")?,
                Seg::Name(k) => write!(f, ".{k}")?,
                Seg::Index(n) => write!(f, "[{}]", n + 1)?,
            }
        }
        Ok(())
    }
}

/// 1-based line and column of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.chars().count(), |i| before[i + 1..].chars().count())
        + 1;
    (line, col)
}

/// The location of `path` in `text`: the deepest element of the path that exists (so a
/// missing field points at its table), or line 1 when the text does not parse.
pub fn locate(file: &Path, text: &str, path: &FieldPath) -> Location {
    let offset = DeTable::parse(text)
        .ok()
        .map(|root| find_span(root.get_ref(), root.span().start, &path.0))
        .unwrap_or(0);
    let (line, column) = line_col(text, offset);
    Location {
        file: file.to_path_buf(),
        line,
        column,
        field: path.to_string(),
    }
}

fn find_span(table: &DeTable<'_>, mut best: usize, segs: &[Seg]) -> usize {
    let Some((first, rest)) = segs.split_first() else {
        return best;
    };
    let key = match first {
        Seg::Key(k) => *k,
        Seg::Name(k) => k.as_str(),
        Seg::Index(_) => return best,
    };
    let Some((k, v)) = table.iter().find(|(k, _)| k.get_ref().as_ref() == key) else {
        return best;
    };
    best = k.span().start;
    descend(v.get_ref(), v.span().start, best, rest)
}

fn descend(value: &DeValue<'_>, value_start: usize, best: usize, segs: &[Seg]) -> usize {
    if segs.is_empty() {
        return if value_start > 0 || best == 0 {
            value_start
        } else {
            best
        };
    }
    match (value, &segs[0]) {
        (DeValue::Array(a), Seg::Index(i)) => match a.get(*i) {
            Some(item) => descend(
                item.get_ref(),
                item.span().start,
                item.span().start,
                &segs[1..],
            ),
            None => best,
        },
        (DeValue::Table(t), _) => find_span(t, best, segs),
        _ => best,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = "a = 1\n\n[[tasks]]\nname = \"x\"\n\n[[tasks]]\nname = \"y\"\n\n[[tasks.skills]]\nobject = \"q\"\n";

    #[test]
    fn finds_nested_array_of_tables_field() {
        let p = FieldPath::root()
            .key("tasks")
            .index(1)
            .key("skills")
            .index(0)
            .key("object");
        let loc = locate(Path::new("w.toml"), DOC, &p);
        assert_eq!((loc.line, loc.column), (10, 10));
        assert_eq!(loc.field, "tasks[2].skills[1].object");
    }

    #[test]
    fn missing_field_points_at_its_table() {
        let p = FieldPath::root().key("tasks").index(0).key("mount");
        let loc = locate(Path::new("w.toml"), DOC, &p);
        assert_eq!(loc.line, 3, "the `[[tasks]]` header: {loc}");
    }

    #[test]
    fn line_col_counts_characters() {
        assert_eq!(line_col("ab\ncdé f", 7), (2, 4));
    }
}
