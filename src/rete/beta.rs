//! The beta network's nodes and their memories: what a node tests, where its tokens are
//! kept (hashed on the node's join key), and right unlinking.
//!
//! Every beta node owns a left memory: the tokens its parent passed down to it. A join or
//! negative node hashes that memory on the values its equality tests compare with the
//! incoming WME, so a right activation (a new WME) looks up exactly the tokens it joins
//! with; the alpha side is hashed on the same fields (see [`super::alpha`]). A node is
//! linked into its alpha memory's successor list only while its left memory is non-empty
//! (right unlinking), so a WME never visits a node that has nothing to join with.

use super::alpha::{Key, PAD, masked};
use super::cond::Rel;
use super::naive::rel_holds;
use super::network::Rete;
use super::store::NONE;
use crate::wm::{Symbol, Symbols, WmeId, WorkingMemory};

/// Where a variable's value is: field `field` of the WME matched by the positive join
/// node at depth `depth` of the chain.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct Loc {
    /// Depth of the node that matched the WME.
    pub depth: u16,
    /// 0 id, 1 attr, 2 value.
    pub field: u8,
}

/// A join test that is not part of the hash key: `val REL x` (equality when `rel` is
/// `None`), one side the incoming WME's `field`, the other a value bound above.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct BetaTest {
    /// The incoming WME's field.
    pub field: u8,
    /// The relation (`None`: equality).
    pub rel: Option<Rel>,
    /// The value bound above.
    pub loc: Loc,
    /// Whether the incoming WME's field is the tested value (`field REL loc`); otherwise
    /// the test was written on the earlier field (`loc REL field`).
    pub wme_is_val: bool,
}

impl BetaTest {
    /// Whether the test holds for WME field values `f` and the bound value `x`.
    #[inline]
    pub(crate) fn holds(&self, f: &[Symbol; 3], x: Symbol, syms: &Symbols) -> bool {
        let a = f[self.field as usize];
        let (val, other) = if self.wme_is_val { (a, x) } else { (x, a) };
        match self.rel {
            None => val == other,
            Some(r) => rel_holds(r, val, other, syms),
        }
    }
}

/// What a join or negative node matches against.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) struct JoinSpec {
    /// The alpha memory.
    pub amem: u32,
    /// The memory's index on `mask`.
    pub index: u32,
    /// The hashed fields of the incoming WME (bit 0 id, 1 attr, 2 value).
    pub mask: u8,
    /// For each hashed field, where the value it must equal is bound.
    pub locs: [Loc; 3],
    /// The remaining tests.
    pub tests: Box<[BetaTest]>,
}

/// The kinds of beta node.
#[derive(Clone, Debug)]
pub(crate) enum Kind {
    /// A positive join: extends tokens with WMEs of the alpha memory.
    Join(JoinSpec),
    /// A negated condition: passes tokens that no WME of the alpha memory joins with.
    Neg(JoinSpec),
    /// A conjunctive negation: passes tokens whose subnetwork (starting at `entry`,
    /// ending in `partner`) has no result.
    Ncc {
        /// The first node of the subnetwork.
        entry: u32,
        /// The partner node collecting its results.
        partner: u32,
    },
    /// The end of a conjunctive negation's subnetwork.
    Partner {
        /// Its conjunctive-negation node.
        ncc: u32,
    },
    /// A production: its memory is the rule's match set.
    Prod {
        /// The rule.
        rule: u32,
        /// Per top-level positive pattern: (depth of its join node, its position in rule
        /// order), deepest first, so one walk up a token collects the instantiation.
        slots: Box<[(u16, u16)]>,
    },
}

/// A bucket of a node's memory.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BBucket {
    /// Its key (so that emptying it needs no walk up a token to recompute the key).
    pub key: Key,
    /// First token.
    pub head: u32,
    /// Number of tokens.
    pub len: u32,
    /// Next bucket of the same node.
    pub next: u32,
    /// Previous bucket of the same node.
    pub prev: u32,
}

impl Default for BBucket {
    fn default() -> Self {
        BBucket {
            key: [PAD; 3],
            head: NONE,
            len: 0,
            next: NONE,
            prev: NONE,
        }
    }
}

