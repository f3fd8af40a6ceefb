//! Just enough big-integer arithmetic for the one comparison that is a polynomial of degree
//! six in the inputs (which adjacent edge faces the ray more): every `f64` as the integer
//! `x · 2^1074`, sums, differences and products exact. Used only when the floating-point
//! comparison cannot decide, so it is written for clarity, not speed.

use std::cmp::Ordering;

/// A signed integer: sign and little-endian 64-bit limbs without leading zeros.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Big {
    negative: bool,
    limbs: Vec<u64>,
}

fn trim(mut v: Vec<u64>) -> Vec<u64> {
    while v.last() == Some(&0) {
        v.pop();
    }
    v
}

fn cmp_mag(a: &[u64], b: &[u64]) -> Ordering {
    a.len()
        .cmp(&b.len())
        .then_with(|| a.iter().rev().cmp(b.iter().rev()))
}

fn add_mag(a: &[u64], b: &[u64]) -> Vec<u64> {
    let mut out = Vec::with_capacity(a.len().max(b.len()) + 1);
    let mut carry = 0u128;
    for i in 0..a.len().max(b.len()) {
        let s = u128::from(*a.get(i).unwrap_or(&0)) + u128::from(*b.get(i).unwrap_or(&0)) + carry;
        out.push(s as u64);
        carry = s >> 64;
    }
    out.push(carry as u64);
    trim(out)
}

/// `a - b` for `a >= b`.
fn sub_mag(a: &[u64], b: &[u64]) -> Vec<u64> {
    let mut out = Vec::with_capacity(a.len());
    let mut borrow = 0u64;
    for (i, &x) in a.iter().enumerate() {
        let y = *b.get(i).unwrap_or(&0);
        let (d1, o1) = x.overflowing_sub(y);
        let (d2, o2) = d1.overflowing_sub(borrow);
        out.push(d2);
        borrow = u64::from(o1 || o2);
    }
    trim(out)
}

fn mul_mag(a: &[u64], b: &[u64]) -> Vec<u64> {
    let mut out = vec![0u64; a.len() + b.len()];
    for (i, &x) in a.iter().enumerate() {
        let mut carry = 0u128;
        for (j, &y) in b.iter().enumerate() {
            let t = u128::from(x) * u128::from(y) + u128::from(out[i + j]) + carry;
            out[i + j] = t as u64;
            carry = t >> 64;
        }
        out[i + b.len()] = carry as u64;
    }
    trim(out)
}

impl Big {
    /// `x · 2^1074`, exactly (an integer for every finite `x`).
    pub fn from_f64(x: f64) -> Self {
        let bits = x.to_bits();
        let exponent = ((bits >> 52) & 0x7ff) as u32;
        let fraction = bits & ((1 << 52) - 1);
        // x = mantissa · 2^(shift - 1074).
        let (mantissa, shift) = if exponent == 0 {
            (fraction, 0)
        } else {
            (fraction | (1 << 52), exponent - 1)
        };
        let mut limbs = vec![0u64; (shift / 64) as usize + 2];
        let (word, bit) = ((shift / 64) as usize, shift % 64);
        let wide = u128::from(mantissa) << bit;
        limbs[word] = wide as u64;
        limbs[word + 1] = (wide >> 64) as u64;
        Self {
            negative: x < 0.0,
            limbs: trim(limbs),
        }
    }

    fn from_parts(negative: bool, limbs: Vec<u64>) -> Self {
        let negative = negative && !limbs.is_empty();
        Self { negative, limbs }
    }

    pub fn add(&self, other: &Self) -> Self {
        if self.negative == other.negative {
            return Self::from_parts(self.negative, add_mag(&self.limbs, &other.limbs));
        }
        match cmp_mag(&self.limbs, &other.limbs) {
            Ordering::Less => Self::from_parts(other.negative, sub_mag(&other.limbs, &self.limbs)),
            _ => Self::from_parts(self.negative, sub_mag(&self.limbs, &other.limbs)),
        }
    }

    pub fn neg(&self) -> Self {
        Self::from_parts(!self.negative, self.limbs.clone())
    }

    pub fn sub(&self, other: &Self) -> Self {
        self.add(&other.neg())
    }

    pub fn mul(&self, other: &Self) -> Self {
        Self::from_parts(
            self.negative != other.negative,
            mul_mag(&self.limbs, &other.limbs),
        )
    }

    /// The ordering of the magnitudes.
    pub fn cmp_abs(&self, other: &Self) -> Ordering {
        cmp_mag(&self.limbs, &other.limbs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(x: f64) -> Big {
        Big::from_f64(x)
    }

    #[test]
    fn integers_scaled_by_2_to_the_1074_add_subtract_and_multiply_exactly() {
        assert_eq!(b(3.0).add(&b(-5.0)), b(-2.0));
        assert_eq!(b(0.5).sub(&b(0.5)), b(0.0));
        assert_eq!(b(-0.0), b(0.0));
        // (2^60 + 1)(2^60 - 1) = 2^120 - 1, beyond any f64: compare with 2^120 itself.
        let p = b(2f64.powi(60)).add(&b(1.0));
        let q = b(2f64.powi(60)).sub(&b(1.0));
        let one_scaled = b(1.0);
        let product = p.mul(&q); // scaled by 2^2148
        let target = b(2f64.powi(120)).mul(&one_scaled); // 2^120 · 2^2148
        assert_eq!(target.sub(&product), one_scaled.mul(&one_scaled));
        // The smallest subnormal and the largest finite number.
        assert_eq!(b(f64::from_bits(1)), Big::from_parts(false, vec![1]));
        assert_eq!(b(f64::MAX).cmp_abs(&b(-f64::MAX)), Ordering::Equal);
        assert_eq!(b(1e-300).cmp_abs(&b(1e-301)), Ordering::Greater);
    }
}
