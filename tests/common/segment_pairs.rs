//! The shared set of segment pairs that `benches/main.rs` times and
//! `tests/segment_pairs_accuracy.rs` checks, so speed and accuracy are measured on the same input.
//!
//! [`segment_pairs`] returns [`PAIRS`] pairs `[a_start, a_end, b_start, b_end]` at PUMA560 scale:
//! every coordinate within ±1500 mm and every segment shorter than 700 mm. Pair `i` is made
//! according to `i % 50`:
//!
//! - `0` (2 %): zero-length, cycling through "a is a point", "b is a point", "both are points".
//! - `1..=5` (10 %): nearly parallel, cycling through eight kinds: exactly parallel, exactly
//!   anti-parallel and exactly collinear (axis-aligned, so the directions match bit for bit),
//!   parallel and anti-parallel in a general direction (the same direction vector, so only the
//!   rounding of the endpoints separates them), and three kinds turned by a small angle from
//!   1e-13 up to (not including) 1e-6 rad. They are placed side by side, overlapping or not.
//! - `6..=49` (88 %): general pairs, half placed independently in the box and half with `b`'s
//!   midpoint within 400 mm of `a`'s, where crossing and near-touching pairs live.
//!
//! The generator is a hand-written SplitMix64 with a fixed seed, and it uses only `+ - * /` and
//! `sqrt` (no `sin`, `cos` or `powf`, whose last bits differ between math libraries), so the set
//! is the same bit for bit on every platform.

/// Number of pairs in the set.
pub const PAIRS: usize = 4096;

/// The fixed seed.
const SEED: u64 = 0x5EED_0560_CAFE_F00D;

/// Largest coordinate of any endpoint, mm.
const BOX_MM: f64 = 1500.0;

/// Upper bound (exclusive) on segment lengths, mm.
const MAX_LEN_MM: f64 = 700.0;

/// One pair: `[a_start, a_end, b_start, b_end]`.
pub type Pair = [[f64; 3]; 4];

/// The shared set of [`PAIRS`] segment pairs.
#[must_use]
pub fn segment_pairs() -> Vec<Pair> {
    let mut rng = SplitMix64(SEED);
    (0..PAIRS)
        .map(|i| {
            let round = i / 50;
            match i % 50 {
                0 => zero_length(&mut rng, round % 3),
                slot @ 1..=5 => nearly_parallel(&mut rng, (round * 5 + slot - 1) % 8),
                slot => general(&mut rng, slot % 2 == 0),
            }
        })
        .collect()
}

fn zero_length(rng: &mut SplitMix64, kind: usize) -> Pair {
    let len_a = if kind == 1 {
        rng.range(0.0, MAX_LEN_MM)
    } else {
        0.0
    };
    let len_b = if kind == 0 {
        rng.range(0.0, MAX_LEN_MM)
    } else {
        0.0
    };
    let mid_a = rng.mid(len_a);
    let [a0, a1] = around(mid_a, rng.direction(), len_a);
    let mid_b = near(rng, mid_a, 500.0, len_b);
    let [b0, b1] = around(mid_b, rng.direction(), len_b);
    [a0, a1, b0, b1]
}

fn nearly_parallel(rng: &mut SplitMix64, kind: usize) -> Pair {
    let len_a = rng.range(1.0, MAX_LEN_MM);
    let len_b = rng.range(1.0, MAX_LEN_MM);
    let mid_a = rng.mid(len_a);
    if kind < 3 {
        // Axis-aligned: only one coordinate varies along each segment, so the directions are
        // exactly equal (or opposite) after rounding.
        let axis = rng.below(3);
        let sign = if rng.below(2) == 0 { 1.0 } else { -1.0 };
        let mut dir_a = [0.0; 3];
        dir_a[axis] = sign;
        let dir_b = if kind == 1 { scale(dir_a, -1.0) } else { dir_a };
        let mut mid_b = near(rng, mid_a, 300.0, len_b);
        // Slide b along the axis so its extent overlaps a's or lies beyond it.
        let slide = rng.range(-0.7, 0.7) * (len_a + len_b);
        mid_b[axis] = clamp_mid(mid_a[axis] + slide, len_b);
        if kind == 2 {
            // Collinear: the same line exactly.
            for k in (0..3).filter(|&k| k != axis) {
                mid_b[k] = mid_a[k];
            }
        }
        let [a0, a1] = around(mid_a, dir_a, len_a);
        let [b0, b1] = around(mid_b, dir_b, len_b);
        return [a0, a1, b0, b1];
    }
    let dir_a = rng.direction();
    let dir_b = match kind {
        3 => dir_a,
        4 => scale(dir_a, -1.0),
        _ => {
            // Turn dir_a by theta towards a unit vector w perpendicular to it. Taylor terms
            // replace cos and sin; at theta < 1e-6 they are exact to rounding.
            const DECADES: [f64; 7] = [1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13];
            let theta = rng.range(1.0, 9.99) * DECADES[rng.below(DECADES.len())];
            let w = rng.perpendicular(dir_a);
            let (cos, sin) = (
                1.0 - theta * theta / 2.0,
                theta - theta * theta * theta / 6.0,
            );
            let turned = add(scale(dir_a, cos), scale(w, sin));
            let turned = scale(turned, 1.0 / norm(turned));
            if rng.below(2) == 0 {
                turned
            } else {
                scale(turned, -1.0)
            }
        }
    };
    let slide = rng.range(-0.7, 0.7) * (len_a + len_b);
    let side = near(rng, [0.0; 3], 300.0, 0.0);
    let offset = add(scale(dir_a, slide), side);
    let mid_b = add(mid_a, offset).map(|c| clamp_mid(c, len_b));
    let [a0, a1] = around(mid_a, dir_a, len_a);
    let [b0, b1] = around(mid_b, dir_b, len_b);
    [a0, a1, b0, b1]
}

