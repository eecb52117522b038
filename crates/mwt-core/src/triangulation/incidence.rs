//! The edges at each vertex, in compressed-row form: the adjacency that the
//! validator, the mesh, the face tracer and the candidate graphs start from.

use crate::geometry::points::Edge;

/// Row `v` (`adj[start[v]..start[v + 1]]`) lists the edges at vertex `v` as
/// `(neighbour, edge index)`, in the order of the edge list.
#[derive(Debug, Clone)]
pub struct Incidence {
    pub start: Vec<u32>,
    pub adj: Vec<(u32, u32)>,
}

impl Incidence {
    /// The incidence of `edges` on vertices `0..n` (every endpoint `< n`).
    pub fn new(n: usize, edges: &[Edge]) -> Self {
        let mut start = vec![0u32; n + 1];
        for e in edges {
            start[e.a() + 1] += 1;
            start[e.b() + 1] += 1;
        }
        for v in 0..n {
            start[v + 1] += start[v];
        }
        let mut fill: Vec<u32> = start[..n].to_vec();
        let mut adj = vec![(0u32, 0u32); 2 * edges.len()];
        for (id, e) in edges.iter().enumerate() {
            adj[fill[e.a()] as usize] = (e.1, id as u32);
            fill[e.a()] += 1;
            adj[fill[e.b()] as usize] = (e.0, id as u32);
            fill[e.b()] += 1;
        }
        Incidence { start, adj }
    }

    /// The slots of row `v` in `adj`.
    #[inline]
    pub fn range(&self, v: usize) -> std::ops::Range<usize> {
        self.start[v] as usize..self.start[v + 1] as usize
    }

    #[inline]
    pub fn row(&self, v: usize) -> &[(u32, u32)] {
        &self.adj[self.range(v)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::edges;

    #[test]
    fn rows_list_each_edge_at_both_ends_in_edge_order() {
        let es = edges(&[(0, 1), (1, 2), (0, 2), (2, 3)]);
        let inc = Incidence::new(5, &es);
        assert_eq!(inc.row(0), &[(1, 0), (2, 2)]);
        assert_eq!(inc.row(1), &[(0, 0), (2, 1)]);
        assert_eq!(inc.row(2), &[(1, 1), (0, 2), (3, 3)]);
        assert_eq!(inc.row(3), &[(2, 3)]);
        assert!(inc.row(4).is_empty());
        assert_eq!(inc.adj.len(), 2 * es.len());
    }
}