/// A beta node.
#[derive(Clone, Debug)]
pub(crate) struct Node {
    /// What it does.
    pub kind: Kind,
    /// Its parent (`NONE` at the top).
    pub parent: u32,
    /// Nodes it passes tokens to (for a conjunctive negation: not its subnetwork); a
    /// left-unlinked child's entry carries [`super::network::UNLINKED_CHILD`].
    pub children: Vec<u32>,
    /// Number of ancestors of its tokens.
    pub depth: u16,
    /// Number of tokens in its memory.
    pub count: u32,
    /// First bucket of its memory.
    pub first_bucket: u32,
    /// While its memory is not hashed: its one bucket (for good when the node has no
    /// equality test to hash on; a join or negative node's memory becomes hashed once it
    /// outgrows [`Rete::set_hash_threshold`]).
    pub single: u32,
    /// Next node in the alpha memory's successor list.
    pub succ_next: u32,
    /// Previous node in that list.
    pub succ_prev: u32,
    /// Whether it is in that list.
    pub linked: bool,
    /// Number of productions using it.
    pub refs: u32,
    /// Tokens made at it so far (its left activations).
    pub made: u64,
    /// Whether it is inside a conjunctive negation's subnetwork.
    pub in_subnetwork: bool,
    /// Left unlinking, for the joins right below a first-pattern join (outside
    /// subnetworks): while the node's alpha memory is empty it keeps no tokens and its
    /// parent passes it none, and it is filled from its parent when the memory gets its
    /// first WME. `(state <s> ^operator <o>)` has a child per rule that tests an
    /// operator's name, and most names are not proposed at any moment: without this every
    /// selected operator makes a token at each of them.
    pub left_unlinked: bool,
}

/// A node with no links, no memory and no tokens: what a freed slot holds (see
/// [`super::store::Slots`]; nothing links to it), and the base of a new node.
impl Default for Node {
    fn default() -> Self {
        Node {
            kind: Kind::Partner { ncc: NONE },
            parent: NONE,
            children: Vec::new(),
            depth: 0,
            count: 0,
            first_bucket: NONE,
            single: NONE,
            succ_next: NONE,
            succ_prev: NONE,
            linked: false,
            refs: 0,
            made: 0,
            in_subnetwork: false,
            left_unlinked: false,
        }
    }
}

impl Node {
    /// The join spec of a join or negative node.
    #[inline]
    pub(crate) fn spec(&self) -> Option<&JoinSpec> {
        match &self.kind {
            Kind::Join(s) | Kind::Neg(s) => Some(s),
            _ => None,
        }
    }

    /// The hashed fields of its memory (0: one bucket).
    #[inline]
    pub(crate) fn mask(&self) -> u8 {
        self.spec().map_or(0, |s| s.mask)
    }
}

impl Rete {
    /// The value at `loc` for token `t` of a node at depth `depth`.
    #[inline(always)]
    pub(crate) fn loc_value(&self, t: u32, depth: u16, loc: Loc, wm: &WorkingMemory) -> Symbol {
        let holder = self.toks.up(t, depth - loc.depth - 1);
        let w = wm.wme(WmeId(self.toks.pool[holder].wme));
        w.field(loc.field)
    }

    /// The join key of token `t` at `node` (for its memory bucket).
    #[inline(always)]
    pub(crate) fn left_key(&self, node: u32, t: u32, wm: &WorkingMemory) -> Key {
        let n = &self.nodes[node];
        let Some(s) = n.spec() else { return [PAD; 3] };
        let mut k = [PAD; 3];
        for (f, slot) in k.iter_mut().enumerate() {
            if s.mask & (1 << f) != 0 {
                *slot = self.loc_value(t, n.depth, s.locs[f], wm);
            }
        }
        k
    }

