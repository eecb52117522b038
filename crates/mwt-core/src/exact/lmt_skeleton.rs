//! The LMT-skeleton (Dickerson, Keil & Montague 1997; the edge-elimination
//! loop of Beirouti & Snoeyink 1998).
//!
//! An edge e = pq is *locally minimal* with respect to two empty triangles
//! pqr (left) and pqs (right) built from remaining edges if the quadrilateral
//! prqs is not strictly convex, or it is and w(pq) <= w(rs). Every minimum
//! weight triangulation is locally minimal (a flip would lighten it), so an
//! edge without such a pair of triangles is in no MWT and is eliminated;
//! eliminating it kills its triangles, and the other sides of those are
//! checked again, until no edge changes state. The remaining edges that no
//! other remaining edge crosses are in every MWT: the skeleton.
//!
//! Only single edge weights are compared, so the argument holds for any
//! weight that increases with length (here Euclidean and squared length,
//! both compared through the squared length). The comparison keeps the edge
//! when the squared lengths are within a relative 1e-12 of each other:
//! rounding can only keep an edge too many, never remove one.

use super::empty_triangles::EmptyTriangles;
use super::graph::CandidateGraph;
use crate::geometry::points::{Edge, Point};
use crate::geometry::predicates::{orient, segments_conflict};
use crate::index::range_grid::RangeGrid;
use rayon::prelude::*;
use std::cmp::Ordering;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering as AtomicOrdering};

/// State of the candidate edges after the elimination loop.
#[derive(Debug, Clone)]
pub struct Skeleton {
    /// Edge is still possible (not eliminated).
    pub alive: Vec<bool>,
    /// Edge is in every MWT (alive and crossed by no alive edge).
    pub certain: Vec<bool>,
    /// Support checks done by the loop (for statistics).
    pub checks: usize,
}

