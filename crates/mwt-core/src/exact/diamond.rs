//! The diamond test: a necessary condition for an edge of the Euclidean MWT.
//!
//! Das & Joseph (1989) showed that if both isosceles triangles with base pq
//! and base angle pi/8 contain points, pq is in no minimum weight
//! triangulation; Drysdale, McElfresh & Snoeyink (2001) raised the base angle
//! to pi/4.6 (about 39.13 degrees). An edge pq survives if at least one of its
//! two triangles is empty. The test is for the Euclidean weight only.
//!
//! Implementation (linear work on uniform points, in parallel over the
//! points): for each point p a nearest-first search over a 2-d tree
//! ([`KdTree`]; Haas 2018 searches a quadtree the same way). Every point r
//! seen is a *witness*: in polar coordinates (d, phi) around p it lies
//! strictly inside the left triangle of every edge pq whose direction alpha
//! satisfies 0 < phi - alpha < theta and whose length exceeds
//! d / sin(theta) (the angle at q is below theta once
//! |pq| > d sin(beta + theta) / sin(theta), beta = phi - alpha), and likewise
//! on the right for 0 < alpha - phi < theta. Directions are cut into angular
//! bins; a bin is *dead* beyond the larger of its left and right witness
//! distances. The search stops once every bin that can hold a partner q
//! (q after p in (x, y) order) is dead (or leaves the bounding box) beyond the
//! radius searched completely, so the unseen points q need no test; subtrees
//! and points of a leaf whose directions meet no open bin are skipped. Seen
//! pairs the bins do not kill get the explicit test, which alone decides:
//! the result is exactly the set of pairs passing the test (tested against a
//! quadratic brute force), however coarse the bins.
//!
//! Why skipping is safe (the argument Haas 2018 makes for his dead
//! sectors, here per bin): a witness seen at any time is a valid witness, so
//! bins only ever die sooner with more of them; a skipped subtree or point
//! lies beyond the radius already searched, in bins that are dead beyond
//! that radius (every pair in them has a witness in both triangles, or the
//! bin leaves the bounding box first), so it holds no partner that could
//! survive, and it is needed as a witness by no open bin.
//!
//! Directions are located without arctangents: a pseudo-angle cell
//! ([`PseudoCells`], 1024 cells, each with the true angles it spans plus a
//! margin) gives a direction's bins and its witness windows from a table
//! ([`CellBins`]); distances are compared squared.
//!
//! Conservative: every margin (angles, lengths, the inside test) errs on the
//! side of keeping an edge. Edges through a third input point are dropped
//! (no triangulation contains them). All convex hull edges are included.

use crate::exact::angle::{fast_atan2, PseudoCells};
use crate::exact::kd_tree::{KdTree, Node, LEAF};
use crate::geometry::hull::hull_edges;
use crate::geometry::points::{BBox, Edge, Point, PointSet};
use crate::geometry::predicates::point_in_segment_interior;
use crate::index::range_grid::RangeGrid;
use rayon::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

/// Base angle of the diamond test (Drysdale, McElfresh & Snoeyink): pi/4.6.
pub const DIAMOND_ANGLE: f64 = PI / 4.6;

const BINS: usize = 64;
const BIN_W: f64 = 2.0 * PI / BINS as f64;
/// 1 / BIN_W: bin numbers by a product (its rounding, like that of the
/// angles, is far inside `ANG_EPS`).
const INV_BIN_W: f64 = BINS as f64 / (2.0 * PI);
/// Angular safety margin (radians), far above the error of [`fast_atan2`] (1e-15).
const ANG_EPS: f64 = 1e-9;
/// Relative safety margin on lengths and on the inside test.
const REL_EPS: f64 = 1e-9;

/// Is `r` clearly (beyond rounding) strictly inside the isosceles triangle on
/// the left of p->q with base angle slightly below `DIAMOND_ANGLE`?
/// Conservative: a point near the boundary counts as outside.
#[inline]
fn clearly_in_left_triangle(p: Point, q: Point, r: Point, tan_t: f64) -> bool {
    let (ux, uy) = (q.x - p.x, q.y - p.y);
    let (vx, vy) = (r.x - p.x, r.y - p.y);
    let cross_p = ux * vy - uy * vx;
    let dot_p = ux * vx + uy * vy;
    let lu = (ux * ux + uy * uy).sqrt();
    let eps_p = REL_EPS * lu * (vx * vx + vy * vy).sqrt();
    if cross_p <= eps_p || cross_p >= tan_t * dot_p - eps_p {
        return false;
    }
    // At q: the angle between q->p and q->r; r is on the right of q->p.
    let (wx, wy) = (r.x - q.x, r.y - q.y);
    let cross_q = ux * wy - uy * wx; // = -((q->p) x (q->r)), positive here
    let dot_q = -(ux * wx + uy * wy);
    let eps_q = REL_EPS * lu * (wx * wx + wy * wy).sqrt();
    cross_q > eps_q && cross_q < tan_t * dot_q - eps_q
}

/// [`clearly_in_left_triangle`] of one pair p, q for many points r, on
/// both sides at once and without square roots where they cannot matter:
/// the margins REL_EPS |pq| |pr| and REL_EPS |pq| |qr| are only computed
/// (exactly as there) when a comparison falls between their cheap bounds
/// REL_EPS |pq| max(|dx|, |dy|) and REL_EPS |pq| (|dx| + |dy|). Every
/// decision is the one `clearly_in_left_triangle` makes (tested).
struct PairTest {
    p: Point,
    q: Point,
    ux: f64,
    uy: f64,
    /// REL_EPS |pq|, as `clearly_in_left_triangle` computes it.
    eps_u: f64,
    tan_t: f64,
}

/// A lazily computed margin REL_EPS |pq| |v| with its cheap bounds.
struct Margin {
    lo: f64,
    hi: f64,
    eps_u: f64,
    vx: f64,
    vy: f64,
    exact: Option<f64>,
}

impl Margin {
    #[inline]
    fn new(eps_u: f64, vx: f64, vy: f64) -> Self {
        let (ax, ay) = (vx.abs(), vy.abs());
        Margin {
            lo: eps_u * ax.max(ay) * (1.0 - 1e-12),
            hi: eps_u * (ax + ay) * (1.0 + 1e-12),
            eps_u,
            vx,
            vy,
            exact: None,
        }
    }
    #[inline]
    fn exact(&mut self) -> f64 {
        *self
            .exact
            .get_or_insert_with(|| self.eps_u * (self.vx * self.vx + self.vy * self.vy).sqrt())
    }
    /// x > eps.
    #[inline]
    fn above(&mut self, x: f64) -> bool {
        if x > self.hi {
            true
        } else if x <= self.lo {
            false
        } else {
            x > self.exact()
        }
    }
    /// x < t - eps (rounded as written; rounding is monotone).
    #[inline]
    fn below(&mut self, x: f64, t: f64) -> bool {
        if x < t - self.hi {
            true
        } else if x >= t - self.lo {
            false
        } else {
            x < t - self.exact()
        }
    }
}

