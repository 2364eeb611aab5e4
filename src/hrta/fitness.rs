//! The fitness of SPEC §5 (paper 2's Eq. 3–6): `f = w_p·p_n + w_t·t_n + w_s·s_n` with
//! `p_n` = skills completed within the cycle / all skills, `t_n = t_c / (t_c + Δt)` with
//! `t_c` half the cycle time and `Δt` the spread of the agents' finishing times (|t_w − t_r|
//! for one worker and one robot), and `s_n = s_c / (s_c + Σ s_i)` with `s_c` the distance the
//! line moves in one cycle and `s_i` each agent's walking distance.

use super::sim::Outcome;
use super::workplace::{Weights, Workplace};
use serde::Serialize;

/// A fitness value with its three normalised terms.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Fitness {
    /// The weighted sum.
    pub value: f64,
    /// Task progress p_n.
    pub progress: f64,
    /// Waiting term t_n.
    pub waiting: f64,
    /// Distance term s_n.
    pub distance: f64,
}

impl Fitness {
    /// The score of an allocation that cannot be run (paper 2: zero).
    pub const INFEASIBLE: Fitness = Fitness {
        value: 0.0,
        progress: 0.0,
        waiting: 0.0,
        distance: 0.0,
    };
}

/// Score a run of `wp` with `weights`.
pub fn fitness(wp: &Workplace, out: &Outcome, weights: &Weights) -> Fitness {
    let progress = if out.skills_total == 0 {
        1.0
    } else {
        out.skills_in_cycle as f64 / out.skills_total as f64
    };
    let t_c = wp.cycle_time_s / 2.0;
    let (lo, hi) = out
        .agents
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), a| {
            (lo.min(a.time_s), hi.max(a.time_s))
        });
    let spread = if out.agents.is_empty() { 0.0 } else { hi - lo };
    let waiting = t_c / (t_c + spread);
    let walked: f64 = out.agents.iter().map(|a| a.walking_m).sum();
    // With the line stopped there is no cycle length; one metre keeps the term meaningful.
    let s_c = if wp.cycle_length_m() > 0.0 {
        wp.cycle_length_m()
    } else {
        1.0
    };
    let distance = s_c / (s_c + walked);
    Fitness {
        value: weights.progress * progress
            + weights.waiting * waiting
            + weights.distance * distance,
        progress,
        waiting,
        distance,
    }
}
