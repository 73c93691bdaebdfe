//! Building a collision map: a quadtree over blocks of samples, leaves decided by the SIMD kernel.
//!
//! The map of robots `lo < hi` has a row per sample of `lo` and a column per sample of `hi`
//! (the lower robot index comes first so that every decision uses the reference's argument
//! order). The root block pair covers the whole map; a block pair that its bounds
//! ([`crate::collision::bounds`]) cannot decide splits into the four pairs of its halves, down
//! to leaves of 8 × 8 cells, where the kernel decides each cell from squared distances and
//! sends the few cells within `band_mm` of a threshold to the scalar reference. Most of a map
//! is far from any threshold, so most cells are decided a block at a time and never pay for a
//! distance, let alone a square root. The top of the tree is cut into a frontier of independent
//! subtrees that rayon spreads over the cores.

use std::sync::OnceLock;

use wide::f64x4;

use crate::collision::bounds::Hierarchy;
use crate::collision::kernel::{Gather, LANES, Rules, Run, Side, Splat};
use crate::collision::soa::{LEAF, RobotSoa};
use crate::collision::track::TrackData;
use crate::collision_map::cells::TileIndex;
use crate::collision_map::delays::Summary;

/// Maps with fewer cells than this are built on one core: spreading costs more than it saves.
const PARALLEL_CELLS: usize = 1 << 18;

/// Subtrees handed to rayon when building in parallel.
const FRONTIER: usize = 32;

/// What a decided block of cells is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// Every cell is free (decided by the block's bounds).
    Free,
    /// Every cell collides (decided by the block's bounds).
    Collide,
    /// A leaf whose cells were decided one by one: bit `8·r + c` set when cell
    /// `(i0 + r, j0 + c)` collides.
    Leaf(u64),
}

/// A rectangle of cells `i0..i1` × `j0..j1` (internal orientation) and what it is.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Decided {
    /// First row.
    pub i0: usize,
    /// One past the last row.
    pub i1: usize,
    /// First column.
    pub j0: usize,
    /// One past the last column.
    pub j1: usize,
    /// Free, colliding, or a leaf mask.
    pub kind: Kind,
    /// A lower bound on every cell's clearance, mm.
    pub lower: f64,
    /// An upper bound on every cell's clearance, mm.
    pub upper: f64,
}

impl Decided {
    /// Whether cell `(i, j)` (inside the rectangle) collides.
    pub fn collides(&self, i: usize, j: usize) -> bool {
        match self.kind {
            Kind::Free => false,
            Kind::Collide => true,
            Kind::Leaf(mask) => {
                let bit = (i - self.i0) * LEAF + (j - self.j0);
                bit < 64 && mask & (1 << bit) != 0
            }
        }
    }
}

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
}

/// Reused buffers of one worker.
#[derive(Default)]
struct Scratch {
    rho_a: Vec<f64x4>,
    rho_b: Vec<f64x4>,
    stats: MapStats,
}

struct Builder<'a> {
    data: &'a TrackData,
    lo: usize,
    hi: usize,
    sa: &'a RobotSoa,
    sb: &'a RobotSoa,
    ha: &'a Hierarchy,
    hb: &'a Hierarchy,
    rules: Rules,
}