/// Run the elimination loop to its fixed point, then find the certain edges.
/// `fixed[e]` marks edges that are never eliminated (the convex hull edges).
/// The triangles are dropped before the crossing test (memory peak); of `g`
/// only the edge list is used.
pub fn lmt_skeleton(
    pts: &[Point],
    g: &CandidateGraph,
    tris: EmptyTriangles,
    fixed: &[bool],
    grid: &RangeGrid,
) -> Skeleton {
    let m = g.edges.len();
    let mut alive = vec![true; m];
    // Queued for the next round (a set: flags raised in parallel).
    let queued: Vec<AtomicBool> = (0..m).map(|_| AtomicBool::new(false)).collect();
    // Cached supporting pair (left triangle, right triangle) per edge, as
    // left << 32 | right; each edge's entry is written by its own check only.
    let support: Vec<AtomicU64> = (0..m).map(|_| AtomicU64::new(u64::MAX)).collect();
    // Triangles with a dead side (set between rounds, when the side dies).
    let tri_dead: Vec<AtomicBool> = (0..tris.len()).map(|_| AtomicBool::new(false)).collect();
    let tri_alive = |t: u32| !tri_dead[t as usize].load(AtomicOrdering::Relaxed);
    // Does the support `sp` (left << 32 | right) use triangle `t`? No
    // support (u64::MAX: fixed edges, and edges not checked yet) uses none:
    // no triangle id is u32::MAX.
    assert!(tris.len() < u32::MAX as usize, "too many empty triangles");
    let uses = |sp: u64, t: u32| (sp >> 32) as u32 == t || sp as u32 == t;
    let mut checks = 0usize;
    // Rounds: every queued edge is checked against the alive set at the
    // start of the round (in parallel), then the unsupported ones are
    // eliminated together and the other sides of their triangles queued.
    // An edge without support w.r.t. a superset of the final alive set has
    // none w.r.t. the final set, so this reaches the same (unique, greatest)
    // fixed point as the one-at-a-time worklist, whatever the thread count.
    let mut round: Vec<u32> = (0..m as u32).filter(|&e| !fixed[e as usize]).collect();
    while !round.is_empty() {
        let mut tr = std::time::Instant::now();
        // The alive set changes only after the whole round.
        // Per edge of the round: 0 = cached support still alive, 1 = new
        // support found, 2 = none (eliminated).
        let outcome: Vec<u8> = round
            .par_iter()
            .with_min_len(256)
            .map_init(Vec::new, |left, &e| {
                let e = e as usize;
                queued[e].store(false, AtomicOrdering::Relaxed);
                let sp = support[e].load(AtomicOrdering::Relaxed);
                let (t1, t2) = ((sp >> 32) as u32, sp as u32);
                if sp != u64::MAX && tri_alive(t1) && tri_alive(t2) {
                    return 0;
                }
                match find_support(pts, g, &tris, &tri_alive, e, left) {
                    Some((t1, t2)) => {
                        let v = u64::from(t1) << 32 | u64::from(t2);
                        support[e].store(v, AtomicOrdering::Relaxed);
                        1
                    }
                    None => 2,
                }
            })
            .collect();
        super::stage("round checks", &mut tr);
        let done = outcome.par_iter().filter(|&&o| o != 0).count();
        let dead: Vec<u32> = round
            .par_iter()
            .zip(&outcome)
            .filter_map(|(&e, &o)| (o == 2).then_some(e))
            .collect();
        drop(outcome);
        checks += done;
        for &e in &dead {
            alive[e as usize] = false;
            // A dead edge has no support (so no triangle's death queues it).
            support[e as usize].store(u64::MAX, AtomicOrdering::Relaxed);
        }
        super::stage("round r-dead", &mut tr);
        // The triangles of the dead edges die; the other sides of each
        // triangle dying now (not before: those were handled when it died)
        // whose cached support uses it are queued, each once (the flags
        // are a set): every alive edge has a support after the first
        // round, and it stays valid until one of its two triangles dies.
        // Supports name alive edges only: the fixed edges have none, the
        // dead ones lost theirs.
        let notify = |e: u32, push: &mut dyn FnMut(u32)| {
            for side in 0..2 {
                for &t in tris.on_side(e as usize, side) {
                    // (Two threads may both handle a triangle whose two
                    // sides die together: they raise the same flags.)
                    let flag = &tri_dead[t as usize];
                    if flag.load(AtomicOrdering::Relaxed) {
                        continue;
                    }
                    flag.store(true, AtomicOrdering::Relaxed);
                    for s in tris.sides(t as usize) {
                        let q = &queued[s as usize];
                        if uses(support[s as usize].load(AtomicOrdering::Relaxed), t)
                            && !q.load(AtomicOrdering::Relaxed)
                            && !q.swap(true, AtomicOrdering::Relaxed)
                        {
                            push(s);
                        }
                    }
                }
            }
        };
        // The next round in edge order: from the flags when many edges
        // died (a scan of all flags is cheaper than a sort), else collected
        // and sorted.
        let next: Vec<u32> = if dead.len() * 16 > m / 8 {
            dead.par_iter()
                .with_min_len(256)
                .for_each(|&e| notify(e, &mut |_| {}));
            (0..m as u32)
                .into_par_iter()
                .with_min_len(4096)
                .filter(|&e| queued[e as usize].load(AtomicOrdering::Relaxed))
                .collect()
        } else {
            let mut next: Vec<u32> = dead
                .par_iter()
                .with_min_len(256)
                .fold(Vec::new, |mut acc, &e| {
                    notify(e, &mut |s| acc.push(s));
                    acc
                })
                .reduce(Vec::new, |mut a, b| {
                    a.extend(b);
                    a
                });
            next.par_sort_unstable();
            next
        };
        super::stage("round rest", &mut tr);
        if std::env::var_os("MWT_STAGES").is_some() {
            eprintln!(
                "round {} done {} dead {} next {}",
                round.len(),
                done,
                dead.len(),
                next.len()
            );
        }
        round = next;
    }
    let mut ts = std::time::Instant::now();
    drop((tris, queued, support, tri_dead));
    super::stage("lmt drop", &mut ts);
    // Candidate edges pass through no input point, so two of them that
    // share an end cannot overlap: such pairs need no test.
    let certain = uncrossed_in(pts, &g.edges, &alive, grid, None, true);
    super::stage("lmt crossing", &mut ts);
    Skeleton {
        alive,
        certain,
        checks,
    }
}

