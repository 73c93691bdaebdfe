//! Building a collision map: a quadtree over blocks of samples, leaves decided by the SIMD kernel.
//!
//! The map of robots `lo < hi` has a row per sample of `lo` and a column per sample of `hi`
//! (the lower robot index comes first so that every decision uses the reference's argument
//! order). The root block pair covers the whole map; a block pair that its bounds
//! ([`crate::collision::bounds`], [`Rules::bound`]) cannot decide splits into the four pairs of
//! its halves, down to leaves of [`LEAF`] × [`LEAF`] cells, where the kernel
//! ([`Rules::decide`], one call per leaf row) decides each cell from squared distances and
//! sends the few cells within `band_mm` of a threshold to the scalar reference. Most of a map
//! is far from any threshold, so most cells are decided a block at a time and never pay for a
//! distance, let alone a square root.
//!
//! The walk runs inside [`simd::dispatch_on`], compiled for the chosen instruction set: it is
//! a loop over an explicit stack (a recursive function could not be inlined into the
//! dispatched one, and code out of line is compiled for the baseline only), and it bounds the
//! children of two block pairs at once, eight lanes. The top of the tree is cut into a
//! frontier of independent subtrees that rayon spreads over the cores, each dispatched again
//! on its worker.
//!
//! Each block pair carries an *active set* ([`Stack`]): the volume pairs not yet found
//! certainly free on all its cells. A pair that a block pair's bounds find free is free on
//! every cell below it, so neither the bounds ([`Rules::bound_active`]) nor the leaves
//! ([`Rules::decide_listed`]) below compute it again: of two Pandas' 121 pairs, a handful near
//! the contact stay active. What that changes and what it does not:
//! - every cell's decision is the same: a skipped pair is free on the cell, so it can neither
//!   make the cell collide nor leave it unsure, and the cells the kernel leaves unsure still go
//!   to the reference, which measures every pair;
//! - the clearances the map reports ([`super::CollisionMap::clearance`], the grids, a path's
//!   minimum and its pair) are measured on demand over every pair, never from the build;
//! - the bounds each decided block keeps ([`super::CollisionMap::clearance_bounds`]) are still
//!   true bounds, with the right sign for blocks decided whole, but not the numbers a walk
//!   over every pair would give: below a skipped pair the lower bound takes the least lower
//!   bound of the pairs found free above (a node's `floor`) in place of that pair's own.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::collision::Tracks;
use crate::collision::bounds::Hierarchy;
use crate::collision::map::decided::{Decided, Kind};
use crate::collision::map::summary::Summary;
use crate::collision::map::tiles::TileIndex;
use crate::collision::rules::{Block, Gather, Rules, Side, Splat};
use crate::collision::soa::{LEAF, RobotSoa};
use crate::kernel::simd::{self, Isa, LANES, Lanes, Op};

/// Maps with fewer cells than this are built on one core: spreading costs more than it saves.
const PARALLEL_CELLS: usize = 1 << 18;

/// Subtrees handed to rayon when building in parallel.
const FRONTIER: usize = 32;

/// Counts that say where the work went.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MapStats {
    /// Cells in the map.
    pub cells: usize,
    /// Cells decided a block at a time, as free.
    pub free_by_bounds: usize,
    /// Cells decided a block at a time, as colliding.
    pub colliding_by_bounds: usize,
    /// Cells the SIMD kernel decided one by one.
    pub by_kernel: usize,
    /// Cells within the band that the scalar f64 reference decided.
    pub by_reference: usize,
    /// Block pairs whose bounds were computed.
    pub blocks_bounded: usize,
}

impl MapStats {
    fn add(&mut self, other: &Self) {
        self.free_by_bounds += other.free_by_bounds;
        self.colliding_by_bounds += other.colliding_by_bounds;
        self.by_kernel += other.by_kernel;
        self.by_reference += other.by_reference;
        self.blocks_bounded += other.blocks_bounded;
    }
}

