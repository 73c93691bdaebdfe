//! Safety between samples (issue 5, item 5): a plan checked only at samples may still collide
//! in between. This bounds how far each collision volume can move within one sampling period
//! and certifies a plan clear for all real times, or says it is only clear at samples.
//!
//! # How far a volume can move in one sample
//! A volume attached to DH frame `f` has a core (a capsule's axis segment or a sphere's centre)
//! made of points `p` fixed in frame `f`. Joint `j` (1-based) turns about the axis `z_{j−1}`
//! through the origin `o_{j−1}` of frame `j − 1`, so by the chain rule for a serial arm (the
//! revolute columns of the geometric Jacobian, Siciliano et al., *Robotics: Modelling, Planning
//! and Control*, 2009, §3.1)
//!
//! ```text
//! dp/dt = Σ_{j ≤ f} θ̇_j · z_{j−1} × (p − o_{j−1}),   |dp/dt| ≤ Σ_{j ≤ f} |θ̇_j| · ρ_j(p),
//! ```
//!
//! where `ρ_j(p)` is the distance from `p` to joint `j`'s axis. The base transform is rigid and
//! constant, so it adds nothing. Write `P_j` for the projection perpendicular to `z_{j−1}`, so
//! `ρ_j(p) = |P_j (p − o_{j−1})|`. Split `p − o_{j−1}` along the chain:
//!
//! ```text
//! p − o_{j−1} = (o_j − o_{j−1}) + Σ_{m = j+1}^{f} (o_m − o_{m−1}) + (p − o_f).
//! ```
//!
//! With `A_m = Rz(θ_m)·Tz(d_m)·Tx(a_m)·Rx(α_m)`, `o_m − o_{m−1}` is `Rz(θ_m)·(a_m, 0, d_m)` in
//! frame `m − 1`: its length is `√(a_m² + d_m²)`, and for `m = j` its part perpendicular to
//! `z_{j−1}` is `a_m·(cos θ_m, sin θ_m, 0)`, of length `|a_j|` (the offset `d_j` runs along the
//! axis itself). `|p − o_f|` is the norm of `p`'s coordinates in frame `f`. A projection never
//! lengthens a vector, so by the triangle inequality, for every configuration,
//!
//! ```text
//! ρ_j(p) ≤ L_{j,v} = |a_j| + Σ_{m = j+1}^{f} √(a_m² + d_m²) + max_{p ∈ core} |p|_f,
//! ```
//!
//! and the maximum of `|p|_f` over a segment is at one of its ends (the norm is convex). If
//! `ω_j` bounds `|θ̇_j|` (radians per sample) on the interval `[k, k + 1]`, every core point
//! moves at most `δ_v = Σ_{j ≤ f} ω_j · L_{j,v}` per sample there, and at most `δ_v·(t − k)` by
//! time `t`. `ω_j` comes from [`Motion::max_speed_deg`](crate::input::motion::Motion::max_speed_deg):
//! exact for cubic and polynomial motions, linear between rows for `samples` motions, and zero
//! while a robot waits for its start or rests at its end.
//!
//! # From motion to clearance
//! Let `c(t) = dist(core_a(t), core_b(t)) − (r_a + r_b + margin)` for two volumes of different
//! robots. For any material points `p` of `a`'s core and `q` of `b`'s,
//! `|p(t) − q(t)| ≥ |p(k) − q(k)| − δ_a(t − k) − δ_b(t − k)`, and taking the infimum over `p, q`
//! gives `c(t) ≥ c(k) − δ·(t − k)` with `δ = δ_a + δ_b`. The same argument backwards from
//! `k + 1` gives `c(t) ≥ c(k+1) − δ·(k + 1 − t)`. So, with `τ = t − k ∈ [0, 1]`,
//!
//! ```text
//! c(k + τ) ≥ β(τ) = max(c(k) − δτ, c(k+1) − δ(1 − τ)).
//! ```
//!
//! `β` is the upper envelope of a falling and a rising line; its minimum is where they cross,
//! `τ* = (c(k) − c(k+1) + δ) / 2δ`, with value `(c(k) + c(k+1) − δ) / 2`. The same Lipschitz
//! bound gives `|c(k) − c(k+1)| ≤ δ`, so `τ*` lies in `[0, 1]` (it is clamped there anyway,
//! against rounding), and
//!
//! ```text
//! min_{[k, k+1]} c ≥ (c(k) + c(k+1) − δ) / 2 = min(c(k), c(k+1)) − δ/2 + |c(k) − c(k+1)|/2,
//! ```
//!
//! which is never below the simpler `min(c(k), c(k+1)) − δ/2`, and strictly above it whenever
//! the two ends differ: the midpoint form is the tighter valid bound, so it is the one used.
//! A plan is **certified clear** when this bound is above zero for every volume pair over every
//! interval; if it only has no collision at the samples themselves it is **clear at samples**.

