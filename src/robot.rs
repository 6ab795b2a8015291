//! The robot's decision and learning rules over its memory, repertoire and lexicon.
//!
//! Pure learning code: systems gather the data from components and call these.

use crate::bandit::{Context, ContextualBandit};
use crate::caregiver::Label;
use crate::lexicon::{Gesture, WordId, WordSet};
use crate::lms::{Batch, LANES, Lms};
use crate::scenario::{Robot, Setup};
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

/// One column of the robot's Q-table: something it can do to obtain an object.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Arm {
    /// Say this word (a proto-word or an acquired noun).
    Word(WordId),
    /// Make this gesture at the object its affordance perceptron picks.
    Gesture(Gesture),
}

/// The affordance perceptron (visual features -> the need an object satisfies), with room
/// inline for six features and up to four needs, so that it takes three cache lines.
pub type AffordanceNet = Lms<24>;

/// The naming perceptron (visual features -> word), with room inline for six features and up
/// to sixteen words a robot can say.
pub type NamingNet = Lms<96>;

/// A robot's arms, stored inline for the usual repertoire (~20 arms).
pub type Arms = SmallVec<[Arm; 24]>;

/// What the robot does in one iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Act {
    /// Nothing yet (before the first decision).
    Idle,
    /// Utter this word.
    Say(WordId),
    /// Make this gesture at the object with this index.
    Gesture(Gesture, u8),
}

/// The context bits of a robot's situation: the active need (one-hot over `needs` bits), the
/// caregiver's presence (one bit), and which of `objects` objects are within reach (one bit
/// each). Similar situations share more bits (see [`Context::similarity`]).
pub fn context_of(
    need: u8,
    caregiver_present: bool,
    within_reach: u64,
    needs: usize,
    objects: usize,
) -> Context {
    let reach_mask = if objects >= 64 {
        u64::MAX
    } else {
        (1u64 << objects) - 1
    };
    let bits = (1u64 << need)
        | (u64::from(caregiver_present) << needs)
        | ((within_reach & reach_mask) << (needs + 1));
    Context {
        bits,
        width: (needs + 1 + objects) as u8,
    }
}

/// The object a gesture is aimed at: among the objects on the table (bit i of `on_table`; all
/// of them when none is), the one whose features (`objects`, one sample each) the affordance
/// perceptron scores highest for `need`. A unique best is taken as it is; among ties the pick
/// is random, by reservoir sampling over the scores in object order (the draws that fixes are
/// part of a run's reproducible stream).
pub fn aim<R: Rng + ?Sized>(
    affordance: &AffordanceNet,
    need: u8,
    objects: &Batch,
    on_table: u64,
    rng: &mut R,
) -> Option<u8> {
    // Scores are finite (sums of finite weights and features), so any beats the start.
    let (mut best, mut top, mut ties) = (None, f32::NEG_INFINITY, 0u32);
    each_seen(affordance, need, objects, on_table, &mut |i, score| {
        if score > top {
            (best, top, ties) = (Some(i), score, 1);
        } else if score == top {
            ties += 1;
        }
    });
    if ties <= 1 {
        return best;
    }
    let mut pick: Option<(u8, f32)> = None;
    let mut ties = 0u32;
    each_seen(
        affordance,
        need,
        objects,
        on_table,
        &mut |i, score| match pick {
            Some((_, b)) if score < b => {}
            Some((_, b)) if score == b => {
                ties += 1;
                if rng.random_range(0..ties) == 0 {
                    pick = Some((i, score));
                }
            }
            _ => {
                pick = Some((i, score));
                ties = 1;
            }
        },
    );
    pick.map(|(i, _)| i)
}

/// Calls `visit` with each object on the table (bit i of `on_table`; all of them when none
/// is) and its affordance score for `need`, in object order.
fn each_seen(
    affordance: &AffordanceNet,
    need: u8,
    objects: &Batch,
    on_table: u64,
    visit: &mut impl FnMut(u8, f32),
) {
    let seen = |i: usize| on_table == 0 || i >= 64 || on_table & (1 << i) != 0;
    for block in 0..objects.blocks() {
        let scores = affordance.scores(objects, block, usize::from(need));
        let first = block * LANES;
        let count = (objects.samples() - first).min(LANES);
        for (i, &score) in (first..).zip(&scores[..count]) {
            if seen(i) {
                visit(i as u8, score);
            }
        }
    }
}

