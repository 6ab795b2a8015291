//! Building worlds: resources, then each repetition's objects, caregivers, robots and needs.

use super::components::*;
use crate::bandit::ContextualBandit;
use crate::caregiver::{CaregiverMemory, CaregiverMind};
use crate::lexicon::{Gesture, WordSet};
use crate::lms::Lms;
use crate::rng::{Role, stream};
use crate::robot::{Act, Arm, Arms};
use crate::scenario::{MemoryScope, Setup, Table};
use bevy_ecs::prelude::*;
use glam::Vec3;
use std::sync::Arc;

/// Lays the robots' heap data out kind by kind, in the robots' storage order, once all are
/// spawned: a per-robot system then walks its kind of data as one stream through memory
/// instead of hopping between each robot's allocations. Buffers that grow during the run get
/// their room here (histories for the whole run). The old buffers are dropped only at the end,
/// so that the new ones do not fall into their holes.
pub fn pack_robots(world: &mut World) {
    let setup = world.resource::<Rules>().setup.clone();
    let contexts = 2 * setup.needs.len();
    let features = setup.objects.len() * setup.objects[0].features.len();
    let iterations = setup.iterations as usize;
    let mut old_memory = Vec::new();
    for mut memory in world.query::<&mut Memory>().iter_mut(world) {
        let mut fresh = memory.0.clone();
        fresh.reserve(contexts);
        old_memory.push(std::mem::replace(&mut memory.0, fresh));
    }
    let mut old_sight = Vec::new();
    for mut sight in world.query::<&mut Sight>().iter_mut(world) {
        let mut fresh = Vec::with_capacity(features);
        fresh.extend_from_slice(&sight.features);
        old_sight.push(std::mem::replace(&mut sight.features, fresh));
    }
    let mut old_nets = Vec::new();
    for mut net in world.query::<&mut Affordance>().iter_mut(world) {
        let fresh = net.0.clone();
        old_nets.push(std::mem::replace(&mut net.0, fresh));
    }
    for mut net in world.query::<&mut Naming>().iter_mut(world) {
        let fresh = net.0.clone();
        old_nets.push(std::mem::replace(&mut net.0, fresh));
    }
    let mut old_tables = Vec::new();
    for mut surroundings in world.query::<&mut Surroundings>().iter_mut(world) {
        let fresh = surroundings.0.clone();
        old_tables.push(std::mem::replace(&mut surroundings.0, fresh));
    }
    let mut old_words = Vec::new();
    for mut lexicon in world.query::<&mut Lexicon>().iter_mut(world) {
        let fresh = lexicon.0.clone();
        old_words.push(std::mem::replace(&mut lexicon.0, fresh));
    }
    for mut history in world.query::<&mut History>().iter_mut(world) {
        history.0.reserve_exact(iterations);
    }
    drop((
        old_memory, old_sight, old_nets, old_tables, old_words,
    ));
}

/// The caregiver of robot `robot` among `robots` robots and `caregivers` caregivers: robots
/// are dealt out in consecutive blocks, as even as can be (robots 0..k to caregiver 0, ...),
/// so that a caregiver's robots also lie together in memory.
pub fn attended_by(robot: u32, robots: u32, caregivers: u32) -> usize {
    (u64::from(robot) * u64::from(caregivers) / u64::from(robots.max(1))) as usize
}

/// An empty world playing condition `condition` of `setup`, with its resources.
pub fn new_world(setup: Arc<Setup>, condition: usize) -> World {
    let mut world = World::new();
    world.insert_resource(Rules { setup, condition });
    world.insert_resource(Clock::default());
    world.insert_resource(SceneRevision::default());
    world.insert_resource(Threading::default());
    world
}

