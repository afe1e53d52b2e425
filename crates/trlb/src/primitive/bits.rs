//! Fixed-width bit sets for the running-buffer search and a fast hasher for them.

use std::hash::{BuildHasherDefault, Hasher};

/// A set of vertices `0..64 * W`.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(crate) struct Bits<const W: usize>(pub(crate) [u64; W]);

impl<const W: usize> Bits<W> {
    pub(crate) const EMPTY: Self = Bits([0; W]);

    /// `{0, .., k-1}`.
    pub(crate) fn full(k: usize) -> Self {
        let mut b = Self::EMPTY;
        for i in 0..k {
            b.set(i);
        }
        b
    }

    #[inline]
    pub(crate) fn get(&self, i: usize) -> bool {
        self.0[i / 64] >> (i % 64) & 1 == 1
    }

    #[inline]
    pub(crate) fn set(&mut self, i: usize) {
        self.0[i / 64] |= 1 << (i % 64);
    }

    #[inline]
    pub(crate) fn clear(&mut self, i: usize) {
        self.0[i / 64] &= !(1 << (i % 64));
    }

    #[inline]
    pub(crate) fn or(mut self, o: Self) -> Self {
        for k in 0..W {
            self.0[k] |= o.0[k];
        }
        self
    }

    #[inline]
    pub(crate) fn and(mut self, o: Self) -> Self {
        for k in 0..W {
            self.0[k] &= o.0[k];
        }
        self
    }

    /// `self \ o`.
    #[inline]
    pub(crate) fn andnot(mut self, o: Self) -> Self {
        for k in 0..W {
            self.0[k] &= !o.0[k];
        }
        self
    }

    #[inline]
    pub(crate) fn count(&self) -> usize {
        self.0.iter().map(|w| w.count_ones() as usize).sum()
    }

    #[inline]
    pub(crate) fn is_empty(&self) -> bool {
        self.0.iter().all(|&w| w == 0)
    }

    /// Removes and returns the smallest element.
    #[inline]
    pub(crate) fn pop_first(&mut self) -> Option<usize> {
        for k in 0..W {
            let w = self.0[k];
            if w != 0 {
                self.0[k] = w & (w - 1);
                return Some(k * 64 + w.trailing_zeros() as usize);
            }
        }
        None
    }

    /// The elements in increasing order.
    pub(crate) fn ones(self) -> impl Iterator<Item = usize> {
        let mut s = self;
        std::iter::from_fn(move || s.pop_first())
    }
}

/// A multiply-rotate hasher with a final avalanche; plenty for bit-set keys.
#[derive(Default, Clone, Copy)]
pub(crate) struct FastHasher(u64);

impl FastHasher {
    #[inline]
    fn add(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(23) ^ x).wrapping_mul(0x9e37_79b9_7f4a_7c15);
    }
}

impl Hasher for FastHasher {
    #[inline]
    fn finish(&self) -> u64 {
        let mut h = self.0;
        h ^= h >> 33;
        h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
        h ^= h >> 33;
        h
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.add(u64::from(b));
        }
    }

    #[inline]
    fn write_u64(&mut self, x: u64) {
        self.add(x);
    }

    #[inline]
    fn write_usize(&mut self, x: usize) {
        self.add(x as u64);
    }
}

/// Build-hasher of [`FastHasher`].
pub(crate) type FastBuild = BuildHasherDefault<FastHasher>;
