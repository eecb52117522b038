//! The diamond test: a necessary condition for an edge of the Euclidean MWT.
//!
//! Das & Joseph (1989) showed that if both isosceles triangles with base pq
//! and base angle pi/8 contain points, pq is in no minimum weight
//! triangulation; Drysdale, McElfresh & Snoeyink (2001) raised the base angle
//! to pi/4.6 (about 39.13 degrees). An edge pq survives if at least one of its
//! two triangles is empty. The test is for the Euclidean weight only.
//!
//! Implementation (near O(n log n) on uniform points): a bucket grid; for each
//! point p the cells are visited in rings of growing Chebyshev distance.
//! Every point r seen so far is a *witness*: in polar coordinates (d, phi)
//! around p it lies strictly inside the left triangle of every edge pq whose
//! direction alpha satisfies 0 < phi - alpha < theta and whose length exceeds
//! d / sin(theta) (the angle at q is below theta once
//! |pq| > d sin(beta + theta) / sin(theta), beta = phi - alpha), and likewise
//! on the right for 0 < alpha - phi < theta. Directions are cut into angular
//! bins; a bin is *dead* beyond the larger of its left and right witness
//! distances. The ring search stops once every bin is dead (or leaves the
//! bounding box) beyond the radius that has been searched completely, so the
//! unseen points q need no test. Seen pairs get the explicit test.
//!
//! Conservative: every margin (angles, lengths, the inside test) errs on the
//! side of keeping an edge. Edges through a third input point are dropped
//! (no triangulation contains them). All convex hull edges are included.

use crate::geometry::hull::hull_edges;
use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::predicates::point_in_segment_interior;
use crate::index::range_grid::RangeGrid;
use std::f64::consts::PI;

/// Base angle of the diamond test (Drysdale, McElfresh & Snoeyink): pi/4.6.
pub const DIAMOND_ANGLE: f64 = PI / 4.6;

const BINS: usize = 64;
const BIN_W: f64 = 2.0 * PI / BINS as f64;
/// Angular safety margin (radians), far above atan2's rounding.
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

/// Diamond-test survivors of all pairs, plus all convex hull edges, sorted.
/// Never contains an edge that passes through a third input point.
pub fn diamond_candidates(ps: &PointSet) -> Vec<Edge> {
    diamond_candidates_with_angle(ps, DIAMOND_ANGLE)
}

