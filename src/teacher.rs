//! A robot as caregiver: a robot trained earlier plays the caregiver's part with only what it
//! learned (its naming perceptron, its Q-values, its lexicon), for the robots of the next
//! generation.
//!
//! Pure learning code: no ECS.

use crate::bandit::ContextualBandit;
use crate::caregiver::{Caregiving, Label};
use crate::lexicon::{Gesture, WordId, WordSet};
use crate::robot::{AffordanceNet, Arm, NamingNet};
use crate::scenario::{Setup, Sight};
use serde::{Deserialize, Serialize};

/// Lowest naming score (its perceptron's output, trained toward 1) at which a robot takes a
/// word to name an object.
pub const KNOWN: f32 = 0.5;

/// What a trained robot has learned, borrowed from it to make it a [`Teacher`].
pub struct Knowledge<'a> {
    /// Its Q-table per context.
    pub memory: &'a ContextualBandit,
    /// Its arms, one per Q-table column.
    pub arms: &'a [Arm],
    /// The words it has grounded.
    pub lexicon: &'a WordSet,
    /// Its perceptron from visual features to the need an object satisfies.
    pub affordance: &'a AffordanceNet,
    /// Its perceptron from visual features to words.
    pub naming: &'a NamingNet,
}

/// A robot caregiver's word-to-object and object-to-word mappings and its verbs, fixed when
/// it stops learning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(test, derive(Default))]
pub struct Teacher {
    /// Its word for each object, by object index.
    names: Vec<Option<WordId>>,
    /// The object it understands by each word, by word id.
    meanings: Vec<Option<u8>>,
    /// Its verb for each gesture, by `Gesture as usize`.
    verbs: [Option<WordId>; 4],
}

impl Teacher {
    /// The teacher a robot with `knowledge` makes, for objects seen as `sight` in a scenario
    /// of `needs` needs, `words` words and gesture verbs `verbs`.
    ///
    /// A word w it can say names object o when its naming perceptron scores w for o's
    /// features at least [`KNOWN`]. Its word for o is the word that scores highest for o; the
    /// object it understands by w is the object w scores highest for. Ties go to the word (or
    /// object) whose best Q-value, in the contexts of the need its affordance perceptron
    /// gives the object, is highest, then to the lowest index. Its verb for a gesture is the
    /// verb it heard labelling that gesture: every label names the gesture made with its
    /// verb, so that is the gesture's verb, where its lexicon holds it.
    pub fn new(
        knowledge: &Knowledge,
        sight: &Sight,
        needs: usize,
        words: usize,
        verbs: [WordId; 4],
    ) -> Self {
        let objects = sight.features.len() / sight.stride.max(1);
        let need_of: Vec<usize> = (0..objects as u8)
            .map(|o| knowledge.affordance.best(sight.of(o)).unwrap_or(0))
            .collect();
        let mut said: Vec<(usize, WordId)> = (knowledge.arms.iter().enumerate())
            .filter_map(|(arm, &a)| match a {
                Arm::Word(w) if usize::from(w) < knowledge.naming.outputs() => Some((arm, w)),
                _ => None,
            })
            .collect();
        // In id order, so that the first of equals is the lowest id.
        said.sort_by_key(|&(_, w)| w);
        let best_q = best_q(knowledge.memory, needs, knowledge.arms.len());
        // Per object, per word of `said`: its naming score and its best Q where it is needed.
        let keys: Vec<Vec<(f32, f32)>> = (0..objects)
            .map(|o| {
                (said.iter())
                    .map(|&(arm, w)| {
                        let score = knowledge.naming.score(sight.of(o as u8), usize::from(w));
                        (score, best_q[need_of[o]][arm])
                    })
                    .collect()
            })
            .collect();
        let names = (keys.iter())
            .map(|row| best(row.iter().copied()).map(|k| said[k].1))
            .collect();
        let mut meanings = vec![None; words];
        for (k, &(_, w)) in said.iter().enumerate() {
            let object = best(keys.iter().map(|row| row[k]));
            if let (Some(slot), Some(o)) = (meanings.get_mut(usize::from(w)), object) {
                *slot = Some(o as u8);
            }
        }
        Self {
            names,
            meanings,
            verbs: verbs.map(|v| knowledge.lexicon.contains(v).then_some(v)),
        }
    }

