//! Offsets in generated text (a `gp` expansion, an unescaped `sp "..."`) mapped back to
//! offsets in the file, so that every diagnostic points at what the user wrote.

use super::ast::Span;

/// A piecewise map from offsets in a derived text to offsets in the original file.
#[derive(Clone, Debug)]
pub(crate) struct Remap {
    /// `(start in derived text, start in file)`, sorted by the first field; an offset maps
    /// through the last piece that starts at or before it.
    pieces: Vec<(usize, usize)>,
}

impl Remap {
    /// The derived text is a slice of the file starting at `base`.
    pub(crate) fn offset(base: usize) -> Remap {
        Remap {
            pieces: vec![(0, base)],
        }
    }

    /// A map from explicit pieces (must start with derived offset 0 and be sorted).
    pub(crate) fn from_pieces(mut pieces: Vec<(usize, usize)>) -> Remap {
        if pieces.first().map(|p| p.0) != Some(0) {
            pieces.insert(0, (0, pieces.first().map(|p| p.1).unwrap_or(0)));
        }
        Remap { pieces }
    }

    /// The file offset of a derived offset.
    pub(crate) fn map(&self, at: usize) -> usize {
        let i = self.pieces.partition_point(|p| p.0 <= at).saturating_sub(1);
        let (g, o) = self.pieces[i];
        o + (at - g.min(at))
    }

    /// The file span of a derived span.
    pub(crate) fn span(&self, s: Span) -> Span {
        let start = self.map(s.start);
        let end = if s.end > s.start {
            self.map(s.end - 1) + 1
        } else {
            start
        };
        Span::new(start, end.max(start))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_through_pieces() {
        let r = Remap::from_pieces(vec![(0, 10), (5, 40)]);
        assert_eq!(r.map(0), 10);
        assert_eq!(r.map(4), 14);
        assert_eq!(r.map(5), 40);
        assert_eq!(r.map(7), 42);
        assert_eq!(r.span(Span::new(3, 6)).start, 13);
        assert_eq!(r.span(Span::new(3, 6)).end, 41);
        assert_eq!(Remap::offset(100).map(3), 103);
    }
}
