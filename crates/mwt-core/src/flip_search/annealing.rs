//! Simulated annealing over edge flips (Kirkpatrick, Gelatt & Vecchi,
//! Science 220, 1983), with the geometric cooling schedule.
//!
//! ```text
//! T_0 = t0, or -mean(uphill delta) / ln(p0)       -> initial_temperature
//! for k = 0, 1, ..., K-1  (T_k = alpha^k T_0 >= t_final_ratio T_0)
//!     repeat L = ceil(sweeps * m) times            (m interior edges)
//!         e = a uniformly random interior edge
//!         if e's quadrilateral is strictly convex:
//!             delta = w(other diagonal) - w(e)
//!             flip if delta < 0 or u < exp(-delta / T_k)   (Metropolis)
//!     T_{k+1} = alpha T_k
//! return the best triangulation seen
//! ```
//!
//! With `t0 = 0` every temperature is 0: only strictly improving flips are
//! accepted, a descent by random sampling (K * L moves). Sideways moves
//! (delta = 0) are accepted at any T > 0, since exp(0) = 1.

use super::moves::FlipState;
use super::params::AnnealingParams;
use super::protocol::FlipMonitor;
use crate::error::{MwtError, MwtResult};
use crate::geometry::points::PointSet;
use crate::geometry::weight::Weight;
use crate::protocol::{Column, Outcome, Progress, StopReason, Value};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Uphill moves sampled for the initial temperature from `p0`.
pub const T0_SAMPLES: usize = 100;
/// Random edges drawn at most while sampling them.
pub const T0_ATTEMPTS: usize = 20 * T0_SAMPLES;
/// Most temperature steps a schedule may have (the trace has one point per step).
pub const MAX_TEMPERATURE_STEPS: usize = 100_000;

/// The geometric cooling schedule T_k = alpha^k T_0, k = 0..steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    pub t0: f64,
    pub alpha: f64,
    /// Number of temperature steps K: the k >= 0 with alpha^k >= t_final_ratio.
    pub steps: usize,
}

impl Schedule {
    pub fn new(t0: f64, alpha: f64, t_final_ratio: f64) -> MwtResult<Schedule> {
        Ok(Schedule {
            t0,
            alpha,
            steps: Self::steps(alpha, t_final_ratio)?,
        })
    }

    /// K = floor(ln(ratio) / ln(alpha)) + 1, counted by the same repeated
    /// multiplication the run uses, so float rounding cannot disagree.
    fn steps(alpha: f64, t_final_ratio: f64) -> MwtResult<usize> {
        let mut factor = 1.0;
        let mut k = 0;
        while factor >= t_final_ratio {
            k += 1;
            factor *= alpha;
            if k > MAX_TEMPERATURE_STEPS {
                let need = (t_final_ratio.ln() / alpha.ln()).floor() + 1.0;
                return Err(MwtError::param(
                    "alpha",
                    format!(
                        "alpha = {alpha} and t_final_ratio = {t_final_ratio} make {need:.0} \
                         temperature steps, more than {MAX_TEMPERATURE_STEPS}; lower alpha or \
                         raise t_final_ratio"
                    ),
                ));
            }
        }
        Ok(k)
    }

    /// T_0, T_1, ..., T_{K-1} by T_{k+1} = alpha T_k.
    pub fn temperatures(&self) -> impl Iterator<Item = f64> + '_ {
        std::iter::successors(Some(self.t0), |t| Some(self.alpha * t)).take(self.steps)
    }
}

/// The Metropolis criterion: accept a move of weight change `delta` at
/// temperature `t`. Improving moves are accepted without a draw; at t = 0
/// nothing else is.
#[inline]
pub fn metropolis(delta: f64, t: f64, rng: &mut Pcg64) -> bool {
    if delta < 0.0 {
        return true;
    }
    t > 0.0 && rng.random::<f64>() < (-delta / t).exp()
}

