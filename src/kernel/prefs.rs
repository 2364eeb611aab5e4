//! Preference memory: preferences, slots, and Soar's preference semantics for one slot.
//!
//! Preferences of one type in a slot are kept in Soar's order (by goal level of the
//! instantiation that made them, newest first within a level), because the order of
//! candidates — and so which operator `--first` picks, and the order of `^item`s —
//! follows from it.

use super::production::PrefType;
use crate::rete::store::FxSet;
use crate::wm::{Symbol, WmeId};
use smallvec::SmallVec;
use thin_vec::ThinVec;

/// A preference's handle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PrefId(pub u32);

/// The preferences of one type in one slot, in Soar's order (by goal level, newest first
/// within a level), stored in the reverse of that order: new top-level preferences are
/// the common addition and the newest go first on a retraction, and a slot can hold
/// hundreds (Manners' proposals), so both are pushes and pops at the end of the vector.
#[derive(Clone, Debug, Default)]
pub struct PrefList(Vec<PrefId>);

impl PrefList {
    /// Number of preferences.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The preferences in Soar's order.
    pub fn iter(&self) -> std::iter::Rev<std::slice::Iter<'_, PrefId>> {
        self.0.iter().rev()
    }

    /// The first in Soar's order.
    pub fn first(&self) -> Option<&PrefId> {
        self.0.last()
    }

    /// Put `pid` at position `pos` of Soar's order.
    pub fn insert(&mut self, pos: usize, pid: PrefId) {
        self.0.insert(self.0.len() - pos, pid);
    }

    /// Take `pid` out; whether it was there.
    pub fn remove(&mut self, pid: PrefId) -> bool {
        let v = &self.0;
        // Look from both ends at once: a retraction usually takes one of the newest or
        // one of the oldest.
        let (mut i, mut j) = (0usize, v.len());
        while i < j {
            if v[j - 1] == pid {
                self.0.remove(j - 1);
                return true;
            }
            if v[i] == pid {
                self.0.remove(i);
                return true;
            }
            i += 1;
            j -= 1;
        }
        false
    }

    /// Empty it, keeping its storage.
    pub fn clear(&mut self) {
        self.0.clear();
    }
}

/// An empty list, for [`Values::of`] with one list.
static NO_PREFS: PrefList = PrefList(Vec::new());

impl<'a> IntoIterator for &'a PrefList {
    type Item = &'a PrefId;
    type IntoIter = std::iter::Rev<std::slice::Iter<'a, PrefId>>;
    fn into_iter(self) -> Self::IntoIter {
        self.iter()
    }
}

/// A slot's preference lists by type. Acceptable preferences are inline: every slot has
/// them, and most slots (an operator's `^name`, a seating's `^id`) have nothing else. The
/// other eleven types sit behind one allocation made when the slot first gets one of
/// them (kept when the slot is reused). With all twelve inline a slot was 400 bytes, and
/// Manners 128 spent a tenth of its time waiting for slots to come from memory.
///
/// How many preferences the other lists hold is counted, so that asking whether a slot is
/// empty, or emptying it, does not read the eleven lists.
#[derive(Clone, Debug, Default)]
pub struct PrefLists {
    acceptable: PrefList,
    others: Option<Box<[PrefList; PrefType::COUNT - 1]>>,
    in_others: u32,
}

impl PrefLists {
    /// The list of type `t`.
    #[inline]
    pub fn get(&self, t: PrefType) -> &PrefList {
        match (t.index(), &self.others) {
            (0, _) => &self.acceptable,
            (i, Some(o)) => &o[i - 1],
            (_, None) => &NO_PREFS,
        }
    }

    /// Put `pid` at position `pos` (in Soar's order) of the list of type `t`.
    #[inline]
    pub fn insert(&mut self, t: PrefType, pos: usize, pid: PrefId) {
        match t.index() {
            0 => self.acceptable.insert(pos, pid),
            i => {
                self.others.get_or_insert_with(Default::default)[i - 1].insert(pos, pid);
                self.in_others += 1;
            }
        }
    }

    /// Take `pid` out of the list of type `t`; whether it was there.
    #[inline]
    pub fn remove(&mut self, t: PrefType, pid: PrefId) -> bool {
        match (t.index(), &mut self.others) {
            (0, _) => self.acceptable.remove(pid),
            (i, Some(o)) => {
                let removed = o[i - 1].remove(pid);
                self.in_others -= u32::from(removed);
                removed
            }
            (_, None) => false,
        }
    }

