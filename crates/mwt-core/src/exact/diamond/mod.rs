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
use crate::exact::kd_tree::{KdTree, LEAF};
use crate::geometry::hull::hull_edges;
use crate::geometry::points::{BBox, Edge, Point, PointSet};
use crate::index::range_grid::RangeGrid;
use rayon::prelude::*;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

mod bins;
mod boundary;
mod near;
mod pair_test;
#[cfg(test)]
mod tests;

use bins::{bins_of_t, tix, Bins, NO_BIN, NT, NTP, SIDE_BINS, T0, TARGET};
use boundary::{box_corners, exit_distance, interval_done, reach_from, wrap, KillTable};
use near::{Near, NearPoint, NearPoints, NEAR_EPS};
pub(crate) use pair_test::box_meets_triangle;
use pair_test::{survives_explicit, Known};

/// Base angle of the diamond test (Drysdale, McElfresh & Snoeyink): pi/4.6.
pub const DIAMOND_ANGLE: f64 = PI / 4.6;

const BINS: usize = 64;
const BIN_W: f64 = 2.0 * PI / BINS as f64;
/// 1 / BIN_W: bin numbers by a product (its rounding, like that of the
/// angles, is far inside `ANG_EPS`).
const INV_BIN_W: f64 = BINS as f64 / (2.0 * PI);
/// Buckets of [`NearPoints`]: 16 of 4 bins each (22.5 degrees).
const BUCKETS: usize = 16;
const BINS_PER_BUCKET: i64 = (BINS / BUCKETS) as i64;
/// Angular safety margin (radians), far above the error of [`fast_atan2`] (1e-15).
const ANG_EPS: f64 = 1e-9;
/// Relative safety margin on lengths and on the inside test.
const REL_EPS: f64 = 1e-9;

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
                for (t, &reach_b) in reach_t.iter().enumerate() {
                    let (l, r) = (sc.left[t], sc.right[t]);
                    let dead = (reach_b < searched2) | (l.max(r) < searched2);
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
                    Near::Killed => continue,
                    Near::Found(f) => {
                        found = f;
                        if (!found.left && complete(&sc.left))
                            || (!found.right && complete(&sc.right))
                        {
                            out.push(Edge::new(p_idx as u32, q_idx));
                            continue;
                        }
                    }
                    Near::Crowded => {}
                }
            }
            if survives_explicit(tree, &self.grid, p_idx, q_idx as usize, self.tan_t, found) {
                out.push(Edge::new(p_idx as u32, q_idx));
            }
        }
    }
}
