//! Independent triangulation validator.
//!
//! [`validate`] decides whether an edge list is a triangulation of a point
//! set (of its convex hull, every point a vertex) without trusting whoever
//! produced it. Every geometric decision is an exact predicate: Shewchuk's
//! `orient2d` (through [`crate::geometry::predicates::orient`]) and comparisons of
//! coordinates. It runs in O(m log m) for m edges.
//!
//! # What is checked
//!
//! 1. Indices are in `0..n`, no edge joins a point to itself, no edge is
//!    listed twice.
//! 2. The edges at every vertex are sorted by exact angle (half-plane test on
//!    the signs of the coordinate differences, then `orient`). Two edges at a
//!    vertex with the same direction overlap: the nearer endpoint lies on the
//!    longer edge (reported as an edge through a point).
//! 3. Every point has an edge and the graph is connected.
//! 4. The faces of the embedding given by this angular order are traced
//!    (the face left of half-edge u->v continues with v->w, w the clockwise
//!    neighbour of u around v). The face left of the hull edge
//!    `hull[0] -> hull[h-1]` must be the hull boundary, collinear boundary
//!    points included, traversed clockwise; every other face must be a
//!    triangle (a, b, c) with `orient(a, b, c) > 0`.
//! 5. Euler: `n - E + F = 2`.
//! 6. Consequences that are reported separately because they are the
//!    useful diagnostics: the edge count is `3n - 3 - h`, the hull edges are
//!    present, the triangle areas sum to the hull area.
//!
//! # Why 1-5 imply a triangulation (no crossings, no edge through a point)
//!
//! By 3 and 5 the rotation system (the angular order) is a connected
//! embedding of genus 0, so gluing its faces along the edges gives a sphere.
//! Remove the outer face: the remaining triangles form a closed disk `D`
//! whose boundary is the outer face, a simple cycle (it is the hull sequence,
//! whose vertices are distinct). Map `D` to the plane linearly on each
//! triangle, `f: D -> H` (H the hull; triangles of input points lie in the
//! convex H). `f` is a local homeomorphism:
//! * inside a triangle, because every triangle is non-degenerate;
//! * across an interior edge, because the edge is traversed in opposite
//!   directions by two counter-clockwise triangles, so they lie on opposite
//!   sides of it;
//! * at a vertex, because the face angles there are exactly the wedges
//!   between consecutive neighbours in the angular order (each face angle of
//!   a ccw triangle is < pi and is the ccw wedge from the next to the previous
//!   neighbour), which tile the full turn exactly once; at a hull vertex the
//!   outer face takes the exterior wedge (from its hull predecessor to its
//!   hull successor), so the triangles tile the interior angle once.
//!
//! `f` maps the boundary cycle bijectively onto the hull boundary and the
//! interior of `D` into the interior of H (an interior point mapped onto the
//! hull boundary would have a whole neighbourhood mapped around it, partly
//! outside H). So `f` restricted to the interiors is a proper local
//! homeomorphism, i.e. a finite covering, of the simply connected interior of
//! H: a homeomorphism. Hence the triangles have disjoint interiors and cover
//! H, no two edges cross, and no vertex lies inside an edge or a triangle; as
//! every input point is a vertex (3), the edges triangulate the point set.
//! Conversely a triangulation passes 1-5. The area comparison is then
//! redundant; it is a floating-point cross-check (see [`AREA_RTOL`]).
//!
//! When anything fails, a grid-bucketed search with exact predicates names
//! crossing pairs and edges through points (work-bounded; see
//! [`CONFLICT_SEARCH_BUDGET`]).

use crate::geometry::hull_filter::hull_of_filtered;
use crate::geometry::points::{sort_edges, Edge, Point, PointSet};
use crate::geometry::predicates::SegmentRelation;
use crate::geometry::predicates::{
    cmp_angle, orient_value, point_in_segment_interior, segment_relation,
};
use crate::geometry::weight::Neumaier;
use crate::index::segment_grid::SegmentGrid;
use crate::triangulation::incidence::Incidence;
use std::borrow::Cow;
use std::cmp::Ordering;
use std::collections::HashSet;
use std::fmt;

/// Relative tolerance of the area cross-check. Each triangle's doubled area
/// is the adaptive `orient2d` value, whose absolute error is at most about
/// `3.3e-16 * (|dx1*dy2| + |dy1*dx2|)` (Shewchuk's `ccwerrboundA`); the
/// Neumaier sums add about `2 * eps` of the summed magnitudes. Comparing
/// against `AREA_RTOL * (sum of those magnitudes + hull area)` leaves a
/// factor ~1000 of slack over the rigorous bound while still flagging any
/// gap or overlap larger than ~1e-12 of the total. The exact checks carry
/// the proof; this one only corroborates it.
pub const AREA_RTOL: f64 = 1e-12;

