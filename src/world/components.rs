//! Components of robots, their needs, objects and caregivers, and the world's resources.
//!
//! Every component is serde-serializable, a robot's rapier scene ([`Workspace`]) included, so
//! that a world's whole state can be written out and read back (see
//! [`snapshot`](crate::world::snapshot) and [`restore`](crate::world::restore)).

use crate::bandit::ContextualBandit;
use crate::caregiver::{CaregiverMemory, Label, PresenceSchedule, Stimulus};
use crate::expression::Feeling;
use crate::lexicon::{WordId, WordSet};
use crate::motion::Trajectory;
use crate::physics::Lab;
use crate::placement::Place;
use crate::rng::AgentRng;
use crate::robot::{Act, AffordanceNet, Arms, NamingNet};
use crate::scenario::{Robot, Setup};
use crate::teacher::Teacher;
use crate::verbs::{Command, Trial, VerbLearner};
use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;
use std::sync::Arc;

/// A robot's rapier scene, in `dynamic` physics only: its arm and its table's objects, and
/// the gestures planned to objects that physics left off the scenario's places.
#[derive(Component, Clone, Serialize, Deserialize)]
pub struct Workspace {
    /// The rapier scene (one robot scene).
    pub lab: Box<Lab>,
    /// By object index: every gesture (by `Gesture as usize`) planned to where the object
    /// stands, while it stands at a [`Place::Free`]; `None` where the arm cannot make it.
    pub plans: Vec<[Option<Trajectory>; 4]>,
}

impl PartialEq for Workspace {
    /// Equal when they serialize alike: rapier's sets do not compare, but everything they
    /// hold is in their serialized form.
    fn eq(&self, other: &Self) -> bool {
        match (ron::to_string(self), ron::to_string(other)) {
            (Ok(a), Ok(b)) => a == b,
            _ => false,
        }
    }
}

impl std::fmt::Debug for Workspace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Workspace")
            .field("scenes", &self.lab.scenes())
            .field("plans", &self.plans)
            .finish_non_exhaustive()
    }
}

/// Which repetition and which robot of it an entity is.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct RobotId {
    /// Repetition index, from 0.
    pub rep: u32,
    /// Robot index within the repetition, from 0.
    pub index: u32,
}

/// Which repetition and which caregiver of it an entity is.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct CaregiverId {
    /// Repetition index, from 0.
    pub rep: u32,
    /// Caregiver index within the repetition, from 0.
    pub index: u32,
}

/// Which repetition (and, on per-robot tables, which robot) an object belongs to and its
/// index on that table.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ObjectId {
    /// Repetition index, from 0.
    pub rep: u32,
    /// The robot whose own table it is on; `None` on a shared table.
    pub owner: Option<u32>,
    /// Object index (as in the scenario).
    pub index: u8,
}

/// An agent's own random stream, derived from (seed, condition, repetition, role, index).
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stream(pub AgentRng);

/// The robot's motivation: the need it is trying to satisfy, if one is active.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Motivation {
    /// Index of the active need.
    pub active: Option<u8>,
}

impl Motivation {
    /// The drive of this robot's need `need`.
    pub fn drive(&self, need: Need) -> Drive {
        Drive(if self.active == Some(need.index) {
            1.0
        } else {
            0.0
        })
    }
}

/// A need entity's link to its robot.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[relationship(relationship_target = Needs)]
pub struct NeedOf(pub Entity);

/// A robot's need entities, in need-index order.
#[derive(Component, Debug, PartialEq, Eq, Serialize)]
#[relationship_target(relationship = NeedOf)]
pub struct Needs(Vec<Entity>);

/// Which need of the motivation space a need entity is.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Need {
    /// Need index (as in the scenario).
    pub index: u8,
}

/// A need's drive level: 1 while it is its robot's active need, 0 otherwise. It follows from
/// the robot's [`Motivation`] (see [`Motivation::drive`]), so it is not stored on the need.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Drive(pub f32);

