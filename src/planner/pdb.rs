//! An admissible cost-to-go bound for products too large for exact tables: a pattern
//! database over groups of components.
//!
//! The components are split into groups of consecutive indices (at most 20 each). For each
//! group an exact backward pass runs over the 2^|g| subsets of the group in a *relaxation*:
//! components outside the group may be placed or not, whichever makes a step cheaper or
//! allowed (see `StepModel::rate_relaxed`), their bottom-neighbour requirement counts as met,
//! and changeovers cost nothing. Every real continuation induces, in each group, a valid
//! relaxed continuation that is no more expensive and places no more of the group, so the
//! sum over groups bounds the real key (missing components first, then cost) from below.

use super::bits::StateSet;
use super::model::StepModel;

/// Largest group size (2^20 rows of 8 bytes = 8 MB per group).
pub const MAX_GROUP: usize = 20;

/// One group's relaxed table.
#[derive(Clone, Debug)]
struct Group {
    lo: usize,
    len: usize,
    /// Relaxed key per subset: deficit * scale + cost.
    keys: Vec<u64>,
    scale: u64,
}

/// The pattern database.
#[derive(Clone, Debug)]
pub(crate) struct Pdb {
    groups: Vec<Group>,
    /// The global key scale M.
    scale: u64,
    /// Bytes of all group tables.
    pub bytes: u64,
}

impl Pdb {
    /// Build balanced groups of at most `max_group` components and their tables.
    pub fn new<S: StateSet>(m: &StepModel<S>, max_group: usize) -> Pdb {
        let max_group = max_group.clamp(1, MAX_GROUP);
        let count = m.n.div_ceil(max_group).max(1);
        let mut groups = Vec::with_capacity(count);
        let mut lo = 0;
        for g in 0..count {
            let len = m.n / count + usize::from(g < m.n % count);
            groups.push(group_table(m, lo, len));
            lo += len;
        }
        let bytes = groups.iter().map(|g| g.keys.len() as u64 * 8).sum();
        Pdb {
            groups,
            scale: m.deficit_scale(),
            bytes,
        }
    }

    /// A lower bound on the key (deficit·M + remaining cost) of state `s`.
    pub fn key<S: StateSet>(&self, s: S) -> u64 {
        let (mut deficit, mut cost) = (0u64, 0u64);
        for g in &self.groups {
            let k = g.keys[s.extract(g.lo, g.len) as usize];
            deficit += k / g.scale;
            cost += k % g.scale;
        }
        deficit * self.scale + cost
    }

    /// A description for reports.
    pub fn describe(&self) -> String {
        let sizes: Vec<String> = self.groups.iter().map(|g| g.len.to_string()).collect();
        format!(
            "pattern database over {} groups of consecutive components ({}), relaxed outside each group",
            self.groups.len(),
            sizes.join("+")
        )
    }
}

fn group_table<S: StateSet>(m: &StepModel<S>, lo: usize, len: usize) -> Group {
    let rows = 1usize << len;
    let members = S::deposit(lo, u64::MAX >> (64 - len));
    let outside = m.full.and_not(members);
    let scale = m.max_edge * len as u64 + 1;
    let mut keys = vec![0u64; rows];
    for i in (0..rows).rev() {
        let s_in = S::deposit(lo, i as u64);
        let mut best = u64::MAX;
        m.candidates(s_in.or(outside)).and(members).for_each(|c| {
            if let Some(cost) = m.rate_relaxed(s_in, outside, c) {
                let next = i | 1 << (c - lo);
                best = best.min(u64::from(cost) + keys[next]);
            }
        });
        if best == u64::MAX {
            best = (len as u64 - u64::from(s_in.count())) * scale;
        }
        keys[i] = best;
    }
    Group {
        lo,
        len,
        keys,
        scale,
    }
}
