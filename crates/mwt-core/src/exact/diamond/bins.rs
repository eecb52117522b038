//! The angular bins of the diamond search: per pseudo-angle cell, the bins a
//! direction meets and the windows of target bins a witness there kills
//! (with their kill factors), the bins a tree node spans, and the update of
//! the kill distances by a witness.

use super::{ANG_EPS, BINS, BINS_PER_BUCKET, BIN_W, BUCKETS, INV_BIN_W, REL_EPS};
use crate::exact::angle::PseudoCells;
use crate::exact::kd_tree::Node;
use crate::geometry::points::Point;
use std::f64::consts::PI;

/// Bins of the directions a point's partners can have: q lexicographically
/// after p means direction in [-pi/2, pi/2], bins 48..=63 and 0..=16, plus
/// one bin of slack on either side against rounding of the angle: bins
/// 47..=63 and 0..=17, the *target* bins.
pub(super) const TARGET: u64 = !(((1u64 << 29) - 1) << 18);
/// The target bins are numbered t = 0..NT (bin 47 is t = 0, bin 0 is t = 17)
/// in the kill-distance arrays, which have 8 more entries so that a window
/// of 8 bins starting at any target bin fits.
pub(super) const NT: usize = 35;
pub(super) const T0: i64 = 17;
pub(super) const NTP: usize = NT + 8;

/// Index t of target bin `b` (absolute, 0..64) in the kill-distance arrays.
#[inline]
pub(super) fn tix(b: usize) -> usize {
    (b + T0 as usize) % BINS
}

/// Bins past a bin within reach of a witness for its side: a witness for
/// bin b's left side is in bins b..=b + 8, for its right side in b - 8..=b.
pub(super) const SIDE_BINS: u32 = 8;

/// A mask over target indices t as a mask over bins (`tix` inverted: bit
/// t is bin (t - T0) mod BINS).
#[inline]
pub(super) fn bins_of_t(m: u64) -> u64 {
    m.rotate_left((BINS as i64 - T0) as u32)
}

/// What a direction in one pseudo-angle cell ([`PseudoCells`]) means for
/// the bins, computed once from the cell's true angles [lo, hi]:
/// - `mask`: the bins its directions meet (with a 1e-6 margin), `blo`/`bhi`
///   the first and last of them (unwrapped bin numbers, floor(angle / BIN_W));
/// - `t0`, `t1`: the target bins (indices t) holding its directions, the
///   bins of lo and hi (a cell is narrower than a bin), or `NO_BIN`;
/// - the windows of target bins that a witness in the cell kills on its
///   left (`lf`, first index t, and `lsel`, the lane factors) and on its
///   right (`rf`, `rsel`), as in [`add_witness`].
#[derive(Clone, Copy)]
pub(super) struct CellBins {
    pub(super) mask: u64,
    pub(super) blo: i8,
    pub(super) bhi: i8,
    pub(super) t0: u8,
    pub(super) t1: u8,
    pub(super) lf: u8,
    pub(super) lsel: u8,
    pub(super) rf: u8,
    pub(super) rsel: u8,
    /// The [`NearPoints`] bucket of its points: that of bin `blo`.
    pub(super) bucket: u8,
}

pub(super) const NO_BIN: u8 = u8::MAX;

/// The cell tables and the lane factors of the witness windows.
pub(super) struct Bins {
    pub(super) cells: Vec<CellBins>,
    /// `left_lanes[9 j + k][i]` = the squared kill factor of offset j - i
    /// for lanes i < k, infinity for the others (a window of k bins whose
    /// first bin has offset j; offsets fall by one per bin on the left).
    pub(super) left_lanes: Vec<[f64; 8]>,
    /// `right_lanes[9 j + k][i]` = the squared factor of offset j + i, i < k.
    pub(super) right_lanes: Vec<[f64; 8]>,
}