/// The computed map of robots `lo < hi`, in internal orientation (rows = `lo`).
pub(crate) struct MapCore {
    /// Row robot.
    pub lo: usize,
    /// Column robot.
    pub hi: usize,
    /// Rows: `lo`'s samples, `T_lo + 1`.
    pub rows: usize,
    /// Columns: `hi`'s samples, `T_hi + 1`.
    pub cols: usize,
    /// The decided rectangles; they tile the map exactly once.
    pub decided: Vec<Decided>,
    /// Per-diagonal and edge summaries: every delay's answer in O(1).
    pub summary: Summary,
    /// Where the work went.
    pub stats: MapStats,
    /// Which rectangle holds each 8 × 8 tile, built on first cell query.
    pub tiles: OnceLock<TileIndex>,
    /// Whether every cell was decided: false when the build ran out of budget.
    complete: bool,
}

impl std::fmt::Debug for MapCore {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MapCore")
            .field("lo", &self.lo)
            .field("hi", &self.hi)
            .field("rows", &self.rows)
            .field("cols", &self.cols)
            .field("decided", &self.decided.len())
            .field("stats", &self.stats)
            .finish_non_exhaustive()
    }
}

/// A block pair to decide: block `ka` at level `la` of the row robot, `kb` at `lb` of the
/// column robot.
#[derive(Clone, Copy, Debug)]
struct Node {
    la: usize,
    ka: usize,
    lb: usize,
    kb: usize,
    lower: f64,
    upper: f64,
    /// A lower bound on the clearance of the volume pairs an enclosing block pair found
    /// certainly free (those not in this node's active set), mm.
    floor: f64,
}

impl Node {
    fn is_leaf(&self) -> bool {
        self.la == 0 && self.lb == 0
    }
}

/// Reused buffers of one worker.
#[derive(Default)]
struct Scratch {
    rho_a: Vec<[f64; LANES]>,
    rho_b: Vec<[f64; LANES]>,
    /// Per volume pair, the lanes where it is active ([`Rules::bound_active`]).
    lanes: Vec<u32>,
    /// The active sets of the block pairs just popped, one after the other.
    parents: Vec<u64>,
    /// The active sets of the children [`Builder::expand`] returns, one after the other.
    kids: Vec<u64>,
    /// A leaf's active pairs, as indices.
    listed: Vec<usize>,
    stats: MapStats,
}

/// Stacks of block pairs, each with its *active set*: a bit per volume pair, set while the
/// pair is not known to be certainly free on every cell of the block pair. A pair that an
/// enclosing block pair's bounds found free is free on every cell beneath it, so neither the
/// bounds nor the leaves below compute it again: the pairs of two robots with many volumes
/// (121 for two Pandas) fall to a handful near the contact.
struct Stack {
    /// `u64` words per active set.
    words: usize,
    nodes: Vec<Node>,
    /// `sets[k * words..(k + 1) * words]` is `nodes[k]`'s active set.
    sets: Vec<u64>,
}

impl Stack {
    fn new(words: usize) -> Self {
        Self {
            words,
            nodes: Vec::new(),
            sets: Vec::new(),
        }
    }

    fn push(&mut self, node: Node, set: &[u64]) {
        self.nodes.push(node);
        let words = self.words;
        self.sets
            .extend((0..words).map(|w| set.get(w).copied().unwrap_or(0)));
    }

    /// Pops the top node and appends its active set to `into`.
    fn pop_into(&mut self, into: &mut Vec<u64>) -> Option<Node> {
        let node = self.nodes.pop()?;
        let from = self.nodes.len() * self.words;
        into.extend(self.sets.drain(from..));
        Some(node)
    }

    fn last(&self) -> Option<&Node> {
        self.nodes.last()
    }
}

/// The active set with every one of `pairs` volume pairs set, in `words` words.
fn all_pairs(pairs: usize, words: usize) -> Vec<u64> {
    (0..words)
        .map(|w| {
            let left = pairs.saturating_sub(64 * w);
            if left >= 64 {
                u64::MAX
            } else {
                (1_u64 << left) - 1
            }
        })
        .collect()
}

/// Calls `f` with the index of every set bit of `set`, in order.
#[inline(always)]
fn each_bit(set: &[u64], mut f: impl FnMut(usize)) {
    for (w, &word) in set.iter().enumerate() {
        let mut bits = word;
        while bits != 0 {
            f(64 * w + bits.trailing_zeros() as usize);
            bits &= bits - 1;
        }
    }
}

/// How many cells may still be decided one by one: shared by every map of one cache, and by
/// the rayon workers of one build.
#[derive(Debug)]
pub(crate) struct Budget {
    left: AtomicU64,
    exceeded: AtomicBool,
}