impl PairTest {
    fn new(p: Point, q: Point, tan_t: f64) -> Self {
        let (ux, uy) = (q.x - p.x, q.y - p.y);
        let lu = (ux * ux + uy * uy).sqrt();
        PairTest {
            p,
            q,
            ux,
            uy,
            eps_u: REL_EPS * lu,
            tan_t,
        }
    }
    /// (clearly_in_left_triangle(p, q, r), clearly_in_left_triangle(q, p, r)).
    /// With u = q - p, v = r - p, w = r - q, the second's cross and dot
    /// products are the first's negated or swapped, bit for bit.
    #[inline]
    fn sides(&self, r: Point) -> (bool, bool) {
        let (ux, uy) = (self.ux, self.uy);
        let (vx, vy) = (r.x - self.p.x, r.y - self.p.y);
        let (wx, wy) = (r.x - self.q.x, r.y - self.q.y);
        let cp = ux * vy - uy * vx;
        let dp = ux * vx + uy * vy;
        let cq = ux * wy - uy * wx;
        let dq = -(ux * wx + uy * wy);
        let (tp, tq) = (self.tan_t * dp, self.tan_t * dq);
        // Quick exit: r is inside neither angle (at p, or at q).
        if (cp.abs() >= tp) | (cq.abs() >= tq) {
            return (false, false);
        }
        let mut ep = Margin::new(self.eps_u, vx, vy);
        let mut eq = Margin::new(self.eps_u, wx, wy);
        let left = ep.above(cp) && ep.below(cp, tp) && eq.above(cq) && eq.below(cq, tq);
        let right =
            !left && eq.above(-cq) && eq.below(-cq, tq) && ep.above(-cp) && ep.below(-cp, tp);
        (left, right)
    }
}

/// Diamond-test survivors of all pairs, plus all convex hull edges, sorted.
/// Never contains an edge that passes through a third input point. Runs on
/// the current rayon pool (the result does not depend on its size).
pub fn diamond_candidates(ps: &PointSet) -> Vec<Edge> {
    diamond_candidates_with_angle(ps, DIAMOND_ANGLE)
}

/// As [`diamond_candidates`] with another base angle in (0, pi/2) (a smaller
/// angle keeps more edges; pi/8 is Das & Joseph's original test).
pub fn diamond_candidates_with_angle(ps: &PointSet, theta: f64) -> Vec<Edge> {
    let tree = KdTree::new(ps.points());
    let mut out = diamond_in_tree(&tree, theta);
    for e in out.iter_mut() {
        *e = Edge::new(tree.order[e.a()], tree.order[e.b()]);
    }
    out.extend(hull_edges(ps));
    out.sort_unstable();
    out.dedup();
    out
}

/// The diamond survivors (hull edges not added) in the tree's indices, each
/// pair once, found from its lexicographically smaller endpoint.
pub fn diamond_in_tree(tree: &KdTree, theta: f64) -> Vec<Edge> {
    let n = tree.len();
    if n < 2 {
        return Vec::new();
    }
    let bbox = BBox::of(&tree.pts);
    let (w, h) = bbox.extent();
    // Shrink the angle a little: a smaller diamond is conservative.
    let theta = theta * (1.0 - 1e-9);
    // Mean distance between neighbours on uniform points.
    let spacing = (w * h / n as f64).sqrt();
    let search = Search {
        tree,
        grid: RangeGrid::new(&tree.pts, 1.0),
        theta,
        tan_t: theta.tan(),
        bins: Bins::new(theta),
        kill: KillTable::new(theta),
        bbox,
        first_refine: 8.0 * spacing,
        check_step: 0.25 * spacing,
        prune_from: 3.0 * spacing,
        bin_dirs: (0..=BINS)
            .map(|k| {
                let a = k as f64 * BIN_W;
                (a.cos(), a.sin())
            })
            .collect(),
    };
    const CHUNK: usize = 256;
    let chunks: Vec<Vec<Edge>> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map_init(Scratch::default, |sc, c| {
            // Into a reused buffer, then copied at its exact size: no trail
            // of freed doubling buffers per chunk (glibc kept ~60 MB of
            // those at 10^6 points until a later phase's peak).
            let mut out = std::mem::take(&mut sc.out);
            out.clear();
            for p in c * CHUNK..((c + 1) * CHUNK).min(n) {
                search.point(p, sc, &mut out);
            }
            let exact = out.to_vec();
            sc.out = out;
            exact
        })
        .collect();
    chunks.concat()
}

/// Bins of the directions a point's partners can have: q lexicographically
/// after p means direction in [-pi/2, pi/2], bins 48..=63 and 0..=16, plus
/// one bin of slack on either side against rounding of the angle: bins
/// 47..=63 and 0..=17, the *target* bins.
const TARGET: u64 = !(((1u64 << 29) - 1) << 18);
/// The target bins are numbered t = 0..NT (bin 47 is t = 0, bin 0 is t = 17)
/// in the kill-distance arrays, which have 8 more entries so that a window
/// of 8 bins starting at any target bin fits.
const NT: usize = 35;
const T0: i64 = 17;
const NTP: usize = NT + 8;

/// Index t of target bin `b` (absolute, 0..64) in the kill-distance arrays.
#[inline]
fn tix(b: usize) -> usize {
    (b + T0 as usize) % BINS
}

/// Bins past a bin within reach of a witness for its side: a witness for
/// bin b's left side is in bins b..=b + 8, for its right side in b - 8..=b.
const SIDE_BINS: u32 = 8;

