//! Eight-lane f64 arithmetic for the hot kernels, compiled once per instruction set and chosen
//! at run time.
//!
//! The shipped build targets baseline x86-64 (SSE2), where eight lanes take four instructions
//! each and a multiply-add takes two roundings. On a CPU with AVX2 and FMA the same kernel runs
//! as two 256-bit registers with fused multiply-adds, and with AVX-512 as one 512-bit register
//! with mask registers. A kernel is written once, generic over [`Lanes`], as an [`Op`];
//! [`dispatch_on`] with [`Isa::best`] checks the CPU (once, then cached) and runs it compiled
//! for the best instruction set present. The AVX2 and AVX-512 builds come from `pulp`, whose
//! `V3` and `V4` tokens can only exist after the CPU was checked, so no `unsafe` is needed.
//!
//! Everything an [`Op`] calls on the hot path must be `#[inline(always)]`: code that is not
//! inlined into the dispatched function is compiled for the baseline only. That rules out
//! recursion (the map's quadtree walks an explicit stack), closures handed to `array::map`
//! (they may stay out of line) and work handed to other threads (each rayon task dispatches
//! again).
//!
//! The kernels written this way: the map's decisions and bounds, the path scans and the
//! gathered clearance grid (`collision::rules`), the dense clearance grid (`collision::dense`)
//! and the batch distance query (`geometry::batch`), all on one segment–segment
//! (`geometry::lanes`) and one data layout (`collision::soa`: columns in blocks of [`LANES`]).

mod portable;
mod probe;

#[cfg(target_arch = "x86_64")]
mod avx2;

pub(crate) use portable::Portable;
pub use probe::{Probe, probe};

/// Lanes per vector; also the samples per block of the kernels' data layout and per side of
/// the map's leaves.
pub(crate) const LANES: usize = 8;

/// An instruction set's eight-lane f64 vector and its operations.
///
/// On x86-64, `min` and `max` follow `minpd`/`maxpd`: when either operand is NaN they return
/// the second. Other targets may return NaN instead; the kernels only ever feed NaN to lanes
/// that a `select` then discards, so their answers do not depend on it.
pub(crate) trait Lanes: Copy {
    /// Eight f64 lanes.
    type V: Copy;
    /// Eight booleans, as comparisons return them.
    type M: Copy;

    /// Which instruction set this is, for reports.
    const NAME: &'static str;

    /// Every lane `x`.
    fn splat(self, x: f64) -> Self::V;
    /// The lanes of an array, lane 0 first.
    fn load(self, a: [f64; LANES]) -> Self::V;
    /// The lanes as an array, lane 0 first.
    fn to_array(self, v: Self::V) -> [f64; LANES];
    /// `a + b`.
    fn add(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a − b`.
    fn sub(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a · b`.
    fn mul(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a / b`.
    fn div(self, a: Self::V, b: Self::V) -> Self::V;
    /// `a · b + c`, fused where the instruction set can.
    fn mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// `a · b − c`, fused where the instruction set can.
    fn mul_sub(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// `c − a · b`, fused where the instruction set can.
    fn neg_mul_add(self, a: Self::V, b: Self::V, c: Self::V) -> Self::V;
    /// `minpd(a, b)`.
    fn min(self, a: Self::V, b: Self::V) -> Self::V;
    /// `maxpd(a, b)`.
    fn max(self, a: Self::V, b: Self::V) -> Self::V;
    /// Square root.
    fn sqrt(self, a: Self::V) -> Self::V;
    /// Mask of `a < b` (false where either is NaN).
    fn lt(self, a: Self::V, b: Self::V) -> Self::M;
    /// Mask of `a > b` (false where either is NaN).
    fn gt(self, a: Self::V, b: Self::V) -> Self::M;
    /// `|a|`.
    fn abs(self, a: Self::V) -> Self::V;
    /// Mask of `a ≤ b` (false where either is NaN).
    fn le(self, a: Self::V, b: Self::V) -> Self::M;
    /// Lane-wise and of two masks.
    fn and(self, a: Self::M, b: Self::M) -> Self::M;
    /// Lane-wise or of two masks.
    fn or(self, a: Self::M, b: Self::M) -> Self::M;
    /// Bit `l` set when lane `l` of the mask is true.
    fn bits(self, mask: Self::M) -> u32;
    /// `mask ? yes : no` lane by lane.
    fn select(self, mask: Self::M, yes: Self::V, no: Self::V) -> Self::V;

    /// `x` clamped to `[0, 1]` (NaN goes to 0 on x86-64).
    #[inline(always)]
    fn clamp_unit(self, x: Self::V) -> Self::V {
        self.min(self.max(x, self.splat(0.0)), self.splat(1.0))
    }
}

/// A computation written once for every instruction set.
pub(crate) trait Op {
    /// What it returns.
    type Output;
    /// Runs the computation with `lanes`. Implementations should be `#[inline(always)]`.
    fn run<L: Lanes>(self, lanes: L) -> Self::Output;
}

/// The instruction sets a kernel can run with on this CPU.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// Baseline x86-64 (or any other target): `wide`'s portable eight-lane vectors.
    Portable,
    /// AVX2 with FMA, detected at run time: eight lanes as two 256-bit registers.
    Avx2Fma,
    /// AVX-512 (F, VL, DQ, BW, CD), detected at run time: eight lanes in one 512-bit register.
    Avx512,
}

impl Isa {
    /// The best instruction set this CPU has.
    #[must_use]
    pub fn best() -> Self {
        #[cfg(target_arch = "x86_64")]
        if avx2::available_512() {
            return Self::Avx512;
        }
        #[cfg(target_arch = "x86_64")]
        if avx2::available() {
            return Self::Avx2Fma;
        }
        Self::Portable
    }

    /// Every instruction set this CPU can run, baseline first.
    #[must_use]
    pub fn available() -> Vec<Self> {
        let mut out = vec![Self::Portable];
        #[cfg(target_arch = "x86_64")]
        if avx2::available() {
            out.push(Self::Avx2Fma);
        }
        #[cfg(target_arch = "x86_64")]
        if avx2::available_512() {
            out.push(Self::Avx512);
        }
        out
    }

    /// A short name for reports.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Portable => <Portable as Lanes>::NAME,
            Self::Avx2Fma => "avx2+fma",
            Self::Avx512 => "avx512",
        }
    }
}

/// Runs `op` compiled for `isa`, or for the baseline if this CPU lacks it.
#[inline]
pub(crate) fn dispatch_on<O: Op>(isa: Isa, op: O) -> O::Output {
    match isa {
        Isa::Portable => op.run(Portable),
        Isa::Avx2Fma => {
            #[cfg(target_arch = "x86_64")]
            let op = match avx2::run(op) {
                Ok(out) => return out,
                Err(op) => op,
            };
            op.run(Portable)
        }
        Isa::Avx512 => {
            #[cfg(target_arch = "x86_64")]
            let op = match avx2::run_512(op) {
                Ok(out) => return out,
                Err(op) => op,
            };
            dispatch_on(Isa::Avx2Fma, op)
        }
    }
}
