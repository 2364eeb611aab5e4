//! Plane geometry for the workplace: points, convex polygons, inflation by a clearance and the
//! segment and distance tests that navigation and collision avoidance need.
//!
//! Everything is in metres in the workplace's own 2-D frame (x along the floor, y across).
//! Polygons are convex and stored counter-clockwise with their outward edge normals, so that a
//! point is inside when it is on the inner side of every edge: the tests are a few dot products
//! and never allocate.

use nalgebra::Vector2;

/// A point or a displacement in the workplace plane, in metres.
pub type Vec2 = Vector2<f64>;

/// Shorthand constructor for a [`Vec2`].
#[inline]
pub fn v2(x: f64, y: f64) -> Vec2 {
    Vector2::new(x, y)
}

/// The unit vector of `d`, or zero when `d` is (almost) zero, so that callers need no
/// special case for "already there".
#[inline]
pub fn unit_or_zero(d: Vec2) -> Vec2 {
    let n = d.norm();
    if n > 1e-12 { d / n } else { Vec2::zeros() }
}

/// Why a list of points is not a usable convex polygon.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PolygonError {
    /// Fewer than three distinct corners.
    #[error("a polygon needs at least 3 corners, got {0}")]
    TooFewPoints(usize),
    /// The corners do not enclose any area (all on one line).
    #[error("the corners are collinear: the polygon has no area")]
    Degenerate,
    /// The outline turns both ways: the simulation needs convex outlines (split a
    /// non-convex body into several convex ones).
    #[error("the outline is not convex at corner {0} (1-based)")]
    NotConvex(usize),
}

/// A convex polygon, counter-clockwise, with precomputed outward unit normals and edge
/// offsets (`normal · x <= offset` on the inside of every edge).
///
/// Invariant (enforced by [`ConvexPolygon::new`]): at least three corners, strictly convex
/// turns, counter-clockwise order.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon {
    pts: Vec<Vec2>,
    normals: Vec<Vec2>,
    offsets: Vec<f64>,
    lo: Vec2,
    hi: Vec2,
}

impl ConvexPolygon {
    /// Build a polygon from its corners in either orientation; collinear corners are dropped.
    pub fn new(points: &[Vec2]) -> Result<Self, PolygonError> {
        let mut pts: Vec<Vec2> = Vec::with_capacity(points.len());
        for &p in points {
            if pts.last().is_none_or(|q: &Vec2| (p - q).norm() > 1e-9) {
                pts.push(p);
            }
        }
        if pts.len() > 1 && (pts[0] - pts[pts.len() - 1]).norm() <= 1e-9 {
            pts.pop();
        }
        if pts.len() < 3 {
            return Err(PolygonError::TooFewPoints(pts.len()));
        }
        let area2: f64 = (0..pts.len())
            .map(|i| cross(pts[i], pts[(i + 1) % pts.len()]))
            .sum();
        if area2.abs() < 1e-12 {
            return Err(PolygonError::Degenerate);
        }
        if area2 < 0.0 {
            pts.reverse();
        }
        // Drop collinear corners, then require every remaining turn to be a left turn.
        let mut kept: Vec<Vec2> = Vec::with_capacity(pts.len());
        let n = pts.len();
        for i in 0..n {
            let a = pts[(i + n - 1) % n];
            let b = pts[i];
            let c = pts[(i + 1) % n];
            let turn = cross(b - a, c - b);
            if turn.abs() <= 1e-12 * (b - a).norm().max(1.0) * (c - b).norm().max(1.0) {
                continue;
            }
            if turn < 0.0 {
                return Err(PolygonError::NotConvex(i + 1));
            }
            kept.push(b);
        }
        if kept.len() < 3 {
            return Err(PolygonError::Degenerate);
        }
        Ok(Self::from_ccw(kept))
    }

    /// An axis-aligned rectangle from its centre and half sizes.
    pub fn rect(center: Vec2, half: Vec2) -> Self {
        Self::from_ccw(vec![
            v2(center.x - half.x, center.y - half.y),
            v2(center.x + half.x, center.y - half.y),
            v2(center.x + half.x, center.y + half.y),
            v2(center.x - half.x, center.y + half.y),
        ])
    }

