//! Exact minimum weight triangulation with a certificate, following the
//! practical pipeline of Haas (SoCG 2018) and Keldenich et al. (2025):
//!
//! 1. candidate edges ([`candidates`]: diamond test or all pairs),
//! 2. empty triangles on them ([`empty_triangles`]),
//! 3. the LMT-skeleton ([`lmt_skeleton`]),
//! 4. the faces it leaves ([`faces`]),
//! 5. DP on simple faces ([`polygon_dp`]), branch and bound on faces with
//!    holes or isolated points ([`holes`]),
//! 6. the certificate ([`certificate`]).
//!
//! Decisions between alternatives use double-double sums ([`precise`]).

pub mod angle;
pub mod candidates;
pub mod certificate;
pub mod diamond;
pub mod empty_triangles;
pub mod faces;
pub mod graph;
pub mod holes;
pub mod kd_tree;
pub mod lmt_skeleton;
pub mod polygon_dp;
pub mod precise;

use crate::error::{MwtError, MwtResult};
use crate::geometry::hull;
use crate::geometry::points::{Edge, PointSet};
use crate::geometry::weight::{total_weight, Weight};
use crate::index::range_grid::RangeGrid;
use candidates::{candidate_edges_in_tree, CandidateMode};
pub use certificate::Certificate;
use kd_tree::KdTree;
use precise::{weight_dd, Dd};
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Options of the exact solver.
#[derive(Debug, Clone, Copy)]
pub struct ExactOptions {
    /// Seconds for the branch and bound on non-simple faces; `None` = no limit.
    pub time_limit: Option<f64>,
    pub candidates: CandidateMode,
    /// Worker threads; 0 = every core in the affinity mask. The result does
    /// not depend on it.
    pub threads: usize,
}

impl Default for ExactOptions {
    fn default() -> Self {
        ExactOptions {
            time_limit: None,
            candidates: CandidateMode::Auto,
            threads: 0,
        }
    }
}

/// An exact solve: the triangulation (sorted edges), its weight and the certificate.
#[derive(Debug, Clone)]
pub struct ExactSolution {
    pub edges: Vec<Edge>,
    pub weight: f64,
    pub certificate: Certificate,
    /// The LMT-skeleton's certain edges (in every MWT).
    pub skeleton: Vec<Edge>,
}

/// Solve the MWT of `ps` under weight `w`, on `opt.threads` worker threads.
pub fn solve_exact(ps: &PointSet, w: Weight, opt: &ExactOptions) -> MwtResult<ExactSolution> {
    let threads = if opt.threads == 0 {
        std::thread::available_parallelism().map_or(1, |t| t.get())
    } else {
        opt.threads
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| MwtError::Invalid(format!("cannot start {threads} worker threads: {e}")))?;
    pool.install(|| solve_on_pool(ps, w, opt))
}

