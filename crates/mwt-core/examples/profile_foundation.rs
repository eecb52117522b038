//! Phase timings of the foundation algorithms on uniform points:
//! `cargo run --release --example profile_foundation -- validate 1000000`.
use mwt_core::triangulation::{delaunay::delaunay, validate::validate};
use mwt_core::{Point, PointSet};
use rand::{Rng, SeedableRng};
use std::time::Instant;

/// CPU seconds of this process (utime + stime from /proc; 10 ms resolution).
fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap();
    let f: Vec<&str> = s.rsplit(')').next().unwrap().split_whitespace().collect();
    (f[11].parse::<f64>().unwrap() + f[12].parse::<f64>().unwrap()) / 100.0
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("validate");
    let n: usize = args
        .get(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let mut rng = rand_pcg::Pcg64::seed_from_u64(1);
    let pts: Vec<Point> = (0..n)
        .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
        .collect();
    let (t, c) = (Instant::now(), cpu());
    let ps = PointSet::new(pts).unwrap();
    eprintln!(
        "pointset wall {:.3} cpu {:.2}",
        t.elapsed().as_secs_f64(),
        cpu() - c
    );
    if what == "greedy" {
        let (t, c) = (Instant::now(), cpu());
        let gt = mwt_core::triangulation::greedy::greedy(&ps);
        eprintln!(
            "greedy wall {:.3} cpu {:.2} edges={}",
            t.elapsed().as_secs_f64(),
            cpu() - c,
            gt.len()
        );
        let r = validate(&ps, &gt);
        eprintln!(
            "greedy valid={} {:?}",
            r.valid,
            &r.problems[..r.problems.len().min(3)]
        );
        return;
    }
    let (t, c) = (Instant::now(), cpu());
    let dt = delaunay(&ps).unwrap();
    eprintln!(
        "delaunay wall {:.3} cpu {:.2}",
        t.elapsed().as_secs_f64(),
        cpu() - c
    );
    if what == "validate" {
        let (t, c) = (Instant::now(), cpu());
        let r = validate(&ps, &dt);
        eprintln!(
            "validate wall {:.3} cpu {:.2} valid={}",
            t.elapsed().as_secs_f64(),
            cpu() - c,
            r.valid
        );
    }
}
