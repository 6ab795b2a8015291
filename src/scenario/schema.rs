//! The RON schema users write: one [`Scenario`] and its sections, every field the paper
//! leaves open with its default (`scenarios/README.md` documents each one with its unit).

use crate::lexicon::Gesture;
use crate::physics::{Dynamics, Physics};
use crate::verbs::Training;
use serde::{Deserialize, Serialize};

/// One experiment: a world (needs, words, objects, agents) and the conditions to compare.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name of the experiment; the default output folder is `runs/<name>`.
    pub name: String,
    /// Free text shown by `motorlex check`.
    #[serde(default)]
    pub description: String,
    /// Master seed of every random stream.
    #[serde(default = "defaults::seed")]
    pub seed: u64,
    /// Repetitions of each condition (>= 1).
    #[serde(default = "defaults::reps")]
    pub reps: i64,
    /// Iterations per robot and repetition (one word or gesture and its reward each).
    pub iterations: i64,
    /// Moving-average window m of Eq. 4, in iterations (1..=iterations).
    #[serde(default = "defaults::window")]
    pub window: i64,
    /// The robot's needs (the motivation space), e.g. thirst, hunger, boredom.
    pub needs: Vec<String>,
    /// The innate proto-words the robot can babble.
    pub proto_words: Vec<String>,
    /// The objects on the table.
    pub objects: Vec<Object>,
    /// How many agents each repetition's world holds.
    #[serde(default)]
    pub population: Population,
    /// The robots' learning and body parameters.
    #[serde(default)]
    pub robot: Robot,
    /// The caregivers' habits.
    #[serde(default)]
    pub caregiver: Caregiver,
    /// The conditions compared (at least one).
    pub conditions: Vec<Condition>,
    /// A grid of values for some fields: every combination is run, as a point of its own.
    #[serde(default)]
    pub sweep: Vec<Axis>,
    /// The verb model (the paper's seq2seq LSTM); absent, verbs are counted but not grounded
    /// in the arm.
    #[serde(default)]
    pub verb_model: Option<VerbModel>,
    /// A test phase after the iterations, in which the caregiver gives commands; needs
    /// `verb_model`.
    #[serde(default)]
    pub test_phase: Option<TestPhase>,
    /// Checkpoints of the run (`run --checkpoint-*` flags override it); absent, none.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub checkpoint: Option<CheckpointPolicy>,
    /// Generations of robots, each after the first taught by robots of the one before;
    /// absent, one generation with the virtual caregiver.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub generations: Option<Generations>,
}

/// Generations of robots: generation 0 learns from the virtual caregiver, and every robot of
/// a later generation from robots of the one before, each playing the caregiver's part with
/// only what it learned (see [`crate::teacher`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Generations {
    /// Generations run, generation 0 included (2..=1000).
    pub count: u32,
    /// How the robots of a generation are dealt, as caregivers, to the next one's robots.
    #[serde(default)]
    pub teachers: Teachers,
}

/// How the robots of one generation teach the robots of the next, within each repetition.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Teachers {
    /// Robot i of a generation teaches robot i of the next, for the whole run.
    #[default]
    OneEach,
    /// Each of the first `robots / learners` robots of a generation teaches a block of
    /// `learners` consecutive robots of the next, for the whole run.
    Shared {
        /// Learners per teacher (>= 1, dividing `population.robots`).
        learners: u32,
    },
    /// Robot i of a generation teaches, and every `every` steps a repetition's learners are
    /// shuffled and dealt to its teachers again, one each.
    Redealt {
        /// Steps between two re-dealings (>= 1).
        every: u32,
    },
}

/// How often a run writes its whole state, and how.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CheckpointPolicy {
    /// Steps between checkpoints (>= 1).
    pub every: u64,
    /// `last` (default) or `all`.
    #[serde(default)]
    pub keep: crate::checkpoint::Keep,
    /// `bin` (default) or `ron`.
    #[serde(default)]
    pub format: crate::checkpoint::Format,
}

/// The verb model's sizes and training.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VerbModel {
    /// Hidden units of the encoder and the decoder LSTM (1..=256).
    pub hidden: u32,
    /// Adam's step size (> 0).
    pub learning_rate: f32,
    /// Largest global gradient norm per step; larger ones are scaled down (0: none).
    pub clip: f32,
    /// Adam steps per training (>= 1): on one demonstration when online, else on all of them
    /// as one batch.
    pub epochs: u32,
    /// When the model trains: `AtEnd` of the training phase, `Online` after each label, or
    /// `Every(n)` labels.
    pub training: Training,
}

