//! Random numbers and the values the fuzzer feeds to an FMU: Reals from the whole f64 range
//! (zeros, subnormals, tiny, huge, infinities, NaNs with payloads, arbitrary bit patterns) mixed
//! with values near a variable's declared start/min/max, Integers, Booleans, strings, and
//! mutations of serialized FMU states.

/// xoshiro256** (Blackman & Vigna 2018), seeded through SplitMix64.
#[derive(Clone, Debug)]
pub struct Rng {
    s: [u64; 4],
}

pub fn splitmix(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    pub fn new(seed: u64) -> Rng {
        let mut x = seed;
        Rng { s: [splitmix(&mut x), splitmix(&mut x), splitmix(&mut x), splitmix(&mut x)] }
    }

    pub fn next_u64(&mut self) -> u64 {
        let r = self.s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = self.s[1] << 17;
        self.s[2] ^= self.s[0];
        self.s[3] ^= self.s[1];
        self.s[1] ^= self.s[2];
        self.s[0] ^= self.s[3];
        self.s[2] ^= t;
        self.s[3] = self.s[3].rotate_left(45);
        r
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in 0..n (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (((self.next_u64() >> 32) * n as u64) >> 32) as usize
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }

    /// Index drawn with the given weights.
    pub fn weighted(&mut self, w: &[f64]) -> usize {
        let total: f64 = w.iter().sum();
        let mut x = self.unit() * total;
        for (i, &wi) in w.iter().enumerate() {
            if x < wi {
                return i;
            }
            x -= wi;
        }
        w.len() - 1
    }

    /// A Real from the whole f64 range.
    pub fn any_f64(&mut self) -> f64 {
        let sign = if self.chance(0.5) { -1.0 } else { 1.0 };
        match self.below(12) {
            0 => *self.pick(&[0.0, -0.0, 1.0, -1.0, 0.5, 2.0]),
            1 => f64::from_bits(self.next_u64() & 0x000f_ffff_ffff_ffff) * sign, // subnormal
            2 => *self.pick(&[f64::MIN_POSITIVE, 5e-324, f64::EPSILON, 1e-300, 1e-30, 1e-12]) * sign,
            3 => *self.pick(&[f64::MAX, 1e308, 1e300, 1e100, 1e30, 1e15, 1e10, 1e6]) * sign,
            4 => *self.pick(&[f64::INFINITY, f64::NEG_INFINITY]),
            5 => f64::from_bits(0x7ff0_0000_0000_0001 | self.next_u64() & 0x800f_ffff_ffff_ffff), // NaN, any payload
            6 | 7 => f64::from_bits(self.next_u64()),                                             // any bit pattern
            8 | 9 => sign * 10f64.powf(self.unit() * 616.0 - 308.0), // log-uniform magnitude
            10 => sign * self.unit() * 10.0,
            _ => sign * (self.below(2000) as f64),
        }
    }

    /// A Real for a variable with the given declared start/min/max: often near them, otherwise
    /// from the whole range.
    pub fn real_for(&mut self, start: Option<f64>, min: Option<f64>, max: Option<f64>) -> f64 {
        let lo = min.unwrap_or(-1e6);
        let hi = max.unwrap_or(1e6);
        match self.below(10) {
            0 => start.unwrap_or(0.0),
            1 => start.unwrap_or(0.0) * (1.0 + (self.unit() - 0.5) * 0.2),
            2 => lo,
            3 => hi,
            4 | 5 => lo + (hi - lo) * self.unit(),
            6 => *self.pick(&[next_down(lo), next_up(hi), lo - 1.0, hi + 1.0]),
            _ => self.any_f64(),
        }
    }

    /// A positive step size: mostly plausible (1e-4 … 10 s, log-uniform), sometimes long
    /// (1e3 … 1e10 s), else from the whole range.
    pub fn step_size(&mut self) -> f64 {
        match self.below(10) {
            0..=5 => 10f64.powf(self.unit() * 5.0 - 4.0),
            6 => 10f64.powf(self.unit() * 7.0 + 3.0), // 1e3 … 1e10: around the work bounds
            _ => self.any_f64(),
        }
    }

    pub fn integer_for(&mut self, start: Option<i32>, min: Option<f64>, max: Option<f64>) -> i32 {
        let lo = min.map_or(-100, |x| x.max(i32::MIN as f64) as i32);
        let hi = max.map_or(100, |x| x.min(i32::MAX as f64) as i32);
        match self.below(9) {
            0 => start.unwrap_or(0),
            1 => lo,
            2 => hi,
            3 | 4 => lo.saturating_add(self.below((hi as i64 - lo as i64 + 1).clamp(1, 1 << 30) as usize) as i32),
            5 => lo.saturating_sub(1),
            6 => hi.saturating_add(1),
            7 => *self.pick(&[i32::MIN, i32::MAX, 0, -1, 1]),
            _ => self.next_u64() as i32,
        }
    }

    pub fn boolean(&mut self) -> i32 {
        match self.below(10) {
            0..=3 => 0,
            4..=7 => 1,
            _ => self.next_u64() as i32,
        }
    }

    /// A string without NUL (C strings cannot hold one): short, long, odd characters.
    pub fn string(&mut self) -> Vec<u8> {
        let n = match self.below(10) {
            0 => 0,
            1 => 10_000,
            _ => self.below(40),
        };
        (0..n).map(|_| (self.below(255) + 1) as u8).collect()
    }

    /// A corrupted copy of a serialized state.
    pub fn mutate(&mut self, blob: &[u8]) -> Vec<u8> {
        let mut b = blob.to_vec();
        let rounds = 1 + self.below(3);
        for _ in 0..rounds {
            if b.is_empty() {
                b.push(self.next_u64() as u8);
            }
            let n = b.len();
            match self.below(8) {
                0 => {
                    // flip a few bits
                    for _ in 0..1 + self.below(8) {
                        let i = self.below(n);
                        b[i] ^= 1 << self.below(8);
                    }
                }
                1 | 2 => {
                    // an 8-byte window (often f64-aligned after the tag) set to an absurd Real
                    if n >= 8 {
                        let i = if self.chance(0.7) { (self.below(n / 8)) * 8 } else { self.below(n - 7) };
                        let i = i.min(n - 8);
                        b[i..i + 8].copy_from_slice(&self.any_f64().to_le_bytes());
                    }
                }
                3 => {
                    // a 4-byte window set to an absurd Integer (also: length prefixes, enum tags)
                    if n >= 4 {
                        let i = self.below(n - 3);
                        let v = *self.pick(&[i32::MAX, i32::MIN, -1, 0, 1_000_000, 7, 2]);
                        b[i..i + 4].copy_from_slice(&v.to_le_bytes());
                    }
                }
                4 => b.truncate(self.below(n)),
                5 => {
                    for _ in 0..1 + self.below(64) {
                        b.push(self.next_u64() as u8);
                    }
                }
                6 => {
                    let i = self.below(n);
                    b[i] = self.next_u64() as u8;
                }
                _ => {
                    // a length-prefix-sized window set to a huge count
                    if n >= 8 {
                        let i = self.below(n - 7);
                        b[i..i + 8].copy_from_slice(&(self.next_u64() >> self.below(40)).to_le_bytes());
                    }
                }
            }
        }
        b
    }
}

fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_cover_every_class_of_f64() {
        let mut r = Rng::new(7);
        let (mut nan, mut inf, mut sub, mut huge, mut zero, mut normal) = (0, 0, 0, 0, 0, 0);
        for _ in 0..20_000 {
            let x = r.any_f64();
            if x.is_nan() {
                nan += 1
            } else if x.is_infinite() {
                inf += 1
            } else if x == 0.0 {
                zero += 1
            } else if x.is_subnormal() {
                sub += 1
            } else if x.abs() > 1e100 {
                huge += 1
            } else {
                normal += 1
            }
        }
        for (n, k) in
            [("nan", nan), ("inf", inf), ("subnormal", sub), ("huge", huge), ("zero", zero), ("normal", normal)]
        {
            assert!(k > 200, "{n}: {k}");
        }
    }

    #[test]
    fn same_seed_same_stream_and_mutations_change_the_blob() {
        let (mut a, mut b) = (Rng::new(42), Rng::new(42));
        let blob: Vec<u8> = (0..200u8).collect();
        for _ in 0..100 {
            assert_eq!(a.next_u64(), b.next_u64());
            assert_eq!(a.mutate(&blob), b.mutate(&blob));
        }
        let changed = (0..1000).filter(|_| a.mutate(&blob) != blob).count();
        assert!(changed > 950, "{changed}");
        assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
        assert_eq!(next_down(0.0), -5e-324);
    }
}