    /// The lists in type order (acceptable first).
    pub fn iter(&self) -> impl Iterator<Item = &PrefList> {
        std::iter::once(&self.acceptable).chain(self.others.iter().flat_map(|o| o.iter()))
    }

    /// Whether no list holds a preference.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.acceptable.is_empty() && self.in_others == 0
    }

    /// Empty every list, keeping the storage.
    pub fn clear(&mut self) {
        self.acceptable.clear();
        if self.in_others > 0
            && let Some(o) = &mut self.others
        {
            o.iter_mut().for_each(PrefList::clear);
        }
        self.in_others = 0;
    }
}

/// An instantiation's handle: its key (see `Agent::match_key`), stored plus one so that
/// `Option<InstId>` is one word (a preference holds two).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct InstId(std::num::NonZeroU64);

impl InstId {
    /// The handle of the instantiation (or justification, or record) with key `key`.
    #[inline]
    pub fn new(key: u64) -> InstId {
        InstId(std::num::NonZeroU64::new(key.wrapping_add(1)).expect("a key below u64::MAX"))
    }

    /// Its key.
    #[inline]
    pub fn key(self) -> u64 {
        self.0.get() - 1
    }
}

/// A preference `(id ^attr value type [referent])`.
///
/// Laid out by use, 64 bytes (one-word symbols, and handles with a niche so that their
/// `Option`s are a word): the fields that deciding a slot and taking a preference out of
/// it read come first; the referent and the instantiation and record it came from, read
/// less often, follow. Manners holds tens of thousands of preferences, created and read in
/// passes too large for the cache, so the lines a preference spans are what its reads
/// cost. (Aligning records to 64 bytes when they were 112, 128 apiece, missed more: fewer
/// records per line.)
#[derive(Clone, Debug)]
#[repr(C)]
pub struct Pref {
    /// Its type.
    pub ty: PrefType,
    /// o-supported: survives its instantiation's retraction.
    pub o_supported: bool,
    /// Whether it is in preference memory.
    pub in_tm: bool,
    /// While in preference memory, the index of its slot (which lives at least as long:
    /// a slot is released only when empty), so that a retraction finds its list without
    /// a hash probe.
    pub slot: u32,
    /// Goal level of that instantiation.
    pub level: u32,
    /// Index of the production that made it.
    pub production: u32,
    /// Value.
    pub value: Symbol,
    /// Identifier.
    pub id: Symbol,
    /// Attribute.
    pub attr: Symbol,
    /// Referent of binary preferences.
    pub referent: Option<Symbol>,
    /// The instantiation that made it (gone for o-supported ones whose instantiation retracted).
    pub inst: Option<InstId>,
    /// The record of the substate instantiation (or justification) that made it, for
    /// backtracing; it outlives the instantiation's retraction (see `results.rs`).
    pub origin: Option<InstId>,
}

/// A non-context slot keeps up to this many changed values between decisions; beyond,
/// deciding it means passing over all of its preferences and WMEs anyway.
pub const CHANGED_VALUES: usize = 8;

/// A non-context slot with more acceptable preferences or WMEs than this is decided by
/// its changed values (when they are few); a smaller one is decided whole.
pub const BIG_SLOT: usize = 16;

/// A slot's WMEs: most slots have one (an operator's `^name`, a counter's value), kept in
/// the slot itself rather than in a block of its own.
pub type SlotWmes = SmallVec<[(Symbol, WmeId); 1]>;

