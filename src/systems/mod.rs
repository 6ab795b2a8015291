//! The systems of a world and its one schedule: the paper's Algorithm 1, stage by stage.
//!
//! [`schedule`] below is the loop, read top to bottom; each stage is a file of this module.
//! A system is an adapter: it reads components, calls a rule of the model modules
//! ([`crate::motivation`], [`crate::robot`], [`crate::caregiver`], ...), and writes components.
//! What goes beyond the paper's loop is gated in the schedule: populations (robots dealt to
//! caregivers anew, objects that leave the table and are contested), the verb model, and
//! placement (where gestures leave objects, and the caregiver putting them back), which runs
//! on every table with one robot, the paper's included, and not on a shared one.
//!
//! # Data between stages
//!
//! Each component a stage writes is read by later stages of the same iteration, or by the
//! next iteration. Where two stages write one component, it is because two agents act on
//! the same thing in turn:
//! - a robot's [`Stream`](crate::world::Stream) draws its need (Motivation), then its choice
//!   and aim (Decision), always in that order;
//! - its [`Memory`](crate::world::Memory) gains the row of a context met for the first time
//!   when it decides (Decision), and learns (Learning);
//! - where objects stand ([`Whereabouts`](crate::world::Whereabouts)), what the robot makes
//!   of them ([`Reach`](crate::world::Reach)) and its rapier scene
//!   ([`Workspace`](crate::world::Workspace)) change by its gesture (Action) and by its
//!   caregiver putting things back (Caregiver);
//! - a caregiver's [`Mind`](crate::world::Mind) and [`Attention`](crate::world::Attention)
//!   change when it answers (Caregiver, meeting a robot for the first time with a per-robot
//!   memory) and when it learns from the robot's antennas (Outcome).
//!
//! # Change ticks
//!
//! No system reads bevy's change ticks (there is no `Changed` or `Added` filter), so the
//! systems that write for every robot, caregiver or object at every step do so through
//! `bypass_change_detection`: marking every write would cost two stores and a branch each,
//! several times per robot and step. The rare writes (objects moved or put back, the rapier
//! scenes, the test phase) keep bevy's marking, which changes nothing either way.

// ECS queries name their components in one tuple; splitting them into aliases hides them.
#![allow(clippy::type_complexity)]

/// Runs `$body` on every item of `$query`: over the compute task pool when the world is large
/// (see [`crate::world::Threading`]), in order otherwise. `$body` may touch only its own
/// entity's components (and read others), so the result is the same either way.
macro_rules! each {
    ($threading:expr, $query:expr, $body:expr) => {
        if $threading.parallel {
            $query.par_iter_mut().for_each($body)
        } else {
            $crate::systems::in_order($query.iter_mut(), $body)
        }
    };
}

/// Calls `body` on every item of `items` in a `for` loop, which walks a query by its `next`:
/// bevy's `for_each` walks it by `fold`, which does not inline the body (a call per item).
#[inline(always)]
fn in_order<I: Iterator>(items: I, mut body: impl FnMut(I::Item)) {
    for item in items {
        body(item)
    }
}

mod action;
mod caregiver;
mod decision;
mod learning;
mod metrics;
mod motivation;
mod outcome;
mod perception;
mod prefetch;
mod tape;
mod testing;

pub use action::{act, place_objects};
pub use caregiver::{respond, tidy};
pub use decision::decide;
pub use learning::{hear_labels, learn};
pub use metrics::record;
pub use motivation::{advance_clock, draw_needs, redeal, update_presence};
pub use outcome::{claim_objects, observe, settle};
pub use perception::{perceive, see_table};
pub use tape::{tape_gesture, tape_step};
pub use testing::{execute_commands, finish_training, issue_commands};

use crate::replay::Tape;
use crate::scenario::Pairing;
use crate::verbs::Training;
use crate::world::{Clock, Rules};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};

/// The label of the per-iteration schedule.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Tick;

