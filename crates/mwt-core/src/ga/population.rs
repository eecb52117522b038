//! The population of one generation (PopuSize strings, §2.6).
//!
//! Offspring are bred in pairs (Algorithm 2 repeats PopuSize/2 times), so an
//! odd PopuSize needs one slot more than it has strings: the spare slot is
//! written by breeding and never seen outside ([`Population::members`]).

use super::encoding::Individual;
use super::selection::{best_index, worst_index};

/// PopuSize strings, their weights, and the spare slot of an odd PopuSize.
#[derive(Debug, Clone)]
pub struct Population {
    /// `size` members, then the spare slot when `size` is odd.
    slots: Vec<Individual>,
    size: usize,
    /// The members' weights (what the selection and the adaptive
    /// probabilities read).
    weights: Vec<f64>,
}

impl Population {
    /// The population of these strings (the spare slot, when needed, starts
    /// as a copy of the first).
    pub fn new(mut members: Vec<Individual>) -> Self {
        let size = members.len();
        assert!(size >= 2, "a population has at least two strings");
        if size % 2 == 1 {
            members.push(members[0].clone());
        }
        let weights = members[..size].iter().map(|i| i.weight).collect();
        Population {
            slots: members,
            size,
            weights,
        }
    }

    /// The PopuSize strings.
    #[inline]
    pub fn members(&self) -> &[Individual] {
        &self.slots[..self.size]
    }

    /// Their weights, in the same order.
    #[inline]
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The lowest and the highest weight (the span of the adaptive
    /// probabilities, §2.4.1).
    #[inline]
    pub fn span(&self) -> (f64, f64) {
        (
            self.weights[best_index(&self.weights)],
            self.weights[worst_index(&self.weights)],
        )
    }

    /// Index of the lowest exact (fixed-point) weight, first on ties.
    #[inline]
    pub fn fittest(&self) -> usize {
        let members = self.members();
        let mut b = 0;
        for (i, ind) in members.iter().enumerate() {
            if ind.fixed < members[b].fixed {
                b = i;
            }
        }
        b
    }

    /// The slots in pairs, for the offspring of one generation (the spare
    /// slot included); call [`Self::offspring_done`] after writing them.
    #[inline]
    pub fn offspring_pairs(&mut self) -> impl Iterator<Item = (&mut Individual, &mut Individual)> {
        self.slots.chunks_exact_mut(2).map(|pair| {
            let [a, b] = pair else { unreachable!() };
            (a, b)
        })
    }

    /// The offspring are written: refresh the weights.
    #[inline]
    pub fn offspring_done(&mut self) {
        for (w, ind) in self.weights.iter_mut().zip(&self.slots) {
            *w = ind.weight;
        }
    }

    /// The member `j`.
    #[inline]
    pub fn member_mut(&mut self, j: usize) -> &mut Individual {
        assert!(j < self.size);
        &mut self.slots[j]
    }
}
