//! The systems of each stage: thin adapters between components and the learning modules.

// ECS queries name their components in one tuple; splitting them into aliases hides them.
#![allow(clippy::type_complexity)]

mod caregiver;
mod decision;
mod learning;
mod motivation;
mod perception;

pub use caregiver::{observe, respond};
pub use decision::{act, decide};
pub use learning::{learn, record, settle};
pub use motivation::{advance_clock, draw_needs, update_presence};
pub use perception::perceive;