/// A mask over target indices t as a mask over bins (`tix` inverted: bit
/// t is bin (t - T0) mod BINS).
#[inline]
fn bins_of_t(m: u64) -> u64 {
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
struct CellBins {
    mask: u64,
    blo: i8,
    bhi: i8,
    t0: u8,
    t1: u8,
    lf: u8,
    lsel: u8,
    rf: u8,
    rsel: u8,
    /// The [`NearPoints`] bucket of its points: that of bin `blo`.
    bucket: u8,
}

const NO_BIN: u8 = u8::MAX;

/// The cell tables and the lane factors of the witness windows.
struct Bins {
    cells: Vec<CellBins>,
    /// `left_lanes[9 j + k][i]` = the squared kill factor of offset j - i
    /// for lanes i < k, infinity for the others (a window of k bins whose
    /// first bin has offset j; offsets fall by one per bin on the left).
    left_lanes: Vec<[f64; 8]>,
    /// `right_lanes[9 j + k][i]` = the squared factor of offset j + i, i < k.
    right_lanes: Vec<[f64; 8]>,
}

impl Bins {
    fn new(theta: f64) -> Self {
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
    fn node_bins(&self, p: Point, nd: &Node) -> u64 {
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
    fn add_witness(&self, cb: &CellBins, d2: f64, left: &mut [f64; NTP], right: &mut [f64; NTP]) {
        lower_lanes(left, cb.lf, &self.left_lanes[cb.lsel as usize], d2);
        lower_lanes(right, cb.rf, &self.right_lanes[cb.rsel as usize], d2);
    }
}

/// A witness window of bins first..=last (unwrapped), cut to the target
/// bins, as (first index t, lane table index 9 j + count); `offset(b)` is
/// the factor offset the bin needs. The lanes use offsets j - i (left) or
/// j + i (right): j is the smallest (left: largest) start that covers every
/// bin's own offset (rounding could make them uneven), so no lane is below it.
fn window(first: i64, last: i64, offset: impl Fn(i64) -> i64, left: bool) -> (u8, u8) {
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
fn bin_span(lo: f64, hi: f64) -> u64 {
    let first = floor_i((lo - 1e-6) * INV_BIN_W);
    let last = floor_i((hi + 1e-6) * INV_BIN_W);
    let count = last - first + 1;
    if count >= BINS as i64 {
        return !0;
    }
    ((1u64 << count) - 1).rotate_left(first.rem_euclid(BINS as i64) as u32)
}

struct Scratch {
    /// Squared kill distances of the target bins (index [`tix`]) on the
    /// left and right sides.
    left: [f64; NTP],
    right: [f64; NTP],
    /// The pairs for the explicit test: (partner, squared distance, known sides).
    /// (partner, its target bins t0 and t1, squared distance, known sides).
    pairs: Vec<(u32, u8, u8, f64, Known)>,
    near: NearPoints,
    heap: BinaryHeap<Reverse<NodeAt>>,
    /// (angle in [0, 2 pi), distance) of every point seen, at a bisection.
    all: Vec<(f64, f64)>,
    wit: Vec<(f64, f64)>,
    /// The output buffer of a chunk of points.
    out: Vec<Edge>,
}

impl Default for Scratch {
    fn default() -> Self {
        Scratch {
            left: [f64::INFINITY; NTP],
            right: [f64::INFINITY; NTP],
            pairs: Vec::new(),
            near: NearPoints::default(),
            heap: BinaryHeap::new(),
            all: Vec::new(),
            wit: Vec::new(),
            out: Vec::new(),
        }
    }
}

/// A tree node and its squared distance from p (as bits: the order of
/// non-negative floats), ordered by the distance only.
#[derive(Clone, Copy)]
struct NodeAt {
    d2b: u64,
    node: u32,
}

impl NodeAt {
    #[inline]
    fn of(tree: &KdTree, node: u32, p: Point) -> Self {
        NodeAt {
            d2b: tree.nodes[node as usize].dist2(p).to_bits(),
            node,
        }
    }
}

impl PartialEq for NodeAt {
    fn eq(&self, o: &Self) -> bool {
        self.d2b == o.d2b
    }
}
impl Eq for NodeAt {}
impl PartialOrd for NodeAt {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for NodeAt {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.d2b.cmp(&o.d2b)
    }
}

struct Search<'a> {
    tree: &'a KdTree,
    /// Grid over the same points, for the explicit test of short pairs.
    grid: RangeGrid,
    theta: f64,
    tan_t: f64,
    bins: Bins,
    kill: KillTable,
    bbox: BBox,
    first_refine: f64,
    /// Radius step between two checks of the bins.
    check_step: f64,
    /// Radius from which subtrees in closed directions are skipped.
    prune_from: f64,
    /// (cos, sin) of the bin boundaries k BIN_W, k = 0..=BINS.
    bin_dirs: Vec<(f64, f64)>,
}

impl Search<'_> {
    /// The diamond survivors pq with q lexicographically after p = `p_idx`.
    ///
    /// Nearest-first search from p over the tree (Haas 2018 searches the same
    /// way with exact dead sectors): every point r seen is a witness for the
    /// angular bins around its direction ([`Bins::add_witness`]); a bin is
    /// *settled* once the radius searched completely exceeds its kill
    /// distance on both sides, or the bin leaves the bounding box, or its
    /// bisection by [`interval_done`] succeeds. A subtree, or a point of a
    /// leaf, is skipped when its angular extent only meets bins that need
    /// neither partners nor witnesses any more, so the search follows the few
    /// open directions (along the boundary) instead of scanning a whole disc.
    /// The search ends when every partner bin is settled. Directions are
    /// located by their pseudo-angle cell ([`PseudoCells`]), no arctangent,
    /// and distances are compared squared.
    fn point(&self, p_idx: usize, sc: &mut Scratch, out: &mut Vec<Edge>) {
        let tree = self.tree;
        let pts = &tree.pts;
        let p = pts[p_idx];
        let theta = self.theta;
        let cells = &self.bins.cells;
        sc.left.fill(f64::INFINITY);
        sc.right.fill(f64::INFINITY);
        sc.near.clear();
        sc.heap.clear();
        let bb = &self.bbox;
        let to_boundary = (p.x - bb.x0)
            .min(bb.x1 - p.x)
            .min(p.y - bb.y0)
            .min(bb.y1 - p.y);
        // Squared reach of the target bins, once the search passes the boundary.
        let mut reach: Option<[f64; NT]> = None;
        let mut settled: u64 = !TARGET;
        let mut needed: u64 = !0;
        let mut searched2 = 0.0f64;
        let mut next_refine = self.first_refine;
        let mut next_check2 = 0.0f64;
        let prune_from2 = self.prune_from * self.prune_from;
        // Every point closer than this (squared) to p is in `seen`: the
        // search stopped there, or skipping began there (a skipped subtree or
        // point is at least as far as the radius searched when it is met).
        let mut complete2 = f64::INFINITY;
        // Target bins (indices t) settled by a bisection, not by their kill
        // distances or reach.
        let mut bisected_t: u64 = 0;
        // The node to visit next: the nearer child of the last node, when no
        // node in the heap is nearer (so the order stays nearest first
        // without a push and a pop), else the heap's nearest.
        let mut next = Some(NodeAt { d2b: 0, node: 0 });
        while let Some(NodeAt { d2b, node }) = next.take().or_else(|| sc.heap.pop().map(|r| r.0)) {
            let d2 = f64::from_bits(d2b);
            if d2 > searched2 {
                // Every point closer than d has been seen or lies in a skipped subtree.
                searched2 = d2;
            }
            if searched2 >= next_check2 {
                // Checking costs O(bins): do it on a schedule of radii.
                let searched = searched2.sqrt();
                next_check2 = (searched + self.check_step).powi(2);
                let refine_now = searched >= next_refine;
                if refine_now {
                    next_refine = searched * 4.0 / 3.0;
                }
                if reach.is_none() && searched > to_boundary {
                    let mut r = [f64::INFINITY; NT];
                    let corners = box_corners(bb, p);
                    // The exits along the bin boundaries, each once.
                    let exit = |k: usize| {
                        let (c, s) = self.bin_dirs[k];
                        exit_distance(bb, p, c, s)
                    };
                    let mut e0 = exit(47);
                    for b in (47..BINS).chain(0..=17) {
                        let e1 = exit(b + 1);
                        let (a0, a1) = (b as f64 * BIN_W, (b + 1) as f64 * BIN_W);
                        let x = reach_from(bb, e0, e1, &corners, a0, a1);
                        r[tix(b)] = x * x;
                        e0 = if b + 1 == BINS { exit(0) } else { e1 };
                    }
                    reach = Some(r);
                }
                if refine_now {
                    // The angles and distances of the points seen, for the
                    // bisections below (exact angles: rarely needed).
                    sc.all.clear();
                    sc.all.extend(sc.near.iter().map(|r| {
                        let phi = fast_atan2(r.y - p.y, r.x - p.x);
                        (if phi < 0.0 { phi + 2.0 * PI } else { phi }, r.r2.sqrt())
                    }));
                }
                // The target bins' states as masks over t (no branches),
                // then in bin numbers (`bins_of_t`).
                let reach_t = reach.unwrap_or([f64::INFINITY; NT]);
                let (mut dead_t, mut left_open_t, mut right_open_t) = (0u64, 0u64, 0u64);
                for t in 0..NT {
                    let (l, r) = (sc.left[t], sc.right[t]);
                    let dead = (reach_t[t] < searched2) | (l.max(r) < searched2);
                    dead_t |= u64::from(dead) << t;
                    left_open_t |= u64::from(l >= searched2) << t;
                    right_open_t |= u64::from(r >= searched2) << t;
                }
                // A bin once settled stays settled: reach is fixed and the
                // kill distances only shrink as witnesses are added.
                settled |= bins_of_t(dead_t);
                if refine_now {
                    let mut open = !settled;
                    while open != 0 {
                        let b = open.trailing_zeros() as usize;
                        open &= open - 1;
                        let lo = b as f64 * BIN_W;
                        sc.wit.clear();
                        sc.wit.extend(
                            sc.all
                                .iter()
                                .filter(|s| wrap(s.0 - lo).abs() <= BIN_W + theta + 1e-6),
                        );
                        if interval_done(bb, p, lo, BIN_W, searched, &sc.wit, &self.kill, 4) {
                            settled |= 1 << b;
                            bisected_t |= 1 << tix(b);
                        }
                    }
                }
                if settled == !0 {
                    complete2 = complete2.min(searched2);
                    break;
                }
                if searched2 >= prune_from2 {
                    complete2 = prune_from2;
                    // The open bins, and the bins within reach of a witness
                    // for an open bin's side not killed within the radius:
                    // b..=b + 8 on the left, b - 8..=b on the right.
                    let open = !settled;
                    let left_open = open & bins_of_t(left_open_t);
                    let right_open = open & bins_of_t(right_open_t);
                    needed = open;
                    for k in 0..=SIDE_BINS {
                        needed |= left_open.rotate_left(k) | right_open.rotate_right(k);
                    }
                }
            }
            let nd = &tree.nodes[node as usize];
            if needed != !0 && d2b != 0 && self.bins.node_bins(p, nd) & needed == 0 {
                continue;
            }
            if nd.is_leaf() {
                let first = nd.start as usize;
                let leaf = &pts[first..nd.end as usize];
                // The cells and distances of the whole leaf first (no
                // branch: the divisions overlap).
                let mut cs = [0u16; LEAF];
                let mut r2s = [0.0f64; LEAF];
                for (j, r) in leaf.iter().enumerate() {
                    let (dx, dy) = (r.x - p.x, r.y - p.y);
                    cs[j] = PseudoCells::cell(dy, dx) as u16;
                    r2s[j] = dx * dx + dy * dy;
                }
                for j in 0..leaf.len() {
                    let k = first + j;
                    let (c, r2) = (cs[j], r2s[j]);
                    let cb = &cells[c as usize];
                    // Needed neither as a partner nor as a witness (its bins
                    // are settled, it is at least as far as the radius searched).
                    if cb.mask & needed == 0 || k == p_idx {
                        continue;
                    }
                    self.bins.add_witness(cb, r2, &mut sc.left, &mut sc.right);
                    let r = leaf[j];
                    sc.near.push(
                        cb.bucket,
                        NearPoint {
                            r2,
                            x: r.x,
                            y: r.y,
                            idx: k as u32,
                            cell: c,
                        },
                    );
                }
            } else {
                let a = NodeAt::of(tree, nd.first, p);
                let b = NodeAt::of(tree, nd.first + 1, p);
                let (near, far) = if a.d2b <= b.d2b { (a, b) } else { (b, a) };
                sc.heap.push(Reverse(far));
                if sc.heap.peek().is_none_or(|top| near.d2b <= top.0.d2b) {
                    next = Some(near);
                } else {
                    sc.heap.push(Reverse(near));
                }
            }
        }
        // The partners the bins do not kill get the explicit test, told
        // which of their triangles the bins already prove to hold a point.
        sc.pairs.clear();
        for r in sc.near.iter() {
            let (q_idx, c, r2) = (r.idx, r.cell, r.r2);
            let q = Point::new(r.x, r.y);
            if (q.x, q.y) <= (p.x, p.y) {
                continue;
            }
            let cb = &cells[c as usize];
            let mut known = Known::default();
            if cb.t0 != NO_BIN {
                let (t0, t1) = (cb.t0 as usize, cb.t1 as usize);
                known.left = r2 > sc.left[t0].max(sc.left[t1]);
                known.right = r2 > sc.right[t0].max(sc.right[t1]);
                if known.left && known.right {
                    continue;
                }
            }
            sc.pairs.push((q_idx, cb.t0, cb.t1, r2, known));
        }
        if sc.pairs.is_empty() {
            return;
        }
        for &(q_idx, t0, t1, r2, known) in &sc.pairs {
            let q = pts[q_idx as usize];
            let mut found = known;
            if t0 != NO_BIN {
                let (b0, b1) = (t0 as i64 - T0, t1 as i64 - T0);
                let margin2 = r2 * (1.0 + NEAR_EPS);
                // Is every point of that triangle among those seen?
                let complete = |side: &[f64; NTP]| {
                    margin2 < complete2
                        || (bisected_t >> t0 & 1 == 0
                            && bisected_t >> t1 & 1 == 0
                            && side[t0 as usize].min(side[t1 as usize]) >= margin2)
                };
                #[cfg(test)]
                tests::check_complete(
                    pts,
                    (p_idx, q_idx as usize),
                    &sc.near.iter().map(|r| r.idx).collect::<Vec<_>>(),
                    self.tan_t,
                    (complete(&sc.left), complete(&sc.right)),
                );
                match sc.near.test(p, q_idx, q, r2, (b0, b1), self.tan_t, known) {
                    None => continue,
                    Some(f) => found = f,
                }
                if (!found.left && complete(&sc.left)) || (!found.right && complete(&sc.right)) {
                    out.push(Edge::new(p_idx as u32, q_idx));
                    continue;
                }
            }
            if survives_explicit(tree, &self.grid, p_idx, q_idx as usize, self.tan_t, found) {
                out.push(Edge::new(p_idx as u32, q_idx));
            }
        }
    }
}

/// Relative margin on squared distances for the explicit test over the
/// points seen (far above their rounding, 1e-16).
const NEAR_EPS: f64 = 1e-9;

/// Buckets of [`NearPoints`]: 16 of 4 bins each (22.5 degrees).
const BUCKETS: usize = 16;
const BINS_PER_BUCKET: i64 = (BINS / BUCKETS) as i64;

/// The points seen by a search in 16 direction buckets, each sorted by
/// squared distance from p. A point goes to the bucket of bin `blo` of its
/// pseudo-angle cell; its angle is in [blo, blo + 2) bin widths, so in
/// [b - 0.5, b + 1) bucket widths past the start of its bucket b... more
/// precisely: b = floor(blo / 4) with blo in (angle / BIN_W - 2, angle /
/// BIN_W], so angle / bucket width - 0.5 < b + 1 and b <= angle / bucket width.
struct NearPoints {
    buckets: [Vec<NearPoint>; BUCKETS],
    /// The buckets sorted by distance so far (sorted when first needed).
    sorted: u32,
}

#[derive(Clone, Copy)]
struct NearPoint {
    /// Squared distance from p.
    r2: f64,
    x: f64,
    y: f64,
    /// Tree index.
    idx: u32,
    /// Pseudo-angle cell of its direction from p.
    cell: u16,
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
    fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.sorted = 0;
    }

    #[inline]
    fn push(&mut self, bucket: u8, r: NearPoint) {
        self.buckets[bucket as usize].push(r);
    }

    /// Every point seen (in no particular order).
    fn iter(&self) -> impl Iterator<Item = &NearPoint> {
        self.buckets.iter().flatten()
    }

    /// The explicit test of pq (q at squared distance `q2`, its direction in
    /// bins `bins` = (first, last), unwrapped) over these points: `None` if
    /// a point lies on the open segment pq or both triangles hold a point
    /// clearly inside (a side in `known` counts as holding one), else the
    /// sides found holding one. The decisions are those of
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
    fn test(
        &mut self,
        p: Point,
        q_idx: u32,
        q: Point,
        q2: f64,
        bins: (i64, i64),
        tan_t: f64,
        known: Known,
    ) -> Option<Known> {
        let pt = PairTest::new(p, q, tan_t);
        let lim = q2 * (1.0 + NEAR_EPS);
        let mut found = known;
        let (first, last) = bucket_window(bins, known);
        for b in first..=last {
            let b = b.rem_euclid(BUCKETS as i64) as usize;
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
                    return None;
                }
                let (in_left, in_right) = pt.sides(rp);
                found.left |= in_left;
                found.right |= in_right;
                if found.left && found.right {
                    return None;
                }
            }
        }
        Some(found)
    }
}