impl VerbModel {
    /// The model in a few words: `32 hidden, 2000 epochs AtEnd, learning rate 0.01, clip 1`.
    pub fn summary(&self) -> String {
        format!(
            "{} hidden, {} epochs {:?}, learning rate {}, clip {}",
            self.hidden, self.epochs, self.training, self.learning_rate, self.clip
        )
    }
}

impl Default for VerbModel {
    fn default() -> Self {
        Self {
            hidden: 32,
            learning_rate: 0.01,
            clip: 1.0,
            epochs: 2000,
            training: Training::AtEnd,
        }
    }
}

/// The test phase: the caregiver asks for every gesture the robot can name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TestPhase {
    /// A command, `{verb}` and `{object}` replaced like the label's, e.g. "{verb} the
    /// {object}"; single-word commands are the verb or the noun alone.
    pub command: String,
}

impl Default for TestPhase {
    fn default() -> Self {
        Self {
            command: "{verb} the {object}".to_owned(),
        }
    }
}

/// One axis of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The field, e.g. `population.capacity` (see [`FIELDS`](crate::scenario::sweep::FIELDS)).
    pub field: String,
    /// Its values, in order: numbers, `true`/`false` or names, as the field takes.
    pub values: Vec<AxisValue>,
}

/// A value of a sweep axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "a sweep value is a number, true or false, or a name"
)]
pub enum AxisValue {
    /// A flag, for a field that is `true` or `false`.
    Flag(bool),
    /// A number, for a numeric field.
    Number(f64),
    /// A name, for a field that is one of a few words (e.g. `Shared`).
    Name(String),
}

impl std::fmt::Display for AxisValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AxisValue::Flag(b) => write!(f, "{b}"),
            AxisValue::Number(x) => write!(f, "{x}"),
            AxisValue::Name(n) => f.write_str(n),
        }
    }
}

/// An object: what it looks like, what it is good for, where it stands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    /// Its real name, the word the caregiver uses (a noun).
    pub name: String,
    /// The need it satisfies (one of `needs`).
    pub affords: String,
    /// Visual features the robot extracts (same length for every object, finite).
    pub features: Vec<f32>,
    /// Position in the robot's frame, metres (x forward, y left, z up).
    pub position: (f32, f32, f32),
}

/// Agents per repetition: robots are dealt to caregivers in consecutive, even blocks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Population {
    /// Robots per repetition (>= 1).
    pub robots: u32,
    /// Caregivers per repetition (1..=robots).
    pub caregivers: u32,
    /// Whether a caregiver keeps one memory of what words mean for all the robots it attends
    /// or one per robot.
    pub memory: MemoryScope,
    /// Requests a caregiver answers per time step (0: no limit); a robot whose caregiver is
    /// busy waits for the next step.
    pub capacity: u32,
    /// Who attends to whom over time.
    pub pairing: Pairing,
    /// Whether each robot has its own copy of the objects or a repetition's robots share one
    /// table.
    pub table: TableScope,
    /// Steps an object a robot obtained stays with it before it is back on the table
    /// (0: it never leaves the table, and sharing it takes nothing from the others).
    pub in_use_steps: u32,
    /// Groups of robots that differ from the scenario's `robot`, in robot order (their counts
    /// add up to `robots`); empty: every robot is as `robot` says.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub robot_groups: Vec<RobotGroup>,
    /// Groups of caregivers, each with its own habits and the robot groups it attends (their
    /// counts add up to `caregivers`); empty: every caregiver attends every robot group.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub caregiver_groups: Vec<CaregiverGroup>,
}

