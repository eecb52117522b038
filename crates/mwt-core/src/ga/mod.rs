//! GMWT, the genetic algorithm of Qin, Wang & Gong for the minimum weight
//! triangulation. The main loop, [`run`], is Algorithm 2 (§2.6):
//!
//! ```text
//! initialise the population of size PopuSize
//! while generation < generations:
//!     repeat PopuSize/2 times:
//!         select two strings, determine their polygon chromosomes
//!         polygon crossover (P_dc) and mutation (P_dm)
//!         evaluate the offspring, store them
//!     elitist selection (best of k replaces worst of k+1)
//!     stop on the termination conditions (§2.6.2)
//! ```
//!
//! One module per operator: [`encoding`] (§2.1), [`fitness`] (§2.2),
//! [`selection`] (§2.3), [`crossover`] (§2.4, Algorithm 1), [`mutation`]
//! (§2.5), [`adaptive`] (P_dc, P_dm), [`init`], [`params`].

pub mod adaptive;
pub mod crossover;
pub mod encoding;
pub mod fitness;
pub mod init;
pub mod mutation;
pub mod params;
pub mod selection;

use crate::error::MwtResult;
use crate::geometry::points::{Edge, PointSet};
use crate::geometry::weight::Weight;
use crate::triangulation::flips::LocalSearch;
use crate::triangulation::flips::{flip_descent_mesh, FlipScratch};
use crate::triangulation::mesh::Mesh;
use adaptive::adaptive_probability;
use crossover::{polygon_crossover, CrossoverOutcome, CrossoverScratch};
use encoding::{Individual, PairIndex};
use fitness::Lengths;
use params::{GaParams, Init};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use selection::{best_index, elitist_replace, worst_index, Selector};
use std::time::Instant;

pub use params::{MutationMode, Selection};

/// Per-generation statistics; row 0 is the initial population.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub best_weight: Vec<f64>,
    pub worst_weight: Vec<f64>,
    pub mean_weight: Vec<f64>,
    pub best_fitness: Vec<f64>,
    pub worst_fitness: Vec<f64>,
    pub mean_fitness: Vec<f64>,
    /// Crossovers that exchanged sub-triangulations in this generation.
    pub crossovers: Vec<u64>,
    /// Flips performed by mutation in this generation.
    pub mutations: Vec<u64>,
    /// Fitness evaluations up to the end of this generation.
    pub evaluations: Vec<u64>,
    /// Seconds since the run started, at the end of this generation.
    pub seconds: Vec<f64>,
}

/// Why the run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    Generations,
    /// (f_max - f_min) <= eps |f_max|.
    Converged,
    TimeLimit,
    TargetWeight,
    /// The progress callback asked to stop.
    Cancelled,
}

impl StopReason {
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Generations => "generations",
            StopReason::Converged => "converged",
            StopReason::TimeLimit => "time_limit",
            StopReason::TargetWeight => "target_weight",
            StopReason::Cancelled => "cancelled",
        }
    }
}

#[derive(Debug, Clone)]
pub struct GaResult {
    /// Edges of the best string of the final population, sorted.
    pub edges: Vec<Edge>,
    /// Its weight, re-summed canonically (bitwise equal to `total_weight`).
    pub weight: f64,
    pub trace: Trace,
    /// Generations run.
    pub generations: usize,
    /// Fitness evaluations: initial strings plus offspring whose weight
    /// changed (each evaluated incrementally).
    pub evaluations: u64,
    pub stop: StopReason,
    /// Bytes held by the two populations and the per-pair tables.
    pub memory_bytes: usize,
}

/// One instance under one weight: the pair index and the fixed-point edge
/// lengths that every operator of a run shares.
pub struct GaInstance<'a> {
    pub ps: &'a PointSet,
    pub pairs: PairIndex,
    pub lengths: Lengths,
}

impl<'a> GaInstance<'a> {
    pub fn new(ps: &'a PointSet, w: Weight) -> Self {
        let pairs = PairIndex::new(ps.len());
        let lengths = Lengths::new(ps.points(), &pairs, w);
        GaInstance { ps, pairs, lengths }
    }
    pub fn individual(&self, mesh: Mesh) -> Individual {
        let mut ind = Individual::from_mesh(mesh, &self.pairs);
        ind.fixed = self.lengths.fixed_weight(&ind.bits);
        ind.weight = self.lengths.to_f64(ind.fixed);
        ind
    }
}

