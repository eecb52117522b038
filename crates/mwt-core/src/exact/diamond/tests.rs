//! Tests of the diamond test: equal to a quadratic brute force on many
//! kinds of sets, the pair test, the bucket windows, the completeness of
//! the points seen, the thread count.

use super::near::bucket_window;
use super::pair_test::{clearly_in_left_triangle, PairTest};
use super::*;
use crate::geometry::predicates::point_in_segment_interior;
use crate::test_support::{grid, square_cluster, uniform, uniform_box};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Quadratic reference: every pair tested against every point.
fn brute(ps: &PointSet) -> Vec<Edge> {
    let pts = ps.points();
    let t = DIAMOND_ANGLE * (1.0 - 1e-9);
    let tan_t = t.tan();
    let mut out = Vec::new();
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            let (p, q) = (pts[i], pts[j]);
            let mut l = false;
            let mut r = false;
            let mut through = false;
            for (k, &s) in pts.iter().enumerate() {
                if k == i || k == j {
                    continue;
                }
                through |= point_in_segment_interior(p, q, s);
                l |= clearly_in_left_triangle(p, q, s, tan_t);
                r |= clearly_in_left_triangle(q, p, s, tan_t);
            }
            if !(through || (l && r)) {
                out.push(Edge::new(i as u32, j as u32));
            }
        }
    }
    out.extend(hull_edges(ps));
    out.sort_unstable();
    out.dedup();
    out
}

fn same(got: &[Edge], want: &[Edge]) {
    let extra: Vec<_> = got
        .iter()
        .filter(|e| want.binary_search(e).is_err())
        .collect();
    let missing: Vec<_> = want
        .iter()
        .filter(|e| got.binary_search(e).is_err())
        .collect();
    assert!(
        extra.is_empty() && missing.is_empty(),
        "{} vs {}: extra {:?} missing {:?}",
        got.len(),
        want.len(),
        &extra[..extra.len().min(10)],
        &missing[..missing.len().min(10)]
    );
}