/// At most this many problems are listed; the rest are counted in
/// [`Problem::More`].
pub const MAX_LISTED_PROBLEMS: usize = 100;

/// Upper bound on (segment, cell) registrations plus exact tests in the
/// diagnostic conflict search; beyond it the search stops and says so.
pub const CONFLICT_SEARCH_BUDGET: usize = 50_000_000;

/// From this many points on, [`validate`] relabels the points in grid-cell
/// order first. Below it the points and rows fit in the L2 cache and the
/// relabelling costs more than it saves (measured with
/// `examples/validate_speed.rs`: ~15 % slower at n = 160..500 with it,
/// break-even near 8000, ~15 % faster at 30000).
pub const RELABEL_MIN_POINTS: usize = 8192;

/// One thing wrong with a purported triangulation, naming what and where.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// Input edge number `k` references a point outside `0..n`.
    EdgeOutOfRange { k: usize, a: u32, b: u32, n: usize },
    /// Input edge number `k` joins point `a` to itself.
    SelfLoop { k: usize, a: u32 },
    /// Edge `e` is listed `count` times.
    DuplicateEdge { e: Edge, count: usize },
    /// The number of (listed) edges differs from 3n - 3 - h.
    WrongEdgeCount { got: usize, expected: usize },
    /// The interiors of `e` and `f` cross.
    Crossing { e: Edge, f: Edge },
    /// Point `p` lies in the relative interior of edge `e` (this includes
    /// collinear overlapping edges).
    EdgeThroughPoint { e: Edge, p: u32 },
    /// Point `p` has no edge.
    IsolatedPoint { p: u32 },
    /// The edges form `components` connected components (isolated points count).
    Disconnected { components: usize },
    /// The hull boundary edge `e` (between consecutive hull points) is missing.
    MissingHullEdge { e: Edge },
    /// The face left of the hull edge is not the hull boundary.
    OuterFaceNotHull {
        expected_len: usize,
        got_len: usize,
        first: Vec<u32>,
    },
    /// A bounded face with `len` sides (first vertices listed) is not a triangle.
    NonTriangularFace { len: usize, first: Vec<u32> },
    /// A triangular face that is clockwise or flat.
    NotCounterClockwise { tri: [u32; 3] },
    /// Euler's formula fails: the edges cannot be drawn without crossing
    /// in the order their directions give.
    EulerMismatch { v: usize, e: usize, f: usize },
    /// Sum of the triangle areas differs from the hull area.
    AreaMismatch { triangles: f64, hull: f64 },
    /// The diagnostic crossing search hit its work budget.
    ConflictSearchTruncated { budget: usize },
    /// `count` more problems were found but not listed.
    More { count: usize },
}

impl Problem {
    /// The same problem with point `i` renamed `label[i]` (an empty `label`
    /// is the identity).
    fn relabel(self, label: &[u32]) -> Problem {
        if label.is_empty() {
            return self;
        }
        let l = |i: u32| label[i as usize];
        let le = |e: Edge| Edge::new(l(e.0), l(e.1));
        match self {
            Problem::DuplicateEdge { e, count } => Problem::DuplicateEdge { e: le(e), count },
            Problem::Crossing { e, f } => {
                let (e, f) = (le(e), le(f));
                Problem::Crossing {
                    e: e.min(f),
                    f: e.max(f),
                }
            }
            Problem::EdgeThroughPoint { e, p } => Problem::EdgeThroughPoint { e: le(e), p: l(p) },
            Problem::IsolatedPoint { p } => Problem::IsolatedPoint { p: l(p) },
            Problem::MissingHullEdge { e } => Problem::MissingHullEdge { e: le(e) },
            Problem::OuterFaceNotHull {
                expected_len,
                got_len,
                first,
            } => Problem::OuterFaceNotHull {
                expected_len,
                got_len,
                first: first.into_iter().map(l).collect(),
            },
            Problem::NonTriangularFace { len, first } => Problem::NonTriangularFace {
                len,
                first: first.into_iter().map(l).collect(),
            },
            Problem::NotCounterClockwise { tri } => Problem::NotCounterClockwise {
                tri: [l(tri[0]), l(tri[1]), l(tri[2])],
            },
            other => other,
        }
    }
}

