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

/// The pattern database: two partitions into groups (the second shifted by half a group,
/// so that components on a boundary of one are inside a group of the other); the bound
/// is the larger of the two sums, each a lower bound.
#[derive(Clone, Debug)]
pub(crate) struct Pdb {
    partitions: Vec<Vec<Group>>,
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
        let sizes: Vec<usize> = (0..count)
            .map(|g| m.n / count + usize::from(g < m.n % count))
            .collect();
        let mut partitions = vec![sizes.clone()];
        if count > 1 {
            // the same groups shifted by half of the first one
            let half = sizes[0] / 2;
            let mut shifted = vec![half];
            shifted.extend(sizes[..count - 1].iter().copied());
            shifted.push(sizes[count - 1] - half);
            shifted.retain(|&s| s > 0);
            partitions.push(shifted);
        }
        let partitions: Vec<Vec<Group>> = partitions
            .into_iter()
            .map(|sizes| {
                let mut lo = 0;
                sizes
                    .into_iter()
                    .map(|len| {
                        let g = group_table(m, lo, len);
                        lo += len;
                        g
                    })
                    .collect()
            })
            .collect();
        let bytes = partitions
            .iter()
            .flatten()
            .map(|g| g.keys.len() as u64 * 8)
            .sum();
        Pdb {
            partitions,
            scale: m.deficit_scale(),
            bytes,
        }
    }

    /// A lower bound on the key (deficit·M + remaining cost) of state `s`.
    pub fn key<S: StateSet>(&self, s: S) -> u64 {
        let sum = |groups: &[Group]| {
            let (mut deficit, mut cost) = (0u64, 0u64);
            for g in groups {
                let k = g.keys[s.extract(g.lo, g.len) as usize];
                deficit += k / g.scale;
                cost += k % g.scale;
            }
            deficit * self.scale + cost
        };
        self.partitions.iter().map(|p| sum(p)).max().unwrap_or(0)
    }

    /// A description for reports.
    pub fn describe(&self) -> String {
        let parts: Vec<String> = self
            .partitions
            .iter()
            .map(|p| {
                p.iter()
                    .map(|g| g.len.to_string())
                    .collect::<Vec<_>>()
                    .join("+")
            })
            .collect();
        format!(
            "pattern database: max of {} partitions into groups of consecutive components ({}), each group solved exactly with the rest relaxed",
            parts.len(),
            parts.join(" and ")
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