/// T_0 from the acceptance probability `p0` of the mean uphill move of the
/// start: -mean / ln(p0) over up to [`T0_SAMPLES`] legal uphill flips found
/// in at most `attempts` random edges (evaluations, counted). 0 when no
/// uphill flip is found.
pub fn initial_temperature(st: &mut FlipState, p0: f64, attempts: usize, rng: &mut Pcg64) -> f64 {
    let m = st.num_interior() as u32;
    if m == 0 {
        return 0.0;
    }
    let (mut sum, mut found) = (0.0, 0usize);
    for _ in 0..attempts {
        if found == T0_SAMPLES {
            break;
        }
        if let Some(mv) = st.evaluate(rng.random_range(0..m)) {
            if mv.delta() > 0.0 {
                sum += mv.delta();
                found += 1;
            }
        }
    }
    if found == 0 {
        0.0
    } else {
        -(sum / found as f64) / p0.ln()
    }
}

/// One SA run on `ps` under weight `w`, every random draw from one Pcg64
/// seeded with `seed` (random start, T_0 samples, moves, acceptance). One
/// iteration of the protocol is one temperature step; `progress` is called
/// after every `progress_every` steps and after the last (false: stop,
/// `Cancelled`). The trace has SA's own series `current` and
/// `temperature`; the info its counters (`t0`, `temperature_steps`,
/// `moves_per_temperature`, `accepted_uphill`: legal moves accepted that
/// did not lower the weight, `rejected`: legal moves Metropolis refused,
/// `illegal`: moves drawn whose quadrilateral is not strictly convex).
pub fn simulated_annealing(
    ps: &PointSet,
    w: Weight,
    seed: u64,
    p: &AnnealingParams,
    progress: Progress,
) -> MwtResult<Outcome> {
    p.validate()?;
    Schedule::steps(p.alpha, p.t_final_ratio)?;
    p.start.check_size(ps.len())?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut st = FlipState::new(ps.points(), w, p.start.mesh(ps, &mut rng)?);
    let attempts = match p.max_evaluations {
        Some(max) => T0_ATTEMPTS.min(usize::try_from(max).unwrap_or(usize::MAX)),
        None => T0_ATTEMPTS,
    };
    let t0 = match p.t0 {
        Some(t) => t,
        None => initial_temperature(&mut st, p.p0, attempts, &mut rng),
    };
    let schedule = Schedule::new(t0, p.alpha, p.t_final_ratio)?;
    let m = st.num_interior() as u32;
    let moves = ((p.sweeps * f64::from(m)).ceil() as u64).max(1);
    let mut mon = FlipMonitor::start(p.budget(schedule.steps), progress, &st);
    let mut temperatures = Vec::with_capacity(schedule.steps);
    let (mut accepted_uphill, mut rejected, mut legal) = (0u64, 0u64, 0u64);
    let evaluations_before = st.evaluations;
    let mut stop = StopReason::Iterations;
    for (k, temp) in schedule.temperatures().enumerate() {
        let mut now = (m == 0).then_some(StopReason::LocalOptimum);
        if now.is_none() {
            for _ in 0..moves {
                now = mon.before_evaluation(&st);
                if now.is_some() {
                    break;
                }
                let Some(mv) = st.evaluate(rng.random_range(0..m)) else {
                    continue;
                };
                legal += 1;
                if metropolis(mv.delta(), temp, &mut rng) {
                    accepted_uphill += u64::from(!mv.improves());
                    st.apply(mv);
                } else {
                    rejected += 1;
                }
            }
        }
        temperatures.push(temp);
        // The schedule's end is SA's own stop: it comes before the budget's
        // rules when both hold at the last step.
        if k + 1 == schedule.steps {
            now = now.or(Some(StopReason::Iterations));
        }
        if let Some(s) = mon.end_iteration(&st, now) {
            stop = s;
            break;
        }
    }
    let illegal = st.evaluations - evaluations_before - legal;
    let info = vec![
        ("t0", Value::F64(t0)),
        ("temperature_steps", Value::U64(schedule.steps as u64)),
        ("moves_per_temperature", Value::U64(moves)),
        ("accepted_uphill", Value::U64(accepted_uphill)),
        ("rejected", Value::U64(rejected)),
        ("illegal", Value::U64(illegal)),
    ];
    let extras = vec![("temperature", Column::F64(temperatures))];
    Ok(mon.finish(&st, stop, extras, info))
}

