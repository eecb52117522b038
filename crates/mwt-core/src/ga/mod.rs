//! GMWT, the genetic algorithm of Qin, Wang & Gong for the minimum weight
//! triangulation. The main loop, [`run`], is Algorithm 2 (§2.6):
//!
//! ```text
//! initialise the population of size PopuSize        -> Gmwt::initialise
//! while generation < generations:
//!     repeat PopuSize/2 times:                       -> Gmwt::breed_offspring
//!         select two strings, determine their polygon chromosomes
//!         polygon crossover (P_dc) and mutation (P_dm)   -> Breeder::breed
//!         evaluate the offspring, store them
//!     elitist selection (best of k replaces worst of k+1) -> Gmwt::elitist_selection
//!     stop on the termination conditions (§2.6.2)    -> Gmwt::converged, Monitor
//! ```
//!
//! One module per operator: [`encoding`] (§2.1), [`fitness`] (§2.2),
//! [`selection`] (§2.3), [`crossover`] (§2.4, Algorithm 1), [`mutation`]
//! (§2.5), [`adaptive`] (P_dc, P_dm), [`init`]; [`population`] holds the
//! strings of a generation, [`params`] the parameters.

pub mod adaptive;
pub mod crossover;
mod defaults;
pub mod encoding;
pub mod fitness;
pub mod init;
pub mod mutation;
pub mod params;
pub mod population;
pub mod selection;

use crate::error::MwtResult;
use crate::geometry::points::{Edge, PointSet};
use crate::geometry::weight::Weight;
use crate::protocol::{Column, Monitor, Outcome, Progress, StopReason, Value};
use crate::triangulation::flips::LocalSearch;
use crate::triangulation::flips::{flip_descent_mesh, FlipScratch};
use crate::triangulation::mesh::Mesh;
use adaptive::adaptive_probability;
use crossover::{polygon_crossover, CrossoverOutcome, CrossoverScratch};
use encoding::{Individual, PairIndex};
use fitness::Lengths;
use params::{GaParams, Init};
use population::Population;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use selection::{elitist_replace, Selector};

pub use params::{MutationMode, Selection};

/// Largest working set the GA allocates without complaint: 4 GiB. Fixed
/// (not the machine's free memory), so that a study fails or runs the same
/// way everywhere.
pub const MAX_MEMORY_BYTES: usize = 4 << 30;

/// Bytes the GA will hold for `n` points and `popsize` strings, estimated
/// before anything is allocated: the per-pair tables ([`PairIndex`], 8 bytes
/// a pair, and [`Lengths`], 24) and two populations (the strings and their
/// offspring, popsize rounded up to even), each string a bitset over the
/// n(n-1)/2 pairs plus a mesh of at most 6n half-edges (8 bytes each) and
/// n vertex slots (4). Quadratic in n: 10^5 points at popsize 50 need
/// about 208 GiB; the limit allows n = 13,777 there.
pub fn memory_estimate(n: usize, popsize: usize) -> usize {
    let pairs = n.saturating_mul(n.saturating_sub(1)) / 2;
    let tables = pairs.saturating_mul(8 + 24).saturating_add(n * 8);
    let string = pairs.div_ceil(64) * 8 + n * (6 * 8 + 4);
    let slots = popsize.div_ceil(2) * 2;
    tables.saturating_add(string.saturating_mul(2 * slots))
}

