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
    /// `edges` must be sorted and without duplicates.
    pub fn new(n: usize, edges: Vec<Edge>) -> Self {
        let mut inc = Incidence::new(n, &edges);
        for v in 0..n {
            let r = inc.range(v);
            inc.adj[r].sort_unstable();
        }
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