#[cfg(test)]
mod tests {
    use super::super::protocol::read::{count, figure, series};
    use super::super::start::Start;
    use super::*;
    use crate::geometry::weight::total_weight;
    use crate::test_support::{lattice, uniform};
    use crate::triangulation::mesh::Mesh;

    fn run(ps: &PointSet, w: Weight, seed: u64, p: &AnnealingParams) -> Outcome {
        simulated_annealing(ps, w, seed, p, &mut |_| true).unwrap()
    }

    #[test]
    fn schedule_is_geometric_and_ends_at_the_final_ratio() {
        let s = Schedule::new(10.0, 0.9, 0.01).unwrap();
        // 0.9^43 = 0.0108 >= 0.01 > 0.9^44 = 0.0097: k = 0..=43.
        assert_eq!(s.steps, 44);
        let ts: Vec<f64> = s.temperatures().collect();
        assert_eq!(ts.len(), 44);
        assert_eq!(ts[0], 10.0);
        for w in ts.windows(2) {
            assert_eq!(w[1], 0.9 * w[0]);
        }
        assert!(*ts.last().unwrap() >= 0.1 * (1.0 - 1e-12));
        assert!(ts.last().unwrap() * 0.9 < 0.1);
        assert_eq!(Schedule::new(0.0, 0.5, 0.3).unwrap().steps, 2);
        // Too many steps are refused with a message naming alpha.
        match Schedule::new(1.0, 0.999_999, 1e-9) {
            Err(MwtError::Parameter { name, message }) => {
                assert_eq!(name, "alpha");
                assert!(message.contains("temperature steps"), "{message}");
            }
            other => panic!("expected a parameter error, got {other:?}"),
        }
    }

    #[test]
    fn metropolis_accepts_with_probability_exp_minus_delta_over_t() {
        let mut rng = Pcg64::seed_from_u64(1);
        assert!(metropolis(-1.0, 0.0, &mut rng));
        assert!(!metropolis(1e-300, 0.0, &mut rng));
        assert!(!metropolis(0.0, 0.0, &mut rng), "T = 0: no sideways move");
        assert!(metropolis(0.0, 1.0, &mut rng), "exp(0) = 1");
        let trials = 200_000;
        for (delta, t) in [(1.0, 1.0), (2.0, 0.5), (0.1, 1.0)] {
            let hits = (0..trials)
                .filter(|_| metropolis(delta, t, &mut rng))
                .count();
            let p: f64 = (-delta / t).exp();
            let sd = (p * (1.0 - p) / trials as f64).sqrt();
            let got = hits as f64 / trials as f64;
            assert!(
                (got - p).abs() < 5.0 * sd,
                "delta {delta} T {t}: {got} vs {p}"
            );
        }
    }

    #[test]
    fn initial_temperature_matches_p0_on_the_sampled_moves() {
        let ps = uniform(60, 2);
        let mesh = Start::Delaunay
            .mesh(&ps, &mut Pcg64::seed_from_u64(0))
            .unwrap();
        let mut st = FlipState::new(ps.points(), Weight::Euclidean, mesh);
        let mut rng = Pcg64::seed_from_u64(3);
        let t0 = initial_temperature(&mut st.clone(), 0.5, T0_ATTEMPTS, &mut rng.clone());
        // The same draws by hand.
        let m = st.num_interior() as u32;
        let mut deltas = Vec::new();
        while deltas.len() < T0_SAMPLES {
            if let Some(mv) = st.evaluate(rng.random_range(0..m)) {
                if mv.delta() > 0.0 {
                    deltas.push(mv.delta());
                }
            }
        }
        let mean = deltas.iter().sum::<f64>() / deltas.len() as f64;
        assert!((t0 - mean / 2f64.ln()).abs() <= 1e-12 * t0);
        // The mean uphill move is accepted with probability p0 at T_0.
        assert!(((-mean / t0).exp() - 0.5).abs() < 1e-12);
        assert_eq!(st.flips, 0, "sampling makes no move");
    }