fn fmt_first(v: &[u32], len: usize) -> String {
    let s: Vec<String> = v.iter().map(|x| x.to_string()).collect();
    if len > v.len() {
        format!("{}, ...", s.join(", "))
    } else {
        s.join(", ")
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::EdgeOutOfRange { k, a, b, n } => {
                write!(f, "edge {k} = ({a}, {b}) references a point outside 0..{n}")
            }
            Problem::SelfLoop { k, a } => write!(f, "edge {k} joins point {a} to itself"),
            Problem::DuplicateEdge { e, count } => {
                write!(f, "edge ({}, {}) is listed {count} times", e.0, e.1)
            }
            Problem::WrongEdgeCount { got, expected } => write!(
                f,
                "{got} edges, but every triangulation of these points has 3n-3-h = {expected}"
            ),
            Problem::Crossing { e, f: g } => write!(
                f,
                "edges ({}, {}) and ({}, {}) cross",
                e.0, e.1, g.0, g.1
            ),
            Problem::EdgeThroughPoint { e, p } => {
                write!(f, "edge ({}, {}) passes through point {p}", e.0, e.1)
            }
            Problem::IsolatedPoint { p } => write!(f, "point {p} has no edge"),
            Problem::Disconnected { components } => {
                write!(f, "the edges form {components} connected components, not 1")
            }
            Problem::MissingHullEdge { e } => {
                write!(f, "hull edge ({}, {}) is missing", e.0, e.1)
            }
            Problem::OuterFaceNotHull {
                expected_len,
                got_len,
                first,
            } => write!(
                f,
                "the outer face is not the hull boundary ({expected_len} points): it has {got_len} sides: {}",
                fmt_first(first, *got_len)
            ),
            Problem::NonTriangularFace { len, first } => write!(
                f,
                "a bounded face has {len} sides, not 3: {}",
                fmt_first(first, *len)
            ),
            Problem::NotCounterClockwise { tri } => write!(
                f,
                "face ({}, {}, {}) is clockwise or flat (edges overlap or cross there)",
                tri[0], tri[1], tri[2]
            ),
            Problem::EulerMismatch { v, e, f: g } => write!(
                f,
                "Euler's formula fails: V - E + F = {v} - {e} + {g} != 2 (edges cross)"
            ),
            Problem::AreaMismatch { triangles, hull } => write!(
                f,
                "triangle areas sum to {} but the hull area is {}",
                triangles / 2.0,
                hull / 2.0
            ),
            Problem::ConflictSearchTruncated { budget } => write!(
                f,
                "the search for crossing edges stopped after {budget} steps; more may exist"
            ),
            Problem::More { count } => write!(f, "... and {count} more problems"),
        }
    }
}

/// What [`validate`] found. `valid` is true iff `problems` is empty.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationReport {
    pub valid: bool,
    pub n_points: usize,
    /// Edges as given (duplicates included).
    pub n_edges: usize,
    /// 3n - 3 - h.
    pub expected_edges: usize,
    pub problems: Vec<Problem>,
}

/// Collects problems, listing at most [`MAX_LISTED_PROBLEMS`]. The checks
/// run on relabelled points; `push` renames them back through `label`
/// (empty: the points kept the caller's labels).
struct Problems {
    list: Vec<Problem>,
    omitted: usize,
    label: Vec<u32>,
}

impl Problems {
    fn push(&mut self, p: Problem) {
        if self.list.len() < MAX_LISTED_PROBLEMS {
            let p = p.relabel(&self.label);
            self.list.push(p);
        } else {
            self.omitted += 1;
        }
    }
    /// A problem already in the caller's labels.
    fn push_unlabelled(&mut self, p: Problem) {
        if self.list.len() < MAX_LISTED_PROBLEMS {
            self.list.push(p);
        } else {
            self.omitted += 1;
        }
    }
    fn is_empty(&self) -> bool {
        self.list.is_empty() && self.omitted == 0
    }
    fn finish(mut self) -> Vec<Problem> {
        if self.omitted > 0 {
            self.list.push(Problem::More {
                count: self.omitted,
            });
        }
        self.list
    }
}

/// Of two points in the same direction from `o`, is `a` nearer than `b`? Exact.
#[inline]
fn nearer_same_direction(o: Point, a: Point, b: Point) -> bool {
    if a.x != o.x {
        (a.x > o.x) == (a.x < b.x)
    } else {
        (a.y > o.y) == (a.y < b.y)
    }
}

/// A pseudo-angle of direction (dx, dy) in [0, 4), increasing
/// counter-clockwise from the positive x axis (monotone in the true angle).
#[inline]
fn pseudo_angle(dx: f64, dy: f64) -> f64 {
    let p = dx / (dx.abs() + dy.abs());
    if dy >= 0.0 {
        1.0 - p
    } else {
        3.0 + p
    }
}

