//! Property tests of the foundation: validator, Delaunay, greedy
//! triangulation and the hull filter, on sets not in general position.

use mwt_core::geometry::hull::hull_of;
use mwt_core::geometry::hull_filter::hull_of_filtered;
use mwt_core::triangulation::delaunay::delaunay;
use mwt_core::triangulation::greedy::{greedy, greedy_bruteforce};
use mwt_core::triangulation::validate::{validate, Problem};
use mwt_core::{Edge, Point, PointSet};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use std::collections::HashSet;

/// Point families: 0 uniform, 1 integer grid, 2 near-collinear, 3 clustered.
fn make_points(family: u8, n: usize, seed: u64) -> Option<PointSet> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let mut pts: Vec<Point> = Vec::with_capacity(n);
    let centres: Vec<(f64, f64)> = (0..3)
        .map(|_| (rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
        .collect();
    let k = (n as f64).sqrt().ceil() as u32 + 1;
    for _ in 0..n {
        let p = match family {
            0 => Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0),
            1 => Point::new(rng.random_range(0..k) as f64, rng.random_range(0..k) as f64),
            2 => {
                let x: f64 = rng.random();
                let mut y = 0.5 * x + 0.25;
                if rng.random::<f64>() < 0.3 {
                    y += (rng.random::<f64>() - 0.5) * 1e-12;
                }
                Point::new(x, y)
            }
            _ => {
                let (cx, cy) = centres[rng.random_range(0..3)];
                Point::new(
                    cx + (rng.random::<f64>() - 0.5) * 1e-3,
                    cy + (rng.random::<f64>() - 0.5) * 1e-3,
                )
            }
        };
        if !pts.iter().any(|q| q.x == p.x && q.y == p.y) {
            pts.push(p);
        }
    }
    PointSet::new(pts).ok()
}

fn point_sets(max_n: usize) -> impl Strategy<Value = PointSet> {
    (0u8..4, 3usize..=max_n, any::<u64>())
        .prop_filter_map("valid point set", |(f, n, s)| make_points(f, n, s))
}