/// Robots that differ from the scenario's `robot` in the fields given here (`None`: as
/// `robot` says, the condition's gestures, or the scenario's `verb_model`).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotGroup {
    /// Its name in the outputs (unique among robot groups).
    pub name: String,
    /// Robots of the group per repetition (>= 1).
    pub count: u32,
    /// The gestures its robots can make, in every condition (`Some([])`: words only).
    pub gestures: Option<Vec<Gesture>>,
    /// As `robot.babbles`.
    pub babbles: Option<u32>,
    /// As `robot.h`.
    pub h: Option<f32>,
    /// As `robot.epsilon`.
    pub epsilon: Option<f32>,
    /// As `robot.initial_q`.
    pub initial_q: Option<(f32, f32)>,
    /// As `robot.new_word_q`.
    pub new_word_q: Option<f32>,
    /// As `robot.reward_success`.
    pub reward_success: Option<f32>,
    /// As `robot.reward_failure`.
    pub reward_failure: Option<f32>,
    /// As `robot.name_credit`.
    pub name_credit: Option<bool>,
    /// As `robot.affordance_rate`.
    pub affordance_rate: Option<f32>,
    /// As `robot.naming_rate`.
    pub naming_rate: Option<f32>,
    /// As `robot.body`: its robots' own body, a bundled body's name or a URDF's path
    /// relative to the scenario file.
    pub body: Option<String>,
    /// As `robot.arm_tip`, in the group's body.
    pub arm_tip: Option<String>,
    /// As `robot.gripper`, in the group's body.
    pub gripper: Option<String>,
    /// As `robot.cameras`, in the group's body.
    pub cameras: Option<(String, String)>,
    /// As `robot.antennas`, in the group's body.
    pub antennas: Option<(String, String)>,
    /// Its robots' own verb model, in place of the scenario's `verb_model` (which it needs).
    pub verb_model: Option<VerbModel>,
}

impl RobotGroup {
    /// The robot parameters of this group: `base` with the group's fields set.
    pub fn robot(&self, base: &Robot) -> Robot {
        let mut r = base.clone();
        let set = |to: &mut f32, from: Option<f32>| *to = from.unwrap_or(*to);
        r.babbles = self.babbles.unwrap_or(r.babbles);
        set(&mut r.h, self.h);
        set(&mut r.epsilon, self.epsilon);
        r.initial_q = self.initial_q.unwrap_or(r.initial_q);
        set(&mut r.new_word_q, self.new_word_q);
        set(&mut r.reward_success, self.reward_success);
        set(&mut r.reward_failure, self.reward_failure);
        r.name_credit = self.name_credit.unwrap_or(r.name_credit);
        set(&mut r.affordance_rate, self.affordance_rate);
        set(&mut r.naming_rate, self.naming_rate);
        let name = |to: &mut String, from: &Option<String>| {
            if let Some(from) = from {
                to.clone_from(from);
            }
        };
        name(&mut r.body, &self.body);
        name(&mut r.arm_tip, &self.arm_tip);
        name(&mut r.gripper, &self.gripper);
        r.cameras = self.cameras.clone().unwrap_or(r.cameras);
        r.antennas = self.antennas.clone().unwrap_or(r.antennas);
        r
    }

    /// The `robot` fields this group sets, each with its value as text, in field order.
    pub fn fields_set(&self) -> Vec<(&'static str, String)> {
        [
            ("babbles", shown(self.babbles)),
            ("h", shown(self.h)),
            ("epsilon", shown(self.epsilon)),
            ("initial_q", self.initial_q.map(|q| format!("{q:?}"))),
            ("new_word_q", shown(self.new_word_q)),
            ("reward_success", shown(self.reward_success)),
            ("reward_failure", shown(self.reward_failure)),
            ("name_credit", shown(self.name_credit)),
            ("affordance_rate", shown(self.affordance_rate)),
            ("naming_rate", shown(self.naming_rate)),
            ("body", self.body.clone()),
            ("arm_tip", self.arm_tip.clone()),
            ("gripper", self.gripper.clone()),
            ("cameras", self.cameras.as_ref().map(|c| format!("{c:?}"))),
            ("antennas", self.antennas.as_ref().map(|a| format!("{a:?}"))),
            (
                "verb_model",
                self.verb_model.as_ref().map(VerbModel::summary),
            ),
        ]
        .into_iter()
        .filter_map(|(field, value)| Some((field, value?)))
        .collect()
    }
}

impl CaregiverGroup {
    /// The `caregiver` habits this group sets, each with its value as text, in field order.
    pub fn habits_set(&self) -> Vec<(&'static str, String)> {
        [
            ("h", shown(self.h)),
            ("gesture_prior", shown(self.gesture_prior)),
            ("understands_names", shown(self.understands_names)),
            ("names_objects", shown(self.names_objects)),
        ]
        .into_iter()
        .filter_map(|(field, value)| Some((field, value?)))
        .collect()
    }
}

/// A field a group may set, as text where it does.
fn shown(value: Option<impl std::fmt::Display>) -> Option<String> {
    value.map(|v| v.to_string())
}