impl Bins {
    pub(super) fn new(theta: f64) -> Self {
        let factor = witness_factors(theta);
        let jmax = factor.len() - 1;
        assert!(jmax <= 8, "base angle too wide for 8-bin windows");
        // Squared factors with a margin for the rounding of squared distances.
        let f2: Vec<f64> = factor
            .iter()
            .map(|f| (f * (1.0 + REL_EPS)).powi(2) * (1.0 + REL_EPS))
            .collect();
        let mut left_lanes = vec![[f64::INFINITY; 8]; 81];
        let mut right_lanes = vec![[f64::INFINITY; 8]; 81];
        for j in 0..9 {
            for k in 0..9 {
                for i in 0..k.min(8) {
                    if j >= i {
                        left_lanes[9 * j + k][i] = f2[(j - i).min(jmax)];
                    }
                    right_lanes[9 * j + k][i] = f2[(j + i).min(jmax)];
                }
            }
        }
        let cells = (0..PseudoCells::CELLS)
            .map(|c| {
                let (lo, hi) = PseudoCells::bounds(c);
                let blo = floor_i((lo - 1e-6) * INV_BIN_W);
                let bhi = floor_i((hi + 1e-6) * INV_BIN_W);
                // The bins of lo and hi. Rounding of the floor at a bin
                // boundary is harmless: a bin's kill distances hold on the
                // bin widened by ANG_EPS (the windows keep that margin).
                let (b0, b1) = (floor_i(lo * INV_BIN_W), floor_i(hi * INV_BIN_W));
                let target = -T0 <= b0 && b1 <= T0 && b1 - b0 <= 1;
                // Left: bins [b BIN_W, (b + 1) BIN_W] with b BIN_W >= hi - theta + eps
                // and (b + 1) BIN_W <= lo - eps; beta_max = hi - b BIN_W.
                let (lf, lsel) = window(
                    ceil_i((hi - theta + ANG_EPS) * INV_BIN_W),
                    floor_i((lo - ANG_EPS) * INV_BIN_W) - 1,
                    |b| floor_i((hi - b as f64 * BIN_W) * INV_BIN_W),
                    true,
                );
                // Right: b BIN_W >= hi + eps and (b + 1) BIN_W <= lo + theta - eps;
                // beta_max = (b + 1) BIN_W - lo.
                let (rf, rsel) = window(
                    ceil_i((hi + ANG_EPS) * INV_BIN_W),
                    floor_i((lo + theta - ANG_EPS) * INV_BIN_W) - 1,
                    |b| floor_i(((b + 1) as f64 * BIN_W - lo) * INV_BIN_W),
                    false,
                );
                CellBins {
                    mask: bin_span(lo, hi),
                    blo: blo as i8,
                    bhi: bhi as i8,
                    t0: if target { (b0 + T0) as u8 } else { NO_BIN },
                    t1: if target { (b1 + T0) as u8 } else { NO_BIN },
                    lf,
                    lsel,
                    rf,
                    rsel,
                    bucket: blo.div_euclid(BINS_PER_BUCKET).rem_euclid(BUCKETS as i64) as u8,
                }
            })
            .collect();
        Bins {
            cells,
            left_lanes,
            right_lanes,
        }
    }

    /// Bins (mask) met by the directions from p into the box of `nd` (all
    /// if p is in the closed box). Seen from a point outside, a box spans
    /// the directions between two of its corners, the clockwise-most and the
    /// counter-clockwise-most, known from the side of the box that p is on
    /// (9 regions): the bins from the first bin of the one's cell to the
    /// last bin of the other's.
    #[inline]
    pub(super) fn node_bins(&self, p: Point, nd: &Node) -> u64 {
        let (left, right) = (p.x < nd.x0, p.x > nd.x1);
        let (below, above) = (p.y < nd.y0, p.y > nd.y1);
        let (cw, ccw) = match (left, right, below, above) {
            (false, false, false, false) => return !0,
            (true, _, true, _) => ((nd.x1, nd.y0), (nd.x0, nd.y1)),
            (false, false, true, _) => ((nd.x1, nd.y0), (nd.x0, nd.y0)),
            (_, true, true, _) => ((nd.x1, nd.y1), (nd.x0, nd.y0)),
            (_, true, false, false) => ((nd.x1, nd.y1), (nd.x1, nd.y0)),
            (_, true, _, true) => ((nd.x0, nd.y1), (nd.x1, nd.y0)),
            (false, false, _, true) => ((nd.x0, nd.y1), (nd.x1, nd.y1)),
            (true, _, _, true) => ((nd.x0, nd.y0), (nd.x1, nd.y1)),
            (true, _, false, false) => ((nd.x0, nd.y0), (nd.x0, nd.y1)),
        };
        let first = self.cells[PseudoCells::cell(cw.1 - p.y, cw.0 - p.x)].blo as i64;
        let mut last = self.cells[PseudoCells::cell(ccw.1 - p.y, ccw.0 - p.x)].bhi as i64;
        if last < first {
            // The span crosses the direction pi.
            last += BINS as i64;
        }
        let count = last - first + 1;
        if count >= BINS as i64 {
            return !0;
        }
        ((1u64 << count) - 1).rotate_left(first.rem_euclid(BINS as i64) as u32)
    }

