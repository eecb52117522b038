//! Properties of the GA's operators and main loop (issue 4).

use mwt_core::ga::crossover::{polygon_crossover, CrossoverOutcome, CrossoverScratch};
use mwt_core::ga::encoding::Individual;
use mwt_core::ga::mutation::try_flip;
use mwt_core::ga::params::{GaParams, Init, MutationMode, Selection};
use mwt_core::ga::{init, run, run_observed, GaInstance};
use mwt_core::geometry::weight::total_weight;
use mwt_core::protocol::{Column, StopReason};
use mwt_core::triangulation::flips::LocalSearch;
use mwt_core::triangulation::mesh::HalfEdge;
use mwt_core::{Edge, Point, PointSet, Weight};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::collections::BTreeSet;

fn random_points(n: usize, seed: u64) -> PointSet {
    let mut rng = Pcg64::seed_from_u64(seed);
    let pts = (0..n)
        .map(|_| Point::new(rng.random_range(0.0..1000.0), rng.random_range(0.0..1000.0)))
        .collect();
    PointSet::new(pts).unwrap()
}

fn grid_points(k: usize) -> PointSet {
    let mut pts = Vec::new();
    for i in 0..k {
        for j in 0..k {
            pts.push(Point::new(i as f64, j as f64));
        }
    }
    PointSet::new(pts).unwrap()
}

fn check_individual(ind: &Individual, prob: &GaInstance) {
    ind.mesh.sanity_check(prob.ps).unwrap();
    let report = mwt_core::triangulation::validate::validate(prob.ps, &ind.edges(&prob.pairs));
    assert!(report.valid, "{:?}", report.problems);
    assert!(ind.is_consistent(&prob.pairs), "bits and mesh disagree");
    let canon = total_weight(prob.ps.points(), &ind.edges(&prob.pairs), Weight::Euclidean);
    assert_eq!(
        ind.weight.to_bits(),
        canon.to_bits(),
        "stored weight is the canonical total"
    );
}

type EdgeSet = BTreeSet<Edge>;

fn edge_set(ind: &Individual, prob: &GaInstance) -> EdgeSet {
    ind.edges(&prob.pairs).into_iter().collect()
}

/// Crossover properties on many random parent pairs.
fn crossover_properties(
    ps: &PointSet,
    seed: u64,
    pop_init: impl Fn(&GaInstance, &mut Pcg64) -> Individual,
) {
    let prob = GaInstance::new(ps, Weight::Euclidean);
    let mut rng = Pcg64::seed_from_u64(seed);
    let pop: Vec<Individual> = (0..8).map(|_| pop_init(&prob, &mut rng)).collect();
    let mut s = CrossoverScratch::default();
    let mut c1 = pop[0].clone();
    let mut c2 = pop[0].clone();
    let (mut exchanged, mut whole) = (0, 0);
    for _ in 0..200 {
        let i = rng.random_range(0..pop.len());
        let j = (i + 1 + rng.random_range(0..pop.len() - 1)) % pop.len();
        let (p1, p2) = (&pop[i], &pop[j]);
        let diff = p1.bits.xor_count(&p2.bits);
        if diff == 0 {
            continue;
        }
        let k = p1
            .bits
            .nth_xor(&p2.bits, rng.random_range(0..diff))
            .unwrap();
        let out = polygon_crossover(
            p1,
            p2,
            &prob.pairs,
            &prob.lengths,
            k,
            &mut c1,
            &mut c2,
            &mut s,
        );
        let (e1, e2) = (edge_set(p1, &prob), edge_set(p2, &prob));
        let (a_set, b_set) = if s.a_is_first { (&e1, &e2) } else { (&e2, &e1) };
        // P_min's boundary edges are in both parents.
        for &h in &s.boundary_a {
            let e = (if s.a_is_first { p1 } else { p2 }).mesh.edge(h);
            assert!(
                e1.contains(&e) && e2.contains(&e),
                "boundary edge {e:?} not common"
            );
        }
        if out == CrossoverOutcome::WholeHull {
            whole += 1;
            assert_eq!(edge_set(&c1, &prob), e1);
            assert_eq!(edge_set(&c2, &prob), e2);
            continue;
        }
        assert_eq!(out, CrossoverOutcome::Exchanged);
        exchanged += 1;
        let a_mesh = &(if s.a_is_first { p1 } else { p2 }).mesh;
        let b_mesh = &(if s.a_is_first { p2 } else { p1 }).mesh;
        // The chosen edge is inside P_min.
        let chosen = prob.pairs.edge(k);
        let int_a: EdgeSet = s
            .region_a
            .iter()
            .flat_map(|f| f.half_edges())
            .map(|h| a_mesh.edge(h))
            .filter(|e| !b_set.contains(e))
            .collect();
        let int_b: EdgeSet = s
            .region_b
            .iter()
            .flat_map(|f| f.half_edges())
            .map(|h| b_mesh.edge(h))
            .filter(|e| !a_set.contains(e))
            .collect();
        assert!(int_a.contains(&chosen));
        // Offspring = parent outside P_min + the other parent inside.
        let expect_a: EdgeSet = a_set
            .difference(&int_a)
            .chain(int_b.iter())
            .copied()
            .collect();
        let expect_b: EdgeSet = b_set
            .difference(&int_b)
            .chain(int_a.iter())
            .copied()
            .collect();
        let (ca, cb) = if s.a_is_first { (&c1, &c2) } else { (&c2, &c1) };
        assert_eq!(edge_set(ca, &prob), expect_a);
        assert_eq!(edge_set(cb, &prob), expect_b);
        for c in [&c1, &c2] {
            c.mesh.sanity_check(ps).unwrap();
            assert!(mwt_core::triangulation::validate::validate(ps, &c.edges(&prob.pairs)).valid);
            assert!(c.is_consistent(&prob.pairs));
            assert_eq!(c.fixed, prob.lengths.fixed_weight(&c.bits));
        }
    }
    assert!(exchanged > 0, "no exchange happened ({whole} whole-hull)");
}

