//! Rows of numbers stored flat: the preconditions and effects of ground actions.

/// Rows of `u32`s stored flat (compressed sparse rows): row `i` is
/// `items[start[i]..start[i + 1]]`.
#[derive(Clone, Debug)]
pub(crate) struct Rows {
    pub(crate) start: Vec<u32>,
    pub(crate) items: Vec<u32>,
}

impl Default for Rows {
    fn default() -> Rows {
        Rows::new()
    }
}

impl Rows {
    /// No rows.
    pub(crate) fn new() -> Rows {
        Rows { start: vec![0], items: Vec::new() }
    }

    /// The number of rows.
    pub(crate) fn len(&self) -> usize {
        self.start.len() - 1
    }

    /// Appends a row.
    pub(crate) fn push(&mut self, row: impl IntoIterator<Item = u32>) {
        self.items.extend(row);
        self.start.push(self.items.len() as u32);
    }

    /// Row `i`.
    pub(crate) fn row(&self, i: usize) -> &[u32] {
        &self.items[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The length of each row.
    pub(crate) fn lens(&self) -> Vec<u32> {
        self.start.windows(2).map(|w| w[1] - w[0]).collect()
    }

    /// The transpose: row `j` lists, in increasing order, the rows `i` that hold `j`.
    pub(crate) fn transpose(&self, n: usize) -> Rows {
        let mut start = vec![0u32; n + 1];
        for &j in &self.items {
            start[j as usize + 1] += 1;
        }
        for j in 0..n {
            start[j + 1] += start[j];
        }
        let mut next = start.clone();
        let mut items = vec![0u32; self.items.len()];
        for i in 0..self.start.len() - 1 {
            for &j in self.row(i) {
                items[next[j as usize] as usize] = i as u32;
                next[j as usize] += 1;
            }
        }
        Rows { start, items }
    }
}
