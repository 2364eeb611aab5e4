//! The RETE matcher: alpha and beta networks that turn WME changes into match-set changes.
//!
//! # Brief overview
//! A [`Rule`] (from [`compile::compile_lhs`]) is added to a [`Matcher`]; WME additions and
//! removals are fed in; the matcher reports [`MatchChange`]s — an instantiation
//! ([`Token`]: the WMEs matched by the rule's top-level positive patterns, in rule order)
//! asserted or retracted. The matcher only matches: support, preferences and goals are the
//! kernel's (`rete/` knows nothing of operators).
//!
//! Two matchers implement the trait: the RETE (Doorenbos's network with hashed joins) and
//! [`naive::NaiveMatcher`], a brute-force specification used by the differential tests.

mod alpha;
pub mod bench;
mod beta;
mod bucket;
mod build;
mod check;
pub mod compile;
pub mod cond;
mod describe;
mod join;
pub mod naive;
mod ncc;
mod negative;
mod network;
mod order;
mod pnode;
mod remove;
mod stats;
pub(crate) mod store;
mod token;

pub use cond::{Cond, Operand, Pattern, Rel, Rule, Test, Var};
pub use network::Rete;
pub use stats::{Counters, Stats};

use crate::wm::{Symbol, Symbols, WmeId, WorkingMemory};

/// A rule's handle in a matcher.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct RuleId(pub u32);

/// An instantiation's WMEs: one per top-level positive pattern of the rule, in rule order.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Token {
    /// The matched WMEs.
    pub wmes: Box<[WmeId]>,
}

/// The name a matcher gives a match from its assertion to its retraction. A matcher never
/// gives one name twice, so a consumer can find what it made of a match by this alone,
/// whatever became of the WMEs' slots meanwhile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MatchId(pub u64);

/// A change of a rule's match set.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum MatchChange {
    /// A new instantiation.
    Assert {
        /// The rule.
        rule: RuleId,
        /// Its WMEs.
        token: Token,
        /// Its name until it is retracted.
        id: MatchId,
    },
    /// An instantiation that no longer matches.
    Retract {
        /// The rule.
        rule: RuleId,
        /// Its WMEs (as they were asserted).
        token: Token,
        /// The name it was asserted with.
        id: MatchId,
    },
}

impl MatchChange {
    /// The change without the matcher's name for the match: whether it asserts, the rule
    /// and the WMEs (what two matchers must agree on).
    pub fn content(&self) -> (bool, RuleId, &Token) {
        match self {
            MatchChange::Assert { rule, token, .. } => (true, *rule, token),
            MatchChange::Retract { rule, token, .. } => (false, *rule, token),
        }
    }
}

/// What a matcher may read: working memory and the symbol table.
#[derive(Clone, Copy)]
pub struct Ctx<'a> {
    /// Working memory.
    pub wm: &'a WorkingMemory,
    /// The symbol table (goal and impasse marks, string order).
    pub syms: &'a Symbols,
    /// A WME to treat as absent (used while removing it).
    pub hide: Option<WmeId>,
}

impl<'a> Ctx<'a> {
    /// A view of working memory.
    pub fn new(wm: &'a WorkingMemory, syms: &'a Symbols) -> Ctx<'a> {
        Ctx {
            wm,
            syms,
            hide: None,
        }
    }
}

/// A production matcher. Protocol: call [`Matcher::add_wme`] after adding a WME to
/// working memory and [`Matcher::remove_wme`] before removing it; collect the resulting
/// changes with [`Matcher::take_changes`]. The order of changes is deterministic.
pub trait Matcher {
    /// Add a rule; its matches against the current working memory are reported as asserts.
    fn add_rule(&mut self, rule: Rule, ctx: &Ctx) -> RuleId;
    /// Excise a rule; its instantiations are reported as retracts.
    fn remove_rule(&mut self, id: RuleId, ctx: &Ctx);
    /// A WME was added to working memory.
    fn add_wme(&mut self, w: WmeId, ctx: &Ctx);
    /// A WME is about to be removed from working memory (it is still there).
    fn remove_wme(&mut self, w: WmeId, ctx: &Ctx);
    /// Working memory will remove `w` after the additions now being made (Soar adds a
    /// phase's new WMEs before it removes the phase's removals). A matcher may skip the
    /// partial matches through `w` that those additions would build and the removal
    /// would take straight back, so long as what it reports is the same net of such
    /// assert-then-retract pairs. The mark ends when `w` is removed.
    fn will_remove(&mut self, _w: WmeId) {}
    /// Move the pending changes to `out`.
    fn take_changes(&mut self, out: &mut Vec<MatchChange>);
    /// Whether changes wait to be taken (most WME changes complete or break no match; a
    /// consumer asks this before taking and sorting an empty list). The default says yes.
    fn has_changes(&self) -> bool {
        true
    }
    /// The current match set of a rule (for inspection and tests), in no particular order.
    fn match_set(&self, rule: RuleId) -> Vec<Token>;
    /// A hint from `multi-attributes attr n`: objects have about `n` values of `attr`
    /// (the RETE orders joins by it; others ignore it). Give it before adding the rules.
    fn set_multi_attribute(&mut self, _attr: Symbol, _n: u32) {}
    /// A hint from the productions' actions: they keep `attr` single-valued (or no longer
    /// do). Only the join order may change with it. Give it before adding the rules.
    fn set_single_valued(&mut self, _attr: Symbol, _single: bool) {}
    /// A hint from the productions' actions: they step `attr` between constants on one
    /// object (a control flag such as `^state`), or no longer do. Only the join order may
    /// change with it. Give it before adding the rules.
    fn set_flag_attribute(&mut self, _attr: Symbol, _flag: bool) {}
    /// How the matcher holds a rule, for `print --internal` (the RETE: its join order and
    /// nodes); `None` when the matcher has nothing to show.
    fn describe(&self, _rule: RuleId, _syms: &Symbols) -> Option<String> {
        None
    }
    /// The matcher's size and activity so far (the RETE: its nodes, memories and the
    /// right and left activations), for `print --internal`; `None` when it keeps none.
    fn network_stats(&self) -> Option<String> {
        None
    }
}

/// The bindings of an instantiation: each variable bound by a top-level positive pattern
/// with its value (others `None`).
pub fn bindings(rule: &Rule, wmes: &[WmeId], ctx: &Ctx) -> Vec<Option<Symbol>> {
    naive::bindings_of(rule, wmes, ctx)
}
