//! The alpha network: constant tests on single WMEs, with hashed dispatch, and the alpha
//! memories that hold the WMEs passing them, indexed by the fields the joins below hash on.
//!
//! An alpha memory is named by an [`AmemSpec`]: equality constants for some of the three
//! fields plus the acceptable flag (the dispatch key: one hash probe per combination of
//! constant fields in use finds every memory with that key), and the remaining tests on
//! the WME alone (relations with constants, disjunctions, goal and impasse tests, and
//! tests between two fields of the same WME). Equal specs share one memory.
//!
//! A memory keeps its WMEs in an *index* per set of fields that successor joins hash on
//! (mask 0 is the plain list of all of them); each WME has one [`Entry`] per index, on an
//! intrusive doubly-linked bucket list, so adding and removing a WME is O(1) per index.

use super::bucket::{BucketKey, BucketMap};
use super::cond::Rel;
use super::naive::rel_holds;
use super::store::{FxMap, NONE, Pool, Slots};
use crate::wm::{Symbol, Symbols, Wme, WmeId, WorkingMemory};

/// Join-key values, by field position (id, attr, value); unused positions hold [`PAD`].
pub(crate) type Key = [Symbol; 3];

/// Filler for key positions a key does not use.
pub(crate) const PAD: Symbol = Symbol::small_int(0);

/// The three fields of a WME, in order.
#[inline]
pub(crate) fn fields(w: &Wme) -> [Symbol; 3] {
    [w.id, w.attr, w.value]
}

/// The key of `f` restricted to the fields in `mask` (bit 0 id, bit 1 attr, bit 2 value).
#[inline]
pub(crate) fn masked(f: [Symbol; 3], mask: u8) -> Key {
    let pick = |i: usize| if mask & (1 << i) != 0 { f[i] } else { PAD };
    [pick(0), pick(1), pick(2)]
}

/// Whether WME fields `f` carry join key `key` on the fields in `mask` (always, for mask 0):
/// the check a lookup in a plain, unhashed list makes for each entry.
#[inline]
pub(crate) fn has_key(f: &[Symbol; 3], mask: u8, key: &Key) -> bool {
    mask == 0 || masked(*f, mask) == *key
}

/// The dispatch entry for constant fields `mask` with values `f`.
#[inline]
fn dispatch_key(mask: u8, acceptable: bool, f: Key) -> BucketKey {
    BucketKey::new(mask as u32 | (acceptable as u32) << 8, f)
}

/// A test of one field against constants.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum ConstTest {
    /// Equal to a constant (a second equality; the first is in the dispatch key).
    Eq(Symbol),
    /// `field REL constant`.
    Rel(Rel, Symbol),
    /// One of these constants.
    OneOf(Box<[Symbol]>),
    /// A goal (state) identifier.
    Goal,
    /// An impasse identifier.
    Impasse,
    /// Never holds: a relational test whose variable nothing in scope binds.
    Never,
}

/// A test on one WME that needs no other WME.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub(crate) enum AlphaTest {
    /// A test of `field` against constants.
    Const {
        /// 0 id, 1 attr, 2 value.
        field: u8,
        /// The test.
        test: ConstTest,
    },
    /// `field[val] REL field[other]` (equality when `rel` is `None`): a variable bound by
    /// another field of the same pattern.
    Intra {
        /// The tested field.
        val: u8,
        /// The relation (`None`: equality).
        rel: Option<Rel>,
        /// The field that binds the variable.
        other: u8,
    },
}

/// What an alpha memory accepts.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub(crate) struct AmemSpec {
    /// Matches acceptable-preference WMEs (and only those) when set.
    pub acceptable: bool,
    /// Equality constants per field (the dispatch key).
    pub consts: [Option<Symbol>; 3],
    /// The other tests.
    pub tests: Vec<AlphaTest>,
}

impl AmemSpec {
    fn mask(&self) -> u8 {
        (0..3)
            .filter(|&i| self.consts[i].is_some())
            .fold(0, |m, i| m | (1 << i))
    }