fn solve_on_pool(ps: &PointSet, w: Weight, opt: &ExactOptions) -> MwtResult<ExactSolution> {
    if let Some(t) = opt.time_limit {
        if !(t.is_finite() && t >= 0.0) {
            return Err(MwtError::param(
                "time_limit",
                format!("must be a finite number of seconds >= 0, got {t}"),
            ));
        }
    }
    let t0 = Instant::now();
    let deadline = opt.time_limit.map(|t| t0 + Duration::from_secs_f64(t));
    let pts = ps.points();
    let n = pts.len();
    let mut cert = Certificate::default();

    // Phases 1-3 run on the points in the 2-d tree's spatial order (memory
    // locality); their results are sets (candidates, empty triangles) or the
    // unique fixed point of the elimination (LMT), so they do not depend on
    // the numbering. The faces are solved in the input numbering, as before.
    let mut ts = Instant::now();
    let tree = KdTree::new(pts);
    stage("tree", &mut ts);
    let order = &tree.order;
    let mut rank = vec![0u32; n];
    for (k, &i) in order.iter().enumerate() {
        rank[i as usize] = k as u32;
    }
    let hull = {
        let mut idx: Vec<usize> = (0..n).collect();
        idx.par_sort_unstable_by(|&i, &j| hull::lex_cmp(pts[i], pts[j]));
        hull::hull_of_sorted(pts, &idx)
    };
    let hull_t: Vec<usize> = hull.iter().map(|&i| rank[i] as usize).collect();
    drop(rank);
    stage("hull", &mut ts);
    let spts = &tree.pts;
    let cand = candidate_edges_in_tree(&tree, &hull_t, w, opt.candidates)?;
    cert.candidate_edges = cand.len();
    let t1 = Instant::now();
    ts = t1;
    let grid = RangeGrid::new(spts, 1.0);
    stage("grid", &mut ts);
    let mut g = graph::CandidateGraph::new(n, cand);
    stage("graph", &mut ts);
    let scanned = empty_triangles::EmptyTriangles::scan(&tree, &g, &grid);
    stage("triangle scan", &mut ts);
    let mut fixed = vec![false; g.edges.len()];
    for i in 0..hull_t.len() {
        let (a, b) = (hull_t[i], hull_t[(i + 1) % hull_t.len()]);
        let id = g.edge_id(a, b).ok_or_else(|| {
            MwtError::Invalid(format!(
                "hull edge ({}, {}) is not a candidate",
                order[a], order[b]
            ))
        })?;
        fixed[id as usize] = true;
    }
    // The rest needs the edge list only (memory peak): the rows go before
    // the triangles are indexed.
    g.release_rows();
    let tris = scanned.index();
    cert.empty_triangles = tris.len();
    let t2 = Instant::now();
    stage("triangle index", &mut ts);

    let sk = lmt_skeleton::lmt_skeleton(spts, &g, tris, &fixed, &grid);
    cert.lmt_checks = sk.checks;
    stage("lmt", &mut ts);
    // The skeleton in the tree numbering (sorted: g.edges is), for the
    // faces, and in the input numbering, for the result.
    let optional_t: Vec<Edge> = g
        .edges
        .par_iter()
        .enumerate()
        .filter(|&(e, _)| sk.alive[e] && !sk.certain[e])
        .map(|(_, &e)| e)
        .collect();
    let certain_t: Vec<Edge> = g
        .edges
        .par_iter()
        .enumerate()
        .filter(|&(e, _)| sk.certain[e])
        .map(|(_, &e)| e)
        .collect();
    let mut certain: Vec<Edge> = certain_t
        .par_iter()
        .map(|e| Edge::new(order[e.a()], order[e.b()]))
        .collect();
    certain.par_sort_unstable();
    cert.alive_edges = certain.len() + optional_t.len();
    cert.skeleton_edges = certain.len();
    drop((g, grid, sk));
    // The faces and the certificate check run in the tree order too (locality).
    let KdTree {
        pts: spts, order, ..
    } = tree;
    let t3 = Instant::now();
    stage("skeleton lists", &mut ts);

    let sf = faces::skeleton_faces(&spts, &certain_t, &optional_t, &hull_t, &order)
        .map_err(MwtError::Invalid)?;
    drop(optional_t);
    let mut optimal = true;
    if sf.triangles > 0 {
        cert.largest_face = 3;
        cert.triangle_faces = sf.triangles;
    }
    // The faces are independent: solved in parallel in the spatial order;
    // the statistics, the lower-bound terms and the first error are taken
    // in the canonical order (as in the input numbering, sequentially).
    let solved: Vec<MwtResult<FaceResult>> = sf
        .faces
        .par_iter()
        .with_min_len(64)
        .map(|f| solve_face(&spts, &order, f, w, deadline))
        .collect();
    let mut face_lower: Vec<Dd> = Vec::new();
    for &k in &sf.canonical {
        let f = &sf.faces[k as usize];
        match &solved[k as usize] {
            Err(_) => {
                let mut solved = solved;
                return Err(solved.swap_remove(k as usize).err().expect("an error"));
            }
            Ok(FaceResult::Triangle) => {
                cert.largest_face = cert.largest_face.max(3);
                cert.triangle_faces += 1;
            }
            Ok(FaceResult::Simple(dw, _)) => {
                cert.largest_face = cert.largest_face.max(f.cycles[0].len());
                cert.simple_faces += 1;
                face_lower.push(*dw);
            }
            Ok(FaceResult::Holes(sol)) => {
                cert.nonsimple_faces += 1;
                let size: usize = f.cycles.iter().map(Vec::len).sum::<usize>() + f.isolated.len();
                cert.largest_face = cert.largest_face.max(size);
                cert.nonsimple_details.push((
                    f.cycles.len() + f.isolated.len(),
                    f.optional.len(),
                    sol.leaves,
                    sol.pruned,
                    sol.optimal,
                ));
                optimal &= sol.optimal;
                face_lower.push(sol.lower_bound);
            }
        }
    }
    // The triangulation in the tree numbering: the skeleton (sorted), then
    // the faces' edges in the spatial order (locality for the check).
    let mut tedges = certain_t;
    for res in solved {
        match res {
            Ok(FaceResult::Simple(_, diags)) => tedges.extend(diags),
            Ok(FaceResult::Holes(sol)) => tedges.extend(sol.edges),
            _ => {}
        }
    }
    drop(sf);
    let t4 = Instant::now();
    stage("faces", &mut ts);
    let expected = 3 * n - 3 - hull.len();
    // A set property, checked in the tree numbering (no two edges crossing
    // is independent of the numbering); messages name input indices. The
    // result is these edges renumbered, so the check is a check of it.
    let grid = RangeGrid::new(&spts, 1.0);
    certificate::check_triangulation(&spts, &tedges, expected, &grid)
        .map_err(|k| certificate_error(k, &tedges, &order, expected))?;
    let mut edges: Vec<Edge> = tedges
        .par_iter()
        .map(|e| Edge::new(order[e.a()], order[e.b()]))
        .collect();
    stage("check", &mut ts);
    edges.par_sort_unstable();
    drop((tedges, grid, spts, order));
    let weight = total_weight(pts, &edges, w);
    // The lower bound (needed only when a face was not solved to the end):
    // the skeleton, then the faces, summed in the input order.
    let lb = if optimal {
        weight
    } else {
        let skeleton =
            precise::sum_dd(certain.iter().map(|e| weight_dd(w, pts[e.a()], pts[e.b()])));
        face_lower
            .iter()
            .fold(skeleton, |acc, &x| acc.add(x))
            .to_f64()
            .min(weight)
    };
    stage("renumber", &mut ts);
    cert.optimal = optimal;
    cert.weight = weight;
    cert.lower_bound = if optimal { weight } else { lb };
    cert.gap = if weight > 0.0 {
        (weight - cert.lower_bound) / weight
    } else {
        0.0
    };
    let secs = |a: Instant, b: Instant| (b - a).as_secs_f64();
    cert.seconds = [secs(t0, t1), secs(t1, t2), secs(t2, t3), secs(t3, t4)];
    Ok(ExactSolution {
        edges,
        weight,
        certificate: cert,
        skeleton: certain,
    })
}

