//! BuildSolution_k, Algorithm 2 of Dorzán et al. (§IV).
//!
//! S_k starts as the RNG edges; from a random initial point i the ant adds an
//! edge (i, j) with j drawn from the feasible set F(i) by equation 1 and moves
//! to j; when F(i) is empty SelectPoint picks the next point. It stops when
//! S_k has 3n - 3 - h edges.
//!
//! Feasibility is kept exactly and incrementally (the paper's
//! UpdateFeasiblePoints): a candidate is *alive* while it is not in S_k and
//! conflicts with no edge of S_k; adding an edge kills it and every alive
//! candidate in its conflict list. F(i) is the alive candidates at i, so the
//! paper's IntersectSolution test always passes and is not needed.

use super::candidates::ConstructionGraph;
use super::completion::complete_with_cdt;
use super::params::Criterion;
use super::select_point::select_point;
use crate::geometry::points::{Edge, PointSet};
use rand::Rng;
use rand_pcg::Pcg64;

/// One ant's triangulation.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AntSolution {
    /// Candidate ids in the solution, in no particular order (the edges carrying pheromone).
    pub chosen: Vec<u32>,
    /// The solution's other edges (start edges, completion edges), sorted.
    pub other: Vec<Edge>,
    /// Total weight, computed as `weight::total_weight` does (bitwise equal).
    pub weight: f64,
}

impl AntSolution {
    /// All edges, sorted.
    pub fn edges(&self, g: &ConstructionGraph) -> Vec<Edge> {
        let mut v: Vec<Edge> = self.other.clone();
        v.extend(self.chosen.iter().map(|&c| g.edges[c as usize]));
        v.sort_unstable();
        v
    }
}

/// The feasibility state of one ant under construction: an alive bit per
/// candidate, |F(p)| per point, and the points with a non-empty F.
///
/// Each point also keeps its candidate list, compacted lazily: a scan of
/// F(i) drops the entries found dead, so later scans see only the alive ones
/// plus those killed since.
#[derive(Debug, Clone)]
pub struct AntState {
    /// Bit c set while candidate c is alive.
    alive: Vec<u64>,
    /// Per point: start of its list in `inc` (fixed).
    off: Vec<u32>,
    /// Per point: length of its list (alive entries plus not yet dropped dead ones).
    len: Vec<u32>,
    /// Candidate ids per point.
    inc: Vec<u32>,
    /// Per point: number of alive candidates, |F(p)|.
    count: Vec<u32>,
    /// Points with a non-empty F, and each point's position there.
    active: Vec<u32>,
    pos: Vec<u32>,
    chosen: Vec<u32>,
}

impl AntState {
    /// The state right after S_k <- RNG: every candidate alive.
    pub fn initial(g: &ConstructionGraph) -> Self {
        let n = g.n();
        let count: Vec<u32> = (0..n).map(|p| g.incident(p).len() as u32).collect();
        let mut active = Vec::new();
        let mut pos = vec![u32::MAX; n];
        for p in 0..n {
            if count[p] > 0 {
                pos[p] = active.len() as u32;
                active.push(p as u32);
            }
        }
        let mut off = Vec::with_capacity(n + 1);
        let mut inc = Vec::new();
        for p in 0..n {
            off.push(inc.len() as u32);
            inc.extend(g.incident(p).iter().map(|&(c, _)| c));
        }
        off.push(inc.len() as u32);
        let len = count.clone();
        let mut alive = vec![u64::MAX; g.len().div_ceil(64)];
        if !g.len().is_multiple_of(64) {
            *alive.last_mut().expect("non-empty") = (1u64 << (g.len() % 64)) - 1;
        }
        AntState {
            alive,
            off,
            len,
            inc,
            count,
            active,
            pos,
            chosen: Vec::new(),
        }
    }

    /// Reset to `init` without reallocating.
    pub fn reset_from(&mut self, init: &AntState) {
        self.alive.clone_from(&init.alive);
        self.len.clone_from(&init.len);
        self.inc.clone_from(&init.inc);
        self.count.clone_from(&init.count);
        self.active.clone_from(&init.active);
        self.pos.clone_from(&init.pos);
        self.chosen.clear();
    }

    /// |F(p)|.
    #[inline]
    pub fn feasible_count(&self, p: u32) -> u32 {
        self.count[p as usize]
    }
    /// Points with a non-empty feasible set.
    #[inline]
    pub fn active_points(&self) -> &[u32] {
        &self.active
    }

