//! The Pareto view of evaluated allocations: which finished allocations no other beats on
//! all of total time, walking distance and the workers' ergonomic load, and an SVG scatter
//! of time against walking with the load as colour and the front marked.

use super::evaluate::Evaluation;
use crate::hrta::sim::EndReason;
use std::fmt::Write as _;

fn objectives(e: &Evaluation) -> [f64; 3] {
    [e.total_time_s, e.walking_m, e.ergo]
}

fn dominates(a: &[f64; 3], b: &[f64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| x <= y) && a.iter().zip(b).any(|(x, y)| x < y)
}

/// Indices of the non-dominated evaluations among those that finished, in input order
/// (equal objective vectors are all kept).
pub fn front(evals: &[Evaluation]) -> Vec<usize> {
    let done: Vec<usize> = (0..evals.len())
        .filter(|&i| evals[i].end == Some(EndReason::Finished))
        .collect();
    done.iter()
        .copied()
        .filter(|&i| {
            let oi = objectives(&evals[i]);
            !done.iter().any(|&j| dominates(&objectives(&evals[j]), &oi))
        })
        .collect()
}

/// Scatter of total time (x) against walking (y), coloured by ergonomic load; the front is
/// ringed and the best fitness starred.
pub fn svg(evals: &[Evaluation], front: &[usize], best: Option<usize>, title: &str) -> String {
    let pts: Vec<usize> = (0..evals.len())
        .filter(|&i| evals[i].end == Some(EndReason::Finished))
        .collect();
    let (w, h, m) = (720.0, 480.0, 60.0);
    let range = |f: &dyn Fn(&Evaluation) -> f64| {
        let lo = pts
            .iter()
            .map(|&i| f(&evals[i]))
            .fold(f64::INFINITY, f64::min);
        let hi = pts
            .iter()
            .map(|&i| f(&evals[i]))
            .fold(f64::NEG_INFINITY, f64::max);
        if lo.is_finite() && hi > lo {
            (lo, hi)
        } else {
            (lo.min(0.0), lo.max(0.0) + 1.0)
        }
    };
    let (t0, t1) = range(&|e| e.total_time_s);
    let (s0, s1) = range(&|e| e.walking_m);
    let (e0, e1) = range(&|e| e.ergo);
    let x = |t: f64| m + (t - t0) / (t1 - t0) * (w - 2.0 * m);
    let y = |s: f64| h - m - (s - s0) / (s1 - s0) * (h - 2.0 * m);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{m}" y="24" font-size="14">{}</text>"#,
        crate::hrta::render::esc(title)
    );
    let _ = writeln!(
        out,
        r##"<line x1="{m}" y1="{b}" x2="{r}" y2="{b}" stroke="#333"/><line x1="{m}" y1="{m}" x2="{m}" y2="{b}" stroke="#333"/>"##,
        b = h - m,
        r = w - m
    );
    let _ = writeln!(
        out,
        r#"<text x="{:.0}" y="{:.0}" text-anchor="middle">total time (s): {t0:.1} … {t1:.1}</text><text x="16" y="{:.0}" transform="rotate(-90 16 {:.0})" text-anchor="middle">walking, all agents (m): {s0:.1} … {s1:.1}</text>"#,
        w / 2.0,
        h - 20.0,
        h / 2.0,
        h / 2.0
    );
    for &i in &pts {
        let e = &evals[i];
        let k = if e1 > e0 {
            (e.ergo - e0) / (e1 - e0)
        } else {
            0.0
        };
        let col = format!(
            "rgb({:.0},{:.0},{:.0})",
            40.0 + 200.0 * k,
            120.0,
            220.0 - 180.0 * k
        );
        let _ = writeln!(
            out,
            r#"<circle cx="{:.1}" cy="{:.1}" r="3" fill="{col}" fill-opacity="0.7"/>"#,
            x(e.total_time_s),
            y(e.walking_m)
        );
    }
    for &i in front {
        let e = &evals[i];
        let _ = writeln!(
            out,
            r##"<circle cx="{:.1}" cy="{:.1}" r="6" fill="none" stroke="#000"/>"##,
            x(e.total_time_s),
            y(e.walking_m)
        );
    }
    if let Some(b) = best.filter(|&b| evals[b].end == Some(EndReason::Finished)) {
        let e = &evals[b];
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" font-size="18" text-anchor="middle" fill="#c00">★</text>"##,
            x(e.total_time_s),
            y(e.walking_m) + 6.0
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.0}" y="44" text-anchor="end">colour: workers' ergonomic load {e0:.1} (blue) … {e1:.1} (red); rings: Pareto front; ★ best fitness</text>"#,
        w - m
    );
    let _ = writeln!(out, "</svg>");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hrta::allocation::Allocation;
    use crate::hrta::fitness::Fitness;

    fn e(t: f64, s: f64, g: f64) -> Evaluation {
        Evaluation {
            allocation: Allocation { sequences: vec![] },
            fitness: Fitness::INFEASIBLE,
            infeasible: None,
            total_time_s: t,
            walking_m: s,
            ergo: g,
            agents: vec![],
            end: Some(EndReason::Finished),
        }
    }

    #[test]
    fn front_keeps_only_the_undominated() {
        let v = vec![
            e(40.0, 10.0, 5.0),
            e(50.0, 8.0, 5.0),
            e(50.0, 10.0, 6.0),
            e(40.0, 10.0, 5.0),
        ];
        assert_eq!(front(&v), vec![0, 1, 3]);
    }
}
