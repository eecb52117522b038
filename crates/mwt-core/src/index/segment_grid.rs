//! A uniform bucket grid over the bounding box of a point set, with a
//! conservative segment rasterisation: [`SegmentGrid::cells_of_segment`] visits every
//! cell the segment touches (and possibly a few neighbours), never fewer.
//! Two segments that share a point therefore always share a visited cell,
//! which is what the exact conflict searches (validator diagnostics, greedy
//! triangulation) rely on. The grid only narrows the search; every decision
//! is made by the exact predicates.

use crate::geometry::points::{BBox, Point};

/// Geometry of a `gx x gy` grid of square cells of side `cell`.
#[derive(Debug, Clone)]
pub struct SegmentGrid {
    pub minx: f64,
    pub miny: f64,
    pub cell: f64,
    pub gx: usize,
    pub gy: usize,
    /// Slack added around segments when rasterising, absorbing the rounding
    /// of the cell arithmetic (relative 1e-9 of a cell plus the coordinates'
    /// own rounding scale).
    margin: f64,
}

impl SegmentGrid {
    /// A grid with about `target_cells` cells over the bounding box of `pts`
    /// (which must be non-empty and not all equal).
    pub fn new(pts: &[Point], target_cells: usize) -> SegmentGrid {
        let bb = BBox::of(pts);
        let (minx, miny, maxx, maxy) = (bb.x0, bb.y0, bb.x1, bb.y1);
        let (w, h) = bb.extent();
        let target = target_cells.max(1) as f64;
        // Square cells; a degenerate (very flat) box gets one row.
        let mut cell = (w * h / target).sqrt();
        if cell.is_nan() || cell <= 0.0 || w / cell > target || h / cell > target {
            cell = w.max(h) / target;
        }
        let gx = ((w / cell).floor() as usize + 1).max(1);
        let gy = ((h / cell).floor() as usize + 1).max(1);
        let scale = minx.abs().max(maxx.abs()).max(miny.abs()).max(maxy.abs());
        let margin = cell * 1e-9 + scale * 4.0 * f64::EPSILON;
        SegmentGrid {
            minx,
            miny,
            cell,
            gx,
            gy,
            margin,
        }
    }

    /// The rasterisation slack (an upper bound on the rounding of the cell
    /// arithmetic).
    pub fn margin(&self) -> f64 {
        self.margin
    }

    pub fn num_cells(&self) -> usize {
        self.gx * self.gy
    }

    #[inline]
    fn col(&self, x: f64) -> usize {
        let c = ((x - self.minx) / self.cell).floor();
        if c <= 0.0 {
            0
        } else {
            (c as usize).min(self.gx - 1)
        }
    }

    #[inline]
    fn row(&self, y: f64) -> usize {
        let r = ((y - self.miny) / self.cell).floor();
        if r <= 0.0 {
            0
        } else {
            (r as usize).min(self.gy - 1)
        }
    }

    /// (column, row) of the cell containing `p`.
    #[inline]
    pub fn cell_xy(&self, p: Point) -> (usize, usize) {
        (self.col(p.x), self.row(p.y))
    }

    /// Linear index of the cell containing `p`.
    #[inline]
    pub fn cell_of(&self, p: Point) -> usize {
        let (c, r) = self.cell_xy(p);
        r * self.gx + c
    }

    /// Call `f(cell index)` for every cell the closed segment `a`-`b` may
    /// touch (conservative: a superset), column by column.
    pub fn cells_of_segment(&self, a: Point, b: Point, mut f: impl FnMut(usize)) {
        self.try_cells_of_segment(a, b, |c| {
            f(c);
            true
        });
    }

    /// As [`SegmentGrid::cells_of_segment`], stopping as soon as `f` returns false;
    /// returns false if it stopped early.
    pub fn try_cells_of_segment(
        &self,
        a: Point,
        b: Point,
        mut f: impl FnMut(usize) -> bool,
    ) -> bool {
        let m = self.margin;
        let (p, q) = if a.x <= b.x { (a, b) } else { (b, a) };
        let c0 = self.col(p.x - m);
        let c1 = self.col(q.x + m);
        let (ylo_all, yhi_all) = (p.y.min(q.y), p.y.max(q.y));
        let dx = q.x - p.x;
        for c in c0..=c1 {
            let (ylo, yhi) = if c0 == c1 || dx <= 0.0 {
                (ylo_all, yhi_all)
            } else {
                // x-range of the segment inside this column, then its y-range.
                let xl = (self.minx + c as f64 * self.cell - m).max(p.x);
                let xr = (self.minx + (c + 1) as f64 * self.cell + m).min(q.x);
                let slope = (q.y - p.y) / dx;
                let y1 = p.y + (xl - p.x) * slope;
                let y2 = p.y + (xr - p.x) * slope;
                (
                    y1.min(y2).max(ylo_all).min(yhi_all),
                    y1.max(y2).min(yhi_all).max(ylo_all),
                )
            };
            let r0 = self.row(ylo - m);
            let r1 = self.row(yhi + m);
            for r in r0..=r1 {
                if !f(r * self.gx + c) {
                    return false;
                }
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segment_cells_cover_the_segment() {
        let pts: Vec<Point> = (0..100)
            .map(|i| Point::new((i * 37 % 101) as f64, (i * 53 % 97) as f64))
            .collect();
        let g = SegmentGrid::new(&pts, 100);
        for i in 0..pts.len() {
            for j in (i + 1)..pts.len() {
                let mut cells = Vec::new();
                g.cells_of_segment(pts[i], pts[j], |c| cells.push(c));
                // Sample points along the segment: each must be in a visited cell.
                for k in 0..=50 {
                    let t = k as f64 / 50.0;
                    let s = Point::new(
                        pts[i].x + t * (pts[j].x - pts[i].x),
                        pts[i].y + t * (pts[j].y - pts[i].y),
                    );
                    assert!(cells.contains(&g.cell_of(s)), "{i} {j} t={t}");
                }
            }
        }
    }
}
