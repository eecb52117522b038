//! Tests of the main loop (Algorithm 1).

use super::*;
use crate::geometry::predicates::{point_in_segment_interior, segments_conflict};
use crate::protocol::{Column, StopReason};

use crate::test_support::uniform;

fn assert_triangulation(ps: &PointSet, edges: &[Edge]) {
    let pts = ps.points();
    assert_eq!(
        edges.len(),
        crate::geometry::hull::triangulation_edge_count(ps)
    );
    for (k, e) in edges.iter().enumerate() {
        assert!((0..ps.len()).all(|r| !point_in_segment_interior(pts[e.a()], pts[e.b()], pts[r])));
        for f in &edges[k + 1..] {
            assert_ne!(e, f);
            assert!(!segments_conflict(
                (e.a(), pts[e.a()]),
                (e.b(), pts[e.b()]),
                (f.a(), pts[f.a()]),
                (f.b(), pts[f.b()])
            ));
        }
    }
}

fn small(cycles: usize) -> AcoParams {
    AcoParams {
        ants: 10,
        cycles,
        ..AcoParams::default()
    }
}

#[test]
fn run_is_valid_deterministic_and_monotone() {
    let ps = uniform(40, 5);
    let inst = AcoInstance::new(ps.clone(), CandidateSet::All, Start::Rng).unwrap();
    let p = small(30);
    let a = inst.run(&p, Weight::Squared, 1, &mut |_| true);
    let b = inst.run(&p, Weight::Squared, 1, &mut |_| true);
    let c = inst.run(&p, Weight::Squared, 2, &mut |_| true);
    assert_triangulation(&ps, &a.edges);
    assert_eq!(a.weight.to_bits(), b.weight.to_bits());
    assert_eq!(a.edges, b.edges);
    assert_eq!(a.trace.timeless(), b.trace.timeless());
    assert_ne!(
        a.trace.extra("iteration_best"),
        c.trace.extra("iteration_best")
    );
    assert_eq!(
        a.weight.to_bits(),
        total_weight(ps.points(), &a.edges, Weight::Squared).to_bits()
    );
    assert!(a.trace.best.windows(2).all(|w| w[1] <= w[0]));
    assert_eq!(*a.trace.best.last().unwrap(), a.weight);
    let Some(Column::F64(ib)) = a.trace.extra("iteration_best") else {
        panic!("no iteration_best series")
    };
    assert!(ib.iter().zip(&a.trace.best).all(|(i, b)| b <= i));
    assert_eq!(a.evaluations, 300);
    assert_eq!(a.stop_reason, StopReason::Iterations);
}

#[test]
fn beats_delaunay_with_the_papers_best_setting() {
    for seed in 0..3 {
        let ps = uniform(40, 100 + seed);
        let inst = AcoInstance::new(ps.clone(), CandidateSet::All, Start::Rng).unwrap();
        let dw = total_weight(ps.points(), &inst.graph().delaunay, Weight::Squared);
        let p = AcoParams {
            cycles: 40,
            ..AcoParams::default()
        };
        let r = inst.run(&p, Weight::Squared, seed, &mut |_| true);
        assert!(r.weight <= dw, "{} > Delaunay {}", r.weight, dw);
    }
}

#[test]
fn local_candidates_are_valid() {
    let ps = uniform(120, 9);
    let inst = AcoInstance::new(ps.clone(), CandidateSet::Local, Start::Rng).unwrap();
    for crit in [
        Criterion::Random,
        Criterion::MostFeasible,
        Criterion::FewestFeasible,
    ] {
        let p = AcoParams {
            criterion: crit,
            ..small(5)
        };
        let r = inst.run(&p, Weight::Euclidean, 3, &mut |_| true);
        assert_triangulation(&ps, &r.edges);
    }
}

#[test]
fn optional_stops() {
    let ps = uniform(30, 2);
    let inst = AcoInstance::new(ps, CandidateSet::All, Start::Rng).unwrap();
    let r = inst.run(
        &AcoParams {
            target_weight: Some(f64::INFINITY),
            ..small(50)
        },
        Weight::Euclidean,
        0,
        &mut |_| true,
    );
    assert_eq!((r.stop_reason, r.iterations), (StopReason::Target, 1));
    let r = inst.run(
        &AcoParams {
            stagnation: Some(3),
            ..small(10_000)
        },
        Weight::Euclidean,
        0,
        &mut |_| true,
    );
    assert_eq!(r.stop_reason, StopReason::Stagnation);
    assert_eq!(
        Some(crate::protocol::Value::U64(r.iterations as u64 - 3)),
        r.info("best_iteration")
    );
    let r = inst.run(
        &AcoParams {
            time_limit: Some(1e-9),
            ..small(50)
        },
        Weight::Euclidean,
        0,
        &mut |_| true,
    );
    assert_eq!((r.stop_reason, r.iterations), (StopReason::TimeLimit, 1));
    let mut calls = 0;
    let r = inst.run(
        &AcoParams {
            progress_every: 4,
            ..small(50)
        },
        Weight::Euclidean,
        0,
        &mut |p| {
            calls += 1;
            p.iteration < 12
        },
    );
    assert_eq!(
        (r.stop_reason, r.iterations, calls),
        (StopReason::Cancelled, 12, 3)
    );
}

#[test]
fn rho_one_trails_depend_only_on_the_last_cycle() {
    // Property on the real colony: after a cycle with rho = 1 and no elitism,
    // the trails equal the deposit of that cycle's ants, whatever came before.
    let ps = uniform(25, 4);
    let inst = AcoInstance::new(ps, CandidateSet::All, Start::Rng).unwrap();
    let p = AcoParams {
        rho: 1.0,
        elitist: false,
        ..small(1)
    };
    let mut colony = Colony::new(&inst, &p, Weight::Euclidean, 8);
    for _ in 0..3 {
        colony.construct_solutions();
        colony.update_statistics();
        colony.update_trails();
        let mut expect = vec![0.0; inst.graph().len()];
        for a in &colony.ants {
            for &c in &a.chosen {
                expect[c as usize] += p.q / a.weight;
            }
        }
        assert_eq!(colony.ph.tau, expect);
    }
}

#[test]
fn flip_local_search_and_diamond_candidates() {
    let ps = uniform(60, 12);
    for mode in [CandidateSet::All, CandidateSet::Diamond] {
        let inst = AcoInstance::new(ps.clone(), mode, Start::Rng).unwrap();
        for scope in [LocalSearchScope::EveryAnt, LocalSearchScope::IterationBest] {
            let p = AcoParams {
                local_search: LocalSearch::Flip,
                local_search_scope: scope,
                ..small(5)
            };
            let r = inst.run(&p, Weight::Euclidean, 1, &mut |_| true);
            assert_triangulation(&ps, &r.edges);
            // The best so far is a flip-local minimum when every ant is improved.
            if scope == LocalSearchScope::EveryAnt {
                let again = flip_descent(&ps, &r.edges, Weight::Euclidean);
                assert_eq!(again, r.edges);
            }
        }
    }
}
