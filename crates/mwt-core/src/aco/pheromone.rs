//! Pheromone trails and the "choice info" tau^alpha * eta^beta of equation 1
//! (Dorzán et al., §III), kept per candidate edge, and UpdateTrails
//! (equation 2).
//!
//! eta is normalised: eta_ij = d_min / d_ij (or w_min / w_ij). Equation 1 is
//! a ratio, so a constant factor on eta changes no probability, and the
//! normalised eta^beta stays <= 1 (no overflow for large coordinates).

use super::params::Heuristic;
use crate::geometry::points::{Edge, Point};
use crate::geometry::weight::Weight;

/// Trails and choice info over the candidate edges.
#[derive(Debug, Clone)]
pub struct Pheromone {
    /// tau per candidate.
    pub tau: Vec<f64>,
    /// tau^alpha * eta^beta per candidate, refreshed by [`Self::compute_choice_info`].
    pub choice: Vec<f64>,
    eta_beta: Vec<f64>,
    alpha: f64,
}

/// eta per candidate edge, normalised so that the largest is 1.
pub fn heuristic_values(pts: &[Point], edges: &[Edge], h: Heuristic, w: Weight) -> Vec<f64> {
    let len = |e: &Edge| match h {
        Heuristic::InverseDistance => pts[e.a()].dist(pts[e.b()]),
        Heuristic::InverseWeight => w.of(pts[e.a()], pts[e.b()]),
    };
    let lens: Vec<f64> = edges.iter().map(len).collect();
    let min = lens.iter().copied().fold(f64::INFINITY, f64::min);
    lens.iter().map(|&l| min / l).collect()
}

impl Pheromone {
    /// Every trail at `tau0`; `eta` from [`heuristic_values`].
    pub fn new(eta: &[f64], tau0: f64, alpha: f64, beta: f64) -> Self {
        let eta_beta: Vec<f64> = eta
            .iter()
            .map(|&e| if beta == 0.0 { 1.0 } else { e.powf(beta) })
            .collect();
        let mut p = Pheromone {
            tau: vec![tau0; eta.len()],
            choice: vec![0.0; eta.len()],
            eta_beta,
            alpha,
        };
        p.compute_choice_info();
        p
    }

    /// choice = tau^alpha * eta^beta (once per cycle, as ACOTSP does).
    pub fn compute_choice_info(&mut self) {
        let a = self.alpha;
        let it = self
            .choice
            .iter_mut()
            .zip(self.tau.iter().zip(&self.eta_beta));
        if a == 1.0 {
            it.for_each(|(c, (&t, &eb))| *c = t * eb);
        } else if a == 0.0 {
            it.for_each(|(c, (_, &eb))| *c = eb);
        } else {
            it.for_each(|(c, (&t, &eb))| *c = t.powf(a) * eb);
        }
    }

    /// Evaporation, the (1 - rho) * tau term of equation 2.
    pub fn evaporate(&mut self, rho: f64) {
        let keep = 1.0 - rho;
        self.tau.iter_mut().for_each(|t| *t *= keep);
    }

    /// Add `amount` to the trail of every listed candidate (Delta^k tau_ij).
    pub fn deposit(&mut self, candidates: &[u32], amount: f64) {
        for &c in candidates {
            self.tau[c as usize] += amount;
        }
    }
}

/// UpdateTrails (equation 2): tau <- (1 - rho) tau + sum_k Q/L_k over the
/// ants that used the edge, plus e*Q/L_best on the best-so-far solution's
/// edges when `elitist` is given as `(best candidates, L_best, e)`.
pub fn update_trails(
    ph: &mut Pheromone,
    rho: f64,
    q: f64,
    ants: &[(&[u32], f64)],
    elitist: Option<(&[u32], f64, f64)>,
) {
    ph.evaporate(rho);
    for &(cands, len) in ants {
        ph.deposit(cands, q / len);
    }
    if let Some((cands, len, e)) = elitist {
        ph.deposit(cands, e * q / len);
    }
    ph.compute_choice_info();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rho_one_forgets_history() {
        // Two different trail histories, the same ants in the last cycle:
        // with rho = 1 the trails afterwards are identical.
        let eta = vec![1.0, 0.5, 0.25, 0.2];
        let mut a = Pheromone::new(&eta, 0.1, 1.0, 2.0);
        let mut b = Pheromone::new(&eta, 7.0, 1.0, 2.0);
        update_trails(&mut a, 0.3, 1.0, &[(&[0, 1], 10.0)], None);
        update_trails(
            &mut b,
            0.3,
            1.0,
            &[(&[2, 3], 4.0), (&[1], 2.0)],
            Some((&[3], 4.0, 1.0)),
        );
        assert_ne!(a.tau, b.tau);
        let last: [(&[u32], f64); 2] = [(&[0, 2], 5.0), (&[2, 3], 8.0)];
        update_trails(&mut a, 1.0, 1.0, &last, None);
        update_trails(&mut b, 1.0, 1.0, &last, None);
        assert_eq!(a.tau, b.tau);
        assert_eq!(a.choice, b.choice);
        assert_eq!(a.tau, vec![0.2, 0.0, 0.2 + 0.125, 0.125]);
    }

    #[test]
    fn evaporation_and_elitist_deposit() {
        let eta = vec![1.0, 1.0];
        let mut p = Pheromone::new(&eta, 1.0, 1.0, 1.0);
        update_trails(&mut p, 0.5, 2.0, &[(&[0], 4.0)], Some((&[1], 4.0, 3.0)));
        assert_eq!(p.tau, vec![0.5 + 0.5, 0.5 + 1.5]);
        assert_eq!(p.choice, p.tau);
    }
}
