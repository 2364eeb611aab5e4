//! The circular conveyor: parts pass the cell in a fixed loop, `k` of them within reach.

use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use rand::seq::SliceRandom;
use std::collections::VecDeque;

/// One physical part on the conveyor, in the buffer or in the gripper.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Part {
    /// A number unique within one run (`p1`, `p2`, ... on the input link).
    pub id: u32,
    /// The part's kind; a part fits a component of the same kind.
    pub kind: String,
}

/// How parts arrive on the conveyor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Supply {
    /// In the order needed: an order valid under the bottom-neighbour rule (layer by layer).
    Deterministic,
    /// In a seeded random order, possibly with distractor parts the product does not need.
    Stochastic,
}

impl std::str::FromStr for Supply {
    type Err = String;
    fn from_str(s: &str) -> Result<Supply, String> {
        match s {
            "deterministic" => Ok(Supply::Deterministic),
            "stochastic" => Ok(Supply::Stochastic),
            _ => Err(format!(
                "unknown supply `{s}`: expected `deterministic` or `stochastic`"
            )),
        }
    }
}

/// The conveyor loop; the first `feed` parts of the queue are within reach.
#[derive(Clone, Debug)]
pub struct Conveyor {
    queue: VecDeque<Part>,
    feed: usize,
}

impl Conveyor {
    /// A conveyor carrying `kinds` (already in supply order) with `feed` parts in reach.
    pub fn new(kinds: Vec<String>, feed: usize) -> Conveyor {
        let queue = kinds
            .into_iter()
            .enumerate()
            .map(|(i, kind)| Part {
                id: i as u32 + 1,
                kind,
            })
            .collect();
        Conveyor {
            queue,
            feed: feed.max(1),
        }
    }

    /// Order `kinds` for `supply`: unchanged for deterministic supply, shuffled with `seed`
    /// after appending `distractors` parts of kind `distractor` for stochastic supply.
    pub fn arrange(kinds: &[String], supply: Supply, distractors: usize, seed: u64) -> Vec<String> {
        let mut v = kinds.to_vec();
        if supply == Supply::Stochastic {
            v.extend((0..distractors).map(|_| "distractor".to_string()));
            v.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
        }
        v
    }

    /// The parts within reach, slot 1 first.
    pub fn visible(&self) -> impl Iterator<Item = &Part> {
        self.queue.iter().take(self.feed)
    }

    /// Take a visible part off the conveyor (the next one moves into reach).
    pub fn take(&mut self, id: u32) -> Option<Part> {
        let pos = self.visible().position(|p| p.id == id)?;
        self.queue.remove(pos)
    }

    /// Put a part back on the conveyor at the end of the loop.
    pub fn put_back(&mut self, part: Part) {
        self.queue.push_back(part);
    }

    /// Advance the loop by one part: slot 1 goes round to the end.
    pub fn rotate(&mut self) {
        if let Some(p) = self.queue.pop_front() {
            self.queue.push_back(p);
        }
    }

    /// Parts on the conveyor in all.
    pub fn len(&self) -> usize {
        self.queue.len()
    }

    /// Whether the conveyor is empty.
    pub fn is_empty(&self) -> bool {
        self.queue.is_empty()
    }
}
