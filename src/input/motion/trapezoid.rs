//! Trapezoidal velocity profiles: accelerate at the limit, cruise, decelerate at the limit.
//!
//! All in samples: a speed limit `v` (degrees per sample, `max_speed_deg_s · period_s`) and an
//! acceleration limit `a` (degrees per sample², `max_accel_deg_s2 · period_s²`). The fastest
//! move over a distance `D` takes `D/v + v/a` when it reaches `v` (`D ≥ v²/a`), else `2√(D/a)`
//! (a triangle). A controller runs whole samples, so the move takes the next whole number `n`
//! of samples, and over `n` it accelerates at `a` to the cruise speed
//! `c = (a·n − √(a²n² − 4aD)) / 2 ≤ v`, so that it covers exactly `D`. Other joints of the
//! same move follow the same profile scaled to their distances: under the same limits they stay
//! within them, and all arrive together.

use super::to_f64;

/// One move's timing, per unit of its longest joint distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trapezoid {
    /// Duration, whole samples.
    pub samples: usize,
    /// Acceleration (and deceleration) time, samples (at most half of `samples`).
    pub accel_samples: f64,
    /// Cruise rate, fraction of the distance per sample.
    pub cruise_rate: f64,
}

impl Trapezoid {
    /// The fastest whole-sample profile over `distance` (≥ 0) under `speed` and `accel`
    /// (per sample and per sample², both > 0 and finite); None for limits that are not.
    #[must_use]
    pub fn fastest(distance: f64, speed: f64, accel: f64) -> Option<Self> {
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !ok(speed) || !ok(accel) || !distance.is_finite() || distance < 0.0 {
            return None;
        }
        if distance == 0.0 {
            return Some(Self {
                samples: 0,
                accel_samples: 0.0,
                cruise_rate: 0.0,
            });
        }
        let minimal = Self::minimal_time(distance, speed, accel);
        // Whole samples; a hair of tolerance so that an exact fit is not pushed one sample on
        // by rounding.
        let n = (minimal - 1e-9 * minimal.max(1.0)).ceil().max(1.0);
        if !n.is_finite() || n > 1e12 {
            return None;
        }
        let samples = float_to_usize(n);
        let n = to_f64(samples);
        let disc = (accel * accel * n * n - 4.0 * accel * distance).max(0.0);
        let cruise = ((accel * n - disc.sqrt()) / 2.0).min(speed);
        let accel_samples = (cruise / accel).min(n / 2.0);
        // Exactly `distance` over `n` with this acceleration time.
        let cruise_rate = 1.0 / (n - accel_samples);
        Some(Self {
            samples,
            accel_samples,
            cruise_rate,
        })
    }

    /// The minimal continuous time, samples, over `distance` under the limits.
    #[must_use]
    pub fn minimal_time(distance: f64, speed: f64, accel: f64) -> f64 {
        if distance >= speed * speed / accel {
            distance / speed + speed / accel
        } else {
            2.0 * (distance / accel).sqrt()
        }
    }

    /// Fraction of the distance covered at local time `t` (samples).
    #[must_use]
    pub fn fraction(&self, t: f64) -> f64 {
        let n = to_f64(self.samples);
        if self.samples == 0 || t >= n {
            return 1.0;
        }
        if t <= 0.0 {
            return 0.0;
        }
        let ta = self.accel_samples;
        let w = self.cruise_rate;
        let half = if ta > 0.0 { 0.5 * w / ta } else { 0.0 };
        if t < ta {
            half * t * t
        } else if t <= n - ta {
            w * (t - ta / 2.0)
        } else {
            let r = n - t;
            1.0 - half * r * r
        }
    }

    /// d(fraction)/dt at local time `t`, per sample.
    #[must_use]
    pub fn rate(&self, t: f64) -> f64 {
        let n = to_f64(self.samples);
        if self.samples == 0 || t >= n || t <= 0.0 {
            return 0.0;
        }
        let ta = self.accel_samples;
        let w = self.cruise_rate;
        if t < ta {
            w * t / ta
        } else if t <= n - ta {
            w
        } else {
            w * (n - t) / ta
        }
    }
}

/// A whole, non-negative float below 2^52 as a count.
#[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
fn float_to_usize(x: f64) -> usize {
    x as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_move_cruises_and_a_short_one_is_a_triangle() {
        // v = 2, a = 1: D = 10 ≥ v²/a = 4, so t = 10/2 + 2/1 = 7 exactly.
        let p = Trapezoid::fastest(10.0, 2.0, 1.0).unwrap();
        assert_eq!(p.samples, 7);
        assert!((p.accel_samples - 2.0).abs() < 1e-12);
        assert!((p.fraction(7.0) - 1.0).abs() < 1e-12);
        // D = 1 < 4: triangle, t = 2·√1 = 2.
        let q = Trapezoid::fastest(1.0, 2.0, 1.0).unwrap();
        assert_eq!(q.samples, 2);
        assert!((q.fraction(1.0) - 0.5).abs() < 1e-12);
        assert!(Trapezoid::fastest(1.0, 0.0, 1.0).is_none());
    }
}
