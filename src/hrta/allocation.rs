//! A task allocation: for each agent, the tasks it does in order. Checked before simulating:
//! every task exactly once, only to agents that can do it, and in an order that neither
//! breaks the precedence within an agent nor deadlocks across agents.

use super::error::HrtaError;
use super::workplace::Workplace;
use serde::Serialize;

/// For each agent (same order as [`Workplace::agents`]), its tasks in order (0-based).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Allocation {
    /// `sequences[a]` = tasks of agent `a`, in the order it does them.
    pub sequences: Vec<Vec<usize>>,
}

impl Allocation {
    /// Everything to one agent, in task order (the validated workplace's worker-alone case).
    pub fn all_to(wp: &Workplace, agent: usize) -> Self {
        let mut sequences = vec![Vec::new(); wp.agents.len()];
        sequences[agent] = (0..wp.tasks.len()).collect();
        Self { sequences }
    }

    /// Parse a comma-separated list of 1-based task numbers (`"1,3,6"`; empty = none).
    pub fn parse_list(text: &str, n_tasks: usize) -> Result<Vec<usize>, HrtaError> {
        let mut out = Vec::new();
        for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let n: usize = part.parse().map_err(|_| {
                HrtaError::Usage(format!(
                    "`{part}` is not a task number (expected e.g. 1,3,6)"
                ))
            })?;
            if n == 0 || n > n_tasks {
                return Err(HrtaError::Usage(format!(
                    "task {n} does not exist (the workplace has tasks 1..{n_tasks})"
                )));
            }
            out.push(n - 1);
        }
        Ok(out)
    }

    /// The agent that does `task`, if any.
    pub fn agent_of(&self, task: usize) -> Option<usize> {
        self.sequences.iter().position(|s| s.contains(&task))
    }

    /// 1-based task numbers of agent `a`, for display.
    pub fn numbers(&self, a: usize) -> Vec<usize> {
        self.sequences[a].iter().map(|t| t + 1).collect()
    }

    /// Check the allocation against the workplace; `Err` says why it is refused.
    pub fn check(&self, wp: &Workplace) -> Result<(), HrtaError> {
        let refuse = |reason: String| Err(HrtaError::Allocation { reason });
        if self.sequences.len() != wp.agents.len() {
            return refuse(format!(
                "{} sequences for {} agents",
                self.sequences.len(),
                wp.agents.len()
            ));
        }
        let mut owner: Vec<Option<usize>> = vec![None; wp.tasks.len()];
        for (a, seq) in self.sequences.iter().enumerate() {
            for &t in seq {
                if t >= wp.tasks.len() {
                    return refuse(format!("task {} does not exist", t + 1));
                }
                if let Some(b) = owner[t] {
                    return refuse(format!(
                        "task {} is given to `{}` and to `{}`",
                        t + 1,
                        wp.agents[b].id,
                        wp.agents[a].id
                    ));
                }
                owner[t] = Some(a);
                if !wp.can_do(wp.agents[a].kind, t) {
                    return refuse(format!(
                        "task {} ({}) cannot be done by {} `{}`",
                        t + 1,
                        wp.tasks[t].name,
                        wp.agents[a].kind.name(),
                        wp.agents[a].id
                    ));
                }
            }
        }
        if let Some(t) = owner.iter().position(Option::is_none) {
            return refuse(format!(
                "task {} ({}) is given to nobody",
                t + 1,
                wp.tasks[t].name
            ));
        }
        self.check_order(wp)
    }

    /// Precedence within an agent, then deadlocks across agents (a cycle in the union of
    /// precedence and sequence order).
    fn check_order(&self, wp: &Workplace) -> Result<(), HrtaError> {
        for (a, seq) in self.sequences.iter().enumerate() {
            for (i, &t) in seq.iter().enumerate() {
                for &p in &wp.tasks[t].after {
                    if seq[i + 1..].contains(&p) {
                        return Err(HrtaError::Allocation {
                            reason: format!(
                                "`{}` does task {} before task {}, but task {} must come after task {}",
                                wp.agents[a].id,
                                t + 1,
                                p + 1,
                                t + 1,
                                p + 1
                            ),
                        });
                    }
                }
            }
        }
        match self.order_cycle(wp) {
            None => Ok(()),
            Some(cycle) => Err(HrtaError::Allocation {
                reason: format!("the order deadlocks: {}", self.describe_cycle(wp, &cycle)),
            }),
        }
    }

    /// Successors in the union graph, with whether the edge is a precedence edge.
    fn edges(&self, wp: &Workplace) -> Vec<Vec<(usize, bool)>> {
        let mut succ = vec![Vec::new(); wp.tasks.len()];
        for (t, task) in wp.tasks.iter().enumerate() {
            for &p in &task.after {
                succ[p].push((t, true));
            }
        }
        for seq in &self.sequences {
            for w in seq.windows(2) {
                succ[w[0]].push((w[1], false));
            }
        }
        succ
    }

    /// A cycle of tasks in the union graph, if there is one.
    pub fn order_cycle(&self, wp: &Workplace) -> Option<Vec<usize>> {
        let succ = self.edges(wp);
        let n = succ.len();
        let mut state = vec![0u8; n]; // 0 new, 1 on stack, 2 done
        let mut stack: Vec<usize> = Vec::new();
        fn dfs(
            u: usize,
            succ: &[Vec<(usize, bool)>],
            state: &mut [u8],
            stack: &mut Vec<usize>,
        ) -> Option<Vec<usize>> {
            state[u] = 1;
            stack.push(u);
            for &(v, _) in &succ[u] {
                if state[v] == 1 {
                    let from = stack.iter().position(|&x| x == v).unwrap_or(0);
                    return Some(stack[from..].to_vec());
                }
                if state[v] == 0
                    && let Some(c) = dfs(v, succ, state, stack)
                {
                    return Some(c);
                }
            }
            stack.pop();
            state[u] = 2;
            None
        }
        (0..n).find_map(|u| {
            if state[u] == 0 {
                dfs(u, &succ, &mut state, &mut stack)
            } else {
                None
            }
        })
    }

    fn describe_cycle(&self, wp: &Workplace, cycle: &[usize]) -> String {
        let succ = self.edges(wp);
        let mut parts = Vec::new();
        for i in 0..cycle.len() {
            let (u, v) = (cycle[i], cycle[(i + 1) % cycle.len()]);
            let prec = succ[u].iter().any(|&(w, p)| w == v && p);
            let who = |t: usize| {
                self.agent_of(t)
                    .map_or("nobody".to_string(), |a| wp.agents[a].id.clone())
            };
            if prec {
                parts.push(format!(
                    "task {} ({}) waits for task {} ({})",
                    v + 1,
                    who(v),
                    u + 1,
                    who(u)
                ));
            } else {
                parts.push(format!(
                    "`{}` does task {} before task {}",
                    who(u),
                    u + 1,
                    v + 1
                ));
            }
        }
        parts.join(", ")
    }
}