/// Spawns repetition `rep` into `world`: its objects, caregivers, robots (in blocks per
/// caregiver, see [`attended_by`]) and each robot's need entities. Returns the robots.
pub fn spawn_rep(world: &mut World, rep: u32) -> Vec<Entity> {
    let rules = world.resource::<Rules>().clone();
    let setup = &rules.setup;
    let condition = &setup.conditions[rules.condition];
    let table = |world: &mut World, owner: Option<u32>| -> Vec<Entity> {
        setup
            .objects
            .iter()
            .enumerate()
            .map(|(i, o)| {
                world
                    .spawn((
                        ObjectId {
                            rep,
                            owner,
                            index: i as u8,
                        },
                        ObjectName(o.name),
                        Features(o.features.clone()),
                        Affords(o.affords),
                        Position(o.position),
                        InUse::default(),
                    ))
                    .id()
            })
            .collect()
    };
    let shared = (setup.table == Table::Shared).then(|| table(world, None));
    let caregivers: Vec<Entity> = (0..setup.caregivers)
        .map(|index| {
            world
                .spawn((
                    CaregiverId { rep, index },
                    Stream(stream(
                        setup.seed,
                        condition.key,
                        rep,
                        Role::Caregiver,
                        index,
                    )),
                    Mind(match setup.memory {
                        MemoryScope::Shared => CaregiverMemory::Shared(CaregiverMind::new(
                            setup.dictionary.len(),
                            setup.objects.len(),
                            setup.caregiver.gesture_prior,
                        )),
                        MemoryScope::PerRobot => CaregiverMemory::PerRobot(Default::default()),
                    }),
                    Attention::default(),
                    Presence {
                        schedule: condition.presence.clone(),
                        present: condition.presence.initially_present,
                    },
                ))
                .id()
        })
        .collect();
    let arms: Vec<Arm> = setup
        .proto_words
        .iter()
        .map(|&w| Arm::Word(w))
        .chain(
            Gesture::ALL
                .into_iter()
                .filter(|g| condition.gestures.contains(g))
                .map(Arm::Gesture),
        )
        .collect();
    let capacity = arms.len() + setup.objects.len();
    // Room for a context per need with and without the caregiver: the usual number.
    let mut memory = ContextualBandit::new(arms.len(), capacity);
    memory.reserve(2 * setup.needs.len());
    // Room for every noun, so that acquiring one never reallocates.
    let mut repertoire = Arms::with_capacity(capacity);
    repertoire.extend_from_slice(&arms);
    let features = setup.objects[0].features.len();
    let words = setup.dictionary.len();
    // Proto-words and nouns are interned first, so the naming outputs are word ids 0..utterable.
    let utterable = setup.proto_words.len() + setup.objects.len();
    (0..setup.robots)
        .map(|index| {
            let objects = shared.clone().unwrap_or_else(|| table(world, Some(index)));
            let robot = world
                .spawn((
                    (
                        RobotId { rep, index },
                        Stream(stream(setup.seed, condition.key, rep, Role::Robot, index)),
                        Motivation::default(),
                        Body {
                            position: Vec3::from(setup.robot.position),
                            reach_radius: setup.robot.reach_radius,
                        },
                        Surroundings(objects),
                        CaredBy(caregivers[attended_by(index, setup.robots, setup.caregivers)]),
                        Percept {
                            caregiver_present: false,
                            on_table: 0,
                            within_reach: 0,
                            revision: u64::MAX,
                        },
                        Sight::default(),
                    ),
                    (
                        Memory(memory.clone()),
                        Repertoire(repertoire.clone()),
                        Lexicon(WordSet::with_words(words)),
                        Affordance(Lms::new(
                            features,
                            setup.needs.len(),
                            setup.robot.affordance_rate,
                        )),
                        Naming(Lms::new(features, utterable, setup.robot.naming_rate)),
                    ),
                    (
                        Intent {
                            row: 0,
                            arm: 0,
                            act: Act::Idle,
                        },
                        Attempt::default(),
                        Exchange::default(),
                        Feedback::default(),
                        History::default(),
                        Waits::default(),
                    ),
                ))
                .id();
            for index in 0..setup.needs.len() {
                world.spawn((NeedOf(robot), Need { index: index as u8 }, Drive(0.0)));
            }
            robot
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::attended_by;

    #[test]
    fn robots_are_dealt_to_caregivers_in_even_blocks() {
        let of = |robots, caregivers| {
            (0..robots)
                .map(|r| attended_by(r, robots, caregivers))
                .collect::<Vec<_>>()
        };
        assert_eq!(of(6, 2), [0, 0, 0, 1, 1, 1]);
        assert_eq!(of(5, 2), [0, 0, 0, 1, 1]);
        assert_eq!(of(3, 3), [0, 1, 2]);
        let counts = of(100, 7).iter().fold([0; 7], |mut c, &k| {
            c[k] += 1;
            c
        });
        assert!(counts.iter().all(|&n| n == 14 || n == 15), "{counts:?}");
    }
}
