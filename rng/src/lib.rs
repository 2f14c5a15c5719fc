//! The project's one random number generator: xoshiro256++ (Blackman & Vigna) seeded through SplitMix64, with
//! uniform floats, bounded integers, Fisher–Yates permutations and Box–Muller normals; and SplitMix64 itself,
//! the stream the benchmarks and oracle tests draw their states from (the same sequence as the C/C++ harnesses'
//! `bench_states`).
//!
//! Owning the generator (instead of depending on `rand`) keeps every stream reproducible across dependency
//! upgrades and lets a checkpoint store the exact state (four `u64`). Not cryptographic.
//!
//! Two ways to derive a stream from `(seed, stream index)` exist, both mixing the index with the same odd
//! constant: [`Rng::seed_stream`] (the learner's agents and the task) and [`Rng::direct_stream`] (the
//! simulator's environments and terrain). They differ only in how the mixed value seeds the state; both are
//! kept so that every committed run and result replays bit for bit.

#![forbid(unsafe_code)]

use serde::{Deserialize, Serialize};

/// SplitMix64 (Steele, Lea & Flood): one `u64` of state, used to seed [`Rng`] and as a plain stream.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform `f64` in [0, 1) with 53 random bits.
    pub fn uniform_f64(&mut self) -> f64 {
        unit_f64(self.next_u64())
    }
}

/// The odd constant that mixes a stream index into a seed.
const STREAM_MIX: u64 = 0xD1B5_4A32_D192_ED03;

fn unit_f64(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// xoshiro256++ state. `Clone` gives an independent copy of the stream at the same position.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rng {
    /// (`s`: the simulator's snapshots before the generators were one.)
    #[serde(alias = "s")]
    state: [u64; 4],
}

impl Rng {
    /// A generator seeded from `seed` (any value, 0 included) by four SplitMix64 outputs.
    pub fn seed_from_u64(seed: u64) -> Self {
        let mut s = SplitMix64(seed);
        Self { state: [s.next_u64(), s.next_u64(), s.next_u64(), s.next_u64()] }
    }

    /// A generator for sub-stream `stream` of `seed` (e.g. one per agent): the seed and the stream index are
    /// mixed so that neighbouring indices give unrelated streams, and the mixed value, passed through
    /// SplitMix64 once more, seeds [`Rng::seed_from_u64`].
    pub fn seed_stream(seed: u64, stream: u64) -> Self {
        Self::seed_from_u64(SplitMix64(seed ^ stream.wrapping_mul(STREAM_MIX)).next_u64())
    }

    /// A generator for sub-stream `stream` of `seed` whose state is the first four SplitMix64 outputs of the
    /// mixed value itself (the simulator's per-environment streams).
    pub fn direct_stream(seed: u64, stream: u64) -> Self {
        Self::seed_from_u64(seed ^ stream.wrapping_mul(STREAM_MIX))
    }

    /// The raw state, for checkpoints.
    pub fn state(&self) -> [u64; 4] {
        self.state
    }

    /// Rebuilds a generator from [`Rng::state`]. Errors on the all-zero state, which xoshiro cannot leave.
    pub fn from_state(state: [u64; 4]) -> Result<Self, String> {
        if state == [0; 4] {
            return Err("xoshiro256++ state must not be all zeros".into());
        }
        Ok(Self { state })
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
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

    /// Uniform `f64` in [0, 1) with 53 random bits.
    pub fn uniform_f64(&mut self) -> f64 {
        unit_f64(self.next_u64())
    }

    /// Uniform `f64` in [low, high); `low` when `high <= low` (and then no number is drawn).
    pub fn uniform_range_f64(&mut self, low: f64, high: f64) -> f64 {
        if high <= low {
            return low;
        }
        low + (high - low) * self.uniform_f64()
    }

    /// Uniform `f32` in [0, 1) with 24 random bits.
    pub fn uniform_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 * (1.0 / (1u32 << 24) as f32)
    }

    /// Uniform `f32` in [low, high).
    pub fn uniform_range_f32(&mut self, low: f32, high: f32) -> f32 {
        low + (high - low) * self.uniform_f32()
    }

    /// Uniform integer in 0..bound (Lemire's multiply-shift with rejection, unbiased). `bound` must be > 0;
    /// 0 returns 0.
    pub fn below(&mut self, bound: u64) -> u64 {
        if bound == 0 {
            return 0;
        }
        loop {
            let x = self.next_u64();
            let m = (x as u128) * (bound as u128);
            let low = m as u64;
            if low >= bound.wrapping_neg() % bound {
                return (m >> 64) as u64;
            }
        }
    }

