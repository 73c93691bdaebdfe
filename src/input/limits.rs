//! Every bound on what the files, the edit form and the flags accept, written once.
//!
//! `workcell check` accepts exactly what every other command can run on: a scenario that loads
//! is within these limits, so no command downstream meets a coordinate, an angle or a count it
//! cannot handle (a base at 1e20 mm, an angle whose cubic overflows to NaN, five million CSV
//! rows). The scenario validator (`scenario::validate`), the model reader
//! (`model::robot_file`), the CSV reader (`scenario::csv`), the edit form (`edit::field`) and
//! the command-line flags (`cli::shared`), the URDF reader (`model::urdf`: origins, shape sizes,
//! joint limits) and the mesh reader (`model::mesh`: every vertex after scaling) all take their
//! bounds from here.
//!
//! The bounds are physical, with room to spare: a work cell fits in a 200 m square, no link or
//! volume is longer than 100 m, no radius larger than 10 m, and no joint turns more than ten
//! times either way.

/// Largest scenario, robot model or motion CSV file read, in bytes (64 MiB). A file is checked
/// before it is read, and reading stops there, so `/dev/zero` or a huge file cannot fill memory.
pub const MAX_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// A closed range of whole numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WholeRange {
    /// Smallest value allowed.
    pub min: i64,
    /// Largest value allowed.
    pub max: i64,
}

impl WholeRange {
    /// Whether `v` lies in the range.
    #[must_use]
    pub const fn contains(&self, v: i128) -> bool {
        v >= self.min as i128 && v <= self.max as i128
    }

    /// `v` as a `usize`, when it lies in the range.
    #[must_use]
    pub fn to_usize(&self, v: i128) -> Option<usize> {
        if self.contains(v) {
            usize::try_from(v).ok()
        } else {
            None
        }
    }

    /// The smallest value as a `usize` (0 for a negative minimum).
    #[must_use]
    pub fn min_usize(&self) -> usize {
        usize::try_from(self.min).unwrap_or(0)
    }

    /// The largest value as a `usize` (0 for a negative maximum).
    #[must_use]
    pub fn max_usize(&self) -> usize {
        usize::try_from(self.max).unwrap_or(0)
    }
}

/// A closed range of finite real numbers, with the unit it is in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RealRange {
    /// Smallest value allowed.
    pub min: f64,
    /// Largest value allowed.
    pub max: f64,
    /// The unit, for messages ("mm", "degrees").
    pub unit: &'static str,
}

impl RealRange {
    /// Whether `v` is finite and lies in the range.
    #[must_use]
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.min && v <= self.max
    }

    /// What a value must be, for messages: `a finite number from -100000 to 100000 (mm)`.
    #[must_use]
    pub fn describe(&self) -> String {
        if self.min == 0.0 {
            format!(
                "a finite number >= 0 and <= {} ({})",
                fmt(self.max),
                self.unit
            )
        } else {
            format!(
                "a finite number from {} to {} ({})",
                fmt(self.min),
                fmt(self.max),
                self.unit
            )
        }
    }
}

fn fmt(x: f64) -> String {
    crate::kernel::format::format_number(x)
}

/// `samples` (T), in sampling periods; also the longest CSV motion.
pub const SAMPLES: WholeRange = WholeRange {
    min: 1,
    max: 1_000_000,
};

/// Most rows a motion CSV may hold: one more than the longest motion, since a motion of
/// duration T has T + 1 samples.
pub const MAX_CSV_ROWS: usize = 1_000_001;

/// `max_delay` and `--max-delay`, in samples.
pub const MAX_DELAY: WholeRange = WholeRange {
    min: 0,
    max: 10_000_000,
};

/// `substeps`: extra instants checked inside each sampling period.
pub const SUBSTEPS: WholeRange = WholeRange { min: 0, max: 100 };

/// How many `[[robot]]` tables a scenario may have. Planning compares every pair and tries
/// priority orders; a hundred arms in one cell is already far past any real one.
pub const ROBOTS: WholeRange = WholeRange { min: 2, max: 100 };

/// The samples of every robot's motion (T + 1 each) summed over the robots. Planning keeps
/// every robot's volumes at every sample (about 640 bytes a sample), so this bounds its memory
/// near 2.6 GB: four arms at the longest motion, or a hundred at 40,000 samples.
pub const MAX_ROBOT_SAMPLES: usize = 4 * (1_000_000 + 1);