/// The initial population (Algorithm 2, i).
pub fn initial_population(
    prob: &GaInstance,
    p: &GaParams,
    rng: &mut Pcg64,
) -> MwtResult<Vec<Individual>> {
    let pts = prob.ps.points();
    let base = match p.init {
        Init::RandomInsertion => None,
        Init::DelaunayFlips => Some(crate::triangulation::delaunay::delaunay(prob.ps)?),
        Init::GreedyNoise => Some(crate::triangulation::greedy::greedy(prob.ps)),
    };
    let base = base
        .map(|es| Mesh::from_edges(prob.ps, es.as_slice()))
        .transpose()?;
    let mut pop = Vec::with_capacity(p.popsize);
    for _ in 0..p.popsize {
        let mesh = match &base {
            None => init::random_insertion(pts, rng),
            Some(b) => {
                let mut m = b.clone();
                let flips = p.init_flips.unwrap_or(2 * m.edge_half_edges().count());
                init::random_flips(&mut m, pts, flips, rng);
                m
            }
        };
        pop.push(prob.individual(mesh));
    }
    Ok(pop)
}

/// Index of the lowest exact (fixed-point) weight, first on ties.
fn fittest(pop: &[Individual]) -> usize {
    let mut b = 0;
    for (i, ind) in pop.iter().enumerate() {
        if ind.fixed < pop[b].fixed {
            b = i;
        }
    }
    b
}

/// Counters of one generation, for the trace.
struct Tally {
    crossovers: u64,
    mutations: u64,
    evaluations: u64,
    seconds: f64,
}

