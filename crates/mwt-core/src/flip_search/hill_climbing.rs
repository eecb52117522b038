//! Hill climbing over edge flips: make improving flips until none is left
//! (a local optimum of the flip neighbourhood) or the budget ends.
//!
//! Three pivot rules, the usual ones of local search (Hoos & Stützle,
//! *Stochastic Local Search*, 2004, §2.1):
//!
//! - [`Variant::First`]: passes over the interior edges in an order
//!   shuffled for every pass from the run's RNG; every improving legal
//!   flip met is made at once. A pass without a flip proves a local optimum.
//!   One iteration = one pass (m evaluations).
//! - [`Variant::Best`]: steepest descent: always the flip with the largest
//!   weight decrease (ties: the lowest edge number). The gains are kept in a
//!   priority queue; after a flip only the five edges of its quadrilateral
//!   are evaluated again, so a step costs 5 evaluations, not m.
//! - [`Variant::Random`]: a flip drawn uniformly among all improving legal
//!   flips (kept as a set, updated like the queue).
//!
//! Best and random stop when no improving flip is left, which the set
//! proves (every edge's gain is current). Their iterations are blocks of
//! steps of at least m evaluations, so every variant's trace has one point
//! per m evaluations, about.

use super::moves::{FlipState, Move};
use super::params::{HillClimbingParams, Variant};
use super::protocol::FlipMonitor;
use crate::error::MwtResult;
use crate::geometry::points::PointSet;
use crate::geometry::weight::Weight;
use crate::protocol::{Outcome, Progress, StopReason};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// One hill-climbing run on `ps` under weight `w`. The RNG (seeded once
/// from `seed`) draws the random start, the scan orders of `first` and the
/// choices of `random`. `progress` is called after every `progress_every`
/// iterations and after the last, with 0 iterations planned (the run ends
/// at a local optimum); false stops the run (reason `Cancelled`). The trace
/// has the series `current` (equal to `best`: no move goes uphill).
pub fn hill_climbing(
    ps: &PointSet,
    w: Weight,
    seed: u64,
    p: &HillClimbingParams,
    progress: Progress,
) -> MwtResult<Outcome> {
    p.start.check_size(ps.len())?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut st = FlipState::new(ps.points(), w, p.start.mesh(ps, &mut rng)?);
    let mut mon = FlipMonitor::start(p.budget(), progress, &st);
    let m = st.num_interior();
    let stop = match p.variant {
        Variant::First => first_improvement(&mut st, &mut mon, &mut rng),
        Variant::Best => descend(&mut st, &mut mon, &mut SteepestQueue::new(m), &mut rng),
        Variant::Random => descend(&mut st, &mut mon, &mut RandomChoice::new(m), &mut rng),
    };
    Ok(mon.finish(&st, stop, Vec::new(), Vec::new()))
}

/// Passes in a random order, each improving flip made when met.
fn first_improvement(st: &mut FlipState, mon: &mut FlipMonitor, rng: &mut Pcg64) -> StopReason {
    let mut order: Vec<u32> = (0..st.num_interior() as u32).collect();
    loop {
        order.shuffle(rng);
        let mut improved = false;
        let mut stop = None;
        for &i in &order {
            stop = mon.before_evaluation(st);
            if stop.is_some() {
                break;
            }
            if let Some(mv) = st.improving(i) {
                st.apply(mv);
                improved = true;
            }
        }
        if stop.is_none() && !improved {
            stop = Some(StopReason::LocalOptimum);
        }
        if let Some(s) = mon.end_iteration(st, stop) {
            return s;
        }
    }
}

/// The improving flips of the current triangulation, kept up to date by
/// [`ImprovingMoves::update`], and the pivot rule that picks one.
trait ImprovingMoves {
    /// Edge `i` was just evaluated: its improving flip, or None.
    fn update(&mut self, i: u32, mv: Option<Move>);
    /// The flip to make next; None at a local optimum.
    fn pick(&mut self, rng: &mut Pcg64) -> Option<Move>;
}

/// Largest gain first (a lazy max-heap: an entry is current iff its stamp
/// is the edge's latest).
struct SteepestQueue {
    heap: BinaryHeap<(u64, Reverse<u32>, u32)>,
    stamp: Vec<u32>,
    moves: Vec<Option<Move>>,
}

impl SteepestQueue {
    fn new(m: usize) -> Self {
        SteepestQueue {
            heap: BinaryHeap::with_capacity(m),
            stamp: vec![0; m],
            moves: vec![None; m],
        }
    }
}