/// Adds a grounded word to the lexicon; an utterable word that is not yet an arm becomes one
/// in every context, starting at `q`. Returns the word's arm, if it has one.
pub fn acquire(
    word: WordId,
    utterable: bool,
    lexicon: &mut WordSet,
    arms: &mut Arms,
    memory: &mut ContextualBandit,
    q: f32,
) -> Option<usize> {
    // Arms are distinct, and the nouns heard are the last ones added: searched from the end.
    let arm = arms.iter().rposition(|&a| a == Arm::Word(word));
    if lexicon.insert(word) && utterable && arm.is_none() && memory.push_arm(q).is_some() {
        arms.push(Arm::Word(word));
        return Some(arms.len() - 1);
    }
    arm
}

/// The name a robot heard after obtaining the object it wanted inherits the credit of the arm
/// that obtained it: Q(name) <- (h-1)/h max(Q(name), Q(arm)) + R. The robot adopts the
/// caregiver's word for what it just asked.
pub fn credit_name(
    memory: &mut ContextualBandit,
    row: usize,
    arm: usize,
    name: usize,
    reward: f32,
    h: f32,
) {
    if arm == name {
        return;
    }
    let start = memory.value(row, name).max(memory.value(row, arm));
    memory.set_value(row, name, start);
    memory.update(row, name, reward, h);
}

/// One turn of a robot that its caregiver answered, as its learning rule sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn {
    /// The need it was trying to satisfy.
    pub need: u8,
    /// The Q-table row of its context.
    pub row: usize,
    /// The arm it chose in that row.
    pub arm: usize,
    /// What it did with the arm: a word said or a gesture made.
    pub act: Act,
    /// The reward it got.
    pub reward: f32,
    /// The object it obtained, where that satisfied its need.
    pub satisfied_by: Option<u8>,
    /// The caregiver's label of its gesture.
    pub label: Option<Label>,
    /// The object the caregiver named after its success, and the word it said for it.
    pub name_heard: Option<(u8, WordId)>,
}

/// What a robot has learned, borrowed from its components for [`learn`].
pub struct Learner<'a> {
    /// The Q-table per context.
    pub memory: &'a mut ContextualBandit,
    /// The arms, one per Q-table column.
    pub arms: &'a mut Arms,
    /// The grounded words.
    pub lexicon: &'a mut WordSet,
    /// Visual features -> need satisfied.
    pub affordance: &'a mut AffordanceNet,
    /// Visual features -> word.
    pub naming: &'a mut NamingNet,
}

