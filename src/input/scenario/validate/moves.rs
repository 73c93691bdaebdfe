//! Validating programmes (`kind = "programme"`) and timed logs (`time_column`,
//! `rest_speed_deg_s`): the checks that issue 12 added, beside the older kinds' in the parent.

use crate::input::error::{InputError, quoted};
use crate::input::limits::{MAX_CSV_ROWS, SAMPLES};
use crate::input::motion::Motion;
use crate::input::motion::programme::{Move, Profile, Programme, ProgrammeError};
use crate::input::scenario::raw::{RawMotion, RawMove};
use crate::input::scenario::timed_log::{read_timed_log, rest_samples};
use crate::input::toml_span::KeySeg;
use crate::kernel::format::format_number;

use super::Validator;
use super::motion_key;

/// Largest `period_s`, seconds: a minute per sample.
pub(super) const MAX_PERIOD_S: f64 = 60.0;

impl Validator<'_> {
    /// The keys only programmes or logs use, refused on other kinds.
    pub(super) fn new_keys_unused(&self, i: usize, m: &RawMotion) -> Result<(), InputError> {
        let at = |key: &'static str| motion_key(i, key);
        let not = |key: &'static str, value: String| {
            Err(self.bad(
                &at(key),
                value,
                format!(
                    "is not used by a {} motion; remove it or change 'kind'",
                    quoted(&m.kind)
                ),
            ))
        };
        if m.kind != "programme"
            && let Some(moves) = &m.moves
        {
            return not("moves", format!("{} moves", moves.len()));
        }
        if m.kind != "samples" {
            if let Some(t) = &m.time_column {
                return not("time_column", quoted(t));
            }
            if let Some(v) = m.rest_speed_deg_s {
                return not("rest_speed_deg_s", format_number(v));
            }
        }
        if m.kind == "programme" {
            for (key, given) in [
                ("to_deg", m.to_deg.is_some()),
                ("coefficients", m.coefficients.is_some()),
                ("csv", m.csv.is_some()),
            ] {
                if given {
                    return not(key, "(given)".into());
                }
            }
        }
        Ok(())
    }

    /// A `kind = "programme"` motion.
    pub(super) fn programme(
        &self,
        i: usize,
        m: &RawMotion,
        n: usize,
        period_s: Option<f64>,
    ) -> Result<Motion, InputError> {
        let at = |key: &'static str| motion_key(i, key);
        let from_deg = self.pose(&at("from_deg"), m.from_deg.as_ref(), "programme", n)?;
        let Some(raw_moves) = &m.moves else {
            return Err(self.bad(
                &at("moves"),
                "(missing)",
                "a programme needs moves = [{ to_deg = [...], samples = N }, { wait = N }, ...]",
            ));
        };
        if raw_moves.is_empty() {
            return Err(self.bad(&at("moves"), "[]", "a programme needs at least one move"));
        }
        let mut moves = Vec::with_capacity(raw_moves.len());
        for (k, rm) in raw_moves.iter().enumerate() {
            moves.push(self.one_move(i, k, rm, n, period_s)?);
        }
        let programme = Programme::new(from_deg, moves, period_s).map_err(|e| {
            let k = match e {
                ProgrammeError::NoPeriod { index }
                | ProgrammeError::BadLimits { index }
                | ProgrammeError::TooLong { index, .. } => index,
            };
            let path = move_path(i, k, "max_speed_deg_s");
            let shown = raw_moves
                .get(k)
                .and_then(|m| m.max_speed_deg_s)
                .map_or_else(|| "(missing)".to_string(), format_number);
            self.bad(&path, shown, e.to_string())
        })?;
        if programme.duration() > SAMPLES.max_usize() || programme.duration() == 0 {
            return Err(self.bad(
                &at("moves"),
                format!("{} samples", programme.duration()),
                format!("a programme lasts from 1 to {} samples in all", SAMPLES.max),
            ));
        }
        Ok(Motion::Programme(programme))
    }

    fn one_move(
        &self,
        i: usize,
        k: usize,
        rm: &RawMove,
        n: usize,
        period_s: Option<f64>,
    ) -> Result<Move, InputError> {
        let count = |key: &'static str, v: i128| -> Result<usize, InputError> {
            SAMPLES.to_usize(v).ok_or_else(|| {
                self.bad(
                    &move_path(i, k, key),
                    v,
                    format!(
                        "must be a whole number of samples from {} to {}",
                        SAMPLES.min, SAMPLES.max
                    ),
                )
            })
        };
        let refuse = |key: &'static str, what: &str| {
            Err(self.bad(
                &move_path(i, k, key),
                "(given)",
                format!("is not used by {what}; remove it"),
            ))
        };
        if let Some(w) = rm.wait {
            for (key, given) in [
                ("to_deg", rm.to_deg.is_some()),
                ("samples", rm.samples.is_some()),
                ("profile", rm.profile.is_some()),
                ("max_speed_deg_s", rm.max_speed_deg_s.is_some()),
                ("max_accel_deg_s2", rm.max_accel_deg_s2.is_some()),
            ] {
                if given {
                    return refuse(key, "a wait (a wait holds the pose for 'wait' samples)");
                }
            }
            return Ok(Move::Wait {
                samples: count("wait", w)?,
            });
        }
        let to_deg = self.pose(&move_path(i, k, "to_deg"), rm.to_deg.as_ref(), "move", n)?;
        match (rm.samples, rm.max_speed_deg_s, rm.max_accel_deg_s2) {
            (Some(s), None, None) => {
                let profile = match rm.profile.as_deref() {
                    None | Some("cubic") => Profile::Cubic,
                    Some("quintic") => Profile::Quintic,
                    Some(other) => {
                        return Err(self.bad(
                            &move_path(i, k, "profile"),
                            quoted(other),
                            "unknown profile; use 'cubic' or 'quintic' (or give \
                             max_speed_deg_s and max_accel_deg_s2 for a trapezoidal move)",
                        ));
                    }
                };
                Ok(Move::To {
                    to_deg,
                    samples: count("samples", s)?,
                    profile,
                })
            }
            (None, Some(v), Some(a)) => {
                if let Some(p) = &rm.profile
                    && p != "trapezoidal"
                {
                    return Err(self.bad(
                        &move_path(i, k, "profile"),
                        quoted(p),
                        "a move timed by max_speed_deg_s is trapezoidal; remove 'profile'",
                    ));
                }
                for (key, x) in [("max_speed_deg_s", v), ("max_accel_deg_s2", a)] {
                    if !(x.is_finite() && x > 0.0 && x <= 1e7) {
                        return Err(self.bad(
                            &move_path(i, k, key),
                            format_number(x),
                            "must be a finite number > 0 and <= 10000000",
                        ));
                    }
                }
                if period_s.is_none() {
                    return Err(self.bad(
                        &[KeySeg::Key("period_s")],
                        "(missing)",
                        format!(
                            "robot[{}].motion.moves[{}] is timed by max_speed_deg_s, which needs \
                             the sampling period; add period_s = seconds per sample (e.g. 0.02)",
                            i + 1,
                            k + 1
                        ),
                    ));
                }
                Ok(Move::Trapezoidal {
                    to_deg,
                    max_speed_deg_s: v,
                    max_accel_deg_s2: a,
                })
            }
            (None, None, None) => Err(self.bad(
                &move_path(i, k, "samples"),
                "(missing)",
                "a move needs samples = N, or max_speed_deg_s and max_accel_deg_s2",
            )),
            (Some(_), _, _) => refuse(
                "max_speed_deg_s",
                "a move with samples (give either samples or the speed limits)",
            ),
            (None, None, Some(_)) => Err(self.bad(
                &move_path(i, k, "max_speed_deg_s"),
                "(missing)",
                "a trapezoidal move needs both max_speed_deg_s and max_accel_deg_s2",
            )),
            (None, Some(_), None) => Err(self.bad(
                &move_path(i, k, "max_accel_deg_s2"),
                "(missing)",
                "a trapezoidal move needs both max_speed_deg_s and max_accel_deg_s2",
            )),
        }
    }

    /// A `samples` motion with a time column or rest points.
    pub(super) fn timed_samples(
        &self,
        i: usize,
        m: &RawMotion,
        csv: &str,
        file: &std::path::Path,
        names: &[String],
        period_s: Option<f64>,
    ) -> Result<(Motion, Vec<String>), InputError> {
        let at = |key: &'static str| motion_key(i, key);
        let need_period = |key: &'static str, value: String| {
            period_s.ok_or_else(|| {
                self.bad(
                    &at(key),
                    value,
                    "needs the scenario's period_s (seconds per sample, e.g. 0.02)",
                )
            })
        };
        let (rows, warnings) = match &m.time_column {
            Some(t) => {
                let p = need_period("time_column", quoted(t))?;
                let log = read_timed_log(file, names, t, p)?;
                (log.rows, log.warnings)
            }
            None => (
                crate::input::scenario::csv::read_motion_csv(file, names.len())?,
                Vec::new(),
            ),
        };
        if rows.len() > MAX_CSV_ROWS {
            return Err(self.bad(&at("csv"), quoted(csv), "too many samples"));
        }
        let rest = match m.rest_speed_deg_s {
            None => Vec::new(),
            Some(v) => {
                let p = need_period("rest_speed_deg_s", format_number(v))?;
                if !(v.is_finite() && v > 0.0) {
                    return Err(self.bad(
                        &at("rest_speed_deg_s"),
                        format_number(v),
                        "must be a finite number > 0 (degrees per second)",
                    ));
                }
                rest_samples(&rows, p, v)
            }
        };
        Ok((
            Motion::Samples {
                csv: csv.into(),
                rows,
                rest_samples: rest,
            },
            warnings,
        ))
    }

    /// `period_s` checked.
    pub(super) fn period(&self, period_s: Option<f64>) -> Result<Option<f64>, InputError> {
        match period_s {
            None => Ok(None),
            Some(p) if p.is_finite() && p > 0.0 && p <= MAX_PERIOD_S => Ok(Some(p)),
            Some(p) => Err(self.bad(
                &[KeySeg::Key("period_s")],
                format_number(p),
                format!("must be a finite number > 0 and <= {MAX_PERIOD_S} (seconds per sample)"),
            )),
        }
    }
}

fn move_path(i: usize, k: usize, key: &'static str) -> [KeySeg<'static>; 6] {
    [
        KeySeg::Key("robot"),
        KeySeg::Index(i),
        KeySeg::Key("motion"),
        KeySeg::Key("moves"),
        KeySeg::Index(k),
        KeySeg::Key(key),
    ]
}
