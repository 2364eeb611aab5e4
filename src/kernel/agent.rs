//! The agent: working memory, the matcher, preference memory and the goal stack as
//! separate values, and the decision cycle that drives them.
//!
//! The phases follow Soar 9.6 (`run_soar.cpp`, `decide.cpp`, `consistency.cpp`):
//! input → propose (i-supported elaboration waves to quiescence) → decide → apply (waves,
//! i-activity before o-activity at each level, the highest active goal first) → output.
//! Match-set changes from the matcher are queued per goal level; within one goal the most
//! recently matched instantiation fires first, as in Soar, which is what makes identifier
//! numbering (`O3`, `O5`, ...) agree with Soar's traces.

use super::exploration::Exploration;
pub(super) use super::pending::Pending;
use super::pending::PendingQueue;
use super::prefs::{ImpasseKind, InstId, Pref, PrefId, Slot, SlotWmes, non_context_values};
use super::production::{Action, DeclaredSupport, PrefType, Production, ProductionError, RhsValue};
use super::rhs::{self, FnCtx, Halt};
use crate::lang::ast;
use crate::rete::store::FxMap;
use crate::rete::{Ctx, MatchChange, MatchId, Matcher, RuleId, Token};
use crate::trace::{Event, Tracer};
use crate::wm::{Symbol, Symbols, WmeId, WorkingMemory};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use std::time::Duration;

/// The phases of a decision cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Input.
    Input,
    /// Proposal.
    Propose,
    /// Decision.
    Decide,
    /// Application.
    Apply,
    /// Output.
    Output,
}

impl Phase {
    /// The phase's name.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Input => "input",
            Phase::Propose => "propose",
            Phase::Decide => "decide",
            Phase::Apply => "apply",
            Phase::Output => "output",
        }
    }
}

/// Kernel settings (`max-elaborations`, `max-goal-depth`, exploration).
#[derive(Clone, Debug)]
pub struct Settings {
    /// Elaboration cycles per phase before the kernel moves on (Soar: 100).
    pub max_elaborations: u32,
    /// Deepest goal stack (Soar: 100).
    pub max_goal_depth: u32,
    /// The phase after which a decision-count run stops (Soar's `stop-phase`).
    pub stop_phase: Phase,
    /// How indifferent candidates are chosen.
    pub exploration: Exploration,
    /// Decide a large non-context slot by the values whose preferences changed (the
    /// default). Off, each decision passes over all of the slot's preferences and WMEs:
    /// the same outcome in the same order, slower; kept for cross-checking.
    pub by_changed_values: bool,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_elaborations: 100,
            max_goal_depth: 100,
            stop_phase: Phase::Apply,
            exploration: Exploration::default(),
            by_changed_values: true,
        }
    }
}

/// Counters, as Soar's `stats` reports them.
#[derive(Clone, Debug, Default, serde::Serialize)]
pub struct Stats {
    /// Decision phases run (what Soar's `stats` calls decisions).
    pub decisions: u64,
    /// Elaboration cycles.
    pub elaboration_cycles: u64,
    /// Elaboration cycles that fired o-supported productions.
    pub pe_cycles: u64,
    /// Production firings.
    pub firings: u64,
    /// WMEs added.
    pub wme_additions: u64,
    /// WMEs removed.
    pub wme_removals: u64,
    /// Largest working memory.
    pub max_wm_size: usize,
    /// Time spent in the kernel.
    #[serde(serialize_with = "secs")]
    pub kernel_time: Duration,
}

fn secs<S: serde::Serializer>(d: &Duration, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64(d.as_secs_f64())
}

/// Why a run stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// `(halt)`.
    Halted,
    /// `(succeeded)`.
    Succeeded,
    /// `(failed)`.
    Failed,
    /// `(interrupt)` or an `:interrupt` production.
    Interrupted,
    /// The requested number of decisions ran.
    DecisionLimit,
    /// The goal stack grew past `max-goal-depth`.
    GoalDepthExceeded,
    /// The environment reported that it is finished.
    EnvironmentDone,
}

#[derive(Clone, Debug)]
pub(super) struct Inst {
    pub(super) prod: usize,
    pub(super) token: Box<[WmeId]>,
    pub(super) level: u32,
    pub(super) prefs: Vec<PrefId>,
    pub(super) o: bool,
    /// Already explored by a goal dependency set (Soar's `GDS_evaluated_already`).
    pub(super) gds_done: bool,
    /// The state it matched in.
    pub(super) goal: Symbol,
}

/// The evaluated fields of a preference an action makes: id, attribute, value, referent.
type MadePref = (Symbol, Symbol, Symbol, Option<Symbol>);

/// An action field's value when it is a constant or a bound variable (most are); `None`
/// when it needs [`Agent::eval_made`] (an unbound variable names a new identifier, a
/// function is called).
#[inline(always)]
fn known_value(v: &RhsValue, b: &[Option<Symbol>]) -> Option<Symbol> {
    match v {
        RhsValue::Const(c) => Some(*c),
        RhsValue::Var(x) => b[*x as usize],
        RhsValue::Call(..) => None,
    }
}

/// The production of each matcher rule. The matcher numbers rules densely from 0, so a
/// vector (probed per match change and per firing) stands in for a hash map.
#[derive(Debug, Default)]
pub(super) struct ByRule(Vec<u32>);

impl ByRule {
    /// The production of `rule`, if it has one.
    #[inline]
    pub(super) fn get(&self, rule: RuleId) -> Option<usize> {
        match self.0.get(rule.0 as usize) {
            Some(&p) if p != u32::MAX => Some(p as usize),
            _ => None,
        }
    }

    /// Record `prod` as `rule`'s production.
    pub(super) fn insert(&mut self, rule: RuleId, prod: usize) {
        let i = rule.0 as usize;
        if self.0.len() <= i {
            self.0.resize(i + 1, u32::MAX);
        }
        self.0[i] = prod as u32;
    }

    /// Forget `rule`.
    pub(super) fn remove(&mut self, rule: RuleId) {
        if let Some(p) = self.0.get_mut(rule.0 as usize) {
            *p = u32::MAX;
        }
    }

    /// The rule whose production is `prod`.
    pub(super) fn rule_of(&self, prod: usize) -> Option<RuleId> {
        self.0
            .iter()
            .position(|&p| p as usize == prod && p != u32::MAX)
            .map(|r| RuleId(r as u32))
    }
}

#[derive(Clone, Debug)]
pub(super) struct Goal {
    pub(super) id: Symbol,
    pub(super) level: u32,
    pub(super) slot: usize,
    /// Architectural WMEs of the state (`^type`, `^superstate`, `^impasse`, ...).
    pub(super) wmes: Vec<WmeId>,
    /// The impasse this state is for (none for the top state).
    pub(super) impasse: ImpasseKind,
    /// `operator` or `state`.
    pub(super) attribute: Option<Symbol>,
    /// `^item` WMEs by value.
    pub(super) items: Vec<(Symbol, WmeId)>,
    /// `^item-count` and `^non-numeric*` WMEs.
    pub(super) counts: Vec<WmeId>,
    /// The goal dependency set: timetags of superstate WMEs that the state's o-supported
    /// WMEs depend on. Removing one removes the state (Soar 9.6's GDS). As in Soar 9.6,
    /// it is made by the first o-supported WME of the state and only then elaborated.
    pub(super) gds: Option<crate::rete::store::FxSet<u64>>,
}

/// Well-known symbols.
#[derive(Clone, Copy, Debug)]
pub struct Known {
    /// `operator`
    pub operator: Symbol,
    /// `name`
    pub name: Symbol,
    /// `state`
    pub state: Symbol,
    /// `nil`
    pub nil: Symbol,
    /// The names on a new state's and its impasse's WMEs, interned once (the kernel makes a
    /// substate every few decisions in agents that subgoal).
    pub(super) arch: ArchNames,
}

/// The attribute and value names of the WMEs the architecture makes for a state.
#[derive(Clone, Copy, Debug)]
pub(super) struct ArchNames {
    pub(super) type_: Symbol,
    pub(super) superstate: Symbol,
    pub(super) reward_link: Symbol,
    pub(super) epmem: Symbol,
    pub(super) smem: Symbol,
    pub(super) command: Symbol,
    pub(super) result: Symbol,
    pub(super) present_id: Symbol,
    pub(super) attribute: Symbol,
    pub(super) impasse: Symbol,
    pub(super) choices: Symbol,
    pub(super) multiple: Symbol,
    pub(super) none: Symbol,
    pub(super) quiescence: Symbol,
    pub(super) t: Symbol,
    pub(super) item: Symbol,
    pub(super) item_count: Symbol,
    pub(super) non_numeric: Symbol,
    pub(super) non_numeric_count: Symbol,
    /// `^impasse` values by kind: tie, conflict, constraint-failure, no-change.
    pub(super) tie: Symbol,
    pub(super) conflict: Symbol,
    pub(super) constraint_failure: Symbol,
    pub(super) no_change: Symbol,
}

impl ArchNames {
    /// Whether `a` is an attribute the architecture puts on states and impasses (some with
    /// several values per state, as `^item`).
    pub(super) fn is_state_attribute(&self, a: Symbol) -> bool {
        [
            self.type_,
            self.superstate,
            self.reward_link,
            self.epmem,
            self.smem,
            self.attribute,
            self.impasse,
            self.choices,
            self.quiescence,
            self.item,
            self.item_count,
            self.non_numeric,
            self.non_numeric_count,
        ]
        .contains(&a)
    }