#[test]
fn crossover_random_insertion_parents() {
    for seed in 0..4 {
        let ps = random_points(20 + 15 * seed as usize, seed);
        crossover_properties(&ps, seed, |prob, rng| {
            prob.individual(init::random_insertion(prob.ps.points(), rng))
        });
    }
}

#[test]
fn crossover_similar_parents_and_collinear_points() {
    for (ps, seed) in [(random_points(60, 11), 1u64), (grid_points(7), 2)] {
        let base = mwt_core::triangulation::mesh::Mesh::from_edges(
            &ps,
            &mwt_core::triangulation::delaunay::delaunay(&ps).unwrap(),
        )
        .unwrap();
        crossover_properties(&ps, seed, |prob, rng| {
            let mut m = base.clone();
            init::random_flips(&mut m, prob.ps.points(), 15, rng);
            prob.individual(m)
        });
    }
}

#[test]
fn flip_changes_weight_by_the_diagonals() {
    let ps = random_points(50, 5);
    let prob = GaInstance::new(&ps, Weight::Euclidean);
    let mut rng = Pcg64::seed_from_u64(9);
    let mut ind = prob.individual(init::random_insertion(ps.points(), &mut rng));
    let mut flips = 0;
    for _ in 0..500 {
        let h = HalfEdge(rng.random_range(0..ind.mesh.num_half_edges() as u32));
        let (before, before_f64) = (ind.fixed, prob.lengths.weight(&ind.bits));
        if let Some((old, new)) = try_flip(&mut ind, ps.points(), &prob.pairs, &prob.lengths, h) {
            flips += 1;
            ind.refresh_weight(&prob.lengths);
            let (ko, kn) = (prob.pairs.index(old), prob.pairs.index(new));
            // Exact in fixed point ...
            assert_eq!(
                ind.fixed - before,
                prob.lengths.fixed_of(kn) - prob.lengths.fixed_of(ko)
            );
            // ... and to rounding in the canonical f64 total.
            let after_f64 = prob.lengths.weight(&ind.bits);
            let expect = prob.lengths.of(kn) - prob.lengths.of(ko);
            assert!(((after_f64 - before_f64) - expect).abs() <= 4.0 * f64::EPSILON * before_f64);
            assert!(ind.has(&prob.pairs, new) && !ind.has(&prob.pairs, old));
            check_individual(&ind, &prob);
        }
    }
    assert!(flips > 100);
}

