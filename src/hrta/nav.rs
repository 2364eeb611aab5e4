//! Global path finding: a visibility graph over the corners of the obstacles grown by the
//! agent's radius plus a clearance, searched with A*. Fixed obstacles are precomputed once
//! per agent (corners and which pairs see each other); cars move with the line, so their
//! corners live in the car's frame and are only checked at query time. A query allocates
//! nothing once its scratch buffers have grown.

use super::geom::{ConvexPolygon, Vec2};

/// The frame a point is given in: the floor, a car (moves with the line) or a container
/// (moves when carried or coupled to a car).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// Fixed floor coordinates.
    World,
    /// Relative to car `k`'s origin.
    Car(u16),
    /// Relative to container `c`'s centre.
    Container(u16),
}

/// A point of a planned path, in the frame it moves with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Waypoint {
    /// The frame.
    pub frame: Frame,
    /// Coordinates in that frame.
    pub local: Vec2,
}

/// What a query found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanOutcome {
    /// The straight line is free: no intermediate waypoints.
    Direct,
    /// A path around obstacles: the waypoints were written.
    Path,
    /// No free path exists now (the agent heads straight and collision avoidance copes).
    NoPath,
}

/// The visibility graph for one agent size.
#[derive(Debug, Clone)]
pub struct NavGraph {
    area: (Vec2, Vec2),
    statics: Vec<ConvexPolygon>,
    static_nodes: Vec<Vec2>,
    static_vis: Vec<f32>,
    cars: Vec<ConvexPolygon>,
    car_nodes: Vec<(u16, Vec2)>,
}

/// Reusable buffers for queries.
#[derive(Debug, Clone, Default)]
pub struct NavScratch {
    pos: Vec<Vec2>,
    valid: Vec<bool>,
    g: Vec<f64>,
    prev: Vec<u32>,
    open: Vec<bool>,
    closed: Vec<bool>,
    rev: Vec<u32>,
}

const EPS: f64 = 1e-9;

impl NavGraph {
    /// Build the graph: `statics` are fixed obstacle outlines (world), `cars` the car outlines
    /// (car frame); both are grown by `inflate` (agent radius + clearance). Corners outside
    /// `area` or inside another grown obstacle are no nodes.
    pub fn new(
        statics: &[ConvexPolygon],
        cars: &[ConvexPolygon],
        inflate: f64,
        area: (Vec2, Vec2),
    ) -> Self {
        let statics: Vec<ConvexPolygon> = statics.iter().map(|p| p.inflated(inflate)).collect();
        let cars: Vec<ConvexPolygon> = cars.iter().map(|p| p.inflated(inflate)).collect();
        let inside_area =
            |p: Vec2| p.x >= area.0.x && p.y >= area.0.y && p.x <= area.1.x && p.y <= area.1.y;
        let mut static_nodes = Vec::new();
        for (i, poly) in statics.iter().enumerate() {
            for &c in poly.points() {
                let covered = statics
                    .iter()
                    .enumerate()
                    .any(|(j, q)| j != i && q.contains_strict(c, Vec2::zeros(), EPS));
                if inside_area(c) && !covered {
                    static_nodes.push(c);
                }
            }
        }
        let n = static_nodes.len();
        let mut static_vis = vec![f32::INFINITY; n * n];
        for a in 0..n {
            for b in a + 1..n {
                let (pa, pb) = (static_nodes[a], static_nodes[b]);
                let free = !statics
                    .iter()
                    .any(|q| q.segment_hits(pa, pb, Vec2::zeros(), EPS));
                if free {
                    let d = (pa - pb).norm() as f32;
                    static_vis[a * n + b] = d;
                    static_vis[b * n + a] = d;
                }
            }
        }
        let mut car_nodes = Vec::new();
        for (k, poly) in cars.iter().enumerate() {
            for &c in poly.points() {
                car_nodes.push((k as u16, c));
            }
        }
        Self {
            area,
            statics,
            static_nodes,
            static_vis,
            cars,
            car_nodes,
        }
    }

    /// The grown fixed obstacles (for pictures and tests).
    pub fn grown_statics(&self) -> &[ConvexPolygon] {
        &self.statics
    }

    /// The grown car outlines, in each car's frame.
    pub fn grown_cars(&self) -> &[ConvexPolygon] {
        &self.cars
    }

