//! The whole state of a world as one serializable value: every component of every entity,
//! random streams included, in a stable order.

use super::components::*;
use super::robot::RobotState;
use bevy_ecs::prelude::*;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// A need entity and its components.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct NeedState {
    pub entity: Entity,
    pub need_of: NeedOf,
    pub need: Need,
    pub drive: Drive,
}

/// An object entity and its components.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct ObjectState {
    pub entity: Entity,
    pub id: ObjectId,
    pub name: ObjectName,
    pub features: Features,
    pub affords: Affords,
    pub whereabouts: Whereabouts,
    pub in_use: InUse,
}

/// A caregiver entity and its components.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct CaregiverState {
    pub entity: Entity,
    pub id: CaregiverId,
    pub stream: Stream,
    pub mind: Mind,
    pub attention: Attention,
    pub presence: Attendance,
    /// The robots it attends, in the order it serves them.
    pub wards: Vec<Entity>,
}

/// Everything in a world: resources, then entities by kind, each in entity order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldState {
    /// The common clock.
    pub clock: Clock,
    /// Robots.
    pub robots: Vec<RobotState>,
    /// Needs.
    pub needs: Vec<NeedState>,
    /// Objects.
    pub objects: Vec<ObjectState>,
    /// Caregivers.
    pub caregivers: Vec<CaregiverState>,
}

fn sorted<T>(mut items: Vec<T>, key: impl Fn(&T) -> Entity) -> Vec<T> {
    items.sort_by_key(|item| key(item).index());
    items
}

/// Captures the state of `world`.
pub fn snapshot(world: &mut World) -> WorldState {
    let robots: Vec<Entity> = world
        .query_filtered::<Entity, With<RobotId>>()
        .iter(world)
        .collect();
    // Robots are read side by side: in a large world they are most of its state.
    let read: &World = world;
    let robots = robots
        .par_iter()
        .filter_map(|&robot| RobotState::read(read.entity(robot)))
        .collect();
    let mut motivations = world.query::<&Motivation>();
    let needs = world
        .query::<(Entity, &NeedOf, &Need)>()
        .iter(world)
        .map(|(entity, need_of, need)| NeedState {
            entity,
            need_of: *need_of,
            need: *need,
            drive: motivations
                .get(world, need_of.0)
                .map_or(Drive(0.0), |m| m.drive(*need)),
        })
        .collect();
    let objects = world
        .query::<(
            Entity,
            &ObjectId,
            &ObjectName,
            &Features,
            &Affords,
            &Whereabouts,
            &InUse,
        )>()
        .iter(world)
        .map(
            |(entity, id, name, features, affords, whereabouts, in_use)| ObjectState {
                entity,
                id: *id,
                name: *name,
                features: features.clone(),
                affords: *affords,
                whereabouts: *whereabouts,
                in_use: *in_use,
            },
        )
        .collect();
    let caregivers = world
        .query::<(
            Entity,
            &CaregiverId,
            &Stream,
            &Mind,
            &Attention,
            &Attendance,
            Option<&Wards>,
        )>()
        .iter(world)
        .map(
            |(entity, id, stream, mind, attention, presence, wards)| CaregiverState {
                entity,
                id: *id,
                stream: stream.clone(),
                mind: mind.clone(),
                attention: *attention,
                presence: presence.clone(),
                wards: wards.map_or_else(Vec::new, |w| w.collection().clone()),
            },
        )
        .collect();
    WorldState {
        clock: *world.resource::<Clock>(),
        robots: sorted(robots, |r| r.entity),
        needs: sorted(needs, |n| n.entity),
        objects: sorted(objects, |o| o.entity),
        caregivers: sorted(caregivers, |c| c.entity),
    }
}