    /// A uniformly random permutation of 0..n (Fisher–Yates).
    pub fn permutation(&mut self, n: usize) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = self.below(i as u64 + 1) as usize;
            p.swap(i, j);
        }
        p
    }

    /// Two independent standard normal samples (Box–Muller on two uniforms, the first mapped to (0, 1]).
    pub fn standard_normal_pair(&mut self) -> (f64, f64) {
        let u1 = 1.0 - self.uniform_f64();
        let u2 = self.uniform_f64();
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        (r * c, r * s)
    }

    /// One standard normal sample (draws a Box–Muller pair and discards the second value).
    pub fn standard_normal(&mut self) -> f64 {
        self.standard_normal_pair().0
    }

    /// Fills `out` with standard normal `f32` samples, two per Box–Muller pair.
    pub fn fill_standard_normal(&mut self, out: &mut [f32]) {
        let mut chunks = out.chunks_exact_mut(2);
        for pair in &mut chunks {
            let (a, b) = self.standard_normal_pair();
            pair[0] = a as f32;
            pair[1] = b as f32;
        }
        if let [last] = chunks.into_remainder() {
            *last = self.standard_normal() as f32;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reference outputs computed from the algorithms' published definitions (SplitMix64's first output for
    /// seed 0 is the well-known 0xE220A8397B1DCDAF).
    #[test]
    fn splitmix_and_xoshiro_match_their_definitions() {
        assert_eq!(SplitMix64(0).next_u64(), 0xE220_A839_7B1D_CDAF);
        // xoshiro256++ from the state [1, 2, 3, 4]: result = rotl(s0 + s3, 23) + s0.
        let mut r = Rng::from_state([1, 2, 3, 4]).unwrap();
        assert_eq!(r.next_u64(), (1u64 + 4).rotate_left(23) + 1);
    }

    #[test]
    fn the_two_stream_derivations_are_what_they_say() {
        let mixed = 7 ^ 3u64.wrapping_mul(STREAM_MIX);
        assert_eq!(Rng::direct_stream(7, 3), Rng::seed_from_u64(mixed));
        assert_eq!(Rng::seed_stream(7, 3), Rng::seed_from_u64(SplitMix64(mixed).next_u64()));
        assert_ne!(Rng::seed_stream(1, 0).next_u64(), Rng::seed_stream(1, 1).next_u64());
        assert_ne!(Rng::direct_stream(1, 0).next_u64(), Rng::direct_stream(1, 1).next_u64());
    }

    #[test]
    fn same_seed_same_stream_and_state_round_trip() {
        let mut a = Rng::seed_from_u64(42);
        let mut b = Rng::seed_from_u64(42);
        for _ in 0..10 {
            assert_eq!(a.next_u64(), b.next_u64());
        }
        let mut c = Rng::from_state(a.state()).unwrap();
        assert_eq!(a.next_u64(), c.next_u64());
        assert!(Rng::from_state([0; 4]).is_err());
    }

    #[test]
    fn serde_reads_both_field_names() {
        let a = Rng::seed_from_u64(5);
        let json = serde_json::to_string(&a).unwrap();
        assert!(json.contains("\"state\""), "{json}");
        let old = json.replace("\"state\"", "\"s\"");
        assert_eq!(serde_json::from_str::<Rng>(&old).unwrap(), a);
    }

    #[test]
    fn uniform_ranges() {
        let mut rng = Rng::direct_stream(1, 2);
        let n = 100_000;
        let mut sum = 0.0;
        for _ in 0..n {
            let x = rng.uniform_range_f64(-2.0, 4.0);
            assert!((-2.0..4.0).contains(&x));
            sum += x;
        }
        assert!((sum / n as f64 - 1.0).abs() < 0.03);
        let before = rng.clone();
        assert_eq!(rng.uniform_range_f64(3.0, 3.0), 3.0);
        assert_eq!(rng, before, "an empty range draws nothing");
        let y = rng.uniform_range_f32(-1.0, 1.0);
        assert!((-1.0..1.0).contains(&y));
    }

    #[test]
    fn normal_moments_and_permutation() {
        let mut r = Rng::seed_from_u64(7);
        let mut v = vec![0f32; 200_001];
        r.fill_standard_normal(&mut v);
        let n = v.len() as f64;
        let mean = v.iter().map(|&x| x as f64).sum::<f64>() / n;
        let var = v.iter().map(|&x| (x as f64 - mean).powi(2)).sum::<f64>() / n;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.01, "var {var}");
        let p = r.permutation(1000);
        let mut sorted = p.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..1000).collect::<Vec<_>>());
        assert_ne!(p, (0..1000).collect::<Vec<_>>());
        let counts = (0..60_000).fold([0u32; 3], |mut c, _| {
            c[r.below(3) as usize] += 1;
            c
        });
        assert!(counts.iter().all(|&c| (19_000..21_000).contains(&c)), "{counts:?}");
    }
}