/// Sort a vertex's (neighbour, edge id) row counter-clockwise by exact
/// angle (ties of direction nearer first: a geometric order, so the faces
/// traced from it do not depend on the labels). A floating-point
/// pseudo-angle proposes the order; consecutive pairs are then checked with
/// the exact [`cmp_angle`], and the exact comparator sorts the row if any
/// pair is out of order or tied. So the result is exact either way.
/// Returns true if the exact check found every consecutive pair strictly
/// increasing (then no two edges of the row share a direction).
fn sort_row_by_angle(
    o: Point,
    pts: &[Point],
    row: &mut [(u32, u32)],
    buf: &mut Vec<(f64, Point, u32, u32)>,
) -> bool {
    buf.clear();
    buf.extend(row.iter().map(|&(w, k)| {
        let p = pts[w as usize];
        (pseudo_angle(p.x - o.x, p.y - o.y), p, w, k)
    }));
    // Rows are short: insertion sort on the pseudo-angle.
    for i in 1..buf.len() {
        let mut j = i;
        while j > 0 && buf[j - 1].0 > buf[j].0 {
            buf.swap(j - 1, j);
            j -= 1;
        }
    }
    let ok = buf
        .windows(2)
        .all(|w| cmp_angle(o, w[0].1, w[1].1) == Ordering::Less);
    if !ok {
        buf.sort_by(|x, y| {
            cmp_angle(o, x.1, y.1).then_with(|| {
                if x.1 == y.1 {
                    Ordering::Equal
                } else if nearer_same_direction(o, x.1, y.1) {
                    Ordering::Less
                } else {
                    Ordering::Greater
                }
            })
        });
    }
    for (r, b) in row.iter_mut().zip(buf.iter()) {
        *r = (b.2, b.3);
    }
    ok
}

/// The number of connected components of the graph given by the rows
/// `nbr[off[v]..off[v + 1]]` (an isolated vertex is one).
fn count_components(off: &[usize], nbr: &[u32]) -> usize {
    let n = off.len() - 1;
    let mut reached = vec![false; n];
    let mut stack: Vec<u32> = Vec::new();
    let mut components = 0;
    for v in 0..n {
        if reached[v] {
            continue;
        }
        components += 1;
        reached[v] = true;
        stack.push(v as u32);
        while let Some(u) = stack.pop() {
            let u = u as usize;
            for &w in &nbr[off[u]..off[u + 1]] {
                if !reached[w as usize] {
                    reached[w as usize] = true;
                    stack.push(w);
                }
            }
        }
    }
    components
}

/// Check that `edges` form a triangulation of `ps` (see the module doc for
/// the checks and why they suffice). Never panics on bad edges: indices out
/// of range and self-loops are reported as problems.
pub fn validate(ps: &PointSet, edges: &[Edge]) -> ValidationReport {
    validate_labelled(ps, edges, ps.len() >= RELABEL_MIN_POINTS)
}