/// Caregivers with their own habits, presence and load, and the robot groups they attend
/// (`None`: as `caregiver`, `population` or the condition say).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CaregiverGroup {
    /// Its name in the outputs (unique among caregiver groups).
    pub name: String,
    /// Caregivers of the group per repetition (1..=the robots it attends).
    pub count: u32,
    /// The robot groups it attends, by name: their robots are dealt to its caregivers (and,
    /// with `Reshuffle`, re-dealt among them). Each robot group is attended by one group.
    pub attends: Vec<String>,
    /// As `caregiver.h`.
    pub h: Option<f32>,
    /// As `caregiver.gesture_prior`.
    pub gesture_prior: Option<f32>,
    /// As `caregiver.understands_names`.
    pub understands_names: Option<bool>,
    /// As `caregiver.names_objects`.
    pub names_objects: Option<bool>,
    /// As `population.capacity`.
    pub capacity: Option<u32>,
    /// As `population.memory`.
    pub memory: Option<MemoryScope>,
    /// Whether its caregivers are there at iteration 1, in every condition (with `presence`;
    /// `None`: present, if `presence` is given).
    pub initially_present: Option<bool>,
    /// When its caregivers leave and come back, in every condition (`None`: as the
    /// condition says, unless `initially_present` is given).
    pub presence: Option<Vec<Presence>>,
}

/// Whose objects are on a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TableScope {
    /// One table per repetition: an object a robot obtained is gone for the others while in use.
    Shared,
    /// Every robot has its own copy of every object.
    PerRobot,
}

/// Who attends to whom over time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Pairing {
    /// The same blocks of robots per caregiver for the whole run.
    Fixed,
    /// Every `every` steps of the clock the robots of each repetition are shuffled and dealt
    /// to its caregivers again, in even blocks.
    Reshuffle {
        /// Steps between two re-pairings (>= 1).
        every: u32,
    },
}

impl Default for Population {
    fn default() -> Self {
        Self {
            robots: 1,
            caregivers: 1,
            memory: MemoryScope::Shared,
            capacity: 0,
            pairing: Pairing::Fixed,
            table: TableScope::Shared,
            in_use_steps: 0,
            robot_groups: Vec::new(),
            caregiver_groups: Vec::new(),
        }
    }
}

/// Whose words a caregiver's memory holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum MemoryScope {
    /// One memory for all its robots: robots that mean different things by one proto-word
    /// interfere.
    Shared,
    /// One memory per robot.
    PerRobot,
}

/// The robot's parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Robot {
    /// The robot's body: a body compiled into the binary (`"reachy_arm"`, the Reachy-like
    /// body of `assets/reachy_arm.urdf`, or `"reachy_short_arm"`), or else the path of a URDF
    /// file, relative to the scenario file. Objects' positions are in its root frame; an object its arm cannot reach
    /// (inverse kinematics) cannot be held, given or taken.
    pub body: String,
    /// The link at the end of the arm that gestures move.
    pub arm_tip: String,
    /// The arm's gripper joint.
    pub gripper: String,
    /// Samples per gesture trajectory (>= 2).
    pub trajectory_steps: u32,
    /// The head's two camera links (left, right): the robot judges reach from their images.
    pub cameras: (String, String),
    /// Pixel noise (sd) of each camera image coordinate.
    pub pixel_noise: f64,
    /// The two antenna joints (left, right) that show satisfaction or frustration.
    pub antennas: (String, String),
    /// How gestures move things: `kinematic` (exactly as planned) or `dynamic` (rapier3d).
    pub physics: Physics,
    /// Parameters of `dynamic` physics.
    pub dynamics: Dynamics,
    /// Proto-words each robot is born with: its own random draw of this many from
    /// `proto_words` (0..=proto_words; 0: all of them, the same for every robot).
    pub babbles: u32,
    /// The bandit's h of Eq. 2 (>= 1): values converge to h times the reward.
    pub h: f32,
    /// Probability of a uniformly random word or gesture instead of the greedy one (0..=1).
    pub epsilon: f32,
    /// Initial Q-values of the first context, drawn uniformly in [min, max).
    pub initial_q: (f32, f32),
    /// Q-value of a newly acquired word in every context.
    pub new_word_q: f32,
    /// Reward when the obtained object satisfies the active need.
    pub reward_success: f32,
    /// Reward otherwise (wrong object, nothing obtained).
    pub reward_failure: f32,
    /// Whether a name heard after a success inherits the credit of the word or gesture that
    /// obtained the object (the robot adopts the caregiver's word for what it asked).
    pub name_credit: bool,
    /// LMS learning rate ε of the affordance perceptron (features -> need), Eq. 1.
    pub affordance_rate: f32,
    /// LMS learning rate ε of the naming perceptron (features -> word), Eq. 1.
    pub naming_rate: f32,
}

