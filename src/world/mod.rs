//! The ECS world: its components, how a repetition's agents are spawned, the schedule, and
//! the world's state as one serializable value.

mod components;
mod schedule;
mod snapshot;
mod spawn;

pub use components::*;
pub use schedule::{Stage, Testing, Tick, schedule, test_schedule};
pub use snapshot::{WorldState, snapshot};
pub use spawn::{attended_by, new_world, reserve_histories, spawn_rep};
