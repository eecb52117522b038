//! Local search over edge flips: simulated annealing ([`annealing`]) and
//! hill climbing ([`hill_climbing`]), the baselines a study compares the
//! papers' metaheuristics against at an equal budget (docs/local_search.md).
//!
//! One folder for both because they share everything but the loop: the
//! move and its O(1) delta ([`moves`]), the start triangulation
//! ([`start`]), and the budget, stops, trace and result ([`monitor`]). Each
//! solver is one module; adding a third flip-based search (tabu, late
//! acceptance, ...) is one more module here.

pub mod annealing;
pub mod hill_climbing;
pub mod monitor;
pub mod moves;
pub mod start;

pub use annealing::{simulated_annealing, AnnealingParams, AnnealingRun, Schedule};
pub use hill_climbing::{hill_climbing, HillClimbingParams, Variant};
pub use monitor::{Budget, FlipRun, Progress, StopReason, Trace};
pub use start::Start;
