//! §2.1 Encoding: a triangulation as the 0/1 matrix of its edges, stored as
//! a bitset over the n(n-1)/2 point pairs, together with the half-edge
//! [`Mesh`] the operators need (triangles on each side of an edge, flips).
//!
//! Pairs are numbered row by row, (0,1), (0,2), ..., (1,2), ...: the bit
//! order is the lexicographic edge order, so summing the lengths of the set
//! bits in order is exactly [`crate::geometry::weight::total_weight`]'s canonical sum.
//! (The paper's lower-triangular matrix holds the same bits.)

use super::fitness::Lengths;
use crate::geometry::points::Edge;
use crate::triangulation::mesh::Mesh;

/// Numbering of the n(n-1)/2 unordered pairs and its inverse.
#[derive(Debug, Clone)]
pub struct PairIndex {
    n: usize,
    row_start: Vec<usize>,
    pairs: Vec<Edge>,
}

impl PairIndex {
    pub fn new(n: usize) -> Self {
        let mut row_start = Vec::with_capacity(n);
        let mut pairs = Vec::with_capacity(n * (n - 1) / 2);
        for a in 0..n {
            row_start.push(pairs.len());
            for b in a + 1..n {
                pairs.push(Edge(a as u32, b as u32));
            }
        }
        PairIndex {
            n,
            row_start,
            pairs,
        }
    }
    /// Number of pairs, n(n-1)/2.
    #[inline]
    pub fn len(&self) -> usize {
        self.pairs.len()
    }
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }
    #[inline]
    pub fn n(&self) -> usize {
        self.n
    }
    /// Index of the (normalised) edge.
    #[inline]
    pub fn index(&self, e: Edge) -> usize {
        self.row_start[e.a()] + e.b() - e.a() - 1
    }
    /// The edge of pair `k`.
    #[inline]
    pub fn edge(&self, k: usize) -> Edge {
        self.pairs[k]
    }
}

/// A bitset over the pairs: bit k set iff pair k is an edge.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct EdgeBits {
    words: Vec<u64>,
}

impl EdgeBits {
    pub fn new(pairs: usize) -> Self {
        EdgeBits {
            words: vec![0; pairs.div_ceil(64)],
        }
    }
    #[inline]
    pub fn words(&self) -> &[u64] {
        &self.words
    }
    #[inline]
    pub fn get(&self, k: usize) -> bool {
        self.words[k >> 6] >> (k & 63) & 1 == 1
    }
    #[inline]
    pub fn set(&mut self, k: usize) {
        self.words[k >> 6] |= 1 << (k & 63);
    }
    #[inline]
    pub fn clear(&mut self, k: usize) {
        self.words[k >> 6] &= !(1 << (k & 63));
    }
    #[inline]
    pub fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }
    /// Number of pairs in exactly one of `self` and `other` (|M1 XOR M2|).
    #[inline]
    pub fn xor_count(&self, other: &EdgeBits) -> usize {
        self.words
            .iter()
            .zip(&other.words)
            .map(|(a, b)| (a ^ b).count_ones() as usize)
            .sum()
    }
    /// Index of the `r`-th (0-based) set bit of `self XOR other`.
    pub fn nth_xor(&self, other: &EdgeBits, mut r: usize) -> Option<usize> {
        for (i, (a, b)) in self.words.iter().zip(&other.words).enumerate() {
            let mut x = a ^ b;
            let c = x.count_ones() as usize;
            if r >= c {
                r -= c;
                continue;
            }
            for _ in 0..r {
                x &= x - 1;
            }
            return Some(i * 64 + x.trailing_zeros() as usize);
        }
        None
    }
    /// Set bits in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.words.iter().enumerate().flat_map(|(i, &w)| {
            let mut x = w;
            std::iter::from_fn(move || {
                if x == 0 {
                    None
                } else {
                    let t = x.trailing_zeros() as usize;
                    x &= x - 1;
                    Some(i * 64 + t)
                }
            })
        })
    }
    /// `self = other AND NOT mask`, reusing the allocation.
    pub fn assign_and_not(&mut self, other: &EdgeBits, mask: &EdgeBits) {
        self.words.clear();
        self.words
            .extend(other.words.iter().zip(&mask.words).map(|(a, m)| a & !m));
    }
    #[inline]
    pub fn copy_from(&mut self, other: &EdgeBits) {
        self.words.clone_from(&other.words);
    }
}

