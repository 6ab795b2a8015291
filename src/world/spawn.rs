//! Building worlds: resources, then each repetition's objects, caregivers, robots and needs.

use super::components::*;
use super::robot::{RobotState, spawn_robot};
use crate::bandit::ContextualBandit;
use crate::caregiver::{CaregiverMemory, CaregiverMind};
use crate::kinematics::Body;
use crate::lexicon::{Gesture, WordId, WordSet};
use crate::lms::Lms;
use crate::lstm::{Adam, Shape};
use crate::motion::Limb;
use crate::motion::Scene as MotionScene;
use crate::physics::{Lab, Physics};
use crate::placement::Place;
use crate::rng::{Role, stream};
use crate::robot::{Act, Arm, Arms};
use crate::scenario::{MemoryScope, Setup, TableScope};
use crate::teacher::Teacher;
use crate::verbs::VerbLearner;
use bevy_ecs::prelude::*;
use glam::DVec3;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::Arc;

/// Gives every robot's history room for the whole run, once all robots are spawned, so that
/// the histories lie together, apart from the robots' components (whose usual contents are
/// stored inline, so that per-robot systems stream through them).
pub fn reserve_histories(world: &mut World) {
    let iterations = world.resource::<Rules>().setup.iterations as usize;
    for mut history in world.query::<&mut History>().iter_mut(world) {
        let len = history.0.len();
        history.0.reserve_exact(iterations.saturating_sub(len));
    }
}

/// The proto-words robot `index` of repetition `rep` is born with, in `proto_words` order, when
/// each robot draws its own (`robot.babbles` of them); `None` when every robot has them all.
fn born_with(setup: &Setup, condition: u64, rep: u32, index: u32) -> Option<Vec<WordId>> {
    let (pool, drawn) = (
        setup.proto_words.len(),
        setup.robot_of(index).babbles as usize,
    );
    if drawn == 0 || drawn >= pool {
        return None;
    }
    let mut rng = stream(setup.seed, condition, rep, Role::Babble, index);
    let mut picked = rand::seq::index::sample(&mut rng, pool, drawn).into_vec();
    picked.sort_unstable();
    Some(picked.into_iter().map(|i| setup.proto_words[i]).collect())
}

/// Gives `entity` the components of object `id` of `setup`'s worlds, standing at `whereabouts`,
/// and `in_use` where objects leave the table ([`Setup::objects_leave_table`]).
pub(super) fn furnish_object(
    entity: &mut EntityWorldMut,
    setup: &Setup,
    id: ObjectId,
    whereabouts: Whereabouts,
    in_use: InUse,
) {
    if setup.objects_leave_table() {
        entity.insert((id, whereabouts, in_use));
    } else {
        entity.insert((id, whereabouts));
    }
}

/// An empty world playing condition `condition` of `setup`, with its resources.
pub fn new_world(setup: Arc<Setup>, condition: usize) -> World {
    let mut world = World::new();
    world.insert_resource(Rules { setup, condition });
    world.insert_resource(Clock::default());
    world.insert_resource(Threading::default());
    world
}

/// Spawns repetition `rep` into `world`: its objects, caregivers, robots (in blocks per
/// caregiver, see [`Setup::caregiver_for`]) and each robot's need entities. Returns the robots.
pub fn spawn_rep(world: &mut World, rep: u32) -> Vec<Entity> {
    let caregivers = world.resource::<Rules>().setup.population.caregivers;
    spawn_part(world, rep, 0..caregivers)
}

