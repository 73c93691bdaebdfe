//! AVX2 with FMA (two 256-bit registers per vector) and AVX-512 (one 512-bit register), through
//! `pulp`'s `V3` and `V4` tokens, which exist only once the CPU has been checked.

use std::arch::x86_64::{__m256d, __m512d, __mmask8, _CMP_GT_OQ, _CMP_LE_OQ, _CMP_LT_OQ};

use pulp::x86::{V3, V4};

use super::{LANES, Lanes, Op};

/// Eight lanes as two 256-bit registers, with fused multiply-adds.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx2(V3);

/// Eight lanes in one 512-bit register, with mask registers for comparisons.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Avx512(V4);

/// Whether this CPU has AVX2 and FMA (checked once, then cached by the standard library).
pub(super) fn available() -> bool {
    V3::try_new().is_some()
}

/// Whether this CPU also has AVX-512 (F, VL, DQ, BW, CD).
pub(super) fn available_512() -> bool {
    V4::try_new().is_some()
}

/// Runs `op` compiled for AVX2 and FMA, or hands it back when the CPU lacks them.
#[inline]
pub(super) fn run<O: Op>(op: O) -> Result<O::Output, O> {
    match V3::try_new() {
        Some(v3) => Ok(pulp::Simd::vectorize(
            v3,
            With {
                op,
                lanes: Avx2(v3),
            },
        )),
        None => Err(op),
    }
}

/// Runs `op` compiled for AVX-512, or hands it back when the CPU lacks it.
#[inline]
pub(super) fn run_512<O: Op>(op: O) -> Result<O::Output, O> {
    match V4::try_new() {
        Some(v4) => Ok(pulp::Simd::vectorize(
            v4,
            With {
                op,
                lanes: Avx512(v4),
            },
        )),
        None => Err(op),
    }
}

/// `op` packaged for `pulp`, which compiles its body with the token's target features.
struct With<O, L> {
    op: O,
    lanes: L,
}

impl<O: Op, L: Lanes> pulp::WithSimd for With<O, L> {
    type Output = O::Output;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _simd: S) -> O::Output {
        self.op.run(self.lanes)
    }
}

/// Applies a 256-bit operation to both halves.
macro_rules! both {
    ($s:expr, $f:ident, $($x:expr),+) => {
        ($s.0.avx.$f($($x.0),+), $s.0.avx.$f($($x.1),+))
    };
    (fma $s:expr, $f:ident, $($x:expr),+) => {
        ($s.0.fma.$f($($x.0),+), $s.0.fma.$f($($x.1),+))
    };
}

impl Lanes for Avx2 {
    type V = (__m256d, __m256d);
    type M = (__m256d, __m256d);

    const NAME: &'static str = "avx2+fma";

    #[inline(always)]
    fn splat(self, x: f64) -> Self::V {
        let v = self.0.avx._mm256_set1_pd(x);
        (v, v)
    }
    #[inline(always)]
    fn load(self, a: [f64; LANES]) -> Self::V {
        let [a0, a1, a2, a3, a4, a5, a6, a7] = a;
        (
            self.0.avx._mm256_setr_pd(a0, a1, a2, a3),
            self.0.avx._mm256_setr_pd(a4, a5, a6, a7),
        )
    }
    #[inline(always)]
    fn to_array(self, v: Self::V) -> [f64; LANES] {
        let lo: [f64; 4] = pulp::cast(v.0);
        let hi: [f64; 4] = pulp::cast(v.1);
        let [a0, a1, a2, a3] = lo;
        let [a4, a5, a6, a7] = hi;
        [a0, a1, a2, a3, a4, a5, a6, a7]
    }
    #[inline(always)]
    fn add(self, a: Self::V, b: Self::V) -> Self::V {
        both!(self, _mm256_add_pd, a, b)
    }
    #[inline(always)]
    fn sub(self, a: Self::V, b: Self::V) -> Self::V {
        both!(self, _mm256_sub_pd, a, b)
    }
    #[inline(always)]
    fn mul(self, a: Self::V, b: Self::V) -> Self::V {
        both!(self, _mm256_mul_pd, a, b)
    }
    #[inline(always)]
    fn div(self, a: Self::V, b: Self::V) -> Self::V {
        both!(self, _mm256_div_pd, a, b)
    }
    #[inline(always)]
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        both!(fma self, _mm256_fmadd_pd, a, b, c)
    }
    #[inline(always)]
    fn mul_sub(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        both!(fma self, _mm256_fmsub_pd, a, b, c)
    }
    #[inline(always)]
    fn neg_mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V {
        both!(fma self, _mm256_fnmadd_pd, a, b, c)
    }
    #[inline(always)]
    fn min(self, a: Self::V, b: Self::V) -> Self::V {
        both!(self, _mm256_min_pd, a, b)
    }
    #[inline(always)]
    fn max(self, a: Self::V, b: Self::V) -> Self::V {
        both!(self, _mm256_max_pd, a, b)
    }
    #[inline(always)]
    fn sqrt(self, a: Self::V) -> Self::V {
        both!(self, _mm256_sqrt_pd, a)
    }
    #[inline(always)]
    fn lt(self, a: Self::V, b: Self::V) -> Self::M {
        let avx = self.0.avx;
        (
            avx._mm256_cmp_pd::<_CMP_LT_OQ>(a.0, b.0),
            avx._mm256_cmp_pd::<_CMP_LT_OQ>(a.1, b.1),
        )
    }
    #[inline(always)]
    fn gt(self, a: Self::V, b: Self::V) -> Self::M {
        let avx = self.0.avx;
        (
            avx._mm256_cmp_pd::<_CMP_GT_OQ>(a.0, b.0),
            avx._mm256_cmp_pd::<_CMP_GT_OQ>(a.1, b.1),
        )
    }
    #[inline(always)]
    fn abs(self, a: Self::V) -> Self::V {
        let avx = self.0.avx;
        let sign = avx._mm256_set1_pd(-0.0);
        (
            avx._mm256_andnot_pd(sign, a.0),
            avx._mm256_andnot_pd(sign, a.1),
        )
    }
    #[inline(always)]
    fn le(self, a: Self::V, b: Self::V) -> Self::M {
        let avx = self.0.avx;
        (
            avx._mm256_cmp_pd::<_CMP_LE_OQ>(a.0, b.0),
            avx._mm256_cmp_pd::<_CMP_LE_OQ>(a.1, b.1),
        )
    }
    #[inline(always)]
    fn and(self, a: Self::M, b: Self::M) -> Self::M {
        both!(self, _mm256_and_pd, a, b)
    }
    #[inline(always)]
    fn or(self, a: Self::M, b: Self::M) -> Self::M {
        both!(self, _mm256_or_pd, a, b)
    }
    #[inline(always)]
    fn bits(self, mask: Self::M) -> u32 {
        let avx = self.0.avx;
        let lo = avx._mm256_movemask_pd(mask.0).cast_unsigned();
        let hi = avx._mm256_movemask_pd(mask.1).cast_unsigned();
        lo | hi << 4
    }
    #[inline(always)]
    fn select(self, mask: Self::M, yes: Self::V, no: Self::V) -> Self::V {
        let avx = self.0.avx;
        (
            avx._mm256_blendv_pd(no.0, yes.0, mask.0),
            avx._mm256_blendv_pd(no.1, yes.1, mask.1),
        )
    }
}