    #[test]
    fn zero_temperature_is_a_descent() {
        let ps = uniform(70, 4);
        let p = AnnealingParams {
            start: Start::Random,
            t0: Some(0.0),
            ..Default::default()
        };
        let r = run(&ps, Weight::Euclidean, 1, &p);
        assert_eq!((figure(&r, "t0"), count(&r, "accepted_uphill")), (0.0, 0));
        let current = series(&r, "current");
        assert!(current.windows(2).all(|x| x[1] <= x[0]));
        assert_eq!(current, r.trace.best);
        assert!(series(&r, "temperature").iter().all(|&x| x == 0.0));
        assert!(r.weight < figure(&r, "start_weight"));
        assert_eq!(r.stop_reason, StopReason::Iterations);
        assert_eq!(r.iterations as u64, count(&r, "temperature_steps"));
    }

    #[test]
    fn runs_are_valid_deterministic_and_counted() {
        for (ps, w) in [
            (uniform(60, 5), Weight::Euclidean),
            (lattice(6), Weight::Squared),
        ] {
            for start in [Start::Delaunay, Start::Greedy, Start::Random] {
                let p = AnnealingParams {
                    start,
                    alpha: 0.8,
                    ..Default::default()
                };
                let r = run(&ps, w, 7, &p);
                assert_eq!(r.trace.timeless(), run(&ps, w, 7, &p).trace.timeless());
                assert_eq!(r.edges, run(&ps, w, 7, &p).edges);
                Mesh::from_edges(&ps, &r.edges)
                    .unwrap()
                    .sanity_check(&ps)
                    .unwrap();
                assert_eq!(total_weight(ps.points(), &r.edges, w), r.weight);
                assert!(r.weight <= figure(&r, "start_weight"));
                // A lattice start may have sideways flips only (T_0 = 0).
                let t0 = figure(&r, "t0");
                assert!(t0 > 0.0 || (ps.len() == 36 && t0 == 0.0));
                let steps = count(&r, "temperature_steps");
                assert_eq!(r.iterations as u64, steps);
                assert_eq!(series(&r, "temperature").len(), r.iterations);
                // Every move drawn is illegal, rejected or made.
                let moves = count(&r, "moves_per_temperature") * steps;
                let made = count(&r, "illegal") + count(&r, "rejected") + count(&r, "flips");
                assert_eq!(made, moves);
                assert!(r.evaluations >= moves + T0_SAMPLES as u64);
                assert!(r.trace.best.windows(2).all(|x| x[1] <= x[0]));
                let current = series(&r, "current");
                assert!(r.trace.best.iter().zip(current).all(|(b, c)| b <= c));
            }
        }
        let ps = uniform(60, 5);
        let p = AnnealingParams::default();
        assert_ne!(
            series(&run(&ps, Weight::Euclidean, 1, &p), "current"),
            series(&run(&ps, Weight::Euclidean, 2, &p), "current")
        );
    }

    #[test]
    fn stops() {
        let ps = uniform(50, 6);
        let d = AnnealingParams::default;
        let r = run(
            &ps,
            Weight::Euclidean,
            0,
            &AnnealingParams {
                t0: Some(1.0),
                max_evaluations: Some(1000),
                ..d()
            },
        );
        assert_eq!(
            (r.stop_reason, r.evaluations),
            (StopReason::Evaluations, 1000)
        );
        let r = run(
            &ps,
            Weight::Euclidean,
            0,
            &AnnealingParams {
                stagnation: Some(3),
                t0: Some(0.0),
                alpha: 0.99,
                ..d()
            },
        );
        assert_eq!(r.stop_reason, StopReason::Stagnation);
        let mut seen = Vec::new();
        let r = simulated_annealing(&ps, Weight::Euclidean, 0, &d(), &mut |p| {
            seen.push(p.iteration);
            assert_eq!(p.iterations, 135);
            p.iteration < 4
        })
        .unwrap();
        assert_eq!(seen, vec![1, 2, 3, 4]);
        assert_eq!((r.stop_reason, r.iterations), (StopReason::Cancelled, 4));
        let bad = AnnealingParams { p0: 1.0, ..d() };
        assert!(simulated_annealing(&ps, Weight::Euclidean, 0, &bad, &mut |_| true).is_err());
    }
}
