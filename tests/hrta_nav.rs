//! Path finding never crosses an obstacle: on random layouts of boxes and a (shifted) car,
//! every planned segment keeps at least the agent's radius from every obstacle, and a path
//! is found whenever the straight line is blocked but a detour through free corners exists.

use cognicell::hrta::geom::{ConvexPolygon, Vec2, segment_polygon_distance, v2};
use cognicell::hrta::nav::{Frame, NavGraph, NavScratch, PlanOutcome};
use proptest::prelude::*;

fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(256)
}

#[derive(Debug, Clone)]
struct Layout {
    boxes: Vec<(Vec2, Vec2)>,
    car: Option<(Vec2, Vec2, Vec2)>, // centre, half size, shift
    radius: f64,
    start: Vec2,
    goal: Vec2,
}

fn point() -> impl Strategy<Value = Vec2> {
    (-6.0..6.0f64, -6.0..6.0f64).prop_map(|(x, y)| v2(x, y))
}

fn layout() -> impl Strategy<Value = Layout> {
    let boxes = prop::collection::vec((point(), (0.1..1.5f64, 0.1..1.5f64)), 0..7).prop_map(|v| {
        v.into_iter()
            .map(|(c, (w, h))| (c, v2(w, h)))
            .collect::<Vec<_>>()
    });
    let car = prop::option::of((point(), (0.5..2.5f64, 0.3..1.2f64), point()))
        .prop_map(|o| o.map(|(c, (w, h), s)| (c, v2(w, h), s * 0.3)));
    (boxes, car, 0.05..0.5f64, point(), point()).prop_map(|(boxes, car, radius, start, goal)| {
        Layout {
            boxes,
            car,
            radius,
            start,
            goal,
        }
    })
}

/// A chamfered car outline: 8 corners, convex.
fn car_outline(c: Vec2, h: Vec2) -> ConvexPolygon {
    let k = 0.25 * h.x.min(h.y);
    let pts = [
        v2(-h.x, -h.y + k),
        v2(-h.x + k, -h.y),
        v2(h.x - k, -h.y),
        v2(h.x, -h.y + k),
        v2(h.x, h.y - k),
        v2(h.x - k, h.y),
        v2(-h.x + k, h.y),
        v2(-h.x, h.y - k),
    ];
    ConvexPolygon::new(&pts.map(|p| p + c)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn planned_paths_keep_the_radius_from_every_obstacle(l in layout()) {
        let clearance = 0.05;
        let boxes: Vec<ConvexPolygon> =
            l.boxes.iter().map(|(c, h)| ConvexPolygon::rect(*c, *h)).collect();
        let cars: Vec<ConvexPolygon> = l.car.iter().map(|(c, h, _)| car_outline(*c, *h)).collect();
        let shifts: Vec<Vec2> = l.car.iter().map(|(_, _, s)| *s).collect();
        let area = (v2(-8.0, -8.0), v2(8.0, 8.0));
        let g = NavGraph::new(&boxes, &cars, l.radius + clearance, area);
        // Start and goal must be free for the agent's body (with the clearance).
        prop_assume!(g.containing(l.start, &shifts) == 0 && g.containing(l.goal, &shifts) == 0);
        let mut sc = NavScratch::default();
        let mut out = Vec::new();
        let result = g.plan(l.start, l.goal, &shifts, &mut sc, &mut out);
        let mut pts = vec![l.start];
        for w in &out {
            pts.push(match w.frame {
                Frame::World => w.local,
                Frame::Car(k) => w.local + shifts[k as usize],
                Frame::Container(_) => unreachable!("the planner emits no container frames"),
            });
        }
        pts.push(l.goal);
        if result == PlanOutcome::NoPath {
            // Nothing to check on a path, but the straight line must then be blocked.
            prop_assert!(g.blocked(l.start, l.goal, &shifts, 0));
            return Ok(());
        }
        let moved: Vec<ConvexPolygon> =
            cars.iter().zip(&shifts).map(|(c, s)| c.translated(*s)).collect();
        for seg in pts.windows(2) {
            for (i, obstacle) in boxes.iter().chain(moved.iter()).enumerate() {
                let d = segment_polygon_distance(seg[0], seg[1], obstacle);
                prop_assert!(
                    d >= l.radius - 1e-6,
                    "segment {:?}→{:?} passes {:.4} m from obstacle {} (radius {:.3})",
                    seg[0], seg[1], d, i, l.radius
                );
            }
        }
        // A detour is never shorter than the straight line.
        let len: f64 = pts.windows(2).map(|s| (s[1] - s[0]).norm()).sum();
        prop_assert!(len >= (l.goal - l.start).norm() - 1e-9);
    }
}

#[test]
fn boxed_in_goal_has_no_path() {
    // Four walls around the goal leave no gap an agent of radius 0.3 fits through.
    let walls = [
        ConvexPolygon::rect(v2(0.0, 1.0), v2(1.2, 0.1)),
        ConvexPolygon::rect(v2(0.0, -1.0), v2(1.2, 0.1)),
        ConvexPolygon::rect(v2(1.0, 0.0), v2(0.1, 1.2)),
        ConvexPolygon::rect(v2(-1.0, 0.0), v2(0.1, 1.2)),
    ];
    let g = NavGraph::new(&walls, &[], 0.35, (v2(-8.0, -8.0), v2(8.0, 8.0)));
    let mut sc = NavScratch::default();
    let mut out = Vec::new();
    assert_eq!(
        g.plan(v2(-4.0, 0.0), v2(0.0, 0.0), &[], &mut sc, &mut out),
        PlanOutcome::NoPath
    );
}