/// The message of a failed certificate check ([`certificate::CheckError`]),
/// with input indices (`order` maps tree indices back).
fn certificate_error(
    err: certificate::CheckError,
    tedges: &[Edge],
    order: &[u32],
    expected: usize,
) -> MwtError {
    MwtError::Invalid(match err {
        certificate::CheckError::Count(got) => {
            format!("exact solver produced {got} edges, a triangulation has {expected}")
        }
        certificate::CheckError::Crossing(k) => format!(
            "exact solver produced crossing edges, e.g. ({}, {})",
            order[tedges[k].a()],
            order[tedges[k].b()]
        ),
    })
}

/// The solution of one skeleton face.
enum FaceResult {
    /// Already a triangle: nothing to add.
    Triangle,
    /// A simple face: the DP's weight and diagonals.
    Simple(Dd, Vec<Edge>),
    /// A face with holes or isolated points: the branch and bound's answer.
    Holes(holes::FaceSolution),
}

/// Solve face `f` (in the numbering of `pts`; `input[v]` is the input index
/// of point v, for the tie rules); the edges returned are in the numbering
/// of `pts`.
fn solve_face(
    pts: &[crate::geometry::points::Point],
    input: &[u32],
    f: &faces::Face,
    w: Weight,
    deadline: Option<Instant>,
) -> MwtResult<FaceResult> {
    if f.is_simple() {
        let walk = &f.cycles[0];
        if walk.len() == 3 {
            return Ok(FaceResult::Triangle);
        }
        let (dw, diags) =
            polygon_dp::triangulate_walk(pts, walk, &f.optional, w).ok_or_else(|| {
                MwtError::Invalid(format!(
                    "no triangulation of a simple face with {} corners from its {} possible edges",
                    walk.len(),
                    f.optional.len()
                ))
            })?;
        Ok(FaceResult::Simple(dw, diags))
    } else {
        let sol = holes::solve_face_with_holes(pts, input, f, w, deadline).ok_or_else(|| {
            MwtError::Invalid(format!(
                "no triangulation of a face with {} boundary components from its {} possible edges",
                f.cycles.len() + f.isolated.len(),
                f.optional.len()
            ))
        })?;
        Ok(FaceResult::Holes(sol))
    }
}

/// Prints `name` and the seconds since `*t` to stderr when the environment
/// variable `MWT_STAGES` is set (profiling aid), and restarts `*t`.
pub(crate) fn stage(name: &str, t: &mut Instant) {
    if std::env::var_os("MWT_STAGES").is_some() {
        eprintln!("stage {name} {:.4}", t.elapsed().as_secs_f64());
    }
    *t = Instant::now();
}
