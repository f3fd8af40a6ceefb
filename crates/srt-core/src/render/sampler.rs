//! Where in a pixel the samples go, and the counter-based random numbers behind jitter.
//!
//! Random numbers are a pure function of (seed, pixel, sample index), never of the thread or
//! of the order in which tiles run, so the image is identical for any thread count.

use crate::math::Real;

/// How pixels are sampled.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Sampling {
    /// One ray through the centre of each pixel (the default, as in the original SRT).
    #[default]
    Single,
    /// An `n`×`n` regular grid centred in the pixel, box filtered.
    Grid {
        /// Samples per side.
        n: u32,
    },
    /// One random point in each cell of an `n`×`n` grid, from `seed`.
    Jittered {
        /// Samples per side.
        n: u32,
        /// The random seed.
        seed: u64,
    },
    /// POV-Ray's `+AM1`: one ray per pixel, then an `n`×`n` grid for every pixel whose colour
    /// differs from one of its four neighbours by more than `threshold` (sum of the absolute
    /// RGB differences, 0 to 3; POV-Ray's default is 0.3).
    Adaptive {
        /// Samples per side where the image needs them.
        n: u32,
        /// The colour difference that triggers super sampling.
        threshold: Real,
    },
}

impl Sampling {
    /// The sub-pixel offsets in [0, 1)² of pixel number `pixel` for the grid-type modes;
    /// `Adaptive` returns its super-sampling grid.
    pub fn offsets(&self, pixel: u64, out: &mut Vec<(Real, Real)>) {
        out.clear();
        match *self {
            Sampling::Single => out.push((0.5, 0.5)),
            Sampling::Grid { n } | Sampling::Adaptive { n, .. } => {
                let n = n.max(1);
                let step = 1.0 / n as Real;
                for b in 0..n {
                    for a in 0..n {
                        out.push(((a as Real + 0.5) * step, (b as Real + 0.5) * step));
                    }
                }
            }
            Sampling::Jittered { n, seed } => {
                let n = n.max(1);
                let step = 1.0 / n as Real;
                for b in 0..n {
                    for a in 0..n {
                        let k = (b * n + a) as u64;
                        let (u, v) = (
                            unit(hash3(seed, pixel, 2 * k)),
                            unit(hash3(seed, pixel, 2 * k + 1)),
                        );
                        out.push(((a as Real + u) * step, (b as Real + v) * step));
                    }
                }
            }
        }
    }
}

/// SplitMix64's finaliser: a well-mixed 64-bit hash.
#[inline]
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A hash of three words.
#[inline]
pub fn hash3(a: u64, b: u64, c: u64) -> u64 {
    mix(mix(mix(a.wrapping_add(0x9e37_79b9_7f4a_7c15)) ^ b) ^ c)
}

/// A number in [0, 1) from 53 (or 24) bits of a hash.
#[inline]
fn unit(h: u64) -> Real {
    let bits = Real::MANTISSA_DIGITS;
    (h >> (64 - bits)) as Real / (1u64 << bits) as Real
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_is_centred() {
        let mut v = Vec::new();
        Sampling::Grid { n: 2 }.offsets(0, &mut v);
        assert_eq!(
            v,
            vec![(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)]
        );
    }

    #[test]
    fn jitter_stays_in_its_cell_and_depends_on_seed_only() {
        let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
        Sampling::Jittered { n: 3, seed: 7 }.offsets(42, &mut a);
        Sampling::Jittered { n: 3, seed: 7 }.offsets(42, &mut b);
        Sampling::Jittered { n: 3, seed: 8 }.offsets(42, &mut c);
        assert_eq!(a, b);
        assert_ne!(a, c);
        for (k, &(x, y)) in a.iter().enumerate() {
            let (i, j) = ((k % 3) as Real, (k / 3) as Real);
            assert!(x >= i / 3.0 && x < (i + 1.0) / 3.0 && y >= j / 3.0 && y < (j + 1.0) / 3.0);
        }
    }
}
