//! Outcome and learning stages of the robot, and the metrics record.

use crate::robot::{acquire, credit_name, Act};
use crate::world::{
    Affordance, Affords, Attempt, Exchange, Features, Feedback, History, Intent, Lexicon, Memory,
    Motivation, Naming, Repertoire, Rules, Step, Surroundings,
};
use bevy_ecs::prelude::*;

/// Settles each robot's iteration: the object it ended up with, whether that satisfies its
/// need, and the reward.
pub fn settle(
    rules: Res<Rules>,
    objects: Query<&Affords>,
    mut robots: Query<(&Motivation, &Surroundings, &Attempt, &Exchange, &mut Feedback)>,
) {
    let params = &rules.setup.robot;
    for (motivation, surroundings, attempt, exchange, mut feedback) in &mut robots {
        let obtained = exchange.given.or(attempt.taken);
        let satisfied = match (obtained, motivation.active) {
            (Some(o), Some(need)) => surroundings
                .0
                .get(usize::from(o))
                .and_then(|&e| objects.get(e).ok())
                .is_some_and(|a| a.0 == need),
            _ => false,
        };
        let reward = if satisfied { params.reward_success } else { params.reward_failure };
        *feedback = Feedback { obtained, reward, satisfied };
    }
}

/// Learns from the iteration (Algorithm 1): the Q update, then on success the affordance and
/// naming associations; every heard name or label grounds its words.
pub fn learn(
    rules: Res<Rules>,
    objects: Query<&Features>,
    mut robots: Query<(
        &Motivation,
        &Intent,
        &Exchange,
        &Feedback,
        &Surroundings,
        &mut Memory,
        &mut Repertoire,
        &mut Lexicon,
        &mut Affordance,
        &mut Naming,
    )>,
) {
    let setup = &rules.setup;
    let params = &setup.robot;
    let features_of = |surroundings: &Surroundings, object: u8| {
        surroundings.0.get(usize::from(object)).and_then(|&e| objects.get(e).ok())
    };
    for (motivation, intent, exchange, feedback, surroundings, mut memory, mut repertoire, mut lexicon, mut affordance, mut naming) in
        &mut robots
    {
        let (Some(need), Act::Say(_) | Act::Gesture(..)) = (motivation.active, intent.act) else { continue };
        let (row, arm) = (usize::from(intent.row), usize::from(intent.arm));
        memory.0.update(row, arm, feedback.reward, params.h);
        let mut heard = |object: u8, credited: bool, memory: &mut Memory, naming: &mut Naming, lexicon: &mut Lexicon| {
            let name = setup.objects[usize::from(object)].name;
            let name_arm = acquire(name, true, &mut lexicon.0, &mut repertoire.0, &mut memory.0, params.new_word_q);
            if let Some(features) = features_of(surroundings, object) {
                naming.0.train_one_hot(&features.0, usize::from(name));
            }
            if let (true, true, Some(name_arm)) = (credited, params.name_credit, name_arm) {
                credit_name(&mut memory.0, row, arm, name_arm, feedback.reward, params.h);
            }
        };
        if feedback.satisfied {
            if let Some(features) = feedback.obtained.and_then(|o| features_of(surroundings, o)) {
                affordance.0.train_one_hot(&features.0, usize::from(need));
                if let Act::Say(word) = intent.act {
                    naming.0.train_one_hot(&features.0, usize::from(word));
                }
            }
        }
        if let Some(object) = exchange.name_heard {
            heard(object, true, &mut memory, &mut naming, &mut lexicon);
        }
        if let Some((gesture, object)) = exchange.label {
            lexicon.0.insert(setup.verbs[gesture as usize]);
            let credited = feedback.satisfied && feedback.obtained == Some(object) && exchange.name_heard != Some(object);
            heard(object, credited, &mut memory, &mut naming, &mut lexicon);
        }
    }
}

/// Records each robot's iteration.
pub fn record(mut robots: Query<(&Motivation, &Intent, &Feedback, &mut History)>) {
    for (motivation, intent, feedback, mut history) in &mut robots {
        if let (Some(need), Act::Say(_) | Act::Gesture(..)) = (motivation.active, intent.act) {
            history.0.push(Step { need, satisfied: feedback.satisfied, reward: feedback.reward });
        }
    }
}