    /// One feasible point fewer at p.
    #[inline]
    fn drop_feasible(&mut self, p: usize) {
        self.count[p] -= 1;
        if self.count[p] == 0 {
            let i = self.pos[p] as usize;
            let tail = *self.active.last().expect("active");
            self.active.swap_remove(i);
            if tail as usize != p {
                self.pos[tail as usize] = i as u32;
            }
            self.pos[p] = u32::MAX;
        }
    }

    /// Account for candidate c, whose alive bit was just cleared.
    #[inline]
    fn on_killed(&mut self, g: &ConstructionGraph, c: usize) {
        let e = g.edges[c];
        self.drop_feasible(e.a());
        self.drop_feasible(e.b());
    }

    #[inline]
    fn kill(&mut self, g: &ConstructionGraph, c: usize) {
        let (w, bit) = (c / 64, 1u64 << (c % 64));
        if self.alive[w] & bit != 0 {
            self.alive[w] &= !bit;
            self.on_killed(g, c);
        }
    }

    /// S_k <- S_k ∪ {c}, then UpdateFeasiblePoints: kill c and every alive
    /// candidate conflicting with it (word-wise on dense conflict rows).
    fn add(&mut self, g: &ConstructionGraph, c: usize) {
        self.chosen.push(c as u32);
        self.kill(g, c);
        if let Some((lo, row)) = g.conflict_row(c) {
            for (w, &r) in (lo..).zip(row) {
                let mut k = r & self.alive[w];
                if k != 0 {
                    self.alive[w] &= !k;
                    while k != 0 {
                        let f = w * 64 + k.trailing_zeros() as usize;
                        k &= k - 1;
                        self.on_killed(g, f);
                    }
                }
            }
        } else {
            for &f in g.conflicts(c) {
                self.kill(g, f as usize);
            }
        }
    }
}

/// SelectPointProb(F_i), equation 1: j in F(i) with probability proportional
/// to choice[(i, j)] = tau^alpha eta^beta. Returns the candidate id. If every
/// weight is 0 (trails fully evaporated, or eta^beta underflowed) the choice
/// is uniform over F(i).
fn select_point_prob(st: &mut AntState, choice: &[f64], i: usize, rng: &mut Pcg64) -> usize {
    // F(i): compact p's list to its alive entries, summing their weights.
    let o = st.off[i] as usize;
    let list = &mut st.inc[o..o + st.len[i] as usize];
    let alive = &st.alive;
    let mut kept = 0;
    let mut sum = 0.0;
    // Branch-free: always write, advance only past alive entries.
    for r in 0..list.len() {
        let c = list[r];
        let bit = (alive[c as usize / 64] >> (c % 64)) & 1;
        list[kept] = c;
        kept += bit as usize;
        sum += choice[c as usize] * bit as f64;
    }
    st.len[i] = kept as u32;
    debug_assert_eq!(kept as u32, st.count[i]);
    let f = &list[..kept];
    if sum > 0.0 && sum.is_finite() {
        let r = rng.random::<f64>() * sum;
        let mut acc = 0.0;
        for &c in f {
            acc += choice[c as usize];
            if acc > r {
                return c as usize;
            }
        }
        // rounding put r on the total: the last candidate with a positive weight
        return *f
            .iter()
            .rev()
            .find(|&&c| choice[c as usize] > 0.0)
            .expect("sum > 0") as usize;
    }
    f[rng.random_range(0..f.len())] as usize
}

/// Counters of one construction.
#[derive(Debug, Clone, Copy, Default)]
pub struct BuildStats {
    /// Calls of SelectPoint (F(i) empty).
    pub select_point_calls: u64,
    /// 1 if the candidates ran out before 3n-3-h edges and the CDT completed S_k.
    pub completions: u64,
}

/// What BuildSolution_k reads: the instance and the start state.
#[derive(Clone, Copy)]
pub struct Construction<'a> {
    pub ps: &'a PointSet,
    pub graph: &'a ConstructionGraph,
    /// The state after S_k <- RNG.
    pub init: &'a AntState,
    pub criterion: Criterion,
}

