//! Reproducible random numbers for the unit tests: a 64-bit linear congruential
//! generator (Knuth's MMIX constants), the same stream on every machine.

use glam::DVec3;

pub(crate) struct Lcg(pub u64);

impl Lcg {
    /// The next state (its high bits are the most random).
    pub(crate) fn bits(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0
    }

    /// The next number in [0, 1).
    pub(crate) fn unit(&mut self) -> f64 {
        (self.bits() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A point of the cube [-scale, scale)³.
    pub(crate) fn vec(&mut self, scale: f64) -> DVec3 {
        DVec3::new(self.unit(), self.unit(), self.unit()) * 2.0 * scale - scale
    }
}

/// The stream of `Lcg(seed)` as numbers in [-0.5, 0.5).
pub(crate) fn centred(seed: u64) -> impl FnMut() -> f64 {
    let mut numbers = Lcg(seed);
    move || numbers.unit() - 0.5
}
