//! Greedy triangulation (GT): consider the point pairs shortest first and
//! keep a pair if it conflicts with no pair kept so far (a proper crossing,
//! or one segment touching or overlapping the other, see
//! [`crate::geometry::predicates::segments_conflict`]).
//!
//! **Order and ties.** Pairs are ordered by exact squared length
//! ([`crate::geometry::exact_dist::cmp_dist2`]), then by index pair (a, b), a < b,
//! lexicographically. This order is a total order, so the GT is unique.
//!
//! [`greedy_bruteforce`] is the definition, in O(n^3): all pairs sorted,
//! each tested against every kept edge, and also rejected when it passes
//! through a point. [`greedy`] computes the same edge set fast, following
//! the lazy scheme of Dickerson, Drysdale, McElfresh and Welzl, "Fast greedy
//! triangulation algorithms" (Comput. Geom. 8, 1997, Sec. 3: candidate pairs
//! generated in increasing length from a bucket grid, a priority queue, and
//! local compatibility tests):
//!
//! * **Candidate streams.** Each point `p` enumerates the points `q > p` of
//!   a uniform grid ring by ring around its cell. The pairs of ring `r + 1`
//!   are pushed into the global queue only when the queue reaches the lower
//!   bound `(r * cell)^2` of their squared lengths (a "ring event" in the
//!   same queue), so pairs come out in increasing length while only a few
//!   per point are ever generated.
//! * **Exact order on top of a rounded queue.** The queue orders by rounded
//!   squared length. On each pop, every entry within the rounding error of
//!   the minimum is taken out, sorted exactly (length, then index pair), and
//!   the prefix that is certainly smaller than anything left in the queue is
//!   processed; the rest goes back. Exact ties (integer grids) come out as
//!   one batch in index order.
//! * **Closed wedges.** At the time pair (p, q) is processed every kept edge
//!   is no longer than it. If the direction p->q lies strictly between two
//!   consecutive kept neighbours u, w of p, with `orient(p, u, w) > 0` and
//!   u-w kept, then q is outside the triangle p u w (every point of that
//!   triangle other than u, w is strictly nearer to p than max(|pu|, |pw|)),
//!   so p-q crosses u-w: rejected without a search. If p->q has the
//!   direction of a kept neighbour u, then u lies on p-q: rejected. A point
//!   all of whose wedges are closed (a hull point: all but its exterior
//!   wedge) can gain no edge, so its stream stops.
//! * **Grid search.** Otherwise p-q is tested exactly against the kept
//!   edges registered in the grid cells it passes through (the rasterisation
//!   is conservative, so any kept edge touching p-q is found).
//! * **Edges through points** are rejected by the conflict rule alone: if
//!   p-q passes through r, the shorter p-r was kept, or rejected by a kept
//!   edge that then also conflicts with p-q (kept edges never pass through
//!   points, by induction), so p-q conflicts with something kept.
//! * It stops when 3n - 3 - h edges are kept (every triangulation has that
//!   many, and the GT is one).
//! * Engineering: the queue is a monotone bucket queue
//!   ([`crate::triangulation::greedy::bucket_queue`]); pairs at an endpoint already found enclosed
//!   are not pushed; points are relabelled in grid-cell order for memory
//!   locality (ties are still broken by the original labels).

pub mod bucket_queue;

use crate::geometry::exact_dist::{cmp_dist2, dist2, DIST2_RELERR};
use crate::geometry::hull_filter::hull_of_filtered;
use crate::geometry::points::{Edge, Point, PointSet};
use crate::geometry::predicates::{
    cmp_angle, orient, point_in_segment_interior, segments_conflict,
};
use crate::index::segment_grid::SegmentGrid;
use crate::triangulation::greedy::bucket_queue::BucketQueue;
use std::cmp::Ordering;

/// Exact GT order of pairs (a < b in each): squared length, then (a, b).
pub fn cmp_pairs(pts: &[Point], e: Edge, f: Edge) -> Ordering {
    cmp_dist2(pts[e.a()], pts[e.b()], pts[f.a()], pts[f.b()]).then(e.cmp(&f))
}

