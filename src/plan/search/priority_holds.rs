//! The prioritized schedule of three or more robots, with holds at via points.
//!
//! As in [`crate::plan::search::priority`], robots are scheduled one after another in a priority
//! order, each against the robots already scheduled, whose timing is then fixed. Here a robot
//! may be held at any of its rest samples (a via point, or its start: a start delay, at most
//! `max_delay` samples, as in the start-delay schedule), not only at its start. Its timing is
//! the earliest-finishing walk through its own samples, one global sample at a time (advance
//! one own sample, or stay at a rest sample), that is clear of every scheduled robot at every
//! global sample, up to the last one's end and beyond; ties go to fewer holds. It is found
//! exactly by a dynamic programme over (global sample, own sample), a row per global sample,
//! the row's free cells read from the scheduled robots' collision maps 64 at a time. After
//! every scheduled robot has finished, nothing moves but the robot being scheduled, and a
//! walk that holds can always advance instead, so no walk needs to end later than the last
//! scheduled end plus its own duration: that bounds the programme.
//!
//! Every priority order is tried (up to [`MAX_EXHAUSTIVE_ROBOTS`] robots) while the
//! programmes' cells stay within [`MAX_SCHEDULE_CELLS`]; past that, only the start-delay
//! schedule's best order (or the index order) is. The best order has the smallest makespan,
//! then the fewest samples held in all, then the fewest holds, then comes first
//! lexicographically. Checked at the samples.

use crate::collision::{MapCache, Tracks};
use crate::input::scenario::Scenario;
use crate::plan::search::holds::{Hold, MAX_HOLD_CELLS, bits_at, rest_mask, via_point_of};
use crate::plan::search::priority::{MAX_EXHAUSTIVE_ROBOTS, Schedule, permutations};

/// The most (global sample × own sample) cells the programmes of all orders tried may take.
pub const MAX_SCHEDULE_CELLS: usize = MAX_HOLD_CELLS;

/// Why a robot could not be scheduled in an order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HoldsBlocked {
    /// The robot (0-based).
    pub robot: usize,
    /// The farthest own sample any clear walk reaches.
    pub reached: usize,
    /// The via point of that sample.
    pub via_point: usize,
    /// The scheduled robots it would collide with on its next step from there.
    pub by: Vec<usize>,
}

/// One priority order's schedule with holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HoldsOrder {
    /// The priority order, highest first.
    pub order: Vec<usize>,
    /// Each robot's own sample at every global sample `0..=makespan` (all robots scheduled);
    /// empty otherwise.
    pub own: Vec<Vec<usize>>,
    /// The global sample at which the last robot finishes.
    pub makespan: Option<usize>,
    /// Every hold, robot by robot in index order, each in time order.
    pub holds: Vec<Hold>,
    /// Why not, when a robot could not be scheduled.
    pub blocked: Option<HoldsBlocked>,
    /// Whether this is the start-delay schedule (its delays as holds at the start), not a
    /// search with holds.
    pub from_start_delays: bool,
}

impl HoldsOrder {
    /// Samples held in all.
    #[must_use]
    pub fn held_samples(&self) -> usize {
        self.holds.iter().map(|h| h.samples).sum()
    }
}

/// The schedule with holds of three or more robots.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct HoldsSchedule {
    /// The best feasible order, when one is.
    pub best: Option<HoldsOrder>,
    /// The first order tried when none is feasible (why it is not), else None.
    pub first_blocked: Option<HoldsOrder>,
    /// Every robot's rest samples.
    pub rest_samples: Vec<Vec<usize>>,
    /// How many orders were tried, and whether that is all of them.
    pub orders_tried: usize,
    /// Whether every order was tried.
    pub exhaustive: bool,
    /// Nothing was searched: even one order's programmes would pass [`MAX_SCHEDULE_CELLS`].
    pub too_large: bool,
}

