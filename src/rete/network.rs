//! The [`Rete`]: the matcher that owns the alpha and beta networks, and the entry points
//! that turn WME additions and removals into activations.
//!
//! A WME addition goes through three steps: the alpha network files the WME into every
//! alpha memory whose constant tests it passes; then each join or negative node linked to
//! one of those memories is right-activated; tokens flow down by left activations to the
//! production nodes, which record match-set changes. A removal takes the WME out of its
//! alpha memories, deletes every token built on it (and the tokens below them), and
//! re-checks the negative nodes it blocked.
//!
//! ```
//! use cognicell::rete::{Cond, Matcher, MatchChange, Operand, Pattern, Rete, Rule, Test};
//! use cognicell::rete::Ctx;
//! use cognicell::wm::{Symbols, WorkingMemory};
//!
//! // sp {p (<b> ^on <t>) (<t> ^clear yes) --> ...}
//! let mut syms = Symbols::new();
//! let (on, clear, yes) = (syms.str("on"), syms.str("clear"), syms.str("yes"));
//! let var = |v| vec![Test::Eq(Operand::Var(v))];
//! let konst = |s| vec![Test::Eq(Operand::Const(s))];
//! let rule = Rule {
//!     name: "p".into(),
//!     conds: vec![
//!         Cond::Pos(Pattern { id: var(0), attr: konst(on), value: var(1), acceptable: false }),
//!         Cond::Pos(Pattern { id: var(1), attr: konst(clear), value: konst(yes), acceptable: false }),
//!     ],
//!     nvars: 2,
//!     var_names: vec!["<b>".into(), "<t>".into()],
//! };
//! let mut wm = WorkingMemory::new();
//! let mut rete = Rete::new();
//! let p = rete.add_rule(rule, &Ctx::new(&wm, &syms));
//! let (b1, t1) = (syms.new_id('b'), syms.new_id('t'));
//! let w1 = wm.add(b1, on, t1, false);
//! rete.add_wme(w1, &Ctx::new(&wm, &syms));
//! let w2 = wm.add(t1, clear, yes, false);
//! rete.add_wme(w2, &Ctx::new(&wm, &syms));
//! let mut changes = Vec::new();
//! rete.take_changes(&mut changes);
//! assert!(matches!(&changes[..], [MatchChange::Assert { rule, token, .. }]
//!     if *rule == p && token.wmes[..] == [w1, w2]));
//! assert_eq!(rete.match_set(p).len(), 1);
//! ```

use super::alpha::{AlphaNet, fields};
use super::beta::{BBucket, Kind, Node};
use super::bucket::BucketMap;
use super::build::ShareKey;
use super::cond::Rule;
use super::stats::Counters;
use super::store::{FxMap, NONE, Pool, Slots};
use super::token::{DOOMED, Tokens};
use super::{Ctx, MatchChange, Matcher, RuleId, Token};
use crate::wm::WmeId;

/// A production as the network holds it.
pub(crate) struct Prod {
    /// The rule as given.
    pub rule: Rule,
    /// Its production node.
    pub pnode: u32,
    /// Every node it uses, in the order it acquired them (top down; a conjunctive
    /// negation's subnetwork right after its node).
    pub nodes: Vec<u32>,
    /// How each node came from the rule, for [`Rete::describe`].
    pub steps: Vec<super::build::Step>,
}

/// The mark on a left-unlinked node's entry in its parent's list of children (so that
/// passing a token to the children reads nothing more than the list).
pub(crate) const UNLINKED_CHILD: u32 = 1 << 31;

