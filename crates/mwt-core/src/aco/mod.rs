//! ACO-MWT, the Ant System for minimum weight triangulation of Dorzán et al.
//! (Algorithm 1, General-ACO, with BuildSolution_k of Algorithm 2).
//!
//! ```text
//! Initialize                                   -> AcoInstance::new, Colony::new
//! for c in 1..=C
//!     for k in 1..=K: BuildSolution_k; Evaluate -> construct_solutions
//!     daemon action: flip local search (opt.)   -> daemon_actions
//!     SaveBestSolutionSoFar                     -> update_statistics
//!     UpdateTrails                              -> update_trails
//! ReturnBestSolution
//! ```
//!
//! An [`AcoInstance`] holds everything that depends on the points (the start
//! edges S_0 of [`start`], candidate edges, conflict lists) and is reused by
//! any number of runs with different seeds and parameters (and weights, but
//! for the LMT-skeleton start, which is the skeleton under one weight).

pub mod build_solution;
pub mod candidates;
pub mod completion;
pub mod crossing;
mod defaults;
mod free_candidates;
pub mod params;
pub mod pheromone;
pub mod rng_graph;
pub mod select_point;
pub mod start;

use crate::error::MwtResult;
use crate::geometry::points::{Edge, PointSet};
use crate::geometry::weight::{total_weight, Neumaier, Weight};
use crate::protocol::{Column, Monitor, Outcome, Progress, StopReason, Value};
use crate::triangulation::flips::flip_descent;
use crate::triangulation::flips::LocalSearch;
use build_solution::{
    build_solution, build_solution_into, AntSolution, AntState, BuildStats, Construction,
};
use candidates::ConstructionGraph;
pub use params::{AcoParams, CandidateSet, Criterion, Heuristic, LocalSearchScope};
use pheromone::{heuristic_values, update_trails, Pheromone};
use rand::SeedableRng;
use rand_pcg::Pcg64;
pub use start::Start;

/// k of the `local` candidate set (k nearest neighbours, plus Delaunay).
pub const LOCAL_K: usize = 10;

/// The per-instance precomputation, shared by every run on these points.
#[derive(Debug, Clone)]
pub struct AcoInstance {
    ps: PointSet,
    graph: ConstructionGraph,
    init: AntState,
    mode: CandidateSet,
    start: Start,
}

impl AcoInstance {
    /// Precompute the start edges and the construction graph.
    pub fn new(ps: PointSet, mode: CandidateSet, start: Start) -> MwtResult<Self> {
        let s0 = start.edges(&ps)?;
        let graph = match mode {
            CandidateSet::All => ConstructionGraph::all(&ps, s0)?,
            CandidateSet::Local => ConstructionGraph::local(&ps, LOCAL_K, s0)?,
            CandidateSet::Diamond => ConstructionGraph::diamond(&ps, s0)?,
        };
        let init = AntState::initial(&graph);
        Ok(AcoInstance {
            ps,
            graph,
            init,
            mode,
            start,
        })
    }

    pub fn points(&self) -> &PointSet {
        &self.ps
    }
    pub fn graph(&self) -> &ConstructionGraph {
        &self.graph
    }
    pub fn mode(&self) -> CandidateSet {
        self.mode
    }
    pub fn start(&self) -> Start {
        self.start
    }
    /// Bytes held by the precomputation.
    pub fn bytes(&self) -> usize {
        self.graph.bytes() + self.graph.len() * 2 + self.ps.len() * 28
    }

