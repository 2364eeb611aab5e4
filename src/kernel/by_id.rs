//! Lists kept per identifier (its WMEs, its slots), indexed by the identifier's table
//! entry instead of hashed: identifier entries are reused once collected, so the lists'
//! storage is reused with them and a long run allocates nothing new for them.

use crate::wm::Symbol;

/// A list of `T` per identifier; an identifier with an empty list has none.
#[derive(Debug)]
pub(super) struct ById<T> {
    lists: Vec<Vec<T>>,
}

impl<T> Default for ById<T> {
    fn default() -> Self {
        ById { lists: Vec::new() }
    }
}

impl<T> ById<T> {
    fn index(s: Symbol) -> Option<usize> {
        s.as_id().map(|i| i as usize)
    }

    /// Append to `id`'s list.
    pub(super) fn push(&mut self, id: Symbol, x: T) {
        let Some(i) = Self::index(id) else { return };
        if self.lists.len() <= i {
            self.lists.resize_with(i + 1, Vec::new);
        }
        self.lists[i].push(x);
    }

    /// `id`'s list, if it has one.
    pub(super) fn get(&self, id: &Symbol) -> Option<&Vec<T>> {
        self.lists.get(Self::index(*id)?).filter(|l| !l.is_empty())
    }

    /// `id`'s list, to change.
    pub(super) fn get_mut(&mut self, id: &Symbol) -> Option<&mut Vec<T>> {
        self.lists.get_mut(Self::index(*id)?)
    }

    /// Whether `id` has a list.
    pub(super) fn contains_key(&self, id: &Symbol) -> bool {
        self.get(id).is_some()
    }

    /// Empty `id`'s list (keeping its storage).
    pub(super) fn remove(&mut self, id: &Symbol) {
        if let Some(l) = self.get_mut(id) {
            l.clear();
        }
    }

    /// The identifiers with a list.
    pub(super) fn keys(&self) -> impl Iterator<Item = Symbol> + '_ {
        self.lists
            .iter()
            .enumerate()
            .filter(|(_, l)| !l.is_empty())
            .map(|(i, _)| Symbol::id(i as u32))
    }
}