/// [`validate`], relabelling the points in grid-cell order first if
/// `cell_ordered`, so that neighbours in the plane are neighbours in memory.
/// The checks are label-independent, so the verdict is the same either way;
/// problems are reported in the caller's labels (the order in which they are
/// listed follows the labels the checks ran on).
fn validate_labelled(ps: &PointSet, edges: &[Edge], cell_ordered: bool) -> ValidationReport {
    let n = ps.len();
    let (label, rank) = if cell_ordered {
        cell_order(ps.points())
    } else {
        (Vec::new(), Vec::new())
    };
    let local: Cow<[Point]> = if cell_ordered {
        Cow::Owned(label.iter().map(|&i| ps.p(i as usize)).collect())
    } else {
        Cow::Borrowed(ps.points())
    };
    let pts = &local[..];
    let to_local = |i: usize| if cell_ordered { rank[i] } else { i as u32 };
    let hull = hull_of_filtered(pts);
    let h = hull.len();
    let expected = 3 * n - 3 - h;
    let mut probs = Problems {
        list: Vec::new(),
        omitted: 0,
        label,
    };

    // 1. Indices, self-loops, duplicates.
    let mut es: Vec<Edge> = Vec::with_capacity(edges.len());
    for (k, e) in edges.iter().enumerate() {
        if e.a() >= n || e.b() >= n {
            probs.push_unlabelled(Problem::EdgeOutOfRange {
                k,
                a: e.0,
                b: e.1,
                n,
            });
        } else if e.0 == e.1 {
            probs.push_unlabelled(Problem::SelfLoop { k, a: e.0 });
        } else {
            es.push(Edge::new(to_local(e.a()), to_local(e.b())));
        }
    }
    sort_edges(n, &mut es);
    let mut uniq: Vec<Edge> = Vec::with_capacity(es.len());
    let mut i = 0;
    while i < es.len() {
        let mut j = i + 1;
        while j < es.len() && es[j] == es[i] {
            j += 1;
        }
        if j - i > 1 {
            probs.push(Problem::DuplicateEdge {
                e: es[i],
                count: j - i,
            });
        }
        uniq.push(es[i]);
        i = j;
    }
    drop(es);
    if edges.len() != expected {
        probs.push(Problem::WrongEdgeCount {
            got: edges.len(),
            expected,
        });
    }
    let m = uniq.len();

    // Hull edges present (binary search in the sorted unique list).
    for i in 0..h {
        let e = Edge::new(hull[i] as u32, hull[(i + 1) % h] as u32);
        if uniq.binary_search(&e).is_err() {
            probs.push(Problem::MissingHullEdge { e });
        }
    }

    // 2. Adjacency in compressed rows, each row sorted by exact angle.
    // slot -> (neighbour, edge id)
    let Incidence { start, mut adj } = Incidence::new(n, &uniq);
    let off: Vec<usize> = start.into_iter().map(|s| s as usize).collect();
    let mut row_buf: Vec<(f64, Point, u32, u32)> = Vec::new();
    for v in 0..n {
        let o = pts[v];
        let row = &mut adj[off[v]..off[v + 1]];
        if sort_row_by_angle(o, pts, row, &mut row_buf) {
            continue; // strictly increasing: no shared direction
        }
        for w in row.windows(2) {
            let (a, b) = (pts[w[0].0 as usize], pts[w[1].0 as usize]);
            if cmp_angle(o, a, b) == Ordering::Equal {
                let (near, far) = if nearer_same_direction(o, a, b) {
                    (w[0].0, w[1].0)
                } else {
                    (w[1].0, w[0].0)
                };
                probs.push(Problem::EdgeThroughPoint {
                    e: Edge::new(v as u32, far),
                    p: near,
                });
            }
        }
    }
    // twin[s]: the slot of the reverse half-edge; nbr[s]: the head of slot s.
    let mut twin = vec![0u32; 2 * m];
    {
        // pos[2k] = slot of a->b at a, pos[2k+1] = slot of b->a at b.
        let mut pos = vec![0u32; 2 * m];
        for v in 0..n {
            for (j, &(w, k)) in adj[off[v]..off[v + 1]].iter().enumerate() {
                let side = usize::from((v as u32) > w);
                pos[2 * k as usize + side] = (off[v] + j) as u32;
            }
        }
        for k in 0..m {
            let (s, t) = (pos[2 * k], pos[2 * k + 1]);
            twin[s as usize] = t;
            twin[t as usize] = s;
        }
    }
    let nbr: Vec<u32> = adj.iter().map(|x| x.0).collect();
    drop(adj);

    // 3. Isolated points and connectivity.
    let mut isolated = 0;
    for v in 0..n {
        if off[v] == off[v + 1] {
            isolated += 1;
            probs.push(Problem::IsolatedPoint { p: v as u32 });
        }
    }
    let components = count_components(&off, &nbr);
    if components != 1 {
        probs.push(Problem::Disconnected { components });
    }
    let _ = isolated;

    // 4. Faces. The face left of half-edge s = (u -> v) continues with
    // (v -> w), w the neighbour of v clockwise after u: the slot before
    // twin(s) in v's ccw row (cyclically).
    let next = |s: usize| -> usize {
        let t = twin[s] as usize;
        let v = nbr[s] as usize;
        if t == off[v] {
            off[v + 1] - 1
        } else {
            t - 1
        }
    };
    let origin = |s: usize| -> u32 { nbr[twin[s] as usize] };
    // A bad face's report lists it from its smallest point in the caller's
    // labels (a start independent of the labels the checks run on).
    // A bad face's report lists (up to) 8 of its vertices, from the rotation
    // that is smallest in the caller's labels: a start that does not depend
    // on the labels the checks run on.
    let face_listing = |s0: usize, label: &[u32]| -> Vec<u32> {
        let caller = |v: u32| {
            if label.is_empty() {
                v
            } else {
                label[v as usize]
            }
        };
        let listing = |start: usize| {
            let (mut s, mut out) = (start, Vec::with_capacity(8));
            while out.len() < 8 {
                out.push(origin(s));
                s = next(s);
                if s == start {
                    break;
                }
            }
            out
        };
        let mut best: Option<(Vec<u32>, Vec<u32>)> = None; // (caller's, local)
        let mut s = s0;
        loop {
            if best.as_ref().is_none_or(|b| caller(origin(s)) <= b.0[0]) {
                let local = listing(s);
                let theirs: Vec<u32> = local.iter().map(|&v| caller(v)).collect();
                if best.as_ref().is_none_or(|b| theirs < b.0) {
                    best = Some((theirs, local));
                }
            }
            s = next(s);
            if s == s0 {
                break;
            }
        }
        best.map(|b| b.1).unwrap_or_default()
    };
    let mut seen = vec![false; 2 * m];
    let mut faces = 0usize;
    let mut tri_area = Neumaier::default();
    let mut tri_mag = 0.0f64;
    // The outer face: left of hull[0] -> hull[h-1].
    let (h0, hl) = (hull[0] as u32, hull[h - 1] as u32);
    let outer_start = (off[h0 as usize]..off[h0 as usize + 1]).find(|&s| nbr[s] == hl);
    if let Some(s0) = outer_start {
        let mut s = s0;
        let mut len = 0usize;
        let mut first: Vec<u32> = Vec::new();
        let mut matches = true;
        loop {
            seen[s] = true;
            let u = origin(s);
            // Expected sequence: hull[0], hull[h-1], hull[h-2], ..., hull[1].
            let want = if len < h {
                hull[(h - len) % h] as u32
            } else {
                u32::MAX
            };
            if u != want {
                matches = false;
            }
            if first.len() < 8 {
                first.push(u);
            }
            len += 1;
            s = next(s);
            if s == s0 {
                break;
            }
        }
        faces += 1;
        if !matches || len != h {
            probs.push(Problem::OuterFaceNotHull {
                expected_len: h,
                got_len: len,
                first,
            });
        }
    }
    for s0 in 0..2 * m {
        if seen[s0] {
            continue;
        }
        faces += 1;
        let mut s = s0;
        let mut len = 0usize;
        // The first 3 vertices, in place: no allocation per face.
        let mut first = [0u32; 3];
        loop {
            seen[s] = true;
            if len < first.len() {
                first[len] = origin(s);
            }
            len += 1;
            s = next(s);
            if s == s0 {
                break;
            }
        }
        if len != 3 {
            let first = face_listing(s0, &probs.label);
            probs.push(Problem::NonTriangularFace { len, first });
            continue;
        }
        let (a, b, c) = (
            pts[first[0] as usize],
            pts[first[1] as usize],
            pts[first[2] as usize],
        );
        let d = orient_value(a, b, c);
        if d > 0.0 {
            tri_area.add(d);
            tri_mag += ((a.x - c.x) * (b.y - c.y)).abs() + ((a.y - c.y) * (b.x - c.x)).abs();
        } else {
            let f = face_listing(s0, &probs.label);
            probs.push(Problem::NotCounterClockwise {
                tri: [f[0], f[1], f[2]],
            });
        }
    }

    // 5. Euler's formula (meaningful for a connected graph).
    if components == 1 && n + faces != m + 2 {
        probs.push(Problem::EulerMismatch {
            v: n,
            e: m,
            f: faces,
        });
    }

    // 6. Area cross-check.
    let mut hull_area = Neumaier::default();
    let mut hull_mag = 0.0f64;
    for w in 1..h - 1 {
        let (a, b, c) = (pts[hull[0]], pts[hull[w]], pts[hull[w + 1]]);
        hull_area.add(orient_value(a, b, c));
        hull_mag += ((a.x - c.x) * (b.y - c.y)).abs() + ((a.y - c.y) * (b.x - c.x)).abs();
    }
    let (ta, ha) = (tri_area.sum(), hull_area.sum());
    if (ta - ha).abs() > AREA_RTOL * (tri_mag + hull_mag) {
        probs.push(Problem::AreaMismatch {
            triangles: ta,
            hull: ha,
        });
    }

    if !probs.is_empty() {
        conflict_search(pts, &uniq, &mut probs);
    }
    let problems = probs.finish();
    ValidationReport {
        valid: problems.is_empty(),
        n_points: n,
        n_edges: edges.len(),
        expected_edges: expected,
        problems,
    }
}