/// Learns from one answered turn (Algorithm 1's learning step, with the robot's parameters
/// `params` and `setup`'s words and objects):
/// - the Q update of the arm chosen (Eq. 2);
/// - on success, the affordance of the object obtained for the need (Eq. 1);
/// - every noun heard (the name after a success, or the label's noun) is acquired: a new arm
///   for every context; with `name_credit`, a name heard for the object just obtained
///   inherits the credit of the arm that got it;
/// - the naming perceptron learns the object's name (and the word said, if that word got
///   it); an object obtained by a word but not named learns that word alone;
/// - the label's verb joins the lexicon (verbs are grounded in the arm by the verb model).
// Inlined into the learning system's loop: as a call, its arguments' set-up cost 70
// instructions per robot-iteration of `paper_motor` (callgrind), 2.5 % of the whole.
#[inline(always)]
pub fn learn(learner: Learner, turn: &Turn, setup: &Setup, params: &Robot) {
    let Learner {
        memory,
        arms,
        lexicon,
        affordance,
        naming,
    } = learner;
    let sight = &setup.sight;
    memory.update(turn.row, turn.arm, turn.reward, params.h);
    let obtained = turn.satisfied_by;
    let said = match turn.act {
        Act::Say(word) => Some(usize::from(word)),
        _ => None,
    };
    if let Some(object) = obtained {
        affordance.train_one_hot(sight.of(object), usize::from(turn.need));
    }
    // Audition: the label's words; joint attention grounds its verb in the gesture just made
    // and its noun in the object attended to.
    let heard = turn.name_heard.map(|(object, _)| object);
    let label = turn.label.and_then(|label| {
        let (verbs, noun) = label.parts(&setup.dictionary, &setup.caregiver.phrases, heard);
        for verb in verbs {
            lexicon.insert(verb);
        }
        noun
    });
    for (object, name) in [turn.name_heard, label].into_iter().flatten() {
        let name_arm = acquire(name, true, lexicon, arms, memory, params.new_word_q);
        let got_it = obtained == Some(object);
        if let (true, true, Some(name_arm)) = (got_it, params.name_credit, name_arm) {
            credit_name(memory, turn.row, turn.arm, name_arm, turn.reward, params.h);
        }
        match said.filter(|_| got_it) {
            Some(word) => naming.train_hot(sight.of(object), &[word, usize::from(name)]),
            None => naming.train_one_hot(sight.of(object), usize::from(name)),
        }
    }
    let named = |o| heard == Some(o) || label.is_some_and(|(l, _)| l == o);
    if let (Some(object), Some(word)) = (obtained.filter(|&o| !named(o)), said) {
        naming.train_one_hot(sight.of(object), word);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Role, stream};

    #[test]
    fn context_bits_separate_need_presence_and_reach() {
        let present = context_of(1, true, 0b11, 3, 2);
        let absent = context_of(1, false, 0b11, 3, 2);
        let other_need = context_of(0, false, 0b11, 3, 2);
        assert_eq!(present.bits, 0b111_010);
        assert_eq!(present.width, 6);
        assert!(absent.similarity(present) > absent.similarity(other_need));
    }

    #[test]
    fn aim_follows_the_affordance_perceptron() {
        let mut net = Lms::new(2, 2, 0.5);
        let objects = [[1.0, 0.0], [0.0, 1.0]];
        for _ in 0..50 {
            net.train_one_hot(&objects[1], 0);
        }
        let batch = Batch::new(2, objects.iter().map(|o| &o[..]));
        let mut rng = stream(1, 0, 0, Role::Robot, 0);
        for _ in 0..10 {
            assert_eq!(aim(&net, 0, &batch, 0b11, &mut rng), Some(1));
        }
        let fresh = Lms::new(2, 2, 0.5);
        let picks: Vec<_> = (0..40)
            .map(|_| aim(&fresh, 0, &batch, 0b11, &mut rng).unwrap())
            .collect();
        assert!(
            picks.contains(&0) && picks.contains(&1),
            "untrained: random among ties"
        );
    }

    #[test]
    fn a_unique_best_is_aimed_at_without_a_draw_whatever_the_table_size() {
        // Ten objects (two blocks of lanes), one-hot features: only the last is ever rewarded,
        // so the others tie below it at 0.
        let objects: Vec<Vec<f32>> = (0..10)
            .map(|i| (0..10).map(|k| f32::from(u8::from(k == i))).collect())
            .collect();
        let batch = Batch::new(10, objects.iter().map(Vec::as_slice));
        let mut net = Lms::new(10, 1, 0.5);
        net.train_one_hot(&objects[9], 0);
        let mut rng = stream(1, 0, 0, Role::Robot, 0);
        let before = rng.clone();
        assert_eq!(aim(&net, 0, &batch, 0, &mut rng), Some(9));
        assert_eq!(rng, before, "no tie at the top, no draw");
        let picks: Vec<u8> = (0..50)
            .map(|_| aim(&net, 0, &batch, 0b01_1111_1111, &mut rng).unwrap())
            .collect();
        assert!(picks.iter().all(|&p| p < 9), "the best is off the table");
        assert!(
            picks.iter().any(|&p| p != picks[0]),
            "ties broken at random"
        );
    }

    #[test]
    fn aim_skips_objects_off_the_table() {
        let mut net = Lms::new(2, 1, 0.5);
        let objects = [[1.0, 0.0], [0.0, 1.0]];
        for _ in 0..50 {
            net.train_one_hot(&objects[0], 0);
        }
        let mut rng = stream(1, 0, 0, Role::Robot, 0);
        let all = Batch::new(2, objects.iter().map(|o| &o[..]));
        assert_eq!(aim(&net, 0, &all, 0b11, &mut rng), Some(0));
        assert_eq!(
            aim(&net, 0, &all, 0b10, &mut rng),
            Some(1),
            "the best is gone"
        );
        assert_eq!(
            aim(&net, 0, &all, 0, &mut rng),
            Some(0),
            "nothing on the table: all count"
        );
    }

    #[test]
    fn acquiring_a_noun_adds_an_arm_once() {
        let mut memory = ContextualBandit::new(1, 3);
        memory.row_for(Context { bits: 1, width: 1 }, |r| r[0] = 0.5);
        let (mut lexicon, mut arms) = (WordSet::with_words(8), Arms::from_slice(&[Arm::Word(0)]));
        assert_eq!(
            acquire(5, true, &mut lexicon, &mut arms, &mut memory, 0.0),
            Some(1)
        );
        assert_eq!(
            acquire(5, true, &mut lexicon, &mut arms, &mut memory, 0.0),
            Some(1)
        );
        assert_eq!(
            acquire(6, false, &mut lexicon, &mut arms, &mut memory, 0.0),
            None
        );
        assert_eq!((arms.len(), memory.table().arms()), (2, 2));
        assert!(lexicon.contains(6));
    }

    #[test]
    fn a_credited_name_overtakes_the_word_that_worked() {
        let mut memory = ContextualBandit::new(2, 2);
        let row = memory.row_for(Context { bits: 1, width: 1 }, |r| {
            r.copy_from_slice(&[0.6, 0.0])
        });
        memory.update(row, 0, 1.0, 4.0);
        credit_name(&mut memory, row, 0, 1, 1.0, 4.0);
        assert!(memory.value(row, 1) > memory.value(row, 0));
        assert!((memory.value(row, 1) - (0.75 * 1.45 + 1.0)).abs() < 1e-6);
    }

    /// A newborn robot's learned state: its arms (proto-words, then gestures), one context
    /// row, empty lexicon, untrained perceptrons.
    #[derive(Clone, Debug, PartialEq)]
    struct Newborn {
        memory: ContextualBandit,
        arms: Arms,
        lexicon: WordSet,
        affordance: AffordanceNet,
        naming: NamingNet,
    }

    impl Newborn {
        /// Learns from `turn` by [`learn`].
        fn learn(&mut self, turn: &Turn, setup: &Setup) {
            let learner = Learner {
                memory: &mut self.memory,
                arms: &mut self.arms,
                lexicon: &mut self.lexicon,
                affordance: &mut self.affordance,
                naming: &mut self.naming,
            };
            learn(learner, turn, setup, &setup.robot);
        }
    }

    /// The paper's motor scenario, and a newborn robot for it.
    fn newborn() -> (Setup, Newborn) {
        let setup = crate::scenario::load(std::path::Path::new("scenarios/paper_motor.ron"))
            .expect("the bundled scenario loads");
        let mut arms: Arms = setup.proto_words.iter().map(|&w| Arm::Word(w)).collect();
        arms.extend(Gesture::ALL.map(Arm::Gesture));
        let mut memory = ContextualBandit::new(arms.len(), arms.len() + setup.objects.len());
        memory.row_for(Context { bits: 1, width: 8 }, |row| row.fill(0.1));
        let stride = setup.sight.stride;
        let utterable = setup.proto_words.len() + setup.objects.len();
        let robot = Newborn {
            memory,
            arms,
            lexicon: WordSet::with_words(setup.dictionary.len()),
            affordance: Lms::new(stride, setup.needs.len(), setup.robot.affordance_rate),
            naming: Lms::new(stride, utterable, setup.robot.naming_rate),
        };
        (setup, robot)
    }

    /// A turn in row 0 with arm `arm` (`act`), with the reward of `satisfied_by`.
    fn turn(setup: &Setup, arm: usize, act: Act, satisfied_by: Option<u8>) -> Turn {
        Turn {
            need: satisfied_by.map_or(0, |o| setup.objects[usize::from(o)].affords),
            row: 0,
            arm,
            act,
            reward: setup.robot.reward(satisfied_by.is_some()),
            satisfied_by,
            label: None,
            name_heard: None,
        }
    }

    #[test]
    fn a_word_that_got_what_was_needed_is_followed_by_the_name() {
        let (setup, mut robot) = newborn();
        let word = setup.proto_words[3];
        let cup = 0u8;
        let name = setup.objects[0].name;
        let turn = Turn {
            name_heard: Some((cup, name)),
            ..turn(&setup, 3, Act::Say(word), Some(cup))
        };
        robot.learn(&turn, &setup);
        let Newborn {
            memory,
            arms,
            lexicon,
            affordance,
            naming,
        } = robot;
        let (h, r) = (setup.robot.h, setup.robot.reward_success);
        let q = crate::bandit::discounted_update(0.1, r, h);
        assert_eq!(memory.value(0, 3), q, "Eq. 2 on the word said");
        assert!(lexicon.contains(name), "the name heard is grounded");
        let name_arm = arms.iter().position(|&a| a == Arm::Word(name));
        assert_eq!(name_arm, Some(setup.proto_words.len() + Gesture::ALL.len()));
        let name_arm = name_arm.unwrap();
        assert_eq!(
            memory.value(0, name_arm),
            crate::bandit::discounted_update(q, r, h),
            "the name inherits the word's credit, then is updated as it"
        );
        let x = setup.sight.of(cup);
        assert!(affordance.score(x, usize::from(turn.need)) > 0.0);
        assert!(naming.score(x, usize::from(word)) > 0.0, "the word said");
        assert!(naming.score(x, usize::from(name)) > 0.0, "and the name");
        assert_eq!(
            naming.score(x, usize::from(word)).to_bits(),
            naming.score(x, usize::from(name)).to_bits(),
            "one two-hot step"
        );
    }

    #[test]
    fn a_label_grounds_its_verb_and_its_noun() {
        let (setup, mut robot) = newborn();
        let arm = setup.proto_words.len() + Gesture::Point as usize;
        let apple = 2u8;
        let turn = Turn {
            label: Some(Label::Phrase(Gesture::Point, apple)),
            ..turn(&setup, arm, Act::Gesture(Gesture::Point, apple), None)
        };
        let untrained = robot.affordance.clone();
        robot.learn(&turn, &setup);
        let Newborn {
            memory,
            arms,
            lexicon,
            affordance,
            naming,
        } = robot;
        let verb = setup.verbs[Gesture::Point as usize];
        let name = setup.objects[usize::from(apple)].name;
        assert!(lexicon.contains(verb) && lexicon.contains(name));
        assert_eq!(lexicon.iter().count(), 2, "nothing else");
        assert_eq!(arms.last(), Some(&Arm::Word(name)), "a noun becomes an arm");
        assert!(!arms.contains(&Arm::Word(verb)), "a verb does not");
        let new_word_q = setup.robot.new_word_q;
        assert_eq!(
            memory.value(0, arms.len() - 1),
            new_word_q,
            "no credit: no success"
        );
        let x = setup.sight.of(apple);
        assert!(naming.score(x, usize::from(name)) > 0.0);
        assert_eq!(affordance, untrained, "nothing obtained");
    }

    #[test]
    fn a_robot_teachers_proto_word_for_an_object_becomes_its_name() {
        let (setup, mut robot) = newborn();
        let arm = setup.proto_words.len() + Gesture::Hold as usize;
        let (apple, word) = (2u8, setup.proto_words[4]);
        let verb = setup.verbs[Gesture::Hold as usize];
        let label = Label::Own {
            gesture: Gesture::Hold,
            object: apple,
            verb: Some(verb),
            noun: Some(word),
        };
        let turn = Turn {
            label: Some(label),
            ..turn(&setup, arm, Act::Gesture(Gesture::Hold, apple), None)
        };
        let arms_before = robot.arms.clone();
        robot.learn(&turn, &setup);
        assert!(robot.lexicon.contains(verb) && robot.lexicon.contains(word));
        assert_eq!(
            robot.arms, arms_before,
            "an innate word is not a second arm"
        );
        let x = setup.sight.of(apple);
        assert!(robot.naming.score(x, usize::from(word)) > 0.0);
        let real = setup.objects[usize::from(apple)].name;
        assert_eq!(
            robot.naming.score(x, usize::from(real)),
            0.0,
            "not the real name"
        );
    }

    #[test]
    fn a_failure_only_updates_the_arm_chosen() {
        let (setup, mut robot) = newborn();
        let before = robot.clone();
        let word = setup.proto_words[0];
        robot.learn(&turn(&setup, 0, Act::Say(word), None), &setup);
        let r = setup.robot.reward_failure;
        let q = crate::bandit::discounted_update(0.1, r, setup.robot.h);
        assert_eq!(robot.memory.value(0, 0), q);
        robot.memory.set_value(0, 0, 0.1);
        assert_eq!(robot, before, "nothing else");
    }
}
