//! Per-call time of the validator (and of `PointSet::new`, which the Python
//! binding runs first) at small sizes, on Delaunay edges of uniform points:
//! `cargo run --release --example validate_speed -- [n ...]`.
use mwt_core::triangulation::{delaunay::delaunay, validate::validate};
use mwt_core::{Point, PointSet};
use rand::{Rng, SeedableRng};
use std::time::Instant;

/// Fastest of 11 repeats of the mean time per call (microseconds) of `f`
/// (the least disturbed by other load).
fn per_call(calls: usize, mut f: impl FnMut()) -> f64 {
    let mut t: Vec<f64> = (0..11)
        .map(|_| {
            let s = Instant::now();
            for _ in 0..calls {
                f();
            }
            1e6 * s.elapsed().as_secs_f64() / calls as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[0]
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|s| s.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![40, 80, 160, 10_000]
    } else {
        sizes
    };
    let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
    for n in sizes {
        let pts: Vec<Point> = (0..n)
            .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
            .collect();
        let ps = PointSet::new(pts.clone()).unwrap();
        let dt = delaunay(&ps).unwrap();
        assert!(validate(&ps, &dt).valid);
        let calls = (2_000_000 / (3 * n)).max(10);
        let tv = per_call(calls, || {
            std::hint::black_box(validate(&ps, std::hint::black_box(&dt)));
        });
        let tp = per_call(calls, || {
            std::hint::black_box(PointSet::new(std::hint::black_box(pts.clone())).unwrap());
        });
        println!(
            "n={n:6} m={:6} validate {tv:9.2} us  PointSet::new {tp:8.2} us",
            dt.len()
        );
    }
}
