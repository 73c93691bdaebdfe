//! Throughput probes: loops that do nothing but square roots and divisions, to measure the
//! bound a clearance kernel is held to (`benches/main.rs`, group `throughput`).
//!
//! Each probe keeps four independent accumulators, so it is limited by how many square roots
//! or divisions the CPU can start per cycle, not by the latency of one.

use super::{Isa, LANES, Lanes, Op, dispatch_on};

/// What a probe computes per vector of values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Probe {
    /// One square root per value.
    Sqrt,
    /// One division per value.
    Div,
    /// A map cell's share: four square roots and one division per value.
    Cell,
}

/// Runs `probe` over `values` (32 at a time, four vectors; a tail of fewer is ignored),
/// compiled for `isa`, and returns the sum of the results so that nothing can be optimised
/// away.
#[must_use]
pub fn probe(isa: Isa, probe: Probe, values: &[f64]) -> f64 {
    dispatch_on(isa, Run { probe, values })
}

struct Run<'a> {
    probe: Probe,
    values: &'a [f64],
}

impl Op for Run<'_> {
    type Output = f64;

    #[inline(always)]
    fn run<L: Lanes>(self, l: L) -> f64 {
        let one = l.splat(1.0);
        let two = l.splat(2.0);
        let three = l.splat(3.0);
        let mut acc = [l.splat(0.0); 4];
        let (quads, _) = self.values.as_chunks::<LANES>();
        for group in quads.chunks_exact(4) {
            for (a, &quad) in acc.iter_mut().zip(group) {
                let v = l.load(quad);
                let x = match self.probe {
                    Probe::Sqrt => l.sqrt(v),
                    Probe::Div => l.div(one, v),
                    Probe::Cell => {
                        let roots = l.add(
                            l.add(l.sqrt(v), l.sqrt(l.add(v, one))),
                            l.add(l.sqrt(l.add(v, two)), l.sqrt(l.add(v, three))),
                        );
                        l.add(roots, l.div(one, v))
                    }
                };
                *a = l.add(*a, x);
            }
        }
        let [p, q, r, s] = acc;
        let total = l.add(l.add(p, q), l.add(r, s));
        l.to_array(total).iter().sum()
    }
}