/// The most cells one analysis's collision maps may decide one by one (every other cell is
/// decided a block at a time by its bounds). Smooth motions need a sliver of their maps (sim1
/// at T = 5,000: 0.2 % of 25 M cells); motions that spin their arms through the whole cell
/// between samples need nearly every cell, a quadratic cost. At this budget such a scenario
/// takes a few seconds and a few hundred MB before it is refused (exit 2, with the reason),
/// instead of hours.
pub const MAX_KERNEL_CELLS: u64 = 250_000_000;

/// Every coordinate and length: base positions, DH link lengths and offsets, vertices,
/// capsule ends and sphere centres: within ±100 m.
pub const COORDINATE_MM: RealRange = RealRange {
    min: -100_000.0,
    max: 100_000.0,
    unit: "mm",
};

/// Sizes of shapes, mm: a URDF box's sides, a cylinder's or a capsule's length. No volume is
/// longer than 100 m.
pub const LENGTH_MM: RealRange = RealRange {
    min: 0.0,
    max: 100_000.0,
    unit: "mm",
};

/// Volume radii, mm. Zero is allowed (a bare segment or point, still padded by the margin).
pub const RADIUS_MM: RealRange = RealRange {
    min: 0.0,
    max: 10_000.0,
    unit: "mm",
};

/// `margin_mm` and `--margin-mm`.
pub const MARGIN_MM: RealRange = RealRange {
    min: 0.0,
    max: 100_000.0,
    unit: "mm",
};

/// Angles that configure a cell: base yaw, DH twist, joint ranges. Ten turns either way.
pub const ANGLE_DEG: RealRange = RealRange {
    min: -3600.0,
    max: 3600.0,
    unit: "degrees",
};

/// Joint angles of a motion at every instant (cubic ends, polynomial values over the whole
/// motion, CSV cells). Wide on purpose: a continuous joint may turn many times over a long log,
/// and a polynomial evaluated far past the duration it was fitted for "runs away" (sim1's
/// cubics over 5,000 samples reach 2·10⁸ degrees), which the analysis must still handle, with a
/// loud warning. Within this bound every angle's sine and cosine are finite and exact to
/// rounding.
pub const MOTION_ANGLE_DEG: RealRange = RealRange {
    min: -1e9,
    max: 1e9,
    unit: "degrees",
};

/// A single polynomial coefficient. A cubic that stays within ±A over `0..=T` (T ≥ 1) has
/// |c_k| ≤ 48·A/T^k (the Chebyshev bound: the cubic of least maximum with leading coefficient
/// c3 is a scaled Chebyshev polynomial, whose largest coefficient on [0, 1] is 48), so no larger
/// coefficient can ever pass the angle check; refusing it early gives the clearer message.
pub const COEFFICIENT: RealRange = RealRange {
    min: -48.0 * 1e9,
    max: 48.0 * 1e9,
    unit: "degrees per sample^k",
};

/// How deep the elements of a URDF or a COLLADA mesh may nest. Real files nest a dozen deep;
/// checked before parsing ([`crate::input::xml_depth`]), so that a file 20,000 deep is refused
/// instead of overflowing the parser's stack.
pub const MAX_XML_DEPTH: usize = 256;

/// Longest name (scenario, robot, model, link, volume), in characters.
pub const MAX_NAME_CHARS: usize = 256;

/// What is wrong with a name, if anything: empty, longer than [`MAX_NAME_CHARS`], or holding a
/// character that does not show as itself (a control character such as the escape that starts a
/// terminal sequence, a line break, an invisible format character such as a byte-order mark or a
/// bidirectional override; see [`crate::kernel::format::is_hidden_char`]).
///
/// Names are refused rather than cleaned, so that what `check` and `plan` print is exactly
/// what the file says.
#[must_use]
pub fn name_problem(name: &str) -> Option<String> {
    if name.trim().is_empty() {
        return Some("must not be empty".into());
    }
    let chars = name.chars().count();
    if chars > MAX_NAME_CHARS {
        return Some(format!(
            "is {chars} characters long; names have at most {MAX_NAME_CHARS}"
        ));
    }
    name.chars()
        .find(|&c| crate::kernel::format::is_hidden_char(c))
        .map(|c| {
            format!(
                "holds U+{:04X}, a control or invisible character; names must be plain text",
                u32::from(c)
            )
        })
}

