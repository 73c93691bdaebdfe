//! The baseline instruction set: `wide`'s eight-lane vectors (four SSE2 registers on x86-64).

use wide::f64x8;

use super::{LANES, Lanes};

/// Eight lanes through `wide`, on any target.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Portable;

impl Lanes for Portable {
    type V = f64x8;
    type M = f64x8;

    const NAME: &'static str = "portable";

    #[inline(always)]
    fn splat(self, x: f64) -> f64x8 {
        f64x8::splat(x)
    }
    #[inline(always)]
    fn load(self, a: [f64; LANES]) -> f64x8 {
        f64x8::new(a)
    }
    #[inline(always)]
    fn to_array(self, v: f64x8) -> [f64; LANES] {
        v.to_array()
    }
    #[inline(always)]
    fn add(self, a: f64x8, b: f64x8) -> f64x8 {
        a + b
    }
    #[inline(always)]
    fn sub(self, a: f64x8, b: f64x8) -> f64x8 {
        a - b
    }
    #[inline(always)]
    fn mul(self, a: f64x8, b: f64x8) -> f64x8 {
        a * b
    }
    #[inline(always)]
    fn div(self, a: f64x8, b: f64x8) -> f64x8 {
        a / b
    }
    #[inline(always)]
    fn mul_add(self, a: f64x8, b: f64x8, c: f64x8) -> f64x8 {
        a * b + c
    }
    #[inline(always)]
    fn mul_sub(self, a: f64x8, b: f64x8, c: f64x8) -> f64x8 {
        a * b - c
    }
    #[inline(always)]
    fn neg_mul_add(self, a: f64x8, b: f64x8, c: f64x8) -> f64x8 {
        c - a * b
    }
    #[inline(always)]
    fn min(self, a: f64x8, b: f64x8) -> f64x8 {
        a.fast_min(b)
    }
    #[inline(always)]
    fn max(self, a: f64x8, b: f64x8) -> f64x8 {
        a.fast_max(b)
    }
    #[inline(always)]
    fn sqrt(self, a: f64x8) -> f64x8 {
        a.sqrt()
    }
    #[inline(always)]
    fn lt(self, a: f64x8, b: f64x8) -> f64x8 {
        a.simd_lt(b)
    }
    #[inline(always)]
    fn gt(self, a: f64x8, b: f64x8) -> f64x8 {
        a.simd_gt(b)
    }
    #[inline(always)]
    fn abs(self, a: f64x8) -> f64x8 {
        a.abs()
    }
    #[inline(always)]
    fn le(self, a: f64x8, b: f64x8) -> f64x8 {
        a.simd_le(b)
    }
    #[inline(always)]
    fn and(self, a: f64x8, b: f64x8) -> f64x8 {
        a & b
    }
    #[inline(always)]
    fn or(self, a: f64x8, b: f64x8) -> f64x8 {
        a | b
    }
    #[inline(always)]
    fn bits(self, mask: f64x8) -> u32 {
        mask.to_bitmask()
    }
    #[inline(always)]
    fn select(self, mask: f64x8, yes: f64x8, no: f64x8) -> f64x8 {
        mask.select(yes, no)
    }
}
