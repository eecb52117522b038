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
mod defaults;
pub mod encoding;
pub mod fitness;
pub mod init;
pub mod mutation;
pub mod params;
pub mod selection;

use crate::error::MwtResult;
use crate::geometry::points::{Edge, PointSet};
use crate::geometry::weight::Weight;
use crate::protocol::{Column, Monitor, Outcome, Progress, Value};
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

pub use params::{MutationMode, Selection};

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

/// The GA's own trace series (contract 2: `population_mean`,
/// `population_worst`, `crossovers`, `mutations`); row 0 is the initial
/// population.
#[derive(Default)]
struct Series {
    mean: Vec<f64>,
    worst: Vec<f64>,
    crossovers: Vec<u64>,
    mutations: Vec<u64>,
}

impl Series {
    /// Record a generation; returns the population's best (lowest) weight.
    fn record(&mut self, pop: &[Individual], crossovers: u64, mutations: u64) -> f64 {
        let (mut lo, mut hi, mut sum) = (f64::INFINITY, f64::NEG_INFINITY, 0.0);
        for ind in pop {
            lo = lo.min(ind.weight);
            hi = hi.max(ind.weight);
            sum += ind.weight;
        }
        self.mean.push(sum / pop.len() as f64);
        self.worst.push(hi);
        self.crossovers.push(crossovers);
        self.mutations.push(mutations);
        lo
    }

    fn columns(self) -> Vec<(&'static str, Column)> {
        vec![
            ("population_mean", Column::F64(self.mean)),
            ("population_worst", Column::F64(self.worst)),
            ("crossovers", Column::U64(self.crossovers)),
            ("mutations", Column::U64(self.mutations)),
        ]
    }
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
    let p_dc = adaptive_probability(
        p.pc,
        p.crossover_constant(),
        0.5 * (p1.weight + p2.weight),
        w_min,
        w_max,
    );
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
        let p_dm = adaptive_probability(p.pm, p.mutation_constant(), c.weight, w_min, w_max);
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

/// Run GMWT on `ps` with weight `w` and RNG seed `seed` (the stop rules and
/// progress reports are the [`Monitor`]'s, see [`crate::protocol`]).
pub fn run(
    ps: &PointSet,
    w: Weight,
    seed: u64,
    p: &GaParams,
    progress: Progress<'_>,
) -> MwtResult<Outcome> {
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
    progress: Progress<'_>,
    mut observe: impl FnMut(usize, &[Individual], &GaInstance),
) -> MwtResult<Outcome> {
    p.debug_check();
    let mut monitor = Monitor::start(p.budget(), progress);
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
    let mut series = Series::default();
    let lo = series.record(&pop[..p.popsize], 0, 0);
    monitor.record_initial(evaluations, lo);
    observe(0, &pop[..p.popsize], &prob);

    let mut weights: Vec<f64> = pop[..p.popsize].iter().map(|i| i.weight).collect();
    let mut next_fixed: Vec<i128> = vec![0; p.popsize];
    let mut selector = Selector::default();
    let mut ops = Operators {
        crossover: CrossoverScratch::default(),
        flips: FlipScratch::default(),
        chosen: Vec::new(),
    };
    let mut generation = 0;

    let stop = loop {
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
        series.record(&pop[..p.popsize], counts.crossovers, counts.mutations);
        observe(generation, &pop[..p.popsize], &prob);

        // Termination (§2.6.2) and the optional budgets.
        let lo = weights[best_index(&weights)];
        let hi = weights[worst_index(&weights)];
        let converged = p.eps.is_some_and(|eps| hi - lo <= eps * (total - lo).abs());
        if let Some(stop) = monitor.end_iteration(evaluations, lo, converged) {
            break stop;
        }
    };
    let b = fittest(&pop[..p.popsize]);
    let per_ind = pop[b].bits.words().len() * 8 + pop[b].mesh.num_half_edges() * 8 + ps.len() * 4;
    let memory_bytes = 2 * p.popsize * per_ind + prob.pairs.len() * (8 + 8);
    let edges = pop[b].edges(&prob.pairs);
    let weight = prob.lengths.weight(&pop[b].bits);
    let info = vec![("memory_bytes", Value::U64(memory_bytes as u64))];
    Ok(monitor.finish(edges, weight, evaluations, stop, series.columns(), info))
}