impl Budget {
    /// A budget of `cells`.
    pub fn new(cells: u64) -> Self {
        Self {
            left: AtomicU64::new(cells),
            exceeded: AtomicBool::new(false),
        }
    }

    /// Takes `cells` from the budget; false (and the budget marked exceeded) when too few are
    /// left.
    fn take(&self, cells: u64) -> bool {
        let ok = self
            .left
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |left| {
                left.checked_sub(cells)
            })
            .is_ok();
        if !ok {
            self.exceeded.store(true, Ordering::Relaxed);
        }
        ok
    }

    /// Whether some build ran out.
    pub fn exceeded(&self) -> bool {
        self.exceeded.load(Ordering::Relaxed)
    }
}

impl Default for Budget {
    fn default() -> Self {
        Self::new(crate::input::limits::MAX_KERNEL_CELLS)
    }
}

struct Builder<'a> {
    budget: &'a Budget,
    data: &'a Tracks,
    lo: usize,
    hi: usize,
    sa: &'a RobotSoa,
    sb: &'a RobotSoa,
    ha: &'a Hierarchy,
    hb: &'a Hierarchy,
    rules: Rules,
}

impl MapCore {
    /// Builds the map of robots `lo < hi` from precomputed tracks, on the best instruction set
    /// this CPU has, within a budget of its own.
    pub fn build(data: &Tracks, lo: usize, hi: usize) -> Self {
        Self::build_within(&Budget::default(), data, lo, hi)
    }

    /// [`Self::build`] within `budget`: a map that runs out of it is not complete
    /// ([`Self::complete`]) and calls no delay free.
    pub fn build_within(budget: &Budget, data: &Tracks, lo: usize, hi: usize) -> Self {
        Self::build_on_within(Isa::best(), budget, data, lo, hi)
    }

    /// [`Self::build`] compiled for `isa` (the baseline when this CPU lacks it). Every
    /// instruction set decides every cell as the reference does, so the maps are equal.
    #[cfg(test)]
    pub fn build_on(isa: Isa, data: &Tracks, lo: usize, hi: usize) -> Self {
        Self::build_on_within(isa, &Budget::default(), data, lo, hi)
    }

    /// [`Self::build_on`] within `budget`.
    pub fn build_on_within(isa: Isa, budget: &Budget, data: &Tracks, lo: usize, hi: usize) -> Self {
        let rows = data.duration(lo) + 1;
        let cols = data.duration(hi) + 1;
        let (Some(sa), Some(sb), Some(ha), Some(hb)) = (
            data.geometry.soa.get(lo),
            data.geometry.soa.get(hi),
            data.geometry.hierarchy.get(lo),
            data.geometry.hierarchy.get(hi),
        ) else {
            return Self::empty(lo, hi, rows, cols);
        };
        let builder = Builder {
            budget,
            data,
            lo,
            hi,
            sa,
            sb,
            ha,
            hb,
            rules: data.rules(lo, hi),
        };
        let (decided, stats) = builder.run(isa);
        if budget.exceeded() {
            return Self::unfinished(lo, hi, rows, cols, stats);
        }
        Self::assemble(lo, hi, rows, cols, decided, stats)
    }

    /// A map whose build ran out of budget: every cell counted as colliding, so that it calls
    /// nothing free; the analysis that asked for it refuses the scenario.
    fn unfinished(lo: usize, hi: usize, rows: usize, cols: usize, stats: MapStats) -> Self {
        let decided = vec![Decided {
            i0: 0,
            i1: rows,
            j0: 0,
            j1: cols,
            kind: Kind::Collide,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
        }];
        let mut core = Self::assemble(lo, hi, rows, cols, decided, stats);
        core.complete = false;
        core
    }

    /// Whether every cell was decided (the build did not run out of budget).
    pub fn complete(&self) -> bool {
        self.complete
    }

    fn empty(lo: usize, hi: usize, rows: usize, cols: usize) -> Self {
        let decided = vec![Decided {
            i0: 0,
            i1: rows,
            j0: 0,
            j1: cols,
            kind: Kind::Free,
            lower: f64::INFINITY,
            upper: f64::INFINITY,
        }];
        Self::assemble(lo, hi, rows, cols, decided, MapStats::default())
    }