/// One string of the population: its edge bits, its mesh and its weight
/// (fitness is derived, §2.2): `fixed` is the exact fixed-point total of
/// its edges (see [`super::fitness`]), `weight` the same as f64.
#[derive(Debug, Clone)]
pub struct Individual {
    pub bits: EdgeBits,
    pub mesh: Mesh,
    pub fixed: i128,
    pub weight: f64,
}

impl Individual {
    /// Build the bits from the mesh; the weight is left for the caller.
    pub fn from_mesh(mesh: Mesh, pairs: &PairIndex) -> Self {
        let mut bits = EdgeBits::new(pairs.len());
        for h in mesh.edge_half_edges() {
            bits.set(pairs.index(mesh.edge(h)));
        }
        Individual {
            bits,
            mesh,
            fixed: 0,
            weight: f64::NAN,
        }
    }
    /// Add `delta` to the fixed-point weight and refresh the f64 weight.
    #[inline]
    pub fn add_weight(&mut self, delta: i128, lengths: &Lengths) {
        self.fixed += delta;
        self.weight = lengths.to_f64(self.fixed);
    }
    /// Recompute the f64 weight from the exact one.
    #[inline]
    pub fn refresh_weight(&mut self, lengths: &Lengths) {
        self.weight = lengths.to_f64(self.fixed);
    }
    /// Does this triangulation contain `e`?
    #[inline]
    pub fn has(&self, pairs: &PairIndex, e: Edge) -> bool {
        self.bits.get(pairs.index(e))
    }
    pub fn copy_from(&mut self, other: &Individual) {
        self.bits.copy_from(&other.bits);
        self.mesh.copy_from(&other.mesh);
        self.fixed = other.fixed;
        self.weight = other.weight;
    }
    /// The edges, sorted (bit order is the lexicographic order).
    pub fn edges(&self, pairs: &PairIndex) -> Vec<Edge> {
        self.bits.iter().map(|k| pairs.edge(k)).collect()
    }
    /// Bits and mesh describe the same edge set.
    pub fn is_consistent(&self, pairs: &PairIndex) -> bool {
        self.mesh.edges() == self.edges(pairs)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn pair_numbering_is_lexicographic() {
        let p = PairIndex::new(7);
        assert_eq!(p.len(), 21);
        for k in 0..p.len() {
            assert_eq!(p.index(p.edge(k)), k);
            if k > 0 {
                assert!(p.edge(k - 1) < p.edge(k));
            }
        }
    }
    #[test]
    fn bit_ops() {
        let mut a = EdgeBits::new(200);
        let mut b = EdgeBits::new(200);
        for k in [0, 5, 63, 64, 130, 199] {
            a.set(k);
        }
        for k in [5, 64, 100] {
            b.set(k);
        }
        assert_eq!(a.count(), 6);
        assert_eq!(a.xor_count(&b), 5);
        let x: Vec<usize> = (0..5).map(|r| a.nth_xor(&b, r).unwrap()).collect();
        assert_eq!(x, vec![0, 63, 100, 130, 199]);
        assert_eq!(a.nth_xor(&b, 5), None);
        assert_eq!(a.iter().collect::<Vec<_>>(), vec![0, 5, 63, 64, 130, 199]);
        a.clear(63);
        assert!(!a.get(63) && a.get(64));
        let mut c = EdgeBits::new(200);
        c.assign_and_not(&a, &b);
        assert_eq!(c.iter().collect::<Vec<_>>(), vec![0, 130, 199]);
    }
}