    fn new(syms: &mut Symbols) -> ArchNames {
        let mut s = |name: &str| syms.str(name);
        ArchNames {
            type_: s("type"),
            superstate: s("superstate"),
            reward_link: s("reward-link"),
            epmem: s("epmem"),
            smem: s("smem"),
            command: s("command"),
            result: s("result"),
            present_id: s("present-id"),
            attribute: s("attribute"),
            impasse: s("impasse"),
            choices: s("choices"),
            multiple: s("multiple"),
            none: s("none"),
            quiescence: s("quiescence"),
            t: s("t"),
            item: s("item"),
            item_count: s("item-count"),
            non_numeric: s("non-numeric"),
            non_numeric_count: s("non-numeric-count"),
            tie: s(ImpasseKind::Tie.symbol()),
            conflict: s(ImpasseKind::Conflict.symbol()),
            constraint_failure: s(ImpasseKind::ConstraintFailure.symbol()),
            no_change: s(ImpasseKind::NoChange.symbol()),
        }
    }

    /// The `^impasse` value of `kind`.
    pub(super) fn impasse_value(&self, kind: ImpasseKind) -> Symbol {
        match kind {
            ImpasseKind::None => self.none,
            ImpasseKind::Tie => self.tie,
            ImpasseKind::Conflict => self.conflict,
            ImpasseKind::ConstraintFailure => self.constraint_failure,
            ImpasseKind::NoChange => self.no_change,
        }
    }
}

/// `Agent::buffered` states.
const BUFFERED_ADD: u8 = 1;
const BUFFERED_REMOVE: u8 = 2;
/// Up to this many slots per identifier, `find_slot` scans the identifier's list.
const FEW_SLOTS: usize = 16;

/// A Soar agent.
pub struct Agent {
    /// The symbol table.
    pub syms: Symbols,
    /// Working memory.
    pub wm: WorkingMemory,
    pub(super) matcher: Box<dyn Matcher>,
    /// Loaded productions (excised ones are `None`).
    pub(super) prods: Vec<Option<Box<Production>>>,
    pub(super) by_rule: ByRule,
    pub(super) by_name: FxMap<String, usize>,
    /// The productions by [`super::duplicate::signature`], to find a duplicate of a new one
    /// (entries of excised productions are dropped when met).
    pub(super) by_signature: FxMap<u64, Vec<usize>>,
    /// Which attributes the productions keep single-valued (a join-order hint).
    pub(super) valued: super::valued::AttrValues,
    /// Instantiations by key (see [`Agent::match_key`]; justifications take odd keys).
    pub(super) insts: FxMap<u64, Inst>,
    /// Numbers justifications (their keys are odd: `2n + 1`; see `match_key`).
    pub(super) next_justification: u64,
    pub(super) pending: PendingQueue,
    pub(super) retractions: Vec<(u64, u32)>,
    /// Storage reused by each pass over `retractions`.
    pub(super) retraction_scratch: Vec<u64>,
    /// Storage reused by each preference phase for the instantiations it fires.
    pub(super) fired_scratch: Vec<u64>,
    /// One instantiation's preferences while they are asserted (storage kept).
    pub(super) pref_scratch: Vec<PrefId>,
    /// The preferences of a slot an o-reject passes over (storage kept).
    reject_scratch: Vec<PrefId>,
    /// The o-supported rejects of one preference phase, in Soar's order (scratch).
    o_reject_scratch: Vec<PrefId>,
    /// The preferences of a substate instantiation while its results are found.
    learn_scratch: Vec<PrefId>,
    /// The records `release_record` frees in turn (storage kept).
    pub(super) release_scratch: Vec<u64>,
    /// The backtrace's sets (`results::grounds`; storage kept).
    pub(super) ground_scratch: super::results::GroundScratch,
    /// Marks reused by each decision of a slot with several values: the values wanted,
    /// the values its WMEs already have.
    pub(super) slot_marks: (super::prefs::Marks, super::prefs::Marks),
    pub(super) prefs: Vec<Option<Pref>>,
    pub(super) free_prefs: Vec<u32>,
    /// Per goal level (by level): its preferences in temporary memory, for removing it.
    pub(super) level_prefs: Vec<super::prefs::LevelPrefs>,
    pub(super) slots: Vec<Slot>,
    /// `(id, attr)` → slot, for the identifiers with more than `FEW_SLOTS` slots only.
    pub(super) slot_index: FxMap<(Symbol, Symbol), usize>,
    /// Non-context slots whose preferences changed, to decide (oldest first).
    pub(super) changed_slots: Vec<usize>,
    /// Context slots whose preferences changed, for their acceptable-preference WMEs
    /// (Soar's `context_slots_with_changed_accept_prefs`, taken newest first).
    pub(super) changed_context_slots: Vec<usize>,
    /// Slots emptied and unlinked from `slot_index`, for reuse: a slot exists only while it
    /// holds preferences or WMEs (as in Soar), so memory stays flat over long runs.
    pub(super) free_slots: Vec<usize>,
    pub(super) goals: Vec<Goal>,
    /// Per removed state, the WMEs its removal left for the ownership pass, in the order
    /// Soar's garbage collection of the state takes them out (see `Agent::remove_goals_from`).
    pub(super) goal_garbage: Vec<(Symbol, Vec<WmeId>)>,
    pub(super) id_level: Vec<u32>,
    pub(super) add_buffer: Vec<WmeId>,
    pub(super) remove_buffer: Vec<WmeId>,
    /// The buffers' spare storage: `flush_wm` swaps a round's buffers out for these and
    /// gives them back empty, so a run does not allocate two buffers per round.
    spare_buffers: (Vec<WmeId>, Vec<WmeId>),
    /// Scratch lists of `decide_slot_values` (values wanted; WMEs gone).
    slot_scratch: (Vec<(Symbol, PrefId)>, Vec<WmeId>),
    /// Scratch lists of `sync_acceptable_wmes` (values wanted; WMEs gone or made).
    sync_scratch: (Vec<Symbol>, Vec<(Symbol, WmeId)>),
    /// The bindings of the instantiation being fired (kept for the next firing).
    bind_scratch: Vec<Option<Symbol>>,
    /// The argument values of the RHS function being called (scratch).
    call_args: Vec<Symbol>,
    /// Per WME (by arena index): in the add buffer (1), the remove buffer (2) or neither
    /// (0), so that buffering stays constant-time when a phase changes thousands of WMEs.
    pub(super) buffered: Vec<u8>,
    pub(super) highest_changed: Option<u32>,
    /// Settings.
    pub settings: Settings,
    /// Counters.
    pub stats: Stats,
    /// Where trace events go.
    pub tracer: Tracer,
    pub(super) rng: ChaCha8Rng,
    pub(super) gensym: u64,
    pub(super) halt: Option<Halt>,
    pub(super) phase: Phase,
    pub(super) e_cycles_this_phase: u32,
    /// Well-known symbols.
    pub known: Known,
    /// `I2`, the input link.
    pub input_link: Symbol,
    /// `I3`, the output link.
    pub output_link: Symbol,
    pub(super) changes: Vec<MatchChange>,
    /// The goal stack outgrew `max-goal-depth`.
    pub(super) goal_depth_exceeded: bool,
    /// Justifications made while firing, to assert with the instantiations that fired.
    pub(super) new_justifications: Vec<u64>,
    /// Justifications (instantiation keys) with a negated condition on an identifier.
    pub(super) neg_watch: FxMap<Symbol, Vec<u64>>,
    /// Justifications (instantiation keys) by the timetags of their grounds.
    pub(super) justified_by: FxMap<u64, Vec<u64>>,
    /// Live justifications by a hash of what they are (grounds, negations, results; see
    /// `results::justification_signature`): a new one that duplicates one of them
    /// replaces it, as Soar 9.6 does.
    pub(super) justifications_by_signature: FxMap<u64, Vec<u64>>,
    /// Each live justification's signature (its key in `justifications_by_signature`).
    pub(super) signature_of_justification: FxMap<u64, u64>,
    /// What substate instantiations matched, for backtracing (see `results.rs`).
    pub(super) records: FxMap<u64, super::results::Record>,
    /// The slots of each identifier, with their attributes: most identifiers have a few,
    /// so finding `(id ^attr)`'s slot is a short scan of one list instead of a probe into
    /// `slot_index` (see [`Agent::find_slot`]).
    pub(super) slots_of: super::by_id::ById<(Symbol, usize)>,
    /// The WMEs of each identifier.
    pub(super) wmes_of: super::by_id::ById<WmeId>,
    /// Per WME (by arena index): its position in its identifier's `wmes_of` list, so that
    /// removing one of the thousands of WMEs of a state is constant-time.
    pub(super) wme_pos: Vec<u32>,
    /// WMEs the environment added (it removes them itself).
    pub(super) inputs: crate::rete::store::FxSet<WmeId>,
    /// Ownership state by identifier number (see `ownership.rs`).
    pub(super) own: Vec<super::ownership::Own>,
    pub(super) unknown_level: Vec<Symbol>,
    pub(super) disconnected: Vec<Symbol>,
    pub(super) collecting: bool,
    /// Collected identifiers whose table entries are free once the WME buffers are flushed.
    pub(super) release_queue: Vec<Symbol>,
    /// Whole decision cycles completed (through the output phase).
    pub(super) cycles: u64,
    /// Buffers of the ownership pass, kept between calls.
    pub(super) own_scratch: super::ownership::OwnScratch,
    /// Warnings produced while running (bad RHS calls, max elaborations).
    pub warnings: Vec<String>,
}