/// A permutation putting the points in row-major grid-cell order:
/// `(label, rank)` with `label[local] = original` and `rank[original] = local`.
fn cell_order(pts: &[Point]) -> (Vec<u32>, Vec<u32>) {
    let n = pts.len();
    let grid = SegmentGrid::new(pts, n);
    let cells: Vec<u32> = pts.iter().map(|&p| grid.cell_of(p) as u32).collect();
    let mut start = vec![0u32; grid.num_cells() + 1];
    for &c in &cells {
        start[c as usize + 1] += 1;
    }
    for c in 0..grid.num_cells() {
        start[c + 1] += start[c];
    }
    let mut label = vec![0u32; n];
    let mut rank = vec![0u32; n];
    for (i, &c) in cells.iter().enumerate() {
        let slot = start[c as usize];
        start[c as usize] += 1;
        label[slot as usize] = i as u32;
        rank[i] = slot;
    }
    (label, rank)
}

/// Diagnostics: name crossing pairs and edges through points, by testing
/// (exactly) the pairs that share a grid cell. Work-bounded by
/// [`CONFLICT_SEARCH_BUDGET`]. Collinear overlaps at a shared endpoint were
/// already reported from the angular sort and are not repeated.
fn conflict_search(pts: &[Point], es: &[Edge], probs: &mut Problems) {
    let grid = SegmentGrid::new(pts, es.len().max(pts.len()));
    let mut cells: Vec<Vec<u32>> = vec![Vec::new(); grid.num_cells()];
    let mut work = 0usize;
    let truncated = |probs: &mut Problems| {
        probs.push_unlabelled(Problem::ConflictSearchTruncated {
            budget: CONFLICT_SEARCH_BUDGET,
        })
    };
    for (k, e) in es.iter().enumerate() {
        grid.cells_of_segment(pts[e.a()], pts[e.b()], |c| {
            cells[c].push(k as u32);
            work += 1;
        });
        if work > CONFLICT_SEARCH_BUDGET {
            truncated(probs);
            return;
        }
    }
    let mut point_cells: Vec<Vec<u32>> = vec![Vec::new(); grid.num_cells()];
    for (i, p) in pts.iter().enumerate() {
        point_cells[grid.cell_of(*p)].push(i as u32);
    }
    let mut found: HashSet<(Edge, Edge)> = HashSet::new();
    let mut through: HashSet<(Edge, u32)> = HashSet::new();
    let mut crossings: Vec<(Edge, Edge)> = Vec::new();
    let mut throughs: Vec<(Edge, u32)> = Vec::new();
    for c in 0..cells.len() {
        let list = &cells[c];
        for (i, &ki) in list.iter().enumerate() {
            let e = es[ki as usize];
            for &kj in &list[i + 1..] {
                work += 1;
                let f = es[kj as usize];
                let rel = segment_relation(
                    (e.a(), pts[e.a()]),
                    (e.b(), pts[e.b()]),
                    (f.a(), pts[f.a()]),
                    (f.b(), pts[f.b()]),
                );
                if rel == SegmentRelation::ProperCrossing {
                    let key = (e.min(f), e.max(f));
                    if found.insert(key) {
                        crossings.push(key);
                    }
                }
            }
            for &p in &point_cells[c] {
                work += 1;
                if p != e.0
                    && p != e.1
                    && point_in_segment_interior(pts[e.a()], pts[e.b()], pts[p as usize])
                    && through.insert((e, p))
                {
                    throughs.push((e, p));
                }
            }
        }
        if work > CONFLICT_SEARCH_BUDGET {
            truncated(probs);
            break;
        }
    }
    crossings.sort_unstable();
    throughs.sort_unstable();
    // Through-point findings already reported by the angular sort are skipped.
    let known: HashSet<(Edge, u32)> = probs
        .list
        .iter()
        .filter_map(|p| match p {
            Problem::EdgeThroughPoint { e, p } => Some((*e, *p)),
            _ => None,
        })
        .collect();
    for (e, p) in throughs {
        let found = Problem::EdgeThroughPoint { e, p };
        let in_caller_labels = match found.clone().relabel(&probs.label) {
            Problem::EdgeThroughPoint { e, p } => (e, p),
            _ => unreachable!(),
        };
        if !known.contains(&in_caller_labels) {
            probs.push(found);
        }
    }
    for (e, f) in crossings {
        probs.push(Problem::Crossing { e, f });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::triangulation::delaunay::delaunay;

    use crate::test_support::{edges, points as ps};

    fn square_with_centre() -> PointSet {
        ps(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0), (1.0, 1.0)])
    }

    #[test]
    fn accepts_a_triangle_and_a_fan() {
        let t = ps(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        let r = validate(&t, &[Edge::new(0, 1), Edge::new(1, 2), Edge::new(0, 2)]);
        assert!(r.valid, "{:?}", r.problems);
        let s = square_with_centre();
        let es = edges(&[
            (0, 1),
            (1, 2),
            (2, 3),
            (0, 3),
            (0, 4),
            (1, 4),
            (2, 4),
            (3, 4),
        ]);
        let r = validate(&s, &es);
        assert!(r.valid, "{:?}", r.problems);
        assert_eq!(r.expected_edges, 8);
    }

    #[test]
    fn rejects_crossing_diagonals() {
        // Square without centre: both diagonals = 5 edges, expected 5.
        let s = ps(&[(0.0, 0.0), (2.0, 0.0), (2.0, 2.0), (0.0, 2.0)]);
        let es = edges(&[(0, 1), (1, 2), (2, 3), (0, 3), (0, 2), (1, 3)]);
        let r = validate(&s, &es);
        assert!(!r.valid);
        assert!(r.problems.contains(&Problem::Crossing {
            e: Edge::new(0, 2),
            f: Edge::new(1, 3)
        }));
    }

    #[test]
    fn rejects_edge_through_point_and_collinear_overlap() {
        // Collinear hull side 0-1-2 and interior point 4.
        let s = ps(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 2.0), (1.0, 1.0)]);
        // A wrong set: (0,2) passes through 1.
        let es = edges(&[(0, 2), (0, 1), (2, 3), (0, 3), (3, 4), (0, 4), (2, 4)]);
        let r = validate(&s, &es);
        assert!(!r.valid);
        assert!(r.problems.contains(&Problem::EdgeThroughPoint {
            e: Edge::new(0, 2),
            p: 1
        }));
        // The right one.
        let es = edges(&[
            (0, 1),
            (1, 2),
            (2, 3),
            (0, 3),
            (3, 4),
            (0, 4),
            (2, 4),
            (1, 4),
        ]);
        let r = validate(&s, &es);
        assert!(r.valid, "{:?}", r.problems);
    }

    #[test]
    fn reports_duplicates_range_and_missing() {
        let s = square_with_centre();
        let es = edges(&[
            (0, 1),
            (1, 2),
            (2, 3),
            (0, 3),
            (0, 4),
            (1, 4),
            (2, 4),
            (2, 4),
        ]);
        let r = validate(&s, &es);
        assert!(r.problems.contains(&Problem::DuplicateEdge {
            e: Edge::new(2, 4),
            count: 2
        }));
        assert!(!r.valid);
        let r = validate(&s, &[Edge::new(0, 9), Edge(3, 3)]);
        assert!(r.problems.contains(&Problem::EdgeOutOfRange {
            k: 0,
            a: 0,
            b: 9,
            n: 5
        }));
        assert!(r.problems.contains(&Problem::SelfLoop { k: 1, a: 3 }));
        for p in &r.problems {
            assert!(!p.to_string().is_empty());
        }
    }

    /// Delaunay edges of `ps` and corruptions of them: one edge removed, one
    /// listed twice, one replaced by another pair, one pair added.
    fn corruptions(ps: &PointSet, seed: u64) -> Vec<Vec<Edge>> {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let dt = delaunay(ps).unwrap();
        let n = ps.len() as u32;
        let mut pair = || loop {
            let (a, b) = (rng.random_range(0..n), rng.random_range(0..n));
            if a != b {
                return Edge::new(a, b);
            }
        };
        let k = dt.len() / 3;
        let mut out = vec![dt.clone()];
        let mut e = dt.clone();
        e.remove(k);
        out.push(e);
        let mut e = dt.clone();
        e.push(dt[k]);
        out.push(e);
        let mut e = dt.clone();
        e[k] = pair();
        out.push(e);
        let mut e = dt.clone();
        e.push(pair());
        out.push(e);
        out
    }

    /// The problems as text, sorted; the area sums only by name (they are
    /// floating-point sums, whose last bits depend on the summation order).
    fn sorted_problems(r: &ValidationReport) -> Vec<String> {
        let text = |p: &Problem| match p {
            Problem::AreaMismatch { .. } => "area mismatch".to_string(),
            p => p.to_string(),
        };
        let mut v: Vec<String> = r.problems.iter().map(text).collect();
        v.sort();
        v
    }

    #[test]
    fn the_verdict_and_findings_do_not_depend_on_the_relabelling() {
        let sets: Vec<PointSet> = (0..12)
            .map(|s| crate::test_support::uniform(40 + 10 * s as usize, s))
            .chain([crate::test_support::lattice(7)])
            .collect();
        for (i, ps) in sets.iter().enumerate() {
            for (j, es) in corruptions(ps, i as u64).iter().enumerate() {
                let plain = validate_labelled(ps, es, false);
                let celled = validate_labelled(ps, es, true);
                assert_eq!(plain.valid, celled.valid, "set {i} case {j}");
                // Each corruption leaves an edge missing, duplicated or crossing.
                assert_eq!(
                    plain.valid,
                    j == 0,
                    "set {i} case {j}: {:?}",
                    plain.problems
                );
                assert_eq!(plain.expected_edges, celled.expected_edges);
                assert_eq!(
                    sorted_problems(&plain),
                    sorted_problems(&celled),
                    "set {i} case {j}"
                );
            }
        }
    }

    #[test]
    fn both_sides_of_the_relabelling_threshold_agree() {
        for n in [RELABEL_MIN_POINTS - 1, RELABEL_MIN_POINTS] {
            let ps = crate::test_support::uniform(n, 7);
            for es in corruptions(&ps, 7).iter().take(2) {
                let r = validate(&ps, es);
                // The other mode than the one validate chose for this n.
                let other = validate_labelled(&ps, es, n < RELABEL_MIN_POINTS);
                assert_eq!(r.valid, es.len() == r.expected_edges, "n={n}");
                assert_eq!(r.valid, other.valid, "n={n}");
                assert_eq!(sorted_problems(&r), sorted_problems(&other), "n={n}");
            }
        }
    }

    #[test]
    fn delaunay_of_grid_is_valid_and_corruptions_are_caught() {
        let mut xy = Vec::new();
        for i in 0..12 {
            for j in 0..9 {
                xy.push((i as f64, j as f64));
            }
        }
        let s = ps(&xy);
        let dt = delaunay(&s).unwrap();
        let r = validate(&s, &dt);
        assert!(r.valid, "{:?}", r.problems);
        for k in [0, dt.len() / 2, dt.len() - 1] {
            let mut es = dt.clone();
            es.remove(k);
            assert!(!validate(&s, &es).valid, "removed edge {k}");
        }
    }
}
