//! Quick timing of the ACO pieces: `cargo run --release --example aco_speed -- 160`.
use mwt_core::aco::crossing::CrossingTable;
use mwt_core::aco::{AcoInstance, AcoParams, CandidateSet, Criterion, Start};
use mwt_core::protocol::Value;
use mwt_core::{Point, PointSet, Weight};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
/// CPU time of this thread in seconds (/proc/thread-self/schedstat, ns).
fn cpu() -> f64 {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").unwrap_or_default();
    s.split_whitespace()
        .next()
        .and_then(|v| v.parse::<f64>().ok())
        .unwrap_or(0.0)
        * 1e-9
}

struct Instant(f64);
impl Instant {
    fn now() -> Self {
        Instant(cpu())
    }
    fn elapsed(&self) -> std::time::Duration {
        std::time::Duration::from_secs_f64(cpu() - self.0)
    }
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(160);
    let mode = match std::env::args().nth(2).as_deref() {
        Some("local") => CandidateSet::Local,
        _ => CandidateSet::All,
    };
    let mut rng = Pcg64::seed_from_u64(1);
    let pts = (0..n)
        .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
        .collect();
    let ps = PointSet::new(pts).unwrap();
    if mode == CandidateSet::All && std::env::args().nth(3).is_none() {
        let t = Instant::now();
        let table = CrossingTable::new(&ps).unwrap();
        println!(
            "crossing table: {:.3} s, {} MB",
            t.elapsed().as_secs_f64(),
            table.bytes() >> 20
        );
    }
    let t = Instant::now();
    let inst = AcoInstance::new(ps, mode, Start::Rng).unwrap();
    let g = inst.graph();
    println!(
        "instance: {:.3} s, start {} edges, {} candidates, conflicts/cand {:.1}, target {}, {} KB",
        t.elapsed().as_secs_f64(),
        g.start.len(),
        g.len(),
        (0..g.len()).map(|c| g.conflicts(c).len()).sum::<usize>() as f64 / g.len() as f64,
        g.target,
        inst.bytes() >> 10
    );
    let choice = vec![1.0; g.len()];
    let cycles: usize = std::env::args()
        .nth(3)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let reps = if cycles < 200 { 0 } else { 2000 };
    let t = Instant::now();
    for _ in 0..reps {
        std::hint::black_box(inst.build_one(&choice, Criterion::Random, &mut rng));
    }
    println!(
        "per ant (uniform trails): {:.1} us",
        t.elapsed().as_secs_f64() / reps as f64 * 1e6
    );
    let p = AcoParams {
        cycles,
        ..AcoParams::default()
    };
    let t = Instant::now();
    let r = inst.run(&p, Weight::Squared, 1, &mut |_| true);
    let s = t.elapsed().as_secs_f64();
    println!(
        "run C=200 K=50: {:.3} s ({:.1} us/ant), best {:.0}, select_point calls/ant {:.1}",
        s,
        s / (cycles * 50) as f64 * 1e6,
        r.weight,
        match r.info("select_point_calls") {
            Some(Value::U64(c)) => c as f64 / r.evaluations as f64,
            _ => f64::NAN,
        }
    );
}