    fn from_ccw(pts: Vec<Vec2>) -> Self {
        let n = pts.len();
        let mut normals = Vec::with_capacity(n);
        let mut offsets = Vec::with_capacity(n);
        for i in 0..n {
            let a = pts[i];
            let b = pts[(i + 1) % n];
            let e = b - a;
            let nrm = unit_or_zero(v2(e.y, -e.x));
            normals.push(nrm);
            offsets.push(nrm.dot(&a));
        }
        let (mut lo, mut hi) = (pts[0], pts[0]);
        for p in &pts[1..] {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        Self {
            pts,
            normals,
            offsets,
            lo,
            hi,
        }
    }

    /// The corners, counter-clockwise.
    pub fn points(&self) -> &[Vec2] {
        &self.pts
    }

    /// The same polygon moved by `d`.
    pub fn translated(&self, d: Vec2) -> Self {
        Self::from_ccw(self.pts.iter().map(|p| p + d).collect())
    }

    /// The polygon grown outward by `d` on every edge (mitred corners). The result contains
    /// every point within distance `d` of the original, so a segment that stays out of its
    /// interior keeps at least `d` from the original polygon.
    pub fn inflated(&self, d: f64) -> Self {
        let n = self.pts.len();
        let mut out = Vec::with_capacity(n);
        for i in 0..n {
            let n_prev = self.normals[(i + n - 1) % n];
            let n_next = self.normals[i];
            let s = 1.0 + n_prev.dot(&n_next);
            // s > 0 for any convex corner with an interior angle above 0.
            out.push(self.pts[i] + (n_prev + n_next) * (d / s.max(1e-6)));
        }
        Self::from_ccw(out)
    }

    /// Axis-aligned bounds `(min, max)`.
    pub fn bounds(&self) -> (Vec2, Vec2) {
        (self.lo, self.hi)
    }

    /// True when `p - shift` may lie within `d` of the polygon (a cheap bounding-box test:
    /// false means it certainly does not).
    #[inline]
    pub fn maybe_within(&self, p: Vec2, shift: Vec2, d: f64) -> bool {
        let q = p - shift;
        q.x >= self.lo.x - d && q.x <= self.hi.x + d && q.y >= self.lo.y - d && q.y <= self.hi.y + d
    }

    /// The centroid of the corners (a point inside the polygon).
    pub fn centre(&self) -> Vec2 {
        self.pts.iter().sum::<Vec2>() / self.pts.len() as f64
    }

    /// True when `p - shift` lies inside the polygon by more than `eps` from every edge.
    #[inline]
    pub fn contains_strict(&self, p: Vec2, shift: Vec2, eps: f64) -> bool {
        let q = p - shift;
        self.normals
            .iter()
            .zip(&self.offsets)
            .all(|(n, c)| n.dot(&q) < c - eps)
    }

    /// True when the segment `a`–`b` passes through the interior of the polygon moved by
    /// `shift` (deeper than `eps`). Touching an edge or running along it does not count.
    /// (Cyrus–Beck clipping against the inner half-planes.)
    #[inline]
    pub fn segment_hits(&self, a: Vec2, b: Vec2, shift: Vec2, eps: f64) -> bool {
        let d = b - a;
        let a = a - shift;
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for (n, c) in self.normals.iter().zip(&self.offsets) {
            let num = c - eps - n.dot(&a);
            let den = n.dot(&d);
            if den.abs() < 1e-15 {
                if num <= 0.0 {
                    return false;
                }
            } else if den > 0.0 {
                hi = hi.min(num / den);
            } else {
                lo = lo.max(num / den);
            }
            if lo >= hi {
                return false;
            }
        }
        hi - lo > 1e-12
    }

    /// Signed distance from `p` to the polygon moved by `shift` (negative inside) and the
    /// nearest point of its boundary.
    pub fn signed_distance(&self, p: Vec2, shift: Vec2) -> (f64, Vec2) {
        let q = p - shift;
        let mut worst = f64::NEG_INFINITY;
        let mut worst_i = 0;
        for (i, (n, c)) in self.normals.iter().zip(&self.offsets).enumerate() {
            let s = n.dot(&q) - c;
            if s > worst {
                worst = s;
                worst_i = i;
            }
        }
        if worst <= 0.0 {
            let nearest = q - self.normals[worst_i] * worst;
            return (worst, nearest + shift);
        }
        let n = self.pts.len();
        let mut best = f64::INFINITY;
        let mut best_p = self.pts[0];
        for i in 0..n {
            let c = closest_on_segment(q, self.pts[i], self.pts[(i + 1) % n]);
            let dd = (q - c).norm_squared();
            if dd < best {
                best = dd;
                best_p = c;
            }
        }
        (best.sqrt(), best_p + shift)
    }

    /// How far one can go from `origin` along the unit direction `dir` before leaving the
    /// polygon (moved by `shift`); 0 when `origin` is already outside.
    pub fn exit_distance(&self, origin: Vec2, dir: Vec2, shift: Vec2) -> f64 {
        let q = origin - shift;
        if !self.contains_strict(origin, shift, 0.0) {
            return 0.0;
        }
        let mut t = f64::INFINITY;
        for (n, c) in self.normals.iter().zip(&self.offsets) {
            let den = n.dot(&dir);
            if den > 1e-15 {
                t = t.min((c - n.dot(&q)) / den);
            }
        }
        if t.is_finite() { t.max(0.0) } else { 0.0 }
    }
}

/// The z component of the cross product of two plane vectors.
#[inline]
pub fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// The point of segment `a`–`b` nearest to `p`.
#[inline]
pub fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> Vec2 {
    let d = b - a;
    let len2 = d.norm_squared();
    if len2 < 1e-24 {
        return a;
    }
    let t = ((p - a).dot(&d) / len2).clamp(0.0, 1.0);
    a + d * t
}

/// The smallest distance between segment `a`–`b` and the polygon (0 when they intersect).
pub fn segment_polygon_distance(a: Vec2, b: Vec2, poly: &ConvexPolygon) -> f64 {
    if poly.contains_strict(a, Vec2::zeros(), 0.0) || poly.segment_hits(a, b, Vec2::zeros(), 0.0) {
        return 0.0;
    }
    let pts = poly.points();
    let n = pts.len();
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (c, d) = (pts[i], pts[(i + 1) % n]);
        best = best
            .min((a - closest_on_segment(a, c, d)).norm())
            .min((b - closest_on_segment(b, c, d)).norm())
            .min((c - closest_on_segment(c, a, b)).norm())
            .min((d - closest_on_segment(d, a, b)).norm());
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_square() -> ConvexPolygon {
        ConvexPolygon::new(&[v2(0., 0.), v2(1., 0.), v2(1., 1.), v2(0., 1.)]).unwrap()
    }

    #[test]
    fn clockwise_input_is_reoriented_and_collinear_corners_dropped() {
        let p = ConvexPolygon::new(&[v2(0., 0.), v2(0., 1.), v2(1., 1.), v2(1., 0.5), v2(1., 0.)])
            .unwrap();
        assert_eq!(p.points().len(), 4);
        assert!(p.contains_strict(v2(0.5, 0.5), Vec2::zeros(), 0.0));
    }

    #[test]
    fn non_convex_outline_is_refused() {
        let e = ConvexPolygon::new(&[v2(0., 0.), v2(2., 0.), v2(1., 0.5), v2(2., 2.), v2(0., 2.)]);
        assert!(matches!(e, Err(PolygonError::NotConvex(_))));
    }

    #[test]
    fn segment_through_interior_hits_but_edge_graze_does_not() {
        let s = unit_square();
        let z = Vec2::zeros();
        assert!(s.segment_hits(v2(-1., 0.5), v2(2., 0.5), z, 1e-9));
        assert!(!s.segment_hits(v2(-1., 0.0), v2(2., 0.0), z, 1e-9));
        assert!(!s.segment_hits(v2(-1., 2.0), v2(2., 2.0), z, 1e-9));
        assert!(s.segment_hits(v2(1.5, 0.5), v2(2.5, 0.5), v2(1.0, 0.0), 1e-9));
    }

    #[test]
    fn inflated_square_keeps_distance() {
        let s = unit_square().inflated(0.5);
        let (lo, hi) = s.bounds();
        assert!((lo - v2(-0.5, -0.5)).norm() < 1e-12);
        assert!((hi - v2(1.5, 1.5)).norm() < 1e-12);
    }

    #[test]
    fn signed_distance_inside_and_outside() {
        let s = unit_square();
        let (d, q) = s.signed_distance(v2(0.5, 0.2), Vec2::zeros());
        assert!((d + 0.2).abs() < 1e-12 && (q - v2(0.5, 0.0)).norm() < 1e-12);
        let (d, q) = s.signed_distance(v2(2.0, 2.0), Vec2::zeros());
        assert!((d - 2f64.sqrt()).abs() < 1e-12 && (q - v2(1.0, 1.0)).norm() < 1e-12);
    }

    #[test]
    fn exit_distance_along_a_ray() {
        let s = unit_square();
        let t = s.exit_distance(v2(0.5, 0.5), v2(1.0, 0.0), Vec2::zeros());
        assert!((t - 0.5).abs() < 1e-12);
        assert_eq!(
            s.exit_distance(v2(3.0, 0.5), v2(1.0, 0.0), Vec2::zeros()),
            0.0
        );
    }
}