/// The buckets (unwrapped, first..=last) that can hold a point of the
/// triangles of pq not in `known`, for q in bins `bins` (see
/// [`NearPoints::test`]).
#[inline]
fn bucket_window(bins: (i64, i64), known: Known) -> (i64, i64) {
    let (b0, b1) = (
        bins.0.div_euclid(BINS_PER_BUCKET),
        bins.1.div_euclid(BINS_PER_BUCKET),
    );
    let first = if known.right { b0 - 1 } else { b0 - 3 };
    let last = if known.left { b1 } else { b1 + 2 };
    (first, last)
}

/// Does r lie on the open segment pq? A float filter first: only
/// near-collinear points get the exact test.
#[inline]
fn on_open_segment(p: Point, q: Point, r: Point) -> bool {
    let cross = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    let scale =
        (q.x - p.x).abs().max((q.y - p.y).abs()) * (r.x - p.x).abs().max((r.y - p.y).abs());
    cross.abs() <= 1e-12 * scale && point_in_segment_interior(p, q, r)
}

/// Is every direction of [lo, lo + w] settled beyond distance `searched`:
/// the sector leaves the bounding box before, or the witnesses kill it on
/// both sides? Bisects up to `depth` times (used for bins along the
/// boundary, where a whole bin cannot be covered by one witness).
#[allow(clippy::too_many_arguments)]
fn interval_done(
    g: &BBox,
    p: Point,
    lo: f64,
    w: f64,
    searched: f64,
    wit: &[(f64, f64)],
    kt: &KillTable,
    depth: u32,
) -> bool {
    if sector_reach(g, p, lo, lo + w) < searched {
        return true;
    }
    let (lt, rt) = interval_thresholds(lo, lo + w, wit, kt);
    if lt.max(rt) < searched {
        return true;
    }
    depth > 0
        && interval_done(g, p, lo, 0.5 * w, searched, wit, kt, depth - 1)
        && interval_done(g, p, lo + 0.5 * w, 0.5 * w, searched, wit, kt, depth - 1)
}