/// The robot's body as far as reaching goes: which objects of its table its arm can reach
/// where they stand (found by inverse kinematics of the scenario's URDF), and which it
/// judges by eye to be within reach (its stereo estimate at the first look, and again
/// whenever an object moves).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Reach {
    /// Bit i set: both cameras see object i where it stands (an unseen object is never the
    /// target of a gesture).
    pub seen: u64,
    /// Bit i set: the robot judges object i within reach (it sees it, and its estimated
    /// position is within the arm's reach from the shoulder).
    pub judged: u64,
    /// Bit i set: object i is within the arm's reach at its place.
    pub reachable: u64,
    /// Bit i set: object i is away from its home. Clear exactly where the object's
    /// [`Whereabouts`] is its home (`Place::Known(i)`): every write of one writes the other.
    pub away: u64,
}

/// The robot's eyes: the stream of their image noise, and what they judged of the objects'
/// homes at the first look (the robot remembers its table).
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Eyes {
    /// Draws the pixel noise of each look.
    pub rng: AgentRng,
    /// Bit i set: the home of object i looked within reach.
    pub homes: u64,
}

/// The objects on the robot's table, in object-index order.
#[derive(Component, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Surroundings(pub SmallVec<[Entity; 8]>);

/// A robot's link to the caregiver attending it.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[relationship(relationship_target = Wards)]
pub struct CaredBy(pub Entity);

/// The robots a caregiver attends, in spawn order.
#[derive(Component, Debug, PartialEq, Eq, Serialize)]
#[relationship_target(relationship = CaredBy)]
pub struct Wards(Vec<Entity>);

/// What the robot perceives: the caregiver's presence and which objects are within reach.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Percept {
    /// Whether the caregiver is there.
    pub caregiver_present: bool,
    /// Bit i set: object i is on the table (not off it with another robot).
    pub on_table: u64,
    /// Bit i set: object i is on the table and judged within reach.
    pub within_reach: u64,
}

/// The robot's bandit memory: a Q-row per context, a column per arm.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Memory(pub ContextualBandit);

/// The robot's arms, one per Q-table column: proto-words, gestures, then acquired nouns.
#[derive(Component, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Repertoire(pub Arms);

/// The grounded words the robot has acquired (nouns and verbs).
#[derive(Component, Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Lexicon(pub WordSet);

/// When the robot acquired each word of its [`Lexicon`]: (its turn, 1-based; the word), in
/// the order acquired (words of one turn in id order).
#[derive(Component, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Acquired(pub Vec<(u32, WordId)>);

/// The affordance perceptron: visual features -> need satisfied.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Affordance(pub AffordanceNet);

/// The naming perceptron: visual features -> word.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Naming(pub NamingNet);

/// This iteration's decision.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Intent {
    /// Q-table row of the context.
    pub row: u16,
    /// Chosen arm.
    pub arm: u16,
    /// What the robot does.
    pub act: Act,
}

/// The physical result of this iteration's act.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Attempt {
    /// Whether a gesture's target was within reach (true for gestures that need none).
    pub reached: bool,
    /// The object the robot got by itself (a successful take).
    pub taken: Option<u8>,
    /// The gesture's trajectory, an index into its body's `gestures` table.
    pub trajectory: Option<u16>,
}

/// What passed between the robot and its caregiver this iteration.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Exchange {
    /// The caregiver's bandit key, when it chose what to give by its bandit.
    pub stimulus: Option<Stimulus>,
    /// The object the caregiver handed over.
    pub given: Option<u8>,
    /// The caregiver's label for the robot's gesture.
    pub label: Option<Label>,
    /// The caregiver was busy: the robot's turn did not happen and it asks again.
    pub waiting: bool,
}

/// The outcome of this iteration, shown by the antennas, and the name the caregiver said
/// after a success.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Feedback {
    /// The object the robot ended up with.
    pub obtained: Option<u8>,
    /// The reward of the iteration.
    pub reward: f32,
    /// Whether the active need was satisfied (antennas: happy; otherwise frustrated).
    pub satisfied: bool,
    /// What the antennas showed, its trajectory in the setup's `expressions` (none while
    /// waiting for the caregiver).
    pub shown: Option<Feeling>,
    /// The object the caregiver named after the success, and the word it said for it.
    pub name_heard: Option<(u8, WordId)>,
}

