//! The explicit test over the points a search has seen, in direction
//! buckets sorted by distance (see [`NearPoints::test`] for why they hold
//! every point that can decide a pair).

use super::pair_test::{on_open_segment, Known, PairTest};
use super::{BINS_PER_BUCKET, BUCKETS};
use crate::geometry::points::Point;

/// Relative margin on squared distances for the explicit test over the
/// points seen (far above their rounding, 1e-16).
pub(super) const NEAR_EPS: f64 = 1e-9;

/// The points seen by a search in 16 direction buckets, each sorted by
/// squared distance from p. A point goes to the bucket of bin `blo` of its
/// pseudo-angle cell; its angle is in [blo, blo + 2) bin widths, so in
/// [b - 0.5, b + 1) bucket widths past the start of its bucket b... more
/// precisely: b = floor(blo / 4) with blo in (angle / BIN_W - 2, angle /
/// BIN_W], so angle / bucket width - 0.5 < b + 1 and b <= angle / bucket width.
/// Most points in the buckets of one explicit test over the points seen
/// (uniform points: 20-35).
pub(super) const CROWDED: usize = 64;

/// What [`NearPoints::test`] found.
pub(super) enum Near {
    Killed,
    Found(Known),
    Crowded,
}

pub(super) struct NearPoints {
    pub(super) buckets: [Vec<NearPoint>; BUCKETS],
    /// The buckets sorted by distance so far (sorted when first needed).
    pub(super) sorted: u32,
}

#[derive(Clone, Copy)]
pub(super) struct NearPoint {
    /// Squared distance from p.
    pub(super) r2: f64,
    pub(super) x: f64,
    pub(super) y: f64,
    /// Tree index.
    pub(super) idx: u32,
    /// Pseudo-angle cell of its direction from p.
    pub(super) cell: u16,
}

impl Default for NearPoints {
    fn default() -> Self {
        NearPoints {
            buckets: std::array::from_fn(|_| Vec::new()),
            sorted: 0,
        }
    }
}

impl NearPoints {
    pub(super) fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.sorted = 0;
    }

    #[inline]
    pub(super) fn push(&mut self, bucket: u8, r: NearPoint) {
        self.buckets[bucket as usize].push(r);
    }

    /// Every point seen (in no particular order).
    pub(super) fn iter(&self) -> impl Iterator<Item = &NearPoint> {
        self.buckets.iter().flatten()
    }

    /// The explicit test of pq (q at squared distance `q2`, its direction in
    /// bins `bins` = (first, last), unwrapped) over these points: `Killed`
    /// if a point lies on the open segment pq or both triangles hold a
    /// point clearly inside (a side in `known` counts as holding one), else
    /// the sides found holding one; `Crowded` (nothing tested) if its
    /// buckets hold more than [`CROWDED`] points (dense clusters: the scan
    /// of the tree nodes meeting the triangles costs less there). The decisions are those of
    /// [`survives_in_box`], point by point, over every point seen that can
    /// lie in a triangle still open: every point of pq's triangles (and of
    /// the open segment) is closer to p than q (no point of a triangle is
    /// farther from p than its farthest corner, q; the apex is at |pq| /
    /// (2 cos theta) < |pq|), and its angle phi is within theta of pq's,
    /// alpha. In bucket widths (w), alpha is in [B0, B1 + 1) for the
    /// buckets B0, B1 of q's bins, and theta < 1.75 w. Left: alpha < phi <
    /// alpha + theta, so a point's bucket b >= floor(phi / w - 0.5) >= B0 - 1
    /// and b <= floor(phi / w) <= B1 + 2. Right: alpha - theta < phi < alpha,
    /// so b >= floor(B0 - 1.75 - 0.5) = B0 - 3 and b <= B1. The segment
    /// (phi = alpha) is in both windows.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn test(
        &mut self,
        p: Point,
        q_idx: u32,
        q: Point,
        q2: f64,
        bins: (i64, i64),
        tan_t: f64,
        known: Known,
    ) -> Near {
        let (first, last) = bucket_window(bins, known);
        let bucket = |b: i64| b.rem_euclid(BUCKETS as i64) as usize;
        let crowd: usize = (first..=last).map(|b| self.buckets[bucket(b)].len()).sum();
        if crowd > CROWDED {
            return Near::Crowded;
        }
        let pt = PairTest::new(p, q, tan_t);
        let lim = q2 * (1.0 + NEAR_EPS);
        let mut found = known;
        for b in first..=last {
            let b = bucket(b);
            if self.sorted >> b & 1 == 0 {
                self.buckets[b].sort_unstable_by_key(|r| r.r2.to_bits());
                self.sorted |= 1 << b;
            }
            for r in &self.buckets[b] {
                if r.r2 > lim {
                    break;
                }
                if r.idx == q_idx {
                    continue;
                }
                let rp = Point::new(r.x, r.y);
                if on_open_segment(p, q, rp) {
                    return Near::Killed;
                }
                let (in_left, in_right) = pt.sides(rp);
                found.left |= in_left;
                found.right |= in_right;
                if found.left && found.right {
                    return Near::Killed;
                }
            }
        }
        Near::Found(found)
    }
}

/// The buckets (unwrapped, first..=last) that can hold a point of the
/// triangles of pq not in `known`, for q in bins `bins` (see
/// [`NearPoints::test`]).
#[inline]
pub(super) fn bucket_window(bins: (i64, i64), known: Known) -> (i64, i64) {
    let (b0, b1) = (
        bins.0.div_euclid(BINS_PER_BUCKET),
        bins.1.div_euclid(BINS_PER_BUCKET),
    );
    let first = if known.right { b0 - 1 } else { b0 - 3 };
    let last = if known.left { b1 } else { b1 + 2 };
    (first, last)
}