/// As [`diamond_candidates`] with another base angle in (0, pi/2) (a smaller
/// angle keeps more edges; pi/8 is Das & Joseph's original test).
pub fn diamond_candidates_with_angle(ps: &PointSet, theta: f64) -> Vec<Edge> {
    let pts = ps.points();
    let n = pts.len();
    let grid = RangeGrid::new(pts, 1.0);
    // Shrink the angle a little: a smaller diamond is conservative.
    let theta = theta * (1.0 - 1e-9);
    let tan_t = theta.tan();
    let factor = witness_factors(theta);
    let cmin = grid.cmin();
    let max_ring = grid.nx.max(grid.ny);
    let mut out: Vec<Edge> = Vec::new();
    let mut seen: Vec<u32> = Vec::new();
    let mut polar: Vec<(f64, f64)> = Vec::new();
    let mut pending: Vec<Vec<(u32, f64, f64)>> = vec![Vec::new(); BINS];
    let mut left = [f64::INFINITY; BINS];
    let mut right = [f64::INFINITY; BINS];
    let mut reach = [0.0f64; BINS];
    for p_idx in 0..n {
        let p = pts[p_idx];
        left.fill(f64::INFINITY);
        right.fill(f64::INFINITY);
        for (b, r) in reach.iter_mut().enumerate() {
            *r = sector_reach(&grid, p, b as f64 * BIN_W, (b + 1) as f64 * BIN_W);
        }
        seen.clear();
        polar.clear();
        let (pix, piy) = (grid.ix(p.x) as isize, grid.iy(p.y) as isize);
        let mut next_refine: isize = 8;
        let mut settled = [false; BINS];
        for k in 0..=max_ring as isize {
            // Far out (only points near the boundary get here) skip points
            // whose whole neighbourhood of bins (+-(theta + a bin)) is settled:
            // they are neither needed as witnesses nor as partners q.
            let skip_settled = k >= 8;
            for_ring(&grid, pix, piy, k, |i| {
                if skip_settled {
                    let r = pts[i as usize];
                    let mut a = (r.y - p.y).atan2(r.x - p.x);
                    if a < 0.0 {
                        a += 2.0 * PI;
                    }
                    let lo = floor_i((a - theta - BIN_W - 1e-6) / BIN_W);
                    let hi = floor_i((a + theta + BIN_W + 1e-6) / BIN_W);
                    if (lo..=hi).all(|b| settled[b.rem_euclid(BINS as i64) as usize]) {
                        return;
                    }
                }
                if i as usize != p_idx {
                    seen.push(i);
                    polar.push(add_witness(
                        p,
                        pts[i as usize],
                        theta,
                        &factor,
                        &mut left,
                        &mut right,
                    ));
                }
            });
            // All points at distance < k * cmin have now been seen.
            let searched = k as f64 * cmin;
            // The bisecting check costs O(seen): run it on a geometric
            // schedule of rings (6, 8, 11, 15, ...) so its total stays linear.
            let refine_now = k >= next_refine;
            if refine_now {
                next_refine = (k * 4 / 3).max(k + 1);
            }
            // A bin once settled stays settled: reach is fixed and the kill
            // distances only shrink as witnesses are added.
            let mut done = true;
            for b in 0..BINS {
                if settled[b] {
                    continue;
                }
                let ok = reach[b] < searched
                    || left[b].max(right[b]) < searched
                    || (refine_now && {
                        let lo = b as f64 * BIN_W;
                        let wit: Vec<(f64, f64)> = polar
                            .iter()
                            .copied()
                            .filter(|&(phi, _)| wrap(phi - lo).abs() <= BIN_W + theta + 1e-6)
                            .collect();
                        interval_done(&grid, p, lo, BIN_W, searched, &wit, theta, 4)
                    });
                if ok {
                    settled[b] = true;
                } else {
                    done = false;
                    break;
                }
            }
            if done {
                break;
            }
        }
        // Pairs pq (q > p) not killed by the coarse bins, grouped per bin.
        for v in pending.iter_mut() {
            v.clear();
        }
        for (k, &q_idx) in seen.iter().enumerate() {
            if (q_idx as usize) < p_idx {
                continue;
            }
            let (ang, len) = polar[k];
            let b = ((ang / BIN_W) as usize).min(BINS - 1);
            let lo = b as f64 * BIN_W;
            let hi = lo + BIN_W;
            if ang > lo + ANG_EPS && ang < hi - ANG_EPS && len > left[b].max(right[b]) {
                continue;
            }
            pending[b].push((q_idx, ang, len));
        }
        for (b, qs) in pending.iter().enumerate() {
            if qs.is_empty() {
                continue;
            }
            let lo = b as f64 * BIN_W;
            let mut keep: Vec<u32> = Vec::new();
            if qs.len() <= REFINE_MIN {
                keep.extend(qs.iter().map(|q| q.0));
            } else {
                // Many pairs left in one bin (typically along the hull): refine
                // the bin with the witnesses that can cover part of it.
                let wit: Vec<(f64, f64)> = polar
                    .iter()
                    .copied()
                    .filter(|&(phi, _)| wrap(phi - lo).abs() <= BIN_W + theta + 1e-6)
                    .collect();
                refine(lo, lo + BIN_W, qs.clone(), &wit, theta, &mut keep);
            }
            for q_idx in keep {
                if survives_explicit(&grid, pts, p_idx, q_idx as usize, tan_t, theta) {
                    out.push(Edge::new(p_idx as u32, q_idx));
                }
            }
        }
    }
    out.extend(hull_edges(ps));
    out.sort_unstable();
    out.dedup();
    out
}

