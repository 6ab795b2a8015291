//! The validated form of a scenario, from which worlds are built.

use super::{Groups, Population, Robot, TableScope, Teachers, Tutors, VerbModel};
use crate::caregiver::{Phrasebook, PresenceSchedule};
#[cfg(doc)]
use crate::expression::Feeling;
use crate::kinematics::Body;
use crate::lexicon::{Dictionary, Gesture, WordId};
use crate::lms::Batch;
use crate::motion::Limb;
use crate::motion::Trajectory;
use crate::placement::{Place, Table};
use crate::stereo::ReachByEye;
use glam::{DVec3, Vec3};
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
    /// What robots see of the objects: their visual features, the same for every robot.
    pub sight: Sight,
    /// Agents per repetition, their pairing, the caregivers' capacity and memory, the table.
    pub population: Population,
    /// Robot parameters, as the scenario gives them.
    pub robot: Robot,
    /// Where objects can stand: every object's home (by object index), then where a give
    /// leaves an object in the caregiver's absence, then where takes put objects down.
    pub places: Vec<PlaceSetup>,
    /// The place a give leaves its object at when no hand is held out: it falls onto the
    /// table under where the hand would be.
    pub given: usize,
    /// The table under the objects' homes, reaching toward the body.
    pub table: Option<Table>,
    /// The robots' bodies: the scenario's `robot.body` first, then each other body a robot
    /// group has (see [`Setup::body_of`]).
    pub bodies: Vec<BodySetup>,
    /// The scenario's verb model, if it grounds verbs in the arm: with it the verb systems
    /// run; a robot's own model is [`Setup::verb_model_of`] (its group's, or this one).
    pub verb_model: Option<VerbModel>,
    /// The test phase's command for every (gesture, object), if there is a test phase.
    pub commands: Option<Phrasebook>,
    /// Caregiver parameters.
    pub caregiver: CaregiverParams,
    /// The conditions, in file order.
    pub conditions: Vec<ConditionSetup>,
    /// Which generation this setup's robots are, where the scenario has generations.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub generation: Option<Generation>,
    /// The robot and caregiver groups, where the population lists robot groups.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub groups: Option<Groups>,
    /// Robots of an earlier run as the caregivers; `None`: the virtual caregiver (and, in
    /// a generation after the first, the robots of the generation before).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tutors: Option<Arc<Tutors>>,
}

/// Where a setup stands in its scenario's generations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Generation {
    /// Its index: 0 learns from the virtual caregiver, every later one from the one before.
    pub index: u32,
    /// How many generations the scenario has (>= 2).
    pub count: u32,
    /// How the generation before's robots teach this one's.
    pub teachers: Teachers,
}

impl Setup {
    /// Where an object at `place` stands, root frame, metres.
    pub fn position(&self, place: Place) -> DVec3 {
        match place {
            Place::Known(p) => self.places[usize::from(p)].position.as_dvec3(),
            Place::Free(at) => Vec3::from(at).as_dvec3(),
        }
    }

    /// Whether gestures move objects: each table has one robot (on a table shared by several,
    /// objects stay at home, and one that is taken or given leaves it for `in_use_steps`).
    pub fn objects_move(&self) -> bool {
        self.population.robots == 1 || self.population.table == TableScope::PerRobot
    }

    /// Whether an object a robot obtains leaves its table for `in_use_steps` (> 0) steps: the
    /// only worlds whose objects hold an [`InUse`](crate::world::InUse), and whose robots
    /// contend for them.
    pub fn objects_leave_table(&self) -> bool {
        self.population.in_use_steps > 0
    }
}

/// A place an object can stand at (what a body reaches and sees of it is in [`BodySetup`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PlaceSetup {
    /// An object's centre there, root frame, metres.
    pub position: Vec3,
    /// The place a take from here puts the object down at: brought back toward the body in
    /// its lane, let go, on the table below.
    pub taken_to: u8,
}

/// A robot body as the world uses it: its arm, eyes and antennas, what it reaches and sees
/// of the scenario's places, and every gesture planned to every place.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodySetup {
    /// The body as the scenario names it: a bundled body's name or a URDF's path.
    pub name: String,
    /// Whether the arm can reach each place (inverse kinematics), by place index.
    pub reachable: Vec<bool>,
    /// Whether both cameras see each place (always, for a body without eyes), by place index.
    pub seen: Vec<bool>,
    /// The trajectory of every gesture to every place, indexed by [`BodySetup::plan_index`];
    /// `None` where the arm cannot make it.
    pub gestures: Vec<Option<Trajectory>>,
    /// The joint angles of each `gestures` entry as the verb model's targets, steps x joints.
    #[serde(skip)]
    pub targets: Vec<Option<Vec<f32>>>,
    /// The body and the arm that gestures and generated trajectories move.
    #[serde(skip)]
    pub limb: Option<Arc<(Body, Limb)>>,
    /// The antennas' trajectories, by [`Feeling`] index: (left, right) angles per step.
    #[serde(skip)]
    pub expressions: Option<[Vec<[f64; 2]>; 2]>,
    /// How the body judges by eye what is within reach (its head's cameras).
    #[serde(skip)]
    pub eyes: Option<ReachByEye>,
}

impl BodySetup {
    /// The index in `gestures` and `targets` of `gesture` made to place `place`.
    pub fn plan_index(&self, gesture: Gesture, place: usize) -> usize {
        let places = self.gestures.len() / Gesture::ALL.len();
        gesture as usize * places + place
    }

    /// `gesture` planned to place `place` (an object's home when `place` is its index).
    pub fn plan(&self, gesture: Gesture, place: usize) -> Option<&Trajectory> {
        self.gestures.get(self.plan_index(gesture, place))?.as_ref()
    }

    /// The verb model's target angles for `gestures` entry `t` (steps x joints), if made.
    pub fn target(&self, t: u16) -> Option<&[f32]> {
        self.targets.get(usize::from(t))?.as_deref()
    }
}

/// An object's fixed description.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ObjectSetup {
    /// Its name as a word.
    pub name: WordId,
    /// Index of the need it satisfies.
    pub affords: u8,
    /// Its home: where it stands at the start, robot's frame, metres.
    pub position: Vec3,
}

/// Every object's visual features, object-major (`stride` each), in object-index order.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Sight {
    /// Features per object (>= 1).
    pub stride: usize,
    /// The features.
    pub features: Vec<f32>,
    /// The same features as one batch, for scoring every object at once.
    #[serde(skip)]
    pub batch: Batch,
}

impl Sight {
    /// The sight of objects with `stride` features each, object-major in `features`.
    pub fn new(stride: usize, features: Vec<f32>) -> Self {
        let batch = Batch::new(stride, features.chunks_exact(stride.max(1)));
        Self {
            stride,
            features,
            batch,
        }
    }

    /// The features of object `object`.
    pub fn of(&self, object: u8) -> &[f32] {
        let start = usize::from(object) * self.stride;
        &self.features[start..start + self.stride]
    }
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
    /// Gestures of generation 0, where they differ from `gestures` (with generations).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub founder_gestures: Option<Vec<Gesture>>,
    /// The caregiver's presence over the run.
    pub presence: PresenceSchedule,
}
