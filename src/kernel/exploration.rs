//! Exploration policies: how the decider picks among mutually indifferent candidates
//! (Soar's `decide indifferent-selection`).

use rand::RngExt;
use rand::rngs::ChaCha8Rng;

/// A policy.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Policy {
    /// The first candidate (deterministic).
    First,
    /// The last candidate (deterministic).
    Last,
    /// Probability proportional to numeric value (uniform when none is positive).
    Softmax,
    /// With probability epsilon uniform, otherwise the highest value (ties broken uniformly).
    EpsilonGreedy,
    /// Probability proportional to exp(value / temperature).
    Boltzmann,
    /// Uniform.
    RandomUniform,
}

impl Policy {
    /// The name as the `indifferent-selection` flag spells it.
    pub fn name(self) -> &'static str {
        match self {
            Policy::First => "first",
            Policy::Last => "last",
            Policy::Softmax => "softmax",
            Policy::EpsilonGreedy => "epsilon-greedy",
            Policy::Boltzmann => "boltzmann",
            Policy::RandomUniform => "random-uniform",
        }
    }
}

/// How numeric-indifferent values of one candidate combine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum NumericMode {
    /// Summed (Soar's default).
    Sum,
    /// Averaged.
    Avg,
}

/// Exploration settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exploration {
    /// The policy.
    pub policy: Policy,
    /// For epsilon-greedy.
    pub epsilon: f64,
    /// For Boltzmann.
    pub temperature: f64,
    /// Sum or average.
    pub mode: NumericMode,
}

impl Default for Exploration {
    /// Soar 9.6's defaults: epsilon-greedy, epsilon 0.1, temperature 25, sum.
    fn default() -> Self {
        Exploration {
            policy: Policy::EpsilonGreedy,
            epsilon: 0.1,
            temperature: 25.0,
            mode: NumericMode::Sum,
        }
    }
}

/// Pick the index of one candidate given their numeric values (0 where they have none).
pub fn choose(ex: &Exploration, values: &[f64], rng: &mut ChaCha8Rng) -> usize {
    let n = values.len();
    debug_assert!(n > 0);
    let uniform = |rng: &mut ChaCha8Rng| rng.random_range(0..n);
    // The highest value; Soar picks uniformly among candidates tied for it.
    let greedy = |rng: &mut ChaCha8Rng| {
        let top = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
        let tied: Vec<usize> = (0..n).filter(|i| values[*i] == top).collect();
        if tied.len() == 1 {
            tied[0]
        } else {
            tied[rng.random_range(0..tied.len())]
        }
    };
    match ex.policy {
        Policy::First => 0,
        Policy::Last => n - 1,
        Policy::RandomUniform => uniform(rng),
        Policy::EpsilonGreedy => {
            if rng.random::<f64>() < ex.epsilon {
                uniform(rng)
            } else {
                greedy(rng)
            }
        }
        Policy::Softmax => {
            let total: f64 = values.iter().filter(|v| **v > 0.0).sum();
            if total <= 0.0 {
                return uniform(rng);
            }
            weighted(values.iter().map(|v| v.max(0.0)), total, rng)
        }
        Policy::Boltzmann => {
            let t = if ex.temperature > 0.0 {
                ex.temperature
            } else {
                1.0
            };
            let max = values.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let w: Vec<f64> = values.iter().map(|v| ((v - max) / t).exp()).collect();
            let total: f64 = w.iter().sum();
            weighted(w.into_iter(), total, rng)
        }
    }
}

fn weighted(w: impl Iterator<Item = f64>, total: f64, rng: &mut ChaCha8Rng) -> usize {
    let mut x = rng.random::<f64>() * total;
    let mut last = 0;
    for (i, wi) in w.enumerate() {
        last = i;
        if x < wi {
            return i;
        }
        x -= wi;
    }
    last
}
