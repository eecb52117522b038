//! `ConstructionGraph::from_free` (direct) against the crossing table's
//! `from_table` for the RNG and beta-skeleton starts and for sparse random
//! start sets, by the share of the pairs left free: where `all` should
//! switch to the table (`FREE_SHARE_FOR_TABLE`). Also checks they agree.
//!
//! `cargo run --release --example free_vs_table -- [n]` (default 160).
use mwt_core::aco::candidates::ConstructionGraph;
use mwt_core::aco::crossing::CrossingTable;
use mwt_core::aco::Start;
use mwt_core::geometry::points::{Edge, Point, PointSet};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(160);
    let mut rng = Pcg64::seed_from_u64(n as u64);
    let pts = (0..n)
        .map(|_| Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
        .collect();
    let ps = PointSet::new(pts).unwrap();
    let tri = mwt_core::triangulation::greedy::greedy(&ps);
    let m = n * (n - 1) / 2;
    let mut cases: Vec<(String, Vec<Edge>)> = vec![
        ("rng".into(), Start::Rng.edges(&ps).unwrap()),
        ("beta".into(), Start::BetaSkeleton.edges(&ps).unwrap()),
    ];
    for keep in [0.02, 0.05, 0.1, 0.2, 0.4] {
        let s: Vec<Edge> = tri
            .iter()
            .copied()
            .filter(|_| rng.random::<f64>() < keep)
            .collect();
        cases.push((format!("greedy keep {keep}"), s));
    }
    for (name, s) in cases {
        let t = Instant::now();
        let g = ConstructionGraph::from_free(&ps, s.clone());
        let free = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let table = CrossingTable::new(&ps).unwrap();
        let g2 = ConstructionGraph::from_table(&ps, &table, s.clone()).unwrap();
        let tab = t.elapsed().as_secs_f64();
        assert_eq!(g.edges, g2.edges);
        println!(
            "n {n} {name}: S0 {} free {} ({:.2} of m) direct {:.1} ms table {:.1} ms",
            s.len(),
            g.len(),
            g.len() as f64 / m as f64,
            free * 1e3,
            tab * 1e3
        );
    }
}