    /// True when the segment crosses a grown obstacle (fixed or car, cars moved by
    /// `shifts`), ignoring the obstacles whose bit is set in `ignore` (fixed first, then
    /// cars).
    pub fn blocked(&self, a: Vec2, b: Vec2, shifts: &[Vec2], ignore: u64) -> bool {
        self.blocked_statics(a, b, ignore) || self.blocked_cars(a, b, shifts, ignore)
    }

    fn blocked_statics(&self, a: Vec2, b: Vec2, ignore: u64) -> bool {
        self.statics.iter().enumerate().any(|(i, q)| {
            ignore & (1u64 << i.min(63)) == 0 && q.segment_hits(a, b, Vec2::zeros(), EPS)
        })
    }

    fn blocked_cars(&self, a: Vec2, b: Vec2, shifts: &[Vec2], ignore: u64) -> bool {
        let s = self.statics.len();
        self.cars.iter().enumerate().any(|(k, q)| {
            ignore & (1u64 << (s + k).min(63)) == 0 && q.segment_hits(a, b, shifts[k], EPS)
        })
    }

    /// Bit mask of the grown obstacles that contain `p`.
    pub fn containing(&self, p: Vec2, shifts: &[Vec2]) -> u64 {
        let mut m = 0u64;
        for (i, q) in self.statics.iter().enumerate() {
            if q.contains_strict(p, Vec2::zeros(), EPS) {
                m |= 1u64 << i.min(63);
            }
        }
        let s = self.statics.len();
        for (k, q) in self.cars.iter().enumerate() {
            if q.contains_strict(p, shifts[k], EPS) {
                m |= 1u64 << (s + k).min(63);
            }
        }
        m
    }

    /// Plan from `start` to `goal` with the cars at `shifts` (their origins' displacement):
    /// clears `out` and writes the intermediate waypoints (neither start nor goal).
    pub fn plan(
        &self,
        start: Vec2,
        goal: Vec2,
        shifts: &[Vec2],
        sc: &mut NavScratch,
        out: &mut Vec<Waypoint>,
    ) -> PlanOutcome {
        out.clear();
        let start_mask = self.containing(start, shifts);
        let goal_mask = self.containing(goal, shifts);
        if !self.blocked(start, goal, shifts, start_mask | goal_mask) {
            return PlanOutcome::Direct;
        }
        let ns = self.static_nodes.len();
        let nc = self.car_nodes.len();
        let n = ns + nc + 2;
        let (is, ig) = (n - 2, n - 1);
        self.prepare(sc, n, start, goal, shifts);
        sc.g[is] = 0.0;
        sc.open[is] = true;
        loop {
            let mut u = usize::MAX;
            let mut best = f64::INFINITY;
            for i in 0..n {
                if sc.open[i] {
                    let f = sc.g[i] + (sc.pos[i] - goal).norm();
                    if f < best {
                        best = f;
                        u = i;
                    }
                }
            }
            if u == usize::MAX {
                return PlanOutcome::NoPath;
            }
            if u == ig {
                break;
            }
            sc.open[u] = false;
            sc.closed[u] = true;
            for v in 0..n {
                if sc.closed[v] || !sc.valid[v] || v == is {
                    continue;
                }
                let d = (sc.pos[u] - sc.pos[v]).norm();
                let cand = sc.g[u] + d;
                if cand >= sc.g[v] {
                    continue;
                }
                let mut ignore = 0u64;
                if u == is {
                    ignore |= start_mask;
                }
                if v == ig {
                    ignore |= goal_mask;
                }
                if self.visible(u, v, ns, n, sc, shifts, ignore) {
                    sc.g[v] = cand;
                    sc.prev[v] = u as u32;
                    sc.open[v] = true;
                }
            }
        }
        sc.rev.clear();
        let mut k = sc.prev[ig] as usize;
        while k != is && k != u32::MAX as usize {
            sc.rev.push(k as u32);
            k = sc.prev[k] as usize;
        }
        for &k in sc.rev.iter().rev() {
            let k = k as usize;
            out.push(if k < ns {
                Waypoint {
                    frame: Frame::World,
                    local: self.static_nodes[k],
                }
            } else {
                let (car, local) = self.car_nodes[k - ns];
                Waypoint {
                    frame: Frame::Car(car),
                    local,
                }
            });
        }
        PlanOutcome::Path
    }