/// The RETE matcher (Doorenbos's network with hashed memories on every equality join,
/// right unlinking, node sharing and cost-based join order). See the module docs.
pub struct Rete {
    pub(crate) alpha: AlphaNet,
    pub(crate) nodes: Slots<Node>,
    pub(crate) toks: Tokens,
    pub(crate) buckets: Pool<BBucket>,
    /// (node, key) → bucket of the node's memory, for hashed memories.
    pub(crate) left: BucketMap,
    /// Hashed memory buckets that are empty but kept (a key usually comes back soon: the
    /// next operator's `^name`); swept when they outnumber the rest four to one.
    pub(crate) empty_buckets: usize,
    pub(crate) prods: Vec<Option<Prod>>,
    pub(crate) share: FxMap<ShareKey, u32>,
    /// Which WMEs (by arena index) the network holds.
    pub(crate) known: Vec<bool>,
    /// Per WME (by arena index): announced for removal ([`Matcher::will_remove`]).
    pub(crate) doomed: Vec<bool>,
    pub(crate) changes: Vec<MatchChange>,
    /// Per token (by pool index): a production-node token's match name.
    pub(crate) match_ids: Vec<u64>,
    /// The next match name.
    pub(crate) next_match_id: u64,
    /// The production tokens asserted in the current call, with their names: a match
    /// retracted and built again within one call (a conjunctive negation blocked and
    /// unblocked by one WME) cancels out, and its new token takes the old name.
    pub(crate) call_asserts: Vec<(u64, u32)>,
    /// Start of the changes of the current call (normalised when it ends).
    pub(crate) mark: usize,
    pub(crate) epoch: u32,
    pub(crate) counters: Counters,
    pub(crate) canonical: bool,
    /// A join or negative node's memory is hashed on its key once it holds this many
    /// tokens; below, it is one list.
    pub(crate) hash_at: u32,
    /// Declared number of values per attribute (`multi-attributes`), for join ordering.
    pub(crate) multi: FxMap<crate::wm::Symbol, u32>,
    /// Attributes the productions keep single-valued, for join ordering.
    pub(crate) single: super::store::FxSet<crate::wm::Symbol>,
    /// Control-flag attributes, for join ordering.
    pub(crate) flags: super::store::FxSet<crate::wm::Symbol>,
    scratch_amems: Vec<u32>,
    scratch_succ: Vec<u32>,
    /// The walk over a doomed WME's tokens ([`Matcher::will_remove`]).
    scratch_tokens: Vec<u32>,
    /// A long call's changes while they are put in order (see `pnode::sort_by_token`).
    pub(crate) scratch_order: (Vec<(u128, u32)>, Vec<MatchChange>),
}

/// See [`Rete::set_hash_threshold`].
const DEFAULT_HASH_AT: u32 = 8;

impl Default for Rete {
    fn default() -> Self {
        Rete::new()
    }
}

impl Rete {
    /// An empty network.
    pub fn new() -> Rete {
        Rete {
            alpha: AlphaNet::with_hash_threshold(DEFAULT_HASH_AT),
            nodes: Slots::default(),
            toks: Tokens::default(),
            buckets: Pool::default(),
            left: BucketMap::default(),
            empty_buckets: 0,
            prods: Vec::new(),
            share: FxMap::default(),
            known: Vec::new(),
            doomed: Vec::new(),
            changes: Vec::new(),
            match_ids: Vec::new(),
            next_match_id: 0,
            call_asserts: Vec::new(),
            mark: 0,
            epoch: 1,
            counters: Counters::default(),
            canonical: true,
            hash_at: DEFAULT_HASH_AT,
            multi: FxMap::default(),
            single: Default::default(),
            flags: Default::default(),
            scratch_amems: Vec::new(),
            scratch_succ: Vec::new(),
            scratch_tokens: Vec::new(),
            scratch_order: (Vec::new(), Vec::new()),
        }
    }

    /// Choose whether the changes of each call are put in canonical order (the default):
    /// per rule, retractions before assertions, each sorted by token, with an assertion
    /// and retraction of the same token in one call cancelled — exactly the order
    /// [`super::naive::NaiveMatcher`] reports. Without it the order is still
    /// deterministic (the order of activations), and a little cheaper.
    pub fn set_canonical_order(&mut self, on: bool) {
        self.canonical = on;
    }