/// The greedy triangulation by its definition: O(n^2 log n) sort plus
/// O(n^3) tests. For tests and small sets only.
pub fn greedy_bruteforce(ps: &PointSet) -> Vec<Edge> {
    let pts = ps.points();
    let n = pts.len();
    let mut pairs: Vec<Edge> = Vec::with_capacity(n * (n - 1) / 2);
    for a in 0..n as u32 {
        for b in a + 1..n as u32 {
            pairs.push(Edge(a, b));
        }
    }
    pairs.sort_by(|&e, &f| cmp_pairs(pts, e, f));
    let mut kept: Vec<Edge> = Vec::new();
    for e in pairs {
        let (pa, pb) = (pts[e.a()], pts[e.b()]);
        let through =
            (0..n).any(|r| r != e.a() && r != e.b() && point_in_segment_interior(pa, pb, pts[r]));
        if through {
            continue;
        }
        let conflict = kept.iter().any(|f| {
            segments_conflict(
                (e.a(), pa),
                (e.b(), pb),
                (f.a(), pts[f.a()]),
                (f.b(), pts[f.b()]),
            )
        });
        if !conflict {
            kept.push(e);
        }
    }
    kept.sort_unstable();
    kept
}

/// Queue entry: a pair (a, b) or a ring event of point `a` (b has the high
/// bit set and carries the ring to expand). Ordered by rounded key, events
/// before pairs of equal key, then by indices.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Entry {
    key: f64,
    a: u32,
    b: u32,
}

const EVENT: u32 = 1 << 31;

impl Entry {
    #[inline]
    fn is_event(&self) -> bool {
        self.b & EVENT != 0
    }
}

impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        self.key
            .total_cmp(&o.key)
            .then((!self.is_event()).cmp(&!o.is_event()))
            .then(self.a.cmp(&o.a))
            .then(self.b.cmp(&o.b))
    }
}

/// The state of the fast algorithm.
struct Gt<'a> {
    /// The points, relabelled in grid-cell order for memory locality.
    pts: &'a [Point],
    /// Original label of each point: the GT order breaks ties by these.
    orig: &'a [u32],
    grid: SegmentGrid,
    /// Points of each cell (compressed rows).
    cell_start: Vec<u32>,
    cell_pts: Vec<u32>,
    /// Kept neighbours of each point, counter-clockwise by exact angle.
    adj: Vec<Vec<u32>>,
    /// Kept edges and, per cell, the kept edges registered there.
    kept: Vec<Edge>,
    cell_edges: Vec<Vec<u32>>,
    stamp: Vec<u32>,
    query: u32,
    /// Hull predecessor and successor (u32::MAX if not on the hull).
    hull_prev: Vec<u32>,
    hull_next: Vec<u32>,
    /// Points found enclosed (all wedges closed): they gain no more edges.
    /// Enclosure is permanent, so the flag never goes stale.
    done: Vec<bool>,
    queue: BucketQueue<Entry>,
}