/// BuildSolution_k (Algorithm 2) with choice info `choice`; `state` is scratch.
pub fn build_solution(
    cx: Construction<'_>,
    choice: &[f64],
    state: &mut AntState,
    rng: &mut Pcg64,
    stats: &mut BuildStats,
) -> AntSolution {
    let mut out = AntSolution::default();
    build_solution_into(cx, choice, state, rng, stats, &mut out);
    out
}

/// [`build_solution`] writing into `out`, reusing its buffers.
pub fn build_solution_into(
    cx: Construction<'_>,
    choice: &[f64],
    state: &mut AntState,
    rng: &mut Pcg64,
    stats: &mut BuildStats,
    out: &mut AntSolution,
) {
    let Construction {
        ps,
        graph: g,
        init,
        criterion,
    } = cx;
    state.reset_from(init);
    let need = g.target - g.start.len();
    // SelectInitialPoint(S): uniform over all points.
    let mut i = rng.random_range(0..g.n());
    while state.chosen.len() < need {
        if state.count[i] == 0 {
            stats.select_point_calls += 1;
            match select_point(state, criterion, rng) {
                Some(p) => i = p,
                None => break,
            }
        }
        let c = select_point_prob(state, choice, i, rng);
        state.add(g, c);
        let e = g.edges[c];
        i = if e.a() == i { e.b() } else { e.a() };
    }
    let AntSolution {
        chosen,
        other,
        weight,
    } = out;
    chosen.clone_from(&state.chosen);
    other.clone_from(&g.start);
    *weight = 0.0;
    if chosen.len() < need {
        // Only with restricted candidates: finish with a constrained Delaunay.
        stats.completions += 1;
        let mut have: Vec<Edge> = other.clone();
        have.extend(chosen.iter().map(|&c| g.edges[c as usize]));
        for e in complete_with_cdt(ps, &have) {
            match g.candidate_id(e) {
                Some(c) => chosen.push(c),
                None => other.push(e),
            }
        }
        other.sort_unstable();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::predicates::segments_conflict;
    use rand::SeedableRng;

    pub(crate) fn assert_triangulation(ps: &PointSet, edges: &[Edge]) {
        let pts = ps.points();
        assert_eq!(
            edges.len(),
            crate::geometry::hull::triangulation_edge_count(ps)
        );
        let mut s = edges.to_vec();
        s.sort_unstable();
        s.dedup();
        assert_eq!(s.len(), edges.len(), "duplicate edges");
        for (k, e) in edges.iter().enumerate() {
            for r in 0..ps.len() {
                assert!(!crate::geometry::predicates::point_in_segment_interior(
                    pts[e.a()],
                    pts[e.b()],
                    pts[r]
                ));
            }
            for f in &edges[k + 1..] {
                assert!(
                    !segments_conflict(
                        (e.a(), pts[e.a()]),
                        (e.b(), pts[e.b()]),
                        (f.a(), pts[f.a()]),
                        (f.b(), pts[f.b()])
                    ),
                    "{e:?} conflicts {f:?}"
                );
            }
        }
    }

    #[test]
    fn ants_build_triangulations_all_criteria() {
        let mut rng = Pcg64::seed_from_u64(11);
        let mut v: Vec<crate::Point> = (0..40)
            .map(|_| crate::Point::new(rng.random::<f64>() * 1000.0, rng.random::<f64>() * 1000.0))
            .collect();
        // plus collinear points on a row
        v.extend((0..6).map(|k| crate::Point::new(100.0 + 50.0 * k as f64, 1200.0)));
        let ps = PointSet::new(v).unwrap();
        let s0 = crate::aco::rng_graph::relative_neighbourhood_graph(&ps).unwrap();
        for g in [
            ConstructionGraph::all(&ps, s0.clone()).unwrap(),
            ConstructionGraph::local(&ps, 6, s0.clone()).unwrap(),
        ] {
            let choice = vec![1.0; g.len()];
            let init = AntState::initial(&g);
            let mut st = init.clone();
            let mut stats = BuildStats::default();
            for crit in [
                Criterion::Random,
                Criterion::MostFeasible,
                Criterion::FewestFeasible,
            ] {
                for _ in 0..5 {
                    let cx = Construction {
                        ps: &ps,
                        graph: &g,
                        init: &init,
                        criterion: crit,
                    };
                    let sol = build_solution(cx, &choice, &mut st, &mut rng, &mut stats);
                    assert_triangulation(&ps, &sol.edges(&g));
                }
            }
            if g.exact {
                assert_eq!(stats.completions, 0);
            }
        }
    }
}
