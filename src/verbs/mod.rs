//! Verb learning: the labelled gestures a robot has heard (its demonstrations), the
//! sequence-to-sequence model that grounds their words in joint trajectories, and the test
//! phase's commands and measures (the paper's Fig. 6 and Fig. 8).
//!
//! Pure code: no ECS.

mod trial;

pub use trial::{
    Command, CommandKind, Measures, Trial, WordMap, commands, demonstrated, measure, path_distance,
    word_map,
};

use crate::lexicon::{Dictionary, Gesture, WordId, WordKind};
use crate::lstm::{Adam, Pass, SILENCE, Seq2Seq, Shape};
use crate::rng::AgentRng;
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

/// The words of a phrase the model reads: its verbs and nouns, in the order heard.
pub type Phrase = SmallVec<[WordId; 3]>;

/// When the model trains.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Training {
    /// Once, at the end of the training phase, on every demonstration.
    AtEnd,
    /// After each label, on that demonstration alone.
    Online,
    /// After every `n`-th label, on every demonstration so far.
    Every(u32),
}

/// A labelled gesture: the label's content words and the gesture made.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Demonstration {
    /// The label's verbs and nouns, in the order heard.
    pub words: Phrase,
    /// The same words as the model's input indices.
    inputs: SmallVec<[u16; 3]>,
    /// The gesture labelled.
    pub gesture: Gesture,
    /// The object it was aimed at.
    pub object: u8,
    /// The trajectory made, an index into its robot's body's gesture table.
    pub trajectory: u16,
}

/// A robot's verb model with what it has heard.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerbLearner {
    model: Seq2Seq,
    /// The word of each of the model's input indices, in the order first heard.
    inputs: Vec<WordId>,
    /// Every distinct demonstration, in the order first heard.
    demonstrations: Vec<Demonstration>,
    /// Labels heard, repeats included.
    labels: u32,
    /// Draws the input rows of new words.
    rng: AgentRng,
}

/// The content words (verbs and nouns) of `phrase`, in order.
pub fn content_words(dictionary: &Dictionary, phrase: &[WordId]) -> Phrase {
    phrase
        .iter()
        .copied()
        .filter(|&w| matches!(dictionary.kind(w), WordKind::Verb(_) | WordKind::Noun(_)))
        .collect()
}

impl VerbLearner {
    /// A learner with an untrained model of `shape`, its weights and new words drawn from
    /// `rng`.
    pub fn new(shape: Shape, adam: Adam, mut rng: AgentRng) -> Self {
        Self {
            model: Seq2Seq::new(shape, adam, &mut rng),
            inputs: Vec::new(),
            demonstrations: Vec::new(),
            labels: 0,
            rng,
        }
    }

    /// The model.
    pub fn model(&self) -> &Seq2Seq {
        &self.model
    }

    /// Every distinct demonstration heard.
    pub fn demonstrations(&self) -> &[Demonstration] {
        &self.demonstrations
    }

    /// Labels heard, repeats included.
    pub fn labels(&self) -> u32 {
        self.labels
    }

    /// The words the model reads, in the order first heard.
    pub fn vocabulary(&self) -> &[WordId] {
        &self.inputs
    }

    /// Hears the label `words` of `gesture` at `object`, made as trajectory `trajectory`;
    /// returns the demonstration's index. New words grow the model's input.
    pub fn hear(
        &mut self,
        words: &[WordId],
        gesture: Gesture,
        object: u8,
        trajectory: u16,
    ) -> usize {
        self.labels += 1;
        let inputs = words
            .iter()
            .map(|&w| match self.inputs.iter().position(|&i| i == w) {
                Some(i) => i as u16,
                None => {
                    self.inputs.push(w);
                    self.model.add_word(&mut self.rng)
                }
            })
            .collect();
        let found = self
            .demonstrations
            .iter()
            .position(|d| d.words.as_slice() == words && d.trajectory == trajectory);
        found.unwrap_or_else(|| {
            self.demonstrations.push(Demonstration {
                words: words.iter().copied().collect(),
                inputs,
                gesture,
                object,
                trajectory,
            });
            self.demonstrations.len() - 1
        })
    }

    /// `phrase` as the model's inputs: known words only, each in its slot when the phrase is
    /// shorter than the labels heard, [`SILENCE`] in the empty slots (see [`Self::generate`]).
    fn heard(&self, phrase: &Phrase) -> SmallVec<[u16; 3]> {
        let known: SmallVec<[u16; 3]> = phrase
            .iter()
            .filter_map(|w| self.inputs.iter().position(|i| i == w))
            .map(|i| i as u16)
            .collect();
        let slots = self
            .demonstrations
            .iter()
            .map(|d| d.inputs.len())
            .max()
            .unwrap_or(0);
        if known.is_empty() || known.len() >= slots {
            return known;
        }
        let mut slotted: SmallVec<[u16; 3]> = SmallVec::from_elem(SILENCE, slots);
        for &w in &known {
            slotted[self.slot_of(w, slots)] = w;
        }
        slotted
    }

    /// The position among `slots` where input `word` most often stood in the labels heard
    /// (the earliest among equals).
    fn slot_of(&self, word: u16, slots: usize) -> usize {
        let mut counts: SmallVec<[u32; 3]> = SmallVec::from_elem(0, slots);
        for d in &self.demonstrations {
            for (at, &w) in d.inputs.iter().enumerate() {
                if w == word && at < slots {
                    counts[at] += 1;
                }
            }
        }
        (0..slots).rev().max_by_key(|&at| counts[at]).unwrap_or(0)
    }

