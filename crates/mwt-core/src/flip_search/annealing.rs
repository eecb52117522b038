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

use super::monitor::{Budget, FlipRun, Monitor, Progress, StopReason};
use super::moves::FlipState;
use super::start::Start;
use crate::error::{MwtError, MwtResult};
use crate::geometry::points::PointSet;
use crate::geometry::weight::Weight;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Uphill moves sampled for the initial temperature from `p0`.
pub const T0_SAMPLES: usize = 100;
/// Random edges drawn at most while sampling them.
pub const T0_ATTEMPTS: usize = 20 * T0_SAMPLES;
/// Most temperature steps a schedule may have (the trace has one point per step).
pub const MAX_TEMPERATURE_STEPS: usize = 100_000;

/// Parameters of simulated annealing.
#[derive(Debug, Clone, PartialEq)]
pub struct AnnealingParams {
    pub start: Start,
    /// Initial temperature T_0 >= 0, in the run's weight unit. None: from `p0`.
    pub t0: Option<f64>,
    /// Initial acceptance probability of the mean uphill move, in (0, 1):
    /// T_0 = -mean(delta > 0) / ln(p0) over [`T0_SAMPLES`] random legal
    /// uphill flips of the start (Kirkpatrick's acceptance-ratio rule).
    /// Used when `t0` is None.
    pub p0: f64,
    /// Cooling factor alpha in (0, 1): T_{k+1} = alpha T_k.
    pub alpha: f64,
    /// Moves per temperature, as a multiple of the number of interior edges (> 0).
    pub sweeps: f64,
    /// The schedule ends before the first temperature below
    /// `t_final_ratio * T_0`, in (0, 1).
    pub t_final_ratio: f64,
    /// Optional stop: this many temperature steps (>= 1) without a new best.
    pub stagnation: Option<usize>,
    pub budget: Budget,
}

impl Default for AnnealingParams {
    fn default() -> Self {
        AnnealingParams {
            start: Start::Random,
            t0: None,
            p0: 0.5,
            alpha: 0.95,
            sweeps: 1.0,
            t_final_ratio: 1e-3,
            stagnation: None,
            budget: Budget::default(),
        }
    }
}

impl AnnealingParams {
    pub fn validate(&self) -> MwtResult<()> {
        if let Some(t) = self.t0 {
            if !(t.is_finite() && t >= 0.0) {
                return Err(MwtError::param(
                    "t0",
                    format!("must be a finite number >= 0, got {t}"),
                ));
            }
        }
        let open_unit = |name: &str, v: f64| {
            if v > 0.0 && v < 1.0 {
                Ok(())
            } else {
                Err(MwtError::param(name, format!("must be in (0, 1), got {v}")))
            }
        };
        open_unit("p0", self.p0)?;
        open_unit("alpha", self.alpha)?;
        open_unit("t_final_ratio", self.t_final_ratio)?;
        if !(self.sweeps.is_finite() && self.sweeps > 0.0) {
            return Err(MwtError::param(
                "sweeps",
                format!("must be a finite number > 0, got {}", self.sweeps),
            ));
        }
        if self.stagnation == Some(0) {
            return Err(MwtError::param(
                "stagnation",
                "must be >= 1 temperature step, got 0",
            ));
        }
        self.budget.validate()?;
        Schedule::steps(self.alpha, self.t_final_ratio).map(|_| ())
    }
}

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

/// The outcome of one SA run: the shared result and SA's own counters.
#[derive(Debug, Clone)]
pub struct AnnealingRun {
    pub run: FlipRun,
    /// The initial temperature used.
    pub t0: f64,
    /// Temperature steps the schedule has (K).
    pub temperature_steps: usize,
    /// Moves per temperature step (L).
    pub moves_per_temperature: u64,
    /// Legal moves accepted that did not lower the weight.
    pub accepted_uphill: u64,
    /// Legal moves the Metropolis criterion refused.
    pub rejected: u64,
    /// Moves drawn whose quadrilateral is not strictly convex.
    pub illegal: u64,
}

