//! The free candidates of `candidates = "all"` found without the all-pairs
//! crossing table: the point pairs an ant can still add after the start
//! edges S_0 (Algorithm 2 starts every ant from S_0 and adds only edges
//! compatible with it, §IV). A pair is free iff it
//!
//! - is not an S_0 edge,
//! - conflicts with no S_0 edge in the sense of [`segments_conflict`](crate::geometry::predicates::segments_conflict)
//!   (proper crossing, an endpoint in the other's interior, collinear
//!   overlap: the relation [`super::crossing::CrossingTable`] encodes), and
//! - is usable: no third input point lies in its open segment.
//!
//! With S_0 = RNG only about 7n of the n(n-1)/2 pairs are free, and almost
//! every other pair crosses an S_0 edge within a cell or two of its first
//! endpoint. So each pair first walks the grid cells along its segment,
//! testing the S_0 edges there, and stops at the first conflict; a pair
//! that survives the walk gets the complete test below before it is kept.
//!
//! Why the complete test is exact: every S_0 edge is listed in every cell of
//! the grid rectangle its bounding box covers, and a pair is tested against
//! every S_0 edge listed in the cells of its own bounding box. Two segments
//! in conflict share a point, so their bounding boxes overlap; the overlap's
//! lower-left corner v is made of input coordinates, lies in both boxes, and
//! the cell index `floor((v - x0) / cell)` is monotone in v (rounded
//! subtraction and division by a positive constant are monotone), so v's
//! cell lies in both rectangles and the pair meets the S_0 edge there. The
//! walk only decides the order of tests (a conflict it finds is real, as
//! every test is the exact predicate), never the answer.

use crate::geometry::points::{Edge, Point};
use crate::geometry::predicates::{edges_conflict, point_in_segment_interior};
use crate::index::neighbour_grid::NeighbourGrid;

/// Segments listed per cell of a [`NeighbourGrid`] (compressed rows).
struct SegmentCells {
    start: Vec<u32>,
    items: Vec<u32>,
}

/// The grid rectangle (x0, x1, y0, y1), inclusive, of segment e's bounding box.
fn cell_rect(grid: &NeighbourGrid, pts: &[Point], e: Edge) -> (usize, usize, usize, usize) {
    let (p, q) = (pts[e.a()], pts[e.b()]);
    let (x0, y0) = grid.cell_xy(Point::new(p.x.min(q.x), p.y.min(q.y)));
    let (x1, y1) = grid.cell_xy(Point::new(p.x.max(q.x), p.y.max(q.y)));
    (x0, x1, y0, y1)
}

impl SegmentCells {
    /// Every segment in every cell of its bounding box's rectangle.
    fn new(grid: &NeighbourGrid, pts: &[Point], segs: &[Edge]) -> Self {
        let cells = grid.nx * grid.ny;
        let rects: Vec<_> = segs.iter().map(|&e| cell_rect(grid, pts, e)).collect();
        let mut start = vec![0u32; cells + 1];
        for &(x0, x1, y0, y1) in &rects {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    start[y * grid.nx + x + 1] += 1;
                }
            }
        }
        for c in 0..cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut items = vec![0u32; start[cells] as usize];
        for (s, &(x0, x1, y0, y1)) in rects.iter().enumerate() {
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * grid.nx + x;
                    items[fill[c] as usize] = s as u32;
                    fill[c] += 1;
                }
            }
        }
        SegmentCells { start, items }
    }

    #[inline]
    fn cell(&self, c: usize) -> &[u32] {
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
}

/// The free pairs (see the module doc) for the start edges `start`, in
/// `Edge` order. O(n^2) pair walks, each usually stopped after a few tests.
pub fn free_pairs(pts: &[Point], start: &[Edge]) -> Vec<Edge> {
    let n = pts.len();
    let grid = NeighbourGrid::new(pts);
    let cells = SegmentCells::new(&grid, pts, start);
    let mut in_start = start.to_vec();
    in_start.sort_unstable();
    let conflicts_start = |e: Edge, list: &[u32]| {
        list.iter().any(|&s| {
            let f = start[s as usize];
            edges_conflict(pts, e, f)
        })
    };
    let mut free = Vec::new();
    for a in 0..n {
        for b in a + 1..n {
            let e = Edge(a as u32, b as u32);
            // The walk: sample the segment every half cell (in the larger
            // coordinate), so consecutive samples are in the same or an
            // adjacent cell; it may skip a cell the segment only clips at a
            // corner, which the complete test below covers.
            let (p, q) = (pts[a], pts[b]);
            let span = (q.x - p.x).abs().max((q.y - p.y).abs()) / grid.cell;
            let steps = (2.0 * span).ceil() as usize + 1;
            let mut last = usize::MAX;
            let killed = (0..=steps).any(|i| {
                let t = i as f64 / steps as f64;
                let c = grid.cell_of(Point::new(p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)));
                let fresh = c != last;
                last = c;
                fresh && conflicts_start(e, cells.cell(c))
            });
            if killed || in_start.binary_search(&e).is_ok() {
                continue;
            }
            let (x0, x1, y0, y1) = cell_rect(&grid, pts, e);
            let meets_start = (y0..=y1)
                .any(|y| (x0..=x1).any(|x| conflicts_start(e, cells.cell(y * grid.nx + x))));
            if !meets_start && !passes_through_point(&grid, pts, e) {
                free.push(e);
            }
        }
    }
    free
}