    fn dispatch_key(&self) -> BucketKey {
        let f = [0, 1, 2].map(|i| self.consts[i].unwrap_or(PAD));
        dispatch_key(self.mask(), self.acceptable, f)
    }

    /// Whether `w` passes every test (constants included).
    pub(crate) fn accepts(&self, w: &Wme, syms: &Symbols) -> bool {
        let f = fields(w);
        w.acceptable() == self.acceptable
            && (0..3).all(|i| self.consts[i].is_none_or(|c| c == f[i]))
            && self.passes(w, syms)
    }

    /// Whether `w` passes the non-key tests.
    #[inline]
    pub(crate) fn passes(&self, w: &Wme, syms: &Symbols) -> bool {
        let f = fields(w);
        self.tests.iter().all(|t| match t {
            AlphaTest::Const { field, test } => {
                let v = f[*field as usize];
                match test {
                    ConstTest::Eq(c) => v == *c,
                    ConstTest::Rel(r, c) => rel_holds(*r, v, *c, syms),
                    ConstTest::OneOf(cs) => cs.contains(&v),
                    ConstTest::Goal => syms.is_goal(v),
                    ConstTest::Impasse => syms.is_impasse(v),
                    ConstTest::Never => false,
                }
            }
            AlphaTest::Intra { val, rel, other } => {
                let (a, b) = (f[*val as usize], f[*other as usize]);
                match rel {
                    None => a == b,
                    Some(r) => rel_holds(*r, a, b, syms),
                }
            }
        })
    }
}

/// An alpha memory.
#[derive(Clone, Debug, Default)]
pub(crate) struct Amem {
    /// What it accepts.
    pub spec: AmemSpec,
    /// Number of WMEs in it.
    pub count: u32,
    /// Its indexes; the first has mask 0 (all WMEs, one bucket).
    pub indexes: Vec<u32>,
    /// Head of the list of beta nodes currently linked as its successors (right
    /// unlinking: a node is linked only while its left memory is non-empty).
    pub succ: u32,
    /// Number of beta nodes reading it.
    pub refs: u32,
    /// Whether its hashed indexes hold its WMEs: only once it has outgrown
    /// [`AlphaNet::hash_at`] (a few WMEs are cheaper to pass over than to file by key) and
    /// lookups have passed over enough of them ([`AlphaNet::note_lookup`]); until then a
    /// lookup gets the plain list, to be filtered by key. Once hashed, hashed for good.
    pub hashed: bool,
    /// The joins below a first-pattern join that read it and are left-unlinked while it
    /// is empty (see [`crate::rete::beta::Node::left_unlinked`]).
    pub waiting: Vec<u32>,
    /// While it is an unhashed list past [`AlphaNet::hash_at`]: the entries lookups have
    /// passed over (see [`AlphaNet::note_lookup`]).
    pub passed_over: u64,
    /// The WMEs filed in it while an unhashed list past the threshold.
    pub filed: u64,
}

/// One index of an alpha memory: its WMEs bucketed by the fields in `mask`.
#[derive(Clone, Debug, Default)]
pub(crate) struct AIndex {
    /// The memory.
    pub amem: u32,
    /// Hashed fields (bit 0 id, 1 attr, 2 value).
    pub mask: u8,
    /// Number of beta nodes using it.
    pub users: u32,
    /// For mask 0, the single bucket.
    pub all: u32,
}

/// A WME's place in one index.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Entry {
    /// The WME.
    pub wme: u32,
    /// Next entry in the bucket.
    pub next: u32,
    /// Previous entry in the bucket.
    pub prev: u32,
    /// The bucket.
    pub bucket: u32,
    /// The index.
    pub index: u32,
    /// Next entry of the same WME (its entries in all indexes).
    pub next_of_wme: u32,
}

/// A bucket of an index: entries whose hashed fields are equal.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct ABucket {
    /// First entry.
    pub head: u32,
    /// Number of entries.
    pub len: u32,
}