/// A pair of alive triangles (left, right) of edge `e` w.r.t. which it is
/// locally minimal. `left` is scratch space (the alive left triangles).
fn find_support(
    pts: &[Point],
    g: &CandidateGraph,
    tris: &EmptyTriangles,
    tri_alive: &impl Fn(u32) -> bool,
    e: usize,
    left: &mut Vec<(u32, Point)>,
) -> Option<(u32, u32)> {
    let Edge(a, b) = g.edges[e];
    let (pa, pb) = (pts[a as usize], pts[b as usize]);
    let d_ab = pa.dist2(pb);
    // Alive left triangles with their apexes.
    left.clear();
    for &t in tris.on_side(e, 0) {
        if tri_alive(t) {
            left.push((t, pts[tris.apex(g, t as usize, e as u32) as usize]));
        }
    }
    if left.is_empty() {
        return None;
    }
    for &t2 in tris.on_side(e, 1) {
        if !tri_alive(t2) {
            continue;
        }
        let s = pts[tris.apex(g, t2 as usize, e as u32) as usize];
        for &(t1, r) in left.iter() {
            if locally_minimal(pa, pb, r, s, d_ab) {
                return Some((t1, t2));
            }
        }
    }
    None
}

/// Is ab (squared length `d_ab`) locally minimal in the quadrilateral with
/// r left and s right of it? Conservative in rounding (keeps the edge).
#[inline]
fn locally_minimal(a: Point, b: Point, r: Point, s: Point, d_ab: f64) -> bool {
    let oa = orient(r, s, a);
    let ob = orient(r, s, b);
    let convex = oa != Ordering::Equal && ob != Ordering::Equal && oa != ob;
    !convex || d_ab <= r.dist2(s) * (1.0 + 1e-12)
}

/// An alive edge for the crossing test: its ends (indices and points), its
/// level and its cell rectangle at that level, in one record (one memory
/// access per pair).
#[derive(Clone, Copy)]
struct Segment {
    p: Point,
    q: Point,
    ends: [u32; 2],
    /// Cells [x0, x1, y0, y1] under the box at level `level`.
    rect: [u32; 4],
    level: u32,
}

/// A segment at level l spans at most this many cells per axis there.
const LEVEL_SPAN: u32 = 4;

/// The length-graded segment grid: level l has cells 2^l times the base
/// grid's (cell (ix, iy) of the base grid is (ix >> l, iy >> l) at level l),
/// and each segment is registered at the lowest level where its box spans
/// at most [`LEVEL_SPAN`] cells per axis, so long segments (between
/// clusters) occupy a few coarse cells instead of many fine ones.
struct Levels {
    /// Cells per row at each level.
    nx: Vec<usize>,
    /// Index of each level's first cell in the cell lists.
    first: Vec<usize>,
}

impl Levels {
    /// The levels over `grid`; only the base level if not `graded`.
    fn new(grid: &RangeGrid, graded: bool) -> Self {
        let (mut nx, mut ny, mut first) = (vec![grid.nx], vec![grid.ny], vec![0]);
        while graded && (nx[nx.len() - 1] > 1 || ny[ny.len() - 1] > 1) {
            let l = nx.len();
            first.push(first[l - 1] + nx[l - 1] * ny[l - 1]);
            nx.push(nx[l - 1].div_ceil(2));
            ny.push(ny[l - 1].div_ceil(2));
        }
        let l = nx.len();
        first.push(first[l - 1] + nx[l - 1] * ny[l - 1]);
        Levels { nx, first }
    }
    fn cells(&self) -> usize {
        self.first[self.nx.len()]
    }
    /// The level of a segment with base cells `r`, and its cells there.
    fn place(&self, r: [u32; 4]) -> (u32, [u32; 4]) {
        let mut l = 0;
        loop {
            let s = r.map(|c| c >> l);
            if (s[1] - s[0] < LEVEL_SPAN && s[3] - s[2] < LEVEL_SPAN) || l + 1 == self.nx.len() {
                return (l as u32, s);
            }
            l += 1;
        }
    }
}

/// `certain[e]`: alive and crossed by no other alive edge. Length-graded
/// segment grid ([`Levels`]): every alive edge is registered in the cells
/// under its bounding box at its level. A segment k meets the segments j of
/// its own level with j > k and all segments of the levels above it, in the
/// cells of that level under its box; a pair is tested once, in the lowest
/// cell common to both boxes at the higher of the two levels (two segments
/// that meet have overlapping boxes, and the cell of a coordinate is
/// monotone in it, so their cell ranges overlap).
///
/// The levels are used only when the base grid alone would register more
/// than [`GRADED_FROM`] cells per segment on average (long segments, as
/// between clusters); otherwise (uniform points) one level is faster.
pub fn uncrossed(pts: &[Point], edges: &[Edge], alive: &[bool], grid: &RangeGrid) -> Vec<bool> {
    uncrossed_in(pts, edges, alive, grid, None, false)
}

