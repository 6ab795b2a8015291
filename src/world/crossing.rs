//! Worlds that share a repetition with other processes: the repetition is cut among them at
//! caregivers, and what passes from one caregiver's robots to another's (a robot re-dealt to
//! a caregiver another process holds, a claim on the one shared table) crosses to them at the
//! step it passes, so that every process's part runs as in the one world.

use super::components::*;
use super::robot::{RobotData, RobotState, RobotStateRef, spawn_robot};
use super::snapshot::{NeedState, ObjectData, ObjectState};
use super::spawn::furnish_object;
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::Arc;

/// How the processes that hold parts of one repetition talk: collective calls, which every
/// one of them makes at the same steps, in the same order (an MPI communicator of theirs).
pub trait Crossing: Send + Sync {
    /// This process's place among them, from 0.
    fn member(&self) -> usize;
    /// `values`, each the least of its value at every process.
    fn min(&self, values: &mut [u64]);
    /// The sum of `value` over the processes.
    fn sum(&self, value: u64) -> u64;
    /// Sends `outgoing[m]` to member m (as many as there are members), and returns what
    /// each member sent this one, in member order.
    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>>;
}

/// Resource of a world that holds part of a repetition cut among processes that talk: who
/// they are and which caregivers each holds.
#[derive(Resource, Clone)]
pub struct Link {
    /// Their collective calls.
    pub crossing: Arc<dyn Crossing>,
    /// The caregivers each member holds, in member order: consecutive runs that together
    /// are all the repetition's.
    pub held: Vec<Range<u32>>,
}

impl Link {
    /// The member that holds caregiver `caregiver` (one of the repetition's).
    pub fn holder(&self, caregiver: u32) -> usize {
        self.held.partition_point(|h| h.end <= caregiver)
    }

    /// Claims on objects of a shared table, as robots' ids packed one per object ([`pack`];
    /// `u64::MAX`: no claim), made the strongest claim any member's robots made.
    pub fn strongest(&self, claims: &mut [u64]) {
        self.crossing.min(claims);
    }
}

/// A robot's id as one number that orders as the id does.
pub fn pack(id: RobotId) -> u64 {
    (u64::from(id.rep) << 32) | u64::from(id.index)
}

/// The robot id [`pack`] made `packed` from.
pub fn unpack(packed: u64) -> RobotId {
    RobotId {
        rep: (packed >> 32) as u32,
        index: packed as u32,
    }
}

/// A robot on its way to another process: its state, its need entities and the objects of
/// its own table, if it has one. The entities named in them are the process's it left.
#[derive(Serialize, Deserialize)]
pub struct Migrant {
    /// The robot.
    pub robot: RobotState,
    /// Its needs, in need-index order.
    pub needs: Vec<NeedState>,
    /// Its own table's objects, in object-index order (none on a shared table).
    pub objects: Vec<ObjectState>,
}

/// Takes robot `robot` out of `world` with its needs and its own table, and returns them;
/// `robots` is a query of the world's robots.
pub fn emigrate(world: &mut World, robots: &mut QueryState<RobotData>, robot: Entity) -> Migrant {
    let state = RobotStateRef::from_item(robots.get(world, robot).expect("a robot")).to_state();
    let needs: Vec<Entity> =
        (world.get::<Needs>(robot)).map_or_else(Vec::new, |n| n.collection().clone());
    let needs: Vec<NeedState> = (needs.iter())
        .map(|&e| NeedState {
            entity: e,
            need_of: *world.get::<NeedOf>(e).expect("a need's link"),
            need: *world.get::<Need>(e).expect("a need"),
            drive: Drive(0.0),
        })
        .collect();
    let own: Vec<Entity> = (state.surroundings.0.iter().copied())
        .filter(|&o| {
            world
                .get::<ObjectId>(o)
                .is_some_and(|id| id.owner.is_some())
        })
        .collect();
    let objects = match own.is_empty() {
        true => Vec::new(),
        false => {
            let setup = world.resource::<Rules>().setup.clone();
            let mut query = world.query::<ObjectData>();
            let state =
                |&o| ObjectState::from_item(&setup, query.get(world, o).expect("an object"));
            own.iter().map(state).collect()
        }
    };
    for &e in needs.iter().map(|n| &n.entity).chain(&own) {
        world.despawn(e);
    }
    world.despawn(robot);
    Migrant {
        robot: state,
        needs,
        objects,
    }
}

/// Spawns `migrant` into `world`, attended by `caregiver`: its own table's objects are
/// spawned with it, and on a shared table it sees `shared` (the repetition's objects here, in
/// object-index order). Returns the robot.
pub fn immigrate(
    world: &mut World,
    migrant: Migrant,
    caregiver: Entity,
    shared: &[Entity],
) -> Entity {
    let Migrant {
        mut robot,
        needs,
        objects,
    } = migrant;
    let table: Vec<Entity> = match objects.is_empty() {
        true => shared.to_vec(),
        false => {
            let setup = world.resource::<Rules>().setup.clone();
            (objects.into_iter())
                .map(|o| {
                    let mut object = world.spawn_empty();
                    furnish_object(&mut object, &setup, o.id, o.whereabouts, o.in_use);
                    object.id()
                })
                .collect()
        }
    };
    robot.surroundings = Surroundings(table.into_iter().collect());
    robot.cared_by = CaredBy(caregiver);
    let entity = spawn_robot(world, robot, needs.len());
    for need in needs {
        world.spawn((NeedOf(entity), need.need));
    }
    entity
}
