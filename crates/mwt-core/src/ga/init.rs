//! Initial population (Algorithm 2, step i). The paper only says PopuSize
//! strings; three constructions are offered (docs/ga.md discusses them):
//!
//! - [`random_insertion`]: insert the points in random order into a growing
//!   triangulation: a point inside a triangle splits it in three, a point
//!   on an edge splits the edge, a point outside is joined to every hull
//!   edge it strictly sees. No legalisation, so the result is a genuinely
//!   random (and heavy) triangulation.
//! - [`random_flips`] of a base triangulation (Delaunay or greedy): a random
//!   walk on the flip graph.

use crate::geometry::points::Point;
use crate::geometry::predicates::orient;
use crate::triangulation::mesh::{HalfEdge, Mesh};
use rand::seq::SliceRandom;
use rand::Rng;
use rand_pcg::Pcg64;
use std::cmp::Ordering;

const NONE: u32 = u32::MAX;

/// Growing triangulation for [`random_insertion`].
struct Builder<'a> {
    pts: &'a [Point],
    origin: Vec<u32>,
    twin: Vec<u32>,
    out: Vec<u32>,
}

impl Builder<'_> {
    fn set_tri(&mut self, t: usize, [a, b, c]: [u32; 3]) {
        if 3 * t == self.origin.len() {
            self.origin.extend([a, b, c]);
            self.twin.extend([NONE; 3]);
        } else {
            self.origin[3 * t..3 * t + 3].copy_from_slice(&[a, b, c]);
            self.twin[3 * t..3 * t + 3].fill(NONE);
        }
        self.out[a as usize] = 3 * t as u32;
        self.out[b as usize] = 3 * t as u32 + 1;
        self.out[c as usize] = 3 * t as u32 + 2;
    }
    fn link(&mut self, h: u32, g: u32) {
        if h != NONE {
            self.twin[h as usize] = g;
        }
        if g != NONE {
            self.twin[g as usize] = h;
        }
    }
    fn tri_count(&self) -> usize {
        self.origin.len() / 3
    }
    fn p(&self, v: u32) -> Point {
        self.pts[v as usize]
    }

    /// Insert point `v` into the current triangulation.
    fn insert(&mut self, v: u32) {
        let pv = self.p(v);
        for t in 0..self.tri_count() {
            let [a, b, c] = [
                self.origin[3 * t],
                self.origin[3 * t + 1],
                self.origin[3 * t + 2],
            ];
            let o = [
                orient(self.p(a), self.p(b), pv),
                orient(self.p(b), self.p(c), pv),
                orient(self.p(c), self.p(a), pv),
            ];
            if o.contains(&Ordering::Less) {
                continue;
            }
            match o.iter().position(|&x| x == Ordering::Equal) {
                None => return self.split_triangle(t, v),
                Some(k) => return self.split_edge(3 * t as u32 + k as u32, v),
            }
        }
        self.insert_outside(v);
    }

    fn split_triangle(&mut self, t: usize, v: u32) {
        let b0 = 3 * t;
        let [a, b, c] = [self.origin[b0], self.origin[b0 + 1], self.origin[b0 + 2]];
        let [tab, tbc, tca] = [self.twin[b0], self.twin[b0 + 1], self.twin[b0 + 2]];
        let (t1, t2) = (self.tri_count(), self.tri_count() + 1);
        self.set_tri(t, [a, b, v]);
        self.set_tri(t1, [b, c, v]);
        self.set_tri(t2, [c, a, v]);
        let (h, h1, h2) = (3 * t as u32, 3 * t1 as u32, 3 * t2 as u32);
        self.link(h, tab);
        self.link(h1, tbc);
        self.link(h2, tca);
        self.link(h + 1, h1 + 2); // b->v / v->b
        self.link(h1 + 1, h2 + 2); // c->v / v->c
        self.link(h2 + 1, h + 2); // a->v / v->a
    }

    /// `v` lies in the interior of half-edge `h`'s edge.
    fn split_edge(&mut self, h: u32, v: u32) {
        let hh = HalfEdge(h);
        let (hn, hp) = (hh.next().0, hh.prev().0);
        let (a, b, c) = (
            self.origin[h as usize],
            self.origin[hn as usize],
            self.origin[hp as usize],
        );
        let (tbc, tca) = (self.twin[hn as usize], self.twin[hp as usize]);
        let g = self.twin[h as usize];
        let t = hh.face().idx();
        let t1 = self.tri_count();
        self.set_tri(t, [a, v, c]);
        self.set_tri(t1, [v, b, c]);
        let (x, x1) = (3 * t as u32, 3 * t1 as u32);
        self.link(x + 2, tca); // c->a
        self.link(x1 + 1, tbc); // b->c
        self.link(x + 1, x1 + 2); // v->c / c->v
        if g == NONE {
            return;
        }
        let gg = HalfEdge(g);
        let (gn, gp) = (gg.next().0, gg.prev().0);
        let d = self.origin[gp as usize];
        let (tad, tdb) = (self.twin[gn as usize], self.twin[gp as usize]);
        let u = gg.face().idx();
        let u1 = self.tri_count();
        self.set_tri(u, [b, v, d]);
        self.set_tri(u1, [v, a, d]);
        let (y, y1) = (3 * u as u32, 3 * u1 as u32);
        self.link(y + 2, tdb); // d->b
        self.link(y1 + 1, tad); // a->d
        self.link(y + 1, y1 + 2); // v->d / d->v
        self.link(x, y1); // a->v / v->a
        self.link(x1, y); // v->b / b->v
    }

    /// `v` lies outside the current hull: a triangle on each hull edge it
    /// strictly sees.
    fn insert_outside(&mut self, v: u32) {
        let pv = self.p(v);
        let visible: Vec<u32> = (0..self.origin.len() as u32)
            .filter(|&h| {
                self.twin[h as usize] == NONE && {
                    let a = self.origin[h as usize];
                    let b = self.origin[HalfEdge(h).next().idx()];
                    orient(self.p(a), self.p(b), pv) == Ordering::Less
                }
            })
            .collect();
        debug_assert!(!visible.is_empty(), "point outside the hull sees an edge");
        // Spokes a->v and v->b of the new triangles, to be paired up.
        let mut to_v: Vec<(u32, u32)> = Vec::new();
        let mut from_v: Vec<(u32, u32)> = Vec::new();
        for h in visible {
            let a = self.origin[h as usize];
            let b = self.origin[HalfEdge(h).next().idx()];
            let t = self.tri_count();
            self.set_tri(t, [b, a, v]);
            let x = 3 * t as u32;
            self.link(x, h);
            to_v.push((a, x + 1));
            from_v.push((b, x + 2));
        }
        for &(a, h) in &to_v {
            if let Some(&(_, g)) = from_v.iter().find(|&&(b, _)| b == a) {
                self.link(h, g);
            }
        }
    }
}