/// Mean base-grid cells per segment above which [`uncrossed`] grades.
const GRADED_FROM: u64 = 16;

/// [`uncrossed`], with the choice of levels forced by `graded` if given.
/// With `through_free` (the caller's promise: no edge passes through an
/// input point, as for candidate edges), two edges that share an end are
/// not tested: they could only meet by overlapping along a line, and then
/// the longer one would pass through the far end of the shorter.
fn uncrossed_in(
    pts: &[Point],
    edges: &[Edge],
    alive: &[bool],
    grid: &RangeGrid,
    graded: Option<bool>,
    through_free: bool,
) -> Vec<bool> {
    let m = edges.len();
    let mut tu = std::time::Instant::now();
    // Alive edges, compacted: index k <-> edge ids[k].
    let ids: Vec<u32> = (0..m as u32)
        .into_par_iter()
        .filter(|&e| alive[e as usize])
        .collect();
    let mut segs: Vec<Segment> = ids
        .par_iter()
        .with_min_len(4096)
        .map(|&e| {
            let e = edges[e as usize];
            Segment {
                p: pts[e.a()],
                q: pts[e.b()],
                ends: [e.0, e.1],
                rect: cell_rect(pts, grid, &e),
                level: 0,
            }
        })
        .collect();
    let graded = graded.unwrap_or_else(|| {
        let area = |r: [u32; 4]| u64::from(r[1] - r[0] + 1) * u64::from(r[3] - r[2] + 1);
        let cells: u64 = segs.par_iter().map(|sg| area(sg.rect)).sum();
        cells > GRADED_FROM * segs.len() as u64
    });
    let levels = Levels::new(grid, graded);
    if graded {
        segs.par_iter_mut().with_min_len(4096).for_each(|sg| {
            (sg.level, sg.rect) = levels.place(sg.rect);
        });
    }
    // The levels that hold segments (the others are skipped).
    let mut used = vec![false; levels.nx.len()];
    for sg in &segs {
        used[sg.level as usize] = true;
    }
    super::stage("x segs", &mut tu);
    assert!(
        segs.len() <= SEGMENT as usize,
        "crossing test: more than 2^30 segments"
    );
    let (start, items) = cell_lists(&levels, &segs);
    super::stage("x lists", &mut tu);
    // Each cell list is increasing in k. Pairs in parallel over k; a
    // crossing marks both (the marks are a set: deterministic).
    let crossed: Vec<AtomicBool> = (0..ids.len()).map(|_| AtomicBool::new(false)).collect();
    segs.par_iter()
        .enumerate()
        .with_min_len(1024)
        .for_each(|(k, sk)| {
            let (p, q) = (sk.p, sk.q);
            let (lx, hx, ly, hy) = (p.x.min(q.x), p.x.max(q.x), p.y.min(q.y), p.y.max(q.y));
            let levels_up = used.iter().enumerate().skip(sk.level as usize);
            for l in levels_up.filter(|&(_, &u)| u).map(|(l, _)| l) {
                let shift = l as u32 - sk.level;
                let r = sk.rect.map(|c| c >> shift);
                for iy in r[2]..=r[3] {
                    for ix in r[0]..=r[1] {
                        let c = levels.first[l] + iy as usize * levels.nx[l] + ix as usize;
                        let cell = &items[start[c] as usize..start[c + 1] as usize];
                        let from = if shift == 0 {
                            cell.partition_point(|&j| (j & SEGMENT) as usize <= k)
                        } else {
                            0
                        };
                        // The pair is tested in the lowest cell common to
                        // both rectangles: (max of the first columns, max
                        // of the first rows), i.e. this cell is the first
                        // column of one of them and the first row of one.
                        let (col_k, row_k) = (ix == r[0], iy == r[2]);
                        for &item in &cell[from..] {
                            if !((col_k || item & FIRST_COLUMN != 0)
                                && (row_k || item & FIRST_ROW != 0))
                            {
                                continue; // tested in another cell
                            }
                            let j = item & SEGMENT;
                            let sj = &segs[j as usize];
                            let (u, v) = (sj.p, sj.q);
                            if hx < u.x.min(v.x)
                                || u.x.max(v.x) < lx
                                || hy < u.y.min(v.y)
                                || u.y.max(v.y) < ly
                            {
                                continue; // disjoint boxes: disjoint segments
                            }
                            let shared = sk.ends[0] == sj.ends[0]
                                || sk.ends[0] == sj.ends[1]
                                || sk.ends[1] == sj.ends[0]
                                || sk.ends[1] == sj.ends[1];
                            if through_free && shared {
                                continue;
                            }
                            if segments_conflict(
                                (sk.ends[0] as usize, p),
                                (sk.ends[1] as usize, q),
                                (sj.ends[0] as usize, u),
                                (sj.ends[1] as usize, v),
                            ) {
                                crossed[k].store(true, AtomicOrdering::Relaxed);
                                crossed[j as usize].store(true, AtomicOrdering::Relaxed);
                            }
                        }
                    }
                }
            }
        });
    super::stage("x pairs", &mut tu);
    drop(segs);
    let mut certain = vec![false; m];
    for (k, &e) in ids.iter().enumerate() {
        certain[e as usize] = !crossed[k].load(AtomicOrdering::Relaxed);
    }
    certain
}

