//! The exact solver against independent references: exhaustive enumeration
//! of all triangulations (n <= 10), and structural checks on larger sets.

use mwt_core::exact::diamond::diamond_candidates;
use mwt_core::exact::{solve_exact, ExactOptions};
use mwt_core::geometry::hull::triangulation_edge_count;
use mwt_core::geometry::predicates::{point_in_segment_interior, segments_conflict};
use mwt_core::geometry::weight::total_weight;
use mwt_core::{Edge, Point, PointSet, Weight};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Minimum weight over all triangulations, by exhaustive search over
/// non-crossing edge sets of size 3n - 3 - h (branch on each segment in
/// order; a set of that size without crossings is a triangulation). Only a
/// weight bound prunes. Shares nothing with the solver but the predicates.
fn brute_mwt(ps: &PointSet, w: Weight) -> (f64, Vec<Edge>) {
    let pts = ps.points();
    let n = pts.len();
    let mut segs: Vec<(Edge, f64)> = Vec::new();
    for i in 0..n {
        for j in i + 1..n {
            let through = (0..n)
                .any(|k| k != i && k != j && point_in_segment_interior(pts[i], pts[j], pts[k]));
            if !through {
                segs.push((Edge(i as u32, j as u32), w.of(pts[i], pts[j])));
            }
        }
    }
    let m = segs.len();
    let mut conflict = vec![vec![false; m]; m];
    for a in 0..m {
        for b in 0..m {
            let (e, f) = (segs[a].0, segs[b].0);
            conflict[a][b] = a != b
                && segments_conflict(
                    (e.a(), pts[e.a()]),
                    (e.b(), pts[e.b()]),
                    (f.a(), pts[f.a()]),
                    (f.b(), pts[f.b()]),
                );
        }
    }
    let target = triangulation_edge_count(ps);
    let mut best = (f64::INFINITY, Vec::new());
    let mut chosen: Vec<usize> = Vec::new();
    fn rec(
        k: usize,
        cost: f64,
        segs: &[(Edge, f64)],
        conflict: &[Vec<bool>],
        target: usize,
        chosen: &mut Vec<usize>,
        best: &mut (f64, Vec<Edge>),
    ) {
        if chosen.len() == target {
            if cost < best.0 {
                *best = (cost, chosen.iter().map(|&i| segs[i].0).collect());
            }
            return;
        }
        if k == segs.len()
            || segs.len() - k < target - chosen.len()
            || cost >= best.0 * (1.0 + 1e-9)
        {
            return;
        }
        if chosen.iter().all(|&c| !conflict[c][k]) {
            chosen.push(k);
            rec(
                k + 1,
                cost + segs[k].1,
                segs,
                conflict,
                target,
                chosen,
                best,
            );
            chosen.pop();
        }
        // Excluding k is only possible if some chosen or later edge conflicts
        // with it (a triangulation is maximal); checked at the leaves by size.
        rec(k + 1, cost, segs, conflict, target, chosen, best);
    }
    rec(0, 0.0, &segs, &conflict, target, &mut chosen, &mut best);
    best
}

fn uniform(n: usize, rng: &mut Pcg64) -> PointSet {
    loop {
        let pts: Vec<Point> = (0..n)
            .map(|_| Point::new(rng.random::<f64>() * 100.0, rng.random::<f64>() * 100.0))
            .collect();
        if let Ok(ps) = PointSet::new(pts) {
            return ps;
        }
    }
}

fn integer_grid(n: usize, side: i32, rng: &mut Pcg64) -> PointSet {
    loop {
        let mut pts: Vec<Point> = Vec::new();
        while pts.len() < n {
            let p = Point::new(
                rng.random_range(0..side) as f64,
                rng.random_range(0..side) as f64,
            );
            if !pts.contains(&p) {
                pts.push(p);
            }
        }
        if let Ok(ps) = PointSet::new(pts) {
            return ps;
        }
    }
}