impl ImprovingMoves for SteepestQueue {
    fn update(&mut self, i: u32, mv: Option<Move>) {
        let k = i as usize;
        self.stamp[k] = self.stamp[k].wrapping_add(1);
        self.moves[k] = mv;
        if let Some(mv) = mv {
            // gain > 0: the bits of a positive double order like its value.
            let gain = mv.old - mv.new;
            self.heap.push((gain.to_bits(), Reverse(i), self.stamp[k]));
        }
    }
    fn pick(&mut self, _rng: &mut Pcg64) -> Option<Move> {
        while let Some((_, Reverse(i), stamp)) = self.heap.pop() {
            if stamp == self.stamp[i as usize] {
                return self.moves[i as usize];
            }
        }
        None
    }
}

/// Uniform choice among the improving flips (an indexed set).
struct RandomChoice {
    members: Vec<Move>,
    pos: Vec<u32>,
}

const ABSENT: u32 = u32::MAX;

impl RandomChoice {
    fn new(m: usize) -> Self {
        RandomChoice {
            members: Vec::new(),
            pos: vec![ABSENT; m],
        }
    }
}

impl ImprovingMoves for RandomChoice {
    fn update(&mut self, i: u32, mv: Option<Move>) {
        let k = self.pos[i as usize];
        match (mv, k) {
            (Some(mv), ABSENT) => {
                self.pos[i as usize] = self.members.len() as u32;
                self.members.push(mv);
            }
            (Some(mv), k) => self.members[k as usize] = mv,
            (None, ABSENT) => {}
            (None, k) => {
                self.members.swap_remove(k as usize);
                if let Some(moved) = self.members.get(k as usize) {
                    self.pos[moved.edge as usize] = k;
                }
                self.pos[i as usize] = ABSENT;
            }
        }
    }
    fn pick(&mut self, rng: &mut Pcg64) -> Option<Move> {
        if self.members.is_empty() {
            return None;
        }
        Some(self.members[rng.random_range(0..self.members.len())])
    }
}

