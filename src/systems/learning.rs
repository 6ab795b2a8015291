//! Outcome and learning stages of the robot, and the metrics record.

use super::prefetch::ahead;
use crate::expression::Feeling;
use crate::lexicon::WordKind;
use crate::robot::{Act, acquire, credit_name};
use crate::world::{
    Affordance, Affords, Attempt, Exchange, Feedback, History, Intent, Lexicon, Memory, Motivation,
    Naming, Repertoire, Rules, Step, Surroundings, Threading, Waits,
};
use bevy_ecs::prelude::*;

/// Settles each robot's iteration: the object it ended up with, whether that satisfies its
/// need, and the reward.
pub fn settle(
    rules: Res<Rules>,
    threading: Res<Threading>,
    objects: Query<&Affords>,
    mut robots: Query<(
        &Motivation,
        &Surroundings,
        &Attempt,
        &Exchange,
        &mut Feedback,
    )>,
) {
    let params = &rules.setup.robot;
    each!(threading, robots, |(
        motivation,
        surroundings,
        attempt,
        exchange,
        mut feedback,
    )| {
        ahead(surroundings);
        if exchange.waiting {
            *feedback = Feedback::default();
            return;
        }
        let obtained = exchange.given.or(attempt.taken);
        let satisfied = match (obtained, motivation.active) {
            (Some(o), Some(need)) => surroundings
                .0
                .get(usize::from(o))
                .and_then(|&e| objects.get(e).ok())
                .is_some_and(|a| a.0 == need),
            _ => false,
        };
        *feedback = Feedback {
            obtained,
            reward: params.reward(satisfied),
            satisfied,
            shown: Some(if satisfied {
                Feeling::Satisfied
            } else {
                Feeling::Frustrated
            }),
        };
    });
}

/// Learns from the iteration (Algorithm 1): the Q update; on success the affordance of the
/// object obtained and the word that obtained it; every name heard (after a success, or in the
/// words of a gesture's label) grounds a noun, and a label's verb is grounded too.
pub fn learn(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut robots: Query<(
        &Motivation,
        &Intent,
        &Exchange,
        &Feedback,
        &mut Memory,
        &mut Repertoire,
        &mut Lexicon,
        &mut Affordance,
        &mut Naming,
    )>,
) {
    let setup = &rules.setup;
    let params = &setup.robot;
    let sight = &setup.sight;
    each!(threading, robots, |(
        motivation,
        intent,
        exchange,
        feedback,
        mut memory,
        mut repertoire,
        mut lexicon,
        mut affordance,
        mut naming,
    )| {
        ahead(&*naming);
        ahead(&*affordance);
        ahead(&*memory);
        let (Some(need), Act::Say(_) | Act::Gesture(..)) = (motivation.active, intent.act) else {
            return;
        };
        if exchange.waiting {
            return;
        }
        let (row, arm) = (usize::from(intent.row), usize::from(intent.arm));
        memory.0.update(row, arm, feedback.reward, params.h);
        let obtained = feedback.obtained.filter(|_| feedback.satisfied);
        let said = match intent.act {
            Act::Say(word) => Some(usize::from(word)),
            _ => None,
        };
        if let Some(object) = obtained {
            affordance
                .0
                .train_one_hot(sight.of(object), usize::from(need));
        }
        // Audition: the label's words; joint attention grounds its verb in the gesture just
        // made and its noun in the object attended to.
        let phrase = exchange
            .label
            .map_or(&[][..], |(g, o)| setup.caregiver.phrases.label(g, o));
        let mut label = None;
        for &word in phrase {
            match setup.dictionary.kind(word) {
                WordKind::Verb(_) => {
                    lexicon.0.insert(word);
                }
                WordKind::Noun(object) if Some(object) != exchange.name_heard => {
                    label = Some(object)
                }
                _ => {}
            }
        }
        for object in [exchange.name_heard, label].into_iter().flatten() {
            let name = setup.objects[usize::from(object)].name;
            let name_arm = acquire(
                name,
                true,
                &mut lexicon.0,
                &mut repertoire.0,
                &mut memory.0,
                params.new_word_q,
            );
            let got_it = obtained == Some(object);
            if let (true, true, Some(name_arm)) = (got_it, params.name_credit, name_arm) {
                credit_name(&mut memory.0, row, arm, name_arm, feedback.reward, params.h);
            }
            match said.filter(|_| got_it) {
                Some(word) => naming
                    .0
                    .train_hot(sight.of(object), &[word, usize::from(name)]),
                None => naming.0.train_one_hot(sight.of(object), usize::from(name)),
            }
        }
        let named = |o| exchange.name_heard == Some(o) || label == Some(o);
        if let (Some(object), Some(word)) = (obtained.filter(|&o| !named(o)), said) {
            naming.0.train_one_hot(sight.of(object), word);
        }
    });
}

/// Records each robot's iteration, or that it waited for its caregiver.
pub fn record(
    threading: Res<Threading>,
    mut robots: Query<(
        &Motivation,
        &Intent,
        &Exchange,
        &Feedback,
        &mut History,
        &mut Waits,
    )>,
) {
    each!(threading, robots, |(
        motivation,
        intent,
        exchange,
        feedback,
        mut history,
        mut waits,
    )| {
        if exchange.waiting {
            waits.0 += 1;
        } else if let (Some(need), Act::Say(_) | Act::Gesture(..)) = (motivation.active, intent.act)
        {
            history.0.push(Step {
                need,
                satisfied: feedback.satisfied,
            });
        }
    });
}