/// Record witness r for point p. On the left it lies strictly inside the
/// triangle of every pq with direction alpha, 0 < beta = phi - alpha < theta,
/// once |pq| > d sin(beta + theta) / sin(theta) (the angle at q is then below
/// theta). Over a bin, beta < (j + 1) * BIN_W for the bin's offset j, and sin
/// is increasing there (beta + theta < pi/2), so `factor[j]` =
/// sin((j + 1) BIN_W + theta) / sin(theta) bounds the ratio. Likewise on the
/// right with beta = alpha - phi.
#[inline]
fn add_witness(
    p: Point,
    r: Point,
    theta: f64,
    factor: &[f64],
    left: &mut [f64; BINS],
    right: &mut [f64; BINS],
) -> (f64, f64) {
    let (dx, dy) = (r.x - p.x, r.y - p.y);
    let len = (dx * dx + dy * dy).sqrt();
    let d = len * (1.0 + REL_EPS);
    let phi = dy.atan2(dx);
    let u = phi / BIN_W;
    // Left: bins [lo, lo + BIN_W] with phi - theta + eps <= lo, lo + BIN_W <= phi - eps.
    let first = ceil_i((phi - theta + ANG_EPS) / BIN_W);
    let last = floor_i((phi - ANG_EPS) / BIN_W) - 1;
    for b in first..=last {
        // beta_max = phi - b * BIN_W; its offset in whole bins:
        let j = (floor_i(u - b as f64).max(0) as usize).min(factor.len() - 1);
        let t = d * factor[j];
        let bb = b.rem_euclid(BINS as i64) as usize;
        if t < left[bb] {
            left[bb] = t;
        }
    }
    // Right: bins with phi + eps <= lo, lo + BIN_W <= phi + theta - eps.
    let first = ceil_i((phi + ANG_EPS) / BIN_W);
    let last = floor_i((phi + theta - ANG_EPS) / BIN_W) - 1;
    for b in first..=last {
        // beta_max = (b + 1) * BIN_W - phi.
        let j = (floor_i((b + 1) as f64 - u).max(0) as usize).min(factor.len() - 1);
        let t = d * factor[j];
        let bb = b.rem_euclid(BINS as i64) as usize;
        if t < right[bb] {
            right[bb] = t;
        }
    }
    (if phi < 0.0 { phi + 2.0 * PI } else { phi }, len)
}

/// Is every direction of [lo, lo + w] settled beyond distance `searched`:
/// the sector leaves the bounding box before, or the witnesses kill it on
/// both sides? Bisects up to `depth` times (used for bins along the
/// boundary, where a whole bin cannot be covered by one witness).
#[allow(clippy::too_many_arguments)]
fn interval_done(
    g: &RangeGrid,
    p: Point,
    lo: f64,
    w: f64,
    searched: f64,
    wit: &[(f64, f64)],
    theta: f64,
    depth: u32,
) -> bool {
    if sector_reach(g, p, lo, lo + w) < searched {
        return true;
    }
    let (lt, rt) = interval_thresholds(lo, lo + w, wit, theta);
    if lt.max(rt) < searched {
        return true;
    }
    depth > 0
        && interval_done(g, p, lo, 0.5 * w, searched, wit, theta, depth - 1)
        && interval_done(g, p, lo + 0.5 * w, 0.5 * w, searched, wit, theta, depth - 1)
}

/// Left and right kill distances of the direction interval [lo, hi]: beyond
/// them every pq with direction in the interval has a witness strictly inside
/// its left (right) triangle. Same bound as [`add_witness`], exact for the interval.
fn interval_thresholds(lo: f64, hi: f64, wit: &[(f64, f64)], theta: f64) -> (f64, f64) {
    let w = hi - lo;
    let sin_t = theta.sin();
    let (mut lt, mut rt) = (f64::INFINITY, f64::INFINITY);
    for &(phi, d) in wit {
        let d = d * (1.0 + REL_EPS);
        let dl = wrap(phi - lo); // beta_max on the left
        if dl >= w + ANG_EPS && dl <= theta - ANG_EPS {
            lt = lt.min(d * (dl + ANG_EPS + theta).min(PI / 2.0).sin() / sin_t * (1.0 + REL_EPS));
        }
        let dr = wrap(hi - phi); // beta_max on the right
        if dr >= w + ANG_EPS && dr <= theta - ANG_EPS {
            rt = rt.min(d * (dr + ANG_EPS + theta).min(PI / 2.0).sin() / sin_t * (1.0 + REL_EPS));
        }
    }
    (lt, rt)
}

/// Bins with at most this many undecided pairs go straight to the explicit test.
const REFINE_MIN: usize = 4;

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