fn clustered(n: usize, rng: &mut Pcg64) -> PointSet {
    loop {
        let centres: Vec<(f64, f64)> = (0..3)
            .map(|_| (rng.random::<f64>() * 1e3, rng.random::<f64>() * 1e3))
            .collect();
        let pts: Vec<Point> = (0..n)
            .map(|i| {
                let c = centres[i % 3];
                Point::new(
                    c.0 + rng.random::<f64>() * 5.0,
                    c.1 + rng.random::<f64>() * 5.0,
                )
            })
            .collect();
        if let Ok(ps) = PointSet::new(pts) {
            return ps;
        }
    }
}

fn check_against_brute(ps: &PointSet, w: Weight, what: &str) {
    let sol = solve_exact(ps, w, &ExactOptions::default()).unwrap();
    let (bw, bedges) = brute_mwt(ps, w);
    assert!(sol.certificate.optimal, "{what}: not certified");
    assert!(
        (sol.weight - bw).abs() <= 1e-9 * bw.abs(),
        "{what}: exact {} vs brute {}",
        sol.weight,
        bw
    );
    assert_eq!(sol.edges.len(), triangulation_edge_count(ps), "{what}");
    // Skeleton edges are in every MWT, so in the brute-force one too.
    for e in &sol.skeleton {
        assert!(
            bedges.contains(e),
            "{what}: skeleton edge {e:?} not in the brute-force MWT"
        );
    }
    let tw = total_weight(ps.points(), &sol.edges, w);
    assert_eq!(tw.to_bits(), sol.weight.to_bits());
    // The candidate filter keeps every edge of the brute-force MWT.
    if w == Weight::Euclidean {
        let cand = diamond_candidates(ps);
        for e in &bedges {
            assert!(
                cand.binary_search(e).is_ok(),
                "{what}: MWT edge {e:?} not a diamond candidate"
            );
        }
    }
}

#[test]
fn equals_exhaustive_enumeration_small_sets() {
    let mut rng = Pcg64::seed_from_u64(2024);
    for trial in 0..40 {
        let n = 4 + trial % 6; // 4..9
        for w in [Weight::Euclidean, Weight::Squared] {
            let ps = uniform(n, &mut rng);
            check_against_brute(&ps, w, &format!("uniform n={n} trial {trial} {w:?}"));
            let ps = integer_grid(n, 4, &mut rng);
            check_against_brute(&ps, w, &format!("grid n={n} trial {trial} {w:?}"));
            let ps = clustered(n, &mut rng);
            check_against_brute(&ps, w, &format!("clustered n={n} trial {trial} {w:?}"));
        }
    }
}

#[test]
#[ignore]
fn equals_exhaustive_enumeration_n10() {
    let mut rng = Pcg64::seed_from_u64(7);
    for trial in 0..10 {
        for w in [Weight::Euclidean, Weight::Squared] {
            let ps = uniform(10, &mut rng);
            check_against_brute(&ps, w, &format!("uniform n=10 trial {trial}"));
            let ps = integer_grid(10, 4, &mut rng);
            check_against_brute(&ps, w, &format!("grid n=10 trial {trial}"));
        }
    }
}

#[test]
fn full_integer_grid_is_triangulated() {
    // Many collinear triples and exact ties.
    let mut pts = Vec::new();
    for x in 0..7 {
        for y in 0..5 {
            pts.push(Point::new(x as f64, y as f64));
        }
    }
    let ps = PointSet::new(pts).unwrap();
    for w in [Weight::Euclidean, Weight::Squared] {
        let sol = solve_exact(&ps, w, &ExactOptions::default()).unwrap();
        assert!(sol.certificate.optimal);
        // Every triangulation of a unit grid uses unit triangles only: all
        // edges of length 1 or sqrt(2); 6*4 cells, each with one diagonal.
        let unit = sol
            .edges
            .iter()
            .filter(|e| ps.p(e.a()).dist2(ps.p(e.b())) == 1.0)
            .count();
        assert_eq!(unit, 6 * 5 + 7 * 4);
        assert_eq!(sol.edges.len(), unit + 24);
    }
}