/// All pairs (x < y, sorted) of conflicting segments among `segs`, by a
/// sweep over x: sorted by the left end of their bounding boxes, each
/// segment is tested against those starting before its box ends whose y
/// ranges meet its own. Exact: segments in conflict share a point, so their
/// closed bounding boxes overlap in x and in y, and every such pair is
/// tested with the exact predicate. Unlike a grid, long segments cost only
/// the boxes they really overlap.
pub fn conflicting_pairs(pts: &[Point], segs: &[Edge]) -> Vec<(u32, u32)> {
    // (x0, x1, y0, y1, id) per segment, by x0.
    let mut boxes: Vec<(f64, f64, f64, f64, u32)> = segs
        .iter()
        .enumerate()
        .map(|(i, e)| {
            let (p, q) = (pts[e.a()], pts[e.b()]);
            (
                p.x.min(q.x),
                p.x.max(q.x),
                p.y.min(q.y),
                p.y.max(q.y),
                i as u32,
            )
        })
        .collect();
    boxes.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    let mut pairs = Vec::new();
    for (i, &(_, x1, y0, y1, s)) in boxes.iter().enumerate() {
        for &(bx0, _, by0, by1, t) in &boxes[i + 1..] {
            if bx0 > x1 {
                break;
            }
            if by0 <= y1 && y0 <= by1 {
                let (e, f) = (segs[s as usize], segs[t as usize]);
                if edges_conflict(pts, e, f) {
                    pairs.push((s.min(t), s.max(t)));
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

/// Does the open segment e contain a third input point? (grid query over
/// e's bounding box, exact test; exact by the same monotone-cell argument)
pub fn passes_through_point(grid: &NeighbourGrid, pts: &[Point], e: Edge) -> bool {
    let (p, q) = (pts[e.a()], pts[e.b()]);
    let lo = Point::new(p.x.min(q.x), p.y.min(q.y));
    let hi = Point::new(p.x.max(q.x), p.y.max(q.y));
    grid.any_in_box(lo, hi, |r| {
        r != e.a() && r != e.b() && point_in_segment_interior(p, q, pts[r])
    })
}

#[cfg(test)]
mod tests {
    use crate::aco::candidates::ConstructionGraph;
    use crate::aco::crossing::CrossingTable;
    use crate::aco::start::Start;
    use crate::geometry::points::{Edge, Point, PointSet};
    use crate::geometry::weight::Weight;
    use crate::test_support::{lattice, uniform};
    use crate::triangulation::greedy::greedy;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// In a debug build the tests keep to the smaller sets (the table's
    /// construction is slow there); `make test` runs them in release.
    const FULL: bool = !cfg!(debug_assertions);

    /// The direct graph equals the table's: same candidates in the same
    /// (Z-order) numbering, same conflict lists, rows, start, target, exact.
    fn assert_same(ps: &PointSet, table: &CrossingTable, start: Vec<Edge>, what: &str) {
        let want = ConstructionGraph::from_table(ps, table, start.clone()).unwrap();
        // `all` takes the table when most pairs are free, else `from_free`.
        let direct = ConstructionGraph::from_free(ps, start.clone());
        let chosen = ConstructionGraph::all(ps, start).unwrap();
        for (got, how) in [(direct, "from_free"), (chosen, "all")] {
            let what = format!("{what} ({how})");
            assert_eq!(got.start, want.start, "{what}: start");
            assert_eq!(got.edges, want.edges, "{what}: candidates");
            assert_eq!((got.target, got.exact), (want.target, want.exact), "{what}");
            for c in 0..want.len() {
                assert_eq!(
                    got.conflicts(c),
                    want.conflicts(c),
                    "{what}: conflicts of {c}"
                );
                assert_eq!(got.rank(c), want.rank(c), "{what}: rank of {c}");
                assert_eq!(
                    got.conflict_row(c),
                    want.conflict_row(c),
                    "{what}: row of {c}"
                );
            }
        }
    }

    /// `starts` on `ps`, plus the skeletons (an exact solve) and the empty
    /// start (every usable pair free) when `ps` is small.
    fn assert_same_starts(ps: &PointSet, starts: &[Start], what: &str) {
        let table = CrossingTable::new(ps).unwrap();
        let mut starts = starts.to_vec();
        if ps.len() <= 40 {
            starts.push(Start::Skeleton(Weight::Squared));
            starts.push(Start::Skeleton(Weight::Euclidean));
        }
        if ps.len() <= if FULL { 60 } else { 30 } {
            starts.push(Start::Empty);
        }
        for s in starts {
            assert_same(ps, &table, s.edges(ps).unwrap(), &format!("{what}, {s:?}"));
        }
    }

    const RNG_BETA: [Start; 2] = [Start::Rng, Start::BetaSkeleton];

    /// The instance files of `instances/LD` of at most `max_n` points.
    fn ld_instances(max_n: usize) -> Vec<(String, PointSet)> {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../instances/LD");
        let mut out = Vec::new();
        for f in std::fs::read_dir(dir).expect("instances/LD") {
            let path = f.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            let pts: Vec<Point> = text
                .lines()
                .filter(|l| !l.starts_with('#') && !l.starts_with('x'))
                .map(|l| {
                    let v: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
                    Point::new(v[0], v[1])
                })
                .collect();
            if pts.len() <= max_n {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                out.push((name, PointSet::new(pts).unwrap()));
            }
        }
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }

    fn assert_ld_instances(max_n: usize) {
        let sets = ld_instances(max_n);
        assert!(sets.len() >= 10, "found {} LD instances", sets.len());
        for (name, ps) in &sets {
            assert_same_starts(ps, &RNG_BETA, name);
        }
    }

    #[test]
    fn ld_instances_equal_the_table() {
        assert_ld_instances(if FULL { 120 } else { 40 });
    }

    /// All 50 LD files, n = 40..200 (about 5 s in release).
    #[test]
    #[ignore]
    fn every_ld_instance_equals_the_table() {
        assert_ld_instances(200);
    }

    #[test]
    fn uniform_sets_equal_the_table() {
        let sizes: Vec<usize> = if FULL {
            (3..=60).chain((70..=200).step_by(26)).collect()
        } else {
            (3..=40).chain([57, 90]).collect()
        };
        for n in sizes {
            assert_same_starts(
                &uniform(n, 7 + n as u64),
                &RNG_BETA,
                &format!("uniform {n}"),
            );
        }
    }

    #[test]
    fn degenerate_sets_equal_the_table() {
        // The integer lattice: many collinear triples and cocircular quadruples.
        for k in 2..=if FULL { 9 } else { 6 } {
            assert_same_starts(&lattice(k), &RNG_BETA, &format!("lattice {k}"));
        }
        let mut rng = Pcg64::seed_from_u64(11);
        // Random subsets of a lattice.
        for t in 0..6 {
            let mut pts: Vec<Point> = (0..12)
                .flat_map(|i| (0..12).map(move |j| Point::new(i as f64, j as f64)))
                .filter(|_| rng.random::<f64>() < 0.4)
                .collect();
            pts.truncate(60);
            assert_same_starts(
                &PointSet::new(pts).unwrap(),
                &RNG_BETA,
                &format!("sub-lattice {t}"),
            );
        }
        // Points on a few lines (with crossings of the lines among them).
        let mut pts = Vec::new();
        for i in 0..12 {
            let t = i as f64;
            pts.push(Point::new(t, 0.5 * t));
            pts.push(Point::new(t, 11.0 - t));
            pts.push(Point::new(3.5, t + 0.25));
        }
        pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        pts.dedup();
        assert_same_starts(&PointSet::new(pts).unwrap(), &RNG_BETA, "lines");
        // Cocircular points (two rings) and the centre.
        let mut pts = vec![Point::new(0.0, 0.0)];
        for (r, m) in [(10.0, 16), (5.0, 7)] {
            for i in 0..m {
                let a = i as f64 * std::f64::consts::TAU / m as f64;
                pts.push(Point::new(r * a.cos(), r * a.sin()));
            }
        }
        assert_same_starts(&PointSet::new(pts).unwrap(), &RNG_BETA, "rings");
        // One line of 20 points and a point just off it; a very thin box
        // (a grid of one row of cells).
        let mut pts: Vec<Point> = (0..20).map(|i| Point::new(i as f64, 0.0)).collect();
        pts.push(Point::new(7.5, 1e-9));
        assert_same_starts(&PointSet::new(pts).unwrap(), &RNG_BETA, "line");
        let pts = (0..40)
            .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1e-6))
            .collect();
        assert_same_starts(&PointSet::new(pts).unwrap(), &RNG_BETA, "thin box");
        // Tiny sets: a triangle, a triangle with a point on a side, a square.
        for xy in [
            vec![(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)],
            vec![(0.0, 0.0), (2.0, 0.0), (0.0, 2.0), (1.0, 0.0)],
            vec![(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)],
        ] {
            let ps = crate::test_support::points(&xy);
            assert_same_starts(&ps, &RNG_BETA, &format!("{xy:?}"));
        }
    }

    /// Start sets with long edges (random subsets of the greedy
    /// triangulation), which fill many grid cells.
    #[test]
    fn arbitrary_start_subsets_equal_the_table() {
        let mut rng = Pcg64::seed_from_u64(5);
        for (t, ps) in [uniform(50, 1), uniform(90, 2), lattice(7)]
            .iter()
            .enumerate()
        {
            let table = CrossingTable::new(ps).unwrap();
            let all = greedy(ps);
            for keep in [0.05, 0.3, 0.9] {
                let mut s: Vec<Edge> = all
                    .iter()
                    .copied()
                    .filter(|_| rng.random::<f64>() < keep)
                    .collect();
                s.sort_unstable();
                assert_same(ps, &table, s, &format!("set {t}, keep {keep}"));
            }
        }
    }
}