    /// Record a witness r in cell `cb` at squared distance `d2` from p: on
    /// the left it lies strictly inside the triangle of every pq with
    /// direction alpha, 0 < beta = phi - alpha < theta, once |pq| > d
    /// sin(beta + theta) / sin(theta) (the angle at q is then below theta).
    /// Over a bin, beta < (j + 1) BIN_W for the bin's offset j, and sin is
    /// increasing there (beta + theta < pi/2), so `factor[j]` =
    /// sin((j + 1) BIN_W + theta) / sin(theta) bounds the ratio; squared, as
    /// the distances are. Likewise on the right with beta = alpha - phi. The
    /// windows were computed for every angle of the cell, so they hold for
    /// r's. Eight lanes each side, the unused ones infinite (no branch).
    #[inline]
    pub(super) fn add_witness(
        &self,
        cb: &CellBins,
        d2: f64,
        left: &mut [f64; NTP],
        right: &mut [f64; NTP],
    ) {
        lower_lanes(left, cb.lf, &self.left_lanes[cb.lsel as usize], d2);
        lower_lanes(right, cb.rf, &self.right_lanes[cb.rsel as usize], d2);
    }
}

/// A witness window of bins first..=last (unwrapped), cut to the target
/// bins, as (first index t, lane table index 9 j + count); `offset(b)` is
/// the factor offset the bin needs. The lanes use offsets j - i (left) or
/// j + i (right): j is the smallest (left: largest) start that covers every
/// bin's own offset (rounding could make them uneven), so no lane is below it.
pub(super) fn window(first: i64, last: i64, offset: impl Fn(i64) -> i64, left: bool) -> (u8, u8) {
    let (first, last) = (first.max(-T0), last.min(T0));
    if first > last {
        return (0, 0);
    }
    let count = last - first + 1;
    assert!(count <= 8, "a witness window of {count} bins");
    let j = (first..=last)
        .map(|b| {
            let i = b - first;
            if left {
                offset(b) + i
            } else {
                offset(b) - i
            }
        })
        .fold(if left { 0 } else { i64::MIN }, i64::max)
        .clamp(0, 8);
    ((first + T0) as u8, (9 * j + count) as u8)
}

/// The bins that the direction interval [lo, hi] meets (with a margin), as a mask.
#[inline]
pub(super) fn bin_span(lo: f64, hi: f64) -> u64 {
    let first = floor_i((lo - 1e-6) * INV_BIN_W);
    let last = floor_i((hi + 1e-6) * INV_BIN_W);
    let count = last - first + 1;
    if count >= BINS as i64 {
        return !0;
    }
    ((1u64 << count) - 1).rotate_left(first.rem_euclid(BINS as i64) as u32)
}

/// Floor of a small finite value as an integer (no libm call).
#[inline]
pub(super) fn floor_i(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t - 1
    } else {
        t
    }
}

/// Ceiling of a small finite value as an integer.
#[inline]
pub(super) fn ceil_i(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) < x {
        t + 1
    } else {
        t
    }
}

/// `factor[j]` = sin(min((j + 1) * BIN_W + theta, pi/2)) / sin(theta), with margins.
pub(super) fn witness_factors(theta: f64) -> Vec<f64> {
    let jmax = (theta / BIN_W).ceil() as usize + 1;
    (0..=jmax)
        .map(|j| {
            let a = ((j + 1) as f64 * BIN_W + theta + ANG_EPS).min(PI / 2.0);
            a.sin() / theta.sin() * (1.0 + REL_EPS)
        })
        .collect()
}

/// The 8 lanes of `dist` from `first` lowered to `d2` times their factors
/// (branch-free, so the compiler vectorises it).
#[inline]
pub(super) fn lower_lanes(dist: &mut [f64; NTP], first: u8, factors: &[f64; 8], d2: f64) {
    let lanes: &mut [f64; 8] = (&mut dist[first as usize..first as usize + 8])
        .try_into()
        .unwrap();
    for (lane, f) in lanes.iter_mut().zip(factors) {
        let v = d2 * f;
        *lane = if v < *lane { v } else { *lane };
    }
}