fn params(init: Init) -> GaParams {
    GaParams {
        popsize: 20,
        generations: 60,
        init,
        ..GaParams::default()
    }
}

#[test]
fn every_string_valid_and_elitist() {
    let ps = random_points(40, 3);
    for (k, init) in [
        Init::RandomInsertion,
        Init::DelaunayFlips,
        Init::GreedyNoise,
    ]
    .into_iter()
    .enumerate()
    {
        let mut p = params(init);
        p.popsize = 11; // odd: the spare slot
        if k == 1 {
            p.selection = Selection::Tournament;
            p.mutation = MutationMode::PerString;
        }
        if k == 2 {
            p.local_search = LocalSearch::Flip;
            p.selection = Selection::Rank;
        }
        let mut seen = 0;
        let mut population_best = Vec::new();
        let r = run_observed(
            &ps,
            Weight::Euclidean,
            7,
            &p,
            &mut |_| true,
            |_, pop, prob| {
                assert_eq!(pop.len(), 11);
                for ind in pop {
                    check_individual(ind, prob);
                }
                population_best.push(pop.iter().map(|i| i.weight).fold(f64::INFINITY, f64::min));
                seen += 1;
            },
        )
        .unwrap();
        assert_eq!(seen, p.generations + 1);
        for g in 1..population_best.len() {
            assert!(
                population_best[g] <= population_best[g - 1],
                "elitism broken at {g}"
            );
        }
        let t = &r.trace;
        assert_eq!(
            t.best, population_best,
            "the population's best is the best so far"
        );
        assert_eq!(t.iteration, (0..=p.generations as u64).collect::<Vec<_>>());
        let (Some(Column::F64(mean)), Some(Column::F64(worst))) =
            (t.extra("population_mean"), t.extra("population_worst"))
        else {
            panic!("population series missing")
        };
        for g in 0..t.best.len() {
            let tol = 1e-12 * mean[g];
            assert!(worst[g] + tol >= mean[g]);
            assert!(mean[g] + tol >= t.best[g]);
        }
        let last = *t.best.last().unwrap();
        assert!((r.weight - last).abs() <= 1e-13 * last);
        for name in ["crossovers", "mutations"] {
            let Some(Column::U64(c)) = t.extra(name) else {
                panic!("{name} missing")
            };
            assert!(c.iter().sum::<u64>() > 0, "{name}");
        }
        assert!(r.weight < t.best[0] || init == Init::GreedyNoise);
    }
}

#[test]
fn deterministic_per_seed() {
    let ps = random_points(30, 8);
    let p = params(Init::RandomInsertion);
    let a = run(&ps, Weight::Squared, 42, &p, &mut |_| true).unwrap();
    let b = run(&ps, Weight::Squared, 42, &p, &mut |_| true).unwrap();
    let c = run(&ps, Weight::Squared, 43, &p, &mut |_| true).unwrap();
    assert_eq!(a.edges, b.edges);
    assert_eq!(a.weight.to_bits(), b.weight.to_bits());
    // Everything but the seconds is deterministic.
    assert_eq!(a.trace.timeless(), b.trace.timeless());
    assert_ne!(a.trace.timeless(), c.trace.timeless());
    assert_eq!(
        a.weight.to_bits(),
        total_weight(ps.points(), &a.edges, Weight::Squared).to_bits()
    );
}

#[test]
fn termination_conditions() {
    let ps = random_points(25, 2);
    let mut p = params(Init::DelaunayFlips);
    p.generations = 10_000;
    p.eps = Some(1.0); // f_max - f_min <= |f_max| holds at once
    let r = run(&ps, Weight::Euclidean, 1, &p, &mut |_| true).unwrap();
    assert_eq!((r.iterations, r.stop_reason), (1, StopReason::Converged));
    p.eps = None;
    p.target_weight = Some(f64::INFINITY);
    let r = run(&ps, Weight::Euclidean, 1, &p, &mut |_| true).unwrap();
    assert_eq!((r.iterations, r.stop_reason), (1, StopReason::Target));
    p.target_weight = None;
    p.progress_every = 1;
    let r = run(&ps, Weight::Euclidean, 1, &p, &mut |s| s.iteration < 5).unwrap();
    assert_eq!((r.iterations, r.stop_reason), (5, StopReason::Cancelled));
}