impl HoldsSchedule {
    /// The makespan with holds.
    #[must_use]
    pub fn makespan(&self) -> Option<usize> {
        self.best.as_ref().and_then(|b| b.makespan)
    }

    /// The holds of robot `r` in the best order.
    pub fn holds_of(&self, r: usize) -> impl Iterator<Item = &Hold> {
        self.best
            .iter()
            .flat_map(|b| b.holds.iter())
            .filter(move |h| h.robot == r)
    }

    /// Robot `r`'s own sample at every global sample `0..=makespan`, in the best order.
    #[must_use]
    pub fn own_samples(&self, r: usize) -> Option<Vec<usize>> {
        self.best.as_ref().and_then(|b| b.own.get(r).cloned())
    }
}

/// The collision bits of every ordered pair, `grids[s * n + r]`: rows `s`, columns `r`, so
/// that one row of it is every own sample of `r` against one sample of `s`.
struct Grids {
    n: usize,
    grids: Vec<Option<Vec<u64>>>,
    durations: Vec<usize>,
}

impl Grids {
    fn new(tracks: &Tracks, maps: &MapCache) -> Self {
        let n = tracks.robots();
        let mut grids = Vec::with_capacity(n * n);
        for s in 0..n {
            for r in 0..n {
                grids.push(
                    (s != r)
                        .then(|| maps.map(tracks, s, r).ok().map(|m| m.collision_bits()))
                        .flatten(),
                );
            }
        }
        Self {
            n,
            grids,
            durations: (0..n).map(|r| tracks.duration(r)).collect(),
        }
    }

    /// Whether robot `r` at own samples `i0..i0 + len` collides with robot `s` at its own
    /// sample `j`: bit `k` for `i0 + k`. A missing map reads as colliding.
    fn row(&self, s: usize, j: usize, r: usize, i0: usize, len: usize) -> u64 {
        let cols = self.durations.get(r).map_or(0, |t| t + 1);
        match self.grids.get(s * self.n + r) {
            Some(Some(g)) => bits_at(g, j * cols + i0, len),
            _ => u64::MAX,
        }
    }
}

/// A cell's backpointers: bit 0, the arriving state came from the held state before it; bit
/// 1, the held state continued a hold (or a rest at the end).
const FROM_HELD: u8 = 1;
const CONTINUED: u8 = 2;

