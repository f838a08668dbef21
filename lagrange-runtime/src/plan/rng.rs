//! The planners' random numbers: xoshiro256++ seeded through SplitMix64, a stream fixed by its seed forever.

/// The xoshiro256++ generator of Blackman and Vigna (2018), seeded by four outputs of SplitMix64.
///
/// Written here rather than taken from `rand` so that a seed gives the same tree in every release: `rand`'s
/// `SmallRng` may change its algorithm between versions, and its API changes with every minor version. Its period
/// is 2²⁵⁶ − 1 and it passes BigCrush; nothing here needs cryptographic quality.
#[derive(Clone, Debug)]
pub(crate) struct Xoshiro256 {
    s: [u64; 4],
}

/// One step of SplitMix64 (Steele, Lea and Flood 2014), which spreads a seed over the 256 bits of state.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Xoshiro256 {
    /// The generator of `seed`.
    pub(crate) fn seed(seed: u64) -> Self {
        let mut sm = seed;
        let s = [splitmix64(&mut sm), splitmix64(&mut sm), splitmix64(&mut sm), splitmix64(&mut sm)];
        Self { s }
    }

    /// The generator with the raw state `s`, for the reference values of the tests.
    #[cfg(test)]
    fn from_state(s: [u64; 4]) -> Self {
        Self { s }
    }

    /// The next 64 random bits.
    pub(crate) fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// A uniform number in [0, 1) from the top 53 bits.
    pub(crate) fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in [lo, hi); `lo` itself when hi = lo.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// A uniform integer in `lo..=hi` (hi ≥ lo), by Lemire's multiply-shift, whose bias below 2⁻⁶⁴·(hi − lo + 1)
    /// is far below anything a planner could notice.
    pub(crate) fn integer(&mut self, lo: usize, hi: usize) -> usize {
        let span = (hi - lo) as u128 + 1;
        lo + ((u128::from(self.next_u64()) * span) >> 64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_outputs_match_the_recurrence_by_hand() {
        // From s = (1, 2, 3, 4): the output is rotl(s0 + s3, 23) + s0 = 5·2²³ + 1; the state then becomes
        // s2 = 3 ^ 1 ^ (2 << 17), s3 = rotl(4 ^ 2, 45), s1 = 2 ^ (3 ^ 1), s0 = 1 ^ (4 ^ 2), so the second output is
        // rotl(s0 + s3, 23) + s0 with those values.
        let mut rng = Xoshiro256::from_state([1, 2, 3, 4]);
        assert_eq!(rng.next_u64(), 5 * (1 << 23) + 1);
        let (s0, s3) = (1u64 ^ 6, 6u64.rotate_left(45));
        assert_eq!(rng.next_u64(), s0.wrapping_add(s3).rotate_left(23).wrapping_add(s0));
    }

    #[test]
    fn splitmix_matches_its_published_first_output() {
        // SplitMix64 from seed 0 starts with 0xE220A8397B1DCDAF (Vigna's reference splitmix64.c).
        let mut state = 0;
        assert_eq!(splitmix64(&mut state), 0xE220_A839_7B1D_CDAF);
    }

    #[test]
    fn uniform_numbers_have_the_moments_of_the_uniform_law() {
        let mut rng = Xoshiro256::seed(7);
        let n = 200_000;
        let samples: Vec<f64> = (0..n).map(|_| rng.unit()).collect();
        let mean = samples.iter().sum::<f64>() / f64::from(n);
        let var = samples.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / f64::from(n);
        // Standard errors: 1/√(12 n) ≈ 6.5e-4 for the mean, about 1.5e-4 for the variance.
        assert!((mean - 0.5).abs() < 4e-3, "mean {mean}");
        assert!((var - 1.0 / 12.0).abs() < 1e-3, "variance {var}");
        assert!(samples.iter().all(|x| (0.0..1.0).contains(x)));
        // Every integer of a small range comes up about equally often.
        let mut counts = [0u32; 5];
        for _ in 0..50_000 {
            counts[rng.integer(3, 7) - 3] += 1;
        }
        assert!(counts.iter().all(|&c| (9_500..10_500).contains(&c)), "{counts:?}");
    }

    #[test]
    fn a_seed_fixes_the_stream_and_seeds_differ() {
        let a: Vec<u64> = (0..8).scan(Xoshiro256::seed(42), |r, _| Some(r.next_u64())).collect();
        let b: Vec<u64> = (0..8).scan(Xoshiro256::seed(42), |r, _| Some(r.next_u64())).collect();
        let c: Vec<u64> = (0..8).scan(Xoshiro256::seed(43), |r, _| Some(r.next_u64())).collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