/// Refuse (before allocating) a problem whose [`memory_estimate`] exceeds
/// [`MAX_MEMORY_BYTES`], saying how large n may be at this popsize.
pub fn check_memory(n: usize, popsize: usize) -> MwtResult<()> {
    let need = memory_estimate(n, popsize);
    if need <= MAX_MEMORY_BYTES {
        return Ok(());
    }
    let (mut lo, mut hi) = (3, n); // the largest n that fits: memory_estimate is monotone
    while lo + 1 < hi {
        let mid = lo + (hi - lo) / 2;
        if memory_estimate(mid, popsize) <= MAX_MEMORY_BYTES {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Err(crate::MwtError::Invalid(format!(
        "the GA for n = {n} points and popsize = {popsize} needs about {} of memory \
         (limit {}): it keeps a table over all n(n-1)/2 point pairs and a bitset over \
         them per string; use at most n = {lo} points at this popsize, or a smaller popsize",
        human_bytes(need),
        human_bytes(MAX_MEMORY_BYTES)
    )))
}

fn human_bytes(b: usize) -> String {
    let gb = b as f64 / f64::from(1u32 << 30);
    if gb >= 1.0 {
        format!("{gb:.1} GiB")
    } else {
        format!("{:.0} MiB", b as f64 / f64::from(1u32 << 20))
    }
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

/// What breeding needs besides the parents and the slots of the offspring:
/// the instance, the parameters, the reusable buffers of the operators and
/// the run's one RNG.
struct Breeder<'a> {
    inst: &'a GaInstance<'a>,
    p: &'a GaParams,
    weight: Weight,
    ops: Operators,
    rng: Pcg64,
}

impl Breeder<'_> {
    /// One iteration of Algorithm 2's inner loop: polygon crossover of the
    /// parents with P_dc, mutation of each offspring with P_dm, optional
    /// local search, evaluation. `(w_min, w_max)` is the span of the
    /// current population's weights.
    fn breed(
        &mut self,
        (p1, p2): (&Individual, &Individual),
        (c1, c2): (&mut Individual, &mut Individual),
        (w_min, w_max): (f64, f64),
        counts: &mut Counts,
    ) {
        let (inst, p) = (self.inst, self.p);
        let pts = inst.ps.points();
        // Polygon crossover with P_dc, f = the parents' mean fitness (§2.4.1).
        let f = 0.5 * (p1.weight + p2.weight);
        let p_dc = adaptive_probability(p.pc, p.crossover_constant(), f, w_min, w_max);
        let mut crossed = false;
        if self.rng.random_bool(p_dc) {
            let diff = p1.bits.xor_count(&p2.bits);
            if diff > 0 {
                let r = self.rng.random_range(0..diff);
                let k = p1.bits.nth_xor(&p2.bits, r).expect("r < diff");
                let (pairs, lengths) = (&inst.pairs, &inst.lengths);
                let out =
                    polygon_crossover(p1, p2, pairs, lengths, k, c1, c2, &mut self.ops.crossover);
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
                &inst.pairs,
                &inst.lengths,
                &mut self.ops.chosen,
                &mut self.rng,
            );
            counts.mutations += flips as u64;
            let mut changed = crossed || flips > 0;
            if p.local_search == LocalSearch::Flip {
                changed |= self.flip_descent(c) > 0;
            }
            // The weight was kept up to date incrementally (exact, fixed point).
            c.refresh_weight(&inst.lengths);
            counts.evaluations += u64::from(changed);
        }
    }

    /// The optional hybrid step: flip descent on an offspring, its encoding
    /// and weight kept in step. Returns the flips done.
    fn flip_descent(&mut self, c: &mut Individual) -> usize {
        let (pairs, lengths) = (&self.inst.pairs, &self.inst.lengths);
        let bits = &mut c.bits;
        let mut delta = 0i128;
        let pts = self.inst.ps.points();
        let flips = flip_descent_mesh(
            &mut c.mesh,
            pts,
            self.weight,
            &mut self.ops.flips,
            |old, new| {
                let (ko, kn) = (pairs.index(old), pairs.index(new));
                bits.clear(ko);
                bits.set(kn);
                delta += lengths.fixed_of(kn) - lengths.fixed_of(ko);
            },
        );
        c.add_weight(delta, lengths);
        flips
    }
}

/// The state of one run of Algorithm 2 between generations.
struct Gmwt<'a> {
    breeder: Breeder<'a>,
    pop: Population,
    /// The slots the next generation is bred into.
    next: Population,
    selector: Selector,
    /// The exact weights of the offspring, for the elitist rule.
    next_fixed: Vec<i128>,
    evaluations: u64,
}

