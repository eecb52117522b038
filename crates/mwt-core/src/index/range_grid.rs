//! A uniform bucket grid over a point set (cells in compressed-row form), for
//! range queries on near-uniform inputs: the diamond test, the empty-triangle
//! test and segment crossing queries of the exact solver.

use crate::geometry::points::{BBox, Point};

/// Points bucketed into `nx * ny` rectangular cells covering their bounding box.
#[derive(Debug, Clone)]
pub struct RangeGrid {
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
    pub nx: usize,
    pub ny: usize,
    pub cx: f64,
    pub cy: f64,
    /// `start[c]..start[c + 1]` indexes `items` for cell `c = iy * nx + ix`.
    start: Vec<u32>,
    items: Vec<u32>,
}

impl RangeGrid {
    /// A grid with about `per_cell` points per cell on uniform input.
    pub fn new(pts: &[Point], per_cell: f64) -> Self {
        let n = pts.len().max(1);
        let bb = BBox::of(pts);
        let (x0, y0, x1, y1) = (bb.x0, bb.y0, bb.x1, bb.y1);
        let (w, h) = bb.extent();
        let cells = (n as f64 / per_cell).max(1.0);
        let cap = 4 * n;
        let nx = ((cells * w / h).sqrt().round() as usize).clamp(1, cap);
        let ny = ((cells * h / w).sqrt().round() as usize).clamp(1, (cap / nx).max(1));
        let cx = w / nx as f64;
        let cy = h / ny as f64;
        let mut g = RangeGrid {
            x0,
            y0,
            x1,
            y1,
            nx,
            ny,
            cx,
            cy,
            start: vec![0; nx * ny + 1],
            items: vec![0; pts.len()],
        };
        let cell_of: Vec<usize> = pts.iter().map(|&p| g.cell(p)).collect();
        for &c in &cell_of {
            g.start[c + 1] += 1;
        }
        for c in 0..nx * ny {
            g.start[c + 1] += g.start[c];
        }
        let mut fill: Vec<u32> = g.start[..nx * ny].to_vec();
        for (i, &c) in cell_of.iter().enumerate() {
            g.items[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        g
    }

    #[inline]
    pub fn ix(&self, x: f64) -> usize {
        // Truncation is the floor for v >= 0 (no libm call); NaN and v < 0 give 0.
        let v = (x - self.x0) / self.cx;
        if v >= 0.0 {
            (v as usize).min(self.nx - 1)
        } else {
            0
        }
    }
    #[inline]
    pub fn iy(&self, y: f64) -> usize {
        // Truncation is the floor for v >= 0 (no libm call); NaN and v < 0 give 0.
        let v = (y - self.y0) / self.cy;
        if v >= 0.0 {
            (v as usize).min(self.ny - 1)
        } else {
            0
        }
    }
    #[inline]
    pub fn cell(&self, p: Point) -> usize {
        self.iy(p.y) * self.nx + self.ix(p.x)
    }
    /// Points of cell (ix, iy).
    #[inline]
    pub fn cell_items(&self, ix: usize, iy: usize) -> &[u32] {
        let c = iy * self.nx + ix;
        &self.items[self.start[c] as usize..self.start[c + 1] as usize]
    }
    /// Smaller cell side.
    #[inline]
    pub fn cmin(&self) -> f64 {
        self.cx.min(self.cy)
    }

    /// Call `f(i)` for every point whose cell meets the box [lx,hx] x [ly,hy]
    /// (a superset of the points in the box; the caller tests exactly). The
    /// box is widened by a relative margin so rounding never loses a point.
    #[inline]
    pub fn for_each_in_box(&self, lx: f64, ly: f64, hx: f64, hy: f64, mut f: impl FnMut(u32)) {
        self.any_in_box(lx, ly, hx, hy, |i| {
            f(i);
            false
        });
    }

    /// The cell columns ax..=bx and rows ay..=by under the box, widened by a
    /// relative margin so that rounding never loses a point.
    #[inline]
    fn cell_span(&self, lx: f64, ly: f64, hx: f64, hy: f64) -> (usize, usize, usize, usize) {
        let mx = (hx - lx).abs() * 1e-9 + self.cx * 1e-9;
        let my = (hy - ly).abs() * 1e-9 + self.cy * 1e-9;
        (
            self.ix(lx - mx),
            self.ix(hx + mx),
            self.iy(ly - my),
            self.iy(hy + my),
        )
    }

    /// As [`RangeGrid::for_each_in_box`], stopping at the first point for
    /// which `f` returns true; returns whether one did.
    #[inline]
    pub fn any_in_box(
        &self,
        lx: f64,
        ly: f64,
        hx: f64,
        hy: f64,
        mut f: impl FnMut(u32) -> bool,
    ) -> bool {
        let (ax, bx, ay, by) = self.cell_span(lx, ly, hx, hy);
        for iy in ay..=by {
            for ix in ax..=bx {
                for &i in self.cell_items(ix, iy) {
                    if f(i) {
                        return true;
                    }
                }
            }
        }
        false
    }

    /// The points of cells ax..=bx of row iy, in one slice (the cells of a
    /// row are contiguous).
    #[inline]
    pub fn row_items(&self, iy: usize, ax: usize, bx: usize) -> &[u32] {
        let r = iy * self.nx;
        &self.items[self.start[r + ax] as usize..self.start[r + bx + 1] as usize]
    }

    /// The number of points that [`RangeGrid::for_each_in_box`] would visit
    /// (O(rows): the cells of a row are contiguous).
    #[inline]
    pub fn count_in_box(&self, lx: f64, ly: f64, hx: f64, hy: f64) -> usize {
        let (ax, bx, ay, by) = self.cell_span(lx, ly, hx, hy);
        (ay..=by)
            .map(|iy| (self.start[iy * self.nx + bx + 1] - self.start[iy * self.nx + ax]) as usize)
            .sum()
    }
}