/// Spawns caregivers `held` of repetition `rep` into `world` as [`spawn_rep`] does, with
/// the robots they attend ([`Setup::wards_of`]) and their tables, each robot and caregiver
/// with the streams of its index in the whole repetition. Returns the robots.
pub fn spawn_part(world: &mut World, rep: u32, held: Range<u32>) -> Vec<Entity> {
    let rules = world.resource::<Rules>().clone();
    let setup = &rules.setup;
    let condition = &setup.conditions[rules.condition];
    let table = |world: &mut World, owner: Option<u32>| -> Vec<Entity> {
        let objects = (0..setup.objects.len() as u8).map(|index| {
            let id = ObjectId { rep, owner, index };
            (id, Whereabouts(Place::Known(index)))
        });
        if setup.objects_leave_table() {
            let objects = objects.map(|(id, at)| (id, at, InUse::default()));
            world.spawn_batch(objects).collect()
        } else {
            world.spawn_batch(objects).collect()
        }
    };
    let shared = (setup.population.table == TableScope::Shared).then(|| table(world, None));
    let presence = |caregiver: u32| setup.presence_of(rules.condition, caregiver);
    let caregivers: Vec<Entity> = (held.clone())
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
                    Mind(match setup.memory_of(index) {
                        MemoryScope::Shared => {
                            CaregiverMemory::Shared(Box::new(CaregiverMind::new(
                                setup.dictionary.len(),
                                setup.objects.len(),
                                setup.caregiver_of(index).gesture_prior,
                            )))
                        }
                        MemoryScope::PerRobot => CaregiverMemory::PerRobot(Default::default()),
                    }),
                    Attention::default(),
                    Attendance {
                        schedule: presence(index).clone(),
                        present: presence(index).initially_present,
                    },
                ))
                .id()
        })
        .collect();
    let ids: Vec<(Entity, CaregiverId)> = (held.clone())
        .zip(&caregivers)
        .map(|(index, &e)| (e, CaregiverId { rep, index }))
        .collect();
    seat_tutors(world, setup, &ids);
    let gestures_of = |index: u32| -> Vec<Arm> {
        let made = setup.gestures_of(rules.condition, index);
        Gesture::ALL
            .into_iter()
            .filter(|g| made.contains(g))
            .map(Arm::Gesture)
            .collect()
    };
    // Every robot's Q-table and arms, for its proto-words (robot by robot if each draws its
    // own) and gestures.
    let learner = |words: &[WordId], gestures: &[Arm]| {
        let capacity = setup.proto_words.len() + gestures.len() + setup.objects.len();
        let arms: Vec<Arm> = words
            .iter()
            .map(|&w| Arm::Word(w))
            .chain(gestures.iter().copied())
            .collect();
        // Room for a context per need with and without the caregiver: the usual number.
        let mut memory = ContextualBandit::new(arms.len(), capacity);
        memory.reserve(2 * setup.needs.len());
        // Room for every noun, so that acquiring one never reallocates.
        let mut repertoire = Arms::with_capacity(capacity);
        repertoire.extend_from_slice(&arms);
        (memory, repertoire)
    };
    // Robots with every proto-word start alike within a group: their learner is built once.
    let mut innate: Option<(u32, (ContextualBandit, Arms))> = None;
    let features = setup.sight.stride;
    let words = setup.dictionary.len();
    // Proto-words and nouns are interned first, so the naming outputs are word ids 0..utterable.
    let utterable = setup.proto_words.len() + setup.objects.len();
    let all_objects = homes_where(setup, |_| true);
    // Each robot's first look through its cameras is its own computation: done in parallel.
    let robots: Vec<u32> = if held == (0..setup.population.caregivers) {
        (0..setup.population.robots).collect()
    } else {
        setup.wards_of(held.clone()).collect()
    };
    let looks: Vec<Eyes> = (robots.par_iter())
        .map(|&index| first_look(setup, condition.key, rep, index))
        .collect();
    (robots.into_iter())
        .zip(looks)
        .map(|(index, eyes)| {
            let objects = shared.clone().unwrap_or_else(|| table(world, Some(index)));
            let (memory, repertoire) = match born_with(setup, condition.key, rep, index) {
                Some(words) => learner(&words, &gestures_of(index)),
                None => {
                    let group = setup
                        .groups
                        .as_ref()
                        .map_or(0, |g| g.robot_group(index) as u32);
                    match &innate {
                        Some((g, built)) if *g == group => built.clone(),
                        _ => {
                            let built = learner(&setup.proto_words, &gestures_of(index));
                            innate = Some((group, built.clone()));
                            built
                        }
                    }
                }
            };
            let params = setup.robot_of(index);
            let body = setup.body_of(index);
            let workspace = match (setup.robot.physics, &body.limb) {
                (Physics::Dynamic, Some(limb)) => Some(workspace(setup, limb)),
                _ => None,
            };
            let verbs =
                (setup.verb_model_of(index))
                    .zip(body.limb.as_ref())
                    .map(|(model, limb)| {
                        let shape = Shape {
                            hidden: model.hidden as usize,
                            joints: limb.1.dof(),
                            steps: setup.robot.trajectory_steps as usize,
                        };
                        let adam = Adam {
                            learning_rate: model.learning_rate,
                            clip: model.clip,
                            ..Adam::default()
                        };
                        let rng = stream(setup.seed, condition.key, rep, Role::Verbs, index);
                        Verbs(VerbLearner::new(shape, adam, rng))
                    });
            let state = RobotState {
                entity: Entity::PLACEHOLDER,
                id: RobotId { rep, index },
                stream: Stream(stream(setup.seed, condition.key, rep, Role::Robot, index)),
                motivation: Motivation::default(),
                reach: Reach {
                    seen: homes_where(setup, |i| body.seen[i]),
                    judged: eyes.homes,
                    reachable: homes_where(setup, |i| body.reachable[i]),
                    away: 0,
                },
                eyes,
                surroundings: Surroundings(objects.into_iter().collect()),
                cared_by: CaredBy(caregivers[(setup.caregiver_for(index) - held.start) as usize]),
                percept: Percept {
                    caregiver_present: false,
                    on_table: all_objects,
                    within_reach: 0,
                },
                memory: Memory(memory),
                repertoire: Repertoire(repertoire),
                lexicon: Lexicon(WordSet::with_words(words)),
                acquired: Acquired::default(),
                affordance: Affordance(Lms::new(
                    features,
                    setup.needs.len(),
                    params.affordance_rate,
                )),
                naming: Naming(Lms::new(features, utterable, params.naming_rate)),
                intent: Intent {
                    row: 0,
                    arm: 0,
                    act: Act::Idle,
                },
                attempt: Attempt::default(),
                exchange: Exchange::default(),
                feedback: Feedback::default(),
                turns: Turns::default(),
                history: History::default(),
                waits: Waits::default(),
                verbs,
                workspace,
            };
            let robot = spawn_robot(world, state, setup.needs.len());
            for index in 0..setup.needs.len() {
                world.spawn((NeedOf(robot), Need { index: index as u8 }));
            }
            robot
        })
        .collect()
}

