//! Union-find (disjoint sets) with path halving and union by size: the workhorse of colimits
//! and of congruence closure in presentations.

/// Disjoint sets over `0..n`.
#[derive(Clone, Debug, Default)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    /// `n` singleton sets.
    pub fn new(n: usize) -> UnionFind {
        UnionFind { parent: (0..n as u32).collect(), size: vec![1; n] }
    }
    /// Adds a singleton set; returns its element.
    pub fn push(&mut self) -> u32 {
        self.parent.push(self.parent.len() as u32);
        self.size.push(1);
        self.parent.len() as u32 - 1
    }
    /// The number of elements.
    pub fn len(&self) -> usize {
        self.parent.len()
    }
    /// Whether there are no elements.
    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }
    /// The representative of `x`'s set.
    pub fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let p = self.parent[x as usize];
            self.parent[x as usize] = self.parent[p as usize];
            x = p;
        }
        x
    }
    /// Merges the sets of `a` and `b`; returns the new representative and whether they differed.
    pub fn union(&mut self, a: u32, b: u32) -> (u32, bool) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra == rb {
            return (ra, false);
        }
        let (big, small) = if self.size[ra as usize] >= self.size[rb as usize] { (ra, rb) } else { (rb, ra) };
        self.parent[small as usize] = big;
        self.size[big as usize] += self.size[small as usize];
        (big, true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn unions_are_transitive() {
        let mut u = UnionFind::new(5);
        u.union(0, 1);
        u.union(3, 4);
        assert_ne!(u.find(0), u.find(3));
        u.union(1, 4);
        assert_eq!(u.find(0), u.find(3));
        assert_ne!(u.find(2), u.find(0));
    }
}
