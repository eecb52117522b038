//! The construction graph of ACO-MWT: the fixed start S_0 (the RNG, §IV) and
//! the candidate edges an ant can still add to it, with their mutual
//! conflicts as compact adjacency lists.
//!
//! Every ant starts from the same S_0, so an edge that conflicts with an RNG
//! edge can never be added and is dropped once per instance. What remains
//! ("free" edges) is small (about 10n for uniform points) and the per-ant
//! work touches only it.
//!
//! - [`ConstructionGraph::all`]: every usable point pair. The free pairs and
//!   their conflicts are found directly (`free_candidates`: grid walks
//!   against the start edges, then a sweep over the free pairs), or, with
//!   no start edge, taken from the exact all-pairs [`CrossingTable`]; the
//!   same graph either way. Feasibility is exact and an ant always ends
//!   with a triangulation (a maximal set of non-crossing segments none of
//!   which passes through a point is one).
//! - [`ConstructionGraph::local`]: Delaunay edges plus each point's k nearest
//!   neighbours; conflicts found with a uniform grid; memory O(n k). An ant
//!   may end with faces its candidates cannot triangulate; it is then
//!   completed by a constrained Delaunay triangulation (see `build_solution`).

use crate::aco::crossing::{pair_count, CrossingTable, MAX_TABLE_BYTES};
use crate::aco::free_candidates::{self, passes_through_point};
use crate::error::MwtResult;
use crate::geometry::hull::triangulation_edge_count;
use crate::geometry::points::{BBox, Edge, Point, PointSet};
use crate::geometry::predicates::edges_conflict;
use crate::index::neighbour_grid::NeighbourGrid;
use crate::triangulation::delaunay::delaunay;
use crate::triangulation::incidence::Incidence;
use std::collections::HashMap;

/// Start edges, candidate edges, conflicts and incidences of one instance.
#[derive(Debug, Clone)]
pub struct ConstructionGraph {
    n: usize,
    /// S_0: the start edges (the RNG by default), sorted.
    pub start: Vec<Edge>,
    /// Candidate edges: usable, not in S_0, conflicting with no S_0 edge.
    /// Numbered along a Z-order curve of their midpoints (see `rank`).
    pub edges: Vec<Edge>,
    conflict_off: Vec<u32>,
    conflict: Vec<u32>,
    /// point -> (candidate id, other endpoint)
    incident_off: Vec<u32>,
    incident: Vec<(u32, u32)>,
    /// Edges of every triangulation: 3n - 3 - h.
    pub target: usize,
    /// True if S_0 plus candidates always complete to a triangulation.
    pub exact: bool,
    /// Delaunay edges (for tau0 and the completion).
    pub delaunay: Vec<Edge>,
    lookup: HashMap<Edge, u32>,
    /// Conflicts as bitsets over the candidates (row-major, `row_words` per
    /// row) when that takes at most [`DENSE_ROWS_MAX_BYTES`]; faster than the
    /// lists for the all-pairs set.
    dense: Vec<u64>,
    row_words: usize,
    /// Per dense row: [first, last + 1) non-zero word.
    span: Vec<(u32, u32)>,
    /// rank[c]: position of candidate c in `Edge` order; by_rank its inverse.
    rank: Vec<u32>,
    by_rank: Vec<u32>,
}

/// Interleave the bits of x and y (16 bits each): the Z-order key.
fn morton(x: u32, y: u32) -> u32 {
    fn spread(mut v: u32) -> u32 {
        v &= 0xffff;
        v = (v | (v << 8)) & 0x00ff_00ff;
        v = (v | (v << 4)) & 0x0f0f_0f0f;
        v = (v | (v << 2)) & 0x3333_3333;
        v = (v | (v << 1)) & 0x5555_5555;
        v
    }
    spread(x) | (spread(y) << 1)
}

/// Above this share of the n(n-1)/2 pairs free, [`ConstructionGraph::all`]
/// uses the crossing table: the direct path's sweep is quadratic in the free
/// pairs. Measured 2026-12-24 (uniform points, sparse random start sets):
/// direct and table cost the same at about 0.3 (n = 80, 250), the direct
/// path 2.5-3x slower at 0.7-0.8 and 10-60x faster at 0.05-0.1 (RNG).
pub const FREE_SHARE_FOR_TABLE: f64 = 1.0 / 3.0;

/// Largest dense conflict-row matrix built (bytes).
pub const DENSE_ROWS_MAX_BYTES: usize = 64 << 20;