/// A robot's rapier scene, its arm and its table's objects at their homes, with no plans yet.
fn workspace(setup: &Setup, limb: &(Body, Limb)) -> Workspace {
    let homes: Vec<DVec3> = setup
        .objects
        .iter()
        .map(|o| o.position.as_dvec3())
        .collect();
    let lab = Lab::new(
        &limb.0,
        &limb.1,
        &homes,
        &MotionScene::default(),
        1,
        setup.robot.dynamics,
    );
    Workspace {
        lab: Box::new(lab),
        plans: vec![Default::default(); homes.len()],
    }
}

/// The objects whose home (place `i` for object `i`) satisfies `keep`, as a mask (bit i:
/// object i).
fn homes_where(setup: &Setup, mut keep: impl FnMut(usize) -> bool) -> u64 {
    (0..setup.objects.len())
        .filter(|&i| keep(i))
        .fold(0, |mask, i| mask | (1 << i))
}

/// Robot `index` of repetition `rep` looks at its table once with its stereo cameras: its
/// eyes' stream, and which homes it judges within reach (without eyes, its arm's truth).
fn first_look(setup: &Setup, condition: u64, rep: u32, index: u32) -> Eyes {
    let mut rng = stream(setup.seed, condition, rep, Role::Vision, index);
    let body = setup.body_of(index);
    let homes = match body.eyes {
        Some(eyes) => homes_where(setup, |i| {
            eyes.looks_within(setup.places[i].position.as_dvec3(), &mut rng)
        }),
        None => homes_where(setup, |i| body.reachable[i]),
    };
    Eyes { rng, homes }
}

/// Makes each of `caregivers` the robot of an earlier run that `setup`'s tutors give it,
/// where it has them.
pub(super) fn seat_tutors(world: &mut World, setup: &Setup, caregivers: &[(Entity, CaregiverId)]) {
    if let Some(tutors) = &setup.tutors {
        seat(world, caregivers, |id| tutors.of(id.rep, id.index).cloned());
    }
}

/// Makes each of `caregivers` the robot `teacher_of` gives for its id, as its [`Tutor`]; a
/// caregiver it gives none is left as it was (the virtual caregiver, where it had no tutor).
pub fn seat(
    world: &mut World,
    caregivers: &[(Entity, CaregiverId)],
    teacher_of: impl Fn(CaregiverId) -> Option<Arc<Teacher>>,
) {
    for &(entity, id) in caregivers {
        if let Some(teacher) = teacher_of(id) {
            world.entity_mut(entity).insert(Tutor(teacher));
        }
    }
}