/// How many entries lookups may pass over in an unhashed alpha memory, per WME hashing it
/// would file, before it is hashed (see [`AlphaNet::note_lookup`]).
pub(crate) const HASH_PAYBACK: u64 = 4;

/// The alpha network.
#[derive(Default)]
pub(crate) struct AlphaNet {
    /// Alpha memories.
    pub amems: Slots<Amem>,
    /// Their indexes.
    pub indexes: Slots<AIndex>,
    /// Index entries.
    pub entries: Pool<Entry>,
    /// Index buckets.
    pub buckets: Pool<ABucket>,
    /// (index, key) → bucket, for hashed indexes.
    pub map: BucketMap,
    /// Per WME (by arena index): head of its entry list.
    pub wme_entries: Vec<u32>,
    dispatch: FxMap<BucketKey, Vec<u32>>,
    /// Hashed index buckets emptied by WME removals but kept for their key's return;
    /// swept when they outnumber the rest four to one.
    empty: usize,
    /// Per combination of constant fields (a dispatch mask): the memories whose
    /// attribute is not a constant string and so may take a WME of any attribute.
    general_users: [u32; 8],
    /// The masks with such memories (bit `m` for mask `m`): probed for every WME.
    general_masks: u8,
    /// Per constant string attribute (by string index) and acceptable flag, the masks
    /// of the memories with that attribute: a WME is probed only on the masks some
    /// memory for its own attribute uses (a proposal's `(S1 ^operator O1 +)` is looked
    /// up on none when no rule tests acceptable `^operator` preferences), not on every
    /// mask in use. A probe skipped this way is one that would have found nothing.
    attr_masks: Vec<[u8; 2]>,
    /// How many memories each (string index, acceptable flag, mask) has, for `attr_masks`.
    attr_users: Vec<[[u32; 8]; 2]>,
    by_spec: FxMap<AmemSpec, u32>,
    /// A memory's hashed indexes are filled once it holds more WMEs than this and its
    /// lookups have passed over enough of them (at once, for 0).
    pub hash_at: u32,
    /// The memories with left-unlinking nodes whose WME count went from 0 to 1 or from 1
    /// to 0 in the current call (see [`Amem::waiting`]); the network takes them.
    pub flipped: Vec<u32>,
}

impl AlphaNet {
    /// An empty network whose memories are hashed once they hold more than `n` WMEs.
    pub(crate) fn with_hash_threshold(n: u32) -> AlphaNet {
        AlphaNet {
            hash_at: n,
            ..AlphaNet::default()
        }
    }

    /// Put `w` into every memory whose tests it passes; push those memories on `out`.
    pub(crate) fn add_wme(
        &mut self,
        w: WmeId,
        wme: &Wme,
        syms: &Symbols,
        wm: &WorkingMemory,
        out: &mut Vec<u32>,
    ) {
        let start = out.len();
        let f = fields(wme);
        let acceptable = wme.acceptable();
        let mut masks = self.general_masks;
        if let Some(i) = wme.attr.as_str_index()
            && let Some(by_flag) = self.attr_masks.get(i as usize)
        {
            masks |= by_flag[acceptable as usize];
        }
        // Lowest mask first, the order of a pass over all masks in use.
        while masks != 0 {
            let m = masks.trailing_zeros() as u8;
            masks &= masks - 1;
            if let Some(list) = self
                .dispatch
                .get(&dispatch_key(m, acceptable, masked(f, m)))
            {
                for &a in list {
                    if self.amems[a].spec.passes(wme, syms) {
                        out.push(a);
                    }
                }
            }
        }
        if self.wme_entries.len() <= w.0 as usize {
            self.wme_entries.resize(w.0 as usize + 1, NONE);
        }
        for &a in &out[start..] {
            self.insert(a, w, wme, wm);
        }
    }