impl ConstructionGraph {
    /// All pairs, exact feasibility, after the non-crossing `start` edges
    /// (sorted; see [`super::start`]). The free pairs and their conflicts are
    /// found directly ([`Self::from_free`]) unless the start edges leave
    /// more than a third of the pairs free (always without start edges):
    /// then the all-pairs [`CrossingTable`] is faster (see
    /// [`FREE_SHARE_FOR_TABLE`]) and is used if it fits its size limit. The
    /// same graph either way.
    pub fn all(ps: &PointSet, start: Vec<Edge>) -> MwtResult<Self> {
        let n = ps.len();
        if !start.is_empty() {
            let free = free_candidates::free_pairs(ps.points(), &start);
            let many = free.len() as f64 > FREE_SHARE_FOR_TABLE * pair_count(n) as f64;
            if !many || CrossingTable::bytes_for(n) > MAX_TABLE_BYTES {
                return Ok(Self::from_free_pairs(ps, start, free));
            }
        }
        let table = CrossingTable::new(ps)?;
        Self::from_table(ps, &table, start)
    }

    /// As [`Self::all`] without the table: the free pairs
    /// ([`free_candidates::free_pairs`]) and their mutual conflicts, found
    /// by a sweep over their bounding boxes (exact: conflicting segments'
    /// boxes overlap, see the `free_candidates` module doc).
    pub fn from_free(ps: &PointSet, start: Vec<Edge>) -> Self {
        let free = free_candidates::free_pairs(ps.points(), &start);
        Self::from_free_pairs(ps, start, free)
    }

    fn from_free_pairs(ps: &PointSet, start: Vec<Edge>, free: Vec<Edge>) -> Self {
        let pairs = free_candidates::conflicting_pairs(ps.points(), &free);
        let (conflict_off, conflict) = conflict_lists(free.len(), &pairs);
        Self::assemble(ps, start, free, conflict_off, conflict, true)
    }

    /// As [`Self::all`] with a table already built for `ps`.
    pub fn from_table(ps: &PointSet, table: &CrossingTable, start: Vec<Edge>) -> MwtResult<Self> {
        let m = table.pairs();
        let words = table.words_per_row();
        let mut blocked: Vec<u64> = table.unusable_bits().to_vec();
        for &e in &start {
            let id = table.id(e);
            blocked[id / 64] |= 1 << (id % 64);
            for (b, r) in blocked.iter_mut().zip(table.row(id)) {
                *b |= r;
            }
        }
        // Candidate mask and the id maps.
        let mut cand_of = vec![u32::MAX; m];
        let mut edges = Vec::new();
        let mut mask = vec![0u64; words];
        for id in 0..m {
            if blocked[id / 64] >> (id % 64) & 1 == 0 {
                cand_of[id] = edges.len() as u32;
                edges.push(table.edge(id));
                mask[id / 64] |= 1 << (id % 64);
            }
        }
        let mut conflict_off = Vec::with_capacity(edges.len() + 1);
        let mut conflict = Vec::new();
        conflict_off.push(0);
        for &e in &edges {
            for (w, (&r, &k)) in table.row(table.id(e)).iter().zip(&mask).enumerate() {
                let mut x = r & k;
                while x != 0 {
                    let f = w * 64 + x.trailing_zeros() as usize;
                    x &= x - 1;
                    conflict.push(cand_of[f]);
                }
            }
            conflict_off.push(conflict.len() as u32);
        }
        Ok(Self::assemble(
            ps,
            start,
            edges,
            conflict_off,
            conflict,
            true,
        ))
    }

    /// Delaunay edges plus the k nearest neighbours of every point.
    pub fn local(ps: &PointSet, k: usize, start: Vec<Edge>) -> MwtResult<Self> {
        let pts = ps.points();
        let grid = NeighbourGrid::new(pts);
        let mut pool: Vec<Edge> = delaunay(ps)?;
        for i in 0..ps.len() {
            for j in grid.k_nearest(pts, i, k) {
                pool.push(Edge::new(i as u32, j as u32));
            }
        }
        Self::from_pool(ps, pool, start)
    }

    /// The edges passing the diamond test (`crate::exact::diamond`, a necessary
    /// condition for the Euclidean MWT) plus the Delaunay edges.
    pub fn diamond(ps: &PointSet, start: Vec<Edge>) -> MwtResult<Self> {
        let mut pool = crate::exact::diamond::diamond_candidates(ps);
        pool.extend(delaunay(ps)?);
        Self::from_pool(ps, pool, start)
    }

