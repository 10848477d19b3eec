//! `ry_komo`: KOMO (k-order Markov optimization) path problems over a configuration.
//!
//! Example (`cargo run -p ry_komo --example komo_ik`):
//!
//! ```no_run
#![doc = include_str!("../examples/komo_ik.rs")]
//! ```
//!
//! A [`Komo`] holds k + T copies ("slices") of a configuration: the first k are the
//! prefix (copies of the initial state, not optimized) and slice s holds time t = s − k.
//! Objectives ([`Komo::add_objective`], [`Komo::add_control_objective`]) are features of
//! order o evaluated on the tuples (t − o, …, t) of consecutive slices, over a window of
//! time steps. The problem is an [`ry_optim::Nlp`] ([`KomoNlp`]) whose decision vector is
//! the concatenation of the active joint vectors of slices t = 0 … T − 1 and whose
//! Jacobian is assembled sparse, so its cost grows linearly with T. Mode switches
//! ([`Komo::add_mode_switch`], [`Komo::add_rigid_switch`]) re-parent an object from a
//! step on, so slices differ in their joints: the switch joint's coordinates join the
//! decision vector once per mode.
//!
//! Map: `komo` (the problem, the decision-vector layout), `switch` (mode switches,
//! [`SwitchMode`]), `frame_dof` (frames with their own joint in every slice,
//! [`Komo::add_frame_dof`]; sub-problems of one phase, [`Komo::sub_problem`]), `nlp` (the
//! `Nlp` view), `parallel` (batches on threads, [`solve_parallel`]), `rng` (the seeded
//! noise of initializations,
//! RAI's `rnd_seed`), [`KomoError`].

#![warn(missing_docs)]

mod error;
mod frame_dof;
mod komo;
mod nlp;
mod parallel;
pub mod rng;
mod switch;

pub use error::KomoError;
pub use komo::{ControlRow, Komo, Objective, ObjectiveKind, ObjectiveReport, MAX_SLICE_BYTES};
pub use nlp::KomoNlp;
pub use parallel::solve_parallel;
pub use switch::{SwitchMode, SY_NAMES};
