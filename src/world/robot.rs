//! A robot's components as one bundle: the single list that spawning, the world-state
//! snapshot and restoring a world all use.

use super::components::*;
use bevy_ecs::prelude::*;
use bevy_ecs::world::EntityRef;
use serde::{Deserialize, Serialize};

/// A robot entity and all its components. Spawned as a bundle (see [`spawn_robot`]) and read
/// back by name ([`RobotState::read`]); a component added here is spawned, snapshotted and
/// restored alike. Its [`Needs`] follow from its need entities' [`NeedOf`] links; its
/// caregiver lists it among its [`Wards`].
#[derive(Bundle, Clone, Debug, PartialEq, Serialize, Deserialize)]
#[bundle(ignore_from_components)]
pub struct RobotState {
    /// The entity; a world numbers its entities itself, so spawning ignores it.
    #[bundle(ignore)]
    pub entity: Entity,
    /// Which repetition and which robot of it.
    pub id: RobotId,
    /// Its own random stream: needs, choices, aims.
    pub stream: Stream,
    /// The need it is trying to satisfy.
    pub motivation: Motivation,
    /// Which objects it sees, judges within reach, can reach, and has moved.
    pub reach: Reach,
    /// Its cameras' noise stream and its first look at the objects' homes.
    pub eyes: Eyes,
    /// The objects on its table, in object-index order.
    pub surroundings: Surroundings,
    /// The caregiver attending it.
    pub cared_by: CaredBy,
    /// What it perceived this iteration.
    pub percept: Percept,
    /// Its Q-table per context.
    pub memory: Memory,
    /// Its arms, one per Q-table column.
    pub repertoire: Repertoire,
    /// The words it has grounded.
    pub lexicon: Lexicon,
    /// Its perceptron from visual features to the need satisfied.
    pub affordance: Affordance,
    /// Its perceptron from visual features to words.
    pub naming: Naming,
    /// This iteration's decision.
    pub intent: Intent,
    /// What its act did physically this iteration.
    pub attempt: Attempt,
    /// Its caregiver's answer this iteration.
    pub exchange: Exchange,
    /// This iteration's outcome and reward, and the name heard after a success.
    pub feedback: Feedback,
    /// The turns it has had.
    pub turns: Turns,
    /// Its iterations so far, for the metrics.
    pub history: History,
    /// The steps it waited for a busy caregiver.
    pub waits: Waits,
    /// The verb model, its Adam state and demonstrations, where the scenario has one.
    #[bundle(ignore)]
    #[serde(default)]
    pub verbs: Option<Verbs>,
    /// The robot's rapier scene and its plans to moved objects, in dynamic physics.
    #[bundle(ignore)]
    #[serde(default)]
    pub workspace: Option<Workspace>,
}

impl RobotState {
    /// The state of `robot`, each component read by name; `None` if it lacks one.
    pub fn read(robot: EntityRef) -> Option<Self> {
        fn get<T: Component + Clone>(robot: &EntityRef) -> Option<T> {
            robot.get::<T>().cloned()
        }
        let r = &robot;
        Some(Self {
            entity: robot.id(),
            id: get(r)?,
            stream: get(r)?,
            motivation: get(r)?,
            reach: get(r)?,
            eyes: get(r)?,
            surroundings: get(r)?,
            cared_by: get(r)?,
            percept: get(r)?,
            memory: get(r)?,
            repertoire: get(r)?,
            lexicon: get(r)?,
            affordance: get(r)?,
            naming: get(r)?,
            intent: get(r)?,
            attempt: get(r)?,
            exchange: get(r)?,
            feedback: get(r)?,
            turns: get(r)?,
            history: get(r)?,
            waits: get(r)?,
            verbs: get(r),
            workspace: get(r),
        })
    }
}

/// Spawns `robot` (its `entity` aside) with room for its `needs` need entities, so that
/// linking them moves nothing; a verb model comes with its test phase's commands and trials.
pub fn spawn_robot(world: &mut World, mut robot: RobotState, needs: usize) -> Entity {
    let (verbs, workspace) = (robot.verbs.take(), robot.workspace.take());
    let mut entity = world.spawn((robot, Needs::with_capacity(needs)));
    if let Some(workspace) = workspace {
        entity.insert(workspace);
    }
    if let Some(verbs) = verbs {
        entity.insert((verbs, Instructions::default(), Trials::default()));
    }
    entity.id()
}
