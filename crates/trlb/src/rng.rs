//! The one random generator of the library: seeded explicitly, portable across platforms.

use rand::SeedableRng;

/// The generator every randomised component draws from (PCG 64-bit MCG).
pub type Rng = rand_pcg::Pcg64Mcg;

/// A generator seeded from `seed`; equal seeds give equal streams on every platform.
pub fn rng_from_seed(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}