/// Schedules robot `r` against `scheduled` (robot, own samples), holding at `rest` samples
/// (at its start for at most `max_delay`): its own samples at every global sample up to its
/// finish, or why not.
fn walk(
    grids: &Grids,
    r: usize,
    rest: &[bool],
    max_delay: usize,
    scheduled: &[(usize, &[usize])],
) -> Result<Vec<usize>, (usize, Vec<usize>)> {
    let t = grids.durations.get(r).copied().unwrap_or(0);
    let end_of_others = scheduled
        .iter()
        .map(|(_, own)| own.len().saturating_sub(1))
        .max()
        .unwrap_or(0);
    let last_g = end_of_others + t;
    let width = t + 1;
    let at = |own: &[usize], g: usize| own.get(g).or_else(|| own.last()).copied().unwrap_or(0);
    // Free own samples at global sample g, 64 at a time.
    let free_word = |g: usize, i0: usize| -> u64 {
        let len = (width - i0).min(64);
        let mut hit = 0_u64;
        for &(s, own) in scheduled {
            hit |= grids.row(s, at(own, g), r, i0, len);
        }
        !hit & if len >= 64 { u64::MAX } else { (1 << len) - 1 }
    };
    let free_at = |g: usize, i: usize| free_word(g, i - i % 64) >> (i % 64) & 1 != 0;
    // Whether the end is free from global sample g on (nothing moves after `end_of_others`).
    let mut end_free_from = vec![false; last_g + 2];
    end_free_from[last_g + 1] = true;
    for g in (0..=last_g).rev() {
        end_free_from[g] = end_free_from[g + 1] && free_at(g, t);
    }
    const INF: u32 = u32::MAX;
    // `arrived[i]`: fewest holds to be at own sample i having just advanced (or started);
    // `held[i]`: having just stayed.
    let mut arrived = vec![INF; width];
    let mut held = vec![INF; width];
    // The next row's, swapped in after each global sample.
    let (mut next_arrived, mut next_held) = (vec![INF; width], vec![INF; width]);
    let mut picks: Vec<u8> = Vec::with_capacity(width * (last_g + 1));
    let mut farthest = (0_usize, 0_usize);
    if free_at(0, 0) {
        arrived[0] = 0;
    }
    picks.resize(width, 0);
    let mut finish = None;
    for g in 0..=last_g {
        if g > 0 {
            next_arrived.fill(INF);
            next_held.fill(INF);
            let row = picks.len();
            picks.resize(row + width, 0);
            let mut i0 = 0;
            while i0 < width {
                let free = free_word(g, i0);
                let len = (width - i0).min(64);
                for k in 0..len {
                    if free >> k & 1 == 0 {
                        continue;
                    }
                    let i = i0 + k;
                    let mut pick = 0;
                    if i > 0 {
                        let (a, h) = (arrived[i - 1], held[i - 1]);
                        next_arrived[i] = a.min(h);
                        if h < a {
                            pick |= FROM_HELD;
                        }
                    }
                    let may_hold = i == t
                        || (rest.get(i).copied().unwrap_or(false) && (i > 0 || g <= max_delay));
                    if may_hold {
                        let add = u32::from(i < t);
                        let cont = held[i];
                        let new = arrived[i].saturating_add(add);
                        if cont <= new && cont != INF {
                            next_held[i] = cont;
                            pick |= CONTINUED;
                        } else {
                            next_held[i] = new;
                        }
                    }
                    if let Some(p) = picks.get_mut(row + i) {
                        *p = pick;
                    }
                }
                i0 += 64;
            }
            std::mem::swap(&mut arrived, &mut next_arrived);
            std::mem::swap(&mut held, &mut next_held);
        }
        for i in (farthest.1 + 1..width).rev() {
            if arrived[i] != INF || held[i] != INF {
                farthest = (g, i);
                break;
            }
        }
        if (arrived[t] != INF || held[t] != INF) && end_free_from.get(g).copied().unwrap_or(false) {
            finish = Some(g);
            break;
        }
    }
    let Some(g_end) = finish else {
        let (g, i) = farthest;
        let by = scheduled
            .iter()
            .filter(|&&(s, own)| {
                let j = at(own, g + 1);
                let next = (i + 1).min(t);
                grids.row(s, j, r, next, 1) & 1 != 0
            })
            .map(|&(s, _)| s)
            .collect();
        return Err((i, by));
    };
    // Walk the picks back from the end.
    let mut own = vec![0; g_end + 1];
    let (mut i, mut is_held) = (t, held[t] < arrived[t] || arrived[t] == INF);
    for g in (0..=g_end).rev() {
        if let Some(o) = own.get_mut(g) {
            *o = i;
        }
        if g == 0 {
            break;
        }
        let pick = picks.get(g * width + i).copied().unwrap_or(0);
        if is_held {
            is_held = pick & CONTINUED != 0;
        } else {
            is_held = pick & FROM_HELD != 0;
            i = i.saturating_sub(1);
        }
    }
    Ok(own)
}

/// The holds along own samples `own` of robot `r` (stays at a sample before its end).
fn holds_along(r: usize, own: &[usize], t: usize, scenario: &Scenario) -> Vec<Hold> {
    let vias = scenario
        .robots
        .get(r)
        .map(|x| x.motion.via_points())
        .unwrap_or_default();
    let mut out: Vec<Hold> = Vec::new();
    let mut last_held = false;
    for w in own.windows(2) {
        let held = w[0] == w[1] && w[0] < t;
        match out.last_mut() {
            Some(h) if held && last_held => h.samples += 1,
            _ if held => out.push(Hold {
                robot: r,
                via_point: via_point_of(&vias, w[0]),
                after_sample: w[0],
                samples: 1,
            }),
            _ => {}
        }
        last_held = held;
    }
    out
}