    /// Take `w` out of every memory; push the memories it was in on `out`.
    pub(crate) fn remove_wme(&mut self, w: WmeId, wme: &Wme, out: &mut Vec<u32>) {
        let Some(head) = self.wme_entries.get_mut(w.0 as usize) else {
            return;
        };
        let mut e = std::mem::replace(head, NONE);
        while e != NONE {
            let next = self.entries[e].next_of_wme;
            let index = self.entries[e].index;
            if self.indexes[index].mask == 0 {
                let a = self.indexes[index].amem;
                let m = &mut self.amems[a];
                m.count -= 1;
                if m.count == 0 && !m.waiting.is_empty() {
                    self.flipped.push(a);
                }
                out.push(a);
            }
            self.unlink_entry(e, wme, true);
            e = next;
        }
        if self.empty >= 1024 && self.empty >= 4 * (self.buckets.live() - self.empty) {
            let buckets = &mut self.buckets;
            self.map.retain(|b| {
                let keep = buckets[b].len > 0;
                if !keep {
                    buckets.free(b);
                }
                keep
            });
            self.empty = 0;
        }
    }

    #[inline(always)]
    fn insert(&mut self, a: u32, w: WmeId, wme: &Wme, wm: &WorkingMemory) {
        let m = &mut self.amems[a];
        m.count += 1;
        if m.count == 1 && !m.waiting.is_empty() {
            self.flipped.push(a);
        }
        if !m.hashed && m.count > self.hash_at {
            if self.hash_at == 0 {
                self.hash_memory(a, wm);
            } else {
                m.filed += 1;
            }
        }
        let n = if self.amems[a].hashed {
            self.amems[a].indexes.len()
        } else {
            1
        };
        for i in 0..n {
            let index = self.amems[a].indexes[i];
            self.insert_entry(index, w, wme);
        }
    }

    /// A join is about to pass over the `count` WMEs of memory `a`, an unhashed list past
    /// the threshold: hash it once the lookups have passed over more entries than
    /// [`HASH_PAYBACK`] times what hashing would file (its WMEs now and those filed since
    /// it grew past the threshold). Filing a WME in a hashed index costs a bucket probe,
    /// often a new bucket and its removal later; passing one over costs a comparison. A
    /// memory many WMEs go through and few lookups read (Manners' operator augmentations,
    /// read once per application) stays a list; one read at every token (Hanoi's holds,
    /// Arithmetic's columns) is hashed after a few lookups. Returns whether it hashed.
    pub(crate) fn note_lookup(&mut self, a: u32, wm: &WorkingMemory) -> bool {
        let m = &mut self.amems[a];
        m.passed_over += m.count as u64;
        if m.passed_over > HASH_PAYBACK * (m.filed + m.count as u64) {
            self.hash_memory(a, wm);
            return true;
        }
        false
    }

    /// Fill memory `a`'s hashed indexes with the WMEs it holds; from now on they are kept.
    fn hash_memory(&mut self, a: u32, wm: &WorkingMemory) {
        self.amems[a].hashed = true;
        for i in 1..self.amems[a].indexes.len() {
            let ix = self.amems[a].indexes[i];
            self.fill_index(a, ix, wm);
        }
    }

    /// Put every WME of memory `a` into its index `ix`, oldest first, so that each bucket
    /// lists its WMEs newest first as the memory's list does (the order joins meet them in).
    fn fill_index(&mut self, a: u32, ix: u32, wm: &WorkingMemory) {
        let all = self.indexes[self.amems[a].indexes[0]].all;
        let mut wmes = Vec::with_capacity(self.buckets[all].len as usize);
        let mut e = self.buckets[all].head;
        while e != NONE {
            wmes.push(WmeId(self.entries[e].wme));
            e = self.entries[e].next;
        }
        for &w in wmes.iter().rev() {
            self.insert_entry(ix, w, wm.wme(w));
        }
    }

