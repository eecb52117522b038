//! The explicit diamond test of one pair pq: is a point clearly inside
//! each of its two triangles, or on the open segment? Over the grid cells
//! or the tree nodes under the triangles still open.

use super::REL_EPS;
use crate::exact::kd_tree::{KdTree, Node};
use crate::geometry::points::Point;
use crate::geometry::predicates::point_in_segment_interior;
use crate::index::range_grid::RangeGrid;

/// Is `r` clearly (beyond rounding) strictly inside the isosceles triangle on
/// the left of p->q with base angle slightly below `DIAMOND_ANGLE`?
/// Conservative: a point near the boundary counts as outside.
#[inline]
pub(super) fn clearly_in_left_triangle(p: Point, q: Point, r: Point, tan_t: f64) -> bool {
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
pub(super) struct PairTest {
    pub(super) p: Point,
    pub(super) q: Point,
    pub(super) ux: f64,
    pub(super) uy: f64,
    /// REL_EPS |pq|, as `clearly_in_left_triangle` computes it.
    pub(super) eps_u: f64,
    pub(super) tan_t: f64,
}

/// A lazily computed margin REL_EPS |pq| |v| with its cheap bounds.
pub(super) struct Margin {
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) eps_u: f64,
    pub(super) vx: f64,
    pub(super) vy: f64,
    pub(super) exact: Option<f64>,
}

impl Margin {
    #[inline]
    pub(super) fn new(eps_u: f64, vx: f64, vy: f64) -> Self {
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
    pub(super) fn exact(&mut self) -> f64 {
        *self
            .exact
            .get_or_insert_with(|| self.eps_u * (self.vx * self.vx + self.vy * self.vy).sqrt())
    }
    /// x > eps.
    #[inline]
    pub(super) fn above(&mut self, x: f64) -> bool {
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
    pub(super) fn below(&mut self, x: f64, t: f64) -> bool {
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
    pub(super) fn new(p: Point, q: Point, tan_t: f64) -> Self {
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
    pub(super) fn sides(&self, r: Point) -> (bool, bool) {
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

/// Does r lie on the open segment pq? A float filter first: only
/// near-collinear points get the exact test.
#[inline]
pub(super) fn on_open_segment(p: Point, q: Point, r: Point) -> bool {
    let cross = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
    let scale = (q.x - p.x).abs().max((q.y - p.y).abs()) * (r.x - p.x).abs().max((r.y - p.y).abs());
    cross.abs() <= 1e-12 * scale && point_in_segment_interior(p, q, r)
}

/// Which triangles of a pair pq are already known to hold a point
/// clearly inside (from the witness bins: a side is killed there beyond its
/// kill distance), so the explicit test need not look for one.
#[derive(Clone, Copy, Default)]
pub(super) struct Known {
    /// The triangle on the left of p->q.
    pub(super) left: bool,
    /// The triangle on the right of p->q.
    pub(super) right: bool,
}

/// The explicit diamond test of pq (tree indices): false if pq passes
/// through a point or if both triangles clearly contain a point (a side in
/// `known` counts as holding one). Only the triangles not in `known` are
/// searched (the segment pq is a side of each, so the search also sees the
/// points on it). Short pairs: over the grid cells under the box of those
/// triangles; long pairs: over the tree nodes that meet each of them, so a
/// long edge costs the points near its diamond, not those of its box.
pub(super) fn survives_explicit(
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
            (lx, ly, hx, hy) = (
                lx.min(apex.x),
                ly.min(apex.y),
                hx.max(apex.x),
                hy.max(apex.y),
            );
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
pub(super) fn survives_in_box(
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
pub(super) enum Side {
    /// A point lies on the open segment pq.
    Through,
    /// A point lies clearly inside the triangle.
    Full,
    /// Neither.
    Empty,
}

/// Scan the triangle a, b, apex (ccw) on the left of a->b, where {a, b} are
/// the points `ends` of the pair, over the tree nodes that meet it.
pub(super) fn scan_side(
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