/// One SA run on `ps` under weight `w`, every random draw from one Pcg64
/// seeded with `seed` (random start, T_0 samples, moves, acceptance).
/// `progress` is called after every `budget.progress_every` temperature
/// steps and after the last; false stops the run (reason `Cancelled`).
pub fn simulated_annealing(
    ps: &PointSet,
    w: Weight,
    seed: u64,
    p: &AnnealingParams,
    progress: &mut dyn FnMut(Progress) -> bool,
) -> MwtResult<AnnealingRun> {
    p.validate()?;
    p.start.check_size(ps.len())?;
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut st = FlipState::new(ps.points(), w, p.start.mesh(ps, &mut rng)?);
    let start_weight = st.current();
    let attempts = match p.budget.max_evaluations {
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
    let mut mon = Monitor::new(&p.budget, schedule.steps, &st, progress);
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
        mon.record(&st, Some(temp));
        if now.is_none() && k + 1 == schedule.steps {
            now = Some(StopReason::Iterations);
        }
        if now.is_none()
            && p.stagnation
                .is_some_and(|s| mon.iterations_without_improvement() >= s)
        {
            now = Some(StopReason::Stagnation);
        }
        if let Some(s) = mon.end_iteration(&st, now) {
            stop = s;
            break;
        }
    }
    let illegal = st.evaluations - evaluations_before - legal;
    Ok(AnnealingRun {
        run: FlipRun::finish(&st, mon, start_weight, stop),
        t0,
        temperature_steps: schedule.steps,
        moves_per_temperature: moves,
        accepted_uphill,
        rejected,
        illegal,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::weight::total_weight;
    use crate::test_support::{lattice, uniform};
    use crate::triangulation::mesh::Mesh;

    fn run(ps: &PointSet, w: Weight, seed: u64, p: &AnnealingParams) -> AnnealingRun {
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
        assert_eq!((r.t0, r.accepted_uphill), (0.0, 0));
        let t = &r.run.trace;
        assert!(t.current.windows(2).all(|x| x[1] <= x[0]));
        assert_eq!(t.current, t.best);
        assert!(t.temperature.iter().all(|&x| x == 0.0));
        assert!(r.run.weight < r.run.start_weight);
        assert_eq!(r.run.stop_reason, StopReason::Iterations);
        assert_eq!(r.run.iterations, r.temperature_steps);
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
                let a = run(&ps, w, 7, &p);
                let b = run(&ps, w, 7, &p);
                assert_eq!(a.run.edges, b.run.edges);
                let (ta, tb) = (&a.run.trace, &b.run.trace);
                assert_eq!((&ta.best, &ta.current), (&tb.best, &tb.current));
                assert_eq!(
                    (&ta.evaluations, &ta.temperature),
                    (&tb.evaluations, &tb.temperature)
                );
                let r = &a.run;
                Mesh::from_edges(&ps, &r.edges)
                    .unwrap()
                    .sanity_check(&ps)
                    .unwrap();
                assert_eq!(total_weight(ps.points(), &r.edges, w), r.weight);
                assert!(r.weight <= r.start_weight);
                // A lattice start may have sideways flips only (T_0 = 0).
                assert!(a.t0 > 0.0 || (ps.len() == 36 && a.t0 == 0.0));
                assert_eq!(r.iterations, a.temperature_steps);
                assert_eq!(r.trace.temperature.len(), r.iterations);
                // Every move drawn is illegal, rejected or made.
                let moves = a.moves_per_temperature * a.temperature_steps as u64;
                assert_eq!(a.illegal + a.rejected + r.flips, moves);
                assert!(r.evaluations >= moves + T0_SAMPLES as u64);
                assert!(r.trace.best.windows(2).all(|x| x[1] <= x[0]));
                assert!(r
                    .trace
                    .best
                    .iter()
                    .zip(&r.trace.current)
                    .all(|(b, c)| b <= c));
            }
        }
        let ps = uniform(60, 5);
        let p = AnnealingParams::default();
        assert_ne!(
            run(&ps, Weight::Euclidean, 1, &p).run.trace.current,
            run(&ps, Weight::Euclidean, 2, &p).run.trace.current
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
                budget: Budget {
                    max_evaluations: Some(1000),
                    ..Budget::default()
                },
                ..d()
            },
        );
        assert_eq!(
            (r.run.stop_reason, r.run.evaluations),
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
        assert_eq!(r.run.stop_reason, StopReason::Stagnation);
        let mut seen = Vec::new();
        let r = simulated_annealing(&ps, Weight::Euclidean, 0, &d(), &mut |p| {
            seen.push(p.iteration);
            assert_eq!(p.iterations, 135);
            p.iteration < 4
        })
        .unwrap();
        assert_eq!(seen, vec![1, 2, 3, 4]);
        assert_eq!(
            (r.run.stop_reason, r.run.iterations),
            (StopReason::Cancelled, 4)
        );
        let bad = AnnealingParams { p0: 1.0, ..d() };
        assert!(simulated_annealing(&ps, Weight::Euclidean, 0, &bad, &mut |_| true).is_err());
    }
}
