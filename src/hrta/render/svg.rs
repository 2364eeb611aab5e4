//! The static picture (paper 2's Fig. 3): area, line direction, cycle start and end, cars at
//! the start (solid) and at the end (dashed), obstacles and containers, mounting locations,
//! every agent's walked path, its planned waypoints and its body with reaction distance.

use super::{View, car_front, colour, end_time, esc};
use crate::hrta::geom::{ConvexPolygon, Vec2};
use crate::hrta::report::Report;
use crate::hrta::workplace::Workplace;
use std::fmt::Write as _;

/// The layout with the agents' paths and waypoints, as an SVG document.
pub fn svg(wp: &Workplace, report: &Report) -> String {
    let v = View::new(wp);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="12">"#,
        w = v.width(),
        h = v.height() + 40.0
    );
    let _ = writeln!(s, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="8" y="{:.0}" font-size="14">{} — total {:.2} s, fitness {:.3}</text>"#,
        v.height() + 25.0,
        esc(&report.workplace),
        report.outcome.total_time_s,
        report.fitness.value
    );
    layout(&mut s, wp, &v, end_time(report));
    paths(&mut s, wp, report, &v);
    let _ = writeln!(s, "</svg>");
    s
}

/// Area, cycle lines, cars, obstacles, containers and mounts (shared with the HTML page).
pub(super) fn layout(s: &mut String, wp: &Workplace, v: &View, t_end: f64) {
    let (lo, hi) = wp.area;
    let _ = writeln!(
        s,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#fafafa" stroke="#999"/>"##,
        v.x(lo.x),
        v.y(hi.y),
        v.x(hi.x) - v.x(lo.x),
        v.y(lo.y) - v.y(hi.y)
    );
    for k in 0..wp.cars.len() {
        for t in [0.0, wp.cycle_time_s] {
            let x = v.x(car_front(wp, k, t));
            let _ = writeln!(
                s,
                r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444" stroke-dasharray="8 5"/>"##,
                v.y(hi.y),
                v.y(lo.y)
            );
        }
    }
    let arrow_at = Vec2::new(lo.x + 0.3, hi.y - 0.25);
    let tip = arrow_at + wp.line_direction * 0.8;
    let _ = writeln!(
        s,
        r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#444" stroke-width="2"/><circle cx="{:.1}" cy="{:.1}" r="4" fill="#444"/><text x="{:.1}" y="{:.1}">line {:.2} m/s</text>"##,
        v.x(arrow_at.x),
        v.y(arrow_at.y),
        v.x(tip.x),
        v.y(tip.y),
        v.x(tip.x),
        v.y(tip.y),
        v.x(tip.x) + 8.0,
        v.y(tip.y) + 4.0,
        wp.line_speed
    );
    for (k, car) in wp.cars.iter().enumerate() {
        let at_end = car
            .outline
            .translated(car.origin + wp.line_velocity() * t_end);
        poly(s, v, &at_end, "none", "#777", "6 4");
        let start = car.outline.translated(car.origin);
        poly(s, v, &start, "#2b2b2b22", "#111", "");
        let c = start.centre();
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#111">{}</text>"##,
            v.x(c.x),
            v.y(c.y),
            esc(&wp.cars[k].id)
        );
    }
    for o in &wp.obstacles {
        poly(s, v, &o.shape, "#555", "#333", "");
    }
    for c in &wp.containers {
        let Some(half) = c.half else { continue };
        let r = ConvexPolygon::rect(c.center, half);
        let dash = if c.movable { "4 3" } else { "" };
        poly(s, v, &r, "#c8c8c8", "#777", dash);
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-size="10">{}</text>"##,
            v.x(c.center.x),
            v.y(c.center.y) + 4.0,
            esc(&c.id)
        );
    }
    for m in &wp.mounts {
        let p = wp.cars[m.car].origin + m.at;
        let (x, y) = (v.x(p.x), v.y(p.y));
        let _ = writeln!(
            s,
            r##"<path d="M{:.1},{:.1} l8,8 M{:.1},{:.1} l-8,8" stroke="#b03030" stroke-width="2"/><text x="{:.1}" y="{:.1}" font-size="10" fill="#b03030">{}</text>"##,
            x - 4.0,
            y - 4.0,
            x + 4.0,
            y - 4.0,
            x + 6.0,
            y - 6.0,
            esc(&m.id)
        );
    }
}

fn poly(s: &mut String, v: &View, p: &ConvexPolygon, fill: &str, stroke: &str, dash: &str) {
    let _ = writeln!(
        s,
        r#"<polygon points="{}" fill="{fill}" stroke="{stroke}" stroke-dasharray="{dash}"/>"#,
        v.points(p.points())
    );
}

fn paths(s: &mut String, wp: &Workplace, report: &Report, v: &View) {
    for (a, agent) in wp.agents.iter().enumerate() {
        let col = colour(agent.kind, a);
        let pts: Vec<Vec2> = report.trace.samples.iter().map(|x| x.agents[a]).collect();
        let _ = writeln!(
            s,
            r#"<polyline points="{}" fill="none" stroke="{col}" stroke-width="2" stroke-opacity="0.8"/>"#,
            v.points(&pts)
        );
        for plan in report.trace.plans.iter().filter(|p| p.agent == a) {
            for w in &plan.waypoints {
                let _ = writeln!(
                    s,
                    r#"<rect x="{:.1}" y="{:.1}" width="6" height="6" fill="{col}"/>"#,
                    v.x(w.x) - 3.0,
                    v.y(w.y) - 3.0
                );
            }
            let _ = writeln!(
                s,
                r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="none" stroke="{col}"/>"#,
                v.x(plan.goal.x),
                v.y(plan.goal.y)
            );
        }
        let p = agent.start;
        let _ = writeln!(
            s,
            r#"<circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="{col}" fill-opacity="0.6"/><circle cx="{:.1}" cy="{:.1}" r="{:.1}" fill="none" stroke="{col}" stroke-dasharray="4 3"/><text x="{:.1}" y="{:.1}" fill="{col}">{}</text>"#,
            v.x(p.x),
            v.y(p.y),
            agent.radius_m * super::SCALE,
            v.x(p.x),
            v.y(p.y),
            (agent.radius_m + agent.reaction_m) * super::SCALE,
            v.x(p.x) + 6.0,
            v.y(p.y) - (agent.radius_m * super::SCALE) - 4.0,
            esc(&agent.id)
        );
    }
}
