//! The systems of each stage: thin adapters between components and the learning modules.

// ECS queries name their components in one tuple; splitting them into aliases hides them.
#![allow(clippy::type_complexity)]

/// Runs `$body` on every item of `$query`: over the compute task pool when the world is large
/// (see [`crate::world::Threading`]), in order otherwise. `$body` may touch only its own
/// entity's components (and read others), so the result is the same either way.
macro_rules! each {
    ($threading:expr, $query:expr, $body:expr) => {
        if $threading.parallel {
            $query.par_iter_mut().for_each($body)
        } else {
            $query.iter_mut().for_each($body)
        }
    };
}

mod caregiver;
mod decision;
mod learning;
mod motivation;
mod perception;
mod placement;
mod prefetch;
mod table;
mod verbs;

pub use caregiver::{observe, respond};
pub use decision::{act, decide};
pub use learning::{learn, record, settle};
pub use motivation::{advance_clock, draw_needs, repair, update_presence};
pub use perception::perceive;
pub use placement::{place_objects, tidy};
pub use table::claim_objects;
pub use verbs::{execute_commands, finish_training, hear_labels, issue_commands};