/// All preferences and WMEs for one `(id ^attr)`. A slot is touched several times per
/// preference it gains or loses, and Manners holds tens of thousands of them at once, so
/// it is kept small: the common slot (one acceptable preference, one WME) needs no heap
/// block, and the lists only some slots use (a context slot's acceptable-preference WMEs,
/// a big slot's changed values) cost one word each while empty.
#[derive(Clone, Debug)]
pub struct Slot {
    /// Identifier.
    pub id: Symbol,
    /// Attribute.
    pub attr: Symbol,
    /// A goal's `^operator` slot, decided by the decision phase.
    pub context: bool,
    /// Preferences by type, in Soar's order.
    pub lists: PrefLists,
    /// The WMEs of the slot: for a context slot, the selected operator (at most one).
    pub wmes: SlotWmes,
    /// For a context slot, the acceptable-preference WMEs (`^operator O1 +`).
    pub acceptable_wmes: ThinVec<(Symbol, WmeId)>,
    /// Preferences changed since the slot was last decided.
    pub changed: bool,
    /// For a non-context slot: the values whose acceptable or reject preferences changed
    /// since it was last decided, when they are few (see [`Slot::note_changed_value`]);
    /// only those values can have gained or lost their WME.
    pub changed_values: ThinVec<Symbol>,
    /// More values changed than `changed_values` keeps: decide the whole slot.
    pub many_changed: bool,
    /// Queued in the agent's list of changed slots.
    pub queued: bool,
}

impl Slot {
    /// An empty slot.
    pub fn new(id: Symbol, attr: Symbol, context: bool) -> Slot {
        Slot {
            id,
            attr,
            context,
            lists: Default::default(),
            wmes: SlotWmes::new(),
            acceptable_wmes: ThinVec::new(),
            changed: false,
            changed_values: ThinVec::new(),
            many_changed: false,
            queued: false,
        }
    }

    /// Whether the slot is decided by its changed values ([`BIG_SLOT`]).
    pub fn is_big(&self) -> bool {
        self.of(PrefType::Acceptable).len() > BIG_SLOT || self.wmes.len() > BIG_SLOT
    }

    /// Note that the acceptable or reject preferences for `v` changed. Only a big slot
    /// keeps the values (a small one is decided whole, and a change made while it was
    /// small has it decided whole once more).
    pub fn note_changed_value(&mut self, v: Symbol) {
        if self.many_changed || self.changed_values.contains(&v) {
            return;
        }
        if !self.is_big() || self.changed_values.len() == CHANGED_VALUES {
            self.many_changed = true;
            self.changed_values.clear();
        } else {
            self.changed_values.push(v);
        }
    }

    /// Whether the slot holds no preference at all.
    pub fn is_empty(&self) -> bool {
        self.lists.is_empty()
    }

    /// Whether the slot holds neither preferences nor WMEs (it can be released).
    pub fn holds_nothing(&self) -> bool {
        self.is_empty() && self.wmes.is_empty() && self.acceptable_wmes.is_empty()
    }

    /// Make a released slot the empty slot of `(id ^attr)`, keeping its lists' storage.
    pub fn reuse(&mut self, id: Symbol, attr: Symbol, context: bool) {
        self.id = id;
        self.attr = attr;
        self.context = context;
        self.lists.clear();
        self.wmes.clear();
        self.acceptable_wmes.clear();
        self.changed = false;
        self.changed_values.clear();
        self.many_changed = false;
        self.queued = false;
    }

    /// The preferences of one type.
    pub fn of(&self, t: PrefType) -> &PrefList {
        self.lists.get(t)
    }
}

/// The outcome of preference semantics on a slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ImpasseKind {
    /// No impasse.
    None,
    /// Several candidates not all indifferent.
    Tie,
    /// Better/worse preferences leave no candidate.
    Conflict,
    /// Two requires, or a require and a prohibit.
    ConstraintFailure,
    /// No change (operator no-change or state no-change).
    NoChange,
}

impl ImpasseKind {
    /// The symbol on `^impasse`.
    pub fn symbol(self) -> &'static str {
        match self {
            ImpasseKind::None => "none",
            ImpasseKind::Tie => "tie",
            ImpasseKind::Conflict => "conflict",
            ImpasseKind::ConstraintFailure => "constraint-failure",
            ImpasseKind::NoChange => "no-change",
        }
    }
}

/// The result of preference semantics: the impasse (or none) and the candidates, in
/// Soar's order. With no impasse and several candidates, all are mutually indifferent and
/// the exploration policy picks one (`indifferent` is then true).
pub struct Semantics {
    /// The impasse kind.
    pub impasse: ImpasseKind,
    /// The candidates (winners, or the items of the impasse).
    pub candidates: Vec<PrefId>,
    /// The candidates are indifferent: the exploration policy chooses.
    pub indifferent: bool,
    /// Some candidate has a numeric-indifferent preference.
    pub numeric: bool,
    /// How the survivor was found, for traces.
    pub stage: &'static str,
}

