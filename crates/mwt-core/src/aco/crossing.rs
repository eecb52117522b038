//! All-pairs crossing structure: for every pair of input points (an "edge id"
//! over the n(n-1)/2 pairs) a bitset of the pairs it conflicts with in the
//! sense of [`segments_conflict`] (proper crossing, an endpoint touching the
//! other segment's interior, collinear overlap), plus the set of pairs that
//! pass through a third input point and so can never be triangulation edges.
//!
//! Computed once per instance (`Arc` it to share across runs). Memory is
//! `m * ceil(m/64) * 8` bytes for m = n(n-1)/2: 50 MB at n = 200; see
//! [`CrossingTable::bytes_for`]. Construction is exact and avoids the
//! m^2 pair tests: for edge (a, b) and a point c strictly left of it, the
//! points d such that cd properly crosses ab are exactly the points strictly
//! right of ab that see a and b on opposite sides of line cd; that is a word-wise
//! AND of per-(point, point) side bitsets built from the exact orientation of
//! every triple. Degenerate contacts (an endpoint in the other segment's
//! interior) are added from the per-point lists of segments through it.

use crate::geometry::points::{Edge, PointSet};
use crate::geometry::predicates::{orient, point_in_segment_interior};
use std::cmp::Ordering;

/// Dense id of the pair (a, b), a < b < n, in row-major upper-triangle order
/// (so ids increase with `Edge` order).
#[inline]
pub fn edge_id(n: usize, a: usize, b: usize) -> usize {
    debug_assert!(a < b && b < n);
    a * (2 * n - a - 1) / 2 + (b - a - 1)
}

/// Number of point pairs.
#[inline]
pub fn pair_count(n: usize) -> usize {
    n * (n - 1) / 2
}

/// Conflict bitsets over all point pairs of one instance.
#[derive(Debug, Clone)]
pub struct CrossingTable {
    n: usize,
    m: usize,
    /// Words per row.
    words: usize,
    /// Row-major: row e is `bits[e * words..(e + 1) * words]`.
    bits: Vec<u64>,
    /// Pairs whose open segment contains a third input point.
    unusable: Vec<u64>,
    /// id -> (a, b).
    ends: Vec<(u32, u32)>,
}

/// Largest table built without complaint (bytes); about n = 340.
pub const MAX_TABLE_BYTES: usize = 512 << 20;

impl CrossingTable {
    /// Bytes of the conflict bitsets for n points.
    pub fn bytes_for(n: usize) -> usize {
        let m = pair_count(n);
        m * m.div_ceil(64) * 8
    }

    /// Build the table for `ps`. Errors if it would exceed [`MAX_TABLE_BYTES`].
    pub fn new(ps: &PointSet) -> crate::MwtResult<Self> {
        let n = ps.len();
        let bytes = Self::bytes_for(n);
        if bytes > MAX_TABLE_BYTES {
            return Err(crate::MwtError::param(
                "candidates",
                format!(
                    "the all-pairs crossing table for n = {n} needs {} MB (limit {} MB); \
                     use a restricted candidate set (candidates='local' or 'diamond')",
                    bytes >> 20,
                    MAX_TABLE_BYTES >> 20
                ),
            ));
        }
        Ok(Self::build(ps))
    }