    fn construction(&self, criterion: Criterion) -> Construction<'_> {
        Construction {
            ps: &self.ps,
            graph: &self.graph,
            init: &self.init,
            criterion,
        }
    }

    /// Weight of an ant's solution, as `total_weight` computes it (edges in
    /// `Edge` order, compensated sum): the sorted `other` edges merged with
    /// the chosen candidates taken in rank order from a bitset (no sort).
    fn evaluate(&self, sol: &AntSolution, w: Weight) -> f64 {
        let g = &self.graph;
        let pts = self.ps.points();
        let mut ranks = vec![0u64; g.len().div_ceil(64)];
        for &c in &sol.chosen {
            let r = g.rank(c as usize);
            ranks[r / 64] |= 1 << (r % 64);
        }
        let mut acc = Neumaier::default();
        let mut o = sol.other.iter().peekable();
        for (wi, &word) in ranks.iter().enumerate() {
            let mut x = word;
            while x != 0 {
                let e = g.edges[g.by_rank(wi * 64 + x.trailing_zeros() as usize)];
                x &= x - 1;
                while let Some(&&f) = o.peek() {
                    if f < e {
                        acc.add(w.of(pts[f.a()], pts[f.b()]));
                        o.next();
                    } else {
                        break;
                    }
                }
                acc.add(w.of(pts[e.a()], pts[e.b()]));
            }
        }
        for f in o {
            acc.add(w.of(pts[f.a()], pts[f.b()]));
        }
        acc.sum()
    }

    /// Build one ant's solution with uniform trails (for benchmarks): the
    /// pure BuildSolution_k cost.
    pub fn build_one(&self, choice: &[f64], criterion: Criterion, rng: &mut Pcg64) -> Vec<Edge> {
        let mut st = self.init.clone();
        let mut stats = BuildStats::default();
        let sol = build_solution(
            self.construction(criterion),
            choice,
            &mut st,
            rng,
            &mut stats,
        );
        sol.edges(&self.graph)
    }

    /// Build and evaluate `reps` ants with uniform trails, as the run does
    /// (scratch state reused): the benchmark of BuildSolution_k + EvaluateSolution.
    pub fn construct_uniform(&self, reps: usize, criterion: Criterion, seed: u64) {
        let choice = vec![1.0; self.graph.len()];
        let mut rng = Pcg64::seed_from_u64(seed);
        let mut st = self.init.clone();
        let mut stats = BuildStats::default();
        for _ in 0..reps {
            let sol = build_solution(
                self.construction(criterion),
                &choice,
                &mut st,
                &mut rng,
                &mut stats,
            );
            std::hint::black_box(self.evaluate(&sol, Weight::Euclidean));
        }
    }

    /// One run of Algorithm 1 (its stop rules and progress reports are the
    /// [`Monitor`]'s, see [`crate::protocol`]).
    pub fn run(
        &self,
        params: &AcoParams,
        weight: Weight,
        seed: u64,
        progress: Progress<'_>,
    ) -> Outcome {
        params.debug_check();
        assert!(
            self.start.fits(weight),
            "start edges {:?} used under the {weight:?} weight",
            self.start
        );
        let mut monitor = Monitor::start(params.budget(), progress);
        let mut colony = Colony::new(self, params, weight, seed);
        let stop = loop {
            colony.construct_solutions();
            colony.daemon_actions();
            colony.update_statistics();
            colony.update_trails();
            if let Some(stop) = monitor.end_iteration(colony.evaluations, colony.best.weight, None)
            {
                break stop;
            }
        };
        colony.finish(monitor, stop)
    }
}

/// The state of one run: trails, ants, statistics.
struct Colony<'a> {
    inst: &'a AcoInstance,
    params: &'a AcoParams,
    weight: Weight,
    rng: Pcg64,
    ph: Pheromone,
    tau0: f64,
    ants: Vec<AntSolution>,
    scratch: AntState,
    stats: BuildStats,
    best: AntSolution,
    iteration_best_trace: Vec<f64>,
    evaluations: u64,
}

impl<'a> Colony<'a> {
    /// Initialize: trails at tau0 (default K*Q / W(Delaunay)), the RNG seeded once.
    fn new(inst: &'a AcoInstance, params: &'a AcoParams, weight: Weight, seed: u64) -> Self {
        let g = &inst.graph;
        let pts = inst.ps.points();
        let tau0 = params.tau0.unwrap_or_else(|| {
            let wd = total_weight(pts, &g.delaunay, weight);
            params.ants as f64 * params.q / wd
        });
        let eta = heuristic_values(pts, &g.edges, params.heuristic, weight);
        Colony {
            inst,
            params,
            weight,
            rng: Pcg64::seed_from_u64(seed),
            ph: Pheromone::new(&eta, tau0, params.alpha, params.beta),
            tau0,
            ants: vec![AntSolution::default(); params.ants],
            scratch: inst.init.clone(),
            stats: BuildStats::default(),
            best: AntSolution {
                weight: f64::INFINITY,
                ..AntSolution::default()
            },
            iteration_best_trace: Vec::with_capacity(params.cycles),
            evaluations: 0,
        }
    }

