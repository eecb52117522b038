//! A static 2-d tree over a point set, for the exact solver's range and
//! nearest-first searches. Built by median splits across the longer side of
//! each node's box down to leaves of at most [`LEAF`] points; the points of a
//! node are contiguous in [`KdTree::pts`], so the tree order is also a spatial
//! order of the points (neighbours in the plane are neighbours in memory).
//! Unlike a uniform grid it adapts to clustered inputs.

use crate::geometry::points::Point;
use rayon::prelude::*;
use std::cmp::Ordering;

/// Most points in a leaf.
pub const LEAF: usize = 8;

/// One node: the tight box of its points and their range in tree order.
#[derive(Debug, Clone, Copy)]
pub struct Node {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
    pub start: u32,
    pub end: u32,
    /// Index of the first child (the second is `first + 1`); 0 for a leaf.
    pub first: u32,
}

impl Node {
    #[inline]
    pub fn is_leaf(&self) -> bool {
        self.first == 0
    }
    /// Squared distance from `p` to the box (0 inside).
    #[inline]
    pub fn dist2(&self, p: Point) -> f64 {
        let dx = (self.x0 - p.x).max(p.x - self.x1).max(0.0);
        let dy = (self.y0 - p.y).max(p.y - self.y1).max(0.0);
        dx * dx + dy * dy
    }
    #[inline]
    fn meets(&self, lx: f64, ly: f64, hx: f64, hy: f64) -> bool {
        self.x0 <= hx && lx <= self.x1 && self.y0 <= hy && ly <= self.y1
    }
}

#[derive(Debug, Clone)]
pub struct KdTree {
    /// The points in tree order.
    pub pts: Vec<Point>,
    /// `order[k]` = input index of `pts[k]`.
    pub order: Vec<u32>,
    /// Node 0 is the root.
    pub nodes: Vec<Node>,
}

/// A point with its input index, as the build moves it.
#[derive(Clone, Copy)]
struct Rec {
    x: f64,
    y: f64,
    i: u32,
}

impl KdTree {
    /// Breadth-first, one level at a time; the nodes of a level own
    /// disjoint ranges of the points, so a level's splits run in parallel
    /// (the result does not depend on the thread count: each split is the
    /// same selection on the same range). The points move as records
    /// (coordinates and index), so the selections compare without
    /// indirection.
    pub fn new(input: &[Point]) -> Self {
        let mut recs: Vec<Rec> = input
            .iter()
            .enumerate()
            .map(|(i, p)| Rec {
                x: p.x,
                y: p.y,
                i: i as u32,
            })
            .collect();
        let mut nodes = vec![Node {
            x0: 0.0,
            y0: 0.0,
            x1: 0.0,
            y1: 0.0,
            start: 0,
            end: input.len() as u32,
            first: 0,
        }];
        let mut level = 0..1;
        while !level.is_empty() {
            // The ranges of this level's nodes are in increasing order
            // (children are appended in pairs, in their parents' order), with
            // gaps where a node of the level above was a leaf.
            let mut slices = Vec::with_capacity(level.len());
            let mut rest = &mut recs[..];
            let mut at = 0;
            for k in level.clone() {
                let (s, e) = (nodes[k].start as usize, nodes[k].end as usize);
                let (_, tail) = rest.split_at_mut(s - at);
                let (head, tail) = tail.split_at_mut(e - s);
                slices.push(head);
                rest = tail;
                at = e;
            }
            let split: Vec<([f64; 4], bool)> = slices
                .into_par_iter()
                .with_min_len(16)
                .map(split_node)
                .collect();
            let next = nodes.len();
            for (k, (bx, split)) in level.clone().zip(split) {
                let first = nodes.len() as u32;
                let node = &mut nodes[k];
                (node.x0, node.y0, node.x1, node.y1) = (bx[0], bx[1], bx[2], bx[3]);
                if split {
                    let (s, e) = (node.start as usize, node.end as usize);
                    let mid = s + (e - s) / 2;
                    node.first = first;
                    for (a, b) in [(s, mid), (mid, e)] {
                        nodes.push(Node {
                            x0: 0.0,
                            y0: 0.0,
                            x1: 0.0,
                            y1: 0.0,
                            start: a as u32,
                            end: b as u32,
                            first: 0,
                        });
                    }
                }
            }
            level = next..nodes.len();
        }
        let pts = recs.iter().map(|r| Point::new(r.x, r.y)).collect();
        let order = recs.iter().map(|r| r.i).collect();
        KdTree { pts, order, nodes }
    }