    /// Restricted candidates from any pool of point pairs; sparse conflict
    /// lists found through a uniform grid.
    pub fn from_pool(ps: &PointSet, mut pool: Vec<Edge>, start: Vec<Edge>) -> MwtResult<Self> {
        let pts = ps.points();
        let grid = NeighbourGrid::new(pts);
        pool.sort_unstable();
        pool.dedup();
        // Drop start edges and edges through a third point.
        let start_set: std::collections::HashSet<Edge> = start.iter().copied().collect();
        pool.retain(|e| !start_set.contains(e) && !passes_through_point(&grid, pts, *e));
        // Segments: start edges first (ids 0..s), then the pool.
        let s = start.len();
        let segs: Vec<Edge> = start.iter().chain(pool.iter()).copied().collect();
        let pairs = conflicting_pairs(&grid, pts, &segs);
        let mut dead = vec![false; pool.len()];
        for &(x, y) in &pairs {
            // x < y; a start edge never conflicts with another start edge.
            if (x as usize) < s {
                dead[y as usize - s] = true;
            }
        }
        let mut new_id = vec![u32::MAX; pool.len()];
        let mut edges = Vec::new();
        for (i, e) in pool.iter().enumerate() {
            if !dead[i] {
                new_id[i] = edges.len() as u32;
                edges.push(*e);
            }
        }
        let kept: Vec<(u32, u32)> = pairs
            .iter()
            .filter(|&&(x, _)| (x as usize) >= s)
            .map(|&(x, y)| (new_id[x as usize - s], new_id[y as usize - s]))
            .filter(|&(a, b)| a != u32::MAX && b != u32::MAX)
            .collect();
        let (conflict_off, conflict) = conflict_lists(edges.len(), &kept);
        Ok(Self::assemble(
            ps,
            start,
            edges,
            conflict_off,
            conflict,
            false,
        ))
    }

    /// Renumber the candidates (given in `Edge` order) along a Z-order curve
    /// of their midpoints, so that an edge's conflicts (all nearby) get nearby
    /// ids and its dense conflict row a short non-zero span; then build the
    /// incidences and rows.
    fn assemble(
        ps: &PointSet,
        start: Vec<Edge>,
        sorted: Vec<Edge>,
        sorted_off: Vec<u32>,
        sorted_conflict: Vec<u32>,
        exact: bool,
    ) -> Self {
        let pts = ps.points();
        let bb = BBox::of(pts);
        let (x0, y0) = (bb.x0, bb.y0);
        let (w, h) = bb.extent();
        let (sx, sy) = (65535.0 / w, 65535.0 / h);
        let key = |e: &Edge| {
            let (p, q) = (pts[e.a()], pts[e.b()]);
            let gx = ((0.5 * (p.x + q.x) - x0) * sx).clamp(0.0, 65535.0) as u32;
            let gy = ((0.5 * (p.y + q.y) - y0) * sy).clamp(0.0, 65535.0) as u32;
            morton(gx, gy)
        };
        let mut by_rank: Vec<u32> = (0..sorted.len() as u32).collect();
        // by_rank[new id] = old id (= rank in Edge order) for now.
        by_rank.sort_by_key(|&r| (key(&sorted[r as usize]), r));
        let rank: Vec<u32> = by_rank.clone();
        let mut new_of = vec![0u32; sorted.len()];
        for (new, &old) in rank.iter().enumerate() {
            new_of[old as usize] = new as u32;
        }
        let edges: Vec<Edge> = rank.iter().map(|&old| sorted[old as usize]).collect();
        let mut conflict_off = Vec::with_capacity(edges.len() + 1);
        let mut conflict = Vec::with_capacity(sorted_conflict.len());
        conflict_off.push(0);
        for &old in &rank {
            let (a, b) = (
                sorted_off[old as usize] as usize,
                sorted_off[old as usize + 1] as usize,
            );
            let mut l: Vec<u32> = sorted_conflict[a..b]
                .iter()
                .map(|&f| new_of[f as usize])
                .collect();
            l.sort_unstable();
            conflict.extend_from_slice(&l);
            conflict_off.push(conflict.len() as u32);
        }
        let mut g = Self::assemble_numbered(ps, start, edges, conflict_off, conflict, exact);
        g.rank = rank;
        g.by_rank = new_of;
        g
    }

    fn assemble_numbered(
        ps: &PointSet,
        start: Vec<Edge>,
        edges: Vec<Edge>,
        conflict_off: Vec<u32>,
        conflict: Vec<u32>,
        exact: bool,
    ) -> Self {
        let n = ps.len();
        // (candidate, neighbour) per point: the incidence with its pairs swapped
        let Incidence { start: deg, adj } = Incidence::new(n, &edges);
        let incident: Vec<(u32, u32)> = adj.into_iter().map(|(v, c)| (c, v)).collect();
        let lookup = edges
            .iter()
            .enumerate()
            .map(|(c, &e)| (e, c as u32))
            .collect();
        let k = edges.len();
        let row_words = k.div_ceil(64);
        let mut dense = Vec::new();
        let mut span = Vec::new();
        if k * row_words * 8 <= DENSE_ROWS_MAX_BYTES {
            dense = vec![0u64; k * row_words];
            for c in 0..k {
                let list = &conflict[conflict_off[c] as usize..conflict_off[c + 1] as usize];
                for &f in list {
                    dense[c * row_words + f as usize / 64] |= 1 << (f % 64);
                }
                // lists are sorted: the first and last give the non-zero words
                span.push(match (list.first(), list.last()) {
                    (Some(&lo), Some(&hi)) => (lo / 64, hi / 64 + 1),
                    _ => (0, 0),
                });
            }
        }
        ConstructionGraph {
            n,
            target: triangulation_edge_count(ps),
            delaunay: delaunay(ps).unwrap_or_default(),
            start,
            edges,
            conflict_off,
            conflict,
            incident_off: deg,
            incident,
            exact,
            lookup,
            dense,
            row_words,
            span,
            rank: Vec::new(),
            by_rank: Vec::new(),
        }
    }