    /// Put token `t` into `node`'s memory under `key`; link the node to its alpha memory
    /// if the memory was empty. A memory that could be hashed stays a plain list (no hash
    /// probe per token, no bucket per key) while it holds few tokens, and is hashed for
    /// good when it grows past the threshold.
    #[inline(always)]
    pub(crate) fn mem_insert(&mut self, node: u32, t: u32, key: &Key, wm: &WorkingMemory) {
        let n = &self.nodes[node];
        let b = if n.single == NONE {
            self.bucket_for(node, key)
        } else if n.mask() == 0 || n.count < self.hash_at {
            n.single
        } else {
            self.hash_memory(node, wm);
            self.bucket_for(node, key)
        };
        self.push_token(node, b, t);
        let n = &mut self.nodes[node];
        n.count += 1;
        if n.count == 1 && n.spec().is_some() {
            self.link(node);
        }
    }

    /// Put token `t` at the head of bucket `b` of `node`'s memory (counts untouched).
    #[inline(always)]
    fn push_token(&mut self, node: u32, b: u32, t: u32) {
        let head = self.buckets[b].head;
        if head == NONE && self.nodes[node].single != b {
            self.empty_buckets -= 1;
        }
        {
            let tok = &mut self.toks.pool[t];
            tok.mem_next = head;
            tok.mem_prev = NONE;
            tok.bucket = b;
        }
        if head != NONE {
            self.toks.pool[head].mem_prev = t;
        }
        self.buckets[b].head = t;
        self.buckets[b].len += 1;
    }

    /// Turn `node`'s plain-list memory into a hashed one: each token goes to the bucket
    /// of its key (found by walking up once), in the list's order.
    fn hash_memory(&mut self, node: u32, wm: &WorkingMemory) {
        let single = self.nodes[node].single;
        let mut toks = Vec::with_capacity(self.buckets[single].len as usize);
        let mut t = self.buckets[single].head;
        while t != NONE {
            toks.push(t);
            t = self.toks.pool[t].mem_next;
        }
        self.buckets.free(single);
        let n = &mut self.nodes[node];
        n.single = NONE;
        n.first_bucket = NONE;
        // Oldest first, so each bucket keeps the list's newest-first order.
        for &t in toks.iter().rev() {
            let key = self.left_key(node, t, wm);
            let b = self.bucket_for(node, &key);
            self.push_token(node, b, t);
        }
    }

    /// For a right activation of `node` by a WME with fields `f`: while the node's memory
    /// is a plain list of tokens with any keys, the key a token must have to join; `None`
    /// when the bucket found holds only such tokens.
    #[inline]
    pub(crate) fn list_key(&self, node: u32, f: &[Symbol; 3]) -> Option<Key> {
        let n = &self.nodes[node];
        let mask = n.mask();
        if n.single == NONE || mask == 0 {
            return None;
        }
        Some(masked(*f, mask))
    }

    /// Whether token `t` of `node` may join a WME whose key [`Rete::list_key`] gave as
    /// `want`: always when the bucket holds one key; else a walk up to the bound values, as
    /// cheap as the join tests' for the few tokens of a list.
    #[inline]
    pub(crate) fn token_has_key(
        &self,
        node: u32,
        t: u32,
        want: &Option<Key>,
        wm: &WorkingMemory,
    ) -> bool {
        want.as_ref()
            .is_none_or(|k| self.left_key(node, t, wm) == *k)
    }

    #[inline(always)]
    fn bucket_for(&mut self, node: u32, key: &Key) -> u32 {
        let mask = self.nodes[node].mask();
        if let Some(b) = self.left.get(node, mask, key) {
            return b;
        }
        let first = self.nodes[node].first_bucket;
        // A new bucket counts as empty until its first token arrives.
        self.empty_buckets += 1;
        let b = self.buckets.alloc(super::beta::BBucket {
            key: *key,
            head: NONE,
            len: 0,
            next: first,
            prev: NONE,
        });
        if first != NONE {
            self.buckets[first].prev = b;
        }
        self.nodes[node].first_bucket = b;
        self.left.insert(node, mask, key, b);
        b
    }