thread_local! {
    /// Whether [`check_complete`] checks (it is quadratic).
    static CHECK_COMPLETE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// With [`CHECK_COMPLETE`] on: every point clearly inside a triangle of
/// the pair (or on its open segment) whose side the search calls
/// complete is among the points `seen`, whatever the test then finds.
pub(super) fn check_complete(
    pts: &[Point],
    (p_idx, q_idx): (usize, usize),
    seen: &[u32],
    tan_t: f64,
    (left, right): (bool, bool),
) {
    if !CHECK_COMPLETE.with(|c| c.get()) || !(left || right) {
        return;
    }
    let (p, q) = (pts[p_idx], pts[q_idx]);
    let mut was_seen = vec![false; pts.len()];
    for &k in seen {
        was_seen[k as usize] = true;
    }
    for (k, &r) in pts.iter().enumerate() {
        if k == p_idx || k == q_idx || was_seen[k] {
            continue;
        }
        let through = point_in_segment_interior(p, q, r);
        assert!(
            !(left && (through || clearly_in_left_triangle(p, q, r, tan_t))),
            "left of {p_idx}->{q_idx} called complete, point {k} unseen"
        );
        assert!(
            !(right && (through || clearly_in_left_triangle(q, p, r, tan_t))),
            "right of {p_idx}->{q_idx} called complete, point {k} unseen"
        );
    }
}

/// The explicit test over the points seen needs every point of the
/// triangle it calls empty: checked point by point on sets where the
/// search skips subtrees and stops early (uniform, a thin strip, a
/// cluster in a sparse background, the lattice), with or without a
/// witness in the end, and the result equal to brute force.
#[test]
fn sides_called_complete_hold_every_point_seen() {
    let mut rng = Pcg64::seed_from_u64(5);
    let mut sets = vec![uniform(600, 2)];
    sets.push(PointSet::new(uniform_box(&mut rng, 600, 1000.0, 12.0)).unwrap());
    let mut pts = uniform_box(&mut rng, 300, 1000.0, 1000.0);
    pts.extend(square_cluster(&mut rng, 300, 500.0, 500.0, 5.0));
    sets.push(PointSet::new(pts).unwrap());
    sets.push(PointSet::new(grid(30, 20)).unwrap());
    CHECK_COMPLETE.with(|c| c.set(true));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    for ps in &sets {
        let got = pool.install(|| diamond_candidates(ps));
        same(&got, &brute(ps));
    }
    CHECK_COMPLETE.with(|c| c.set(false));
}

/// The bucket windows of the explicit test over the points seen hold
/// every direction of a triangle: for random q and r with r's angle
/// within theta of q's on either side (many near bin and bucket
/// boundaries), r's bucket is in the window of q's bins for that side.
#[test]
fn bucket_windows_hold_both_triangles() {
    let theta = DIAMOND_ANGLE * (1.0 - 1e-9);
    let bins = Bins::new(theta);
    let mut rng = Pcg64::seed_from_u64(12);
    let mut tight = [0usize; 4];
    for i in 0..400_000 {
        // q after p: direction in [-pi/2, pi/2].
        let mut alpha = (rng.random::<f64>() - 0.5) * PI;
        if i % 2 == 0 {
            // Next to a bin boundary.
            let k = (alpha / BIN_W).round();
            alpha = k * BIN_W + (rng.random::<f64>() - 0.5) * 1e-7;
        }
        let cq = &bins.cells[PseudoCells::cell(alpha.sin(), alpha.cos())];
        let q_bins = (cq.t0 as i64 - T0, cq.t1 as i64 - T0);
        for left in [true, false] {
            let beta = rng.random::<f64>() * theta;
            let phi = if left { alpha + beta } else { alpha - beta };
            let cr = &bins.cells[PseudoCells::cell(phi.sin(), phi.cos())];
            let known = Known {
                left: !left,
                right: left,
            };
            let (first, last) = bucket_window(q_bins, known);
            let b = cr.bucket as i64;
            let inside = (first..=last).any(|w| w.rem_euclid(BUCKETS as i64) == b);
            assert!(
                inside,
                "alpha {alpha} phi {phi}: bucket {b} not in {first}..={last}"
            );
            // How often the window's ends are reached.
            let s = usize::from(!left) * 2;
            tight[s] += usize::from(first.rem_euclid(BUCKETS as i64) == b);
            tight[s + 1] += usize::from(last.rem_euclid(BUCKETS as i64) == b);
        }
    }
    // The far ends (last bucket) are reached, so a narrower window fails
    // here; the near ends carry a margin for cells next to a boundary.
    assert!(tight[1] > 0 && tight[3] > 0, "{tight:?}");
}

/// The pair test decides exactly as `clearly_in_left_triangle`, on
/// random, lattice and near-boundary points.
#[test]
fn pair_test_equals_the_plain_test() {
    let mut rng = Pcg64::seed_from_u64(9);
    let t = DIAMOND_ANGLE * (1.0 - 1e-9);
    let tan_t = t.tan();
    let mut hits = [0usize; 2];
    for i in 0..200_000 {
        let g = |rng: &mut Pcg64| {
            if i % 3 == 0 {
                rng.random_range(-4..5) as f64
            } else {
                rng.random::<f64>() * 8.0 - 4.0
            }
        };
        let p = Point::new(g(&mut rng), g(&mut rng));
        let q = Point::new(g(&mut rng), g(&mut rng));
        if p == q {
            continue;
        }
        let mut r = Point::new(g(&mut rng), g(&mut rng));
        if i % 5 == 1 {
            // On (or next to) a side of the left triangle.
            let (mx, my) = ((p.x + q.x) * 0.5, (p.y + q.y) * 0.5);
            let h = 0.5 * tan_t;
            let apex = Point::new(mx - (q.y - p.y) * h, my + (q.x - p.x) * h);
            let s = rng.random::<f64>();
            let (a, b) = if rng.random::<bool>() {
                (p, apex)
            } else {
                (q, apex)
            };
            r = Point::new(a.x + s * (b.x - a.x), a.y + s * (b.y - a.y));
        }
        let want = (
            clearly_in_left_triangle(p, q, r, tan_t),
            clearly_in_left_triangle(q, p, r, tan_t),
        );
        assert_eq!(
            PairTest::new(p, q, tan_t).sides(r),
            want,
            "{p:?} {q:?} {r:?}"
        );
        hits[0] += usize::from(want.0);
        hits[1] += usize::from(want.1);
    }
    assert!(hits[0] > 1000 && hits[1] > 1000, "{hits:?}");
}

#[test]
fn matches_brute_force_uniform() {
    for seed in 0..5 {
        let ps = uniform(150, seed);
        same(&diamond_candidates(&ps), &brute(&ps));
    }
}

#[test]
fn matches_brute_force_grid_and_clusters() {
    let mut rng = Pcg64::seed_from_u64(7);
    let ps = PointSet::new(grid(12, 9)).unwrap();
    let c = diamond_candidates(&ps);
    same(&c, &brute(&ps));
    // No edge passes through a point on the grid.
    for e in &c {
        for (k, &s) in ps.points().iter().enumerate() {
            if k != e.a() && k != e.b() {
                assert!(!point_in_segment_interior(ps.p(e.a()), ps.p(e.b()), s));
            }
        }
    }
    let mut pts = Vec::new();
    for c in 0..4 {
        let (cx, cy) = (rng.random::<f64>() * 1e4, rng.random::<f64>() * 1e4);
        pts.extend(square_cluster(&mut rng, 60, cx, cy + c as f64, 10.0));
    }
    let ps = PointSet::new(pts).unwrap();
    same(&diamond_candidates(&ps), &brute(&ps));
}

/// Boundary-heavy and uneven sets (every point near the hull of a thin
/// strip, a dense cluster in a sparse background): the sector reach,
/// the bisection of boundary bins and the skipping of settled subtrees
/// and points all matter there.
#[test]
fn matches_brute_force_strip_and_cluster_in_background() {
    let mut rng = Pcg64::seed_from_u64(21);
    let ps = PointSet::new(uniform_box(&mut rng, 400, 1000.0, 15.0)).unwrap();
    same(&diamond_candidates(&ps), &brute(&ps));
    let mut pts = uniform_box(&mut rng, 150, 1000.0, 1000.0);
    pts.extend(square_cluster(&mut rng, 250, 400.0, 600.0, 8.0));
    let ps = PointSet::new(pts).unwrap();
    same(&diamond_candidates(&ps), &brute(&ps));
}

#[test]
fn same_edges_whatever_the_thread_count() {
    let ps = uniform(3000, 5);
    let on = |t: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| diamond_candidates(&ps))
    };
    let one = on(1);
    assert_eq!(one, on(3));
    assert_eq!(one, on(2));
}

#[test]
fn contains_hull_and_delaunay_is_not_required() {
    let ps = uniform(200, 11);
    let c = diamond_candidates(&ps);
    for e in hull_edges(&ps) {
        assert!(c.binary_search(&e).is_ok());
    }
    // Far fewer than all pairs on uniform points.
    assert!(c.len() < 20 * ps.len(), "{} candidates", c.len());
}

mod timing {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;
    #[test]
    #[ignore]
    fn time_diamond() {
        for &n in &[1000usize, 10_000, 100_000] {
            let mut rng = Pcg64::seed_from_u64(1);
            let ps = PointSet::new(
                (0..n)
                    .map(|_| Point::new(rng.random::<f64>(), rng.random::<f64>()))
                    .collect(),
            )
            .unwrap();
            let t = std::time::Instant::now();
            let c = diamond_candidates(&ps);
            eprintln!(
                "n={n} edges={} per point {:.2} in {:?}",
                c.len(),
                c.len() as f64 / n as f64,
                t.elapsed()
            );
        }
    }
}