/// One iteration of a robot's life, for the metrics: one byte, the active need (fewer than
/// 128; a scenario has at most 26) with whether it was satisfied in the top bit, so that a
/// run's histories stay small; the reward follows from whether the need was satisfied
/// ([`Step::reward`]). It serializes as its two fields.
#[derive(Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "StepFields", try_from = "StepFields")]
pub struct Step(u8);

/// A [`Step`]'s fields, as it is written and read (under the name `Step`).
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
#[serde(rename = "Step")]
struct StepFields {
    need: u8,
    satisfied: bool,
}

/// The top bit of a [`Step`]: the need was satisfied.
const SATISFIED: u8 = 0x80;

impl Step {
    /// A step whose active need was `need` (below 128: scenarios are refused past 26 needs,
    /// states past 127), satisfied or not.
    pub fn new(need: u8, satisfied: bool) -> Self {
        debug_assert!(need < SATISFIED, "need {need} does not fit a step");
        Step(need | if satisfied { SATISFIED } else { 0 })
    }

    /// The active need.
    pub fn need(self) -> u8 {
        self.0 & !SATISFIED
    }

    /// Whether it was satisfied.
    pub fn satisfied(self) -> bool {
        self.0 & SATISFIED != 0
    }

    /// The reward the robot got, under its scenario's rewards `robot`.
    pub fn reward(self, robot: &Robot) -> f32 {
        robot.reward(self.satisfied())
    }
}

impl From<Step> for StepFields {
    fn from(step: Step) -> Self {
        StepFields {
            need: step.need(),
            satisfied: step.satisfied(),
        }
    }
}

impl TryFrom<StepFields> for Step {
    type Error = String;

    fn try_from(f: StepFields) -> Result<Self, String> {
        if f.need < SATISFIED {
            Ok(Step::new(f.need, f.satisfied))
        } else {
            Err(format!("need {} of a step is not below 128", f.need))
        }
    }
}

impl std::fmt::Debug for Step {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        (f.debug_struct("Step"))
            .field("need", &self.need())
            .field("satisfied", &self.satisfied())
            .finish()
    }
}

impl crate::packed::Pack for Step {
    // Two bytes, the need and the truth value, as checkpoints of format version 8 hold them.
    const SIZE: usize = 2;

    fn pack(&self, out: &mut [u8]) {
        out.copy_from_slice(&[self.need(), u8::from(self.satisfied())]);
    }

    fn unpack(bytes: &[u8]) -> Option<Self> {
        match *bytes {
            [need, satisfied @ (0 | 1)] if need < SATISFIED => {
                Some(Step::new(need, satisfied == 1))
            }
            _ => None,
        }
    }
}

/// The turns the robot has had: iterations in which it acted and was not left waiting. A
/// robot has `iterations` turns, then idles.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Turns(pub u32);

/// Steps the robot spent waiting for a busy caregiver.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Waits(pub u32);

/// The robot's iterations so far.
#[derive(Component, Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct History(#[serde(with = "crate::packed")] pub Vec<Step>);

/// An object's name, in its world state; the entity holds none (see [`Features`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct ObjectName(pub WordId);

/// An object's visual features, as the scenario gives them (the paper's six held inline), in
/// its world state. What an object is (its name, features and the need it affords) is the
/// scenario's, the same on every table, so an object entity holds none of it: systems read
/// the scenario's [`Sight`](crate::scenario::Sight), and a snapshot fills these in from it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Features(pub SmallVec<[f32; 6]>);

/// The need an object satisfies, in its world state; the entity holds none (see
/// [`Features`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Affords(pub u8);

/// Who has an object off the table, and until when: only where objects leave the table
/// (`in_use_steps > 0`) does an object entity hold one.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct InUse {
    /// The robot that has it (by id: it may be another process's, see [`super::Link`]).
    pub by: Option<RobotId>,
    /// First step at which it is back on the table.
    pub until: u32,
    /// This step's strongest claim on it (the lowest robot id wins), cleared by the same
    /// system once the object has gone to it.
    pub claim: Option<RobotId>,
}