    /// The teacher a robot with `knowledge` makes in a world of `setup`.
    pub fn of(setup: &Setup, knowledge: &Knowledge) -> Self {
        let words = setup.dictionary.len();
        Self::new(
            knowledge,
            &setup.sight,
            setup.needs.len(),
            words,
            setup.verbs,
        )
    }

    /// Whether its mappings are of `objects` objects and `words` words: what a teacher read
    /// from a file must be before it speaks in a world of them.
    pub fn fits(&self, objects: usize, words: usize) -> bool {
        let word = |w: &Option<WordId>| w.is_none_or(|w| usize::from(w) < words);
        (self.names.len() == objects && self.meanings.len() == words)
            && self.names.iter().all(word)
            && self.verbs.iter().all(word)
            && (self.meanings.iter()).all(|o| o.is_none_or(|o| usize::from(o) < objects))
    }

    /// Its word for object `object`, if it has one.
    pub fn name(&self, object: u8) -> Option<WordId> {
        self.names.get(usize::from(object)).copied().flatten()
    }

    /// The object it understands by `word`, if it learned the word.
    pub fn meaning(&self, word: WordId) -> Option<u8> {
        self.meanings.get(usize::from(word)).copied().flatten()
    }

    /// Its verb for `gesture`, if it has one.
    pub fn verb(&self, gesture: Gesture) -> Option<WordId> {
        self.verbs[gesture as usize]
    }

    /// Every object's word, by object index.
    pub fn names(&self) -> &[Option<WordId>] {
        &self.names
    }
}

impl Caregiving for Teacher {
    fn understands(&self, word: WordId) -> Option<u8> {
        self.meaning(word)
    }

    fn label(&self, gesture: Gesture, object: u8) -> Option<Label> {
        let (verb, noun) = (self.verb(gesture), self.name(object));
        (verb.is_some() || noun.is_some()).then_some(Label::Own {
            gesture,
            object,
            verb,
            noun,
        })
    }

    fn name_after_success(&self, object: u8) -> Option<WordId> {
        self.name(object)
    }
}

/// The index of the first key whose naming score is at least [`KNOWN`] and that no later key
/// beats: a higher score, or the same score and a higher Q-value.
fn best(keys: impl Iterator<Item = (f32, f32)>) -> Option<usize> {
    let mut top: Option<(usize, (f32, f32))> = None;
    for (i, k) in keys.enumerate() {
        let better = |b: (f32, f32)| k.0 > b.0 || (k.0 == b.0 && k.1 > b.1);
        if k.0 >= KNOWN && top.is_none_or(|(_, b)| better(b)) {
            top = Some((i, k));
        }
    }
    top.map(|(i, _)| i)
}