    fn prepare(&self, sc: &mut NavScratch, n: usize, start: Vec2, goal: Vec2, shifts: &[Vec2]) {
        let ns = self.static_nodes.len();
        sc.pos.clear();
        sc.valid.clear();
        let area = self.area;
        let inside_area =
            |p: Vec2| p.x >= area.0.x && p.y >= area.0.y && p.x <= area.1.x && p.y <= area.1.y;
        for &p in &self.static_nodes {
            sc.pos.push(p);
            let in_car = self
                .cars
                .iter()
                .enumerate()
                .any(|(k, q)| q.contains_strict(p, shifts[k], EPS));
            sc.valid.push(!in_car);
        }
        for &(car, local) in &self.car_nodes {
            let p = local + shifts[car as usize];
            sc.pos.push(p);
            let covered = self
                .statics
                .iter()
                .any(|q| q.contains_strict(p, Vec2::zeros(), EPS))
                || self
                    .cars
                    .iter()
                    .enumerate()
                    .any(|(k, q)| k != car as usize && q.contains_strict(p, shifts[k], EPS));
            sc.valid.push(inside_area(p) && !covered);
        }
        sc.pos.push(start);
        sc.valid.push(true);
        sc.pos.push(goal);
        sc.valid.push(true);
        debug_assert_eq!(sc.pos.len(), n);
        debug_assert!(ns <= n);
        for buf in [&mut sc.open, &mut sc.closed] {
            buf.clear();
            buf.resize(n, false);
        }
        sc.g.clear();
        sc.g.resize(n, f64::INFINITY);
        sc.prev.clear();
        sc.prev.resize(n, u32::MAX);
    }

    #[allow(clippy::too_many_arguments)]
    fn visible(
        &self,
        u: usize,
        v: usize,
        ns: usize,
        n: usize,
        sc: &NavScratch,
        shifts: &[Vec2],
        ignore: u64,
    ) -> bool {
        let (a, b) = (sc.pos[u], sc.pos[v]);
        if u < ns && v < ns {
            return self.static_vis[u * ns + v].is_finite() && !self.blocked_cars(a, b, shifts, 0);
        }
        debug_assert!(u < n && v < n);
        !self.blocked(a, b, shifts, ignore)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hrta::geom::v2;

    fn area() -> (Vec2, Vec2) {
        (v2(-10., -10.), v2(10., 10.))
    }

    #[test]
    fn straight_line_when_free() {
        let g = NavGraph::new(&[], &[], 0.3, area());
        let mut sc = NavScratch::default();
        let mut out = Vec::new();
        assert_eq!(
            g.plan(v2(0., 0.), v2(5., 0.), &[], &mut sc, &mut out),
            PlanOutcome::Direct
        );
        assert!(out.is_empty());
    }

    #[test]
    fn goes_around_a_box_by_its_grown_corners() {
        let boxy = ConvexPolygon::rect(v2(0., 0.), v2(1., 1.));
        let g = NavGraph::new(&[boxy], &[], 0.5, area());
        let mut sc = NavScratch::default();
        let mut out = Vec::new();
        let r = g.plan(v2(-3., 0.2), v2(3., 0.2), &[], &mut sc, &mut out);
        assert_eq!(r, PlanOutcome::Path);
        assert_eq!(out.len(), 2);
        assert!(out.iter().all(|w| (w.local.y.abs() - 1.5).abs() < 1e-9));
    }

    #[test]
    fn car_corners_move_with_the_car() {
        let car = ConvexPolygon::rect(v2(0., 0.), v2(1., 1.));
        let g = NavGraph::new(&[], &[car], 0.5, area());
        let mut sc = NavScratch::default();
        let mut out = Vec::new();
        // At shift 0 the car sits between start and goal; moved away it does not.
        assert_eq!(
            g.plan(v2(-3., 0.), v2(3., 0.), &[v2(0., 0.)], &mut sc, &mut out),
            PlanOutcome::Path
        );
        assert!(matches!(out[0].frame, Frame::Car(0)));
        assert_eq!(
            g.plan(v2(-3., 0.), v2(3., 0.), &[v2(0., 5.)], &mut sc, &mut out),
            PlanOutcome::Direct
        );
    }
}
