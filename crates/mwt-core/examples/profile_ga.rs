//! Profiling driver for the GA: `cargo run --release -p mwt-core --example
//! profile_ga -- N GENERATIONS` (e.g. under `perf record`). Uniform points in
//! [0, 1000]^2, popsize 50; env PC, C1, PM, C2 override the probabilities.

use mwt_core::ga::params::GaParams;
use mwt_core::protocol::Column;
use mwt_core::{Point, PointSet, Weight};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

fn main() {
    let arg = |i: usize, d: usize| {
        std::env::args()
            .nth(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let env = |k: &str, d: f64| {
        std::env::var(k)
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(d)
    };
    let (n, generations) = (arg(1, 160), arg(2, 500));
    let mut rng = Pcg64::seed_from_u64(1);
    let pts = (0..n)
        .map(|_| Point::new(rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)))
        .collect();
    let ps = PointSet::new(pts).expect("random points");
    let p = GaParams {
        popsize: 50,
        generations,
        pc: env("PC", 0.55),
        c1: env("C1", 0.4),
        pm: env("PM", 0.01),
        c2: env("C2", 0.4),
        ..GaParams::default()
    };
    let t = std::time::Instant::now();
    let r = mwt_core::ga::run(&ps, Weight::Euclidean, 1, &p, &mut |_| true).expect("valid params");
    let s = t.elapsed().as_secs_f64();
    let sum = |name: &str| match r.trace.extra(name) {
        Some(Column::U64(v)) => v.iter().sum::<u64>(),
        _ => 0,
    };
    println!(
        "n={n}: {:.0} gen/s wall, best {:.3}, {} flips, {} exchanges",
        r.iterations as f64 / s,
        r.weight,
        sum("mutations"),
        sum("crossovers")
    );
}