    /// The map from its decided rectangles: the summaries, and the cell count in the stats.
    fn assemble(
        lo: usize,
        hi: usize,
        rows: usize,
        cols: usize,
        decided: Vec<Decided>,
        mut stats: MapStats,
    ) -> Self {
        stats.cells = rows * cols;
        let summary = Summary::new(&decided, rows, cols);
        Self {
            lo,
            hi,
            rows,
            cols,
            decided,
            summary,
            stats,
            tiles: OnceLock::new(),
            complete: true,
        }
    }
}

/// One subtree, decided on one worker.
struct Subtree<'a> {
    builder: &'a Builder<'a>,
    node: Node,
    /// The root's active set.
    set: &'a [u64],
}

impl Op for Subtree<'_> {
    type Output = (Vec<Decided>, MapStats);

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> Self::Output {
        let mut scratch = Scratch::default();
        let mut out = Vec::new();
        self.builder
            .refine(l, self.node, self.set, &mut scratch, &mut out);
        (out, scratch.stats)
    }
}

/// The top of the tree, breadth first, down to a frontier of independent subtrees.
struct Frontier<'a> {
    builder: &'a Builder<'a>,
}

impl Op for Frontier<'_> {
    /// The subtrees, their active sets one after the other, what was decided above them.
    type Output = (Vec<Node>, Vec<u64>, Vec<Decided>, MapStats);

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> Self::Output {
        let b = self.builder;
        let words = b.words();
        let mut scratch = Scratch::default();
        let mut out = Vec::new();
        let mut frontier = vec![b.root()];
        let mut sets = b.root_set();
        while frontier.len() < FRONTIER && frontier.iter().any(|n| !n.is_leaf()) {
            let mut next = Vec::new();
            let mut next_sets = Vec::new();
            for (k, node) in frontier.into_iter().enumerate() {
                let set = sets.get(k * words..(k + 1) * words).unwrap_or(&[]);
                if node.is_leaf() {
                    next.push(node);
                    next_sets.extend_from_slice(set);
                } else {
                    scratch.parents.clear();
                    scratch.parents.extend_from_slice(set);
                    let (kids, count) = b.expand(l, &[node], &mut scratch, &mut out);
                    next.extend(kids.iter().take(count));
                    next_sets.extend(scratch.kids.iter().take(count * words));
                }
            }
            frontier = next;
            sets = next_sets;
        }
        (frontier, sets, out, scratch.stats)
    }
}