/// Best and random: one scan of every edge, then steps, each re-evaluating
/// the (at most five) edges of the flipped quadrilateral.
fn descend(
    st: &mut FlipState,
    mon: &mut FlipMonitor,
    set: &mut impl ImprovingMoves,
    rng: &mut Pcg64,
) -> StopReason {
    let m = st.num_interior() as u32;
    let block = u64::from(m.max(1));
    let mut block_start = 0u64;
    for i in 0..m {
        if let Some(s) = mon.before_evaluation(st) {
            return mon.end_iteration(st, Some(s)).unwrap_or(s);
        }
        set.update(i, st.improving(i));
    }
    loop {
        let mv = set.pick(rng);
        let stop = mv.is_none().then_some(StopReason::LocalOptimum);
        if stop.is_some() || st.evaluations - block_start >= block {
            if let Some(s) = mon.end_iteration(st, stop) {
                return s;
            }
            block_start = st.evaluations;
        }
        let Some(mv) = mv else {
            unreachable!("a local optimum ends the run")
        };
        st.apply(mv);
        let mut around = [0u32; 5];
        let mut k = 0;
        for j in st.neighbours(mv.edge) {
            around[k] = j;
            k += 1;
        }
        for &j in &around[..k] {
            if let Some(s) = mon.before_evaluation(st) {
                return mon.end_iteration(st, Some(s)).unwrap_or(s);
            }
            set.update(j, st.improving(j));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::protocol::read::{count, figure, series};
    use super::super::start::Start;
    use super::*;
    use crate::geometry::weight::total_weight;
    use crate::test_support::{lattice, uniform};
    use crate::triangulation::flips::is_locally_minimal;
    use crate::triangulation::mesh::Mesh;

    fn run(ps: &PointSet, w: Weight, seed: u64, p: &HillClimbingParams) -> Outcome {
        hill_climbing(ps, w, seed, p, &mut |_| true).unwrap()
    }

    #[test]
    fn every_variant_ends_in_a_local_optimum() {
        for (k, ps) in [uniform(60, 1), uniform(90, 2), lattice(6)]
            .iter()
            .enumerate()
        {
            for w in [Weight::Euclidean, Weight::Squared] {
                for variant in [Variant::First, Variant::Best, Variant::Random] {
                    for start in [Start::Delaunay, Start::Random] {
                        let p = HillClimbingParams {
                            start,
                            variant,
                            ..Default::default()
                        };
                        let r = run(ps, w, k as u64, &p);
                        assert_eq!(r.stop_reason, StopReason::LocalOptimum);
                        let m = Mesh::from_edges(ps, &r.edges).unwrap();
                        assert!(
                            is_locally_minimal(&m, ps.points(), w),
                            "{variant:?} {start:?}"
                        );
                        assert_eq!(total_weight(ps.points(), &r.edges, w), r.weight);
                        assert!(r.weight <= figure(&r, "start_weight"));
                        let t = &r.trace;
                        assert_eq!(t.iteration.len(), r.iterations);
                        assert!(t.extra("temperature").is_none());
                        assert_eq!(*t.evaluations.last().unwrap(), r.evaluations);
                        assert!((t.best.last().unwrap() - r.weight).abs() <= 1e-12 * r.weight);
                        assert!(t.best.windows(2).all(|x| x[1] <= x[0]));
                        // Hill climbing never goes uphill: current = best.
                        assert_eq!(t.best, series(&r, "current"));
                    }
                }
            }
        }
    }

    #[test]
    fn steepest_descent_takes_the_largest_gain_first() {
        let ps = uniform(50, 4);
        let w = Weight::Euclidean;
        let p = HillClimbingParams {
            start: Start::Random,
            variant: Variant::Best,
            ..Default::default()
        };
        // Reference: the start, its best single flip, by brute force.
        let mut rng = Pcg64::seed_from_u64(9);
        let mesh = Start::Random.mesh(&ps, &mut rng).unwrap();
        let mut st = FlipState::new(ps.points(), w, mesh);
        let m = st.num_interior() as u32;
        let best_gain = (0..m)
            .filter_map(|i| st.improving(i))
            .map(|mv| mv.old - mv.new)
            .fold(0.0, f64::max);
        assert!(best_gain > 0.0);
        let full = run(&ps, w, 9, &p);
        // The first scan (m evaluations) and the first re-evaluation after one step.
        let one_step = run(
            &ps,
            w,
            9,
            &HillClimbingParams {
                max_evaluations: Some(u64::from(m) + 1),
                ..p.clone()
            },
        );
        assert_eq!(one_step.stop_reason, StopReason::Evaluations);
        assert_eq!(count(&one_step, "flips"), 1);
        let lowered = figure(&one_step, "start_weight") - one_step.weight;
        assert!((lowered - best_gain).abs() <= 1e-9 * figure(&one_step, "start_weight"));
        assert!(full.weight <= one_step.weight);
    }

    #[test]
    fn deterministic_per_seed() {
        let ps = uniform(70, 5);
        for variant in [Variant::First, Variant::Best, Variant::Random] {
            let p = HillClimbingParams {
                start: Start::Random,
                variant,
                ..Default::default()
            };
            let a = run(&ps, Weight::Squared, 3, &p);
            let b = run(&ps, Weight::Squared, 3, &p);
            assert_eq!(a.edges, b.edges);
            assert_eq!(a.trace.best, b.trace.best);
            assert_eq!(a.evaluations, b.evaluations);
            let c = run(&ps, Weight::Squared, 4, &p);
            assert_ne!(a.trace.best, c.trace.best, "{variant:?}");
        }
    }

    #[test]
    fn budgets_and_cancel_stop_early_with_a_valid_result() {
        let ps = uniform(80, 6);
        let base = HillClimbingParams {
            start: Start::Random,
            ..Default::default()
        };
        let r = run(
            &ps,
            Weight::Euclidean,
            1,
            &HillClimbingParams {
                max_evaluations: Some(300),
                ..base.clone()
            },
        );
        assert_eq!(
            (r.stop_reason, r.evaluations),
            (StopReason::Evaluations, 300)
        );
        Mesh::from_edges(&ps, &r.edges).unwrap();
        let r = run(
            &ps,
            Weight::Euclidean,
            1,
            &HillClimbingParams {
                target_weight: Some(f64::MAX),
                ..base.clone()
            },
        );
        assert_eq!((r.stop_reason, r.evaluations), (StopReason::Target, 0));
        let mut calls = 0;
        let r = hill_climbing(&ps, Weight::Euclidean, 1, &base, &mut |p| {
            calls += 1;
            assert_eq!((p.iteration, p.iterations), (calls, 0));
            calls < 2
        })
        .unwrap();
        assert_eq!((r.stop_reason, r.iterations), (StopReason::Cancelled, 2));
        Mesh::from_edges(&ps, &r.edges).unwrap();
    }

    #[test]
    fn three_points_have_nothing_to_flip() {
        let ps = uniform(3, 1);
        for variant in [Variant::First, Variant::Best, Variant::Random] {
            let p = HillClimbingParams {
                variant,
                ..Default::default()
            };
            let r = run(&ps, Weight::Euclidean, 0, &p);
            assert_eq!(
                (r.stop_reason, count(&r, "flips"), r.iterations),
                (StopReason::LocalOptimum, 0, 1)
            );
        }
    }
}