    /// Hash a join or negative node's memory on its join key once it grows past `n`
    /// entries, and an alpha memory's indexes on its joins' fields once it has grown past
    /// `n` and its lookups have passed over a few times as many entries as hashing would
    /// file (see `AlphaNet::note_lookup`); default 8; 0 hashes every memory from its first
    /// entry. Until then a memory is a single list: a few entries are cheaper to pass over
    /// than a hash probe and a bucket per key (an operator's identifier, a counter's
    /// value: keys that each live for one decision), and an alpha memory that many WMEs go
    /// through and few lookups read is cheaper as a list however long. Tests set it to
    /// check both forms. Set it before the network holds anything: it applies to memories
    /// as they grow (a beta list already past a lowered threshold is hashed at its next
    /// entry, and `check_invariants` reports it until then).
    pub fn set_hash_threshold(&mut self, n: u32) {
        self.hash_at = n;
        self.alpha.hash_at = n;
    }

    /// Declare that `attr` has about `n` values per object (Soar's `multi-attributes`):
    /// the join order of productions added afterwards treats following it as a fan-out
    /// of `n` (undeclared attributes count as a few).
    pub fn set_multi_attribute(&mut self, attr: crate::wm::Symbol, n: u32) {
        self.multi.insert(attr, n);
    }

    /// Say whether the productions keep `attr` single-valued: the join order of
    /// productions added afterwards treats following it from a known object as a fan-out
    /// of one (a declared `multi-attributes` count still wins).
    pub fn set_single_valued(&mut self, attr: crate::wm::Symbol, single: bool) {
        if single {
            self.single.insert(attr);
        } else {
            self.single.remove(&attr);
        }
    }

    /// Say whether the productions step `attr` between constants on one object (a control
    /// flag): the join order of productions added afterwards tests it against a constant
    /// only once the rest of the chain is joined, so that a flip rebuilds one level, not
    /// every partial match below it.
    pub fn set_flag_attribute(&mut self, attr: crate::wm::Symbol, flag: bool) {
        if flag {
            self.flags.insert(attr);
        } else {
            self.flags.remove(&attr);
        }
    }

    /// Start a call: a new epoch for the tokens it makes.
    pub(crate) fn begin(&mut self) {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 || self.epoch == DOOMED {
            // After 2^32 calls old epochs could be mistaken for the current one, and no
            // call may have `DOOMED`'s: start over (marks of doomed tokens go too, which
            // only means their matches are built as if unannounced).
            for i in 0..self.toks.pool.capacity() as u32 {
                self.toks.pool[i].epoch = 0;
            }
            self.epoch = 1;
        }
    }

    /// Make a token of `node` under `parent` with `wme` and left-activate the node.
    pub(crate) fn activate(&mut self, node: u32, parent: u32, wme: u32, cx: &Ctx) {
        let t = self.toks.make(node, parent, wme, self.epoch);
        self.counters.left_activations += 1;
        self.nodes[node].made += 1;
        match self.nodes[node].kind {
            Kind::Join(_) => self.join_left(node, t, cx),
            Kind::Neg(_) => self.neg_left(node, t, cx),
            Kind::Ncc { .. } => self.ncc_left(node, t, cx),
            Kind::Partner { .. } => self.partner_left(node, t, cx),
            Kind::Prod { .. } => self.prod_left(node, t, cx),
        }
    }

    /// Pass token `t` extended by `wme` to every child of `node`.
    #[inline]
    pub(crate) fn emit_children(&mut self, node: u32, t: u32, wme: u32, cx: &Ctx) {
        let n = self.nodes[node].children.len();
        for i in 0..n {
            let c = self.nodes[node].children[i];
            if c & UNLINKED_CHILD == 0 {
                self.activate(c, t, wme, cx);
            }
        }
    }

    /// Mark `n` (a child of a first-pattern join) left-unlinked or not, on the node and in
    /// its parent's list of children.
    pub(crate) fn set_left_unlinked(&mut self, n: u32, unlinked: bool) {
        self.nodes[n].left_unlinked = unlinked;
        let parent = self.nodes[n].parent;
        if let Some(c) = self.nodes[parent]
            .children
            .iter_mut()
            .find(|c| **c & !UNLINKED_CHILD == n)
        {
            *c = if unlinked { n | UNLINKED_CHILD } else { n };
        }
    }