use crate::collision::delays::Delays;
use crate::collision::path::{CHUNK, PairPath};
use crate::collision::{PairDistance, Tracks, VolumeId};
use crate::input::model::RobotModel;
use crate::input::motion::to_f64;
use crate::input::scenario::Scenario;
use crate::kernel::geometry::Volume;

/// The verdict on one plan (given delays), between samples as well as at them.
#[derive(Debug, Clone, PartialEq)]
pub struct Certification {
    /// No collision at any real time: every pair's bound stays above zero on every interval.
    pub certified_clear: bool,
    /// No collision at any sample (what the searches check).
    pub clear_at_samples: bool,
    /// The smallest lower bound on any pair's clearance over any interval, mm (the smallest
    /// clearance at a sample when the plan has no interval; +∞ with fewer than two robots).
    pub worst_bound_mm: f64,
    /// Where that bound is: the interval's first global sample `k` (the interval is
    /// `[k, k + 1]`) and the pair, lower robot first.
    pub worst: Option<(usize, VolumeId, VolumeId)>,
    /// The smallest clearance at any sample, mm.
    pub min_clearance_at_samples_mm: f64,
    /// Per robot, the farthest any point of its volumes' cores can move in one sample, mm.
    pub max_step_mm: Vec<f64>,
}

/// The clearance bound for one volume pair over one sampling interval `[k, k + 1]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntervalBound {
    /// The interval's first global sample.
    pub k: usize,
    /// The first volume (lower robot index).
    pub a: VolumeId,
    /// The second volume.
    pub b: VolumeId,
    /// Clearance (distance − threshold) at `k`, mm.
    pub clearance_start_mm: f64,
    /// Clearance at `k + 1`, mm.
    pub clearance_end_mm: f64,
    /// `δ = δ_a + δ_b`: how far the two cores can approach each other in this interval, mm.
    pub step_mm: f64,
    /// The lower bound on the clearance over the whole interval, mm.
    pub bound_mm: f64,
}

impl IntervalBound {
    /// The pointwise lower bound `β(τ)` on the clearance at `k + τ`, `τ` clamped to `[0, 1]`.
    #[must_use]
    pub fn at(&self, tau: f64) -> f64 {
        let tau = if tau.is_nan() {
            0.0
        } else {
            tau.clamp(0.0, 1.0)
        };
        (self.clearance_start_mm - self.step_mm * tau)
            .max(self.clearance_end_mm - self.step_mm * (1.0 - tau))
    }
}

/// The minimum over `τ ∈ [0, 1]` of `max(c0 − δτ, c1 − δ(1 − τ))` (module docs): it is
/// `(c0 + c1 − δ)/2` whenever `|c0 − c1| ≤ δ`, and `min(c0, c1)` when nothing moves.
#[must_use]
pub fn interval_min_bound(c0: f64, c1: f64, step: f64) -> f64 {
    if step <= 0.0 || step.is_nan() {
        return c0.min(c1);
    }
    // Clamped against rounding: the Lipschitz bound itself keeps τ* inside [0, 1].
    let tau = ((c0 - c1 + step) / (2.0 * step)).clamp(0.0, 1.0);
    (c0 - step * tau).max(c1 - step * (1.0 - tau))
}

