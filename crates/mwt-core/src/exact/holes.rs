//! Faces with holes or isolated points: an exact branch and bound that
//! reduces them to weakly simple faces for [`triangulate_walk`].
//!
//! Every triangulation of a face whose boundary has several components (walks
//! and isolated points) contains an edge joining a chosen component A to
//! another one. Sort those *bridges* b_0, b_1, ... by weight; branch i
//! includes b_i and excludes b_0..b_{i-1}, so the branches partition the
//! triangulations (branch i holds those whose lightest bridge from A is b_i).
//! Including a bridge merges the two walks into one (the bridge is walked in
//! both directions) and removes the possible edges crossing it. With one walk
//! left the DP solves the face. A branch is pruned when a lower bound, the
//! weight fixed so far plus the lightest possible edges still needed (by
//! Euler's formula), is not below the best triangulation found.
//!
//! Every tie rule (the component with the fewest bridges, the order of
//! equally heavy bridges) refers to the input numbering, so the answer does
//! not depend on the numbering of the points.
//!
//! With a deadline the search stops early and reports the best triangulation
//! and the smallest lower bound over the branches left unexplored.

use super::faces::{corner_of, Face};
use super::polygon_dp::triangulate_walk;
use super::precise::{weight_dd, Dd};
use crate::geometry::points::{Edge, Point};
use crate::geometry::predicates::edges_conflict;
use crate::geometry::weight::Weight;
use std::cmp::Ordering;
use std::time::Instant;

/// Outcome of solving one face.
#[derive(Debug, Clone)]
pub struct FaceSolution {
    /// Chosen possible edges (diagonals and bridges).
    pub edges: Vec<Edge>,
    /// Their total weight.
    pub weight: Dd,
    /// Lower bound on the optimum of the face's possible edges.
    pub lower_bound: Dd,
    /// Search finished: `weight` is optimal.
    pub optimal: bool,
    /// Leaves (DP calls) and pruned branches.
    pub leaves: usize,
    pub pruned: usize,
}

struct Search<'a> {
    pts: &'a [Point],
    /// Input index of each point (the bridges' tie rule refers to it).
    input: &'a [u32],
    w: Weight,
    deadline: Option<Instant>,
    best: Option<(Dd, Vec<Edge>)>,
    /// Smallest lower bound over branches skipped because of the deadline.
    open_lb: Dd,
    timed_out: bool,
    leaves: usize,
    pruned: usize,
}

/// Solve a face with several boundary components exactly (or until
/// `deadline`). The face is in the numbering of `pts`; `input[v]` is the
/// input index of point v (the edges returned are in the numbering of `pts`).
pub fn solve_face_with_holes(
    pts: &[Point],
    input: &[u32],
    face: &Face,
    w: Weight,
    deadline: Option<Instant>,
) -> Option<FaceSolution> {
    let mut comps: Vec<Vec<u32>> = face.cycles.clone();
    comps.extend(face.isolated.iter().map(|&v| vec![v]));
    let mut s = Search {
        pts,
        input,
        w,
        deadline,
        best: None,
        open_lb: Dd::INFINITY,
        timed_out: false,
        leaves: 0,
        pruned: 0,
    };
    let weights: Vec<(Edge, Dd)> = face
        .optional
        .iter()
        .map(|&e| (e, weight_dd(w, pts[e.a()], pts[e.b()])))
        .collect();
    s.branch(comps, weights, Dd::ZERO, Vec::new());
    let (weight, edges) = s.best?;
    let lower_bound = if s.timed_out {
        if s.open_lb.cmp_tol(weight) == Ordering::Less {
            s.open_lb
        } else {
            weight
        }
    } else {
        weight
    };
    Some(FaceSolution {
        edges,
        weight,
        lower_bound,
        optimal: !s.timed_out,
        leaves: s.leaves,
        pruned: s.pruned,
    })
}

/// Number of possible edges every triangulation of the face uses (Euler):
/// the final single walk has K = sum(len) + 2(c - 1) - s corners, it takes
/// K - 3 diagonals, plus the c - 1 bridges that built it.
fn edges_needed(comps: &[Vec<u32>]) -> usize {
    let c = comps.len();
    let s = comps.iter().filter(|w| w.len() == 1).count();
    let total: usize = comps.iter().map(Vec::len).sum();
    (total + 2 * (c - 1) - s) + (c - 1) - 3
}

fn lower_bound(so_far: Dd, opt: &[(Edge, Dd)], needed: usize) -> Dd {
    if opt.len() < needed {
        return Dd::INFINITY;
    }
    let mut ws: Vec<Dd> = opt.iter().map(|x| x.1).collect();
    ws.sort_by(|a, b| a.hi.total_cmp(&b.hi).then(a.lo.total_cmp(&b.lo)));
    ws[..needed].iter().fold(so_far, |acc, &x| acc.add(x))
}