    /// Alpha memory `a` got its first WME, `w`: fill the nodes left-unlinked on it from
    /// their parents (the new tokens are of this call, so the right activation by `w` that
    /// follows passes over them; a parent's match with `w` itself comes with the parent's
    /// right activation).
    fn relink_left(&mut self, a: u32, w: u32, cx: &Ctx) {
        let waiting = std::mem::take(&mut self.alpha.amems[a].waiting);
        for &n in &waiting {
            if self.nodes[n].left_unlinked {
                self.set_left_unlinked(n, false);
                self.counters.left_relinks += 1;
                let parent = self.nodes[n].parent;
                self.feed(parent, n, Some(w), cx);
            }
        }
        self.alpha.amems[a].waiting = waiting;
    }

    /// Alpha memory `a` lost its last WME: the nodes that may left-unlink on it drop their
    /// tokens (none has a child: every match through them used one of its WMEs).
    fn unlink_left(&mut self, a: u32, cx: &Ctx) {
        let waiting = std::mem::take(&mut self.alpha.amems[a].waiting);
        for &n in &waiting {
            if !self.nodes[n].left_unlinked {
                for t in self.memory(n) {
                    self.delete_subtree(t, cx);
                }
                self.set_left_unlinked(n, true);
            }
        }
        self.alpha.amems[a].waiting = waiting;
    }

    /// The WMEs the network holds, with their contents.
    pub(crate) fn live_wmes<'a>(
        known: &'a [bool],
        cx: &'a Ctx,
    ) -> impl Iterator<Item = (WmeId, &'a crate::wm::Wme)> + 'a {
        known
            .iter()
            .enumerate()
            .filter(|(_, k)| **k)
            .map(move |(i, _)| (WmeId(i as u32), cx.wm.wme(WmeId(i as u32))))
    }

    fn wme_added(&mut self, w: WmeId, cx: &Ctx) {
        let i = w.0 as usize;
        if self.known.len() <= i {
            self.known.resize(i + 1, false);
            self.doomed.resize(i + 1, false);
            self.toks.by_wme.resize(i + 1, NONE);
        }
        if self.known[i] {
            return;
        }
        self.known[i] = true;
        let wme = *cx.wm.wme(w);
        let mut amems = std::mem::take(&mut self.scratch_amems);
        amems.clear();
        self.alpha.add_wme(w, &wme, cx.syms, cx.wm, &mut amems);
        if amems.is_empty() {
            // In no memory (a proposal's `(S1 ^operator O1 +)` when no rule tests
            // acceptable preferences): no node hears of it, and no memory flipped.
            self.scratch_amems = amems;
            return;
        }
        self.begin();
        let mut succ = std::mem::take(&mut self.scratch_succ);
        if !self.alpha.flipped.is_empty() {
            let flipped = std::mem::take(&mut self.alpha.flipped);
            for &a in &flipped {
                self.relink_left(a, w.0, cx);
            }
            self.alpha.flipped = flipped;
            self.alpha.flipped.clear();
        }
        let f = fields(&wme);
        for &a in &amems {
            self.successors(a, &mut succ);
            for &n in &succ {
                self.counters.right_activations += 1;
                match self.nodes[n].kind {
                    Kind::Join(_) => self.join_right(n, w.0, &f, cx),
                    Kind::Neg(_) => self.neg_right(n, &f, cx),
                    _ => {}
                }
            }
        }
        self.scratch_amems = amems;
        self.scratch_succ = succ;
        self.finish_call();
    }

    fn wme_removed(&mut self, w: WmeId, cx: &Ctx) {
        let i = w.0 as usize;
        if !self.known.get(i).copied().unwrap_or(false) {
            return;
        }
        // In no memory (an acceptable-preference WME no rule tests): no token holds it and
        // no node hears of it, so the call changes nothing but the WME's marks.
        if self.alpha.wme_entries.get(i).is_none_or(|&e| e == NONE) && self.toks.by_wme[i] == NONE {
            self.known[i] = false;
            self.doomed[i] = false;
            return;
        }
        self.begin();
        let wme = *cx.wm.wme(w);
        let mut amems = std::mem::take(&mut self.scratch_amems);
        let mut succ = std::mem::take(&mut self.scratch_succ);
        amems.clear();
        self.alpha.remove_wme(w, &wme, &mut amems);
        while self.toks.by_wme[i] != NONE {
            let t = self.toks.by_wme[i];
            self.delete_subtree(t, cx);
        }
        if !self.alpha.flipped.is_empty() {
            let flipped = std::mem::take(&mut self.alpha.flipped);
            for &a in &flipped {
                self.unlink_left(a, cx);
            }
            self.alpha.flipped = flipped;
            self.alpha.flipped.clear();
        }
        let f = fields(&wme);
        for &a in &amems {
            self.successors(a, &mut succ);
            for &n in &succ {
                if let Kind::Neg(_) = self.nodes[n].kind {
                    self.neg_removed(n, &f, cx);
                }
            }
        }
        self.known[i] = false;
        self.doomed[i] = false;
        self.scratch_amems = amems;
        self.scratch_succ = succ;
        self.finish_call();
    }
}

