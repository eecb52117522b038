//! Local search over edge flips: simulated annealing ([`annealing`]) and
//! hill climbing ([`hill_climbing`]), the baselines a study compares the
//! papers' metaheuristics against at an equal budget (docs/local_search.md).
//!
//! One folder for both because they share everything but the loop: the
//! move and its O(1) delta ([`moves`]), the start triangulation
//! ([`start`]), the parameters ([`params`], with the generated `Default`s)
//! and their side of the solver protocol ([`protocol`]: the one
//! `crate::protocol::Monitor` fed from the search state, the `current`
//! series). Each solver is one module; adding a third flip-based search
//! (tabu, late acceptance, ...) is one more module here.

pub mod annealing;
mod annealing_defaults;
pub mod hill_climbing;
mod hill_climbing_defaults;
pub mod moves;
pub mod params;
pub mod protocol;
pub mod start;

pub use annealing::{simulated_annealing, Schedule};
pub use hill_climbing::hill_climbing;
pub use params::{AnnealingParams, HillClimbingParams, Variant};
pub use start::Start;
