//! Pictures of a simulated cycle: an SVG of the layout with containers, car, agents' paths
//! and waypoints (paper 2's Fig. 3), and a self-contained HTML page animating the cycle.

mod html;
mod svg;

pub use html::html;
pub use svg::svg;

use super::geom::Vec2;
use super::report::Report;
use super::sim::Phase;
use super::workplace::{AgentKind, Workplace};

/// Pixels per metre.
const SCALE: f64 = 100.0;
/// Margin around the area, in metres.
const MARGIN: f64 = 0.4;

/// Maps floor coordinates (y up) to picture coordinates (y down).
#[derive(Debug, Clone, Copy)]
struct View {
    min: Vec2,
    max: Vec2,
}

impl View {
    fn new(wp: &Workplace) -> Self {
        Self {
            min: wp.area.0 - Vec2::new(MARGIN, MARGIN),
            max: wp.area.1 + Vec2::new(MARGIN, MARGIN),
        }
    }
    fn width(&self) -> f64 {
        (self.max.x - self.min.x) * SCALE
    }
    fn height(&self) -> f64 {
        (self.max.y - self.min.y) * SCALE
    }
    fn x(&self, x: f64) -> f64 {
        (x - self.min.x) * SCALE
    }
    fn y(&self, y: f64) -> f64 {
        (self.max.y - y) * SCALE
    }
    fn pt(&self, p: Vec2) -> String {
        format!("{:.1},{:.1}", self.x(p.x), self.y(p.y))
    }
    fn points(&self, pts: &[Vec2]) -> String {
        pts.iter()
            .map(|p| self.pt(*p))
            .collect::<Vec<_>>()
            .join(" ")
    }
}

/// The colour of an agent (workers blue, robots green, as in paper 2's Fig. 3).
fn colour(kind: AgentKind, index: usize) -> &'static str {
    const BLUES: [&str; 3] = ["#1f5fbf", "#5a8fe0", "#173f7a"];
    const GREENS: [&str; 3] = ["#1d9a3c", "#6cc04a", "#0f5e24"];
    match kind {
        AgentKind::Worker => BLUES[index % 3],
        AgentKind::Robot => GREENS[index % 3],
    }
}

/// What an agent is doing, as a short label.
fn doing_label(wp: &Workplace, (phase, task, skill): (Phase, usize, usize)) -> String {
    let skill_name = || {
        wp.tasks
            .get(task)
            .and_then(|t| t.skills.get(skill))
            .map_or(String::new(), |s| s.name.clone())
    };
    match phase {
        Phase::NextTask | Phase::StartSkill => format!("task {}", task.wrapping_add(1)),
        Phase::WaitPrecedence => format!("waits before task {}", task + 1),
        Phase::WaitResource => format!("task {}: waits for {}", task + 1, skill_name()),
        Phase::Approach => format!("task {}: to {}", task + 1, skill_name()),
        Phase::Execute => format!("task {}: {}", task + 1, skill_name()),
        Phase::Returning => "back to initial position".into(),
        Phase::Done => "done".into(),
        Phase::Stranded => format!("task {}: stopped, its destination left the area", task + 1),
    }
}

/// Escape text for XML.
pub(crate) fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The x of the car's front (largest x of its outline) at time `t`.
fn car_front(wp: &Workplace, k: usize, t: f64) -> f64 {
    let car = &wp.cars[k];
    let shift = car.origin + wp.line_velocity() * t;
    car.outline
        .points()
        .iter()
        .map(|p| p.x + shift.x)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Shared by both pictures: the report's end time.
fn end_time(report: &Report) -> f64 {
    report.outcome.total_time_s.max(
        report.cycle_time_s.min(
            report
                .trace
                .samples
                .last()
                .map_or(report.cycle_time_s, |s| s.t),
        ),
    )
}