    pub fn len(&self) -> usize {
        self.pts.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pts.is_empty()
    }

    /// Calls `f(k)` (tree index) for the points of every leaf whose box
    /// `keep` accepts (`keep` must accept every node holding a point of
    /// interest; a node it rejects is skipped with its subtree), until `f`
    /// returns true (then stops and returns true).
    pub fn any_in_nodes(
        &self,
        mut keep: impl FnMut(&Node) -> bool,
        mut f: impl FnMut(usize) -> bool,
    ) -> bool {
        let mut stack = [0u32; 64];
        let mut top = 1;
        while top > 0 {
            top -= 1;
            let nd = &self.nodes[stack[top] as usize];
            if !keep(nd) {
                continue;
            }
            if nd.is_leaf() {
                for k in nd.start as usize..nd.end as usize {
                    if f(k) {
                        return true;
                    }
                }
            } else {
                stack[top] = nd.first + 1;
                stack[top + 1] = nd.first;
                top += 2;
            }
        }
        false
    }

    /// Calls `f(k)` (tree index) for every point in the closed box
    /// [lx, hx] x [ly, hy] until `f` returns true (then stops and returns true).
    pub fn any_in_box(
        &self,
        lx: f64,
        ly: f64,
        hx: f64,
        hy: f64,
        mut f: impl FnMut(usize) -> bool,
    ) -> bool {
        self.any_in_nodes(
            |nd| nd.meets(lx, ly, hx, hy),
            |k| {
                let p = self.pts[k];
                p.x >= lx && p.x <= hx && p.y >= ly && p.y <= hy && f(k)
            },
        )
    }
}