/// For each of `needs` needs, the highest Q-value of each of `arms` arms over the contexts
/// whose active need is that one (-inf where it met none), in one pass over the table.
fn best_q(memory: &ContextualBandit, needs: usize, arms: usize) -> Vec<Vec<f32>> {
    let mut best = vec![vec![f32::NEG_INFINITY; arms]; needs];
    let table = memory.table();
    for (row, c) in memory.contexts().iter().enumerate() {
        let active = c.bits & ((1 << needs) - 1);
        if let (1, Some(best)) = (
            active.count_ones(),
            best.get_mut(active.trailing_zeros() as usize),
        ) {
            for (b, &q) in best.iter_mut().zip(table.row(row)) {
                *b = b.max(q);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bandit::Context;
    use crate::lms::Lms;

    /// Two objects (features (1, 0) and (0, 1)) of needs 0 and 1; words 0..3 said, 3 a verb.
    fn sight() -> Sight {
        Sight::new(2, vec![1.0, 0.0, 0.0, 1.0])
    }

    struct Robot {
        memory: ContextualBandit,
        arms: Vec<Arm>,
        lexicon: WordSet,
        affordance: AffordanceNet,
        naming: NamingNet,
    }

    impl Robot {
        fn new() -> Self {
            let arms = vec![Arm::Word(0), Arm::Word(1), Arm::Word(2)];
            let mut memory = ContextualBandit::new(3, 8);
            memory.row_for(
                Context {
                    bits: 0b01,
                    width: 2,
                },
                |r| r.fill(0.0),
            );
            memory.row_for(
                Context {
                    bits: 0b10,
                    width: 2,
                },
                |r| r.fill(0.0),
            );
            let mut affordance = Lms::new(2, 2, 0.5);
            for _ in 0..30 {
                affordance.train_one_hot(&[1.0, 0.0], 0);
                affordance.train_one_hot(&[0.0, 1.0], 1);
            }
            Self {
                memory,
                arms,
                lexicon: WordSet::with_words(4),
                affordance,
                naming: Lms::new(2, 3, 0.5),
            }
        }

        fn teacher(&self) -> Teacher {
            let knowledge = Knowledge {
                memory: &self.memory,
                arms: &self.arms,
                lexicon: &self.lexicon,
                affordance: &self.affordance,
                naming: &self.naming,
            };
            Teacher::new(&knowledge, &sight(), 2, 4, [3, 3, 3, 3])
        }
    }

    #[test]
    fn a_word_trained_on_an_object_names_it_both_ways() {
        let mut robot = Robot::new();
        for _ in 0..30 {
            robot.naming.train_one_hot(&[0.0, 1.0], 2);
        }
        let teacher = robot.teacher();
        assert_eq!(teacher.name(1), Some(2));
        assert_eq!(teacher.meaning(2), Some(1));
        assert_eq!(teacher.name(0), None, "nothing was learned for object 0");
        assert_eq!((teacher.meaning(0), teacher.meaning(3)), (None, None));
    }

    #[test]
    fn a_weakly_trained_word_is_not_known() {
        let mut robot = Robot::new();
        robot.naming = Lms::new(2, 3, 0.2);
        robot.naming.train_one_hot(&[1.0, 0.0], 1);
        assert!(robot.naming.score(&[1.0, 0.0], 1) < KNOWN);
        assert_eq!(robot.teacher().name(0), None);
    }

    #[test]
    fn of_two_words_trained_alike_the_one_worth_more_for_the_need_wins() {
        let mut robot = Robot::new();
        for _ in 0..30 {
            robot.naming.train_hot(&[1.0, 0.0], &[0, 1]);
        }
        assert_eq!(
            robot.teacher().name(0),
            Some(0),
            "a tie goes to the lowest id"
        );
        // Word 1 pays in the context of need 0 (object 0's need), not word 0.
        robot.memory.set_value(0, 1, 2.0);
        robot.memory.set_value(1, 0, 5.0);
        assert_eq!(robot.teacher().name(0), Some(1));
    }

    #[test]
    fn verbs_are_those_heard_and_labels_say_what_the_robot_has() {
        let mut robot = Robot::new();
        let silent = robot.teacher();
        assert_eq!(
            silent.label(Gesture::Take, 0),
            None,
            "no word: nothing said"
        );
        robot.lexicon.insert(3);
        for _ in 0..30 {
            robot.naming.train_one_hot(&[0.0, 1.0], 2);
        }
        let teacher = robot.teacher();
        assert_eq!(
            teacher.label(Gesture::Take, 0),
            Some(Label::Own {
                gesture: Gesture::Take,
                object: 0,
                verb: Some(3),
                noun: None
            })
        );
        assert_eq!(
            teacher.label(Gesture::Point, 1),
            Some(Label::Own {
                gesture: Gesture::Point,
                object: 1,
                verb: Some(3),
                noun: Some(2)
            })
        );
        assert_eq!(teacher.name_after_success(1), Some(2));
        assert_eq!(teacher.name_after_success(0), None);
    }
}