/// The numbers of a TOML array, or what is wrong with its first element that is not a number
/// (`element 5 is a string "junk", not a number`). Arrays are read as plain values first so
/// that their length can be checked before the types of their elements.
///
/// # Errors
/// The 1-based element and what it is instead.
pub fn to_numbers(values: &[toml::Value]) -> Result<Vec<f64>, String> {
    values
        .iter()
        .enumerate()
        .map(|(i, v)| match v {
            toml::Value::Float(x) => Ok(*x),
            toml::Value::Integer(n) => Ok(integer_to_f64(*n)),
            other => Err(format!(
                "element {} is {} {}, not a number",
                i + 1,
                article(other.type_str()),
                crate::kernel::format::escape_text(&other.to_string())
            )),
        })
        .collect()
}

fn article(kind: &str) -> String {
    let vowel = kind.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {kind}", if vowel { "an" } else { "a" })
}

/// TOML integers in coordinate and angle lists are small; beyond 2^53 the nearest double.
#[allow(clippy::cast_precision_loss)]
fn integer_to_f64(n: i64) -> f64 {
    n as f64
}

/// A TOML array for messages: numbers as [`crate::kernel::format::format_number`] writes them, anything
/// else as TOML.
#[must_use]
pub fn fmt_values(values: &[toml::Value]) -> String {
    let items: Vec<String> = values
        .iter()
        .map(|v| match v {
            toml::Value::Float(x) => crate::kernel::format::format_number(*x),
            toml::Value::Integer(n) => n.to_string(),
            other => other.to_string(),
        })
        .collect();
    format!("[{}]", items.join(", "))
}

/// The largest |θ(t)| of the cubic `c0 + c1 t + c2 t² + c3 t³` over `t ∈ [0, duration]`, and
/// where it is reached: at an end or where the derivative vanishes. `None` when the evaluation
/// overflows (any value not finite), which the caller refuses.
#[must_use]
pub fn polynomial_peak(c: [f64; 4], duration: f64) -> Option<(f64, f64)> {
    let value = |t: f64| c[0] + t * (c[1] + t * (c[2] + t * c[3]));
    let mut candidates = vec![0.0, duration];
    // θ'(t) = c1 + 2 c2 t + 3 c3 t².
    let (a, b, k) = (3.0 * c[3], 2.0 * c[2], c[1]);
    if a == 0.0 {
        if b != 0.0 {
            candidates.push(-k / b);
        }
    } else {
        let disc = b * b - 4.0 * a * k;
        if disc >= 0.0 {
            let root = disc.sqrt();
            candidates.push((-b + root) / (2.0 * a));
            candidates.push((-b - root) / (2.0 * a));
        }
    }
    let mut peak: Option<(f64, f64)> = None;
    for t in candidates {
        if t.is_nan() {
            return None;
        }
        let t = t.clamp(0.0, duration);
        let v = value(t);
        if !v.is_finite() {
            return None;
        }
        if peak.is_none_or(|(_, best)| v.abs() > best.abs()) {
            peak = Some((t, v));
        }
    }
    // The sum of the terms' sizes bounds every intermediate of Horner's evaluation.
    let size =
        c[0].abs() + duration * (c[1].abs() + duration * (c[2].abs() + duration * c[3].abs()));
    if size.is_finite() { peak } else { None }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_peak_of_a_cubic_is_at_a_stationary_point_or_an_end() {
        // θ = 3t² − t³ on [0, 3]: peak 4 at t = 2.
        let (t, v) = polynomial_peak([0.0, 0.0, 3.0, -1.0], 3.0).unwrap_or((0.0, 0.0));
        assert!((t - 2.0).abs() < 1e-12 && (v - 4.0).abs() < 1e-12);
        // Monotone: the end.
        let (t, v) = polynomial_peak([1.0, 2.0, 0.0, 0.0], 10.0).unwrap_or((0.0, 0.0));
        assert!((t - 10.0).abs() < 1e-12 && (v - 21.0).abs() < 1e-12);
        assert_eq!(polynomial_peak([1.7e308, 1.7e308, 0.0, 0.0], 50.0), None);
    }

    #[test]
    fn the_coefficient_bound_is_the_chebyshev_bound() {
        // 32u³ − 48u² + 18u − 1 stays within ±1 on [0, 1].
        let a = MOTION_ANGLE_DEG.max;
        let c = [-a, 18.0 * a, -48.0 * a, 32.0 * a];
        assert!(c.iter().all(|&x| COEFFICIENT.contains(x)));
        let (_, peak) = polynomial_peak(c, 1.0).unwrap_or((0.0, f64::INFINITY));
        assert!(peak.abs() <= a * (1.0 + 1e-12));
    }
}