impl Search<'_> {
    fn out_of_time(&self) -> bool {
        self.best.is_some() && self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    fn branch(
        &mut self,
        comps: Vec<Vec<u32>>,
        opt: Vec<(Edge, Dd)>,
        so_far: Dd,
        chosen: Vec<Edge>,
    ) {
        let lb = lower_bound(so_far, &opt, edges_needed(&comps));
        if !lb.is_finite() {
            return;
        }
        if let Some((b, _)) = &self.best {
            if lb.cmp_tol(*b) != Ordering::Less {
                self.pruned += 1;
                return;
            }
        }
        if self.out_of_time() {
            self.timed_out = true;
            if lb.cmp_tol(self.open_lb) == Ordering::Less {
                self.open_lb = lb;
            }
            return;
        }
        if comps.len() == 1 {
            self.leaves += 1;
            let edges: Vec<Edge> = opt.iter().map(|x| x.0).collect();
            if let Some((dw, diags)) = triangulate_walk(self.pts, &comps[0], &edges, self.w) {
                let total = so_far.add(dw);
                let better = self
                    .best
                    .as_ref()
                    .is_none_or(|(b, _)| total.cmp_tol(*b) == Ordering::Less);
                if better {
                    let mut all = chosen;
                    all.extend(diags);
                    self.best = Some((total, all));
                }
            }
            return;
        }
        // Component label per vertex.
        let mut label: std::collections::HashMap<u32, usize> = Default::default();
        for (c, wk) in comps.iter().enumerate() {
            for &v in wk {
                label.insert(v, c);
            }
        }
        // Choose the component with the fewest bridges.
        let mut count = vec![0usize; comps.len()];
        for (e, _) in &opt {
            let (ca, cb) = (label[&e.0], label[&e.1]);
            if ca != cb {
                count[ca] += 1;
                count[cb] += 1;
            }
        }
        let a = (0..comps.len()).min_by_key(|&c| (count[c], c)).unwrap_or(0);
        let mut bridges: Vec<(Edge, Dd)> = opt
            .iter()
            .copied()
            .filter(|(e, _)| {
                let (ca, cb) = (label[&e.0], label[&e.1]);
                ca != cb && (ca == a || cb == a)
            })
            .collect();
        // By weight, ties by input edge (whatever the numbering of `pts`).
        let in_edge = |e: Edge| Edge::new(self.input[e.a()], self.input[e.b()]);
        bridges.sort_by(|x, y| x.1.cmp_tol(y.1).then(in_edge(x.0).cmp(&in_edge(y.0))));
        let mut excluded: Vec<Edge> = Vec::new();
        for (b, wb) in bridges {
            let (u, v) = if label[&b.0] == a {
                (b.0, b.1)
            } else {
                (b.1, b.0)
            };
            let cb = label[&v];
            let merged = merge(self.pts, &comps[a], u, &comps[cb], v);
            if let Some(merged) = merged {
                let mut next: Vec<Vec<u32>> = Vec::with_capacity(comps.len() - 1);
                next.push(merged);
                for (c, wk) in comps.iter().enumerate() {
                    if c != a && c != cb {
                        next.push(wk.clone());
                    }
                }
                let next_opt: Vec<(Edge, Dd)> = opt
                    .iter()
                    .copied()
                    .filter(|(e, _)| {
                        *e != b && !excluded.contains(e) && !edges_conflict(self.pts, *e, b)
                    })
                    .collect();
                let mut ch = chosen.clone();
                ch.push(b);
                self.branch(next, next_opt, so_far.add(wb), ch);
            }
            excluded.push(b);
        }
    }
}

/// Join walk `wa` (at vertex u) and walk `wb` (at vertex v) by the bridge
/// u-v: u, v, around wb back to v, then u, on along wa. Walks of length 1
/// are isolated points and are not repeated.
pub fn merge(pts: &[Point], wa: &[u32], u: u32, wb: &[u32], v: u32) -> Option<Vec<u32>> {
    let i = corner_of(pts, wa, u, v)?;
    let j = corner_of(pts, wb, v, u)?;
    let mut out = Vec::with_capacity(wa.len() + wb.len() + 2);
    out.extend_from_slice(&wa[..=i]);
    out.extend_from_slice(&wb[j..]);
    out.extend_from_slice(&wb[..j]);
    if wb.len() >= 2 {
        out.push(v);
    }
    if wa.len() >= 2 {
        out.push(u);
    }
    out.extend_from_slice(&wa[i + 1..]);
    Some(out)
}