/// Bisect the direction interval [lo, hi]: kill the pairs (q, angle, length)
/// that the witnesses (angle, distance) cover on both sides for every
/// direction of the interval, push the rest to `keep` once few are left.
/// Same bounds as [`add_witness`], evaluated exactly for the interval.
fn refine(
    lo: f64,
    hi: f64,
    qs: Vec<(u32, f64, f64)>,
    wit: &[(f64, f64)],
    theta: f64,
    keep: &mut Vec<u32>,
) {
    let w = hi - lo;
    let (lt, rt) = interval_thresholds(lo, hi, wit, theta);
    let dead = lt.max(rt);
    let rest: Vec<(u32, f64, f64)> = qs
        .into_iter()
        .filter(|&(_, a, len)| {
            let off = wrap(a - lo);
            !(off > ANG_EPS && off < w - ANG_EPS && len > dead)
        })
        .collect();
    if rest.len() <= REFINE_MIN || w < 1e-6 {
        keep.extend(rest.iter().map(|q| q.0));
        return;
    }
    let mid = lo + 0.5 * w;
    let (a, b): (Vec<_>, Vec<_>) = rest
        .into_iter()
        .partition(|&(_, ang, _)| wrap(ang - lo) < 0.5 * w);
    let near = |x: f64, y: f64| -> Vec<(f64, f64)> {
        wit.iter()
            .copied()
            .filter(|&(phi, _)| wrap(phi - x).abs() <= (y - x) + theta + 1e-6)
            .collect()
    };
    if !a.is_empty() {
        refine(lo, mid, a, &near(lo, mid), theta, keep);
    }
    if !b.is_empty() {
        refine(mid, hi, b, &near(mid, hi), theta, keep);
    }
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
fn sector_reach(g: &RangeGrid, p: Point, a0: f64, a1: f64) -> f64 {
    let exit = |a: f64| -> f64 {
        let (c, s) = (a.cos(), a.sin());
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
    };
    let mut r = exit(a0).max(exit(a1));
    for (cx, cy) in [(g.x0, g.y0), (g.x1, g.y0), (g.x1, g.y1), (g.x0, g.y1)] {
        let (dx, dy) = (cx - p.x, cy - p.y);
        if dx == 0.0 && dy == 0.0 {
            continue;
        }
        let mut a = dy.atan2(dx);
        if a < 0.0 {
            a += 2.0 * PI;
        }
        if a >= a0 - 1e-6 && a <= a1 + 1e-6 {
            r = r.max(dx.hypot(dy));
        }
    }
    // Generous margin: exit distances are computed in floating point.
    r * (1.0 + 1e-6) + (g.x1 - g.x0 + g.y1 - g.y0) * 1e-12
}

/// Visit the points of the cells at Chebyshev distance exactly k from (cx, cy).
fn for_ring(g: &RangeGrid, cx: isize, cy: isize, k: isize, mut f: impl FnMut(u32)) {
    let (nx, ny) = (g.nx as isize, g.ny as isize);
    let mut visit = |ix: isize, iy: isize| {
        if ix >= 0 && iy >= 0 && ix < nx && iy < ny {
            for &i in g.cell_items(ix as usize, iy as usize) {
                f(i);
            }
        }
    };
    if k == 0 {
        visit(cx, cy);
        return;
    }
    for ix in cx - k..=cx + k {
        visit(ix, cy - k);
        visit(ix, cy + k);
    }
    for iy in cy - k + 1..=cy + k - 1 {
        visit(cx - k, iy);
        visit(cx + k, iy);
    }
}

/// The explicit diamond test of pq: false if pq passes through a point or if
/// both triangles clearly contain a point.
fn survives_explicit(
    g: &RangeGrid,
    pts: &[Point],
    p_idx: usize,
    q_idx: usize,
    tan_t: f64,
    theta: f64,
) -> bool {
    let (p, q) = (pts[p_idx], pts[q_idx]);
    let (mx, my) = ((p.x + q.x) * 0.5, (p.y + q.y) * 0.5);
    let h = 0.5 * theta.tan() * 1.01;
    let (ox, oy) = (-(q.y - p.y) * h, (q.x - p.x) * h);
    let lx = p.x.min(q.x).min(mx + ox).min(mx - ox);
    let hx = p.x.max(q.x).max(mx + ox).max(mx - ox);
    let ly = p.y.min(q.y).min(my + oy).min(my - oy);
    let hy = p.y.max(q.y).max(my + oy).max(my - oy);
    let mut left_full = false;
    let mut right_full = false;
    let mut through = false;
    g.for_each_in_box(lx, ly, hx, hy, |i| {
        let i = i as usize;
        if through || (left_full && right_full) || i == p_idx || i == q_idx {
            return;
        }
        let r = pts[i];
        // Float filter first: only near-collinear points need the exact test.
        let cross = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
        let scale =
            (q.x - p.x).abs().max((q.y - p.y).abs()) * (r.x - p.x).abs().max((r.y - p.y).abs());
        if cross.abs() <= 1e-12 * scale && point_in_segment_interior(p, q, r) {
            through = true;
            return;
        }
        if !left_full && clearly_in_left_triangle(p, q, r, tan_t) {
            left_full = true;
        } else if !right_full && clearly_in_left_triangle(q, p, r, tan_t) {
            right_full = true;
        }
    });
    !(through || (left_full && right_full))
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
