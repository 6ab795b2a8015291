//! The robot's decision and learning rules over its memory, repertoire and lexicon.
//!
//! Pure learning code: systems gather the data from components and call these.

use crate::bandit::{Context, ContextualBandit};
use crate::lexicon::{Gesture, WordId, WordSet};
use crate::lms::{Batch, LANES, Lms};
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
/// perceptron scores highest for `need`, random among ties (reservoir sampling, so no buffer
/// is needed).
pub fn aim<R: Rng + ?Sized>(
    affordance: &Lms,
    need: u8,
    objects: &Batch,
    on_table: u64,
    rng: &mut R,
) -> Option<u8> {
    let seen = |i: usize| on_table == 0 || i >= 64 || on_table & (1 << i) != 0;
    if objects.blocks() == 1 {
        // The usual table (up to `LANES` objects): a unique best needs no draw.
        let scores = affordance.scores(objects, 0, usize::from(need));
        let count = objects.samples();
        let (mut top, mut best, mut ties) = (f32::NEG_INFINITY, None, 0u32);
        for (i, &score) in scores[..count].iter().enumerate() {
            if seen(i) {
                if score > top {
                    (top, best, ties) = (score, Some(i as u8), 1);
                } else if score == top {
                    ties += 1;
                }
            }
        }
        if ties <= 1 {
            return best;
        }
    }
    let mut best: Option<(u8, f32)> = None;
    let mut ties = 0u32;
    for block in 0..objects.blocks() {
        let scores = affordance.scores(objects, block, usize::from(need));
        let first = block * LANES;
        let count = (objects.samples() - first).min(LANES);
        for (i, &score) in (first..).zip(&scores[..count]).filter(|&(i, _)| seen(i)) {
            match best {
                Some((_, b)) if score < b => {}
                Some((_, b)) if score == b => {
                    ties += 1;
                    if rng.random_range(0..ties) == 0 {
                        best = Some((i as u8, score));
                    }
                }
                _ => {
                    best = Some((i as u8, score));
                    ties = 1;
                }
            }
        }
    }
    best.map(|(i, _)| i)
}

/// Adds a grounded word to the lexicon; a new noun also becomes an arm of every context,
/// starting at `q`. Returns the word's arm, if it has one.
pub fn acquire(
    word: WordId,
    utterable: bool,
    lexicon: &mut WordSet,
    arms: &mut Arms,
    memory: &mut ContextualBandit,
    q: f32,
) -> Option<usize> {
    if lexicon.insert(word) && utterable && memory.push_arm(q).is_some() {
        arms.push(Arm::Word(word));
    }
    arms.iter().position(|&a| a == Arm::Word(word))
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
}