impl Agent {
    /// A new agent with Soar's top state, matching with `matcher`, seeded with `seed`.
    pub fn with_matcher(matcher: Box<dyn Matcher>, seed: u64) -> Agent {
        let mut syms = Symbols::new();
        let known = Known {
            operator: syms.str("operator"),
            name: syms.str("name"),
            state: syms.str("state"),
            nil: syms.str("nil"),
            arch: ArchNames::new(&mut syms),
        };
        let mut a = Agent {
            syms,
            wm: WorkingMemory::new(),
            matcher,
            prods: Vec::new(),
            by_rule: ByRule::default(),
            by_name: FxMap::default(),
            by_signature: FxMap::default(),
            insts: FxMap::default(),
            next_justification: 1,
            pending: PendingQueue::default(),
            retractions: Vec::new(),
            retraction_scratch: Vec::new(),
            fired_scratch: Vec::new(),
            pref_scratch: Vec::new(),
            reject_scratch: Vec::new(),
            o_reject_scratch: Vec::new(),
            learn_scratch: Vec::new(),
            release_scratch: Vec::new(),
            ground_scratch: Default::default(),
            slot_marks: Default::default(),
            prefs: Vec::new(),
            free_prefs: Vec::new(),
            level_prefs: Vec::new(),
            slots: Vec::new(),
            slot_index: FxMap::default(),
            changed_slots: Vec::new(),
            changed_context_slots: Vec::new(),
            goals: Vec::new(),
            goal_garbage: Vec::new(),
            id_level: Vec::new(),
            add_buffer: Vec::new(),
            remove_buffer: Vec::new(),
            spare_buffers: Default::default(),
            slot_scratch: Default::default(),
            sync_scratch: Default::default(),
            bind_scratch: Vec::new(),
            call_args: Vec::new(),
            buffered: Vec::new(),
            highest_changed: None,
            settings: Settings::default(),
            valued: Default::default(),
            stats: Stats::default(),
            tracer: Tracer::silent(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            gensym: 0,
            halt: None,
            phase: Phase::Input,
            e_cycles_this_phase: 0,
            known,
            input_link: known.nil,
            output_link: known.nil,
            changes: Vec::new(),
            goal_depth_exceeded: false,
            justified_by: FxMap::default(),
            justifications_by_signature: FxMap::default(),
            signature_of_justification: FxMap::default(),
            neg_watch: FxMap::default(),
            records: FxMap::default(),
            new_justifications: Vec::new(),
            slots_of: Default::default(),
            wmes_of: Default::default(),
            wme_pos: Vec::new(),
            free_slots: Vec::new(),
            inputs: Default::default(),
            own: Vec::new(),
            unknown_level: Vec::new(),
            disconnected: Vec::new(),
            collecting: false,
            release_queue: Vec::new(),
            cycles: 0,
            own_scratch: Default::default(),
            warnings: Vec::new(),
        };
        a.create_goal(None, ImpasseKind::None, None, &[]);
        let s1 = a.goals[0].id;
        let io = a.new_id('I', 1);
        let il = a.new_id('I', 1);
        let ol = a.new_id('I', 1);
        let (io_s, il_s, ol_s) = (
            a.syms.str("io"),
            a.syms.str("input-link"),
            a.syms.str("output-link"),
        );
        let w1 = a.wm_add(s1, io_s, io, false);
        let w2 = a.wm_add(io, il_s, il, false);
        let w3 = a.wm_add(io, ol_s, ol, false);
        a.goals[0].wmes.extend([w1, w2, w3]);
        a.input_link = il;
        a.output_link = ol;
        a.flush_wm();
        a
    }

    /// A new agent using the RETE.
    pub fn new(seed: u64) -> Agent {
        Agent::with_matcher(Box::new(crate::rete::Rete::new()), seed)
    }

    /// Re-seed the random generator (Soar's `srand`).
    pub fn srand(&mut self, seed: u64) {
        self.rng = ChaCha8Rng::seed_from_u64(seed);
    }

    /// The top state (`S1`).
    pub fn top_state(&self) -> Symbol {
        self.goals[0].id
    }

    /// The state identifiers from the top down.
    pub fn goal_stack(&self) -> Vec<Symbol> {
        self.goals.iter().map(|g| g.id).collect()
    }

    /// The selected operator of the state at depth `level` (1 = top), if any.
    pub fn selected_operator(&self, level: u32) -> Option<Symbol> {
        let g = self.goals.get(level as usize - 1)?;
        self.slots[g.slot].wmes.first().map(|(v, _)| *v)
    }

    /// How the run stopped, if a right-hand side asked it to.
    pub fn halted(&self) -> Option<Halt> {
        self.halt
    }

    /// The loaded productions.
    pub fn productions(&self) -> impl Iterator<Item = &Production> {
        self.prods.iter().flatten().map(|p| &**p)
    }

    /// A production by name.
    pub fn production(&self, name: &str) -> Option<&Production> {
        self.by_name
            .get(name)
            .and_then(|&i| self.prods[i].as_deref())
    }

    /// The current match set of a production: each instantiation's WMEs.
    pub fn matches(&self, name: &str) -> Vec<Token> {
        let Some(&i) = self.by_name.get(name) else {
            return vec![];
        };
        let rule = self.rule_of(i);
        self.matcher.match_set(rule)
    }

    /// How the matcher holds a production (Soar's `print --internal`): for the RETE, the
    /// join order it chose and each node's live and total token counts.
    pub fn describe(&self, name: &str) -> Option<String> {
        let &i = self.by_name.get(name)?;
        self.matcher.describe(self.rule_of(i), &self.syms)
    }

    /// The matcher's size and activity so far (see [`Matcher::network_stats`]).
    pub fn network_stats(&self) -> Option<String> {
        self.matcher.network_stats()
    }

    pub(super) fn rule_of(&self, prod: usize) -> RuleId {
        self.by_rule.rule_of(prod).expect("rule of production")
    }

    pub(super) fn new_id(&mut self, letter: char, level: u32) -> Symbol {
        let s = self.syms.new_id(letter);
        if let Some(i) = s.as_id() {
            let i = i as usize;
            if self.id_level.len() <= i {
                self.id_level.resize(i + 1, 0);
            }
            self.id_level[i] = level;
            // A reused table entry starts afresh (its `from` list keeps its storage).
            if let Some(o) = self.own.get_mut(i) {
                let mut from = std::mem::take(&mut o.from);
                from.clear();
                *o = super::ownership::Own {
                    from,
                    ..Default::default()
                };
            }
        }
        s
    }

    /// Goal level of an identifier (0 for constants and unknown ones).
    pub fn level_of(&self, s: Symbol) -> u32 {
        match s.as_id() {
            Some(i) => self.id_level.get(i as usize).copied().unwrap_or(0),
            None => 0,
        }
    }

    // ----- productions -----

    /// Add (or replace, as Soar does with a duplicate name) a production. `Ok(Some(name))`:
    /// it was not added, being a duplicate of production `name` (Soar ignores it so).
    pub fn add_production(
        &mut self,
        p: &ast::Production,
    ) -> Result<Option<String>, ProductionError> {
        let prod = Production::compile(p, &mut self.syms)?;
        self.valued.note(&prod, &self.syms);
        Ok(self.add_compiled(prod))
    }

    /// Add a compiled production whose actions [`AttrValues`](super::valued::AttrValues)
    /// has noted (replacing one of the same name), unless it is a duplicate of one already
    /// loaded under another name (see [`super::duplicate`]): then nothing is added and the
    /// other's name comes back.
    pub(super) fn add_compiled(&mut self, prod: Production) -> Option<String> {
        if self.by_name.contains_key(&prod.name) {
            self.excise(&prod.name);
        }
        let signature = super::duplicate::signature(&prod);
        if let Some(list) = self.by_signature.get_mut(&signature) {
            let prods = &self.prods;
            list.retain(|&i| prods[i].is_some());
            if let Some(other) = list
                .iter()
                .filter_map(|&i| prods[i].as_deref())
                .find(|q| super::duplicate::same(&prod, q))
            {
                return Some(other.name.clone());
            }
        }
        // The join order's hint: what the productions noted so far do with the attributes
        // this one tests. The architecture's own state attributes never count.
        for a in super::valued::tested_attributes(&prod) {
            let single =
                !self.known.arch.is_state_attribute(a) && self.valued.is_single(&self.syms, a);
            self.matcher.set_single_valued(a, single);
            let flag = !self.known.arch.is_state_attribute(a) && self.valued.is_flag(&self.syms, a);
            self.matcher.set_flag_attribute(a, flag);
        }
        let idx = self.prods.len();
        let rule = prod.lhs.clone();
        self.by_name.insert(prod.name.clone(), idx);
        self.by_signature.entry(signature).or_default().push(idx);
        self.prods.push(Some(Box::new(prod)));
        let ctx = Ctx::new(&self.wm, &self.syms);
        let id = self.matcher.add_rule(rule, &ctx);
        self.by_rule.insert(id, idx);
        self.take_matches();
        None
    }

    /// Excise a production: its instantiations retract. Returns whether it existed.
    pub fn excise(&mut self, name: &str) -> bool {
        let Some(idx) = self.by_name.remove(name) else {
            return false;
        };
        let rule = self.rule_of(idx);
        let ctx = Ctx::new(&self.wm, &self.syms);
        self.matcher.remove_rule(rule, &ctx);
        self.take_matches();
        // Retract its instantiations now (as Soar's excise does).
        let insts: Vec<u64> = self
            .insts
            .iter()
            .filter(|(_, i)| i.prod == idx)
            .map(|(k, _)| *k)
            .collect();
        for k in insts {
            self.retract_instantiation(k);
        }
        self.retractions.retain(|(k, _)| self.insts.contains_key(k));
        self.by_rule.remove(rule);
        self.prods[idx] = None;
        self.flush_wm();
        true
    }

    // ----- working memory -----

    pub(super) fn wm_add(
        &mut self,
        id: Symbol,
        attr: Symbol,
        value: Symbol,
        acceptable: bool,
    ) -> WmeId {
        let w = self.wm.add(id, attr, value, acceptable);
        self.add_buffer.push(w);
        self.set_buffered(w, BUFFERED_ADD);
        self.stats.wme_additions += 1;
        let pos = self.wmes_of.get(&id).map_or(0, |l| l.len()) as u32;
        self.wmes_of.push(id, w);
        let i = w.0 as usize;
        if self.wme_pos.len() <= i {
            self.wme_pos.resize(i + 1, 0);
        }
        self.wme_pos[i] = pos;
        self.link_added(Some(id), value);
        w
    }

    /// Trace the addition of WME `w` at watch 4. Soar prints additions when it hands them
    /// to the RETE (`do_buffered_wm_changes`), newest first, not when it makes them.
    #[inline]
    fn trace_wme_added(&mut self, w: WmeId) {
        if self.tracer.wants(4) {
            self.emit_wme_added(w);
        }
    }

    #[cold]
    fn emit_wme_added(&mut self, w: WmeId) {
        let e = Event::Wme {
            add: true,
            timetag: self.wm.wme(w).timetag(),
            text: self.wme_text(w),
        };
        self.tracer.emit(&e);
    }

    fn set_buffered(&mut self, w: WmeId, state: u8) {
        let i = w.0 as usize;
        if self.buffered.len() <= i {
            self.buffered.resize(i + 1, 0);
        }
        self.buffered[i] = state;
    }

    fn buffered(&self, w: WmeId) -> u8 {
        self.buffered.get(w.0 as usize).copied().unwrap_or(0)
    }

    pub(super) fn wm_remove(&mut self, w: WmeId) {
        let state = self.buffered(w);
        if state == BUFFERED_REMOVE {
            return;
        }
        let (id, value) = {
            let x = self.wm.wme(w);
            (x.id, x.value)
        };
        if let Some(ws) = self.wmes_of.get_mut(&id) {
            let i = self.wme_pos[w.0 as usize] as usize;
            if ws.get(i) == Some(&w) {
                ws.swap_remove(i);
                if let Some(&moved) = ws.get(i) {
                    self.wme_pos[moved.0 as usize] = i as u32;
                }
            }
            if ws.is_empty() {
                self.wmes_of.remove(&id);
                // The environment's last WME on a collected identifier: its entry can go.
                if let Some(i) = id.as_id()
                    && self.own.get(i as usize).is_some_and(|o| o.collected)
                {
                    self.release_if_unheld(id);
                }
            }
        }
        self.link_removed(Some(id), value);
        if state == BUFFERED_ADD
            && let Some(pos) = self.add_buffer.iter().rposition(|x| *x == w)
        {
            self.add_buffer.remove(pos);
            self.set_buffered(w, 0);
            // Made and taken back before the matcher saw it: both changes are traced.
            self.trace_wme_added(w);
            if self.tracer.wants(4) {
                let e = Event::Wme {
                    add: false,
                    timetag: self.wm.wme(w).timetag(),
                    text: self.wme_text(w),
                };
                self.tracer.emit(&e);
            }
            self.wm.remove(w);
            self.stats.wme_removals += 1;
            return;
        }
        self.remove_buffer.push(w);
        self.set_buffered(w, BUFFERED_REMOVE);
    }

    /// Apply buffered WME changes to the matcher (Soar's `do_buffered_wm_changes`).
    pub(super) fn flush_wm(&mut self) {
        if !self.goal_garbage.is_empty() {
            self.collect_goal_garbage(None);
        }
        while !self.add_buffer.is_empty() || !self.remove_buffer.is_empty() {
            // Soar's order: this round's additions, then its removals. Told what will go,
            // the matcher need not build the matches the removals would take back.
            for &w in &self.remove_buffer {
                self.matcher.will_remove(w);
            }
            let (mut adds, mut removes) = std::mem::take(&mut self.spare_buffers);
            std::mem::swap(&mut adds, &mut self.add_buffer);
            for &w in adds.iter().rev() {
                self.set_buffered(w, 0);
                self.trace_wme_added(w);
                self.check_negations(w);
                let ctx = Ctx::new(&self.wm, &self.syms);
                self.matcher.add_wme(w, &ctx);
                self.take_matches();
            }
            std::mem::swap(&mut removes, &mut self.remove_buffer);
            for &w in removes.iter().rev() {
                self.set_buffered(w, 0);
                let Some(wme) = self.wm.get(w) else { continue };
                let tt = wme.timetag();
                // A justification whose ground goes retracts (at its goal's level).
                if !self.justified_by.is_empty()
                    && let Some(deps) = self.justified_by.remove(&tt)
                {
                    for k in deps {
                        if self.insts.contains_key(&k) {
                            let level = self.retraction_level(k);
                            if !self.retractions.iter().any(|r| r.0 == k) {
                                self.retractions.push((k, level));
                            }
                        }
                    }
                }
                if self.tracer.wants(4) {
                    let e = Event::Wme {
                        add: false,
                        timetag: tt,
                        text: self.wme_text(w),
                    };
                    self.tracer.emit(&e);
                }
                let ctx = Ctx::new(&self.wm, &self.syms);
                self.matcher.remove_wme(w, &ctx);
                // Retracted tokens still name the WME: read their timetags first.
                self.take_matches();
                self.wm.remove(w);
                self.stats.wme_removals += 1;
            }
            adds.clear();
            removes.clear();
            self.spare_buffers = (adds, removes);
        }
        self.stats.max_wm_size = self.stats.max_wm_size.max(self.wm.len());
        if !self.release_queue.is_empty() {
            self.release_queued_ids();
        }
    }

    /// A WME was added to a non-context slot on the strength of preference `cand`: if it
    /// is o-supported and made in a substate whose goal dependency set does not exist yet,
    /// make that set and fill it with the superstate WMEs the WME depends on (Soar 9.6's
    /// `decide_non_context_slot` and `elaborate_gds`; later o-supported WMEs of the same
    /// state leave the set as it is, as in Soar 9.6).
    pub(super) fn gds_for_new_wme(&mut self, s: usize, cand: PrefId) {
        let p = self.pref(cand);
        if !p.o_supported || p.level <= 1 {
            return;
        }
        let level = p.level;
        let g = level as usize - 1;
        if g >= self.goals.len() || self.goals[g].gds.is_some() {
            return;
        }
        self.goals[g].gds = Some(Default::default());
        // The candidate and the acceptable preferences after it, from the same level.
        let list = self.slots[s].of(PrefType::Acceptable);
        let at = list.iter().position(|q| *q == cand).unwrap_or(0);
        let mut roots = Vec::new();
        for q in list.iter().skip(at) {
            let q = self.pref(*q);
            if q.level == level
                && let Some(i) = q.inst
                && let Some(inst) = self.insts.get(&i.key())
                && !inst.gds_done
                && !roots.contains(&i.key())
            {
                roots.push(i.key());
            }
        }
        for k in &roots {
            self.insts.get_mut(k).expect("inst").gds_done = true;
        }
        self.elaborate_gds(roots, g);
    }

    /// Soar's `elaborate_gds`: add to goal `g`'s dependency set the superstate WMEs the
    /// instantiations `stack` tested, following local i-supported WMEs back to the
    /// instantiations that made them.
    fn elaborate_gds(&mut self, mut stack: Vec<u64>, g: usize) {
        while let Some(k) = stack.pop() {
            let Some(inst) = self.insts.get(&k) else {
                continue;
            };
            let level = inst.level;
            let token = inst.token.clone();
            for w in token.iter() {
                let Some(wme) = self.wm.get(*w) else { continue };
                let (tt, id, attr, value) = (wme.timetag(), wme.id, wme.attr, wme.value);
                let wl = self.level_of(id);
                let pref = self.supporting_pref(*w, level);
                if pref.is_none() || wl < level {
                    if wl != 0 && wl < self.goals[g].level {
                        self.goals[g].gds.get_or_insert_default().insert(tt);
                    }
                    continue;
                }
                let pref = pref.expect("pref");
                if self.pref(pref).o_supported || level == 1 {
                    continue;
                }
                let Some(s) = self.find_slot(id, attr) else {
                    continue;
                };
                let cands: Vec<(u64, u32)> = self.slots[s]
                    .of(PrefType::Acceptable)
                    .iter()
                    .map(|q| self.pref(*q))
                    .filter(|q| q.value == value)
                    .filter_map(|q| q.inst.map(|i| (i.key(), q.level)))
                    .collect();
                for (i, l) in cands {
                    if let Some(inst) = self.insts.get_mut(&i)
                        && !inst.gds_done
                    {
                        inst.gds_done = true;
                        if l <= level {
                            stack.push(i);
                        }
                    }
                }
            }
        }
    }

    /// A WME of a non-context slot (or an input WME) is about to go: if it is in the goal
    /// dependency set of a state, remove that state and all below it (Soar's
    /// `gds_invalid_so_remove_goal`), and have the state above decide again.
    pub(super) fn gds_check_removal(&mut self, w: WmeId) {
        // Without a substate's dependency set there is nothing to check (and the WME,
        // often long out of cache, need not be read).
        if !self.goals.iter().skip(1).any(|g| g.gds.is_some()) {
            return;
        }
        let Some(wme) = self.wm.get(w) else { return };
        let tt = wme.timetag();
        let Some(g) = (1..self.goals.len())
            .find(|g| self.goals[*g].gds.as_ref().is_some_and(|s| s.contains(&tt)))
        else {
            return;
        };
        let above = self.goals[g - 1].level;
        let highest = match self.highest_changed {
            Some(h) if h < self.goals[g].level => h,
            Some(_) => above,
            None => {
                let s = self.goals[g - 1].slot;
                self.slots[s].changed = true;
                above
            }
        };
        self.remove_goals_from(g);
        self.highest_changed = Some(highest);
    }

    /// Text of a WME, `(S1 ^name hanoi)`.
    pub fn wme_text(&self, w: WmeId) -> String {
        let w = self.wm.wme(w);
        format!(
            "({} ^{} {}{})",
            self.syms.display(w.id),
            self.syms.display(w.attr),
            self.syms.display(w.value),
            if w.acceptable() { " +" } else { "" }
        )
    }

    /// Add a WME from outside (the input link), effective at once.
    pub fn add_input(&mut self, id: Symbol, attr: Symbol, value: Symbol) -> WmeId {
        let w = self.wm_add(id, attr, value, false);
        self.inputs.insert(w);
        self.flush_wm();
        w
    }

    /// Remove a WME added with [`Agent::add_input`].
    pub fn remove_input(&mut self, w: WmeId) {
        self.inputs.remove(&w);
        self.gds_check_removal(w);
        self.wm_remove(w);
        self.flush_wm();
    }

    /// The WMEs whose identifier is `id`: `(attribute, value, wme)` in timetag order
    /// (what an environment reads under the output link).
    pub fn children(&self, id: Symbol) -> Vec<(Symbol, Symbol, WmeId)> {
        let mut v: Vec<(u64, Symbol, Symbol, WmeId)> = self
            .wmes_of
            .get(&id)
            .into_iter()
            .flatten()
            .map(|&i| (i, self.wm.wme(i)))
            .filter(|(_, w)| !w.acceptable())
            .map(|(i, w)| (w.timetag(), w.attr, w.value, i))
            .collect();
        v.sort_by_key(|x| x.0);
        v.into_iter().map(|(_, a, b, c)| (a, b, c)).collect()
    }

    /// A new identifier for input structures (level 1).
    pub fn new_input_id(&mut self, letter: char) -> Symbol {
        let s = self.new_id(letter, 1);
        if let Some(i) = s.as_id() {
            let i = i as usize;
            if self.own.len() <= i {
                self.own.resize(i + 1, Default::default());
            }
            self.own[i].pinned = true;
        }
        s
    }

    // ----- match set changes -----

    #[inline]
    pub(super) fn take_matches(&mut self) {
        if self.matcher.has_changes() {
            self.queue_matches();
        }
    }

    /// Take the matcher's changes: queue the new matches, retract what lost its match.
    fn queue_matches(&mut self) {
        let mut changes = std::mem::take(&mut self.changes);
        self.matcher.take_changes(&mut changes);
        // Soar's RETE activates the productions added last first when one WME change
        // completes several matches; its match lists are then fired newest first. Order
        // the matches of one change the same way, whatever order the matcher found them in,
        // so that instantiations fire (and name new identifiers) in Soar's order.
        changes.sort_by_key(|c| match c {
            MatchChange::Retract { .. } => (0, u32::MAX),
            MatchChange::Assert { rule, .. } => (1, u32::MAX - self.load_order(*rule)),
        });
        for c in changes.drain(..) {
            match c {
                MatchChange::Assert { rule, token, id } => {
                    let Some(prod) = self.by_rule.get(rule) else {
                        continue;
                    };
                    let level = self.match_level(&token.wmes);
                    let o = self.classify(prod, &token);
                    self.pending.push(Pending {
                        rule,
                        token: token.wmes,
                        id,
                        level,
                        o,
                    });
                }
                MatchChange::Retract { id, .. } => {
                    if let Some(pos) = self.pending.find(id) {
                        self.pending.take(pos);
                    } else {
                        let k = Self::match_key(id);
                        if let Some(i) = self.insts.get(&k) {
                            let level = self.retraction_level_of(i);
                            self.retractions.push((k, level));
                        }
                    }
                }
            }
        }
        self.changes = changes;
    }

    /// The goal level an instantiation's retraction belongs to: its state's, or 0 (Soar's
    /// nil-goal retractions) when that state is gone.
    pub(super) fn retraction_level(&self, k: u64) -> u32 {
        self.retraction_level_of(&self.insts[&k])
    }

    /// [`Agent::retraction_level`] of an instantiation at hand.
    fn retraction_level_of(&self, i: &Inst) -> u32 {
        match self.goals.get(i.level as usize - 1) {
            Some(g) if g.id == i.goal => i.level,
            _ => 0,
        }
    }

    /// The position of a rule's production in load order.
    fn load_order(&self, rule: RuleId) -> u32 {
        self.by_rule.get(rule).map_or(0, |p| p as u32)
    }

    /// The goal an instantiation matches at: the deepest state among its WMEs' identifiers.
    pub(super) fn match_level(&self, wmes: &[WmeId]) -> u32 {
        let mut level = 0;
        for w in wmes {
            let id = self.wm.wme(*w).id;
            if self.syms.is_goal(id) {
                level = level.max(self.level_of(id));
            }
        }
        if level == 0 { 1 } else { level }
    }

    /// Soar 9.6's support rule for an instantiation (`calculate_support_for_instantiation_preferences`).
    pub(super) fn classify(&self, prod: usize, token: &Token) -> bool {
        let p = self.prods[prod].as_ref().expect("live production");
        match p.support {
            DeclaredSupport::O => return true,
            DeclaredSupport::I => return false,
            DeclaredSupport::Undeclared => {}
        }
        if !p.may_test_operator {
            return false;
        }
        let (wmes, wm) = (&token.wmes[..], &self.wm);
        // An operator proposed for a state: i-support.
        if p.proposes_on
            .iter()
            .any(|s| s.value(wmes, wm).is_some_and(|v| self.syms.is_goal(v)))
        {
            return false;
        }
        let (mut lowest, mut lowest_level, mut tests_operator) = (None, 0, false);
        for w in wmes {
            let w = wm.wme(*w);
            tests_operator |= w.attr == self.known.operator && !w.acceptable();
            if self.syms.is_goal(w.id) {
                let l = self.level_of(w.id);
                if lowest.is_none() || l > lowest_level {
                    (lowest, lowest_level) = (Some(w.id), l);
                }
            }
        }
        let Some(lowest) = lowest.filter(|_| tests_operator) else {
            return false;
        };
        let (mut o, mut op_elab) = (false, false);
        for w in wmes {
            let w = wm.wme(*w);
            if w.attr == self.known.operator && !w.acceptable() && w.id == lowest {
                // Each action's identifier against the selected operator (the actions'
                // identifiers without repeats: the verdict is the same).
                for s in p.action_ids.iter() {
                    if s.value(wmes, wm) == Some(w.value) {
                        op_elab = true;
                    } else {
                        o = true;
                    }
                }
            }
        }
        o && !op_elab
    }

    // ----- firing -----

    /// The value of an action field. Most fields are a constant or a bound variable,
    /// read here inline; a new identifier or a function call is made out of line.
    #[inline(always)]
    pub(super) fn eval(
        &mut self,
        v: &RhsValue,
        b: &mut [Option<Symbol>],
        letters: &[char],
        level: u32,
        out: &mut String,
    ) -> Result<Option<Symbol>, String> {
        match known_value(v, b) {
            Some(s) => Ok(Some(s)),
            None => self.eval_made(v, b, letters, level, out),
        }
    }

    /// [`Agent::eval`] of a field that is neither a constant nor a bound variable: an
    /// unbound variable names a new identifier, a call is evaluated.
    #[inline(never)]
    fn eval_made(
        &mut self,
        v: &RhsValue,
        b: &mut [Option<Symbol>],
        letters: &[char],
        level: u32,
        out: &mut String,
    ) -> Result<Option<Symbol>, String> {
        Ok(match v {
            RhsValue::Var(x) => {
                let s = self.new_id(letters[*x as usize], level.max(1));
                b[*x as usize] = Some(s);
                Some(s)
            }
            RhsValue::Call(name, args) => self.eval_call(name, args, b, letters, level, out)?,
            RhsValue::Const(c) => Some(*c),
        })
    }

    /// A right-hand-side function call: its arguments, then the function.
    #[inline(never)]
    fn eval_call(
        &mut self,
        name: &str,
        args: &[RhsValue],
        b: &mut [Option<Symbol>],
        letters: &[char],
        level: u32,
        out: &mut String,
    ) -> Result<Option<Symbol>, String> {
        // The argument list is scratch storage kept between calls (a nested call takes
        // an empty one and leaves its own behind).
        let mut vals = std::mem::take(&mut self.call_args);
        vals.clear();
        for a in args {
            match self.eval(a, b, letters, level, out)? {
                Some(s) => vals.push(s),
                None => return Err(format!("an argument of ({name}) has no value")),
            }
        }
        let decisions = self.stats.decisions;
        let mut cx = FnCtx {
            syms: &mut self.syms,
            rng: &mut self.rng,
            out,
            halt: &mut self.halt,
            gensym: &mut self.gensym,
            decisions,
        };
        let r = rhs::call(name, &vals, &mut cx);
        self.call_args = vals;
        r
    }

    /// The key of the instantiation a match becomes: its `MatchId`, doubled (the matcher
    /// never reuses one); justifications take the odd keys (`next_justification`), so the two never
    /// meet and a retraction finds its instantiation without a second map.
    #[inline]
    pub(super) fn match_key(id: MatchId) -> u64 {
        id.0 << 1
    }

    pub(super) fn fire(&mut self, p: Pending) -> u64 {
        let prod_idx = self.by_rule.get(p.rule).expect("rule of a waiting match");
        let prod = self.prods[prod_idx].take().expect("live production");
        let mut b = std::mem::take(&mut self.bind_scratch);
        prod.bind_into(&p.token, &self.wm, &mut b);
        let key = Self::match_key(p.id);
        if p.level > 1 {
            let negs = Self::instantiated_negations(&prod.lhs.conds, &b);
            self.make_record(key, &p.token, p.level, negs);
        }
        let mut out = String::new();
        let mut made = Vec::with_capacity(prod.actions.len());
        for a in &prod.actions {
            match a {
                Action::Make {
                    id,
                    attr,
                    value,
                    pref,
                    referent,
                } => {
                    let r = (|| -> Result<Option<MadePref>, String> {
                        let Some(idv) = self.eval(id, &mut b, &prod.letters, p.level, &mut out)?
                        else {
                            return Ok(None);
                        };
                        if !idv.is_id() {
                            return Err(format!(
                                "the identifier of an action is {}, not an identifier",
                                self.syms.display(idv)
                            ));
                        }
                        let lvl = self.level_of(idv);
                        let Some(at) = self.eval(attr, &mut b, &prod.letters, lvl, &mut out)?
                        else {
                            return Ok(None);
                        };
                        let Some(val) = self.eval(value, &mut b, &prod.letters, lvl, &mut out)?
                        else {
                            return Ok(None);
                        };
                        let rf = match referent {
                            Some(r) => self.eval(r, &mut b, &prod.letters, lvl, &mut out)?,
                            None => None,
                        };
                        Ok(Some((idv, at, val, rf)))
                    })();
                    match r {
                        Ok(Some((idv, at, val, rf))) => {
                            let mut ty = *pref;
                            if ty == PrefType::BinaryIndifferent
                                && rf.is_some_and(|r| r.as_f64().is_some())
                            {
                                ty = PrefType::NumericIndifferent;
                            }
                            if ty.is_binary() && rf.is_none() {
                                continue;
                            }
                            let level = p.level;
                            let pid = self.alloc_pref(Pref {
                                ty,
                                id: idv,
                                attr: at,
                                value: val,
                                referent: rf,
                                o_supported: p.o,
                                inst: Some(InstId::new(key)),
                                level,
                                production: prod_idx as u32,
                                in_tm: false,
                                slot: u32::MAX,
                                origin: (p.level > 1).then_some(InstId::new(key)),
                            });
                            made.push(pid);
                        }
                        Ok(None) => {}
                        Err(e) => self.warn(format!("{}: {e}", prod.name)),
                    }
                }
                Action::Call(name, args) => {
                    if let Err(e) =
                        self.eval_call(name, args, &mut b, &prod.letters, p.level, &mut out)
                    {
                        self.warn(format!("{}: {e}", prod.name));
                    }
                }
            }
        }
        if prod.interrupt && self.halt.is_none() {
            self.halt = Some(Halt::Interrupted);
        }
        self.stats.firings += 1;
        if self.tracer.wants(3) {
            self.tracer.emit(&Event::Firing {
                production: prod.name.clone(),
                retract: false,
                level: p.level,
                o_support: p.o,
            });
        }
        if !out.is_empty() {
            self.tracer.emit(&Event::Output { text: out });
        }
        self.bind_scratch = b;
        let mut prod = prod;
        prod.firings += 1;
        self.prods[prod_idx] = Some(prod);
        let level = p.level;
        let goal = self
            .goals
            .get(level as usize - 1)
            .map_or(self.known.nil, |g| g.id);
        if level > 1 {
            self.records.get_mut(&key).expect("record").refs += made.len() as u32;
        }
        self.insts.insert(
            key,
            Inst {
                prod: prod_idx,
                token: p.token,
                level,
                prefs: made,
                o: p.o,
                gds_done: false,
                goal,
            },
        );
        if level > 1 {
            // Results, and bottom-up: a justification below the top returns its own.
            // A copy to read while `learn` changes the agent (storage kept).
            let mut made = std::mem::take(&mut self.learn_scratch);
            made.clear();
            made.extend_from_slice(&self.insts[&key].prefs);
            let mut j = self.learn(key, level, &made);
            self.learn_scratch = made;
            self.drop_record_if_unused(key);
            while let Some(k) = j {
                self.new_justifications.push(k);
                let inst = &self.insts[&k];
                let (jl, clones) = (inst.level, inst.prefs.clone());
                j = if jl > 1 {
                    self.learn(k, jl, &clones)
                } else {
                    None
                };
            }
        }
        key
    }

    pub(super) fn warn(&mut self, msg: String) {
        self.tracer.emit(&Event::Warning {
            message: msg.clone(),
        });
        if self.warnings.len() < 1000 {
            self.warnings.push(msg);
        }
    }

    pub(super) fn alloc_pref(&mut self, p: Pref) -> PrefId {
        match self.free_prefs.pop() {
            Some(i) => {
                self.prefs[i as usize] = Some(p);
                PrefId(i)
            }
            None => {
                self.prefs.push(Some(p));
                PrefId(self.prefs.len() as u32 - 1)
            }
        }
    }

    pub(super) fn free_pref(&mut self, id: PrefId) {
        if let Some(p) = self.prefs[id.0 as usize].take() {
            self.free_prefs.push(id.0);
            if let Some(o) = p.origin.map(InstId::key) {
                self.release_record(o);
            }
        }
    }

    pub(super) fn pref(&self, id: PrefId) -> &Pref {
        self.prefs[id.0 as usize].as_ref().expect("live preference")
    }

    pub(super) fn retract_instantiation(&mut self, key: u64) {
        let Some(inst) = self.insts.remove(&key) else {
            return;
        };
        if inst.prod == super::results::JUSTIFICATION {
            self.forget_justification(key);
        }
        // Soar traces a retraction only when it takes an i-supported preference away.
        let retracts_some = inst.prefs.iter().any(|pid| {
            self.prefs[pid.0 as usize]
                .as_ref()
                .is_some_and(|p| p.inst == Some(InstId::new(key)) && p.in_tm && !p.o_supported)
        });
        if retracts_some && self.tracer.wants(3) {
            let name = if inst.prod == super::results::JUSTIFICATION {
                Some(super::results::justification_name(key))
            } else {
                self.prods
                    .get(inst.prod)
                    .and_then(|p| p.as_ref())
                    .map(|p| p.name.clone())
            };
            if let Some(production) = name {
                let e = Event::Firing {
                    production,
                    retract: true,
                    level: inst.level,
                    o_support: inst.o,
                };
                self.tracer.emit(&e);
            }
        }
        // In the order the preferences were asserted (Soar walks the instantiation's list
        // for both), which is the order the trace prints them.
        for &pid in inst.prefs.iter().rev() {
            let Some(p) = self.prefs[pid.0 as usize].as_ref() else {
                continue;
            };
            if p.inst != Some(InstId::new(key)) {
                continue;
            }
            if p.o_supported && p.in_tm {
                self.prefs[pid.0 as usize].as_mut().expect("live").inst = None;
                continue;
            }
            if p.in_tm {
                self.remove_pref_from_tm(pid);
            }
            self.free_pref(pid);
        }
    }

    /// The slot of `(id ^attr)`, if it exists.
    #[inline]
    pub(super) fn find_slot(&self, id: Symbol, attr: Symbol) -> Option<usize> {
        match self.slots_of.get(&id) {
            Some(list) if list.len() <= FEW_SLOTS => {
                list.iter().find(|(a, _)| *a == attr).map(|(_, s)| *s)
            }
            Some(_) => self.slot_index.get(&(id, attr)).copied(),
            None => None,
        }
    }

    pub(super) fn slot_for(&mut self, id: Symbol, attr: Symbol) -> usize {
        if let Some(s) = self.find_slot(id, attr) {
            return s;
        }
        let context = attr == self.known.operator && self.syms.is_goal(id);
        let s = match self.free_slots.pop() {
            Some(s) => {
                self.slots[s].reuse(id, attr, context);
                s
            }
            None => {
                self.slots.push(Slot::new(id, attr, context));
                self.slots.len() - 1
            }
        };
        self.slots_of.push(id, (attr, s));
        // Only identifiers with many slots are indexed (see `find_slot`); the one that
        // just outgrew the scan gets all its slots indexed.
        match self.slots_of.get(&id).map_or(0, |l| l.len()) {
            n if n == FEW_SLOTS + 1 => {
                for &(a, x) in self.slots_of.get(&id).into_iter().flatten() {
                    self.slot_index.insert((id, a), x);
                }
            }
            n if n > FEW_SLOTS + 1 => {
                self.slot_index.insert((id, attr), s);
            }
            _ => {}
        }
        s
    }

    /// Unlink slot `s` if it holds nothing (and is not the operator slot of a live goal),
    /// so that `slot_for` can reuse it.
    #[inline]
    pub(super) fn release_slot_if_empty(&mut self, s: usize) {
        let slot = &self.slots[s];
        if !slot.holds_nothing() || slot.queued {
            return;
        }
        self.release_empty_slot(s);
    }

    /// [`Agent::release_slot_if_empty`] for a slot that holds nothing (out of line, so
    /// that the check inlines where slots are decided).
    #[inline(never)]
    fn release_empty_slot(&mut self, s: usize) {
        let slot = &self.slots[s];
        if slot.context && self.goals.iter().any(|g| g.slot == s) {
            return;
        }
        let (id, attr) = (slot.id, slot.attr);
        let Some(ss) = self.slots_of.get_mut(&id) else {
            return;
        };
        let Some(k) = ss.iter().position(|(_, x)| *x == s) else {
            return;
        };
        let was = ss.len();
        ss.remove(k);
        if was > FEW_SLOTS {
            self.slot_index.remove(&(id, attr));
            if was == FEW_SLOTS + 1 {
                // Back to a scan: the identifier leaves the index.
                for &(a, _) in ss.iter() {
                    self.slot_index.remove(&(id, a));
                }
            }
        }
        if ss.is_empty() {
            self.slots_of.remove(&id);
        }
        self.free_slots.push(s);
    }

    pub(super) fn mark_changed(&mut self, s: usize) {
        let slot = &mut self.slots[s];
        slot.changed = true;
        if !slot.queued {
            slot.queued = true;
            if slot.context {
                self.changed_context_slots.push(s);
            } else {
                self.changed_slots.push(s);
            }
        }
        let (context, id) = (slot.context, slot.id);
        if context {
            let level = self.level_of(id);
            self.highest_changed = Some(self.highest_changed.map_or(level, |h| h.min(level)));
        }
    }

    pub(super) fn add_pref_to_tm(&mut self, pid: PrefId) -> bool {
        // The fields needed, not a copy of the whole preference.
        let p = self.pref(pid);
        let (ty, id, attr, value, referent, level, o_supported) = (
            p.ty,
            p.id,
            p.attr,
            p.value,
            p.referent,
            p.level,
            p.o_supported,
        );
        let s = self.slot_for(id, attr);
        if o_supported && level == 1 && ty == PrefType::Acceptable && !self.slots[s].context {
            let dup = self.slots[s].of(PrefType::Acceptable).iter().any(|q| {
                let q = self.pref(*q);
                q.value == value && q.o_supported && q.level == 1
            });
            if dup {
                self.trace_pref(pid, true, true);
                return false;
            }
        }
        let list = self.slots[s].lists.get(ty);
        let pos = list
            .iter()
            .position(|q| self.pref(*q).level >= level)
            .unwrap_or(list.len());
        self.slots[s].lists.insert(ty, pos, pid);
        if !self.slots[s].context && matches!(ty, PrefType::Acceptable | PrefType::Reject) {
            self.slots[s].note_changed_value(value);
        }
        let q = self.prefs[pid.0 as usize].as_mut().expect("live");
        q.in_tm = true;
        q.slot = s as u32;
        if level >= 2 {
            self.note_level_pref(level, pid);
        }
        self.mark_changed(s);
        self.link_added(Some(id), value);
        if let Some(r) = referent {
            self.link_added(Some(id), r);
        }
        self.trace_pref(pid, true, false);
        true
    }

    /// Remember that `pid` went into temporary memory at substate level `level`.
    fn note_level_pref(&mut self, level: u32, pid: PrefId) {
        let l = level as usize;
        if self.level_prefs.len() <= l {
            self.level_prefs.resize_with(l + 1, Default::default);
        }
        let prefs = &self.prefs;
        self.level_prefs[l].push(pid, |p| live_at(prefs, p, level));
    }

    /// The preferences in temporary memory at goal level `level`, in id order; the
    /// level's list is left empty (its goal is being removed).
    pub(super) fn take_level_prefs(&mut self, level: u32) -> Vec<PrefId> {
        let prefs = &self.prefs;
        if level < 2 {
            // The top level is not tracked (its goal goes only with the agent): scan.
            return (0..prefs.len() as u32)
                .map(PrefId)
                .filter(|p| live_at(prefs, *p, level))
                .collect();
        }
        // A level that never had a preference has no list.
        self.level_prefs
            .get_mut(level as usize)
            .map_or_else(Vec::new, |l| l.take(|p| live_at(prefs, p, level)))
    }

    /// Trace preference `pid` entering (`add`) or leaving preference memory, or being
    /// ignored as a second o-supported copy of a top-state value (watch 5). Inline: it is
    /// called for every preference, and the check is all a run below watch 5 pays.
    #[inline]
    fn trace_pref(&mut self, pid: PrefId, add: bool, ignored: bool) {
        if self.tracer.wants(5) {
            self.emit_pref(pid, add, ignored);
        }
    }

    #[cold]
    #[inline(never)]
    fn emit_pref(&mut self, pid: PrefId, add: bool, ignored: bool) {
        let p = self.pref(pid);
        // What made it, as Soar's traces name it: the justification for a justification's
        // copy of a result (`justify5`), else its production.
        let production = match p.origin.map(InstId::key) {
            Some(k) if k & 1 == 1 => super::results::justification_name(k),
            _ => self.prod_name(p.production as usize),
        };
        let e = Event::Preference {
            add,
            text: self.pref_text(pid),
            o_supported: p.o_supported,
            level: p.level,
            production,
            ignored,
        };
        self.tracer.emit(&e);
    }

    pub(super) fn prod_name(&self, i: usize) -> String {
        self.prods
            .get(i)
            .and_then(|p| p.as_ref())
            .map(|p| p.name.clone())
            .unwrap_or_default()
    }

    pub(super) fn remove_pref_from_tm(&mut self, pid: PrefId) {
        // The fields needed, not a copy of the whole preference.
        let p = self.prefs[pid.0 as usize]
            .as_mut()
            .expect("live preference");
        p.in_tm = false;
        let (s, ty, id, attr, value, referent) =
            (p.slot as usize, p.ty, p.id, p.attr, p.value, p.referent);
        debug_assert!(self.slots[s].id == id && self.slots[s].attr == attr);
        self.slots[s].lists.remove(ty, pid);
        if !self.slots[s].context && matches!(ty, PrefType::Acceptable | PrefType::Reject) {
            self.slots[s].note_changed_value(value);
        }
        self.mark_changed(s);
        self.link_removed(Some(id), value);
        if let Some(r) = referent {
            self.link_removed(Some(id), r);
        }
        self.trace_pref(pid, false, false);
    }

    /// A preference as Soar prints it: `(S1 ^operator O1 +)`, `(S1 ^operator O1 > O2)`.
    pub(super) fn pref_text(&self, pid: PrefId) -> String {
        let p = self.pref(pid);
        let r = p
            .referent
            .map(|r| format!(" {}", self.syms.display(r)))
            .unwrap_or_default();
        format!(
            "({} ^{} {} {}{r})",
            self.syms.display(p.id),
            self.syms.display(p.attr),
            self.syms.display(p.value),
            p.ty.symbol()
        )
    }

    /// Assert the preferences of newly fired instantiations (o-rejects first).
    pub(super) fn assert_new_preferences(&mut self, fired: &[u64]) {
        // Soar collects the o-supported rejects as it walks the preferences (pushing each
        // on a list's head) and takes the existing preferences they reject out first, so
        // in the reverse of that walk: the order in which their slots are decided, and so
        // their new WMEs' timetags, follow it.
        let mut o_rejects = std::mem::take(&mut self.o_reject_scratch);
        o_rejects.clear();
        for k in fired.iter().rev() {
            for &pid in self.insts[k].prefs.iter().rev() {
                let p = self.pref(pid);
                if p.ty == PrefType::Reject && p.o_supported {
                    o_rejects.push(pid);
                }
            }
        }
        for &pid in o_rejects.iter().rev() {
            let p = self.pref(pid);
            let value = p.value;
            let Some(s) = self.find_slot(p.id, p.attr) else {
                continue;
            };
            let mut all = std::mem::take(&mut self.reject_scratch);
            all.clear();
            all.extend(self.slots[s].lists.iter().flatten().copied());
            for &q in &all {
                if self.pref(q).value == value {
                    self.remove_pref_from_tm(q);
                    let qi = self.pref(q).inst;
                    if qi.is_none() || !qi.is_some_and(|i| self.insts.contains_key(&i.key())) {
                        self.free_pref(q);
                    }
                }
            }
            self.reject_scratch = all;
        }
        self.o_reject_scratch = o_rejects;
        // Each instantiation's list is read once into scratch storage (an instantiation's
        // preferences do not change once it has fired), not looked up per preference.
        let mut ids = std::mem::take(&mut self.pref_scratch);
        for k in fired.iter().rev() {
            ids.clear();
            ids.extend_from_slice(&self.insts[k].prefs);
            for &pid in ids.iter().rev() {
                let Some(p) = self.prefs[pid.0 as usize].as_ref() else {
                    continue;
                };
                if p.ty == PrefType::Reject && p.o_supported {
                    continue;
                }
                self.add_pref_to_tm(pid);
            }
        }
        self.pref_scratch = ids;
    }

    // ----- working-memory phase -----

    pub(super) fn decide_non_context_slots(&mut self) {
        let changed = std::mem::take(&mut self.changed_slots);
        for &s in changed.iter().rev() {
            self.slots[s].queued = false;
            let slot = &mut self.slots[s];
            slot.changed = false;
            // Changes noted while deciding (a substate removed) are for the next decision.
            let many = std::mem::replace(&mut slot.many_changed, false);
            if slot.is_big() && !many && self.settings.by_changed_values {
                let mut values = std::mem::take(&mut slot.changed_values);
                self.decide_changed_values(s, &values);
                if self.slots[s].changed_values.is_empty() {
                    // Keep the list's storage.
                    values.clear();
                    self.slots[s].changed_values = values;
                }
                continue;
            }
            slot.changed_values.clear();
            if self.decide_single_value_slot(s) {
                continue;
            }
            self.decide_slot_values(s);
        }
        for &s in &changed {
            self.release_slot_if_empty(s);
        }
        if self.changed_slots.is_empty() {
            let mut changed = changed;
            changed.clear();
            self.changed_slots = changed;
        }
    }

    /// The general decision of non-context slot `s`: a WME for each acceptable,
    /// unrejected value (new ones in front, the newest first, as Soar's slot lists are),
    /// none for the others. The lists are scratch storage kept between calls.
    fn decide_slot_values(&mut self, s: usize) {
        let (mut wanted, mut gone) = std::mem::take(&mut self.slot_scratch);
        wanted.clear();
        gone.clear();
        wanted.extend(
            non_context_values(&self.slots[s], &self.prefs)
                .iter()
                .map(|p| (self.pref(*p).value, *p)),
        );
        let (mut wanted_set, mut have) = std::mem::take(&mut self.slot_marks);
        wanted_set.clear();
        have.clear();
        for (v, _) in &wanted {
            wanted_set.insert(*v);
        }
        self.slots[s].wmes.retain(|(v, w)| {
            let keep = wanted_set.contains(*v);
            if keep {
                have.insert(*v);
            } else {
                gone.push(*w);
            }
            keep
        });
        for &w in &gone {
            self.gds_check_removal(w);
            self.wm_remove(w);
        }
        let (id, attr) = (self.slots[s].id, self.slots[s].attr);
        let mut added = SlotWmes::new();
        for &(v, cand) in &wanted {
            if !have.contains(v) {
                let w = self.wm_add(id, attr, v, false);
                added.push((v, w));
                // An o-supported WME made in a substate: its goal dependency set.
                self.gds_for_new_wme(s, cand);
            }
        }
        self.slot_marks = (wanted_set, have);
        if !added.is_empty() {
            added.reverse();
            let wmes = &mut self.slots[s].wmes;
            wmes.insert_many(0, added);
        }
        self.slot_scratch = (wanted, gone);
    }

    /// A large non-context slot (a state's thousand `^count` values) whose changes since
    /// its last decision touch only `values`: every other value kept its preferences, so
    /// it keeps its WME or its lack of one, and only these values are decided. Does
    /// exactly what the general path of `decide_non_context_slots` would, in the same
    /// order (removals in the slot's order, additions in candidate order), with passes
    /// that compare values instead of hashing each of the slot's values.
    fn decide_changed_values(&mut self, s: usize, values: &[Symbol]) {
        if values.is_empty() {
            return;
        }
        let slot = &self.slots[s];
        let value = |p: &PrefId| self.pref(*p).value;
        // Per changed value: its first acceptable preference (position, id), whether it
        // is rejected, whether it has a WME.
        let mut first: Vec<Option<(usize, PrefId)>> = vec![None; values.len()];
        for (i, p) in slot.of(PrefType::Acceptable).iter().enumerate() {
            let v = value(p);
            if let Some(k) = values.iter().position(|x| *x == v)
                && first[k].is_none()
            {
                first[k] = Some((i, *p));
            }
        }
        let mut rejected = vec![false; values.len()];
        for p in slot.of(PrefType::Reject) {
            let v = value(p);
            if let Some(k) = values.iter().position(|x| *x == v) {
                rejected[k] = true;
            }
        }
        let mut gone: Vec<WmeId> = Vec::new();
        let mut had = vec![false; values.len()];
        for (v, w) in &slot.wmes {
            if let Some(k) = values.iter().position(|x| x == v) {
                had[k] = true;
                if first[k].is_none() || rejected[k] {
                    gone.push(*w);
                }
            }
        }
        // Candidates come in reverse order of first appearance (see `non_context_values`).
        let mut added: Vec<(usize, Symbol, PrefId)> = (0..values.len())
            .filter(|&k| !had[k] && !rejected[k])
            .filter_map(|k| first[k].map(|(i, p)| (i, values[k], p)))
            .collect();
        if gone.is_empty() && added.is_empty() {
            return;
        }
        added.sort_unstable_by_key(|a| std::cmp::Reverse(a.0));
        let mut wmes = std::mem::take(&mut self.slots[s].wmes);
        if !gone.is_empty() {
            wmes.retain(|(_, w)| !gone.contains(w));
        }
        for &w in &gone {
            self.gds_check_removal(w);
            self.wm_remove(w);
        }
        let (id, attr) = (self.slots[s].id, self.slots[s].attr);
        let mut made: Vec<(Symbol, WmeId)> = Vec::with_capacity(added.len());
        for (_, v, cand) in added {
            let w = self.wm_add(id, attr, v, false);
            made.push((v, w));
            self.gds_for_new_wme(s, cand);
        }
        // New values go in front, the newest first, as in the general path.
        wmes.insert_many(0, made.into_iter().rev());
        self.slots[s].wmes = wmes;
    }

    /// The common non-context slot, decided without building value lists: at most one
    /// acceptable preference, no reject, at most one WME (an operator's `^name`, a
    /// counter's value). Does what the general path would and says whether it applied.
    fn decide_single_value_slot(&mut self, s: usize) -> bool {
        let slot = &self.slots[s];
        let acceptable = slot.of(PrefType::Acceptable);
        if acceptable.len() > 1 || !slot.of(PrefType::Reject).is_empty() || slot.wmes.len() > 1 {
            return false;
        }
        let wanted = acceptable.first().map(|p| (self.pref(*p).value, *p));
        let have = slot.wmes.first().copied();
        if let (Some((v, _)), Some((h, _))) = (wanted, have)
            && v == h
        {
            return true;
        }
        if let Some((_, w)) = have {
            self.slots[s].wmes.clear();
            self.gds_check_removal(w);
            self.wm_remove(w);
        }
        if let Some((v, cand)) = wanted {
            let (id, attr) = (self.slots[s].id, self.slots[s].attr);
            let w = self.wm_add(id, attr, v, false);
            self.gds_for_new_wme(s, cand);
            self.slots[s].wmes.push((v, w));
        }
        true
    }

    /// Soar's `do_buffered_acceptable_preference_wme_changes`, run first of each ownership
    /// pass: the acceptable-preference WMEs of every context slot whose preferences
    /// changed, the newest-changed slot first, slots changed meanwhile (the operator slot
    /// of a state this removes) included. It comes after the non-context slots are
    /// decided, so a proposal's `(O2 ^name x)` is older than its `(S1 ^operator O2 +)`,
    /// and before the collection, so a removed state's proposals go before the state.
    pub(super) fn sync_context_slots(&mut self) {
        while let Some(s) = self.changed_context_slots.pop() {
            self.slots[s].queued = false;
            self.sync_acceptable_wmes(s);
            self.release_slot_if_empty(s);
        }
    }

    pub(super) fn sync_acceptable_wmes(&mut self, s: usize) {
        if self.sync_one_acceptable_wme(s) {
            return;
        }
        // A state can have hundreds of proposed operators (Manners), and this runs each
        // elaboration cycle its slot changes: membership by marks, not hashing; the lists
        // are scratch storage kept between calls (most calls change one or two values).
        let (mut wanted, mut gone) = std::mem::take(&mut self.sync_scratch);
        wanted.clear();
        gone.clear();
        // Field by field, so that the marks are used in place (they are too big to move
        // in and out twice per call).
        let (wanted_set, have) = &mut self.slot_marks;
        wanted_set.clear();
        have.clear();
        for t in [PrefType::Require, PrefType::Acceptable] {
            for p in self.slots[s].of(t) {
                let v = self.prefs[p.0 as usize]
                    .as_ref()
                    .expect("live preference")
                    .value;
                if wanted_set.insert(v) {
                    wanted.push(v);
                }
            }
        }
        self.slots[s].acceptable_wmes.retain(|&(v, w)| {
            let keep = wanted_set.contains(v);
            if keep {
                have.insert(v);
            } else {
                gone.push((v, w));
            }
            keep
        });
        // What is wanted and not there yet, in preference order.
        wanted.retain(|v| !have.contains(*v));
        for &(v, w) in &gone {
            self.acceptable_wme_gone(s, v, w);
        }
        if !wanted.is_empty() {
            let (id, attr) = (self.slots[s].id, self.slots[s].attr);
            gone.clear();
            for &v in &wanted {
                let w = self.wm_add(id, attr, v, true);
                gone.push((v, w));
            }
            // New values go in front, the newest first, as Soar's slot lists are.
            let list = &mut self.slots[s].acceptable_wmes;
            list.splice(0..0, gone.drain(..).rev());
        }
        self.sync_scratch = (wanted, gone);
    }

    /// [`Agent::sync_acceptable_wmes`] for the common operator slot: at most one
    /// acceptable or required value and at most one acceptable-preference WME (one
    /// operator proposed at a time). Does what the general path would, without the
    /// marks and lists; says whether it applied.
    fn sync_one_acceptable_wme(&mut self, s: usize) -> bool {
        let slot = &self.slots[s];
        let (req, acc) = (slot.of(PrefType::Require), slot.of(PrefType::Acceptable));
        if req.len() + acc.len() > 1 || slot.acceptable_wmes.len() > 1 {
            return false;
        }
        let wanted = req.first().or(acc.first()).map(|p| self.pref(*p).value);
        let have = slot.acceptable_wmes.first().copied();
        if let Some((v, w)) = have {
            if wanted == Some(v) {
                return true;
            }
            self.slots[s].acceptable_wmes.clear();
            self.acceptable_wme_gone(s, v, w);
        }
        if let Some(v) = wanted {
            let (id, attr) = (self.slots[s].id, self.slots[s].attr);
            let w = self.wm_add(id, attr, v, true);
            self.slots[s].acceptable_wmes.push((v, w));
        }
        true
    }

    /// Operator slot `s` lost its acceptable-preference WME `w` for `v` (already off the
    /// slot's list): remove it, and first the selected operator if it is `v` (losing its
    /// acceptable preference removes it at once), with the goals below.
    fn acceptable_wme_gone(&mut self, s: usize, v: Symbol, w: WmeId) {
        if self.slots[s].wmes.first().is_some_and(|(x, _)| *x == v) {
            let id = self.slots[s].id;
            if self.tracer.wants(2) {
                self.trace_operator_removal(w);
            }
            self.remove_operator(s);
            if let Some(g) = self.goals.iter().position(|g| g.id == id)
                && g + 1 < self.goals.len()
            {
                self.trace_state_removal(g + 1, "because of an operator removal");
                self.remove_goals_from(g + 1);
            }
        }
        self.wm_remove(w);
    }

    /// Trace one of Soar's consistency messages (watch 2).
    #[cold]
    pub(super) fn consistency(&mut self, message: String) {
        self.tracer.emit(&Event::Consistency { message });
    }

    /// Soar's message for an operator whose acceptable-preference WME `w` went.
    #[cold]
    fn trace_operator_removal(&mut self, w: WmeId) {
        let tt = self.wm.wme(w).timetag();
        let text = self.wme_text(w);
        self.consistency(format!(
            "        REMOVING: Operator from context slot (proposal no longer matches): ({tt}: {})",
            &text[1..text.len() - 1]
        ));
    }

    /// Trace the removal of the state at stack index `g`, `why` (Soar's "Removing state
    /// S2 because of an operator removal.", watch 2).
    pub(super) fn trace_state_removal(&mut self, g: usize, why: &str) {
        if self.tracer.wants(2) {
            let state = self.syms.display(self.goals[g].id).to_string();
            self.consistency(format!("Removing state {state} {why}."));
        }
    }

    pub(super) fn remove_operator(&mut self, s: usize) {
        if let Some((_, w)) = self.slots[s].wmes.pop() {
            self.wm_remove(w);
        }
    }

    pub(super) fn working_memory_phase(&mut self) {
        self.decide_non_context_slots();
        self.ownership();
        self.flush_wm();
    }
}

/// Whether preference `p` is in temporary memory at goal level `level`.
fn live_at(prefs: &[Option<Pref>], p: PrefId, level: u32) -> bool {
    prefs[p.0 as usize]
        .as_ref()
        .is_some_and(|x| x.level == level && x.in_tm)
}
