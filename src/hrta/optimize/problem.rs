//! The search space of the task allocation: a distribution (which agent does each task;
//! paper 2's binary vector D for one worker and one robot) and, per agent, an index into the
//! precedence-feasible orders of its tasks (paper 2's sequence chromosome S).

use super::sequences::{SequenceSpace, precedence_closure};
use crate::hrta::allocation::Allocation;
use crate::hrta::error::HrtaError;
use crate::hrta::workplace::Workplace;

/// Agent index per task (0-based, workplace order).
pub type Distribution = Vec<u8>;

/// The allocation problem of one workplace.
#[derive(Debug, Clone)]
pub struct Problem<'w> {
    /// The workplace.
    pub wp: &'w Workplace,
    /// Transitive precedence: tasks that must come before each task.
    pub closure: Vec<u64>,
}

impl<'w> Problem<'w> {
    /// The problem of `wp`; refuses workplaces the optimizer cannot enumerate.
    pub fn new(wp: &'w Workplace) -> Result<Self, HrtaError> {
        if wp.agents.len() > u8::MAX as usize {
            return Err(HrtaError::Usage("at most 255 agents".into()));
        }
        Ok(Self {
            wp,
            closure: precedence_closure(wp),
        })
    }

    /// Number of tasks.
    pub fn tasks(&self) -> usize {
        self.wp.tasks.len()
    }

    /// Number of agents.
    pub fn agents(&self) -> usize {
        self.wp.agents.len()
    }

    /// Why a distribution gives an agent a task it cannot do, if it does.
    pub fn incapable(&self, d: &Distribution) -> Option<String> {
        d.iter().enumerate().find_map(|(t, &a)| {
            let agent = &self.wp.agents[a as usize];
            (!self.wp.can_do(agent.kind, t)).then(|| {
                format!(
                    "task {} ({}) cannot be done by {} `{}`",
                    t + 1,
                    self.wp.tasks[t].name,
                    agent.kind.name(),
                    agent.id
                )
            })
        })
    }

    /// The feasible orders of each agent's share.
    pub fn spaces(&self, d: &Distribution) -> Result<Vec<SequenceSpace>, HrtaError> {
        (0..self.agents())
            .map(|a| {
                let mine: Vec<usize> = (0..self.tasks()).filter(|&t| d[t] as usize == a).collect();
                SequenceSpace::new(&mine, &self.closure)
            })
            .collect()
    }

    /// The allocation of sequence indices `idx` (one per agent) in `spaces`.
    pub fn allocation(&self, spaces: &[SequenceSpace], idx: &[u64]) -> Allocation {
        let sequences = spaces
            .iter()
            .zip(idx)
            .map(|(s, &i)| {
                let mut v = Vec::with_capacity(s.tasks().len());
                s.unrank(i, &mut v);
                v
            })
            .collect();
        Allocation { sequences }
    }

    /// The distribution of an allocation.
    pub fn distribution_of(&self, alloc: &Allocation) -> Distribution {
        let mut d = vec![0u8; self.tasks()];
        for (a, seq) in alloc.sequences.iter().enumerate() {
            for &t in seq {
                d[t] = a as u8;
            }
        }
        d
    }

    /// A distribution for display: paper 2's binary vector (1 = worker) when there is one
    /// worker and one robot, else the agent id per task.
    pub fn distribution_text(&self, d: &Distribution) -> String {
        use crate::hrta::workplace::AgentKind;
        let agents = &self.wp.agents;
        let classic = agents.len() == 2 && agents[0].kind != agents[1].kind;
        let cells: Vec<&str> = d
            .iter()
            .map(|&a| {
                let g = &agents[a as usize];
                match (classic, g.kind) {
                    (true, AgentKind::Worker) => "1",
                    (true, AgentKind::Robot) => "0",
                    (false, _) => g.id.as_str(),
                }
            })
            .collect();
        let label = if classic {
            "distribution (1 = worker)"
        } else {
            "agent per task"
        };
        format!("{label}: [{}]", cells.join(" "))
    }
}

/// n! as a wide integer (scenario counts).
pub fn factorial(n: usize) -> u128 {
    (1..=n as u128).product()
}