    fn build(ps: &PointSet) -> Self {
        let pts = ps.points();
        let n = pts.len();
        let m = pair_count(n);
        let words = m.div_ceil(64);
        let pw = n.div_ceil(64); // words of a point bitset
                                 // left[(c*n + x)*pw..]: points d with orient(c, x, d) > 0; right: < 0.
        let mut left = vec![0u64; n * n * pw];
        let mut right = vec![0u64; n * n * pw];
        // through[p]: ids of pairs whose open segment contains p.
        let mut through: Vec<Vec<u32>> = vec![Vec::new(); n];
        let mut unusable = vec![0u64; words];
        let set = |v: &mut [u64], c: usize, x: usize, d: usize| {
            v[(c * n + x) * pw + d / 64] |= 1u64 << (d % 64);
        };
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    let o = orient(pts[i], pts[j], pts[k]);
                    // The six permutations: even ones keep the sign, odd ones flip it.
                    let even = [(i, j, k), (j, k, i), (k, i, j)];
                    let odd = [(j, i, k), (i, k, j), (k, j, i)];
                    match o {
                        Ordering::Greater => {
                            for (a, b, c) in even {
                                set(&mut left, a, b, c);
                            }
                            for (a, b, c) in odd {
                                set(&mut right, a, b, c);
                            }
                        }
                        Ordering::Less => {
                            for (a, b, c) in even {
                                set(&mut right, a, b, c);
                            }
                            for (a, b, c) in odd {
                                set(&mut left, a, b, c);
                            }
                        }
                        Ordering::Equal => {
                            // Exactly one of the three lies between the other two.
                            for (p, (a, b)) in [(i, (j, k)), (j, (i, k)), (k, (i, j))] {
                                if point_in_segment_interior(pts[a], pts[b], pts[p]) {
                                    let id = edge_id(n, a.min(b), a.max(b));
                                    through[p].push(id as u32);
                                    unusable[id / 64] |= 1u64 << (id % 64);
                                }
                            }
                        }
                    }
                }
            }
        }
        let mut ends = Vec::with_capacity(m);
        for a in 0..n {
            for b in a + 1..n {
                ends.push((a as u32, b as u32));
            }
        }
        let mut bits = vec![0u64; m * words];
        let mut dset = vec![0u64; pw];
        for (e, &(a, b)) in ends.iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            let row = &mut bits[e * words..(e + 1) * words];
            let lab = &left[(a * n + b) * pw..(a * n + b + 1) * pw];
            let rab = &right[(a * n + b) * pw..(a * n + b + 1) * pw];
            // Proper crossings: c strictly left of ab, d strictly right, and
            // a, b strictly on opposite sides of line cd.
            for (cw, &lw) in lab.iter().enumerate() {
                let mut lw = lw;
                while lw != 0 {
                    let c = cw * 64 + lw.trailing_zeros() as usize;
                    lw &= lw - 1;
                    let lca = &left[(c * n + a) * pw..(c * n + a + 1) * pw];
                    let rca = &right[(c * n + a) * pw..(c * n + a + 1) * pw];
                    let lcb = &left[(c * n + b) * pw..(c * n + b + 1) * pw];
                    let rcb = &right[(c * n + b) * pw..(c * n + b + 1) * pw];
                    for w in 0..pw {
                        dset[w] = rab[w] & ((lca[w] & rcb[w]) | (rca[w] & lcb[w]));
                    }
                    for (dw, &x) in dset.iter().enumerate() {
                        let mut x = x;
                        while x != 0 {
                            let d = dw * 64 + x.trailing_zeros() as usize;
                            x &= x - 1;
                            let f = edge_id(n, c.min(d), c.max(d));
                            row[f / 64] |= 1u64 << (f % 64);
                        }
                    }
                }
            }
            // Degenerate contacts: a or b inside another segment, or another
            // segment's endpoint inside ab (then ab itself is unusable).
            for p in [a, b] {
                for &f in &through[p] {
                    row[f as usize / 64] |= 1u64 << (f % 64);
                }
            }
        }
        // A point c inside ab conflicts ab with every segment ending at c
        // (except the overlapping halves' own ids, which are still conflicts:
        // c-a and c-b overlap ab).
        for (c, list) in through.iter().enumerate() {
            for &e in list {
                let e = e as usize;
                for x in 0..n {
                    if x != c {
                        let f = edge_id(n, c.min(x), c.max(x));
                        bits[e * words + f / 64] |= 1u64 << (f % 64);
                    }
                }
            }
        }
        CrossingTable {
            n,
            m,
            words,
            bits,
            unusable,
            ends,
        }
    }

    #[inline]
    pub fn n(&self) -> usize {
        self.n
    }
    /// Number of pairs n(n-1)/2.
    #[inline]
    pub fn pairs(&self) -> usize {
        self.m
    }
    /// Words (u64) per conflict row.
    #[inline]
    pub fn words_per_row(&self) -> usize {
        self.words
    }
    #[inline]
    pub fn id(&self, e: Edge) -> usize {
        edge_id(self.n, e.a(), e.b())
    }
    #[inline]
    pub fn edge(&self, id: usize) -> Edge {
        let (a, b) = self.ends[id];
        Edge(a, b)
    }
    /// The conflict bitset of pair `id` (bit f set iff f conflicts with id).
    #[inline]
    pub fn row(&self, id: usize) -> &[u64] {
        &self.bits[id * self.words..(id + 1) * self.words]
    }
    #[inline]
    pub fn conflicts(&self, e: usize, f: usize) -> bool {
        self.bits[e * self.words + f / 64] >> (f % 64) & 1 == 1
    }
    /// True if the open segment of pair `id` contains a third input point.
    #[inline]
    pub fn is_unusable(&self, id: usize) -> bool {
        self.unusable[id / 64] >> (id % 64) & 1 == 1
    }
    /// The unusable-pair bitset (m bits).
    pub fn unusable_bits(&self) -> &[u64] {
        &self.unusable
    }
    /// Heap bytes held.
    pub fn bytes(&self) -> usize {
        (self.bits.len() + self.unusable.len()) * 8 + self.ends.len() * 8
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::points::Point;
    use crate::geometry::predicates::segments_conflict;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn check_against_predicates(ps: &PointSet) {
        let t = CrossingTable::new(ps).unwrap();
        let pts = ps.points();
        let n = ps.len();
        for e in 0..t.pairs() {
            let Edge(a, b) = t.edge(e);
            let (a, b) = (a as usize, b as usize);
            assert_eq!(t.id(Edge::new(a as u32, b as u32)), e);
            let through = (0..n).any(|p| point_in_segment_interior(pts[a], pts[b], pts[p]));
            assert_eq!(t.is_unusable(e), through, "unusable {a}-{b}");
            for f in 0..t.pairs() {
                let Edge(c, d) = t.edge(f);
                let (c, d) = (c as usize, d as usize);
                let want = segments_conflict((a, pts[a]), (b, pts[b]), (c, pts[c]), (d, pts[d]));
                assert_eq!(t.conflicts(e, f), want, "{a}-{b} vs {c}-{d}");
            }
        }
    }

    #[test]
    fn ids_are_dense_and_ordered() {
        let n = 7;
        let mut k = 0;
        for a in 0..n {
            for b in a + 1..n {
                assert_eq!(edge_id(n, a, b), k);
                k += 1;
            }
        }
        assert_eq!(k, pair_count(n));
    }

    #[test]
    fn matches_predicates_random() {
        let mut rng = Pcg64::seed_from_u64(3);
        for n in [4usize, 9, 23, 70] {
            let pts = (0..n)
                .map(|_| Point::new(rng.random::<f64>() * 100.0, rng.random::<f64>() * 100.0))
                .collect();
            check_against_predicates(&PointSet::new(pts).unwrap());
        }
    }

    #[test]
    fn matches_predicates_collinear_grid() {
        let mut pts = Vec::new();
        for x in 0..5 {
            for y in 0..4 {
                pts.push(Point::new(x as f64, y as f64));
            }
        }
        // and a point on a long diagonal
        pts.push(Point::new(10.0, 7.5));
        check_against_predicates(&PointSet::new(pts).unwrap());
    }

    #[test]
    fn size_formula() {
        assert!(CrossingTable::bytes_for(200) < 50_000_000);
        let mut rng = Pcg64::seed_from_u64(1);
        let pts = (0..30)
            .map(|_| Point::new(rng.random::<f64>(), rng.random::<f64>()))
            .collect();
        let t = CrossingTable::new(&PointSet::new(pts).unwrap()).unwrap();
        assert!(t.bytes() >= CrossingTable::bytes_for(30));
    }
}