/// Where an object stands now: at its home, where a gesture left it, or where physics did.
#[derive(Component, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Whereabouts(pub Place);

/// The caregiver's memory: its bandit, shared by its robots or one per robot.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mind(pub CaregiverMemory);

/// A robot of the generation before, playing this caregiver's part with only what it
/// learned; a caregiver without one is the virtual caregiver.
#[derive(Component, Clone, Debug, PartialEq)]
pub struct Tutor(pub Arc<Teacher>);

/// Whom the caregiver answers next, and how much it has answered.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Attention {
    /// Slot in its `Wards` of the robot to consider first at the next step.
    pub next: u32,
    /// Requests answered so far.
    pub served: u64,
    /// Most requests answered in one step.
    pub peak: u32,
    /// Objects handed over from memory for a heard word (not a real name it understands).
    pub from_memory: u64,
    /// Of those, the ones its memory held a meaning for (a positive value) that failed the
    /// robot: the word meant something else to this robot, or to it now.
    pub misled: u64,
}

/// Whether the caregiver is there now, and when it will be.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Attendance {
    /// The schedule.
    pub schedule: PresenceSchedule,
    /// Presence at the current iteration.
    pub present: bool,
}

/// The common clock: the iteration being played (1-based; 0 before the first).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Clock(pub u32);

/// How per-robot systems walk their robots; set when the world is large enough for each to
/// pay (results are the same either way).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Threading {
    /// Run per-robot systems in parallel.
    pub parallel: bool,
    /// Hint the cache to fetch the robots a system reaches next: worth it where the robots'
    /// state does not fit in cache.
    pub prefetch: bool,
}

/// The validated scenario and the condition this world plays.
#[derive(Resource, Clone, Debug)]
pub struct Rules {
    /// The scenario.
    pub setup: Arc<Setup>,
    /// Index of the condition in `setup.conditions`.
    pub condition: usize,
}

/// A robot's verb model and the demonstrations (labelled gestures) it has heard.
#[derive(Component, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verbs(pub VerbLearner);

/// The commands the robot's caregiver gives it in the test phase.
#[derive(Component, Clone, Debug, Default, PartialEq, Serialize)]
pub struct Instructions(pub Vec<Command>);

/// What the robot made of each command of the test phase.
#[derive(Component, Clone, Debug, Default, PartialEq, Serialize)]
pub struct Trials(pub Vec<Trial>);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_history_packs_two_bytes_a_step_and_refuses_a_third_truth_value() {
        let steps = [(2, true), (0, false)];
        let history = History(
            (steps.iter())
                .map(|&(need, satisfied)| Step::new(need, satisfied))
                .collect(),
        );
        let bytes = postcard::to_allocvec(&history).unwrap();
        assert_eq!(bytes, [4, 2, 1, 0, 0]);
        assert_eq!(postcard::from_bytes::<History>(&bytes).unwrap(), history);
        assert!(postcard::from_bytes::<History>(&[2, 0, 2]).is_err());
        assert!(postcard::from_bytes::<History>(&[3, 0, 1, 0]).is_err());
        let text = ron::to_string(&history).unwrap();
        assert_eq!(text, "([(need:2,satisfied:true),(need:0,satisfied:false)])");
        assert_eq!(ron::from_str::<History>(&text).unwrap(), history);
        assert!(ron::from_str::<History>("([(need:128,satisfied:false)])").is_err());
        assert!(postcard::from_bytes::<History>(&[2, 128, 0]).is_err());
    }

    #[test]
    fn a_step_holds_any_need_below_128_and_its_outcome_in_one_byte() {
        assert_eq!(std::mem::size_of::<Step>(), 1);
        for need in 0..128 {
            for satisfied in [false, true] {
                let step = Step::new(need, satisfied);
                assert_eq!((step.need(), step.satisfied()), (need, satisfied));
            }
        }
    }
}
