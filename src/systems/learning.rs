//! Learning stage: robots learn from their turn, and verb models from the labels heard.

use super::prefetch::ahead;
use crate::lstm::Pass;
use crate::robot::{self, Act, Learner, Turn};
use crate::scenario::BodySetup;
use crate::verbs::Training;
use crate::world::{
    Acquired, Affordance, Attempt, Exchange, Feedback, Intent, Lexicon, Memory, Motivation, Naming,
    Repertoire, RobotId, Rules, Threading, Turns, Verbs,
};
use bevy_ecs::prelude::*;
use std::cell::RefCell;

thread_local! {
    /// Each thread's scratch for training and running models: robots borrow it in turn, so
    /// training allocates only when a batch is larger than any the thread has seen.
    pub(super) static PASS: RefCell<Pass> = RefCell::new(Pass::new());
}

/// Every robot that acted and was not left waiting learns from its turn (see
/// [`robot::learn`]), and counts it among its turns.
pub fn learn(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut robots: Query<(
        &RobotId,
        &Motivation,
        &Intent,
        &Exchange,
        &Feedback,
        &mut Turns,
        &mut Memory,
        &mut Repertoire,
        &mut Lexicon,
        &mut Acquired,
        &mut Affordance,
        &mut Naming,
    )>,
) {
    let setup = &rules.setup;
    each!(threading, robots, |(
        id,
        motivation,
        intent,
        exchange,
        feedback,
        mut turns,
        mut memory,
        mut repertoire,
        mut lexicon,
        mut acquired,
        mut affordance,
        mut naming,
    )| {
        // Not the naming net: it is read only when it trains, a few times in ten turns.
        if threading.prefetch {
            ahead(&*affordance);
            ahead(&*memory);
        }
        let (Some(need), Act::Say(_) | Act::Gesture(..), false) =
            (motivation.active, intent.act, exchange.waiting)
        else {
            return;
        };
        let turn = Turn {
            need,
            row: usize::from(intent.row),
            arm: usize::from(intent.arm),
            act: intent.act,
            reward: feedback.reward,
            satisfied_by: feedback.obtained.filter(|_| feedback.satisfied),
            label: exchange.label,
            name_heard: feedback.name_heard,
        };
        let lexicon = &mut lexicon.bypass_change_detection().0;
        let learner = Learner {
            memory: &mut memory.bypass_change_detection().0,
            arms: &mut repertoire.bypass_change_detection().0,
            lexicon,
            affordance: &mut affordance.bypass_change_detection().0,
            naming: &mut naming.bypass_change_detection().0,
        };
        robot::learn(learner, &turn, setup, setup.robot_of(id.index));
        let turns = &mut turns.bypass_change_detection().0;
        *turns += 1;
        // Words come only from what was heard; `Acquired` lists every word of the lexicon.
        let heard = turn.label.is_some() || turn.name_heard.is_some();
        if heard && lexicon.len() > acquired.0.len() {
            let acquired = &mut acquired.bypass_change_detection().0;
            let new: Vec<_> = (lexicon.iter())
                .filter(|&w| acquired.iter().all(|&(_, a)| a != w))
                .collect();
            acquired.extend(new.into_iter().map(|w| (*turns, w)));
        }
    });
}

/// The verb model's target angles for entry `t` of `body`'s gestures (steps x joints).
pub(super) fn target<'b>(body: &'b BodySetup) -> impl Fn(u16) -> &'b [f32] + 'b {
    move |t| {
        body.target(t)
            .expect("only gestures that were made are demonstrated")
    }
}

/// Verb-model extension (see [`super::has_verb_model`]): each labelled gesture becomes a
/// demonstration (the label's verb and noun, the trajectory made), and the model trains when
/// the scenario's schedule says so.
pub fn hear_labels(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut robots: Query<(&RobotId, &Exchange, &Attempt, &mut Verbs)>,
) {
    let setup = &rules.setup;
    each!(threading, robots, |(id, exchange, attempt, mut verbs)| {
        let (Some(label), Some(trajectory)) = (exchange.label, attempt.trajectory) else {
            return;
        };
        let model = (setup.verb_model_of(id.index)).expect("a robot with Verbs has a model");
        let (gesture, object) = label.target();
        let words = label.content(&setup.dictionary, &setup.caregiver.phrases);
        let learner = &mut verbs.bypass_change_detection().0;
        let at = learner.hear(&words, gesture, object, trajectory);
        if learner.due(model.training) {
            let which = match model.training {
                Training::Online => at..at + 1,
                _ => 0..learner.demonstrations().len(),
            };
            let target = target(setup.body_of(id.index));
            PASS.with_borrow_mut(|pass| learner.train(which, model.epochs, target, pass));
        }
    });
}