/// Run the GA and check every string of every `every`-th generation.
fn run_checked(ps: &PointSet, p: &GaParams, seed: u64, every: usize) -> usize {
    let mut checked = 0;
    run_observed(
        ps,
        Weight::Euclidean,
        seed,
        p,
        &mut |_| true,
        |g, pop, prob| {
            if g % every == 0 {
                for ind in pop {
                    check_individual(ind, prob);
                }
                checked += 1;
            }
        },
    )
    .unwrap();
    checked
}

#[test]
fn degenerate_grid_and_levcopoulos_like_sets() {
    // Collinear points everywhere (grid), and a crowd on a near-line.
    let grid = grid_points(6);
    let mut pts: Vec<Point> = (0..25)
        .map(|i| {
            let t = i as f64 / 24.0;
            Point::new(3.0 + t, 3.0 + t + 1e-3 * t * (1.0 - t))
        })
        .collect();
    pts.extend((1..6).map(|i| Point::new(1e-3 * (i * i) as f64, -(i as f64))));
    pts.push(Point::new(1.0, 1.0));
    let crowd = PointSet::new(pts).unwrap();
    for ps in [grid, crowd] {
        for init in [
            Init::RandomInsertion,
            Init::DelaunayFlips,
            Init::GreedyNoise,
        ] {
            let p = GaParams {
                popsize: 10,
                generations: 25,
                init,
                ..GaParams::default()
            };
            assert_eq!(run_checked(&ps, &p, 3, 1), 26);
        }
    }
}

#[test]
#[ignore = "slow: full checks on larger runs"]
fn every_string_valid_long_runs() {
    for (k, n) in [100usize, 160].into_iter().enumerate() {
        let ps = random_points(n, 100 + k as u64);
        for (sel, ls, mutation) in [
            (Selection::Random, LocalSearch::None, MutationMode::PerEdge),
            (Selection::Rank, LocalSearch::Flip, MutationMode::PerString),
            (
                Selection::LinearScaling,
                LocalSearch::None,
                MutationMode::PerEdge,
            ),
        ] {
            let p = GaParams {
                popsize: 30,
                generations: 300,
                selection: sel,
                local_search: ls,
                mutation,
                ..GaParams::default()
            };
            assert_eq!(run_checked(&ps, &p, 5, 1), 301);
        }
    }
}

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// Small integer point sets (many collinear triples, cocircular
        /// quadrilaterals): every string of every generation stays valid.
        #[test]
        fn ga_on_small_integer_sets(
            raw in proptest::collection::vec((0i8..8, 0i8..8), 3..30),
            seed in 0u64..1000,
        ) {
            let mut xy: Vec<(i8, i8)> = raw;
            xy.sort_unstable();
            xy.dedup();
            let pts: Vec<Point> = xy.iter().map(|&(x, y)| Point::new(x as f64, y as f64)).collect();
            let Ok(ps) = PointSet::new(pts) else { return Ok(()) };
            for init in [Init::RandomInsertion, Init::DelaunayFlips] {
                let p = GaParams { popsize: 4, generations: 6, init, ..GaParams::default() };
                prop_assert_eq!(run_checked(&ps, &p, seed, 1), 7);
            }
        }
    }
}

#[test]
fn refuses_before_allocating_what_it_cannot_hold() {
    use mwt_core::ga::{check_memory, memory_estimate, MAX_MEMORY_BYTES};
    assert!(memory_estimate(1000, 50) < memory_estimate(1001, 50));
    assert!(memory_estimate(1000, 50) < memory_estimate(1000, 52));
    assert!(memory_estimate(100_000, 50) > 200 << 30); // the case: ~208 GiB
    assert!(check_memory(1000, 50).is_ok());
    let msg = check_memory(100_000, 50).unwrap_err().to_string();
    assert!(
        msg.contains("needs about") && msg.contains("limit 4.0 GiB"),
        "{msg}"
    );
    // The suggested n fits and the next one does not.
    let n: usize = msg
        .split("at most n = ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        memory_estimate(n, 50) <= MAX_MEMORY_BYTES && memory_estimate(n + 1, 50) > MAX_MEMORY_BYTES
    );
}