    #[inline(always)]
    fn insert_entry(&mut self, index: u32, w: WmeId, wme: &Wme) {
        let b = self.bucket_for(index, wme);
        let head = self.buckets[b].head;
        if head == NONE && self.indexes[index].mask != 0 {
            self.empty -= 1;
        }
        let e = self.entries.alloc(Entry {
            wme: w.0,
            next: head,
            prev: NONE,
            bucket: b,
            index,
            next_of_wme: self.wme_entries[w.0 as usize],
        });
        if head != NONE {
            self.entries[head].prev = e;
        }
        self.buckets[b].head = e;
        self.buckets[b].len += 1;
        self.wme_entries[w.0 as usize] = e;
    }

    fn bucket_for(&mut self, index: u32, wme: &Wme) -> u32 {
        let ix = &self.indexes[index];
        if ix.mask == 0 {
            return ix.all;
        }
        let (mask, key) = (ix.mask, masked(fields(wme), ix.mask));
        if let Some(b) = self.map.get(index, mask, &key) {
            return b;
        }
        let b = self.buckets.alloc(ABucket { head: NONE, len: 0 });
        self.map.insert(index, mask, &key, b);
        self.empty += 1;
        b
    }

    /// Unlink entry `e` from its bucket (not from its WME's list) and free it; an emptied
    /// bucket is kept for its key's return when `keep` (a WME leaving), else dropped (its
    /// index going).
    #[inline(always)]
    fn unlink_entry(&mut self, e: u32, wme: &Wme, keep: bool) {
        let Entry {
            next,
            prev,
            bucket,
            index,
            ..
        } = self.entries[e];
        if prev != NONE {
            self.entries[prev].next = next;
        } else {
            self.buckets[bucket].head = next;
        }
        if next != NONE {
            self.entries[next].prev = prev;
        }
        self.buckets[bucket].len -= 1;
        let mask = self.indexes[index].mask;
        if self.buckets[bucket].len == 0 && mask != 0 {
            if keep {
                self.empty += 1;
            } else {
                self.map.remove(index, mask, &masked(fields(wme), mask));
                self.buckets.free(bucket);
            }
        }
        self.entries.free(e);
    }

    /// The bucket of `index` holding WMEs with key `key`, if any (the index is filled:
    /// mask 0, or its memory is hashed).
    #[inline]
    pub(crate) fn bucket(&self, index: u32, key: &Key) -> Option<u32> {
        let ix = &self.indexes[index];
        if ix.mask == 0 {
            Some(ix.all)
        } else {
            self.map.get(index, ix.mask, key)
        }
    }

    /// The memory for `spec`, made (and filled from `live`) if new; counts one more user.
    pub(crate) fn acquire<'w>(
        &mut self,
        spec: AmemSpec,
        live: impl Iterator<Item = (WmeId, &'w Wme)>,
        syms: &Symbols,
        wm: &WorkingMemory,
    ) -> u32 {
        if let Some(&a) = self.by_spec.get(&spec) {
            self.amems[a].refs += 1;
            return a;
        }
        let a = self.amems.alloc(Amem {
            spec: spec.clone(),
            count: 0,
            indexes: Vec::new(),
            succ: NONE,
            refs: 1,
            hashed: false,
            waiting: Vec::new(),
            passed_over: 0,
            filed: 0,
        });
        let all = self.buckets.alloc(ABucket { head: NONE, len: 0 });
        let ix = self.indexes.alloc(AIndex {
            amem: a,
            mask: 0,
            users: 1,
            all,
        });
        self.amems[a].indexes.push(ix);
        self.dispatch
            .entry(spec.dispatch_key())
            .or_default()
            .push(a);
        self.count_mask(&spec, true);
        self.by_spec.insert(spec, a);
        for (w, wme) in live {
            if self.amems[a].spec.accepts(wme, syms) {
                if self.wme_entries.len() <= w.0 as usize {
                    self.wme_entries.resize(w.0 as usize + 1, NONE);
                }
                self.insert(a, w, wme, wm);
            }
        }
        a
    }