fn record(trace: &mut Trace, pop: &[Individual], total: f64, t: Tally) {
    let (mut lo, mut hi, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
    for ind in pop {
        lo = lo.min(ind.weight);
        hi = hi.max(ind.weight);
        sum += ind.weight;
    }
    let mean = sum / pop.len() as f64;
    trace.best_weight.push(lo);
    trace.worst_weight.push(hi);
    trace.mean_weight.push(mean);
    trace.best_fitness.push(total - lo);
    trace.worst_fitness.push(total - hi);
    trace.mean_fitness.push(total - mean);
    trace.crossovers.push(t.crossovers);
    trace.mutations.push(t.mutations);
    trace.evaluations.push(t.evaluations);
    trace.seconds.push(t.seconds);
}

/// Reused buffers of the operators.
struct Operators {
    crossover: CrossoverScratch,
    flips: FlipScratch,
    chosen: Vec<(crate::triangulation::mesh::HalfEdge, Edge)>,
}

/// Operations performed in one generation.
#[derive(Default)]
struct Counts {
    crossovers: u64,
    mutations: u64,
    evaluations: u64,
}

/// One iteration of Algorithm 2's inner loop: polygon crossover of the
/// parents with P_dc, mutation of each offspring with P_dm, optional local
/// search, evaluation. `span` = (w_min, w_max) of the current population.
#[allow(clippy::too_many_arguments)]
fn breed(
    prob: &GaInstance,
    p: &GaParams,
    w: Weight,
    (p1, p2): (&Individual, &Individual),
    (c1, c2): (&mut Individual, &mut Individual),
    (w_min, w_max): (f64, f64),
    ops: &mut Operators,
    counts: &mut Counts,
    rng: &mut Pcg64,
) {
    let pts = prob.ps.points();
    // Polygon crossover with P_dc, f = the parents' mean fitness (§2.4.1).
    let p_dc = adaptive_probability(p.pc, p.c1, 0.5 * (p1.weight + p2.weight), w_min, w_max);
    let mut crossed = false;
    if rng.random_bool(p_dc) {
        let diff = p1.bits.xor_count(&p2.bits);
        if diff > 0 {
            let r = rng.random_range(0..diff);
            let k = p1.bits.nth_xor(&p2.bits, r).expect("r < diff");
            let out = polygon_crossover(
                p1,
                p2,
                &prob.pairs,
                &prob.lengths,
                k,
                c1,
                c2,
                &mut ops.crossover,
            );
            crossed = out == CrossoverOutcome::Exchanged;
        }
    }
    if crossed {
        counts.crossovers += 1;
    } else {
        c1.copy_from(p1);
        c2.copy_from(p2);
    }
    for c in [c1, c2] {
        // Mutation with P_dm, f = this string's fitness (§2.5).
        let p_dm = adaptive_probability(p.pm, p.c2, c.weight, w_min, w_max);
        let flips = mutation::mutate(
            c,
            p_dm,
            p.mutation,
            pts,
            &prob.pairs,
            &prob.lengths,
            &mut ops.chosen,
            rng,
        );
        counts.mutations += flips as u64;
        let mut changed = crossed || flips > 0;
        if p.local_search == LocalSearch::Flip {
            let bits = &mut c.bits;
            let (pairs, lengths) = (&prob.pairs, &prob.lengths);
            let mut delta = 0i128;
            let f = flip_descent_mesh(&mut c.mesh, pts, w, &mut ops.flips, |old, new| {
                let (ko, kn) = (pairs.index(old), pairs.index(new));
                bits.clear(ko);
                bits.set(kn);
                delta += lengths.fixed_of(kn) - lengths.fixed_of(ko);
            });
            c.add_weight(delta, lengths);
            changed |= f > 0;
        }
        // The weight was kept up to date incrementally (exact, fixed point).
        c.refresh_weight(&prob.lengths);
        counts.evaluations += u64::from(changed);
    }
}

/// Run GMWT on `ps` with weight `w` and RNG seed `seed`. `progress(gen,
/// generations, best_weight)` is called after every generation; returning
/// `false` stops the run.
pub fn run(
    ps: &PointSet,
    w: Weight,
    seed: u64,
    p: &GaParams,
    progress: impl FnMut(usize, usize, f64) -> bool,
) -> MwtResult<GaResult> {
    run_observed(ps, w, seed, p, progress, |_, _, _| {})
}

/// [`run`] with an observer `observe(generation, population, problem)`
/// called on the initial population and after every generation (tests use
/// it to check every string).
pub fn run_observed(
    ps: &PointSet,
    w: Weight,
    seed: u64,
    p: &GaParams,
    mut progress: impl FnMut(usize, usize, f64) -> bool,
    mut observe: impl FnMut(usize, &[Individual], &GaInstance),
) -> MwtResult<GaResult> {
    p.validate()?;
    let start = Instant::now();
    let mut rng = Pcg64::seed_from_u64(seed);
    let prob = GaInstance::new(ps, w);
    let total = prob.lengths.total();

    let mut pop = initial_population(&prob, p, &mut rng)?;
    // Offspring come in pairs: an odd popsize gets one spare slot.
    let slots = p.popsize.div_ceil(2) * 2;
    if slots > pop.len() {
        pop.push(pop[0].clone());
    }
    let mut next: Vec<Individual> = pop.clone();
    let mut evaluations = p.popsize as u64;
    let mut trace = Trace::default();
    let tally0 = Tally {
        crossovers: 0,
        mutations: 0,
        evaluations,
        seconds: start.elapsed().as_secs_f64(),
    };
    record(&mut trace, &pop[..p.popsize], total, tally0);
    observe(0, &pop[..p.popsize], &prob);

    let mut weights: Vec<f64> = pop[..p.popsize].iter().map(|i| i.weight).collect();
    let mut next_fixed: Vec<i128> = vec![0; p.popsize];
    let mut selector = Selector::default();
    let mut ops = Operators {
        crossover: CrossoverScratch::default(),
        flips: FlipScratch::default(),
        chosen: Vec::new(),
    };
    let mut stop = StopReason::Generations;
    let mut generation = 0;

    while generation < p.generations {
        let w_min = weights[best_index(&weights)];
        let w_max = weights[worst_index(&weights)];
        selector.prepare(p.selection, &weights, total);
        let mut counts = Counts::default();
        for pair in next.chunks_exact_mut(2) {
            let (i, j) = selector.pick_pair(p.selection, &weights, p.tournament_size, &mut rng);
            let [c1, c2] = pair else { unreachable!() };
            let span = (w_min, w_max);
            breed(
                &prob,
                p,
                w,
                (&pop[i], &pop[j]),
                (c1, c2),
                span,
                &mut ops,
                &mut counts,
                &mut rng,
            );
        }
        evaluations += counts.evaluations;
        // Elitist selection (§2.3).
        let prev_best = fittest(&pop[..p.popsize]);
        for (fx, ind) in next_fixed.iter_mut().zip(&next) {
            *fx = ind.fixed;
        }
        if let Some(j) = elitist_replace(pop[prev_best].fixed, &next_fixed) {
            next[j].copy_from(&pop[prev_best]);
        }
        std::mem::swap(&mut pop, &mut next);
        for (wt, ind) in weights.iter_mut().zip(&pop) {
            *wt = ind.weight;
        }
        generation += 1;
        let tally = Tally {
            crossovers: counts.crossovers,
            mutations: counts.mutations,
            evaluations,
            seconds: start.elapsed().as_secs_f64(),
        };
        record(&mut trace, &pop[..p.popsize], total, tally);
        observe(generation, &pop[..p.popsize], &prob);

        // Termination (§2.6.2) and the optional budgets.
        let lo = weights[best_index(&weights)];
        let hi = weights[worst_index(&weights)];
        if !progress(generation, p.generations, lo) {
            stop = StopReason::Cancelled;
            break;
        }
        if let Some(eps) = p.eps {
            if hi - lo <= eps * (total - lo).abs() {
                stop = StopReason::Converged;
                break;
            }
        }
        if p.target_weight.is_some_and(|t| lo <= t) {
            stop = StopReason::TargetWeight;
            break;
        }
        if p.time_limit
            .is_some_and(|t| start.elapsed().as_secs_f64() >= t)
        {
            stop = StopReason::TimeLimit;
            break;
        }
    }
    let b = fittest(&pop[..p.popsize]);
    let per_ind = pop[b].bits.words().len() * 8 + pop[b].mesh.num_half_edges() * 8 + ps.len() * 4;
    let memory_bytes = 2 * p.popsize * per_ind + prob.pairs.len() * (8 + 8);
    Ok(GaResult {
        edges: pop[b].edges(&prob.pairs),
        weight: prob.lengths.weight(&pop[b].bits),
        trace,
        generations: generation,
        evaluations,
        stop,
        memory_bytes,
    })
}