/// Flag of a cell-list item: the cell is in the first column of the
/// segment's cell rectangle (at its level).
const FIRST_COLUMN: u32 = 1 << 31;
/// Flag of a cell-list item: the cell is in the first row of its rectangle.
const FIRST_ROW: u32 = 1 << 30;
/// The segment index of a cell-list item.
const SEGMENT: u32 = FIRST_ROW - 1;

/// The segments of each cell of every level (compressed rows `start`,
/// `items`: segment index | [`FIRST_COLUMN`] | [`FIRST_ROW`]), each list
/// increasing in the segment index. Built in parallel over bands of cells:
/// each band counts and fills only its own cells, scanning all segments in
/// order (a segment's cells in one row of its level are consecutive).
fn cell_lists(levels: &Levels, segs: &[Segment]) -> (Vec<u32>, Vec<u32>) {
    let nc = levels.cells();
    let bands = rayon::current_num_threads().clamp(1, nc.max(1));
    let band = nc.div_ceil(bands).max(1);
    // Calls f(first, last, flags) for the runs of cells (global indices,
    // half open) of segment `sg` within [lo, hi); `flags` are the item's
    // flag bits in the run's first cell (the others have no FIRST_COLUMN).
    let runs = |sg: &Segment, lo: usize, hi: usize, f: &mut dyn FnMut(usize, usize, u32)| {
        let l = sg.level as usize;
        let r = sg.rect;
        for iy in r[2] as usize..=r[3] as usize {
            let row = levels.first[l] + iy * levels.nx[l];
            let first = row + r[0] as usize;
            let (a, b) = (first.max(lo), (row + r[1] as usize + 1).min(hi));
            if a < b {
                let mut flags = if iy == r[2] as usize { FIRST_ROW } else { 0 };
                if a == first {
                    flags |= FIRST_COLUMN;
                }
                f(a, b, flags);
            }
        }
    };
    let mut start = vec![0u32; nc + 1];
    start[1..]
        .par_chunks_mut(band)
        .enumerate()
        .for_each(|(b, cnt)| {
            let lo = b * band;
            let hi = lo + cnt.len();
            for sg in segs {
                runs(sg, lo, hi, &mut |a, z, _| {
                    for c in &mut cnt[a - lo..z - lo] {
                        *c += 1;
                    }
                });
            }
        });
    for c in 0..nc {
        start[c + 1] += start[c];
    }
    let mut items = vec![0u32; start[nc] as usize];
    {
        // The bands' item ranges are disjoint and consecutive.
        let mut rest = &mut items[..];
        let mut parts: Vec<(usize, &mut [u32])> = Vec::new();
        for lo in (0..nc).step_by(band) {
            let hi = (lo + band).min(nc);
            let (part, tail) = rest.split_at_mut((start[hi] - start[lo]) as usize);
            parts.push((lo, part));
            rest = tail;
        }
        let start = &start;
        parts.par_iter_mut().for_each(|(lo, part)| {
            let lo = *lo;
            let hi = (lo + band).min(nc);
            let base = start[lo];
            let mut fill: Vec<u32> = start[lo..hi].iter().map(|&s| s - base).collect();
            for (k, sg) in segs.iter().enumerate() {
                runs(sg, lo, hi, &mut |a, z, flags| {
                    let (first, rest) = fill[a - lo..z - lo].split_first_mut().expect("a < z");
                    part[*first as usize] = k as u32 | flags;
                    *first += 1;
                    for f in rest {
                        part[*f as usize] = k as u32 | (flags & FIRST_ROW);
                        *f += 1;
                    }
                });
            }
        });
    }
    (start, items)
}