    #[inline]
    pub fn n(&self) -> usize {
        self.n
    }
    /// Number of candidate edges.
    #[inline]
    pub fn len(&self) -> usize {
        self.edges.len()
    }
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }
    /// Candidate ids conflicting with candidate `c`.
    #[inline]
    pub fn conflicts(&self, c: usize) -> &[u32] {
        &self.conflict[self.conflict_off[c] as usize..self.conflict_off[c + 1] as usize]
    }
    /// Candidate `c`'s conflicts as a bitset over the candidates, if dense
    /// rows were built: (first word index, the non-zero span of the row).
    #[inline]
    pub fn conflict_row(&self, c: usize) -> Option<(usize, &[u64])> {
        if self.dense.is_empty() {
            None
        } else {
            let (lo, hi) = self.span[c];
            let base = c * self.row_words;
            Some((
                lo as usize,
                &self.dense[base + lo as usize..base + hi as usize],
            ))
        }
    }
    /// Position of candidate `c` in `Edge` order.
    #[inline]
    pub fn rank(&self, c: usize) -> usize {
        self.rank[c] as usize
    }
    /// The candidate at position `r` of `Edge` order.
    #[inline]
    pub fn by_rank(&self, r: usize) -> usize {
        self.by_rank[r] as usize
    }
    /// (candidate id, other endpoint) for the candidates at point `p`.
    #[inline]
    pub fn incident(&self, p: usize) -> &[(u32, u32)] {
        &self.incident[self.incident_off[p] as usize..self.incident_off[p + 1] as usize]
    }
    /// Candidate id of an edge, if it is a candidate.
    #[inline]
    pub fn candidate_id(&self, e: Edge) -> Option<u32> {
        self.lookup.get(&e).copied()
    }
    /// Heap bytes held (approximate).
    pub fn bytes(&self) -> usize {
        (self.start.len() + self.edges.len() + self.delaunay.len()) * 8
            + (self.conflict_off.len() + self.conflict.len() + self.incident_off.len()) * 4
            + self.incident.len() * 8
            + self.lookup.len() * 16
            + self.dense.len() * 8
    }
}

/// Sorted adjacency lists (offsets, ids) of k segments from conflicting pairs.
fn conflict_lists(k: usize, pairs: &[(u32, u32)]) -> (Vec<u32>, Vec<u32>) {
    let mut lists: Vec<Vec<u32>> = vec![Vec::new(); k];
    for &(a, b) in pairs {
        lists[a as usize].push(b);
        lists[b as usize].push(a);
    }
    let mut conflict_off = Vec::with_capacity(k + 1);
    let mut conflict = Vec::new();
    conflict_off.push(0);
    for mut l in lists {
        l.sort_unstable();
        conflict.extend_from_slice(&l);
        conflict_off.push(conflict.len() as u32);
    }
    (conflict_off, conflict)
}

/// All pairs (x < y) of conflicting segments, found through the grid cells
/// their bounding boxes cover. Sorted, no duplicates.
fn conflicting_pairs(grid: &NeighbourGrid, pts: &[Point], segs: &[Edge]) -> Vec<(u32, u32)> {
    let cells = grid.nx * grid.ny;
    let mut members: Vec<Vec<u32>> = vec![Vec::new(); cells];
    for (s, e) in segs.iter().enumerate() {
        let (p, q) = (pts[e.a()], pts[e.b()]);
        let (x0, y0) = grid.cell_xy(Point::new(p.x.min(q.x), p.y.min(q.y)));
        let (x1, y1) = grid.cell_xy(Point::new(p.x.max(q.x), p.y.max(q.y)));
        for y in y0..=y1 {
            for x in x0..=x1 {
                members[y * grid.nx + x].push(s as u32);
            }
        }
    }
    let mut pairs = Vec::new();
    for list in &members {
        for (i, &s) in list.iter().enumerate() {
            for &t in &list[i + 1..] {
                let (e, f) = (segs[s as usize], segs[t as usize]);
                if edges_conflict(pts, e, f) {
                    pairs.push((s.min(t), s.max(t)));
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}