/// Left and right kill distances of the direction interval [lo, hi]: beyond
/// them every pq with direction in the interval has a witness strictly inside
/// its left (right) triangle. Same bound as [`add_witness`], for the
/// interval, with the factor from [`KillTable`] (an upper bound: conservative).
fn interval_thresholds(lo: f64, hi: f64, wit: &[(f64, f64)], kt: &KillTable) -> (f64, f64) {
    let w = hi - lo;
    let theta = kt.theta;
    let (mut lt, mut rt) = (f64::INFINITY, f64::INFINITY);
    for &(phi, d) in wit {
        let d = d * (1.0 + REL_EPS);
        let dl = wrap(phi - lo); // beta_max on the left
        if dl >= w + ANG_EPS && dl <= theta - ANG_EPS {
            lt = lt.min(d * kt.factor(dl));
        }
        let dr = wrap(hi - phi); // beta_max on the right
        if dr >= w + ANG_EPS && dr <= theta - ANG_EPS {
            rt = rt.min(d * kt.factor(dr));
        }
    }
    (lt, rt)
}

/// sin(min(beta + ANG_EPS + theta, pi/2)) / sin(theta) (1 + REL_EPS), the
/// kill factor of a witness at angle beta in [0, theta], tabulated: entry k
/// is the value at (k + 1) theta / STEPS, an upper bound for beta below it
/// (sin is increasing up to pi/2), so no sine per witness.
struct KillTable {
    theta: f64,
    inv_step: f64,
    f: Vec<f64>,
}

impl KillTable {
    const STEPS: usize = 1024;
    fn new(theta: f64) -> Self {
        let step = theta / Self::STEPS as f64;
        let f = (0..=Self::STEPS + 1)
            .map(|k| {
                let a = ((k + 1) as f64 * step + ANG_EPS + theta).min(PI / 2.0);
                a.sin() / theta.sin() * (1.0 + REL_EPS) * (1.0 + REL_EPS)
            })
            .collect();
        KillTable {
            theta,
            inv_step: 1.0 / step,
            f,
        }
    }
    #[inline]
    fn factor(&self, beta: f64) -> f64 {
        let k = ((beta * self.inv_step) as usize).min(self.f.len() - 1);
        self.f[k]
    }
}

/// Angle difference wrapped into (-pi, pi].
#[inline]
fn wrap(a: f64) -> f64 {
    let mut a = if a.abs() > 4.0 * PI {
        a % (2.0 * PI)
    } else {
        a
    };
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    if a > PI {
        a -= 2.0 * PI;
    } else if a <= -PI {
        a += 2.0 * PI;
    }
    a
}

/// Floor of a small finite value as an integer (no libm call).
#[inline]
fn floor_i(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) > x {
        t - 1
    } else {
        t
    }
}

/// Ceiling of a small finite value as an integer.
#[inline]
fn ceil_i(x: f64) -> i64 {
    let t = x as i64;
    if (t as f64) < x {
        t + 1
    } else {
        t
    }
}

/// `factor[j]` = sin(min((j + 1) * BIN_W + theta, pi/2)) / sin(theta), with margins.
fn witness_factors(theta: f64) -> Vec<f64> {
    let jmax = (theta / BIN_W).ceil() as usize + 1;
    (0..=jmax)
        .map(|j| {
            let a = ((j + 1) as f64 * BIN_W + theta + ANG_EPS).min(PI / 2.0);
            a.sin() / theta.sin() * (1.0 + REL_EPS)
        })
        .collect()
}