/// The grid cells under the bounding box of segment `e`: [x0, x1, y0, y1].
#[inline]
fn cell_rect(pts: &[Point], grid: &RangeGrid, e: &Edge) -> [u32; 4] {
    let (p, q) = (pts[e.a()], pts[e.b()]);
    [
        grid.ix(p.x.min(q.x)) as u32,
        grid.ix(p.x.max(q.x)) as u32,
        grid.iy(p.y.min(q.y)) as u32,
        grid.iy(p.y.max(q.y)) as u32,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::points::PointSet;
    use crate::geometry::predicates::{edges_conflict, point_in_segment_interior};
    use crate::test_support::{lattice, uniform};
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// The segment grid finds exactly the alive edges that no other alive
    /// edge crosses or touches (against all pairs), for 1 to 3 threads (the
    /// cell lists are built in bands of grid rows, one per thread). Also
    /// without the tests of edges that share an end (`through_free`) where
    /// no edge passes through a point.
    #[test]
    fn uncrossed_equals_all_pairs_for_any_thread_count() {
        // Two tight clusters far apart: long edges between them (levels).
        let clusters = PointSet::new(
            (0..90)
                .map(|i| {
                    let (c, t) = ((i % 2) as f64 * 1000.0, i as f64 * 0.7);
                    Point::new(
                        c + t.cos() * (1.0 + i as f64 * 0.05),
                        c + t.sin() * (1.0 + i as f64 * 0.05),
                    )
                })
                .collect(),
        )
        .unwrap();
        for (ps, seed) in [(uniform(80, 1), 1u64), (lattice(7), 2), (clusters, 3)] {
            let pts = ps.points();
            let n = pts.len() as u32;
            let mut rng = Pcg64::seed_from_u64(seed);
            let edges: Vec<Edge> = (0..n)
                .flat_map(|a| (a + 1..n).map(move |b| Edge(a, b)))
                .filter(|_| rng.random::<f64>() < 0.15)
                .collect();
            let alive: Vec<bool> = edges.iter().map(|_| rng.random::<f64>() < 0.5).collect();
            let through_free = edges.iter().all(|e| {
                (0..pts.len()).all(|k| !point_in_segment_interior(pts[e.a()], pts[e.b()], pts[k]))
            });
            assert_eq!(
                through_free,
                seed != 2,
                "only the lattice has collinear points"
            );
            let meets = |e: Edge, f: Edge| edges_conflict(pts, e, f);
            let expected: Vec<bool> = (0..edges.len())
                .map(|i| {
                    alive[i]
                        && (0..edges.len())
                            .all(|j| j == i || !alive[j] || !meets(edges[i], edges[j]))
                })
                .collect();
            assert!(
                expected.iter().any(|&c| c) && expected.iter().zip(&alive).any(|(&c, &a)| a && !c)
            );
            let grid = RangeGrid::new(pts, 1.0);
            for threads in 1..=3 {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                for graded in [None, Some(false), Some(true)] {
                    let got =
                        pool.install(|| uncrossed_in(pts, &edges, &alive, &grid, graded, false));
                    assert_eq!(got, expected, "{threads} threads, graded {graded:?}");
                    let fast =
                        pool.install(|| uncrossed_in(pts, &edges, &alive, &grid, graded, true));
                    if through_free {
                        assert_eq!(fast, expected, "{threads} threads, graded {graded:?}");
                    }
                }
            }
        }
    }

    /// `through_free` is a promise: two edges that share an end and overlap
    /// (one through the other's far end) are found without it, missed with
    /// it (so the candidate property it relies on matters).
    #[test]
    fn overlapping_edges_with_a_shared_end_need_the_full_test() {
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(1.0, 1.0),
        ];
        let edges = [Edge(0, 1), Edge(0, 2), Edge(1, 3)];
        let alive = [true; 3];
        let grid = RangeGrid::new(&pts, 1.0);
        let full = uncrossed_in(&pts, &edges, &alive, &grid, None, false);
        assert_eq!(full, [false, false, false]);
        let fast = uncrossed_in(&pts, &edges, &alive, &grid, None, true);
        assert_eq!(
            fast,
            [true, false, false],
            "edge 0 meets only edge 1, at their shared end"
        );
    }
}