/// The triangles (faces) of a triangulation: triples of mutually adjacent
/// points with no point inside or on the boundary (exact).
fn faces(ps: &PointSet, edges: &[Edge]) -> Vec<[usize; 3]> {
    let pts = ps.points();
    let set: HashSet<Edge> = edges.iter().copied().collect();
    let n = pts.len();
    let mut nb: Vec<Vec<usize>> = vec![Vec::new(); n];
    for e in edges {
        nb[e.a()].push(e.b());
        nb[e.b()].push(e.a());
    }
    let mut out = Vec::new();
    for e in edges {
        for &c in &nb[e.a()] {
            if c > e.b() && set.contains(&Edge::new(e.b() as u32, c as u32)) {
                let (a, b) = (e.a(), e.b());
                let o = mwt_core::geometry::predicates::orient(pts[a], pts[b], pts[c]);
                let (a, b) = if o == std::cmp::Ordering::Greater {
                    (a, b)
                } else {
                    (b, a)
                };
                let empty = (0..n).all(|r| {
                    r == a
                        || r == b
                        || r == c
                        || [(a, b), (b, c), (c, a)].iter().any(|&(s, t)| {
                            mwt_core::geometry::predicates::orient(pts[s], pts[t], pts[r])
                                == std::cmp::Ordering::Less
                        })
                });
                if empty {
                    out.push([a, b, c]);
                }
            }
        }
    }
    out
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn greedy_equals_bruteforce(ps in point_sets(30)) {
        let gt = greedy(&ps);
        prop_assert_eq!(&gt, &greedy_bruteforce(&ps));
        let r = validate(&ps, &gt);
        prop_assert!(r.valid, "{:?}", r.problems);
    }

    #[test]
    fn delaunay_valid_and_empty_circle(ps in point_sets(40)) {
        let dt = delaunay(&ps).unwrap();
        let r = validate(&ps, &dt);
        prop_assert!(r.valid, "{:?}", r.problems);
        let pts = ps.points();
        let tris = faces(&ps, &dt);
        prop_assert_eq!(tris.len(), 2 * pts.len() - 2 - mwt_core::geometry::hull::hull_size(&ps));
        for [a, b, c] in tris {
            for (r, &p) in pts.iter().enumerate() {
                if r == a || r == b || r == c {
                    continue;
                }
                let coord = |q: Point| robust::Coord { x: q.x, y: q.y };
                // Exact: > 0 means p strictly inside the circle of ccw (a, b, c).
                let d = robust::incircle(coord(pts[a]), coord(pts[b]), coord(pts[c]), coord(p));
                prop_assert!(d <= 0.0, "point {} inside circle of ({}, {}, {})", r, a, b, c);
            }
        }
    }

    #[test]
    fn validate_rejects_corruptions(ps in point_sets(40), pick in any::<usize>()) {
        let dt = delaunay(&ps).unwrap();
        let pts = ps.points();
        // Removed edge.
        let mut es = dt.clone();
        es.remove(pick % dt.len());
        prop_assert!(!validate(&ps, &es).valid);
        // Duplicate edge.
        let mut es = dt.clone();
        let e = dt[pick % dt.len()];
        es.push(e);
        let r = validate(&ps, &es);
        let want = Problem::DuplicateEdge { e, count: 2 };
        prop_assert!(r.problems.contains(&want), "{:?}", r.problems);
        // Added crossing edge: the other diagonal of a strictly convex quad
        // formed by two faces sharing an edge.
        let tris = faces(&ps, &dt);
        let mut found = None;
        'outer: for (i, t) in tris.iter().enumerate() {
            for u in &tris[i + 1..] {
                let shared: Vec<usize> = t.iter().copied().filter(|x| u.contains(x)).collect();
                if shared.len() != 2 {
                    continue;
                }
                let c = *t.iter().find(|x| !shared.contains(x)).unwrap();
                let d = *u.iter().find(|x| !shared.contains(x)).unwrap();
                let (a, b) = (shared[0], shared[1]);
                let o = |x: usize, y: usize, z: usize| mwt_core::geometry::predicates::orient(pts[x], pts[y], pts[z]);
                if o(c, d, a) != o(c, d, b) && o(c, d, a) != std::cmp::Ordering::Equal
                    && o(c, d, b) != std::cmp::Ordering::Equal {
                    found = Some((Edge::new(a as u32, b as u32), Edge::new(c as u32, d as u32)));
                    break 'outer;
                }
            }
        }
        if let Some((ab, cd)) = found {
            let mut es = dt.clone();
            es.push(cd);
            let r = validate(&ps, &es);
            let want = Problem::Crossing { e: ab.min(cd), f: ab.max(cd) };
            prop_assert!(r.problems.contains(&want),
                "{:?}", r.problems);
            // The flip is a triangulation again.
            let mut es: Vec<Edge> = dt.iter().copied().filter(|&e| e != ab).collect();
            es.push(cd);
            prop_assert!(validate(&ps, &es).valid);
        }
        // Edge through a point: two collinear edges a-p, p-b at p.
        let mut nb: Vec<Vec<usize>> = vec![Vec::new(); pts.len()];
        for e in &dt {
            nb[e.a()].push(e.b());
            nb[e.b()].push(e.a());
        }
        'through: for p in 0..pts.len() {
            for &a in &nb[p] {
                for &b in &nb[p] {
                    if a < b && mwt_core::geometry::predicates::point_in_segment_interior(pts[a], pts[b], pts[p]) {
                        let ab = Edge::new(a as u32, b as u32);
                        let mut es = dt.clone();
                        es.push(ab);
                        let r = validate(&ps, &es);
                        let want = Problem::EdgeThroughPoint { e: ab, p: p as u32 };
                        prop_assert!(r.problems.contains(&want),
                            "{:?}", r.problems);
                        break 'through;
                    }
                }
            }
        }
    }

    #[test]
    fn hull_filter_matches_monotone_chain(ps in point_sets(60)) {
        prop_assert_eq!(hull_of_filtered(ps.points()), hull_of(ps.points()));
    }
}

#[test]
fn greedy_valid_on_grid_with_long_collinear_runs() {
    let mut xy = Vec::new();
    for i in 0..40 {
        for j in 0..3 {
            xy.push(Point::new(i as f64, j as f64 * 7.0));
        }
    }
    let ps = PointSet::new(xy).unwrap();
    let gt = greedy(&ps);
    assert!(validate(&ps, &gt).valid);
    assert_eq!(gt, greedy_bruteforce(&ps));
}

/// TSPLIB a280 (collinear runs, duplicate points removed): GT equals the
/// brute force, and both baselines validate.
#[test]
fn greedy_equals_bruteforce_on_a280() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../instances/TSPLIB/a280.tsp"
    );
    let text = std::fs::read_to_string(path).expect("instances/TSPLIB/a280.tsp");
    let mut pts: Vec<Point> = Vec::new();
    let mut in_coords = false;
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with("NODE_COORD_SECTION") {
            in_coords = true;
            continue;
        }
        if line == "EOF" {
            break;
        }
        if in_coords {
            let f: Vec<f64> = line
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            let p = Point::new(f[1], f[2]);
            if !pts.iter().any(|q| q.x == p.x && q.y == p.y) {
                pts.push(p);
            }
        }
    }
    assert_eq!(pts.len(), 279);
    let ps = PointSet::new(pts).unwrap();
    let gt = greedy(&ps);
    assert_eq!(gt, greedy_bruteforce(&ps));
    assert!(validate(&ps, &gt).valid);
    assert!(validate(&ps, &delaunay(&ps).unwrap()).valid);
}

/// Larger sets than the proptest: n = 250 in every family.
#[test]
fn greedy_equals_bruteforce_at_n250() {
    for family in 0..4 {
        let ps = make_points(family, 250, 1000 + family as u64).unwrap();
        assert_eq!(greedy(&ps), greedy_bruteforce(&ps), "family {family}");
    }
}
