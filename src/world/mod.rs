//! The ECS world: its components, how a repetition's agents are spawned, the schedule, and
//! the world's state as one serializable value, from which a world can be rebuilt.

mod components;
mod restore;
mod schedule;
mod snapshot;
mod spawn;

pub use components::*;
pub use restore::{RestoreError, restore};
pub use schedule::{Stage, Testing, Tick, schedule, test_schedule};
pub use snapshot::{CaregiverState, NeedState, ObjectState, RobotState, WorldState, snapshot};
pub use spawn::{attended_by, new_world, reserve_histories, spawn_rep};