/// Below this many values a membership test scans; above it, it hashes.
const SCAN: usize = 8;

/// Sets of symbols built and dropped over and over (a slot's wanted values and its WMEs'
/// values, each time it is decided; an operator slot can hold hundreds): an identifier
/// is marked with a stamp in a table indexed by its number, so neither building nor
/// asking hashes; other symbols go in a hash set. Starting a new set is a new stamp.
/// Call [`Marks::clear`] before the first use.
#[derive(Debug, Default)]
pub(super) struct Marks {
    stamp: u32,
    ids: Vec<u32>,
    others: crate::rete::store::FxSet<Symbol>,
}

impl Marks {
    /// Start an empty set.
    pub(super) fn clear(&mut self) {
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.ids.fill(0);
            self.stamp = 1;
        }
        self.others.clear();
    }

    /// Add `v`; whether it was not there.
    pub(super) fn insert(&mut self, v: Symbol) -> bool {
        match v.as_id() {
            Some(i) => {
                let i = i as usize;
                if self.ids.len() <= i {
                    self.ids.resize(i + 1, 0);
                }
                let new = self.ids[i] != self.stamp;
                self.ids[i] = self.stamp;
                new
            }
            None => self.others.insert(v),
        }
    }

    /// Whether `v` is in the set.
    pub(super) fn contains(&self, v: Symbol) -> bool {
        match v.as_id() {
            Some(i) => self.ids.get(i as usize) == Some(&self.stamp),
            None => self.others.contains(&v),
        }
    }
}

/// The preferences put in temporary memory at one goal level, so that removing a
/// substate visits its own preferences instead of every preference of the agent (a
/// state no-change substate made and removed each decision, beside thousands of
/// top-level preferences). Entries are never taken out one by one: one whose preference
/// left temporary memory, or whose id was reused at another level, is skipped when the
/// list is read; the list is compacted each time it doubles, so it stays within twice
/// the live ones at constant amortised cost per preference.
#[derive(Debug, Default)]
pub(super) struct LevelPrefs {
    list: Vec<PrefId>,
    compact_at: usize,
}

impl LevelPrefs {
    /// Add `p`; `live` says whether an entry still counts.
    pub(super) fn push(&mut self, p: PrefId, live: impl Fn(PrefId) -> bool) {
        self.list.push(p);
        if self.list.len() > self.compact_at.max(32) {
            self.compact(live);
            self.compact_at = 2 * self.list.len();
        }
    }

    /// The entries that still count, in the order they entered temporary memory and
    /// without repeats (the order in which Soar's removal of a state takes out its
    /// preferences: its list's tail first, the oldest); the list is left empty.
    pub(super) fn take(&mut self, live: impl Fn(PrefId) -> bool) -> Vec<PrefId> {
        self.compact(live);
        self.compact_at = 0;
        std::mem::take(&mut self.list)
    }

    fn compact(&mut self, live: impl Fn(PrefId) -> bool) {
        // The dead entries go first: they are most of the list (a substate's preferences
        // come and go while it lives). Of an id entered twice (a preference freed and
        // its id reused at this level) the last entry is the live one's.
        self.list.retain(|p| live(*p));
        let mut seen = FxSet::default();
        let mut kept: Vec<PrefId> = Vec::with_capacity(self.list.len());
        for &p in self.list.iter().rev() {
            if seen.insert(p) {
                kept.push(p);
            }
        }
        kept.reverse();
        self.list = kept;
    }
}

/// The values of one preference list, for membership tests: a scan for short lists, a
/// hash set for long ones (Manners proposes hundreds of operators in one slot, and the
/// semantics must stay linear in them).
enum Values<'a> {
    Scan([&'a PrefList; 2], &'a [Option<Pref>]),
    Set(crate::rete::store::FxSet<Symbol>),
}

