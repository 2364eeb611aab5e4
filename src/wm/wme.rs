//! WMEs and the working-memory arena.

use super::Symbol;
use std::fmt;

/// Index of a WME in the arena. Stable while the WME lives; reused after it is removed
/// (timetags are never reused).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct WmeId(pub u32);

/// A working-memory element `(id ^attr value)`.
///
/// 32 bytes, aligned to 32, so that a WME never straddles two cache lines (the joins read
/// one per token step): the acceptable flag rides in the low bit of the timetag's word.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
#[repr(C, align(32))]
pub struct Wme {
    /// The identifier.
    pub id: Symbol,
    /// The attribute.
    pub attr: Symbol,
    /// The value.
    pub value: Symbol,
    /// The timetag, shifted left by one, with the acceptable flag in bit 0.
    tag: u64,
}

impl fmt::Debug for Wme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Wme")
            .field("id", &self.id)
            .field("attr", &self.attr)
            .field("value", &self.value)
            .field("acceptable", &self.acceptable())
            .field("timetag", &self.timetag())
            .finish()
    }
}

impl Wme {
    /// The WME `(id ^attr value [+])` with Soar's timetag `timetag` (below 2⁶³).
    #[inline]
    pub fn new(id: Symbol, attr: Symbol, value: Symbol, acceptable: bool, timetag: u64) -> Wme {
        Wme {
            id,
            attr,
            value,
            tag: timetag << 1 | u64::from(acceptable),
        }
    }

    /// An acceptable-preference WME (`^operator O1 +`), matched only by `+` tests.
    #[inline]
    pub fn acceptable(&self) -> bool {
        self.tag & 1 != 0
    }

    /// Soar's timetag: the order WMEs were added, from 1.
    #[inline]
    pub fn timetag(&self) -> u64 {
        self.tag >> 1
    }

    /// Field `f`: 0 the identifier, 1 the attribute, otherwise the value.
    #[inline]
    pub fn field(&self, f: u8) -> Symbol {
        match f {
            0 => self.id,
            1 => self.attr,
            _ => self.value,
        }
    }
}

/// The timetag of a free arena slot.
const FREE: u64 = 0;

/// Working memory: an arena of WMEs with a free list. A free slot keeps its last WME with
/// timetag 0 (timetags start at 1), so that reading a live one, which the matcher does in
/// every join, is an index and nothing more.
#[derive(Clone, Debug)]
pub struct WorkingMemory {
    slots: Vec<Wme>,
    free: Vec<u32>,
    next_timetag: u64,
    live: usize,
}

impl Default for WorkingMemory {
    fn default() -> Self {
        WorkingMemory::new()
    }
}

impl WorkingMemory {
    /// An empty working memory; the first WME gets timetag 1 (0 marks a free slot).
    pub fn new() -> WorkingMemory {
        WorkingMemory {
            slots: Vec::new(),
            free: Vec::new(),
            next_timetag: 1,
            live: 0,
        }
    }

    /// Add a WME and return its index. Working memory does not check for duplicates:
    /// that is the kernel's business (Soar merges equal preferences into one WME).
    pub fn add(&mut self, id: Symbol, attr: Symbol, value: Symbol, acceptable: bool) -> WmeId {
        let wme = Wme::new(id, attr, value, acceptable, self.next_timetag);
        self.next_timetag += 1;
        self.live += 1;
        match self.free.pop() {
            Some(i) => {
                self.slots[i as usize] = wme;
                WmeId(i)
            }
            None => {
                self.slots.push(wme);
                WmeId(self.slots.len() as u32 - 1)
            }
        }
    }

    /// Remove a WME; returns it, or `None` if it was not there.
    pub fn remove(&mut self, w: WmeId) -> Option<Wme> {
        let slot = self.slots.get_mut(w.0 as usize)?;
        if slot.timetag() == FREE {
            return None;
        }
        let wme = *slot;
        slot.tag = FREE;
        self.free.push(w.0);
        self.live -= 1;
        Some(wme)
    }

