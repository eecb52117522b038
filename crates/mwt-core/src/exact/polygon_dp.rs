//! Minimum weight triangulation of a simple (or weakly simple) face by
//! dynamic programming over its possible diagonals (Gilbert 1979; Klincsek
//! 1980): with corners c_0..c_{k-1} of the boundary walk,
//!
//!   D[i][j] = min over i < m < j of D[i][m] + D[m][j] + w(i,m) + w(m,j),
//!
//! where (i,m) and (m,j) must each be a boundary edge (weight 0 here: the
//! boundary is fixed) or a possible diagonal between those corners, and the
//! triangle c_i c_m c_j must turn left. D[0][k-1] is the optimum (the pair
//! (0, k-1) is the boundary edge closing the walk). O(k^3) time, O(k^2)
//! memory. Sums are double-double ([`Dd`]); candidates within the tie
//! tolerance keep the smaller split index m, so the result is deterministic.

use super::faces::corner_of;
use super::precise::{weight_dd, Dd};
use crate::geometry::points::{Edge, Point};
use crate::geometry::predicates::orient;
use crate::geometry::weight::Weight;
use std::cmp::Ordering;

/// The optimal diagonals of the face bounded by `walk` (ccw, face on the
/// left), choosing among `optional` edges; `None` if no triangulation exists
/// with these edges. Returns (total diagonal weight, diagonals).
pub fn triangulate_walk(
    pts: &[Point],
    walk: &[u32],
    optional: &[Edge],
    w: Weight,
) -> Option<(Dd, Vec<Edge>)> {
    let k = walk.len();
    if k < 3 {
        return None;
    }
    if k == 3 {
        let t = [walk[0], walk[1], walk[2]].map(|v| pts[v as usize]);
        return (orient(t[0], t[1], t[2]) == Ordering::Greater).then(|| (Dd::ZERO, Vec::new()));
    }
    // chord[i * k + j] (i < j): weight of a diagonal between corners i and j.
    let mut chord: Vec<Option<Dd>> = vec![None; k * k];
    let mut partners: Vec<Vec<u32>> = vec![Vec::new(); k];
    for e in optional {
        let (Some(i), Some(j)) = (
            corner_of(pts, walk, e.0, e.1),
            corner_of(pts, walk, e.1, e.0),
        ) else {
            continue;
        };
        let (i, j) = (i.min(j), i.max(j));
        if j == i + 1 || (i == 0 && j == k - 1) {
            continue;
        }
        chord[i * k + j] = Some(weight_dd(w, pts[e.a()], pts[e.b()]));
        partners[i].push(j as u32);
    }
    for (i, p) in partners.iter_mut().enumerate() {
        p.push(i as u32 + 1);
        p.sort_unstable();
        p.dedup();
    }
    // Weight of pair (i, j) as a side: Some(0) boundary, Some(w) diagonal.
    let side = |i: usize, j: usize| -> Option<Dd> {
        if j == i + 1 || (i == 0 && j == k - 1) {
            Some(Dd::ZERO)
        } else {
            chord[i * k + j]
        }
    };
    let mut best = vec![Dd::INFINITY; k * k];
    let mut split = vec![u32::MAX; k * k];
    for i in 0..k - 1 {
        best[i * k + i + 1] = Dd::ZERO;
    }
    for len in 2..k {
        for i in 0..k - len {
            let j = i + len;
            if side(i, j).is_none() {
                continue;
            }
            let (pi, pj) = (pts[walk[i] as usize], pts[walk[j] as usize]);
            let mut b = Dd::INFINITY;
            let mut bm = u32::MAX;
            for &m in &partners[i] {
                let m = m as usize;
                if m >= j {
                    break;
                }
                let (Some(wim), Some(wmj)) = (side(i, m), side(m, j)) else {
                    continue;
                };
                let (dim, dmj) = (best[i * k + m], best[m * k + j]);
                if !dim.is_finite() || !dmj.is_finite() {
                    continue;
                }
                let val = dim.add(dmj).add(wim).add(wmj);
                if val.cmp_tol(b) != Ordering::Less {
                    continue;
                }
                if orient(pi, pts[walk[m] as usize], pj) != Ordering::Greater {
                    continue;
                }
                b = val;
                bm = m as u32;
            }
            best[i * k + j] = b;
            split[i * k + j] = bm;
        }
    }
    let total = best[k - 1];
    if !total.is_finite() {
        return None;
    }
    let mut diagonals = Vec::with_capacity(k - 3);
    let mut stack = vec![(0usize, k - 1)];
    while let Some((i, j)) = stack.pop() {
        if j <= i + 1 {
            continue;
        }
        let m = split[i * k + j] as usize;
        for (a, b) in [(i, m), (m, j)] {
            if b > a + 1 {
                diagonals.push(Edge::new(walk[a], walk[b]));
                stack.push((a, b));
            }
        }
    }
    Some((total, diagonals))
}
