//! Bit sets as slices of 64-bit words: the ground form's states and the landmarks a path
//! reached.

/// Sets bit `i`.
pub(crate) fn set_bit(bits: &mut [u64], i: u32) {
    bits[(i / 64) as usize] |= 1 << (i % 64);
}

/// Clears bit `i`.
pub(crate) fn clear_bit(bits: &mut [u64], i: u32) {
    bits[(i / 64) as usize] &= !(1 << (i % 64));
}

/// Whether bit `i` is set.
pub(crate) fn has_bit(bits: &[u64], i: u32) -> bool {
    bits[(i / 64) as usize] >> (i % 64) & 1 == 1
}

/// The set bits, in increasing order.
pub(crate) fn ones(bits: &[u64]) -> Ones<'_> {
    Ones { bits, word: 0, rest: bits.first().copied().unwrap_or(0) }
}

/// The iterator of [`ones`]: the word it is in, and that word's bits not yet returned.
pub(crate) struct Ones<'a> {
    bits: &'a [u64],
    word: usize,
    rest: u64,
}

impl Iterator for Ones<'_> {
    type Item = usize;

    fn next(&mut self) -> Option<usize> {
        while self.rest == 0 {
            self.word += 1;
            self.rest = *self.bits.get(self.word)?;
        }
        let bit = self.rest.trailing_zeros() as usize;
        self.rest &= self.rest - 1;
        Some(self.word * 64 + bit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ones_are_the_bits_set() {
        let mut bits = vec![0u64; 3];
        for i in [0, 5, 63, 64, 130] {
            set_bit(&mut bits, i);
        }
        clear_bit(&mut bits, 5);
        assert_eq!(ones(&bits).collect::<Vec<_>>(), vec![0, 63, 64, 130]);
        assert!(has_bit(&bits, 63) && !has_bit(&bits, 5));
    }
}