/// One order's schedule with holds.
fn schedule_order(
    scenario: &Scenario,
    grids: &Grids,
    masks: &[Vec<bool>],
    order: &[usize],
) -> HoldsOrder {
    let n = grids.n;
    let mut own: Vec<Option<Vec<usize>>> = vec![None; n];
    let mut done: Vec<usize> = Vec::new();
    let mut blocked = None;
    for &r in order {
        let scheduled: Vec<(usize, &[usize])> = done
            .iter()
            .filter_map(|&s| own.get(s).and_then(|o| o.as_deref()).map(|o| (s, o)))
            .collect();
        let mask = masks.get(r).map_or(&[][..], Vec::as_slice);
        match walk(grids, r, mask, scenario.max_delay, &scheduled) {
            Ok(o) => {
                if let Some(slot) = own.get_mut(r) {
                    *slot = Some(o);
                }
                done.push(r);
            }
            Err((reached, by)) => {
                let vias = scenario
                    .robots
                    .get(r)
                    .map(|x| x.motion.via_points())
                    .unwrap_or_default();
                blocked = Some(HoldsBlocked {
                    robot: r,
                    reached,
                    via_point: via_point_of(&vias, reached),
                    by,
                });
                break;
            }
        }
    }
    if blocked.is_some() {
        return HoldsOrder {
            order: order.to_vec(),
            own: Vec::new(),
            makespan: None,
            holds: Vec::new(),
            blocked,
            from_start_delays: false,
        };
    }
    let own: Vec<Vec<usize>> = own.into_iter().map(Option::unwrap_or_default).collect();
    let makespan = own
        .iter()
        .map(|o| o.len().saturating_sub(1))
        .max()
        .unwrap_or(0);
    // Every robot's own samples up to the makespan (a finished robot rests at its end).
    let own: Vec<Vec<usize>> = own
        .into_iter()
        .map(|mut o| {
            let last = o.last().copied().unwrap_or(0);
            o.resize(makespan + 1, last);
            o
        })
        .collect();
    let holds = own
        .iter()
        .enumerate()
        .flat_map(|(r, o)| {
            holds_along(r, o, grids.durations.get(r).copied().unwrap_or(0), scenario)
        })
        .collect();
    HoldsOrder {
        order: order.to_vec(),
        own,
        makespan: Some(makespan),
        holds,
        blocked: None,
        from_start_delays: false,
    }
}

/// The cells one order's programmes take at most.
fn order_cells(durations: &[usize], order: &[usize]) -> usize {
    let mut end = 0_usize;
    let mut cells = 0_usize;
    for &r in order {
        let t = durations.get(r).copied().unwrap_or(0);
        let last_g = end.saturating_add(t);
        cells = cells.saturating_add(last_g.saturating_add(1).saturating_mul(t + 1));
        end = last_g;
    }
    cells
}