/// An upper bound on the distance from p to the farthest point of the grid's
/// bounding box inside the angular sector [a0, a1] (p inside the box).
fn sector_reach(g: &BBox, p: Point, a0: f64, a1: f64) -> f64 {
    let e0 = exit_distance(g, p, a0.cos(), a0.sin());
    let e1 = exit_distance(g, p, a1.cos(), a1.sin());
    reach_from(g, e0, e1, &box_corners(g, p), a0, a1)
}

/// [`sector_reach`] from the exit distances `e0`, `e1` along a0 and a1 and
/// the box's corners seen from p ([`box_corners`]): the farthest of the two
/// exits and the corners whose angles lie in the sector.
#[inline]
fn reach_from(g: &BBox, e0: f64, e1: f64, corners: &[(f64, f64); 4], a0: f64, a1: f64) -> f64 {
    let mut r = e0.max(e1);
    for &(a, d) in corners {
        // A corner at p has a NaN angle and is in no sector.
        if a >= a0 - 1e-6 && a <= a1 + 1e-6 {
            r = r.max(d);
        }
    }
    // Generous margin: exit distances are computed in floating point.
    r * (1.0 + 1e-6) + (g.x1 - g.x0 + g.y1 - g.y0) * 1e-12
}

/// Distance from p (inside the box) to the box's boundary along (c, s).
#[inline]
fn exit_distance(g: &BBox, p: Point, c: f64, s: f64) -> f64 {
    let mut t = f64::INFINITY;
    if c > 0.0 {
        t = t.min((g.x1 - p.x) / c);
    } else if c < 0.0 {
        t = t.min((g.x0 - p.x) / c);
    }
    if s > 0.0 {
        t = t.min((g.y1 - p.y) / s);
    } else if s < 0.0 {
        t = t.min((g.y0 - p.y) / s);
    }
    t.max(0.0)
}

/// The corners of the box seen from p: (angle in [0, 2 pi), distance); a
/// corner at p gets a NaN angle.
fn box_corners(g: &BBox, p: Point) -> [(f64, f64); 4] {
    [(g.x0, g.y0), (g.x1, g.y0), (g.x1, g.y1), (g.x0, g.y1)].map(|(cx, cy)| {
        let (dx, dy) = (cx - p.x, cy - p.y);
        if dx == 0.0 && dy == 0.0 {
            return (f64::NAN, 0.0);
        }
        let mut a = fast_atan2(dy, dx);
        if a < 0.0 {
            a += 2.0 * PI;
        }
        (a, dx.hypot(dy))
    })
}

/// Which triangles of a pair pq are already known to hold a point
/// clearly inside (from the witness bins: a side is killed there beyond its
/// kill distance), so the explicit test need not look for one.
#[derive(Clone, Copy, Default)]
struct Known {
    /// The triangle on the left of p->q.
    left: bool,
    /// The triangle on the right of p->q.
    right: bool,
}

/// The explicit diamond test of pq (tree indices): false if pq passes
/// through a point or if both triangles clearly contain a point (a side in
/// `known` counts as holding one). Only the triangles not in `known` are
/// searched (the segment pq is a side of each, so the search also sees the
/// points on it). Short pairs: over the grid cells under the box of those
/// triangles; long pairs: over the tree nodes that meet each of them, so a
/// long edge costs the points near its diamond, not those of its box.
fn survives_explicit(
    t: &KdTree,
    grid: &RangeGrid,
    p_idx: usize,
    q_idx: usize,
    tan_t: f64,
    known: Known,
) -> bool {
    let pts = &t.pts;
    let (p, q) = (pts[p_idx], pts[q_idx]);
    let (mx, my) = ((p.x + q.x) * 0.5, (p.y + q.y) * 0.5);
    // Apex offset of the triangle on the left of p->q, 1 % higher than the diamond's.
    let h = 0.5 * tan_t * 1.01;
    let (ox, oy) = (-(q.y - p.y) * h, (q.x - p.x) * h);
    let (left_apex, right_apex) = (Point::new(mx + ox, my + oy), Point::new(mx - ox, my - oy));
    // The box of the triangles to search.
    let (mut lx, mut ly) = (p.x.min(q.x), p.y.min(q.y));
    let (mut hx, mut hy) = (p.x.max(q.x), p.y.max(q.y));
    for (apex, done) in [(left_apex, known.left), (right_apex, known.right)] {
        if !done {
            (lx, ly, hx, hy) = (lx.min(apex.x), ly.min(apex.y), hx.max(apex.x), hy.max(apex.y));
        }
    }
    if (hx - lx) * (hy - ly) <= 64.0 * grid.cx * grid.cy {
        // Short pair: the grid cells under the box.
        return survives_in_box(grid, pts, p_idx, q_idx, tan_t, known, (lx, ly, hx, hy));
    }
    let eps = 1e-9 * ((q.x - p.x).abs() + (q.y - p.y).abs());
    let ends = (p_idx, q_idx);
    // A scan that finds its triangle empty has seen every point of the
    // segment pq and found none on it, so the pair survives.
    if !known.left {
        match scan_side(t, ends, p, q, left_apex, tan_t, eps) {
            Side::Through => return false,
            Side::Empty => return true,
            Side::Full => {}
        }
    }
    !known.right && scan_side(t, ends, q, p, right_apex, tan_t, eps) == Side::Empty
}

/// The explicit test over the grid cells under the box `bx` (which holds
/// the triangles of pq not in `known`).
#[allow(clippy::too_many_arguments)]
fn survives_in_box(
    g: &RangeGrid,
    pts: &[Point],
    p_idx: usize,
    q_idx: usize,
    tan_t: f64,
    known: Known,
    bx: (f64, f64, f64, f64),
) -> bool {
    let (p, q) = (pts[p_idx], pts[q_idx]);
    let pt = PairTest::new(p, q, tan_t);
    let mut left_full = known.left;
    let mut right_full = known.right;
    // Stops at a point on the segment or once both sides hold a point.
    let killed = g.any_in_box(bx.0, bx.1, bx.2, bx.3, |i| {
        let i = i as usize;
        if i == p_idx || i == q_idx {
            return false;
        }
        let r = pts[i];
        if on_open_segment(p, q, r) {
            return true;
        }
        let (in_left, in_right) = pt.sides(r);
        left_full |= in_left;
        right_full |= in_right;
        left_full && right_full
    });
    !killed
}

#[derive(PartialEq, Eq)]
enum Side {
    /// A point lies on the open segment pq.
    Through,
    /// A point lies clearly inside the triangle.
    Full,
    /// Neither.
    Empty,
}

/// Scan the triangle a, b, apex (ccw) on the left of a->b, where {a, b} are
/// the points `ends` of the pair, over the tree nodes that meet it.
fn scan_side(
    t: &KdTree,
    ends: (usize, usize),
    a: Point,
    b: Point,
    apex: Point,
    tan_t: f64,
    eps: f64,
) -> Side {
    let pts = &t.pts;
    let tri = [a, b, apex];
    let mut through = false;
    let hit = t.any_in_nodes(
        |nd| box_meets_triangle(nd, &tri, eps),
        |i| {
            if i == ends.0 || i == ends.1 {
                return false;
            }
            let r = pts[i];
            // Float filter first: only near-collinear points need the exact test.
            let cross = (b.x - a.x) * (r.y - a.y) - (b.y - a.y) * (r.x - a.x);
            let sc =
                (b.x - a.x).abs().max((b.y - a.y).abs()) * (r.x - a.x).abs().max((r.y - a.y).abs());
            if cross.abs() <= 1e-12 * sc && point_in_segment_interior(a, b, r) {
                through = true;
                return true;
            }
            clearly_in_left_triangle(a, b, r, tan_t)
        },
    );
    match (hit, through) {
        (_, true) => Side::Through,
        (true, false) => Side::Full,
        (false, false) => Side::Empty,
    }
}

