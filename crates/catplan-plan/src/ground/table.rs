//! The states of a ground search: bit sets of fluents packed one after another in one array,
//! with a hash table of their ids (a duplicate is one hash and one comparison of a few words).

use hashbrown::HashTable;

/// Distinct states of `words` 64-bit words each.
pub(crate) struct StateTable {
    words: usize,
    data: Vec<u64>,
    table: HashTable<u32>,
}

impl std::fmt::Debug for StateTable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "StateTable({} states of {} words)", self.len(), self.words)
    }
}

/// State `id` of the packed states `data`, `words` words each.
fn slot(data: &[u64], words: usize, id: u32) -> &[u64] {
    &data[id as usize * words..(id as usize + 1) * words]
}

/// A hash of a state's words (FxHash's multiply-rotate, one step per word).
fn hash(state: &[u64]) -> u64 {
    const K: u64 = 0xf135_7aea_2e62_a9c5;
    state.iter().fold(state.len() as u64, |h, &w| (h ^ w).wrapping_mul(K).rotate_left(26))
}

impl StateTable {
    /// An empty table of states `words` words long.
    pub(crate) fn new(words: usize) -> StateTable {
        StateTable { words, data: Vec::new(), table: HashTable::new() }
    }

    /// The number of states.
    pub(crate) fn len(&self) -> usize {
        self.table.len()
    }

    /// A stored state.
    pub(crate) fn get(&self, id: u32) -> &[u64] {
        slot(&self.data, self.words, id)
    }

    /// The bytes the states take.
    pub(crate) fn bytes(&self) -> usize {
        self.data.capacity() * 8 + self.table.capacity() * 5
    }

    /// Stores `state` unless it is stored; returns its id and whether it is new.
    pub(crate) fn insert(&mut self, state: &[u64]) -> (u32, bool) {
        let h = hash(state);
        if let Some(&id) = self.table.find(h, |&id| slot(&self.data, self.words, id) == state) {
            return (id, false);
        }
        let id = self.table.len() as u32;
        self.data.extend_from_slice(state);
        let (words, data) = (self.words, &self.data);
        self.table.insert_unique(h, id, |&id| hash(slot(data, words, id)));
        (id, true)
    }
}