    /// K ants run BuildSolution_k and are evaluated.
    fn construct_solutions(&mut self) {
        let inst = self.inst;
        for ant in self.ants.iter_mut() {
            build_solution_into(
                inst.construction(self.params.criterion),
                &self.ph.choice,
                &mut self.scratch,
                &mut self.rng,
                &mut self.stats,
                ant,
            );
            ant.weight = inst.evaluate(ant, self.weight);
            self.evaluations += 1;
        }
    }

    /// The optional daemon action (§III): flip descent on every ant or on the
    /// iteration best; the improved solution replaces the ant's and deposits.
    fn daemon_actions(&mut self) {
        if self.params.local_search == LocalSearch::None {
            return;
        }
        let targets: Vec<usize> = match self.params.local_search_scope {
            LocalSearchScope::EveryAnt => (0..self.ants.len()).collect(),
            LocalSearchScope::IterationBest => vec![self.iteration_best()],
        };
        let g = &self.inst.graph;
        for k in targets {
            let edges = self.ants[k].edges(g);
            let better = flip_descent(&self.inst.ps, &edges, self.weight);
            let (mut chosen, mut other) = (Vec::new(), Vec::new());
            for &e in &better {
                match g.candidate_id(e) {
                    Some(c) => chosen.push(c),
                    None => other.push(e),
                }
            }
            let weight = total_weight(self.inst.ps.points(), &better, self.weight);
            self.ants[k] = AntSolution {
                chosen,
                other,
                weight,
            };
        }
    }

    /// Index of the lightest ant of this cycle (ties: the first).
    fn iteration_best(&self) -> usize {
        let mut ib = 0;
        for k in 1..self.ants.len() {
            if self.ants[k].weight < self.ants[ib].weight {
                ib = k;
            }
        }
        ib
    }

    /// EvaluateSolution's iteration best and SaveBestSolutionSoFar. Ties go
    /// to the earlier ant; the best so far changes only on a strict
    /// improvement.
    fn update_statistics(&mut self) {
        let ib = self.iteration_best();
        let ibw = self.ants[ib].weight;
        if ibw < self.best.weight {
            self.best = self.ants[ib].clone();
        }
        self.iteration_best_trace.push(ibw);
    }

    /// UpdateTrails, equation 2, with the elitist extra deposit if enabled.
    fn update_trails(&mut self) {
        let p = self.params;
        let deposits: Vec<(&[u32], f64)> = self
            .ants
            .iter()
            .map(|a| (a.chosen.as_slice(), a.weight))
            .collect();
        let elite = p.elitist.then_some((
            self.best.chosen.as_slice(),
            self.best.weight,
            p.elitist_weight,
        ));
        update_trails(&mut self.ph, p.rho, p.q, &deposits, elite);
    }

    /// ReturnBestSolution.
    fn finish(self, monitor: Monitor, stop: StopReason) -> Outcome {
        let edges = self.best.edges(&self.inst.graph);
        debug_assert_eq!(
            total_weight(self.inst.ps.points(), &edges, self.weight).to_bits(),
            self.best.weight.to_bits()
        );
        let info = vec![
            ("tau0", Value::F64(self.tau0)),
            (
                "best_iteration",
                Value::U64(monitor.best_iteration() as u64),
            ),
            ("completions", Value::U64(self.stats.completions)),
            (
                "select_point_calls",
                Value::U64(self.stats.select_point_calls),
            ),
        ];
        let extras = vec![("iteration_best", Column::F64(self.iteration_best_trace))];
        monitor.finish(
            edges,
            self.best.weight,
            self.evaluations,
            stop,
            extras,
            info,
        )
    }
}

#[cfg(test)]
mod tests;