/// Can the box of `nd` meet the ccw triangle `tri` (grown by `eps`)? A
/// separating-axis test: false only if the box lies beyond one of the
/// triangle's sides or outside its bounding box.
#[inline]
pub(crate) fn box_meets_triangle(nd: &Node, tri: &[Point; 3], eps: f64) -> bool {
    let lx = tri[0].x.min(tri[1].x).min(tri[2].x) - eps;
    let hx = tri[0].x.max(tri[1].x).max(tri[2].x) + eps;
    let ly = tri[0].y.min(tri[1].y).min(tri[2].y) - eps;
    let hy = tri[0].y.max(tri[1].y).max(tri[2].y) + eps;
    if nd.x0 > hx || nd.x1 < lx || nd.y0 > hy || nd.y1 < ly {
        return false;
    }
    for k in 0..3 {
        let (u, v) = (tri[k], tri[(k + 1) % 3]);
        let (ex, ey) = (v.x - u.x, v.y - u.y);
        let len = ex.abs() + ey.abs();
        // Largest of cross(e, c - u) over the corners c: the box is outside
        // if even that is below -eps * len (all corners strictly right of u->v).
        let cx = if ey < 0.0 { nd.x1 } else { nd.x0 };
        let cy = if ex > 0.0 { nd.y1 } else { nd.y0 };
        let best = ex * (cy - u.y) - ey * (cx - u.x);
        if best < -eps * len {
            return false;
        }
    }
    true
}

