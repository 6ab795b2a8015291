//! The one schedule of a world: ordered stages, each a set of systems.

use crate::systems;
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};

/// The label of the per-iteration schedule.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Tick;

/// The stages of one iteration, run in this order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stage {
    /// The clock advances, robots are re-paired with caregivers (if the scenario says so),
    /// caregivers come and go, needs are drawn.
    Motivation,
    /// Robots see the caregiver and what is within reach.
    Perception,
    /// Robots pick a context row, a word or gesture, and a target.
    Decision,
    /// Gestures act on objects, which stay where the gestures leave them.
    Action,
    /// Caregivers hand over objects, label gestures, and put moved objects back.
    Caregiver,
    /// Contested objects are settled, rewards too, and caregivers learn from the robots'
    /// feedback.
    Outcome,
    /// Robots update their Q-values, perceptrons and lexicons, and hear labels for their
    /// verb models.
    Learning,
    /// Iterations are recorded.
    Metrics,
}

/// Builds the schedule: every system in its stage, the stages chained.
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
            systems::advance_clock,
            systems::repair,
            systems::update_presence,
            systems::draw_needs,
        )
            .chain()
            .in_set(Stage::Motivation),
        systems::perceive.in_set(Stage::Perception),
        systems::decide.in_set(Stage::Decision),
        (systems::act, systems::place_objects)
            .chain()
            .in_set(Stage::Action),
        (systems::respond, systems::tidy)
            .chain()
            .in_set(Stage::Caregiver),
        (systems::claim_objects, systems::settle, systems::observe)
            .chain()
            .in_set(Stage::Outcome),
        (systems::learn, systems::hear_labels)
            .chain()
            .in_set(Stage::Learning),
        systems::record.in_set(Stage::Metrics),
    ));
    schedule
}

/// The label of the test phase's schedule, run once after the iterations.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Testing;

/// Builds the test phase: verb models that train at the end of training do so, then
/// caregivers give their commands and robots execute them.
pub fn test_schedule() -> Schedule {
    let mut schedule = Schedule::new(Testing);
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.add_systems(
        (
            systems::finish_training,
            systems::issue_commands,
            systems::execute_commands,
        )
            .chain(),
    );
    schedule
}
