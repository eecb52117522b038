//! Driver of the exact-solver benchmark (benches/bench_exact.py): solves one
//! point set and prints one JSON line with the phase times, the statistics
//! and a hash of the edge set.
//!
//! Usage: `exact_bench POINTS.f64 euclidean|squared [THREADS]`, where the file
//! holds the coordinates as little-endian f64, x0 y0 x1 y1 ... THREADS = 0 (the
//! default) uses every core of the affinity mask.

use mwt_core::exact::{solve_exact, ExactOptions};
use mwt_core::{Edge, PointSet, Weight};
use std::time::Instant;

/// FNV-1a (64 bit) over the sorted edges, each as two little-endian u32.
fn edge_set_hash(edges: &[Edge]) -> u64 {
    let mut sorted = edges.to_vec();
    sorted.sort_unstable();
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for e in &sorted {
        for b in e.0.to_le_bytes().into_iter().chain(e.1.to_le_bytes()) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    h
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 3 {
        eprintln!("usage: exact_bench POINTS.f64 euclidean|squared [THREADS]");
        std::process::exit(2);
    }
    let bytes = std::fs::read(&args[1]).unwrap_or_else(|e| {
        eprintln!("cannot read {}: {e}", args[1]);
        std::process::exit(2);
    });
    let xy: Vec<[f64; 2]> = bytes
        .chunks_exact(16)
        .map(|c| {
            [
                f64::from_le_bytes(c[..8].try_into().unwrap()),
                f64::from_le_bytes(c[8..].try_into().unwrap()),
            ]
        })
        .collect();
    let ps = PointSet::from_xy(&xy).unwrap_or_else(|e| {
        eprintln!("bad point set: {e}");
        std::process::exit(2);
    });
    let w = Weight::parse(&args[2]).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(2);
    });
    let threads: usize = args
        .get(3)
        .map_or(0, |s| s.parse().expect("THREADS is an integer"));
    let opt = ExactOptions {
        threads,
        ..Default::default()
    };
    let t = Instant::now();
    let sol = solve_exact(&ps, w, &opt).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1);
    });
    let total = t.elapsed().as_secs_f64();
    let c = &sol.certificate;
    // Peak resident set of this process (kB), read before printing.
    let peak_kib: u64 = std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|st| {
            st.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1).map(|v| v.parse().unwrap_or(0)))
        })
        .unwrap_or(0);
    println!(
        "{{\"n\": {}, \"seconds\": {total}, \"candidates_s\": {}, \"triangles_s\": {}, \"skeleton_s\": {}, \"faces_s\": {}, \"other_s\": {}, \"candidate_edges\": {}, \"empty_triangles\": {}, \"alive_edges\": {}, \"skeleton_edges\": {}, \"optimal\": {}, \"weight\": {:?}, \"hash\": \"{:016x}\", \"peak_kib\": {peak_kib}}}",
        ps.len(),
        c.seconds[0],
        c.seconds[1],
        c.seconds[2],
        c.seconds[3],
        // The rest: the final sort, the certificate check and the weight.
        total - c.seconds.iter().sum::<f64>(),
        c.candidate_edges,
        c.empty_triangles,
        c.alive_edges,
        c.skeleton_edges,
        c.optimal,
        c.weight,
        edge_set_hash(&sol.edges),
    );
}
