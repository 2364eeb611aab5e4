//! Counters and sizes of the network: how many nodes of each kind, tokens and alpha
//! entries it holds, what they cost in bytes, and how many activations it has done.

use super::alpha::{ABucket, Entry};
use super::beta::{BBucket, Kind};
use super::network::Rete;
use super::token::Tok;
use std::fmt;
use std::mem::size_of;

/// Activity counters, since the network was made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// WME arrivals at linked join and negative nodes.
    pub right_activations: u64,
    /// Tokens made (each is a left activation of its node).
    pub left_activations: u64,
    /// Tokens deleted.
    pub tokens_deleted: u64,
    /// Nodes relinked to their alpha memory (right unlinking undone).
    pub relinks: u64,
    /// Left-unlinked nodes filled from their parents (their alpha memory got a WME).
    pub left_relinks: u64,
}

/// A snapshot of the network's size.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// Productions in the network.
    pub productions: usize,
    /// Positive join nodes.
    pub joins: usize,
    /// Negative nodes.
    pub negatives: usize,
    /// Conjunctive-negation nodes (each with one partner node).
    pub nccs: usize,
    /// Production nodes.
    pub pnodes: usize,
    /// Alpha memories.
    pub alpha_memories: usize,
    /// Alpha-memory indexes (one per memory plus one per extra set of hashed fields).
    pub alpha_indexes: usize,
    /// WME entries in alpha-memory indexes.
    pub alpha_entries: usize,
    /// WMEs the network holds.
    pub wmes: usize,
    /// Tokens in beta memories.
    pub tokens: usize,
    /// Beta-memory buckets held (the non-empty ones and the empty ones kept for reuse).
    pub beta_buckets: usize,
    /// Alpha-index buckets held (non-empty and kept empty ones).
    pub alpha_buckets: usize,
    /// Size of one token record in bytes.
    pub token_size: usize,
    /// Bytes held for tokens: records (with free slots), buckets and hash entries.
    pub token_bytes: usize,
    /// Bytes held by the alpha memories' entries, buckets and hash entries.
    pub alpha_bytes: usize,
    /// Activity so far.
    pub counters: Counters,
}

impl Stats {
    /// Bytes per token in the beta memories (all token storage over live tokens).
    pub fn bytes_per_token(&self) -> f64 {
        if self.tokens == 0 {
            0.0
        } else {
            self.token_bytes as f64 / self.tokens as f64
        }
    }

    /// Bytes of alpha storage per WME held.
    pub fn alpha_bytes_per_wme(&self) -> f64 {
        if self.wmes == 0 {
            0.0
        } else {
            self.alpha_bytes as f64 / self.wmes as f64
        }
    }
}

impl fmt::Display for Stats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{} productions: {} joins, {} negations, {} conjunctive negations, {} p-nodes",
            self.productions, self.joins, self.negatives, self.nccs, self.pnodes
        )?;
        writeln!(
            f,
            "{} alpha memories ({} indexes, {} entries) for {} WMEs: {:.1} bytes/WME",
            self.alpha_memories,
            self.alpha_indexes,
            self.alpha_entries,
            self.wmes,
            self.alpha_bytes_per_wme()
        )?;
        writeln!(
            f,
            "{} tokens, {} bytes each, {:.1} bytes/token with buckets and hash entries",
            self.tokens,
            self.token_size,
            self.bytes_per_token()
        )?;
        write!(
            f,
            "{} right activations, {} left activations, {} tokens deleted, {} relinks, \
             {} left relinks",
            self.counters.right_activations,
            self.counters.left_activations,
            self.counters.tokens_deleted,
            self.counters.relinks,
            self.counters.left_relinks
        )
    }
}

impl Rete {
    /// The network's size and activity.
    pub fn stats(&self) -> Stats {
        let mut s = Stats {
            productions: self.prods.iter().filter(|p| p.is_some()).count(),
            alpha_memories: self.alpha.amems.live(),
            alpha_indexes: self.alpha.indexes.live(),
            alpha_entries: self.alpha.entries.live(),
            wmes: self.known.iter().filter(|k| **k).count(),
            tokens: self.toks.pool.live(),
            beta_buckets: self.buckets.live(),
            alpha_buckets: self.alpha.buckets.live(),
            token_size: size_of::<Tok>(),
            counters: self.counters,
            ..Stats::default()
        };
        for (_, n) in self.nodes.iter() {
            match n.kind {
                Kind::Join(_) => s.joins += 1,
                Kind::Neg(_) => s.negatives += 1,
                Kind::Ncc { .. } => s.nccs += 1,
                Kind::Partner { .. } => {}
                Kind::Prod { .. } => s.pnodes += 1,
            }
        }
        s.token_bytes = self.toks.pool.capacity() * size_of::<Tok>()
            + self.buckets.capacity() * size_of::<BBucket>()
            + self.left.bytes()
            + self.toks.by_wme.capacity() * size_of::<u32>();
        s.alpha_bytes = self.alpha.entries.capacity() * size_of::<Entry>()
            + self.alpha.buckets.capacity() * size_of::<ABucket>()
            + self.alpha.map.bytes()
            + self.alpha.wme_entries.capacity() * size_of::<u32>();
        s
    }
}