impl Robot {
    /// The reward of an iteration: `reward_success` if it satisfied the active need,
    /// `reward_failure` otherwise.
    pub fn reward(&self, satisfied: bool) -> f32 {
        if satisfied {
            self.reward_success
        } else {
            self.reward_failure
        }
    }
}

impl Default for Robot {
    fn default() -> Self {
        Self {
            body: super::bodies::REACHY_ARM.to_owned(),
            arm_tip: "right_tip".to_owned(),
            gripper: "r_gripper".to_owned(),
            trajectory_steps: 50,
            cameras: ("left_camera".to_owned(), "right_camera".to_owned()),
            pixel_noise: 0.5,
            antennas: ("l_antenna_joint".to_owned(), "r_antenna_joint".to_owned()),
            physics: Physics::Kinematic,
            dynamics: Dynamics::default(),
            babbles: 0,
            h: 4.0,
            epsilon: 0.0,
            initial_q: (0.0, 1.0),
            new_word_q: 0.0,
            reward_success: 1.0,
            reward_failure: -1.0,
            name_credit: true,
            affordance_rate: 0.1,
            naming_rate: 0.1,
        }
    }
}

/// The caregiver's habits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Caregiver {
    /// The caregiver bandit's h (>= 1), same rule as the robot's.
    pub h: f32,
    /// Initial value, for a gesture at object o, of handing over o (0 = no hint from gestures).
    pub gesture_prior: f32,
    /// Whether the caregiver hands over an object when it hears its real name.
    pub understands_names: bool,
    /// Whether, after a success, the caregiver says the name of the object it handed over.
    pub names_objects: bool,
    /// The label for a gesture; `{verb}` and `{object}` are replaced by the gesture's verb
    /// and the object's name, and the phrase is split into words at spaces.
    pub label: String,
    /// Robots trained in an earlier run as the caregivers, each speaking and understanding
    /// only as it learned to (see [`crate::teacher`]); absent, the virtual caregiver.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<Trained>,
}

/// Where robot caregivers come from: the robots of one world of an earlier run, as its
/// checkpoint holds them. Caregiver i of repetition r is robot i of that run's repetition r
/// (or of repetition `rep`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trained {
    /// A checkpoint file, or a run folder (its newest whole checkpoint), relative to the
    /// scenario file; the run's robots must have ended in it.
    pub checkpoint: String,
    /// The run's sweep point whose robots teach (0 without a sweep).
    #[serde(default)]
    pub point: u32,
    /// The run's condition whose robots teach; may be left out where the run has one.
    #[serde(default)]
    pub condition: Option<String>,
    /// The run's repetition whose robots teach every repetition; absent, repetition r's
    /// robots teach repetition r.
    #[serde(default)]
    pub rep: Option<u32>,
}

impl Default for Caregiver {
    fn default() -> Self {
        Self {
            h: 4.0,
            gesture_prior: 1.0,
            understands_names: true,
            names_objects: true,
            label: "you {verb} the {object}".to_owned(),
            robot: None,
        }
    }
}

/// One condition of the experiment.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Condition {
    /// Its name in the outputs, e.g. `words_only`.
    pub name: String,
    /// The gestures the robot can make besides speaking (empty: words only).
    #[serde(default)]
    pub gestures: Vec<Gesture>,
    /// Whether the caregiver is there at iteration 1.
    #[serde(default = "defaults::yes")]
    pub initially_present: bool,
    /// When the caregiver leaves and comes back, in iteration order.
    #[serde(default)]
    pub presence: Vec<Presence>,
    /// With `generations`: the gestures of generation 0's robots, where they differ from
    /// `gestures` (e.g. `[]`: founders that only speak, and learners that also gesture).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub founder_gestures: Option<Vec<Gesture>>,
}

/// A change of the caregiver's presence.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Presence {
    /// The caregiver is gone from iteration `at` on.
    Leave {
        /// First iteration without the caregiver (1-based).
        at: u32,
    },
    /// The caregiver is back from iteration `at` on.
    Return {
        /// First iteration with the caregiver again (1-based).
        at: u32,
    },
}

mod defaults {
    pub fn seed() -> u64 {
        1
    }
    pub fn reps() -> i64 {
        20
    }
    pub fn window() -> i64 {
        50
    }
    pub fn yes() -> bool {
        true
    }
}