    /// Take token `t` out of its node's memory; unlink the node from its alpha memory if
    /// the memory became empty. An emptied bucket leaves the table under the key it keeps.
    #[inline(always)]
    pub(crate) fn mem_remove(&mut self, t: u32) {
        let tok = self.toks.pool[t];
        let (node, b) = (tok.node, tok.bucket);
        if tok.mem_prev != NONE {
            self.toks.pool[tok.mem_prev].mem_next = tok.mem_next;
        } else {
            self.buckets[b].head = tok.mem_next;
        }
        if tok.mem_next != NONE {
            self.toks.pool[tok.mem_next].mem_prev = tok.mem_prev;
        }
        self.buckets[b].len -= 1;
        if self.buckets[b].len == 0 && self.nodes[node].single != b {
            self.empty_buckets += 1;
        }
        let n = &mut self.nodes[node];
        n.count -= 1;
        if n.count == 0 && n.linked {
            self.unlink(node);
        }
    }

    /// Drop empty bucket `b` of `node` from the table and the node's list.
    fn drop_bucket(&mut self, node: u32, b: u32) {
        let key = self.buckets[b].key;
        self.left.remove(node, self.nodes[node].mask(), &key);
        let BBucket { next, prev, .. } = self.buckets[b];
        if prev != NONE {
            self.buckets[prev].next = next;
        } else {
            self.nodes[node].first_bucket = next;
        }
        if next != NONE {
            self.buckets[next].prev = prev;
        }
        self.buckets.free(b);
        self.empty_buckets -= 1;
    }

    /// Drop `node`'s empty buckets.
    pub(crate) fn drop_empty_buckets(&mut self, node: u32) {
        let mut b = self.nodes[node].first_bucket;
        while b != NONE {
            let next = self.buckets[b].next;
            if self.buckets[b].len == 0 && self.nodes[node].single != b {
                self.drop_bucket(node, b);
            }
            b = next;
        }
    }

    /// Drop every empty bucket once they outnumber the others four to one (a key that comes
    /// back each phase, as Manners' seatings do, keeps its bucket; memory stays bounded by
    /// the live tokens' keys, not by every key ever seen).
    pub(crate) fn sweep_buckets_if_many(&mut self) {
        if self.empty_buckets < 1024
            || self.empty_buckets < 4 * (self.buckets.live() - self.empty_buckets)
        {
            return;
        }
        let nodes: Vec<u32> = self.nodes.iter().map(|(i, _)| i).collect();
        for node in nodes {
            self.drop_empty_buckets(node);
        }
    }

    /// The tokens of `node`'s memory, in bucket order.
    pub(crate) fn memory(&self, node: u32) -> Vec<u32> {
        let mut out = Vec::with_capacity(self.nodes[node].count as usize);
        let mut b = self.nodes[node].first_bucket;
        while b != NONE {
            let mut t = self.buckets[b].head;
            while t != NONE {
                out.push(t);
                t = self.toks.pool[t].mem_next;
            }
            b = self.buckets[b].next;
        }
        out
    }

    /// Relink `node` into its alpha memory's successor list.
    fn link(&mut self, node: u32) {
        let a = self.nodes[node].spec().expect("join or negative node").amem;
        let head = self.alpha.amems[a].succ;
        if head != NONE {
            self.nodes[head].succ_prev = node;
        }
        let n = &mut self.nodes[node];
        n.succ_next = head;
        n.succ_prev = NONE;
        n.linked = true;
        self.alpha.amems[a].succ = node;
        self.counters.relinks += 1;
    }

    /// Take `node` out of its alpha memory's successor list.
    pub(crate) fn unlink(&mut self, node: u32) {
        let a = self.nodes[node].spec().expect("join or negative node").amem;
        let (next, prev) = (self.nodes[node].succ_next, self.nodes[node].succ_prev);
        if prev != NONE {
            self.nodes[prev].succ_next = next;
        } else {
            self.alpha.amems[a].succ = next;
        }
        if next != NONE {
            self.nodes[next].succ_prev = prev;
        }
        let n = &mut self.nodes[node];
        n.linked = false;
        n.succ_next = NONE;
        n.succ_prev = NONE;
    }

    /// The nodes linked to alpha memory `a`, into `out`.
    #[inline(always)]
    pub(crate) fn successors(&self, a: u32, out: &mut Vec<u32>) {
        out.clear();
        let mut n = self.alpha.amems[a].succ;
        while n != NONE {
            out.push(n);
            n = self.nodes[n].succ_next;
        }
    }
}