/// The 8 lanes of `dist` from `first` lowered to `d2` times their factors
/// (branch-free, so the compiler vectorises it).
#[inline]
fn lower_lanes(dist: &mut [f64; NTP], first: u8, factors: &[f64; 8], d2: f64) {
    let lanes: &mut [f64; 8] = (&mut dist[first as usize..first as usize + 8])
        .try_into()
        .unwrap();
    for (lane, f) in lanes.iter_mut().zip(factors) {
        let v = d2 * f;
        *lane = if v < *lane { v } else { *lane };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::uniform;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// Quadratic reference: every pair tested against every point.
    fn brute(ps: &PointSet) -> Vec<Edge> {
        let pts = ps.points();
        let t = DIAMOND_ANGLE * (1.0 - 1e-9);
        let tan_t = t.tan();
        let mut out = Vec::new();
        for i in 0..pts.len() {
            for j in i + 1..pts.len() {
                let (p, q) = (pts[i], pts[j]);
                let mut l = false;
                let mut r = false;
                let mut through = false;
                for (k, &s) in pts.iter().enumerate() {
                    if k == i || k == j {
                        continue;
                    }
                    through |= point_in_segment_interior(p, q, s);
                    l |= clearly_in_left_triangle(p, q, s, tan_t);
                    r |= clearly_in_left_triangle(q, p, s, tan_t);
                }
                if !(through || (l && r)) {
                    out.push(Edge::new(i as u32, j as u32));
                }
            }
        }
        out.extend(hull_edges(ps));
        out.sort_unstable();
        out.dedup();
        out
    }

    fn same(got: &[Edge], want: &[Edge]) {
        let extra: Vec<_> = got
            .iter()
            .filter(|e| want.binary_search(e).is_err())
            .collect();
        let missing: Vec<_> = want
            .iter()
            .filter(|e| got.binary_search(e).is_err())
            .collect();
        assert!(
            extra.is_empty() && missing.is_empty(),
            "{} vs {}: extra {:?} missing {:?}",
            got.len(),
            want.len(),
            &extra[..extra.len().min(10)],
            &missing[..missing.len().min(10)]
        );
    }

    thread_local! {
        /// Whether [`check_complete`] checks (it is quadratic).
        static CHECK_COMPLETE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }

    /// With [`CHECK_COMPLETE`] on: every point clearly inside a triangle of
    /// the pair (or on its open segment) whose side the search calls
    /// complete is among the points `seen`, whatever the test then finds.
    pub(super) fn check_complete(
        pts: &[Point],
        (p_idx, q_idx): (usize, usize),
        seen: &[u32],
        tan_t: f64,
        (left, right): (bool, bool),
    ) {
        if !CHECK_COMPLETE.with(|c| c.get()) || !(left || right) {
            return;
        }
        let (p, q) = (pts[p_idx], pts[q_idx]);
        let mut was_seen = vec![false; pts.len()];
        for &k in seen {
            was_seen[k as usize] = true;
        }
        for (k, &r) in pts.iter().enumerate() {
            if k == p_idx || k == q_idx || was_seen[k] {
                continue;
            }
            let through = point_in_segment_interior(p, q, r);
            assert!(
                !(left && (through || clearly_in_left_triangle(p, q, r, tan_t))),
                "left of {p_idx}->{q_idx} called complete, point {k} unseen"
            );
            assert!(
                !(right && (through || clearly_in_left_triangle(q, p, r, tan_t))),
                "right of {p_idx}->{q_idx} called complete, point {k} unseen"
            );
        }
    }

    /// The explicit test over the points seen needs every point of the
    /// triangle it calls empty: checked point by point on sets where the
    /// search skips subtrees and stops early (uniform, a thin strip, a
    /// cluster in a sparse background, the lattice), with or without a
    /// witness in the end, and the result equal to brute force.
    #[test]
    fn sides_called_complete_hold_every_point_seen() {
        let mut rng = Pcg64::seed_from_u64(5);
        let mut sets = vec![uniform(600, 2)];
        sets.push(
            PointSet::new(
                (0..600)
                    .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 12.0))
                    .collect(),
            )
            .unwrap(),
        );
        let mut pts: Vec<Point> = (0..300)
            .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
            .collect();
        for _ in 0..300 {
            pts.push(Point::new(
                500.0 + rng.random::<f64>() * 5.0,
                500.0 + rng.random::<f64>() * 5.0,
            ));
        }
        sets.push(PointSet::new(pts).unwrap());
        let lattice = (0..30)
            .flat_map(|x| (0..20).map(move |y| Point::new(x as f64, y as f64)))
            .collect();
        sets.push(PointSet::new(lattice).unwrap());
        CHECK_COMPLETE.with(|c| c.set(true));
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        for ps in &sets {
            let got = pool.install(|| diamond_candidates(ps));
            same(&got, &brute(ps));
        }
        CHECK_COMPLETE.with(|c| c.set(false));
    }

    /// The bucket windows of the explicit test over the points seen hold
    /// every direction of a triangle: for random q and r with r's angle
    /// within theta of q's on either side (many near bin and bucket
    /// boundaries), r's bucket is in the window of q's bins for that side.
    #[test]
    fn bucket_windows_hold_both_triangles() {
        let theta = DIAMOND_ANGLE * (1.0 - 1e-9);
        let bins = Bins::new(theta);
        let mut rng = Pcg64::seed_from_u64(12);
        let mut tight = [0usize; 4];
        for i in 0..400_000 {
            // q after p: direction in [-pi/2, pi/2].
            let mut alpha = (rng.random::<f64>() - 0.5) * PI;
            if i % 2 == 0 {
                // Next to a bin boundary.
                let k = (alpha / BIN_W).round();
                alpha = k * BIN_W + (rng.random::<f64>() - 0.5) * 1e-7;
            }
            let cq = &bins.cells[PseudoCells::cell(alpha.sin(), alpha.cos())];
            let q_bins = (cq.t0 as i64 - T0, cq.t1 as i64 - T0);
            for left in [true, false] {
                let beta = rng.random::<f64>() * theta;
                let phi = if left { alpha + beta } else { alpha - beta };
                let cr = &bins.cells[PseudoCells::cell(phi.sin(), phi.cos())];
                let known = Known {
                    left: !left,
                    right: left,
                };
                let (first, last) = bucket_window(q_bins, known);
                let b = cr.bucket as i64;
                let inside = (first..=last).any(|w| w.rem_euclid(BUCKETS as i64) == b);
                assert!(inside, "alpha {alpha} phi {phi}: bucket {b} not in {first}..={last}");
                // How often the window's ends are reached.
                let s = usize::from(!left) * 2;
                tight[s] += usize::from(first.rem_euclid(BUCKETS as i64) == b);
                tight[s + 1] += usize::from(last.rem_euclid(BUCKETS as i64) == b);
            }
        }
        // The far ends (last bucket) are reached, so a narrower window fails
        // here; the near ends carry a margin for cells next to a boundary.
        assert!(tight[1] > 0 && tight[3] > 0, "{tight:?}");
    }

    /// The pair test decides exactly as `clearly_in_left_triangle`, on
    /// random, lattice and near-boundary points.
    #[test]
    fn pair_test_equals_the_plain_test() {
        let mut rng = Pcg64::seed_from_u64(9);
        let t = DIAMOND_ANGLE * (1.0 - 1e-9);
        let tan_t = t.tan();
        let mut hits = [0usize; 2];
        for i in 0..200_000 {
            let g = |rng: &mut Pcg64| {
                if i % 3 == 0 {
                    rng.random_range(-4..5) as f64
                } else {
                    rng.random::<f64>() * 8.0 - 4.0
                }
            };
            let p = Point::new(g(&mut rng), g(&mut rng));
            let q = Point::new(g(&mut rng), g(&mut rng));
            if p == q {
                continue;
            }
            let mut r = Point::new(g(&mut rng), g(&mut rng));
            if i % 5 == 1 {
                // On (or next to) a side of the left triangle.
                let (mx, my) = ((p.x + q.x) * 0.5, (p.y + q.y) * 0.5);
                let h = 0.5 * tan_t;
                let apex = Point::new(mx - (q.y - p.y) * h, my + (q.x - p.x) * h);
                let s = rng.random::<f64>();
                let (a, b) = if rng.random::<bool>() {
                    (p, apex)
                } else {
                    (q, apex)
                };
                r = Point::new(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y));
            }
            let want = (
                clearly_in_left_triangle(p, q, r, tan_t),
                clearly_in_left_triangle(q, p, r, tan_t),
            );
            assert_eq!(
                PairTest::new(p, q, tan_t).sides(r),
                want,
                "{p:?} {q:?} {r:?}"
            );
            hits[0] += usize::from(want.0);
            hits[1] += usize::from(want.1);
        }
        assert!(hits[0] > 1000 && hits[1] > 1000, "{hits:?}");
    }

    #[test]
    fn matches_brute_force_uniform() {
        for seed in 0..5 {
            let ps = uniform(150, seed);
            same(&diamond_candidates(&ps), &brute(&ps));
        }
    }

    #[test]
    fn matches_brute_force_grid_and_clusters() {
        let mut rng = Pcg64::seed_from_u64(7);
        let mut pts = Vec::new();
        for x in 0..12 {
            for y in 0..9 {
                pts.push(Point::new(x as f64, y as f64));
            }
        }
        let ps = PointSet::new(pts).unwrap();
        let c = diamond_candidates(&ps);
        same(&c, &brute(&ps));
        // No edge passes through a point on the grid.
        for e in &c {
            for (k, &s) in ps.points().iter().enumerate() {
                if k != e.a() && k != e.b() {
                    assert!(!point_in_segment_interior(ps.p(e.a()), ps.p(e.b()), s));
                }
            }
        }
        let mut pts = Vec::new();
        for c in 0..4 {
            let (cx, cy) = (rng.random::<f64>() * 1e4, rng.random::<f64>() * 1e4);
            for _ in 0..60 {
                pts.push(Point::new(
                    cx + rng.random::<f64>() * 10.0,
                    cy + rng.random::<f64>() * 10.0 + c as f64,
                ));
            }
        }
        let ps = PointSet::new(pts).unwrap();
        same(&diamond_candidates(&ps), &brute(&ps));
    }

    /// Boundary-heavy and uneven sets (every point near the hull of a thin
    /// strip, a dense cluster in a sparse background): the sector reach,
    /// the bisection of boundary bins and the skipping of settled subtrees
    /// and points all matter there.
    #[test]
    fn matches_brute_force_strip_and_cluster_in_background() {
        let mut rng = Pcg64::seed_from_u64(21);
        let strip: Vec<Point> = (0..400)
            .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 15.0))
            .collect();
        let ps = PointSet::new(strip).unwrap();
        same(&diamond_candidates(&ps), &brute(&ps));
        let mut pts: Vec<Point> = (0..150)
            .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
            .collect();
        for _ in 0..250 {
            pts.push(Point::new(
                400.0 + rng.random::<f64>() * 8.0,
                600.0 + rng.random::<f64>() * 8.0,
            ));
        }
        let ps = PointSet::new(pts).unwrap();
        same(&diamond_candidates(&ps), &brute(&ps));
    }

    #[test]
    fn same_edges_whatever_the_thread_count() {
        let ps = uniform(3000, 5);
        let on = |t: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
                .install(|| diamond_candidates(&ps))
        };
        let one = on(1);
        assert_eq!(one, on(3));
        assert_eq!(one, on(2));
    }

    #[test]
    fn contains_hull_and_delaunay_is_not_required() {
        let ps = uniform(200, 11);
        let c = diamond_candidates(&ps);
        for e in hull_edges(&ps) {
            assert!(c.binary_search(&e).is_ok());
        }
        // Far fewer than all pairs on uniform points.
        assert!(c.len() < 20 * ps.len(), "{} candidates", c.len());
    }
}

#[cfg(test)]
mod timing {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;
    #[test]
    #[ignore]
    fn time_diamond() {
        for &n in &[1000usize, 10_000, 100_000] {
            let mut rng = Pcg64::seed_from_u64(1);
            let ps = PointSet::new(
                (0..n)
                    .map(|_| Point::new(rng.random::<f64>(), rng.random::<f64>()))
                    .collect(),
            )
            .unwrap();
            let t = std::time::Instant::now();
            let c = diamond_candidates(&ps);
            eprintln!(
                "n={n} edges={} per point {:.2} in {:?}",
                c.len(),
                c.len() as f64 / n as f64,
                t.elapsed()
            );
        }
    }
}