fn general(rng: &mut SplitMix64, close: bool) -> Pair {
    let len_a = rng.range(0.0, MAX_LEN_MM);
    let len_b = rng.range(0.0, MAX_LEN_MM);
    let mid_a = rng.mid(len_a);
    let mid_b = if close {
        near(rng, mid_a, 400.0, len_b)
    } else {
        rng.mid(len_b)
    };
    let [a0, a1] = around(mid_a, rng.direction(), len_a);
    let [b0, b1] = around(mid_b, rng.direction(), len_b);
    [a0, a1, b0, b1]
}

/// The endpoints of a segment of length `len` along unit `dir`, centred on `mid`.
fn around(mid: [f64; 3], dir: [f64; 3], len: f64) -> [[f64; 3]; 2] {
    let half = scale(dir, len / 2.0);
    [sub(mid, half), add(mid, half)]
}

/// A midpoint up to `radius` from `centre`, kept where a segment of length `len` fits the box.
fn near(rng: &mut SplitMix64, centre: [f64; 3], radius: f64, len: f64) -> [f64; 3] {
    let offset = scale(rng.direction(), rng.range(0.0, radius));
    add(centre, offset).map(|c| clamp_mid(c, len))
}

/// Keeps a midpoint coordinate where both ends of a segment of length `len` stay in the box
/// (with 1 mm to spare, so rounding of `mid ± len/2` cannot step outside).
fn clamp_mid(c: f64, len: f64) -> f64 {
    let limit = BOX_MM - 1.0 - len / 2.0;
    c.clamp(-limit, limit)
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    a.map(|c| c * k)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// SplitMix64 (Steele, Lea and Flood 2014): small, fast and good enough for test input.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    fn unit(&mut self) -> f64 {
        // A 53-bit integer converts to f64 exactly.
        #[allow(clippy::cast_precision_loss)]
        let top = (self.next_u64() >> 11) as f64;
        top / 9_007_199_254_740_992.0
    }

    /// Uniform in `[lo, hi)`.
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// Uniform in `0..n` (n is tiny, so the modulo bias is far below anything measurable).
    fn below(&mut self, n: usize) -> usize {
        let n = n as u64;
        usize::try_from(self.next_u64() % n).unwrap_or(0)
    }

    /// A midpoint uniform in the box, where a segment of length `len` fits.
    fn mid(&mut self, len: f64) -> [f64; 3] {
        let limit = BOX_MM - 1.0 - len / 2.0;
        [(); 3].map(|()| self.range(-limit, limit))
    }

    /// A unit vector uniform on the sphere, by rejection from the cube.
    fn direction(&mut self) -> [f64; 3] {
        loop {
            let v = [(); 3].map(|()| self.range(-1.0, 1.0));
            let len2 = dot(v, v);
            if len2 > 1e-4 && len2 <= 1.0 {
                return scale(v, 1.0 / len2.sqrt());
            }
        }
    }

    /// A unit vector perpendicular to unit `d`.
    fn perpendicular(&mut self, d: [f64; 3]) -> [f64; 3] {
        loop {
            let v = self.direction();
            let w = sub(v, scale(d, dot(v, d)));
            let len = norm(w);
            if len > 0.1 {
                let w = scale(w, 1.0 / len);
                // One more Gram-Schmidt step removes what rounding left along d.
                let w = sub(w, scale(d, dot(w, d)));
                return scale(w, 1.0 / norm(w));
            }
        }
    }
}