impl Builder<'_> {
    fn root(&self) -> Node {
        Node {
            la: self.ha.top(),
            ka: 0,
            lb: self.hb.top(),
            kb: 0,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            floor: f64::INFINITY,
        }
    }

    /// Words per active set.
    fn words(&self) -> usize {
        self.rules.pairs.len().div_ceil(64)
    }

    /// The root's active set: every volume pair.
    fn root_set(&self) -> Vec<u64> {
        all_pairs(self.rules.pairs.len(), self.words())
    }

    fn run(&self, isa: Isa) -> (Vec<Decided>, MapStats) {
        let cells = self.ha.samples * self.hb.samples;
        if cells < PARALLEL_CELLS {
            return simd::dispatch_on(
                isa,
                Subtree {
                    builder: self,
                    node: self.root(),
                    set: &self.root_set(),
                },
            );
        }
        let (frontier, sets, mut out, mut stats) =
            simd::dispatch_on(isa, Frontier { builder: self });
        let words = self.words();
        // Each subtree is dispatched again on its worker: the closure rayon runs is compiled
        // out of line, for the baseline.
        use rayon::prelude::*;
        let parts: Vec<(Vec<Decided>, MapStats)> = frontier
            .par_iter()
            .enumerate()
            .map(|(k, &node)| {
                simd::dispatch_on(
                    isa,
                    Subtree {
                        builder: self,
                        node,
                        set: sets.get(k * words..(k + 1) * words).unwrap_or(&[]),
                    },
                )
            })
            .collect();
        for (part, s) in parts {
            out.extend(part);
            stats.add(&s);
        }
        (out, stats)
    }

    /// Decides every cell under `root` (whose active set is `set`), depth first: a loop over
    /// an explicit stack, so that the whole walk is inlined into the dispatched function.
    #[inline(always)]
    fn refine<L: Lanes>(
        &self,
        l: L,
        root: Node,
        set: &[u64],
        scratch: &mut Scratch,
        out: &mut Vec<Decided>,
    ) {
        let words = self.words();
        let mut stack = Stack::new(words);
        stack.push(root, set);
        let mut parents = std::mem::take(&mut scratch.parents);
        loop {
            parents.clear();
            let Some(node) = stack.pop_into(&mut parents) else {
                break;
            };
            if node.is_leaf() {
                // A leaf is at most LEAF × LEAF cells decided one by one.
                if !self.budget.take((LEAF * LEAF) as u64) {
                    break;
                }
                let leaf = self.leaf(l, node, &parents, scratch);
                out.push(leaf);
                continue;
            }
            // Two block pairs' children (up to four each) fill the eight lanes of one bound.
            let second = match stack.last() {
                Some(next) if !next.is_leaf() => stack.pop_into(&mut parents),
                _ => None,
            };
            std::mem::swap(&mut scratch.parents, &mut parents);
            let (kids, count) = match second {
                Some(next) => self.expand(l, &[node, next], scratch, out),
                None => self.expand(l, &[node], scratch, out),
            };
            std::mem::swap(&mut scratch.parents, &mut parents);
            // Reversed, so that the first child is refined first.
            for (k, kid) in kids.iter().enumerate().take(count).rev() {
                stack.push(*kid, scratch.kids.get(k * words..).unwrap_or(&[]));
            }
        }
        scratch.parents = parents;
    }

    /// Bounds the children (up to four each) of one or two block pairs in one call, over the
    /// pairs active in their parents (the parents' active sets one after the other in
    /// `scratch.parents`); decided ones go to `out`, the rest are returned, in order, with
    /// their active sets one after the other in `scratch.kids`.
    #[inline(always)]
    fn expand<L: Lanes>(
        &self,
        l: L,
        parents: &[Node],
        scratch: &mut Scratch,
        out: &mut Vec<Decided>,
    ) -> ([Node; LANES], usize) {
        let words = self.words();
        let mut combos = [(0, (0, 0), (0, 0)); LANES];
        let mut count = 0;
        let mut lanes_of = [0_u32; 2];
        for (p, node) in parents.iter().enumerate() {
            let (ca, na) = self.ha.children(node.la, node.ka);
            let (cb, nb) = self.hb.children(node.lb, node.kb);
            for &a in ca.iter().take(na) {
                for &b in cb.iter().take(nb) {
                    if let Some(slot) = combos.get_mut(count) {
                        *slot = (p, a, b);
                        if let Some(m) = lanes_of.get_mut(p) {
                            *m |= 1 << count;
                        }
                        count += 1;
                    }
                }
            }
        }
        // Each pair is active on the lanes of the parents it is active in.
        scratch.lanes.clear();
        scratch.lanes.resize(self.rules.pairs.len(), 0);
        for (p, &m) in lanes_of.iter().enumerate().take(parents.len()) {
            let set = scratch
                .parents
                .get(p * words..(p + 1) * words)
                .unwrap_or(&[]);
            let lanes = &mut scratch.lanes;
            each_bit(set, |i| {
                if let Some(x) = lanes.get_mut(i) {
                    *x |= m;
                }
            });
        }
        // Unused lanes repeat the first block pair (their answers are ignored).
        let mut rep_a = [0; LANES];
        let mut rep_b = [0; LANES];
        for (k, &(_, (la, ka), (lb, kb))) in combos.iter().enumerate() {
            let (ia, ib) = if k < count {
                (self.ha.rep(la, ka), self.hb.rep(lb, kb))
            } else {
                (rep_a[0], rep_b[0])
            };
            rep_a[k] = ia;
            rep_b[k] = ib;
        }
        let used = |k: usize| if k < count { k } else { 0 };
        fill_rho(&mut scratch.rho_a, self.sa.volumes.len(), |v, k| {
            let (_, (la, ka), _) = combos[used(k)];
            self.ha.rho(la, ka, v)
        });
        fill_rho(&mut scratch.rho_b, self.sb.volumes.len(), |v, k| {
            let (_, _, (lb, kb)) = combos[used(k)];
            self.hb.rho(lb, kb, v)
        });
        let bounds = self.rules.bound_active(
            l,
            Side {
                tracks: &self.sa.volumes,
                fetch: Gather(rep_a),
            },
            &scratch.rho_a,
            Side {
                tracks: &self.sb.volumes,
                fetch: Gather(rep_b),
            },
            &scratch.rho_b,
            &mut scratch.lanes,
        );
        scratch.stats.blocks_bounded += count;
        let mut more = [self.root(); LANES];
        let mut undecided = 0;
        scratch.kids.clear();
        for (k, &(p, (la, ka), (lb, kb))) in combos.iter().enumerate().take(count) {
            let Some(parent) = parents.get(p) else {
                continue;
            };
            // The pairs skipped here (found free above) have clearance at least the parent's
            // floor; the rest at least this lane's lower bound.
            let child = Node {
                la,
                ka,
                lb,
                kb,
                lower: bounds.lower[k].min(parent.floor).max(parent.lower),
                upper: bounds.upper[k].min(parent.upper),
                floor: bounds.floor[k].min(parent.floor),
            };
            let bit = 1 << k;
            let kind = if bounds.free & bit != 0 {
                Kind::Free
            } else if bounds.collide & bit != 0 {
                Kind::Collide
            } else {
                if let Some(slot) = more.get_mut(undecided) {
                    *slot = child;
                    undecided += 1;
                    let from = scratch.kids.len();
                    scratch.kids.resize(from + words, 0);
                    if let Some(set) = scratch.kids.get_mut(from..) {
                        for (i, &lanes) in scratch.lanes.iter().enumerate() {
                            if lanes & bit != 0
                                && let Some(w) = set.get_mut(i / 64)
                            {
                                *w |= 1 << (i % 64);
                            }
                        }
                    }
                }
                continue;
            };
            let (i0, i1) = self.ha.range(la, ka);
            let (j0, j1) = self.hb.range(lb, kb);
            let cells = (i1 - i0) * (j1 - j0);
            if kind == Kind::Free {
                scratch.stats.free_by_bounds += cells;
            } else {
                scratch.stats.colliding_by_bounds += cells;
            }
            out.push(Decided {
                i0,
                i1,
                j0,
                j1,
                kind,
                lower: child.lower,
                upper: child.upper,
            });
        }
        (more, undecided)
    }

    /// Decides the cells of a leaf block pair one by one over its active pairs (`set`): one
    /// kernel call per row, the row's sample broadcast against the column block (one aligned
    /// block of [`LANES`] samples).
    #[inline(always)]
    fn leaf<L: Lanes>(&self, l: L, node: Node, set: &[u64], scratch: &mut Scratch) -> Decided {
        let (i0, i1) = self.ha.range(0, node.ka);
        let (j0, j1) = self.hb.range(0, node.kb);
        let valid = (1_u32 << (j1 - j0).min(LANES)) - 1;
        let b = Side {
            tracks: &self.sb.volumes,
            fetch: Block(node.kb),
        };
        let mut listed = std::mem::take(&mut scratch.listed);
        listed.clear();
        each_bit(set, |i| listed.push(i));
        let mut mask = 0_u64;
        for i in i0..i1 {
            let a = Side {
                tracks: &self.sa.volumes,
                fetch: Splat(i),
            };
            let (collide, unsure) = self.rules.decide_listed(l, a, b, &listed);
            let mut hits = collide & valid;
            let mut unsure = unsure & valid;
            while unsure != 0 {
                let lane = unsure.trailing_zeros() as usize;
                unsure &= unsure - 1;
                scratch.stats.by_reference += 1;
                if self.data.cell_collides(self.lo, i, self.hi, j0 + lane) {
                    hits |= 1 << lane;
                }
            }
            mask |= u64::from(hits) << ((i - i0) * LEAF);
        }
        scratch.listed = listed;
        scratch.stats.by_kernel += (i1 - i0) * (j1 - j0);
        Decided {
            i0,
            i1,
            j0,
            j1,
            kind: Kind::Leaf(mask),
            lower: node.lower,
            upper: node.upper,
        }
    }
}

/// `rho[v][k] = at(v, k)` for every volume `v` and lane `k`.
#[inline(always)]
fn fill_rho(rho: &mut Vec<[f64; LANES]>, volumes: usize, at: impl Fn(usize, usize) -> f64) {
    rho.clear();
    for v in 0..volumes {
        let mut lanes = [0.0; LANES];
        for (k, x) in lanes.iter_mut().enumerate() {
            *x = at(v, k);
        }
        rho.push(lanes);
    }
}