/// `L_{j,v}` for each volume of `model`: a bound on the distance from joint `j`'s axis to any
/// point of the volume's core, mm, zero for joints that do not move it (module docs). For a
/// sliding joint the bound is 1: a point moves exactly as far as the joint (mm for mm).
#[must_use]
pub fn lever_arms(model: &RobotModel) -> Vec<Vec<f64>> {
    let reach: Vec<f64> = model
        .joints
        .iter()
        .map(|j| j.range_deg[0].abs().max(j.range_deg[1].abs()))
        .collect();
    let offsets = model.chain().offsets(&reach);
    model
        .volumes
        .iter()
        .map(|v| {
            let core = match &v.shape {
                Volume::Capsule(c) => c.axis.start.coords.norm().max(c.axis.end.coords.norm()),
                Volume::Sphere(s) => s.centre.coords.norm(),
            };
            let n = model.joints.len();
            let frame = v.frame.min(n);
            let mut out = vec![0.0; n];
            for (j, slot) in out.iter_mut().enumerate().take(frame) {
                if model.chain().is_prismatic(j) {
                    *slot = 1.0;
                    continue;
                }
                let own = offsets.get(j).map_or(0.0, |o| o.0);
                let beyond: f64 = offsets.iter().take(frame).skip(j + 1).map(|o| o.1).sum();
                *slot = own + beyond + core;
            }
            out
        })
        .collect()
}