impl MapCore {
    /// Builds the map of robots `lo < hi` from precomputed tracks.
    pub fn build(data: &TrackData, lo: usize, hi: usize) -> Self {
        let rows = data.duration(lo) + 1;
        let cols = data.duration(hi) + 1;
        let (Some(sa), Some(sb), Some(ha), Some(hb)) = (
            data.soa.get(lo),
            data.soa.get(hi),
            data.hierarchy.get(lo),
            data.hierarchy.get(hi),
        ) else {
            return Self::empty(lo, hi, rows, cols);
        };
        let builder = Builder {
            data,
            lo,
            hi,
            sa,
            sb,
            ha,
            hb,
            rules: data.rules(lo, hi),
        };
        let (decided, stats) = builder.run();
        Self::assemble(lo, hi, rows, cols, decided, stats)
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
        }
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
        }
    }

    fn run(&self) -> (Vec<Decided>, MapStats) {
        let mut scratch = Scratch::default();
        let mut out = Vec::new();
        let cells = self.ha.samples * self.hb.samples;
        if cells < PARALLEL_CELLS {
            self.refine(self.root(), &mut scratch, &mut out);
            return (out, scratch.stats);
        }
        // Breadth first down to a frontier of independent subtrees, then one task each.
        let mut frontier = vec![self.root()];
        while frontier.len() < FRONTIER && frontier.iter().any(|n| n.la > 0 || n.lb > 0) {
            let mut next = Vec::new();
            for node in frontier {
                if node.la == 0 && node.lb == 0 {
                    next.push(node);
                } else {
                    self.expand(node, &mut scratch, &mut out, &mut |child| next.push(child));
                }
            }
            frontier = next;
        }
        use rayon::prelude::*;
        let parts: Vec<(Vec<Decided>, MapStats)> = frontier
            .par_iter()
            .map(|&node| {
                let mut scratch = Scratch::default();
                let mut part = Vec::new();
                self.refine(node, &mut scratch, &mut part);
                (part, scratch.stats)
            })
            .collect();
        let mut stats = scratch.stats;
        for (part, s) in parts {
            out.extend(part);
            stats.add(&s);
        }
        (out, stats)
    }

    fn refine(&self, node: Node, scratch: &mut Scratch, out: &mut Vec<Decided>) {
        if node.la == 0 && node.lb == 0 {
            let leaf = self.leaf(node, scratch);
            out.push(leaf);
            return;
        }
        let mut undecided = [node; LANES];
        let mut count = 0;
        self.expand(node, scratch, out, &mut |child| {
            if let Some(slot) = undecided.get_mut(count) {
                *slot = child;
                count += 1;
            }
        });
        for &child in undecided.iter().take(count) {
            self.refine(child, scratch, out);
        }
    }

    /// Bounds the (up to four) children of `node`; decided ones go to `out`, the rest to `more`.
    fn expand(
        &self,
        node: Node,
        scratch: &mut Scratch,
        out: &mut Vec<Decided>,
        more: &mut impl FnMut(Node),
    ) {
        let (ca, na) = self.ha.children(node.la, node.ka);
        let (cb, nb) = self.hb.children(node.lb, node.kb);
        let mut combos = [((0, 0), (0, 0)); LANES];
        let mut count = 0;
        for &a in ca.iter().take(na) {
            for &b in cb.iter().take(nb) {
                if let Some(slot) = combos.get_mut(count) {
                    *slot = (a, b);
                    count += 1;
                }
            }
        }
        for l in count..LANES {
            combos[l] = combos[0];
        }
        let rep_a = combos.map(|((l, k), _)| self.ha.rep(l, k));
        let rep_b = combos.map(|(_, (l, k))| self.hb.rep(l, k));
        scratch.rho_a.clear();
        scratch.rho_a.extend(
            (0..self.sa.volumes.len())
                .map(|v| f64x4::new(combos.map(|((l, k), _)| self.ha.rho(l, k, v)))),
        );
        scratch.rho_b.clear();
        scratch.rho_b.extend(
            (0..self.sb.volumes.len())
                .map(|v| f64x4::new(combos.map(|(_, (l, k))| self.hb.rho(l, k, v)))),
        );
        let bounds = self.rules.bound(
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
        );
        scratch.stats.blocks_bounded += count;
        let lower = bounds.lower.to_array();
        let upper = bounds.upper.to_array();
        for (l, &((la, ka), (lb, kb))) in combos.iter().enumerate().take(count) {
            let child = Node {
                la,
                ka,
                lb,
                kb,
                lower: lower[l].max(node.lower),
                upper: upper[l].min(node.upper),
            };
            let bit = 1 << l;
            let kind = if bounds.free & bit != 0 {
                Kind::Free
            } else if bounds.collide & bit != 0 {
                Kind::Collide
            } else {
                more(child);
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
    }

    /// Decides the cells of a leaf block pair one by one.
    fn leaf(&self, node: Node, scratch: &mut Scratch) -> Decided {
        let (i0, i1) = self.ha.range(0, node.ka);
        let (j0, j1) = self.hb.range(0, node.kb);
        let mut mask = 0_u64;
        for i in i0..i1 {
            let a = Side {
                tracks: &self.sa.volumes,
                fetch: Splat(i),
            };
            for g in 0..LEAF / LANES {
                let jg = j0 + g * LANES;
                if jg >= j1 {
                    break;
                }
                let valid = (1_u32 << (j1 - jg).min(LANES)) - 1;
                let b = Side {
                    tracks: &self.sb.volumes,
                    fetch: Run(jg),
                };
                let (collide, unsure) = self.rules.decide(a, b);
                let mut hits = collide & valid;
                let unsure = unsure & valid;
                for l in 0..LANES {
                    if unsure & (1 << l) != 0 {
                        scratch.stats.by_reference += 1;
                        if self.data.cell_collides(self.lo, i, self.hi, jg + l) {
                            hits |= 1 << l;
                        }
                    }
                }
                mask |= u64::from(hits) << ((i - i0) * LEAF + g * LANES);
            }
        }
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