    /// Count memory spec `spec` in (`add`) or out of the masks `add_wme` probes.
    fn count_mask(&mut self, spec: &AmemSpec, add: bool) {
        let m = spec.mask() as usize;
        let (users, bits) = match spec.consts[1].and_then(Symbol::as_str_index) {
            Some(i) => {
                let (i, flag) = (i as usize, spec.acceptable as usize);
                if self.attr_masks.len() <= i {
                    self.attr_masks.resize(i + 1, [0; 2]);
                    self.attr_users.resize(i + 1, [[0; 8]; 2]);
                }
                (
                    &mut self.attr_users[i][flag][m],
                    &mut self.attr_masks[i][flag],
                )
            }
            None => (&mut self.general_users[m], &mut self.general_masks),
        };
        if add {
            *users += 1;
        } else {
            *users -= 1;
        }
        if *users > 0 {
            *bits |= 1 << m;
        } else {
            *bits &= !(1 << m);
        }
    }

    /// The index of memory `a` on `mask`, made (and filled) if new; counts one more user.
    pub(crate) fn acquire_index(&mut self, a: u32, mask: u8, wm: &WorkingMemory) -> u32 {
        for &ix in &self.amems[a].indexes {
            if self.indexes[ix].mask == mask {
                self.indexes[ix].users += 1;
                return ix;
            }
        }
        let ix = self.indexes.alloc(AIndex {
            amem: a,
            mask,
            users: 1,
            all: NONE,
        });
        self.amems[a].indexes.push(ix);
        if self.amems[a].hashed {
            self.fill_index(a, ix, wm);
        }
        ix
    }

    /// One user fewer for index `ix`; a hashed index nobody uses is dropped.
    pub(crate) fn release_index(&mut self, ix: u32, wm: &WorkingMemory) {
        self.indexes[ix].users -= 1;
        if self.indexes[ix].users > 0 || self.indexes[ix].mask == 0 {
            return;
        }
        let a = self.indexes[ix].amem;
        self.drop_entries_of(&[ix], a, wm);
        self.amems[a].indexes.retain(|&i| i != ix);
        self.indexes.free(ix);
    }

    /// Remove the entries of the indexes `ixs` (all of memory `a`'s or some) from the
    /// WMEs' lists and the buckets.
    fn drop_entries_of(&mut self, ixs: &[u32], a: u32, wm: &WorkingMemory) {
        let all = self.indexes[self.amems[a].indexes[0]].all;
        let mut wmes = Vec::with_capacity(self.buckets[all].len as usize);
        let mut e = self.buckets[all].head;
        while e != NONE {
            wmes.push(self.entries[e].wme);
            e = self.entries[e].next;
        }
        for w in wmes {
            let wme = *wm.wme(WmeId(w));
            let mut prev = NONE;
            let mut e = self.wme_entries[w as usize];
            while e != NONE {
                let next = self.entries[e].next_of_wme;
                if ixs.contains(&self.entries[e].index) {
                    if prev == NONE {
                        self.wme_entries[w as usize] = next;
                    } else {
                        self.entries[prev].next_of_wme = next;
                    }
                    self.unlink_entry(e, &wme, false);
                } else {
                    prev = e;
                }
                e = next;
            }
        }
    }

    /// One user fewer for memory `a`; a memory nobody reads is dropped with its WMEs.
    pub(crate) fn release(&mut self, a: u32, wm: &WorkingMemory) {
        self.amems[a].refs -= 1;
        if self.amems[a].refs > 0 {
            return;
        }
        let ixs = self.amems[a].indexes.clone();
        self.drop_entries_of(&ixs, a, wm);
        let all = self.indexes[ixs[0]].all;
        self.buckets.free(all);
        for ix in ixs {
            self.indexes.free(ix);
        }
        let amem = self.amems.free(a).expect("live memory");
        let dk = amem.spec.dispatch_key();
        if let Some(list) = self.dispatch.get_mut(&dk) {
            list.retain(|&x| x != a);
            if list.is_empty() {
                self.dispatch.remove(&dk);
            }
        }
        self.count_mask(&amem.spec, false);
        self.by_spec.remove(&amem.spec);
    }
}
