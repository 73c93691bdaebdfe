//! Robots at given configurations, decided against each other with the map's kernel: eight
//! configuration pairs to a call, one per lane, the volume groups tested before their members
//! ([`Rules::decide`]); the lanes left in the band go to the scalar reference, so every answer
//! equals [`Tracks::cell_collides`].
//!
//! This is the check a sampling planner makes many times over (one arm's candidate pose
//! against another's), and what the bench `robots/pose_pair` times.

use crate::collision::Tracks;
use crate::collision::rules::{Block, Fetch, Rules, Side};
use crate::collision::soa::RobotSoa;
use crate::kernel::simd::{Isa, LANES, Lanes, Op, dispatch_on};

/// Robots `a` and `b` of tracks built by [`Tracks::from_poses`], and their rules.
#[derive(Debug)]
pub struct PosePairs<'a> {
    tracks: &'a Tracks,
    a: usize,
    b: usize,
    rules: Rules,
    isa: Isa,
}

impl<'a> PosePairs<'a> {
    /// The pairs of robot `a`'s configurations with robot `b`'s.
    #[must_use]
    pub fn new(tracks: &'a Tracks, a: usize, b: usize) -> Self {
        Self {
            tracks,
            a,
            b,
            rules: tracks.rules(a, b),
            isa: Isa::best(),
        }
    }

    fn soa(&self) -> Option<(&'a RobotSoa, &'a RobotSoa)> {
        let g = &self.tracks.geometry;
        Some((g.soa.get(self.a)?, g.soa.get(self.b)?))
    }

    /// Configurations `8q..8q + 8` of `a` against the same of `b`: bit `k` is set when pair
    /// `8q + k` collides.
    #[must_use]
    pub fn collide_block(&self, q: usize) -> u32 {
        let Some((sa, sb)) = self.soa() else {
            return 0;
        };
        dispatch_on(
            self.isa,
            Decide {
                pairs: self,
                sa,
                sb,
                fetch: Loads::Block(q),
            },
        )
    }

    /// Whether configuration `i` of `a` collides with configuration `j` of `b` (every lane
    /// reads the one cell).
    #[must_use]
    pub fn collides(&self, i: usize, j: usize) -> bool {
        let Some((sa, sb)) = self.soa() else {
            return false;
        };
        dispatch_on(
            self.isa,
            Decide {
                pairs: self,
                sa,
                sb,
                fetch: Loads::Splat(i, j),
            },
        ) & 1
            != 0
    }
}

/// Which samples the lanes read.
#[derive(Clone, Copy, Debug)]
enum Loads {
    /// Both robots' aligned block `q`.
    Block(usize),
    /// One cell on every lane.
    Splat(usize, usize),
}

struct Decide<'p, 'a> {
    pairs: &'p PosePairs<'a>,
    sa: &'a RobotSoa,
    sb: &'a RobotSoa,
    fetch: Loads,
}

impl Op for Decide<'_, '_> {
    type Output = u32;

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> u32 {
        let Self {
            pairs,
            sa,
            sb,
            fetch,
        } = self;
        let (mut hits, mut unsure, cells): (u32, u32, [(usize, usize); LANES]) = match fetch {
            Loads::Block(q) => {
                let (h, u) = pairs.rules.decide(
                    l,
                    Side {
                        tracks: &sa.volumes,
                        fetch: Block(q),
                    },
                    Side {
                        tracks: &sb.volumes,
                        fetch: Block(q),
                    },
                );
                (
                    h,
                    u,
                    std::array::from_fn(|k| (LANES * q + k, LANES * q + k)),
                )
            }
            Loads::Splat(i, j) => {
                let (h, u) = pairs.rules.decide_at(
                    l,
                    &sa.volumes,
                    Fetch::Splat(i),
                    &sb.volumes,
                    Fetch::Splat(j),
                );
                (h & 1, u & 1, [(i, j); LANES])
            }
        };
        let (na, nb) = (sa.samples, sb.samples);
        while unsure != 0 {
            let lane = unsure.trailing_zeros() as usize;
            unsure &= unsure - 1;
            if let Some(&(i, j)) = cells.get(lane)
                && i < na
                && j < nb
                && pairs.tracks.cell_collides(pairs.a, i, pairs.b, j)
            {
                hits |= 1 << lane;
            }
        }
        // Lanes past either robot's last configuration read padding: never a collision.
        for (lane, &(i, j)) in cells.iter().enumerate() {
            if i >= na || j >= nb {
                hits &= !(1 << lane);
            }
        }
        hits
    }
}