    /// Whether hearing the last label calls for training now, under `training`.
    pub fn due(&self, training: Training) -> bool {
        match training {
            Training::AtEnd => false,
            Training::Online => true,
            Training::Every(n) => n > 0 && self.labels.is_multiple_of(n),
        }
    }

    /// `epochs` Adam steps on demonstrations `which` (one batch), their target angles from
    /// `target` (steps x joints per gesture-table index); returns the last loss (rad^2).
    pub fn train<'t>(
        &mut self,
        which: std::ops::Range<usize>,
        epochs: u32,
        target: impl Fn(u16) -> &'t [f32],
        pass: &mut Pass,
    ) -> f32 {
        let demos = &self.demonstrations[which];
        if demos.is_empty() {
            return 0.0;
        }
        pass.load(self.model.shape(), demos.len(), |b| {
            (&demos[b].inputs[..], Some(target(demos[b].trajectory)))
        });
        let mut loss = 0.0;
        for _ in 0..epochs {
            loss = self.model.train(pass);
        }
        loss
    }

    /// Runs the model on `phrases` as one batch; words never heard are not understood and
    /// are dropped. A phrase shorter than the labels heard puts each word in the slot where
    /// labels had it (its most frequent position) and leaves the other slots silent: "cup"
    /// alone is heard as "(silence) cup". A phrase left with no word gets no trajectory.
    /// Read the results with [`Pass::generated`], batch index = position among the phrases
    /// that had a known word, which this returns.
    pub fn generate(&self, phrases: &[Phrase], pass: &mut Pass) -> Vec<Option<usize>> {
        let inputs: Vec<SmallVec<[u16; 3]>> = phrases.iter().map(|p| self.heard(p)).collect();
        let mut next = 0;
        let slots: Vec<Option<usize>> = inputs
            .iter()
            .map(|i| {
                (!i.is_empty()).then(|| {
                    next += 1;
                    next - 1
                })
            })
            .collect();
        let known: Vec<&SmallVec<[u16; 3]>> = inputs.iter().filter(|i| !i.is_empty()).collect();
        pass.load(self.model.shape(), known.len(), |b| (&known[b][..], None));
        pass.forward(&self.model);
        slots
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    fn learner() -> VerbLearner {
        let shape = Shape {
            hidden: 8,
            joints: 2,
            steps: 6,
        };
        VerbLearner::new(shape, Adam::default(), AgentRng::seed_from_u64(3))
    }

    #[test]
    fn repeated_labels_are_one_demonstration_and_words_grow_the_input() {
        let mut l = learner();
        assert_eq!(l.hear(&[10, 20], Gesture::Take, 0, 5), 0);
        assert_eq!(l.hear(&[11, 20], Gesture::Give, 0, 9), 1);
        assert_eq!(l.hear(&[10, 20], Gesture::Take, 0, 5), 0);
        assert_eq!((l.labels(), l.demonstrations().len()), (3, 2));
        assert_eq!((l.vocabulary(), l.model().words()), (&[10, 20, 11][..], 3));
        assert!(l.due(Training::Every(3)) && !l.due(Training::Every(2)));
        assert!(l.due(Training::Online) && !l.due(Training::AtEnd));
    }

    #[test]
    fn unknown_words_are_dropped_from_commands() {
        let mut l = learner();
        l.hear(&[10, 20], Gesture::Take, 0, 5);
        let mut pass = Pass::new();
        let phrases: Vec<Phrase> = vec![
            [10, 20].into_iter().collect(),
            [99].into_iter().collect(),
            [20, 99].into_iter().collect(),
        ];
        assert_eq!(l.generate(&phrases, &mut pass), [Some(0), None, Some(1)]);
        assert_eq!(pass.batch(), 2);
    }

    #[test]
    fn a_word_alone_is_heard_in_its_slot_with_silence_around_it() {
        let mut l = learner();
        l.hear(&[10, 20], Gesture::Take, 0, 5);
        l.hear(&[11, 20], Gesture::Give, 0, 9);
        let heard = |words: &[WordId]| l.heard(&words.iter().copied().collect());
        // Inputs: 10 -> 0, 20 -> 1, 11 -> 2.
        assert_eq!(heard(&[20]).as_slice(), [SILENCE, 1]);
        assert_eq!(heard(&[11]).as_slice(), [2, SILENCE]);
        assert_eq!(heard(&[11, 20]).as_slice(), [2, 1]);
        assert_eq!(heard(&[99]).as_slice(), [] as [u16; 0]);
    }

    #[test]
    fn training_lowers_the_loss_on_the_demonstrations() {
        let mut l = learner();
        l.hear(&[10, 20], Gesture::Take, 0, 0);
        l.hear(&[11, 20], Gesture::Give, 0, 1);
        let targets = [vec![0.1f32; 12], vec![-0.3f32; 12]];
        let mut pass = Pass::new();
        let first = l.train(0..2, 1, |t| &targets[usize::from(t)], &mut pass);
        let last = l.train(0..2, 300, |t| &targets[usize::from(t)], &mut pass);
        assert!(last < first / 20.0, "{first} -> {last}");
    }
}
