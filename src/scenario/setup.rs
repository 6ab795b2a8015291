//! The validated form of a scenario, from which worlds are built.

use super::{Population, Robot, VerbModel};
use crate::caregiver::{Phrasebook, PresenceSchedule};
#[cfg(doc)]
use crate::expression::Feeling;
use crate::kinematics::Body;
use crate::lexicon::{Dictionary, Gesture, WordId};
use crate::motion::Arm;
use crate::motion::Trajectory;
use crate::stereo::ReachByEye;
use glam::Vec3;
use serde::Serialize;
use std::sync::Arc;

/// A validated scenario, shared read-only by every world of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Setup {
    /// Experiment name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Master seed.
    pub seed: u64,
    /// Repetitions per condition (>= 1).
    pub reps: u32,
    /// Iterations per robot (>= 1).
    pub iterations: u32,
    /// Moving-average window (1..=iterations).
    pub window: u32,
    /// Need names, by index.
    pub needs: Vec<String>,
    /// Every word of the scenario.
    pub dictionary: Dictionary,
    /// The proto-words' ids, in file order.
    pub proto_words: Vec<WordId>,
    /// The verb of each gesture, indexed by `Gesture as usize`.
    pub verbs: [WordId; 4],
    /// The objects, by index.
    pub objects: Vec<ObjectSetup>,
    /// Agents per repetition, their pairing, the caregivers' capacity and memory, the table.
    pub population: Population,
    /// Robot parameters, as the scenario gives them.
    pub robot: Robot,
    /// The trajectory of every gesture at every object, indexed by
    /// `gesture as usize * objects + object`; `None` where the arm cannot make it.
    pub gestures: Vec<Option<Trajectory>>,
    /// The joint angles of each `gestures` entry as the verb model's targets, steps x joints.
    #[serde(skip)]
    pub targets: Vec<Option<Vec<f32>>>,
    /// The robot's body and the arm that gestures and generated trajectories move.
    #[serde(skip)]
    pub limb: Option<Arc<(Body, Arm)>>,
    /// The antennas' trajectories, by [`Feeling`] index: (left, right) angles per step.
    #[serde(skip)]
    pub expressions: Option<[Vec<[f64; 2]>; 2]>,
    /// How the robots judge by eye what is within reach (their head's cameras).
    #[serde(skip)]
    pub eyes: Option<ReachByEye>,
    /// The verb model, if the scenario grounds verbs in the arm.
    pub verb_model: Option<VerbModel>,
    /// The test phase's command for every (gesture, object), if there is a test phase.
    pub commands: Option<Phrasebook>,
    /// Caregiver parameters.
    pub caregiver: CaregiverParams,
    /// The conditions, in file order.
    pub conditions: Vec<ConditionSetup>,
}

/// An object's fixed description.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObjectSetup {
    /// Its name as a word.
    pub name: WordId,
    /// Index of the need it satisfies.
    pub affords: u8,
    /// Whether the robot's arm can reach it (inverse kinematics to its position).
    pub reachable: bool,
    /// Visual features.
    pub features: Vec<f32>,
    /// Position in the robot's frame, metres.
    pub position: Vec3,
}

/// Caregiver parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CaregiverParams {
    /// Bandit h (>= 1).
    pub h: f32,
    /// Prior for a gesture's referent.
    pub gesture_prior: f32,
    /// Whether real names are understood.
    pub understands_names: bool,
    /// Whether a success is followed by the given object's name.
    pub names_objects: bool,
    /// Labels of every (gesture, object).
    pub phrases: Phrasebook,
}

/// One condition, validated.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConditionSetup {
    /// Name in the outputs.
    pub name: String,
    /// Stream key derived from the name: a condition keeps its random streams across files.
    pub key: u64,
    /// Gestures available besides speech.
    pub gestures: Vec<Gesture>,
    /// The caregiver's presence over the run.
    pub presence: PresenceSchedule,
}