/// Per robot, per global interval `[k, k + 1]` (`k = 0..horizon`), per volume: how far any
/// point of the volume's core can move in that interval, mm.
#[must_use]
pub fn step_bounds(scenario: &Scenario, delays: &[usize]) -> Vec<Vec<Vec<f64>>> {
    let horizon = scenario_horizon(scenario, delays);
    scenario
        .robots
        .iter()
        .enumerate()
        .map(|(r, robot)| {
            let delay = delays.get(r).copied().unwrap_or(0);
            let duration = robot.motion.duration();
            let levers = lever_arms(&robot.model);
            (0..horizon)
                .map(|k| {
                    // Local interval [k − d, k − d + 1]; outside 0..T the robot holds a pose.
                    let moving = k >= delay && k - delay < duration;
                    let omega: Vec<f64> = (0..robot.model.joints.len())
                        .map(|j| {
                            if moving && robot.model.chain().is_prismatic(j) {
                                robot.motion.max_speed_deg(j, k - delay)
                            } else if moving {
                                robot.motion.max_speed_deg(j, k - delay).to_radians()
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    levers
                        .iter()
                        .map(|l| l.iter().zip(&omega).map(|(l, w)| l * w).sum())
                        .collect()
                })
                .collect()
        })
        .collect()
}

/// The clearance bound of every volume pair of different robots over every interval.
///
/// `tracks` must belong to `scenario`; `delays` is indexed by robot (missing entries are 0).
#[must_use]
pub fn interval_bounds(
    scenario: &Scenario,
    tracks: &Tracks,
    delays: &[usize],
) -> Vec<IntervalBound> {
    let steps = step_bounds(scenario, delays);
    let horizon = tracks_horizon(tracks, delays);
    let mut out = Vec::new();
    let mut previous = sample_pairs(tracks, delays, 0);
    for k in 0..horizon {
        let next = sample_pairs(tracks, delays, k + 1);
        for (p0, p1) in previous.iter().zip(&next) {
            let step_of = |id: VolumeId| {
                steps
                    .get(id.robot)
                    .and_then(|s| s.get(k))
                    .and_then(|s| s.get(id.volume))
                    .copied()
                    .unwrap_or(0.0)
            };
            let step_mm = step_of(p0.a) + step_of(p0.b);
            let (c0, c1) = (p0.clearance_mm(), p1.clearance_mm());
            out.push(IntervalBound {
                k,
                a: p0.a,
                b: p0.b,
                clearance_start_mm: c0,
                clearance_end_mm: c1,
                step_mm,
                bound_mm: interval_min_bound(c0, c1, step_mm),
            });
        }
        previous = next;
    }
    out
}

/// Certifies the plan with `delays` (indexed by robot) clear between samples, or not.
///
/// `tracks` must belong to `scenario`. The same verdict and numbers as the reference functions
/// [`interval_bounds`] and [`step_bounds`], bit for bit, from a [`Certifier`]; prefer one
/// [`Certifier`] when certifying many delays of one scenario.
#[must_use]
pub fn certify(scenario: &Scenario, tracks: &Tracks, delays: &[usize]) -> Certification {
    Certifier::new(scenario, tracks).certify(&Delays::from(delays))
}

/// Certification of one scenario's plans, with each robot's step bounds computed once.
///
/// Per robot and local interval `[s, s + 1]`, how far each volume's core can move
/// (module docs); per plan, one pass over the global samples where anything moves, reusing
/// each sample's clearances for the next interval and allocating nothing per sample.
#[derive(Debug, Clone)]
pub struct Certifier<'a> {
    tracks: &'a Tracks,
    margin_mm: f64,
    /// `steps[r][s * volumes_r + v]`, mm.
    steps: Vec<Vec<f64>>,
    /// Volumes per robot.
    volumes: Vec<usize>,
}

impl<'a> Certifier<'a> {
    /// Step bounds for every robot of `scenario` (whose tracks `tracks` are).
    #[must_use]
    pub fn new(scenario: &Scenario, tracks: &'a Tracks) -> Self {
        let mut steps = Vec::with_capacity(scenario.robots.len());
        let mut volumes = Vec::with_capacity(scenario.robots.len());
        for robot in &scenario.robots {
            let levers = lever_arms(&robot.model);
            let speeds = robot.motion.speed_bounds_deg();
            let mut per = Vec::with_capacity(speeds.len() * levers.len());
            for speed in &speeds {
                // The same operations, in the same order, as `step_bounds`.
                let omega: Vec<f64> = speed.iter().map(|w| w.to_radians()).collect();
                per.extend(
                    levers
                        .iter()
                        .map(|l| l.iter().zip(&omega).map(|(l, w)| l * w).sum::<f64>()),
                );
            }
            volumes.push(levers.len());
            steps.push(per);
        }
        Self {
            tracks,
            margin_mm: scenario.margin_mm,
            steps,
            volumes,
        }
    }

    /// How far volume `v` of robot `r` can move in global interval `[k, k + 1]` under `delays`.
    fn step(&self, delays: &Delays, r: usize, v: usize, k: usize) -> f64 {
        let d = delays.of(r);
        if k < d {
            return 0.0;
        }
        let s = k - d;
        let n = self.volumes.get(r).copied().unwrap_or(0);
        if s >= self.tracks.duration(r) {
            return 0.0;
        }
        self.steps
            .get(r)
            .and_then(|x| x.get(s * n + v))
            .copied()
            .unwrap_or(0.0)
    }

    /// The full verdict on `delays`.
    #[must_use]
    pub fn certify(&self, delays: &Delays) -> Certification {
        let mut out = Scan::default();
        self.scan(delays, &mut out, false);
        out.finish(self, delays)
    }

    /// Only whether `delays` is certified clear, stopping at the first interval that is not.
    #[must_use]
    pub fn certified_clear(&self, delays: &Delays) -> bool {
        let mut out = Scan::default();
        self.scan(delays, &mut out, true)
    }

    /// Walks every robot pair's path; returns whether every bound is above zero and every
    /// sample clear (with `stop_early`, as soon as one is not).
    ///
    /// Pruned, and still exact: the path's chunks of samples get a lower bound `L` on every
    /// cell's clearance from the map kernel's block bounds, and each interval's bound is at
    /// least `min(c(k), c(k + 1)) − δ/2 ≥ L − δ_max/2` (module docs). A chunk is measured
    /// exactly only when that estimate could beat the worst bound found so far, its `L` the
    /// smallest sample clearance so far, or (deciding only) could fail. Past a pair's own
    /// horizon both robots rest, so the pair's last sample stands for every later interval.
    fn scan(&self, delays: &Delays, out: &mut Scan, stop_early: bool) -> bool {
        let tracks = self.tracks;
        let n = tracks.robots();
        let horizon = tracks.horizon(delays.as_slice());
        let mut ok = true;
        for ra in 0..n {
            for rb in ra + 1..n {
                let path = PairPath::new(tracks, ra, delays.of(ra), rb, delays.of(rb));
                let low = path.chunk_lower_bounds(tracks);
                // Each chunk's estimate: the lower bound of it and of the next chunk (its last
                // interval ends there), less half the largest step inside it.
                let est: Vec<f64> = (0..low.len())
                    .map(|c| {
                        let l = low[c].min(low.get(c + 1).copied().unwrap_or(low[c]));
                        let k0 = c * CHUNK;
                        let k1 = ((c + 1) * CHUNK).min(horizon);
                        let step = (k0..k1)
                            .map(|k| self.max_step(delays, ra, k) + self.max_step(delays, rb, k))
                            .fold(0.0, f64::max);
                        l - step / 2.0
                    })
                    .collect();
                let mut order: Vec<usize> = (0..low.len()).collect();
                order.sort_by(|&x, &y| est[x].total_cmp(&est[y]));
                for c in order {
                    // Only a chunk whose bounds could matter is measured (NaN bounds always are).
                    let settled = if stop_early {
                        est[c] > 0.0 && low[c] >= 0.0
                    } else {
                        let worst = out.worst.map_or(f64::INFINITY, |(w, _)| w);
                        est[c] > worst
                            && low[c] > out.min_at_samples.0
                            && !(out.clear_at_samples && low[c] < 0.0)
                    };
                    if settled {
                        continue;
                    }
                    ok &= self.chunk(delays, &path, horizon, c, out, stop_early);
                    if stop_early && !ok {
                        return false;
                    }
                }
            }
        }
        ok
    }

    /// The largest step of any of robot `r`'s volumes in global interval `[k, k + 1]`.
    fn max_step(&self, delays: &Delays, r: usize, k: usize) -> f64 {
        let n = self.volumes.get(r).copied().unwrap_or(0);
        (0..n)
            .map(|v| self.step(delays, r, v, k))
            .fold(0.0, f64::max)
    }

    /// Measures chunk `c` of a pair's path exactly: every volume pair at samples
    /// `c·CHUNK..=(c + 1)·CHUNK` (clamped to the pair's horizon) and every interval starting in
    /// the chunk.
    fn chunk(
        &self,
        delays: &Delays,
        path: &PairPath,
        horizon: usize,
        c: usize,
        out: &mut Scan,
        stop_early: bool,
    ) -> bool {
        let tracks = self.tracks;
        let (ra, rb) = (path.ra, path.rb);
        let k0 = c * CHUNK;
        let k1 = ((c + 1) * CHUNK - 1).min(path.horizon);
        let volumes_a = self.volumes.get(ra).copied().unwrap_or(0);
        let volumes_b = self.volumes.get(rb).copied().unwrap_or(0);
        let mut ok = true;
        let (groups_a, groups_b) = (self.groups(ra, volumes_a), self.groups(rb, volumes_b));
        for (ga, members_a) in groups_a.iter().enumerate() {
            for (gb, members_b) in groups_b.iter().enumerate() {
                if members_a.len() * members_b.len() > 1
                    && self.group_pair_settled(delays, path, horizon, (k0, k1), (ga, gb), out)
                {
                    continue;
                }
                for va in members_a.clone() {
                    for vb in members_b.clone() {
                        if tracks.ignored(ra, va, rb, vb) {
                            continue;
                        }
                        ok &= self.pair_in_chunk(
                            delays,
                            path,
                            horizon,
                            (k0, k1),
                            (va, vb),
                            out,
                            stop_early,
                        );
                        if stop_early && !ok {
                            return false;
                        }
                    }
                }
            }
        }
        ok
    }

    /// Robot `r`'s volume groups (a link's tight pieces; each volume its own group when the
    /// robot has none).
    fn groups(&self, r: usize, volumes: usize) -> Vec<std::ops::Range<usize>> {
        match self.tracks.geometry.volumes.get(r) {
            Some(v) if !v.groups.is_empty() => v.groups.clone(),
            _ => (0..volumes).map(|v| v..v + 1).collect(),
        }
    }

    /// Whether no member pair of groups `ga` of the path's robot a and `gb` of robot b can
    /// change the scan over the chunk's samples `k0..=k1` and the intervals starting there:
    /// a lower bound on all their sample clearances and interval bounds is above zero, above
    /// the least interval bound and the least sample clearance found so far (both only ever
    /// fall, and ties go to the smaller key, so a strictly larger value never counts).
    ///
    /// The bound: a member's clearance at a sample is at least its group pair's holding
    /// volumes' (they contain the members), less the decisions' band for rounding; an interval's
    /// bound is at least the smaller end's clearance less half the step, and a member's step is
    /// at most its robot's largest.
    fn group_pair_settled(
        &self,
        delays: &Delays,
        path: &PairPath,
        horizon: usize,
        (k0, k1): (usize, usize),
        (ga, gb): (usize, usize),
        out: &Scan,
    ) -> bool {
        let Some((worst, _)) = out.worst else {
            return false;
        };
        let floor = worst.min(out.min_at_samples.0).min(0.0);
        if !floor.is_finite() {
            return false;
        }
        let tracks = self.tracks;
        let (ra, rb) = (path.ra, path.rb);
        let (ta, tb) = (tracks.duration(ra), tracks.duration(rb));
        let geometry = &tracks.geometry;
        let (Some(va), Some(vb)) = (geometry.volumes.get(ra), geometry.volumes.get(rb)) else {
            return false;
        };
        let band = tracks.band_mm();
        let margin = self.margin_mm;
        let held = |k: usize| -> f64 {
            let sa = delays.local_sample(ra, k, ta);
            let sb = delays.local_sample(rb, k, tb);
            match (va.outer_at(sa).get(ga), vb.outer_at(sb).get(gb)) {
                (Some(a), Some(b)) => {
                    let d = crate::kernel::geometry::axis_distance(a, b).distance;
                    d - (a.radius() + b.radius() + margin) - band
                }
                _ => f64::NAN,
            }
        };
        let last = (k1 + 1).min(horizon).max(k0);
        let mut previous = held(k0);
        if previous.partial_cmp(&floor) != Some(std::cmp::Ordering::Greater) {
            return false;
        }
        for k in k0..last {
            let next = held(k + 1);
            let step = self.max_step(delays, ra, k) + self.max_step(delays, rb, k);
            let interval = previous.min(next) - step / 2.0;
            let above = |x: f64| x.partial_cmp(&floor) == Some(std::cmp::Ordering::Greater);
            if !above(next) || !above(interval) {
                return false;
            }
            previous = next;
        }
        true
    }

    /// One volume pair over the chunk's samples `k0..=k1` and the intervals starting there.
    #[allow(clippy::too_many_arguments)]
    fn pair_in_chunk(
        &self,
        delays: &Delays,
        path: &PairPath,
        horizon: usize,
        (k0, k1): (usize, usize),
        (va, vb): (usize, usize),
        out: &mut Scan,
        stop_early: bool,
    ) -> bool {
        let tracks = self.tracks;
        let (ra, rb) = (path.ra, path.rb);
        let (ta, tb) = (tracks.duration(ra), tracks.duration(rb));
        let margin = self.margin_mm;
        let mut ok = true;
        {
            {
                let ids = (
                    VolumeId {
                        robot: ra,
                        volume: va,
                    },
                    VolumeId {
                        robot: rb,
                        volume: vb,
                    },
                );
                let clearance = |k: usize| {
                    let sa = delays.local_sample(ra, k, ta);
                    let sb = delays.local_sample(rb, k, tb);
                    match (
                        tracks.volumes_at(ra, sa).get(va),
                        tracks.volumes_at(rb, sb).get(vb),
                    ) {
                        (Some(a), Some(b)) => {
                            let p = PairDistance::measure(ids.0, a, ids.1, b, margin);
                            (p.clearance_mm(), p.collided())
                        }
                        _ => (f64::NAN, true),
                    }
                };
                let (mut c0, hit0) = clearance(k0);
                ok &= out.sample(k0, ids, c0, hit0);
                for k in k0..=k1 {
                    if k >= horizon {
                        break;
                    }
                    if k == path.horizon {
                        // Both rest from here to the end: every later interval is this sample.
                        ok &= out.interval(k, ids, interval_min_bound(c0, c0, 0.0));
                        break;
                    }
                    let (c1, hit1) = clearance(k + 1);
                    if k < k1 {
                        ok &= out.sample(k + 1, ids, c1, hit1);
                    }
                    let step = self.step(delays, ra, va, k) + self.step(delays, rb, vb, k);
                    ok &= out.interval(k, ids, interval_min_bound(c0, c1, step));
                    if stop_early && !ok {
                        return false;
                    }
                    c0 = c1;
                }
                if stop_early && !ok {
                    return false;
                }
            }
        }
        ok
    }
}

/// What a scan has seen so far.
///
/// The scan runs pair by pair, the reference sample by sample; ties are broken by the key
/// `(k, robot a, robot b, volume a, volume b)`, which is the reference's visiting order, so both
/// keep the same first of equal minima.
#[derive(Debug)]
struct Scan {
    clear_at_samples: bool,
    min_at_samples: (f64, Option<Key>),
    worst: Option<(f64, Key)>,
}

/// A volume pair at a global sample, in the reference's visiting order.
type Key = (usize, usize, usize, usize, usize);

fn key(k: usize, a: VolumeId, b: VolumeId) -> Key {
    (k, a.robot, b.robot, a.volume, b.volume)
}

impl Default for Scan {
    fn default() -> Self {
        Self {
            clear_at_samples: true,
            min_at_samples: (f64::INFINITY, None),
            worst: None,
        }
    }
}

impl Scan {
    /// Records a sample's clearance; whether it is clear.
    fn sample(&mut self, k: usize, (a, b): (VolumeId, VolumeId), c: f64, hit: bool) -> bool {
        self.clear_at_samples &= !hit;
        let here = key(k, a, b);
        let (m, at) = self.min_at_samples;
        if c < m || (c == m && at.is_some_and(|at| here < at)) {
            self.min_at_samples = (c, Some(here));
        }
        !hit
    }

    /// Records an interval's bound; whether it is above zero.
    fn interval(&mut self, k: usize, (a, b): (VolumeId, VolumeId), bound: f64) -> bool {
        let here = key(k, a, b);
        let better = match self.worst {
            None => true,
            Some((w, at)) => bound < w || (bound == w && here < at),
        };
        if better {
            self.worst = Some((bound, here));
        }
        bound > 0.0
    }

    fn finish(self, certifier: &Certifier<'_>, delays: &Delays) -> Certification {
        let tracks = certifier.tracks;
        let horizon = tracks.horizon(delays.as_slice());
        let at = |(k, ra, rb, va, vb): Key| {
            (
                k,
                VolumeId {
                    robot: ra,
                    volume: va,
                },
                VolumeId {
                    robot: rb,
                    volume: vb,
                },
            )
        };
        let (min_at_samples, min_key) = self.min_at_samples;
        let (mut worst_bound_mm, mut worst) = self
            .worst
            .map_or((f64::INFINITY, None), |(b, k)| (b, Some(at(k))));
        if horizon == 0 {
            // A plan without motion has only its one sample to judge.
            worst_bound_mm = min_at_samples;
            worst = min_key.map(at);
        }
        let max_step_mm = (0..tracks.robots())
            .map(|r| {
                certifier
                    .steps
                    .get(r)
                    .map_or(0.0, |s| s.iter().copied().fold(0.0, f64::max))
            })
            .collect();
        Certification {
            certified_clear: self.clear_at_samples && worst_bound_mm > 0.0,
            clear_at_samples: self.clear_at_samples,
            worst_bound_mm,
            worst,
            min_clearance_at_samples_mm: min_at_samples,
            max_step_mm,
        }
    }
}

/// Every volume pair of different robots at real global time `t`, from continuous poses
/// ([`Motion::pose_at_time`](crate::input::motion::Motion::pose_at_time)) and forward kinematics.
#[must_use]
pub fn pairs_at_time(scenario: &Scenario, delays: &[usize], t: f64) -> Vec<PairDistance> {
    let volumes: Vec<Vec<Volume>> = scenario
        .robots
        .iter()
        .enumerate()
        .map(|(r, robot)| {
            let local = t - to_f64(delays.get(r).copied().unwrap_or(0));
            robot
                .model
                .world_volumes(&robot.world_from_base(), &robot.motion.pose_at_time(local))
        })
        .collect();
    let mut out = Vec::new();
    for (ra, va) in volumes.iter().enumerate() {
        for (rb, vb) in volumes.iter().enumerate().skip(ra + 1) {
            for (i, a) in va.iter().enumerate() {
                for (j, b) in vb.iter().enumerate() {
                    if scenario.ignored(ra, i, rb, j) {
                        continue;
                    }
                    out.push(PairDistance::measure(
                        VolumeId {
                            robot: ra,
                            volume: i,
                        },
                        a,
                        VolumeId {
                            robot: rb,
                            volume: j,
                        },
                        b,
                        scenario.margin_mm,
                    ));
                }
            }
        }
    }
    out
}

/// Checks `n` evenly spaced instants inside each sampling period, `k + i/(n + 1)` for
/// `i = 1..=n`, and returns the first instant with a collision and its worst pair.
///
/// The samples themselves are left to the collision tracks; `n = 0` checks nothing.
#[must_use]
pub fn check_substeps(
    scenario: &Scenario,
    delays: &[usize],
    n: usize,
) -> Option<(f64, PairDistance)> {
    let horizon = scenario_horizon(scenario, delays);
    let parts = to_f64(n + 1);
    (0..horizon).find_map(|k| {
        (1..=n).find_map(|i| {
            let t = to_f64(k) + to_f64(i) / parts;
            pairs_at_time(scenario, delays, t)
                .into_iter()
                .filter(PairDistance::collided)
                .min_by(|p, q| p.clearance_mm().total_cmp(&q.clearance_mm()))
                .map(|p| (t, p))
        })
    })
}

/// The last global sample with motion, from the scenario's motions.
fn scenario_horizon(scenario: &Scenario, delays: &[usize]) -> usize {
    scenario
        .robots
        .iter()
        .enumerate()
        .map(|(r, robot)| robot.motion.duration() + delays.get(r).copied().unwrap_or(0))
        .max()
        .unwrap_or(0)
}

/// The same, from the tracks (they agree when the tracks belong to the scenario).
fn tracks_horizon(tracks: &Tracks, delays: &[usize]) -> usize {
    (0..tracks.robots())
        .map(|r| tracks.duration(r) + delays.get(r).copied().unwrap_or(0))
        .max()
        .unwrap_or(0)
}

/// Every volume pair of different robots at global sample `k`, in a fixed order.
fn sample_pairs(tracks: &Tracks, delays: &[usize], k: usize) -> Vec<PairDistance> {
    let n = tracks.robots();
    let mut out = Vec::new();
    for ra in 0..n {
        for rb in ra + 1..n {
            let sa = tracks.local_sample(ra, delays.get(ra).copied().unwrap_or(0), k);
            let sb = tracks.local_sample(rb, delays.get(rb).copied().unwrap_or(0), k);
            out.extend(tracks.pairs_between(ra, sa, rb, sb));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn midpoint_bound_is_the_crossing_of_the_two_lines() {
        assert!((interval_min_bound(10.0, 6.0, 8.0) - 4.0).abs() < 1e-12);
        assert!((interval_min_bound(3.0, 3.0, 0.0) - 3.0).abs() < 1e-12);
        // Never below min − δ/2.
        assert!(interval_min_bound(10.0, 6.0, 8.0) >= 6.0 - 4.0);
    }

    #[test]
    fn puma_lever_arms_follow_the_dh_table() {
        let Some(Ok(model)) = crate::input::model::builtin::builtin_model("puma560") else {
            return;
        };
        let levers = lever_arms(&model);
        // Capsule on frame 3: joint 3 has |a3| = 20.32, plus the far axis end at 473.
        assert!((levers[0][2] - (20.32 + 473.0)).abs() < 1e-9);
        // Joint 2 adds √(a3² + d3²) = 20.32 to its own |a2| = 431.8.
        assert!((levers[0][1] - (431.8 + 20.32 + 473.0)).abs() < 1e-9);
        assert_eq!(levers[0][3], 0.0);
        // Sphere on frame 5, centre 58 from the wrist: joint 4 turns it at most 58 from its axis.
        assert!((levers[1][3] - 58.0).abs() < 1e-9);
        assert_eq!(levers[1][5], 0.0);
    }
}
