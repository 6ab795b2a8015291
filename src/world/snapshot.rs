//! The whole state of a world as one serializable value: every component of every entity,
//! random streams included, in a stable order.

use super::components::*;
use super::robot::{RobotData, RobotState, RobotStateRef};
use crate::scenario::Setup;
use bevy_ecs::prelude::*;
use bevy_ecs::query::QueryItem;
use rayon::prelude::*;
use serde::ser::{Error as _, SerializeSeq};
use serde::{Deserialize, Serialize, Serializer};

/// A need entity and its components.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct NeedState {
    pub entity: Entity,
    pub need_of: NeedOf,
    pub need: Need,
    pub drive: Drive,
}

/// An object entity and its components, with what the scenario says the object is (its name,
/// features and the need it affords: the entity holds none of it) and, where the entity holds
/// none, an [`InUse`] of nobody's.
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

/// What a query reads of an object: its entity and its components.
pub(super) type ObjectData = (
    Entity,
    &'static ObjectId,
    &'static Whereabouts,
    Option<&'static InUse>,
);

impl ObjectState {
    /// An object's state from what a query of `ObjectData` read of it, in a world of `setup`.
    pub(super) fn from_item(setup: &Setup, item: QueryItem<'_, '_, ObjectData>) -> Self {
        let (entity, id, whereabouts, in_use) = item;
        let (index, object) = (id.index, &setup.objects[usize::from(id.index)]);
        Self {
            entity,
            id: *id,
            name: ObjectName(object.name),
            features: Features(setup.sight.of(index).into()),
            affords: Affords(object.affords),
            whereabouts: *whereabouts,
            in_use: in_use.copied().unwrap_or_default(),
        }
    }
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

/// A world's state borrowed from it: it serializes exactly as the [`WorldState`] it would
/// copy into. Its needs, objects and caregivers (a few per robot) are copied; its robots, most
/// of the state, are read where they are.
#[derive(Serialize)]
#[allow(missing_docs)]
pub struct WorldView<'a> {
    pub clock: Clock,
    pub robots: Robots<'a>,
    pub needs: Vec<NeedState>,
    pub objects: Vec<ObjectState>,
    pub caregivers: Vec<CaregiverState>,
}

/// A world's robots, borrowed, in entity order (only those with every component): they
/// serialize as a list of [`RobotState`].
pub struct Robots<'a> {
    world: &'a World,
    query: QueryState<RobotData>,
    entities: Vec<Entity>,
}

/// Some of a world's robots, borrowed: they serialize as a list of [`RobotState`].
#[derive(Clone, Copy)]
pub struct RobotSlice<'a> {
    world: &'a World,
    query: &'a QueryState<RobotData>,
    entities: &'a [Entity],
}

impl<'a> RobotSlice<'a> {
    /// How many.
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// The first of them alone (none, where there are none).
    pub fn first(&self) -> RobotSlice<'a> {
        RobotSlice {
            entities: &self.entities[..self.entities.len().min(1)],
            ..*self
        }
    }

    /// The steps their world has yet to run (its iterations less its clock): each of them
    /// adds as many to its history.
    pub fn steps_left(&self) -> u32 {
        let iterations = (self.world.get_resource::<Rules>()).map_or(0, |r| r.setup.iterations);
        let clock = self.world.get_resource::<Clock>().map_or(0, |c| c.0);
        iterations.saturating_sub(clock)
    }

    /// The state of each, in order.
    fn states(self) -> impl Iterator<Item = Option<RobotStateRef<'a>>> {
        (self.entities.iter()).map(move |&robot| {
            let item = self.query.get_manual(self.world, robot).ok()?;
            Some(RobotStateRef::from_item(item))
        })
    }
}

impl<'a> Robots<'a> {
    /// How many.
    pub fn len(&self) -> usize {
        self.entities.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.entities.is_empty()
    }

    /// All of them.
    pub fn all(&self) -> RobotSlice<'_> {
        RobotSlice {
            world: self.world,
            query: &self.query,
            entities: &self.entities,
        }
    }

    /// Runs of `n` of them (the last may be shorter), in order.
    pub fn chunks(&self, n: usize) -> impl Iterator<Item = RobotSlice<'_>> {
        (self.entities.chunks(n)).map(|entities| RobotSlice {
            world: self.world,
            query: &self.query,
            entities,
        })
    }
}

impl Serialize for Robots<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.all().serialize(serializer)
    }
}

impl Serialize for RobotSlice<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut list = serializer.serialize_seq(Some(self.entities.len()))?;
        for state in self.states() {
            let state = state.ok_or_else(|| S::Error::custom("a robot lost a component"))?;
            list.serialize_element(&state)?;
        }
        list.end()
    }
}

impl WorldView<'_> {
    /// The state copied out.
    pub fn to_state(self) -> WorldState {
        let robots = (self.robots.chunks(1024).collect::<Vec<_>>().into_par_iter())
            .flat_map_iter(|robots| robots.states().flatten().map(RobotStateRef::to_state))
            .collect();
        WorldState {
            clock: self.clock,
            robots,
            needs: self.needs,
            objects: self.objects,
            caregivers: self.caregivers,
        }
    }
}

/// Captures the state of `world`.
pub fn snapshot(world: &mut World) -> WorldState {
    view(world).to_state()
}

/// The state of `world`, borrowed from it.
pub fn view(world: &mut World) -> WorldView<'_> {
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
    let setup = world.resource::<Rules>().setup.clone();
    let objects = (world.query::<ObjectData>().iter(world))
        .map(|item| ObjectState::from_item(&setup, item))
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
    let query = world.query::<RobotData>();
    let world: &World = world;
    let mut robots: Vec<Entity> = query.iter_manual(world).map(|item| item.0).collect();
    robots.sort_by_key(|robot| robot.index());
    WorldView {
        clock: *world.resource::<Clock>(),
        robots: Robots {
            world,
            query,
            entities: robots,
        },
        needs: sorted(needs, |n| n.entity),
        objects: sorted(objects, |o| o.entity),
        caregivers: sorted(caregivers, |c| c.entity),
    }
}