impl<'a> Gt<'a> {
    fn new(pts: &'a [Point], orig: &'a [u32]) -> Self {
        let n = pts.len();
        let grid = SegmentGrid::new(pts, n);
        let nc = grid.num_cells();
        let mut cell_start = vec![0u32; nc + 1];
        let cells: Vec<usize> = pts.iter().map(|&p| grid.cell_of(p)).collect();
        for &c in &cells {
            cell_start[c + 1] += 1;
        }
        for c in 0..nc {
            cell_start[c + 1] += cell_start[c];
        }
        let mut fill: Vec<u32> = cell_start[..nc].to_vec();
        let mut cell_pts = vec![0u32; n];
        for (i, &c) in cells.iter().enumerate() {
            cell_pts[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        let hull = hull_of_filtered(pts);
        let mut hull_prev = vec![u32::MAX; n];
        let mut hull_next = vec![u32::MAX; n];
        let h = hull.len();
        for i in 0..h {
            hull_next[hull[i]] = hull[(i + 1) % h] as u32;
            hull_prev[hull[(i + 1) % h]] = hull[i] as u32;
        }
        // Queue buckets: 1/32 of a cell in length, at most ~4n of them.
        let diag2 = (grid.gx as f64 * grid.cell).powi(2) + (grid.gy as f64 * grid.cell).powi(2);
        let width = (grid.cell / 32.0).max(diag2.sqrt() / (4 * n + 16) as f64);
        let queue = BucketQueue::new(width, diag2);
        Gt {
            pts,
            orig,
            grid,
            cell_start,
            cell_pts,
            adj: vec![Vec::new(); n],
            kept: Vec::with_capacity(3 * n),
            cell_edges: vec![Vec::new(); nc],
            stamp: Vec::with_capacity(3 * n),
            query: 0,
            hull_prev,
            hull_next,
            done: vec![false; n],
            queue,
        }
    }

    /// Lower bound (rounded down, with margin) on the squared distance from
    /// a point to any point in a cell at Chebyshev cell distance >= r + 1.
    fn ring_bound(&self, r: usize) -> f64 {
        let d = r as f64 * self.grid.cell * (1.0 - 1e-9) - 2.0 * self.grid.margin();
        if d <= 0.0 {
            0.0
        } else {
            d * d * (1.0 - 1e-9)
        }
    }

    /// Push the pairs (p, q), q > p, of ring `r` around p's cell and the
    /// event for ring r + 1 (if the grid extends that far).
    fn expand(&mut self, p: u32, r: usize) {
        let pp = self.pts[p as usize];
        let (cx, cy) = self.grid.cell_xy(pp);
        let (gx, gy) = (self.grid.gx as isize, self.grid.gy as isize);
        let (cx, cy, ri) = (cx as isize, cy as isize, r as isize);
        let push_cell = |gt: &mut Self, x: isize, y: isize| {
            if x < 0 || y < 0 || x >= gx || y >= gy {
                return;
            }
            let c = (y * gx + x) as usize;
            for k in gt.cell_start[c]..gt.cell_start[c + 1] {
                let q = gt.cell_pts[k as usize];
                if q > p && !gt.done[q as usize] {
                    let key = dist2(pp, gt.pts[q as usize]);
                    gt.queue.push(key, Entry { key, a: p, b: q });
                }
            }
        };
        if ri == 0 {
            push_cell(self, cx, cy);
        } else {
            for x in cx - ri..=cx + ri {
                push_cell(self, x, cy - ri);
                push_cell(self, x, cy + ri);
            }
            for y in cy - ri + 1..cy + ri {
                push_cell(self, cx - ri, y);
                push_cell(self, cx + ri, y);
            }
        }
        let reach = cx.max(gx - 1 - cx).max(cy).max(gy - 1 - cy);
        if ri < reach {
            let key = self.ring_bound(r);
            self.queue.push(
                key,
                Entry {
                    key,
                    a: p,
                    b: EVENT | (r as u32 + 1),
                },
            );
        }
    }

    #[inline]
    fn is_kept(&self, u: u32, w: u32) -> bool {
        let (s, t) = if self.adj[u as usize].len() <= self.adj[w as usize].len() {
            (u, w)
        } else {
            (w, u)
        };
        self.adj[s as usize].contains(&t)
    }

    /// Is the wedge at p from neighbour u counter-clockwise to neighbour w
    /// closed by a kept triangle (or p's exterior hull wedge)?
    #[inline]
    fn wedge_closed(&self, p: u32, u: u32, w: u32, exterior_ok: bool) -> bool {
        if u == w {
            return false;
        }
        if exterior_ok && self.hull_prev[p as usize] == u && self.hull_next[p as usize] == w {
            return true;
        }
        let pts = self.pts;
        orient(pts[p as usize], pts[u as usize], pts[w as usize]) == Ordering::Greater
            && self.is_kept(u, w)
    }

    /// Index in p's neighbour row of the first neighbour counter-clockwise
    /// strictly after direction p->q, or Err if p->q has a neighbour's direction.
    fn locate(&self, p: u32, q: u32) -> Result<usize, ()> {
        let pts = self.pts;
        let o = pts[p as usize];
        let dir = pts[q as usize];
        let row = &self.adj[p as usize];
        let mut i = 0;
        while i < row.len() {
            match cmp_angle(o, pts[row[i] as usize], dir) {
                Ordering::Less => i += 1,
                Ordering::Equal => return Err(()),
                Ordering::Greater => break,
            }
        }
        Ok(i)
    }

    /// Cheap exact rejection at endpoint p of candidate p-q (see module doc).
    fn blocked_at(&self, p: u32, q: u32) -> bool {
        let row = &self.adj[p as usize];
        let deg = row.len();
        if deg == 0 {
            return false;
        }
        match self.locate(p, q) {
            Err(()) => true,
            Ok(i) => {
                if deg < 2 {
                    return false;
                }
                let w = row[i % deg];
                let u = row[(i + deg - 1) % deg];
                self.wedge_closed(p, u, w, false)
            }
        }
    }

    /// Can p gain no more edges (all wedges closed)?
    fn enclosed(&self, p: u32) -> bool {
        let row = &self.adj[p as usize];
        let deg = row.len();
        deg >= 2 && (0..deg).all(|i| self.wedge_closed(p, row[i], row[(i + 1) % deg], true))
    }

    /// Exact test of p-q against the kept edges in the cells it crosses.
    fn conflicts_in_grid(&mut self, p: u32, q: u32) -> bool {
        self.query = self.query.wrapping_add(1);
        if self.query == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.query = 1;
        }
        let pts = self.pts;
        let (pp, pq) = (pts[p as usize], pts[q as usize]);
        let (query, kept, cell_edges, stamp) =
            (self.query, &self.kept, &self.cell_edges, &mut self.stamp);
        let free = self.grid.try_cells_of_segment(pp, pq, |c| {
            for &k in &cell_edges[c] {
                if stamp[k as usize] == query {
                    continue;
                }
                stamp[k as usize] = query;
                let f = kept[k as usize];
                if segments_conflict(
                    (p as usize, pp),
                    (q as usize, pq),
                    (f.a(), pts[f.a()]),
                    (f.b(), pts[f.b()]),
                ) {
                    return false;
                }
            }
            true
        });
        !free
    }

    fn insert_neighbour(&mut self, p: u32, q: u32) {
        let i = self.locate(p, q).expect("kept edges never overlap");
        self.adj[p as usize].insert(i, q);
    }

    fn keep(&mut self, p: u32, q: u32) {
        self.insert_neighbour(p, q);
        self.insert_neighbour(q, p);
        let k = self.kept.len() as u32;
        self.kept.push(Edge::new(p, q));
        self.stamp.push(0);
        let (pp, pq) = (self.pts[p as usize], self.pts[q as usize]);
        let cell_edges = &mut self.cell_edges;
        self.grid
            .cells_of_segment(pp, pq, |c| cell_edges[c].push(k));
    }

    /// Decide pair (p, q), p < q, which is next in the GT order.
    fn process(&mut self, p: u32, q: u32) {
        if self.done[p as usize] || self.done[q as usize] {
            return;
        }
        if self.blocked_at(p, q) || self.blocked_at(q, p) || self.conflicts_in_grid(p, q) {
            return;
        }
        self.keep(p, q);
    }

    fn run(mut self) -> Vec<Edge> {
        let n = self.pts.len();
        let target = 3 * n - 3 - self.hull_prev.iter().filter(|&&x| x != u32::MAX).count();
        for p in 0..n as u32 {
            self.expand(p, 0);
        }
        let mut batch: Vec<Entry> = Vec::new();
        while self.kept.len() < target {
            let Some(top) = self.queue.pop() else {
                break;
            };
            if top.is_event() {
                self.ring_event(top);
                continue;
            }
            // Everything within rounding error of the minimum.
            let limit = top.key * (1.0 + 10.0 * DIST2_RELERR);
            batch.clear();
            batch.push(top);
            while let Some(e) = self.queue.peek() {
                if e.key > limit {
                    break;
                }
                self.queue.pop();
                if e.is_event() {
                    self.ring_event(e);
                } else {
                    batch.push(e);
                }
            }
            if batch.len() == 1 {
                self.process(top.a, top.b);
                continue;
            }
            let pts = self.pts;
            let orig = self.orig;
            let label = |e: &Entry| Edge::new(orig[e.a as usize], orig[e.b as usize]);
            batch.sort_by(|x, y| {
                cmp_dist2(
                    pts[x.a as usize],
                    pts[x.b as usize],
                    pts[y.a as usize],
                    pts[y.b as usize],
                )
                .then(label(x).cmp(&label(y)))
            });
            // Entries left in the queue have a rounded key > limit, so an
            // exact length > limit / (1 + RELERR); a batch entry is certainly
            // below that if its rounded key < limit * (1 - 3 RELERR).
            let certain = limit * (1.0 - 3.0 * DIST2_RELERR);
            let mut done = 0;
            for &e in batch.iter() {
                if e.key >= certain || self.kept.len() >= target {
                    break;
                }
                self.process(e.a, e.b);
                done += 1;
            }
            if done == 0 && self.kept.len() < target {
                // Only when squared lengths underflow to zero (coordinates
                // closer than ~1e-160): keep making progress.
                self.process(batch[0].a, batch[0].b);
                done = 1;
            }
            for &e in &batch[done..] {
                self.queue.push(e.key, e);
            }
        }
        let orig = self.orig;
        let mut kept: Vec<Edge> = self
            .kept
            .iter()
            .map(|e| Edge::new(orig[e.a()], orig[e.b()]))
            .collect();
        kept.sort_unstable();
        kept
    }

    fn ring_event(&mut self, e: Entry) {
        if self.enclosed(e.a) {
            self.done[e.a as usize] = true;
        } else {
            self.expand(e.a, (e.b & !EVENT) as usize);
        }
    }
}

/// The greedy triangulation of `ps` (edges sorted by index pair); equal to
/// [`greedy_bruteforce`].
pub fn greedy(ps: &PointSet) -> Vec<Edge> {
    let pts = ps.points();
    // Relabel in row-major grid-cell order: neighbours in the plane become
    // neighbours in memory. Ties are still broken by the original labels.
    let grid = SegmentGrid::new(pts, pts.len());
    let mut order: Vec<u32> = (0..pts.len() as u32).collect();
    order.sort_by_cached_key(|&i| (grid.cell_of(pts[i as usize]), i));
    let local: Vec<Point> = order.iter().map(|&i| pts[i as usize]).collect();
    Gt::new(&local, &order).run()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::uniform;
    use crate::triangulation::validate::validate;

    #[test]
    fn matches_bruteforce_on_uniform_and_grid() {
        for seed in 0..20 {
            let ps = uniform(3 + seed as usize * 3, seed);
            assert_eq!(greedy(&ps), greedy_bruteforce(&ps), "seed {seed}");
        }
        let ps = PointSet::new(crate::test_support::grid(6, 5)).unwrap();
        let gt = greedy(&ps);
        assert_eq!(gt, greedy_bruteforce(&ps));
        assert!(validate(&ps, &gt).valid);
    }

    #[test]
    fn valid_on_larger_uniform_sets() {
        for (n, seed) in [(200, 1), (2000, 2)] {
            let ps = uniform(n, seed);
            let gt = greedy(&ps);
            let r = validate(&ps, &gt);
            assert!(
                r.valid,
                "n={n}: {:?}",
                &r.problems[..r.problems.len().min(5)]
            );
        }
    }
}
