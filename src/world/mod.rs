//! The ECS world: its components, the robot bundle, how a repetition's agents are spawned,
//! and the world's state as one serializable value, from which a world can be rebuilt. The
//! schedule that runs a world is in [`crate::systems`].

mod components;
mod crossing;
mod restore;
mod robot;
mod snapshot;
mod spawn;

pub use components::*;
pub use crossing::{Crossing, Link, Migrant, emigrate, immigrate, pack, unpack};
pub use restore::{RestoreError, restore};
pub use robot::{RobotData, RobotState, RobotStateRef, spawn_robot};
pub use snapshot::{
    CaregiverState, NeedState, ObjectState, RobotSlice, Robots, WorldState, WorldView, snapshot,
    view,
};
pub use spawn::{new_world, reserve_histories, seat, spawn_part, spawn_rep};