/// The stages of one iteration, run in this order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The clock advances, robots may be dealt to caregivers anew, caregivers come and go,
    /// needs are drawn.
    Motivation,
    /// Robots see their caregiver, what is on their table, and what is within reach.
    Perception,
    /// Robots pick a context row, a word or gesture, and a target.
    Decision,
    /// Gestures act on objects, which stay where the gestures leave them.
    Action,
    /// Caregivers hand over objects, label gestures, and put moved objects back.
    Caregiver,
    /// Contested objects go to one robot, rewards are settled, and caregivers learn from the
    /// robots' antennas and name what they gave.
    Outcome,
    /// Robots update their Q-values, perceptrons and lexicons, and their verb models.
    Learning,
    /// Iterations are recorded (and, for a replay, one robot's whole step).
    Metrics,
}

/// Builds the schedule of one iteration: every system in its stage, the stages chained.
pub fn schedule() -> Schedule {
    let mut schedule = Schedule::new(Tick);
    // Stages run one after another; the parallelism is inside the per-robot systems.
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.configure_sets(
        (
            Stage::Motivation,
            Stage::Perception,
            Stage::Decision,
            Stage::Action,
            Stage::Caregiver,
            Stage::Outcome,
            Stage::Learning,
            Stage::Metrics,
        )
            .chain(),
    );
    schedule.add_systems((
        (
            advance_clock,
            redeal.run_if(redeal_due),
            update_presence,
            draw_needs,
        )
            .chain()
            .in_set(Stage::Motivation),
        (see_table.run_if(objects_leave_table), perceive)
            .chain()
            .in_set(Stage::Perception),
        decide.in_set(Stage::Decision),
        (
            act,
            tape_gesture.run_if(resource_exists::<Tape>),
            place_objects.run_if(objects_move),
        )
            .chain()
            .in_set(Stage::Action),
        (respond, tidy.run_if(objects_move))
            .chain()
            .in_set(Stage::Caregiver),
        (claim_objects.run_if(objects_leave_table), settle, observe)
            .chain()
            .in_set(Stage::Outcome),
        (learn, hear_labels.run_if(has_verb_model))
            .chain()
            .in_set(Stage::Learning),
        (record, tape_step.run_if(resource_exists::<Tape>))
            .chain()
            .in_set(Stage::Metrics),
    ));
    schedule
}

/// The label of the test phase's schedule, run once after the iterations.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Testing;

/// Builds the test phase, for scenarios with a verb model: models that train at the end of
/// training do so, then caregivers give their commands and robots execute them.
pub fn test_schedule() -> Schedule {
    let mut schedule = Schedule::new(Testing);
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.add_systems(
        (
            finish_training.run_if(trains_at_end),
            (issue_commands, execute_commands)
                .chain()
                .run_if(has_test_phase),
        )
            .chain(),
    );
    schedule
}

/// Gate: robots are dealt to caregivers anew at this step (a population with
/// [`Pairing::Reshuffle`]).
pub fn redeal_due(rules: Res<Rules>, clock: Res<Clock>) -> bool {
    matches!(rules.setup.population.pairing,
        Pairing::Reshuffle { every } if every > 0 && clock.0.is_multiple_of(every))
}

/// Gate: objects a robot obtains leave its table for `in_use_steps` steps (> 0; a population
/// extension, mostly for robots sharing a table).
pub fn objects_leave_table(rules: Res<Rules>) -> bool {
    rules.setup.objects_leave_table()
}

/// Gate: gestures move objects, which the caregiver puts back (each table has one robot).
pub fn objects_move(rules: Res<Rules>) -> bool {
    rules.setup.objects_move()
}

/// Gate: robots ground verbs in their arm with a verb model.
pub fn has_verb_model(rules: Res<Rules>) -> bool {
    rules.setup.verb_model.is_some()
}

/// Gate: some robot's verb model trains once, at the end of training.
pub fn trains_at_end(rules: Res<Rules>) -> bool {
    (rules.setup).any_verb_model(|m| m.training == Training::AtEnd)
}

/// Gate: the scenario has a test phase of commands, and every robot an arm to execute them.
pub fn has_test_phase(rules: Res<Rules>) -> bool {
    let setup = &rules.setup;
    setup.commands.is_some() && setup.bodies.iter().all(|b| b.limb.is_some())
}