impl<'a> Gmwt<'a> {
    /// Algorithm 2 (i): the initial population, every string evaluated.
    fn initialise(
        inst: &'a GaInstance<'a>,
        p: &'a GaParams,
        weight: Weight,
        seed: u64,
    ) -> MwtResult<Self> {
        let mut rng = Pcg64::seed_from_u64(seed);
        let pop = Population::new(initial_population(inst, p, &mut rng)?);
        let ops = Operators {
            crossover: CrossoverScratch::default(),
            flips: FlipScratch::default(),
            chosen: Vec::new(),
        };
        Ok(Gmwt {
            breeder: Breeder {
                inst,
                p,
                weight,
                ops,
                rng,
            },
            next: pop.clone(),
            pop,
            selector: Selector::default(),
            next_fixed: vec![0; p.popsize],
            evaluations: p.popsize as u64,
        })
    }

    /// Repeat PopuSize/2 times: select two strings, cross them over and
    /// mutate the offspring, evaluate them (into the next generation's slots).
    fn breed_offspring(&mut self) -> Counts {
        let p = self.breeder.p;
        let span = self.pop.span();
        let weights = self.pop.weights();
        self.selector
            .prepare(p.selection, weights, self.breeder.inst.lengths.total());
        let mut counts = Counts::default();
        for children in self.next.offspring_pairs() {
            let rng = &mut self.breeder.rng;
            let (i, j) = self
                .selector
                .pick_pair(p.selection, weights, p.tournament_size, rng);
            let members = self.pop.members();
            self.breeder
                .breed((&members[i], &members[j]), children, span, &mut counts);
        }
        self.next.offspring_done();
        self.evaluations += counts.evaluations;
        counts
    }

    /// Elitist selection (§2.3): the best string of this generation replaces
    /// the worst of the next unless the next has one as good; the next
    /// generation becomes the current one.
    fn elitist_selection(&mut self) {
        let best = self.pop.fittest();
        for (fx, ind) in self.next_fixed.iter_mut().zip(self.next.members()) {
            *fx = ind.fixed;
        }
        if let Some(j) = elitist_replace(self.pop.members()[best].fixed, &self.next_fixed) {
            self.next.member_mut(j).copy_from(&self.pop.members()[best]);
            self.next.offspring_done();
        }
        std::mem::swap(&mut self.pop, &mut self.next);
    }

    /// The termination condition of §2.6.2: (f_max - f_min) <= eps |f_max|.
    fn converged(&self) -> bool {
        let (lo, hi) = self.pop.span();
        let total = self.breeder.inst.lengths.total();
        self.breeder
            .p
            .eps
            .is_some_and(|eps| hi - lo <= eps * (total - lo).abs())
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

/// [`run`] with an observer `observe(generation, population, instance)`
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
    check_memory(ps.len(), p.popsize)?;
    let mut monitor = Monitor::start(p.budget(), progress);
    let inst = GaInstance::new(ps, w);
    let mut ga = Gmwt::initialise(&inst, p, w, seed)?;
    let mut series = Series::default();
    monitor.record_initial(ga.evaluations, series.record(ga.pop.members(), 0, 0));
    observe(0, ga.pop.members(), &inst);
    let stop = loop {
        let counts = ga.breed_offspring();
        ga.elitist_selection();
        let best = series.record(ga.pop.members(), counts.crossovers, counts.mutations);
        observe(monitor.iterations() + 1, ga.pop.members(), &inst);
        if let Some(stop) = monitor.end_iteration(
            ga.evaluations,
            best,
            ga.converged().then_some(StopReason::Converged),
        ) {
            break stop;
        }
    };
    // ReturnBest: the fittest string of the final population.
    let best = &ga.pop.members()[ga.pop.fittest()];
    let per_string = best.bits.words().len() * 8 + best.mesh.num_half_edges() * 8 + ps.len() * 4;
    let memory_bytes = 2 * p.popsize * per_string + inst.pairs.len() * (8 + 8);
    let edges = best.edges(&inst.pairs);
    let weight = inst.lengths.weight(&best.bits);
    let info = vec![("memory_bytes", Value::U64(memory_bytes as u64))];
    Ok(monitor.finish(edges, weight, ga.evaluations, stop, series.columns(), info))
}