impl Matcher for Rete {
    fn add_rule(&mut self, rule: Rule, ctx: &Ctx) -> RuleId {
        self.begin();
        let id = self.build(rule, ctx);
        self.finish_call();
        id
    }

    fn remove_rule(&mut self, id: RuleId, ctx: &Ctx) {
        self.begin();
        self.excise(id, ctx);
        self.finish_call();
    }

    fn add_wme(&mut self, w: WmeId, ctx: &Ctx) {
        self.wme_added(w, ctx);
    }

    fn remove_wme(&mut self, w: WmeId, ctx: &Ctx) {
        self.wme_removed(w, ctx);
    }

    fn will_remove(&mut self, w: WmeId) {
        let i = w.0 as usize;
        if !self.known.get(i).copied().unwrap_or(false) || self.doomed[i] {
            return;
        }
        self.doomed[i] = true;
        // Its tokens and everything built on them will go with it: mark them, so that
        // a new WME joining one of them does not build on it.
        let mut stack = std::mem::take(&mut self.scratch_tokens);
        stack.clear();
        let mut t = self.toks.by_wme[i];
        while t != NONE {
            stack.push(t);
            t = self.toks.pool[t].wme_next;
        }
        while let Some(t) = stack.pop() {
            let tok = &mut self.toks.pool[t];
            tok.epoch = DOOMED;
            let mut c = tok.first_child;
            while c != NONE {
                stack.push(c);
                c = self.toks.pool[c].next_sib;
            }
        }
        self.scratch_tokens = stack;
    }

    fn take_changes(&mut self, out: &mut Vec<MatchChange>) {
        out.append(&mut self.changes);
        self.mark = 0;
    }

    fn has_changes(&self) -> bool {
        !self.changes.is_empty()
    }

    fn set_multi_attribute(&mut self, attr: crate::wm::Symbol, n: u32) {
        Rete::set_multi_attribute(self, attr, n);
    }

    fn set_single_valued(&mut self, attr: crate::wm::Symbol, single: bool) {
        Rete::set_single_valued(self, attr, single);
    }

    fn set_flag_attribute(&mut self, attr: crate::wm::Symbol, flag: bool) {
        Rete::set_flag_attribute(self, attr, flag);
    }

    fn describe(&self, rule: RuleId, syms: &crate::wm::Symbols) -> Option<String> {
        Some(Rete::describe(self, rule, syms))
    }

    fn network_stats(&self) -> Option<String> {
        Some(self.stats().to_string())
    }

    fn match_set(&self, rule: RuleId) -> Vec<Token> {
        let Some(Some(p)) = self.prods.get(rule.0 as usize) else {
            return Vec::new();
        };
        self.memory(p.pnode)
            .into_iter()
            .map(|t| Token {
                wmes: self.token_wmes(p.pnode, t),
            })
            .collect()
    }
}
