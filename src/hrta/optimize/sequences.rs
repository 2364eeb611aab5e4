//! The precedence-feasible orders of one agent's tasks, numbered 0.. without listing them:
//! paper 2's Table 3 ("generation of all possible task sequences") as a ranking of the linear
//! extensions of the precedence order restricted to the agent's tasks. Counting is a dynamic
//! programme over subsets of the remaining tasks; [`SequenceSpace::unrank`] turns an index
//! (the sequence chromosome's gene) into the order, in lexicographic order of task numbers.

use crate::hrta::error::HrtaError;
use crate::hrta::workplace::Workplace;

/// Most tasks one agent may get (the subset table has `2^k` entries).
pub const MAX_TASKS_PER_AGENT: usize = 20;

/// For each task, the bit mask of all tasks that must come before it (transitively).
pub fn precedence_closure(wp: &Workplace) -> Vec<u64> {
    let n = wp.tasks.len();
    let mut before: Vec<u64> = wp.tasks.iter().map(|t| t.after_mask).collect();
    // Repeat until stable; the relation is acyclic and has at most 64 elements.
    loop {
        let mut changed = false;
        for t in 0..n {
            let mut m = before[t];
            let mut bits = before[t];
            while bits != 0 {
                let p = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                m |= before[p];
            }
            if m != before[t] {
                before[t] = m;
                changed = true;
            }
        }
        if !changed {
            return before;
        }
    }
}

/// The feasible orders of a set of tasks.
#[derive(Debug, Clone)]
pub struct SequenceSpace {
    /// The tasks, ascending.
    tasks: Vec<usize>,
    /// For each local task, the local tasks that must precede it.
    preds: Vec<u32>,
    /// `count[s]` = number of feasible orders of the remaining local set `s`.
    count: Vec<u64>,
}

impl SequenceSpace {
    /// The orders of `tasks` that respect `closure` (from [`precedence_closure`]).
    pub fn new(tasks: &[usize], closure: &[u64]) -> Result<Self, HrtaError> {
        let mut tasks = tasks.to_vec();
        tasks.sort_unstable();
        let k = tasks.len();
        if k > MAX_TASKS_PER_AGENT {
            return Err(HrtaError::Usage(format!(
                "{k} tasks for one agent: the optimizer handles at most {MAX_TASKS_PER_AGENT}"
            )));
        }
        let preds: Vec<u32> = tasks
            .iter()
            .map(|&t| {
                (0..k)
                    .filter(|&j| closure[t] & (1u64 << tasks[j]) != 0)
                    .fold(0u32, |m, j| m | (1 << j))
            })
            .collect();
        let mut count = vec![0u64; 1 << k];
        count[0] = 1;
        for s in 1..(1usize << k) {
            let mut c = 0u64;
            for x in 0..k {
                if s & (1 << x) != 0 && preds[x] as usize & s == 0 {
                    c = c.saturating_add(count[s & !(1 << x)]);
                }
            }
            count[s] = c;
        }
        Ok(Self {
            tasks,
            preds,
            count,
        })
    }

    /// Number of feasible orders.
    pub fn len(&self) -> u64 {
        self.count[self.count.len() - 1]
    }

    /// True when there is no task (the one empty order still counts as one).
    pub fn is_empty(&self) -> bool {
        self.tasks.is_empty()
    }

    /// The tasks, ascending.
    pub fn tasks(&self) -> &[usize] {
        &self.tasks
    }

    /// Write the order with number `index` (< [`SequenceSpace::len`]) into `out`.
    pub fn unrank(&self, mut index: u64, out: &mut Vec<usize>) {
        out.clear();
        let k = self.tasks.len();
        let mut s = (1usize << k) - 1;
        while s != 0 {
            let mut chosen = None;
            for x in 0..k {
                if s & (1 << x) == 0 || self.preds[x] as usize & s != 0 {
                    continue;
                }
                let c = self.count[s & !(1 << x)];
                if index < c {
                    chosen = Some(x);
                    break;
                }
                index -= c;
            }
            // An index past the end picks the last order (callers stay in range).
            let x = chosen.unwrap_or_else(|| {
                (0..k)
                    .rev()
                    .find(|&x| s & (1 << x) != 0 && self.preds[x] as usize & s == 0)
                    .unwrap_or(0)
            });
            out.push(self.tasks[x]);
            s &= !(1 << x);
        }
    }

    /// The number of an order (the inverse of [`SequenceSpace::unrank`]), or `None` if it is
    /// not a feasible order of exactly these tasks.
    pub fn rank(&self, order: &[usize]) -> Option<u64> {
        let k = self.tasks.len();
        if order.len() != k {
            return None;
        }
        let mut s = (1usize << k) - 1;
        let mut index = 0u64;
        for &t in order {
            let x = self.tasks.iter().position(|&u| u == t)?;
            if s & (1 << x) == 0 || self.preds[x] as usize & s != 0 {
                return None;
            }
            for y in 0..x {
                if s & (1 << y) != 0 && self.preds[y] as usize & s == 0 {
                    index += self.count[s & !(1 << y)];
                }
            }
            s &= !(1 << x);
        }
        Some(index)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn without_precedence_every_permutation_counts() {
        let closure = vec![0u64; 6];
        let s = SequenceSpace::new(&[0, 2, 4, 5], &closure).unwrap();
        assert_eq!(s.len(), 24);
        let mut seen = std::collections::BTreeSet::new();
        let mut v = Vec::new();
        for i in 0..s.len() {
            s.unrank(i, &mut v);
            assert_eq!(s.rank(&v), Some(i));
            seen.insert(v.clone());
        }
        assert_eq!(seen.len(), 24);
        s.unrank(0, &mut v);
        assert_eq!(v, vec![0, 2, 4, 5], "lexicographic: first is ascending");
    }

    #[test]
    fn precedence_removes_orders() {
        // Tasks 0..4; 1 after 0, 3 after 2 (paper 2's 3 after 2 and 5 after 4, 0-based).
        let mut closure = vec![0u64; 4];
        closure[1] = 1 << 0;
        closure[3] = 1 << 2;
        let s = SequenceSpace::new(&[0, 1, 2, 3], &closure).unwrap();
        assert_eq!(s.len(), 6, "4! / (2 · 2)");
        let mut v = Vec::new();
        for i in 0..s.len() {
            s.unrank(i, &mut v);
            let pos = |t| v.iter().position(|&x| x == t).unwrap();
            assert!(pos(0) < pos(1) && pos(2) < pos(3), "{v:?}");
        }
        assert_eq!(s.rank(&[1, 0, 2, 3]), None);
    }
}
