//! The candidate graph: edges by id, adjacency in compressed-row form sorted
//! by neighbour index (edge-id lookup by binary search).

use crate::geometry::points::Edge;
use crate::triangulation::incidence::Incidence;

#[derive(Debug, Clone)]
pub struct CandidateGraph {
    pub edges: Vec<Edge>,
    start: Vec<u32>,
    /// (neighbour, edge id), sorted by neighbour within each row.
    adj: Vec<(u32, u32)>,
}

impl CandidateGraph {
    /// `edges` must be sorted and without duplicates. Then every row is
    /// sorted by neighbour as built: row v gets the edges (u, v), u < v, in
    /// the order of u, and after them (all edges with first end v come
    /// later in the list) the edges (v, w) in the order of w.
    pub fn new(n: usize, edges: Vec<Edge>) -> Self {
        debug_assert!(edges.windows(2).all(|p| p[0] < p[1]));
        let inc = Incidence::new(n, &edges);
        debug_assert!((0..n).all(|v| inc.row(v).windows(2).all(|p| p[0].0 < p[1].0)));
        CandidateGraph {
            edges,
            start: inc.start,
            adj: inc.adj,
        }
    }
    #[inline]
    pub fn n(&self) -> usize {
        self.start.len() - 1
    }
    #[inline]
    pub fn neighbours(&self, u: usize) -> &[(u32, u32)] {
        &self.adj[self.start[u] as usize..self.start[u + 1] as usize]
    }
    /// Frees the adjacency rows (most of the memory), keeping `edges`:
    /// afterwards only `edges` may be used ([`Self::neighbours`] and
    /// [`Self::edge_id`] panic).
    pub fn release_rows(&mut self) {
        self.start = Vec::new();
        self.adj = Vec::new();
    }
    /// Id of edge (u, v), if it is a candidate.
    #[inline]
    pub fn edge_id(&self, u: usize, v: usize) -> Option<u32> {
        let row = self.neighbours(u);
        row.binary_search_by_key(&(v as u32), |&(w, _)| w)
            .ok()
            .map(|k| row[k].1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// Rows come out sorted by neighbour from a sorted edge list (no sort
    /// needed), and every edge is found by its ends in both directions.
    #[test]
    fn rows_are_sorted_and_edge_ids_found() {
        let mut rng = Pcg64::seed_from_u64(3);
        let n = 60u32;
        let edges: Vec<Edge> = (0..n)
            .flat_map(|a| (a + 1..n).map(move |b| Edge(a, b)))
            .filter(|_| rng.random::<f64>() < 0.2)
            .collect();
        let g = CandidateGraph::new(n as usize, edges.clone());
        for v in 0..n as usize {
            assert!(
                g.neighbours(v).windows(2).all(|p| p[0].0 < p[1].0),
                "row {v}"
            );
        }
        for (id, e) in edges.iter().enumerate() {
            assert_eq!(g.edge_id(e.a(), e.b()), Some(id as u32));
            assert_eq!(g.edge_id(e.b(), e.a()), Some(id as u32));
        }
        let missing = (0..n).flat_map(|a| (a + 1..n).map(move |b| Edge(a, b)));
        for e in missing.filter(|e| edges.binary_search(e).is_err()).take(50) {
            assert_eq!(g.edge_id(e.a(), e.b()), None);
        }
    }
}