impl Lanes for Avx512 {
    type V = __m512d;
    type M = __mmask8;

    const NAME: &'static str = "avx512";

    #[inline(always)]
    fn splat(self, x: f64) -> __m512d {
        self.0.avx512f._mm512_set1_pd(x)
    }
    #[inline(always)]
    fn load(self, a: [f64; LANES]) -> __m512d {
        pulp::cast(a)
    }
    #[inline(always)]
    fn to_array(self, v: __m512d) -> [f64; LANES] {
        pulp::cast(v)
    }
    #[inline(always)]
    fn add(self, a: __m512d, b: __m512d) -> __m512d {
        self.0.avx512f._mm512_add_pd(a, b)
    }
    #[inline(always)]
    fn sub(self, a: __m512d, b: __m512d) -> __m512d {
        self.0.avx512f._mm512_sub_pd(a, b)
    }
    #[inline(always)]
    fn mul(self, a: __m512d, b: __m512d) -> __m512d {
        self.0.avx512f._mm512_mul_pd(a, b)
    }
    #[inline(always)]
    fn div(self, a: __m512d, b: __m512d) -> __m512d {
        self.0.avx512f._mm512_div_pd(a, b)
    }
    #[inline(always)]
    fn mul_add(self, a: __m512d, b: __m512d, c: __m512d) -> __m512d {
        self.0.avx512f._mm512_fmadd_pd(a, b, c)
    }
    #[inline(always)]
    fn mul_sub(self, a: __m512d, b: __m512d, c: __m512d) -> __m512d {
        self.0.avx512f._mm512_fmsub_pd(a, b, c)
    }
    #[inline(always)]
    fn neg_mul_add(self, a: __m512d, b: __m512d, c: __m512d) -> __m512d {
        self.0.avx512f._mm512_fnmadd_pd(a, b, c)
    }
    #[inline(always)]
    fn min(self, a: __m512d, b: __m512d) -> __m512d {
        self.0.avx512f._mm512_min_pd(a, b)
    }
    #[inline(always)]
    fn max(self, a: __m512d, b: __m512d) -> __m512d {
        self.0.avx512f._mm512_max_pd(a, b)
    }
    #[inline(always)]
    fn sqrt(self, a: __m512d) -> __m512d {
        self.0.avx512f._mm512_sqrt_pd(a)
    }
    #[inline(always)]
    fn lt(self, a: __m512d, b: __m512d) -> __mmask8 {
        self.0.avx512f._mm512_cmp_pd_mask::<_CMP_LT_OQ>(a, b)
    }
    #[inline(always)]
    fn gt(self, a: __m512d, b: __m512d) -> __mmask8 {
        self.0.avx512f._mm512_cmp_pd_mask::<_CMP_GT_OQ>(a, b)
    }
    #[inline(always)]
    fn abs(self, a: __m512d) -> __m512d {
        self.0.avx512f._mm512_abs_pd(a)
    }
    #[inline(always)]
    fn le(self, a: __m512d, b: __m512d) -> __mmask8 {
        self.0.avx512f._mm512_cmp_pd_mask::<_CMP_LE_OQ>(a, b)
    }
    #[inline(always)]
    fn and(self, a: __mmask8, b: __mmask8) -> __mmask8 {
        a & b
    }
    #[inline(always)]
    fn or(self, a: __mmask8, b: __mmask8) -> __mmask8 {
        a | b
    }
    #[inline(always)]
    fn bits(self, mask: __mmask8) -> u32 {
        u32::from(mask)
    }
    #[inline(always)]
    fn select(self, mask: __mmask8, yes: __m512d, no: __m512d) -> __m512d {
        self.0.avx512f._mm512_mask_blend_pd(mask, no, yes)
    }
}