/// A random triangulation by random-order insertion (see module docs).
pub fn random_insertion(pts: &[Point], rng: &mut Pcg64) -> Mesh {
    let n = pts.len();
    let mut order: Vec<u32> = (0..n as u32).collect();
    order.shuffle(rng);
    let (p0, p1) = (order[0], order[1]);
    let k = (2..n)
        .find(|&k| {
            orient(pts[p0 as usize], pts[p1 as usize], pts[order[k] as usize]) != Ordering::Equal
        })
        .expect("PointSet is not all collinear");
    let p2 = order.remove(k);
    let mut b = Builder {
        pts,
        origin: Vec::with_capacity(6 * n),
        twin: Vec::with_capacity(6 * n),
        out: vec![NONE; n],
    };
    if orient(pts[p0 as usize], pts[p1 as usize], pts[p2 as usize]) == Ordering::Greater {
        b.set_tri(0, [p0, p1, p2]);
    } else {
        b.set_tri(0, [p0, p2, p1]);
    }
    for &v in &order[2..] {
        b.insert(v);
    }
    Mesh::from_raw(b.origin, b.twin, b.out)
}

/// `flips` random legal flips (uniform random half-edge, flipped if legal;
/// at most 50 x flips attempts).
pub fn random_flips(m: &mut Mesh, pts: &[Point], flips: usize, rng: &mut Pcg64) {
    let nh = m.num_half_edges() as u32;
    let mut done = 0;
    for _ in 0..flips.saturating_mul(50) {
        if done == flips {
            break;
        }
        let h = HalfEdge(rng.random_range(0..nh));
        if m.is_flippable(pts, h) {
            m.flip(h);
            done += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::points::PointSet;
    use rand::SeedableRng;

    #[test]
    fn random_insertion_is_valid() {
        for seed in 0..30u64 {
            let mut rng = Pcg64::seed_from_u64(seed);
            let n = 3 + (seed as usize * 5) % 70;
            let pts: Vec<Point> = (0..n)
                .map(|_| Point::new(rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)))
                .collect();
            let ps = PointSet::new(pts).unwrap();
            let m = random_insertion(ps.points(), &mut rng);
            m.sanity_check(&ps).unwrap();
        }
    }

    #[test]
    fn random_insertion_on_a_grid() {
        // Collinear points everywhere: edge splits, hull extensions.
        let mut pts = Vec::new();
        for i in 0..6 {
            for j in 0..5 {
                pts.push(Point::new(i as f64, j as f64));
            }
        }
        let ps = PointSet::new(pts).unwrap();
        for seed in 0..20 {
            let mut rng = Pcg64::seed_from_u64(seed);
            let m = random_insertion(ps.points(), &mut rng);
            m.sanity_check(&ps).unwrap();
        }
    }
}