/// One node of the build: the tight box of its points and, if it has more
/// than [`LEAF`], its points split at the median across the longer side.
fn split_node(slice: &mut [Rec]) -> ([f64; 4], bool) {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for r in slice.iter() {
        x0 = x0.min(r.x);
        y0 = y0.min(r.y);
        x1 = x1.max(r.x);
        y1 = y1.max(r.y);
    }
    let split = slice.len() > LEAF;
    if split {
        let by_x = x1 - x0 >= y1 - y0;
        // Total order (coordinate, other coordinate, index): deterministic.
        let key = |a: &Rec, b: &Rec| -> Ordering {
            let (pa, qa) = if by_x { (a.x, b.x) } else { (a.y, b.y) };
            let (pb, qb) = if by_x { (a.y, b.y) } else { (a.x, b.x) };
            pa.total_cmp(&qa)
                .then(pb.total_cmp(&qb))
                .then(a.i.cmp(&b.i))
        };
        let mid = slice.len() / 2;
        slice.select_nth_unstable_by(mid, key);
    }
    ([x0, y0, x1, y1], split)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::uniform;

    /// The first build: sequential, breadth-first, selecting on indices
    /// into the input. The level-parallel build must give the same tree.
    /// A node as (start, end, first child, box).
    type PlainNode = (u32, u32, u32, [f64; 4]);

    fn reference_build(input: &[Point]) -> (Vec<u32>, Vec<PlainNode>) {
        let mut order: Vec<u32> = (0..input.len() as u32).collect();
        let mut nodes = vec![(0u32, input.len() as u32, 0u32, [0.0; 4])];
        let mut k = 0;
        while k < nodes.len() {
            let (s, e) = (nodes[k].0 as usize, nodes[k].1 as usize);
            let slice = &mut order[s..e];
            let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
            for &i in slice.iter() {
                let p = input[i as usize];
                (x0, y0, x1, y1) = (x0.min(p.x), y0.min(p.y), x1.max(p.x), y1.max(p.y));
            }
            nodes[k].3 = [x0, y0, x1, y1];
            if e - s > LEAF {
                let by_x = x1 - x0 >= y1 - y0;
                let key = |&a: &u32, &b: &u32| -> Ordering {
                    let (p, q) = (input[a as usize], input[b as usize]);
                    let (pa, qa) = if by_x { (p.x, q.x) } else { (p.y, q.y) };
                    let (pb, qb) = if by_x { (p.y, q.y) } else { (p.x, q.x) };
                    pa.total_cmp(&qa).then(pb.total_cmp(&qb)).then(a.cmp(&b))
                };
                let mid = (e - s) / 2;
                slice.select_nth_unstable_by(mid, key);
                nodes[k].2 = nodes.len() as u32;
                nodes.push((s as u32, (s + mid) as u32, 0, [0.0; 4]));
                nodes.push(((s + mid) as u32, e as u32, 0, [0.0; 4]));
            }
            k += 1;
        }
        (order, nodes)
    }

    #[test]
    fn same_tree_as_the_sequential_indirect_build_whatever_the_threads() {
        // Uniform, duplicated coordinates (ties broken by the index), lattice.
        let mut sets = vec![uniform(20_000, 4).points().to_vec()];
        sets.push(
            (0..5000)
                .map(|i| Point::new((i % 7) as f64, ((i * 31) % 11) as f64 + i as f64 * 1e-3))
                .collect(),
        );
        sets.push(
            (0..3000)
                .map(|i| Point::new((i % 60) as f64, (i / 60) as f64))
                .collect(),
        );
        // Sizes whose levels mix leaves and split nodes (9 points split, 8
        // do not), so a level's ranges have gaps.
        for n in [9, 17, 130, 777, 1000] {
            sets.push(uniform(n, n as u64).points().to_vec());
        }
        for pts in &sets {
            let (order, nodes) = reference_build(pts);
            for threads in [1, 2, 3] {
                let t = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap()
                    .install(|| KdTree::new(pts));
                assert_eq!(t.order, order);
                let got: Vec<_> = t
                    .nodes
                    .iter()
                    .map(|n| (n.start, n.end, n.first, [n.x0, n.y0, n.x1, n.y1]))
                    .collect();
                assert_eq!(got, nodes);
                for (k, &i) in order.iter().enumerate() {
                    assert_eq!(t.pts[k], pts[i as usize]);
                }
            }
        }
    }

    #[test]
    fn box_query_finds_exactly_the_points_in_the_box() {
        let ps = uniform(500, 3);
        let t = KdTree::new(ps.points());
        let mut sorted = t.order.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..500).collect::<Vec<u32>>());
        for (lx, ly, hx, hy) in [
            (0.1, 0.2, 0.4, 0.9),
            (0.0, 0.0, 1.0, 1.0),
            (0.5, 0.5, 0.5, 0.5),
        ] {
            let (lx, ly, hx, hy) = (lx * 1000.0, ly * 1000.0, hx * 1000.0, hy * 1000.0);
            let mut got = Vec::new();
            t.any_in_box(lx, ly, hx, hy, |k| {
                got.push(t.order[k]);
                false
            });
            got.sort_unstable();
            let want: Vec<u32> = (0..500u32)
                .filter(|&i| {
                    let p = ps.p(i as usize);
                    p.x >= lx && p.x <= hx && p.y >= ly && p.y <= hy
                })
                .collect();
            assert_eq!(got, want);
        }
        // Leaves are small and the boxes contain their points.
        for nd in &t.nodes {
            if nd.is_leaf() {
                assert!((nd.end - nd.start) as usize <= LEAF);
            }
            for k in nd.start..nd.end {
                let p = t.pts[k as usize];
                assert!(p.x >= nd.x0 && p.x <= nd.x1 && p.y >= nd.y0 && p.y <= nd.y1);
            }
        }
    }
}
