//! Minimal deterministic PRNG: SplitMix64 (Steele, Lea & Flood 2014;
//! reference constants from Vigna's public-domain splitmix64.c).

/// SplitMix64 generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SplitMix64 {
    pub state: u64,
}

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    fn mix(mut z: u64) -> u64 {
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        Self::mix(self.state)
    }

    /// Counter-based value: the `index`-th output of a stream seeded by `seed`
    /// (random access without state).
    pub fn hash(seed: u64, index: u64) -> HashValue {
        HashValue(Self::mix(seed.wrapping_add(index.wrapping_add(1).wrapping_mul(0x9E37_79B9_7F4A_7C15))))
    }
}

/// A 64-bit random value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HashValue(pub u64);

impl HashValue {
    /// Uniform in the open interval (0, 1).
    pub fn to_unit_open(self) -> f64 {
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_outputs() {
        // splitmix64.c with seed 1234567: first outputs.
        let mut g = SplitMix64::new(1234567);
        assert_eq!(g.next(), 6457827717110365317);
        assert_eq!(g.next(), 3203168211198807973);
        // The counter form equals the sequential stream.
        assert_eq!(SplitMix64::hash(1234567, 0).0, 6457827717110365317);
        assert_eq!(SplitMix64::hash(1234567, 1).0, 3203168211198807973);
        let u = SplitMix64::hash(0, 0).to_unit_open();
        assert!(u > 0.0 && u < 1.0);
    }
}