    /// The WME at `w`, if it is live.
    pub fn get(&self, w: WmeId) -> Option<&Wme> {
        self.slots.get(w.0 as usize).filter(|s| s.timetag() != FREE)
    }

    /// The WME at `w`: only for indices the caller holds (a removed one's slot may hold
    /// it still, or a newer WME).
    #[inline]
    pub fn wme(&self, w: WmeId) -> &Wme {
        let s = &self.slots[w.0 as usize];
        debug_assert!(s.timetag() != FREE, "a removed WME");
        s
    }

    /// Number of live WMEs.
    pub fn len(&self) -> usize {
        self.live
    }

    /// Whether working memory is empty.
    pub fn is_empty(&self) -> bool {
        self.live == 0
    }

    /// All live WMEs with their indices, in arena order.
    pub fn iter(&self) -> impl Iterator<Item = (WmeId, &Wme)> {
        self.slots
            .iter()
            .enumerate()
            .filter(|(_, s)| s.timetag() != FREE)
            .map(|(i, w)| (WmeId(i as u32), w))
    }

    /// The timetag the next WME will get.
    pub fn next_timetag(&self) -> u64 {
        self.next_timetag
    }

    /// Capacity of the arena (live plus free slots), for memory reports.
    pub fn capacity(&self) -> usize {
        self.slots.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A WME is half a cache line and never straddles two; its flag and timetag share a
    /// word without disturbing each other.
    #[test]
    fn a_wme_is_32_aligned_bytes_and_keeps_its_flag_and_timetag() {
        assert_eq!(std::mem::size_of::<Wme>(), 32);
        assert_eq!(std::mem::align_of::<Wme>(), 32);
        let (a, b) = (Symbol::id(1), Symbol::string(2));
        for (acceptable, timetag) in [(false, 1), (true, 1), (true, (1 << 62) + 5), (false, 0)] {
            let w = Wme::new(a, b, a, acceptable, timetag);
            assert_eq!((w.acceptable(), w.timetag()), (acceptable, timetag));
        }
        let mut wm = WorkingMemory::new();
        let plus = wm.add(a, b, a, true);
        let plain = wm.add(a, b, a, false);
        assert!(wm.wme(plus).acceptable() && !wm.wme(plain).acceptable());
        assert_eq!((wm.wme(plus).timetag(), wm.wme(plain).timetag()), (1, 2));
        assert_eq!(wm.remove(plus).map(|w| w.acceptable()), Some(true));
        assert!(wm.get(plus).is_none());
    }

    #[test]
    fn removed_wmes_are_gone_and_their_slots_reused_with_new_timetags() {
        let mut wm = WorkingMemory::default();
        let (s, a) = (Symbol::id(1), Symbol::string(2));
        let w1 = wm.add(s, a, Symbol::int(1), false);
        let w2 = wm.add(s, a, Symbol::int(2), true);
        assert_eq!(wm.wme(w1).timetag(), 1);
        assert_eq!(wm.remove(w1).map(|w| w.value), Some(Symbol::int(1)));
        // Gone for every reader but `wme`, which only takes live indices.
        assert!(wm.get(w1).is_none());
        assert_eq!(wm.remove(w1), None);
        assert_eq!(wm.len(), 1);
        assert_eq!(wm.iter().map(|(w, _)| w).collect::<Vec<_>>(), [w2]);
        // The slot is reused; the timetag is not.
        let w3 = wm.add(s, a, Symbol::int(3), false);
        assert_eq!(w3, w1);
        assert_eq!(
            wm.get(w3).map(|w| (w.value, w.timetag())),
            Some((Symbol::int(3), 3))
        );
        assert_eq!((wm.len(), wm.capacity(), wm.next_timetag()), (2, 2, 4));
    }
}
