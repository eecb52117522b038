//! A uniform point grid (about one point per cell) with box and k-nearest
//! queries, for the RNG's lune test and the ACO's `local` candidate set.

use crate::geometry::points::{BBox, Point};

/// A uniform grid of point indices for range queries.
pub struct NeighbourGrid {
    pub x0: f64,
    pub y0: f64,
    pub cell: f64,
    pub nx: usize,
    pub ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
}

impl NeighbourGrid {
    pub fn new(pts: &[Point]) -> Self {
        let bb = BBox::of(pts);
        let (x0, y0) = (bb.x0, bb.y0);
        let n = pts.len();
        let (w, h) = bb.extent();
        // About one point per cell; at most ~4n cells even for thin boxes.
        let mut cell = (w * h / n as f64).sqrt();
        if !cell.is_finite() || cell <= 0.0 {
            cell = w.max(h);
        }
        cell = cell.max(w.max(h) / (4 * n) as f64);
        let nx = ((w / cell) as usize + 1).min(4 * n);
        let ny = ((h / cell) as usize + 1).min(4 * n);
        let mut grid = NeighbourGrid {
            x0,
            y0,
            cell,
            nx,
            ny,
            start: vec![0; nx * ny + 1],
            items: vec![0; n],
        };
        let cells: Vec<usize> = pts.iter().map(|&p| grid.cell_of(p)).collect();
        for &c in &cells {
            grid.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        for (i, &c) in cells.iter().enumerate() {
            grid.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid
    }

    #[inline]
    pub fn coord(&self, v: f64, v0: f64, len: usize) -> usize {
        let c = ((v - v0) / self.cell).floor();
        if c <= 0.0 {
            0
        } else {
            (c as usize).min(len - 1)
        }
    }

    #[inline]
    pub fn cell_of(&self, p: Point) -> usize {
        self.coord(p.y, self.y0, self.ny) * self.nx + self.coord(p.x, self.x0, self.nx)
    }

    /// Calls `f` for every point in the cells meeting the box; stops when `f` returns true.
    pub fn any_in_box(&self, lo: Point, hi: Point, mut f: impl FnMut(usize) -> bool) -> bool {
        let (cx0, cx1) = (
            self.coord(lo.x, self.x0, self.nx),
            self.coord(hi.x, self.x0, self.nx),
        );
        let (cy0, cy1) = (
            self.coord(lo.y, self.y0, self.ny),
            self.coord(hi.y, self.y0, self.ny),
        );
        for cy in cy0..=cy1 {
            for cx in cx0..=cx1 {
                let c = cy * self.nx + cx;
                for &i in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
                    if f(i as usize) {
                        return true;
                    }
                }
            }
        }
        false
    }
}

impl NeighbourGrid {
    /// Points in cell `c`.
    #[inline]
    pub fn cell_items(&self, c: usize) -> &[u32] {
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Cell coordinates (cx, cy) of p.
    #[inline]
    pub fn cell_xy(&self, p: Point) -> (usize, usize) {
        (
            self.coord(p.x, self.x0, self.nx),
            self.coord(p.y, self.y0, self.ny),
        )
    }

    /// The k nearest other points of point `i` (by squared distance, ties by
    /// index), nearest first. Searches square rings of cells outwards.
    pub fn k_nearest(&self, pts: &[Point], i: usize, k: usize) -> Vec<usize> {
        let k = k.min(pts.len() - 1);
        let p = pts[i];
        let (cx, cy) = self.cell_xy(p);
        let mut found: Vec<(f64, usize)> = Vec::new();
        let max_ring = self.nx.max(self.ny);
        for ring in 0..=max_ring {
            let (x0, x1) = (cx.saturating_sub(ring), (cx + ring).min(self.nx - 1));
            let (y0, y1) = (cy.saturating_sub(ring), (cy + ring).min(self.ny - 1));
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let on_ring =
                        x + ring == cx || x == cx + ring || y + ring == cy || y == cy + ring;
                    if !on_ring {
                        continue;
                    }
                    for &j in self.cell_items(y * self.nx + x) {
                        let j = j as usize;
                        if j != i {
                            found.push((p.dist2(pts[j]), j));
                        }
                    }
                }
            }
            if found.len() >= k {
                found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                // Every point outside the searched square is farther than
                // ring * cell from p (p lies in the centre cell).
                let reach = ring as f64 * self.cell;
                if found[k - 1].0 <= reach * reach || ring == max_ring {
                    break;
                }
            }
        }
        found.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        found.truncate(k);
        found.into_iter().map(|(_, j)| j).collect()
    }
}