impl<'a> Values<'a> {
    /// The values of one list, or of two.
    fn of(a: &'a PrefList, b: &'a PrefList, prefs: &'a [Option<Pref>]) -> Values<'a> {
        if a.len() + b.len() <= SCAN {
            return Values::Scan([a, b], prefs);
        }
        Values::Set(
            a.iter()
                .chain(b)
                .map(|x| prefs[x.0 as usize].as_ref().expect("live preference").value)
                .collect(),
        )
    }

    fn contains(&self, v: Symbol) -> bool {
        match self {
            Values::Scan(lists, prefs) => lists
                .iter()
                .flat_map(|l| l.iter())
                .any(|x| prefs[x.0 as usize].as_ref().expect("live preference").value == v),
            Values::Set(s) => s.contains(&v),
        }
    }
}

/// The preferences of `list` whose values come first, in reverse order of first
/// appearance (Soar builds its candidate lists by pushing on the front), leaving out
/// values `skip` says to.
fn first_of_each(
    list: &PrefList,
    prefs: &[Option<Pref>],
    skip: impl Fn(Symbol) -> bool,
) -> Vec<PrefId> {
    let p = |id: &PrefId| prefs[id.0 as usize].as_ref().expect("live preference");
    let mut out: Vec<PrefId> = Vec::with_capacity(list.len());
    if list.len() <= SCAN {
        for a in list {
            let v = p(a).value;
            if !skip(v) && !out.iter().any(|c| p(c).value == v) {
                out.push(*a);
            }
        }
    } else {
        let mut seen = crate::rete::store::FxSet::default();
        for a in list {
            let v = p(a).value;
            if !skip(v) && seen.insert(v) {
                out.push(*a);
            }
        }
    }
    out.reverse();
    out
}

/// Soar's preference semantics for a context slot (`run_preference_semantics`), linear in
/// the slot's preferences (but for binary indifference, which pairs candidates).
pub fn run_semantics(slot: &Slot, prefs: &[Option<Pref>]) -> Semantics {
    let p = |id: &PrefId| prefs[id.0 as usize].as_ref().expect("live preference");
    let done = |c: Vec<PrefId>, stage| Semantics {
        impasse: ImpasseKind::None,
        candidates: c,
        indifferent: false,
        numeric: false,
        stage,
    };
    if slot.is_empty() {
        return done(vec![], "none");
    }
    // Requires.
    let requires = slot.of(PrefType::Require);
    if !requires.is_empty() {
        let cands = first_of_each(requires, prefs, |_| false);
        if cands.len() > 1 {
            return Semantics {
                impasse: ImpasseKind::ConstraintFailure,
                ..done(cands, "require")
            };
        }
        let v = p(&cands[0]).value;
        if slot.of(PrefType::Prohibit).iter().any(|x| p(x).value == v) {
            return Semantics {
                impasse: ImpasseKind::ConstraintFailure,
                ..done(cands, "require")
            };
        }
        return done(cands, "require");
    }
    // Acceptables minus prohibits and rejects.
    let excluded = Values::of(
        slot.of(PrefType::Prohibit),
        slot.of(PrefType::Reject),
        prefs,
    );
    let mut cands = first_of_each(slot.of(PrefType::Acceptable), prefs, |v| {
        excluded.contains(v)
    });
    if cands.len() <= 1 {
        return done(cands, "unique");
    }
    // Better / worse.
    let better = slot.of(PrefType::Better);
    let worse = slot.of(PrefType::Worse);
    if !better.is_empty() || !worse.is_empty() {
        let values: crate::rete::store::FxSet<Symbol> = cands.iter().map(|c| p(c).value).collect();
        let mut conflicted: crate::rete::store::FxSet<Symbol> = Default::default();
        for b in better {
            let (j, k) = (p(b).value, p(b).referent.expect("binary"));
            if j != k && values.contains(&j) && values.contains(&k) {
                conflicted.insert(k);
            }
        }
        for w in worse {
            let (j, k) = (p(w).value, p(w).referent.expect("binary"));
            if j != k && values.contains(&j) && values.contains(&k) {
                conflicted.insert(j);
            }
        }
        if values.iter().all(|v| conflicted.contains(v)) {
            return Semantics {
                impasse: ImpasseKind::Conflict,
                ..done(cands, "better/worse")
            };
        }
        cands.retain(|c| !conflicted.contains(&p(c).value));
        if cands.len() <= 1 {
            return done(cands, "better/worse");
        }
    }
    // Best.
    let best = slot.of(PrefType::Best);
    if !best.is_empty() {
        let best = Values::of(best, &NO_PREFS, prefs);
        let bests: Vec<PrefId> = cands
            .iter()
            .copied()
            .filter(|c| best.contains(p(c).value))
            .collect();
        if !bests.is_empty() {
            cands = bests;
        }
        if cands.len() <= 1 {
            return done(cands, "best");
        }
    }
    // Worst.
    let worst = slot.of(PrefType::Worst);
    if !worst.is_empty() {
        let worst = Values::of(worst, &NO_PREFS, prefs);
        let rest: Vec<PrefId> = cands
            .iter()
            .copied()
            .filter(|c| !worst.contains(p(c).value))
            .collect();
        if !rest.is_empty() {
            cands = rest;
        }
        if cands.len() <= 1 {
            return done(cands, "worst");
        }
    }
    // Indifference.
    let unary = Values::of(slot.of(PrefType::UnaryIndifferent), &NO_PREFS, prefs);
    let numeric = Values::of(slot.of(PrefType::NumericIndifferent), &NO_PREFS, prefs);
    let binary = |a: Symbol, b: Symbol| {
        slot.of(PrefType::BinaryIndifferent).iter().any(|x| {
            let (v, r) = (p(x).value, p(x).referent.expect("binary"));
            (v == a && r == b) || (v == b && r == a)
        })
    };
    let mut some_numeric = false;
    let mut all_indifferent = true;
    for c in &cands {
        let v = p(c).value;
        if unary.contains(v) {
            continue;
        }
        if numeric.contains(v) {
            some_numeric = true;
            continue;
        }
        if !cands.iter().all(|o| o == c || binary(v, p(o).value)) {
            all_indifferent = false;
            break;
        }
    }
    if all_indifferent {
        return Semantics {
            impasse: ImpasseKind::None,
            candidates: cands,
            indifferent: true,
            numeric: some_numeric,
            stage: "indifferent",
        };
    }
    Semantics {
        impasse: ImpasseKind::Tie,
        ..done(cands, "tie")
    }
}

/// Non-context slots: every acceptable value that is not rejected, in Soar's order (the
/// reverse of the acceptable list, each value once). Linear in the slot's preferences: a
/// slot can hold thousands of them (CountTest).
pub fn non_context_values(slot: &Slot, prefs: &[Option<Pref>]) -> Vec<PrefId> {
    let rejected = Values::of(slot.of(PrefType::Reject), &NO_PREFS, prefs);
    first_of_each(slot.of(PrefType::Acceptable), prefs, |v| {
        rejected.contains(v)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ids(l: &PrefList) -> Vec<u32> {
        l.iter().map(|p| p.0).collect()
    }

    #[test]
    fn pref_list_keeps_soar_order_whatever_the_storage() {
        let mut l = PrefList::default();
        // Newest first: each new one at position 0.
        for i in 1..=4 {
            l.insert(0, PrefId(i));
        }
        assert_eq!(ids(&l), [4, 3, 2, 1]);
        assert_eq!(l.first(), Some(&PrefId(4)));
        // A lower level's preference goes after the others (at the end of Soar's order),
        // and one in the middle where it is put.
        l.insert(4, PrefId(9));
        l.insert(2, PrefId(7));
        assert_eq!(ids(&l), [4, 3, 7, 2, 1, 9]);
        assert_eq!((l.len(), l.is_empty()), (6, false));
        // Removal from either end and from the middle; a missing one is reported.
        assert!(l.remove(PrefId(4)) && l.remove(PrefId(9)) && l.remove(PrefId(2)));
        assert!(!l.remove(PrefId(2)));
        assert_eq!(ids(&l), [3, 7, 1]);
        assert_eq!((&l).into_iter().count(), 3);
        l.clear();
        assert!(l.is_empty() && l.first().is_none());
    }

    const TYPES: [PrefType; PrefType::COUNT] = [
        PrefType::Acceptable,
        PrefType::Require,
        PrefType::Reject,
        PrefType::Prohibit,
        PrefType::Best,
        PrefType::Worst,
        PrefType::UnaryIndifferent,
        PrefType::NumericIndifferent,
        PrefType::BinaryIndifferent,
        PrefType::Better,
        PrefType::Worse,
        PrefType::Parallel,
    ];

    proptest::proptest! {
        /// `PrefLists` against a plain list per type: what each list holds, what a
        /// removal reports, and `is_empty` and `clear`, which read the count kept for the
        /// eleven boxed lists rather than the lists.
        #[test]
        fn pref_lists_agree_with_a_list_per_type(
            ops in proptest::collection::vec((0usize..PrefType::COUNT, 0u32..6, proptest::bool::ANY), 0..80),
            clear_at in 0usize..80,
        ) {
            let mut l = PrefLists::default();
            let mut model: Vec<Vec<u32>> = vec![Vec::new(); PrefType::COUNT];
            for (k, (t, pid, add)) in ops.into_iter().enumerate() {
                let ty = TYPES[t];
                if k == clear_at {
                    l.clear();
                    model.iter_mut().for_each(Vec::clear);
                }
                // A preference is in one list at most once, as in a slot.
                if add && model.iter().all(|m| !m.contains(&pid)) {
                    l.insert(ty, 0, PrefId(pid));
                    model[t].insert(0, pid);
                } else if !add {
                    let had = model[t].iter().position(|&p| p == pid);
                    proptest::prop_assert_eq!(l.remove(ty, PrefId(pid)), had.is_some());
                    if let Some(i) = had {
                        model[t].remove(i);
                    }
                }
                for (i, ty) in TYPES.iter().enumerate() {
                    proptest::prop_assert_eq!(ids(l.get(*ty)), model[i].clone());
                }
                proptest::prop_assert_eq!(l.is_empty(), model.iter().all(Vec::is_empty));
            }
        }
    }

    #[test]
    fn what_deciding_a_slot_reads_of_a_preference_is_in_its_first_64_bytes() {
        use std::mem::{offset_of, size_of};
        let end = |offset: usize, size: usize| offset + size;
        for e in [
            end(offset_of!(Pref, value), size_of::<Symbol>()),
            end(offset_of!(Pref, id), size_of::<Symbol>()),
            end(offset_of!(Pref, attr), size_of::<Symbol>()),
            end(offset_of!(Pref, slot), 4),
            end(offset_of!(Pref, level), 4),
            end(offset_of!(Pref, production), 4),
            end(offset_of!(Pref, ty), 1),
            end(offset_of!(Pref, in_tm), 1),
            end(offset_of!(Pref, o_supported), 1),
        ] {
            assert!(e <= 64, "a hot field ends at byte {e}");
        }
        assert_eq!(size_of::<Option<Pref>>(), 64);
    }

    #[test]
    fn level_prefs_give_the_live_ones_in_the_order_of_their_last_entry_once_each() {
        let mut l = LevelPrefs::default();
        // Multiples of 3 are live; the others left temporary memory.
        let live = |p: PrefId| p.0.is_multiple_of(3);
        // Pushed out of order and twice each, past several compactions.
        for _ in 0..2 {
            for i in (0..300u32).rev() {
                l.push(PrefId(i * 7 % 300), live);
            }
        }
        assert!(
            l.list.len() <= 2 * 100 + 32,
            "compaction keeps it near the live ones"
        );
        let got: Vec<u32> = l.take(live).iter().map(|p| p.0).collect();
        let want: Vec<u32> = (0..300u32)
            .rev()
            .map(|i| i * 7 % 300)
            .filter(|i| i.is_multiple_of(3))
            .collect();
        assert_eq!(got, want);
        assert!(l.take(live).is_empty(), "take leaves the list empty");
    }

    #[test]
    fn marks_start_empty_each_time_for_every_kind_of_symbol() {
        let mut m = Marks::default();
        m.clear();
        assert!(m.insert(Symbol::id(5)) && !m.insert(Symbol::id(5)));
        assert!(m.insert(Symbol::string(5)) && !m.insert(Symbol::string(5)));
        assert!(m.contains(Symbol::id(5)) && m.contains(Symbol::string(5)));
        assert!(!m.contains(Symbol::id(6)) && !m.contains(Symbol::int(5)));
        m.clear();
        assert!(!m.contains(Symbol::id(5)) && !m.contains(Symbol::string(5)));
        assert!(m.insert(Symbol::id(5)));
        // At the stamp's wrap the table is reset: neither an old mark nor an unmarked
        // entry (stamp 0) reads as present.
        m.stamp = u32::MAX;
        m.insert(Symbol::id(7));
        m.clear();
        assert!(!m.contains(Symbol::id(7)) && !m.contains(Symbol::id(6)));
    }
}
