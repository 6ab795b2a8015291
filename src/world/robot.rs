//! A robot's components as one bundle: the single list that spawning, the world-state
//! snapshot and restoring a world all use.

use super::components::*;
use bevy_ecs::prelude::*;
use bevy_ecs::query::QueryItem;
use serde::{Deserialize, Serialize};

/// A robot entity and all its components. Spawned as a bundle (see [`spawn_robot`]) and read
/// back by a query (`RobotData`); a component added here is spawned, snapshotted and
/// restored alike, once it is added to `RobotData` and [`RobotStateRef`] as well (in the
/// same place: the two serialize alike). Its [`Needs`] follow from its need entities'
/// [`NeedOf`] links; its caregiver lists it among its [`Wards`].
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
    /// When it grounded each of them.
    pub acquired: Acquired,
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

/// A robot's state borrowed from its world: it serializes exactly as the [`RobotState`] it
/// would copy into, so that a checkpoint is written without copying the robots first.
#[derive(Clone, Copy, Debug, Serialize)]
#[allow(missing_docs)]
pub struct RobotStateRef<'a> {
    pub entity: Entity,
    pub id: &'a RobotId,
    pub stream: &'a Stream,
    pub motivation: &'a Motivation,
    pub reach: &'a Reach,
    pub eyes: &'a Eyes,
    pub surroundings: &'a Surroundings,
    pub cared_by: &'a CaredBy,
    pub percept: &'a Percept,
    pub memory: &'a Memory,
    pub repertoire: &'a Repertoire,
    pub lexicon: &'a Lexicon,
    pub acquired: &'a Acquired,
    pub affordance: &'a Affordance,
    pub naming: &'a Naming,
    pub intent: &'a Intent,
    pub attempt: &'a Attempt,
    pub exchange: &'a Exchange,
    pub feedback: &'a Feedback,
    pub turns: &'a Turns,
    pub history: &'a History,
    pub waits: &'a Waits,
    pub verbs: Option<&'a Verbs>,
    pub workspace: Option<&'a Workspace>,
}

/// What a query reads of a robot: its entity and each component of [`RobotState`], in its
/// order (in two groups: a query reads at most 15 things at a time).
pub type RobotData = (
    Entity,
    (
        &'static RobotId,
        &'static Stream,
        &'static Motivation,
        &'static Reach,
        &'static Eyes,
        &'static Surroundings,
        &'static CaredBy,
        &'static Percept,
        &'static Memory,
        &'static Repertoire,
        &'static Lexicon,
        &'static Acquired,
    ),
    (
        &'static Affordance,
        &'static Naming,
        &'static Intent,
        &'static Attempt,
        &'static Exchange,
        &'static Feedback,
        &'static Turns,
        &'static History,
        &'static Waits,
        Option<&'static Verbs>,
        Option<&'static Workspace>,
    ),
);

impl<'a> RobotStateRef<'a> {
    /// A robot's state from what a query of `RobotData` read of it.
    pub fn from_item(item: QueryItem<'a, '_, RobotData>) -> Self {
        let (
            entity,
            (
                id,
                stream,
                motivation,
                reach,
                eyes,
                surroundings,
                cared_by,
                percept,
                memory,
                repertoire,
                lexicon,
                acquired,
            ),
            (
                affordance,
                naming,
                intent,
                attempt,
                exchange,
                feedback,
                turns,
                history,
                waits,
                verbs,
                workspace,
            ),
        ) = item;
        Self {
            entity,
            id,
            stream,
            motivation,
            reach,
            eyes,
            surroundings,
            cared_by,
            percept,
            memory,
            repertoire,
            lexicon,
            acquired,
            affordance,
            naming,
            intent,
            attempt,
            exchange,
            feedback,
            turns,
            history,
            waits,
            verbs,
            workspace,
        }
    }

    /// The state copied out.
    pub fn to_state(self) -> RobotState {
        RobotState {
            entity: self.entity,
            id: *self.id,
            stream: self.stream.clone(),
            motivation: *self.motivation,
            reach: *self.reach,
            eyes: self.eyes.clone(),
            surroundings: self.surroundings.clone(),
            cared_by: *self.cared_by,
            percept: *self.percept,
            memory: self.memory.clone(),
            repertoire: self.repertoire.clone(),
            lexicon: self.lexicon.clone(),
            acquired: self.acquired.clone(),
            affordance: self.affordance.clone(),
            naming: self.naming.clone(),
            intent: *self.intent,
            attempt: *self.attempt,
            exchange: *self.exchange,
            feedback: *self.feedback,
            turns: *self.turns,
            history: self.history.clone(),
            waits: *self.waits,
            verbs: self.verbs.cloned(),
            workspace: self.workspace.cloned(),
        }
    }
}

/// Spawns `robot` (its `entity` aside) with room for its `needs` need entities, so that
/// linking them moves nothing; a verb model comes with its test phase's commands and trials.
pub fn spawn_robot(world: &mut World, mut robot: RobotState, needs: usize) -> Entity {
    let extras = (robot.verbs.take(), robot.workspace.take());
    let mut entity = world.spawn((robot, Needs::with_capacity(needs)));
    add_extras(&mut entity, extras);
    entity.id()
}

/// Makes the empty entity `entity` the robot `robot` (its `entity` aside), as
/// [`spawn_robot`] does.
pub fn insert_robot(world: &mut World, entity: Entity, mut robot: RobotState, needs: usize) {
    let extras = (robot.verbs.take(), robot.workspace.take());
    let mut entity = world.entity_mut(entity);
    entity.insert((robot, Needs::with_capacity(needs)));
    add_extras(&mut entity, extras);
}

/// Gives a robot its verb model, with its test phase's commands and trials, and its rapier
/// scene, where it has them.
fn add_extras(entity: &mut EntityWorldMut, (verbs, workspace): (Option<Verbs>, Option<Workspace>)) {
    if let Some(workspace) = workspace {
        entity.insert(workspace);
    }
    if let Some(verbs) = verbs {
        entity.insert((verbs, Instructions::default(), Trials::default()));
    }
}
