//! Profiling driver for the GA: `cargo run --release -p mwt-core --example
//! profile_ga -- N GENERATIONS` (e.g. under `perf record`). Uniform points in
//! [0, 1000]^2, the declared defaults; env PC, C1, PM, C2 override them.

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
    let env = |k: &str| std::env::var(k).ok().and_then(|s| s.parse::<f64>().ok());
    let (n, generations) = (arg(1, 160), arg(2, 500));
    let mut rng = Pcg64::seed_from_u64(1);
    let pts = (0..n)
        .map(|_| Point::new(rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)))
        .collect();
    let ps = PointSet::new(pts).expect("random points");
    let d = GaParams::default();
    let p = GaParams {
        generations,
        pc: env("PC").unwrap_or(d.pc),
        c1: env("C1"),
        pm: env("PM").unwrap_or(d.pm),
        c2: env("C2"),
        ..d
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