/// The schedule with holds of `scenario`'s robots (`tracks` and `maps` its own). The
/// start-delay `schedule`, when given, is one more candidate (its delays are holds at the
/// start, so the answer is never worse than it), and its best order is the one tried when not
/// every order fits.
#[must_use]
pub fn schedule_holds(
    scenario: &Scenario,
    tracks: &Tracks,
    maps: &MapCache,
    schedule: Option<&Schedule>,
) -> HoldsSchedule {
    let preferred = schedule
        .and_then(|s| s.best.as_ref())
        .map(|b| b.order.as_slice());
    let n = tracks.robots();
    let masks: Vec<Vec<bool>> = scenario
        .robots
        .iter()
        .map(|r| rest_mask(&r.motion))
        .collect();
    let rest_samples = scenario
        .robots
        .iter()
        .map(|r| r.motion.rest_samples())
        .collect();
    let durations: Vec<usize> = (0..n).map(|r| tracks.duration(r)).collect();
    let all = if n <= MAX_EXHAUSTIVE_ROBOTS {
        permutations(n)
    } else {
        Vec::new()
    };
    let total = all
        .iter()
        .fold(0_usize, |c, o| c.saturating_add(order_cells(&durations, o)));
    let index: Vec<usize> = (0..n).collect();
    let (orders, exhaustive) = if !all.is_empty() && total <= MAX_SCHEDULE_CELLS {
        (all, true)
    } else {
        let first = preferred.map_or_else(|| index.clone(), <[usize]>::to_vec);
        (vec![first], false)
    };
    let too_large = orders
        .first()
        .is_none_or(|o| order_cells(&durations, o) > MAX_SCHEDULE_CELLS);
    if too_large {
        return HoldsSchedule {
            best: None,
            first_blocked: None,
            rest_samples,
            orders_tried: 0,
            exhaustive: false,
            too_large: true,
        };
    }
    let grids = Grids::new(tracks, maps);
    let mut best: Option<HoldsOrder> = None;
    let mut first_blocked = None;
    let key = |o: &HoldsOrder| (o.makespan, o.held_samples(), o.holds.len());
    let start_delays = schedule.and_then(|sch| from_start_delays(scenario, tracks, sch).best);
    let results = orders
        .iter()
        .map(|order| schedule_order(scenario, &grids, &masks, order))
        .chain(start_delays);
    for result in results {
        if result.makespan.is_none() {
            if first_blocked.is_none() {
                first_blocked = Some(result);
            }
            continue;
        }
        if best.as_ref().is_none_or(|b| key(&result) < key(b)) {
            best = Some(result);
        }
    }
    HoldsSchedule {
        first_blocked: if best.is_some() { None } else { first_blocked },
        best,
        rest_samples,
        orders_tried: orders.len(),
        exhaustive,
        too_large: false,
    }
}

/// Whether no robot of `scenario` rests anywhere but at its start and its end: then the only
/// holds are start delays, and the start-delay schedule at samples is the schedule with holds.
#[must_use]
pub fn without_via_points(scenario: &Scenario) -> bool {
    scenario
        .robots
        .iter()
        .all(|r| r.motion.rest_samples().len() <= 2)
}

/// The schedule with holds of robots without via points, from their start-delay schedule (at
/// samples): each delay is a hold at the start.
#[must_use]
pub fn from_start_delays(
    scenario: &Scenario,
    tracks: &Tracks,
    schedule: &Schedule,
) -> HoldsSchedule {
    let n = tracks.robots();
    let rest_samples = scenario
        .robots
        .iter()
        .map(|r| r.motion.rest_samples())
        .collect();
    let best = schedule.best.as_ref().and_then(|b| {
        let delays = b.full_delays()?;
        let makespan = b.makespan?;
        let own = (0..n)
            .map(|r| {
                let (d, t) = (delays.get(r).copied().unwrap_or(0), tracks.duration(r));
                (0..=makespan).map(|g| g.saturating_sub(d).min(t)).collect()
            })
            .collect();
        let holds = delays
            .iter()
            .enumerate()
            .filter(|&(_, &d)| d > 0)
            .map(|(robot, &d)| Hold {
                robot,
                via_point: 0,
                after_sample: 0,
                samples: d,
            })
            .collect();
        Some(HoldsOrder {
            order: b.order.clone(),
            own,
            makespan: Some(makespan),
            holds,
            blocked: None,
            from_start_delays: true,
        })
    });
    HoldsSchedule {
        first_blocked: None,
        best,
        rest_samples,
        orders_tried: schedule.orders.len(),
        exhaustive: schedule.exhaustive,
        too_large: false,
    }
}
