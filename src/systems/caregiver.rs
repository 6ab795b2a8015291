//! Caregiver stage and the caregiver's half of the outcome: giving, labelling, learning, naming.

use crate::caregiver::Stimulus;
use crate::lexicon::{Gesture, WordKind};
use crate::robot::Act;
use crate::world::{Attempt, Exchange, Feedback, Intent, Mind, Presence, Rules, Stream, Wards};
use bevy_ecs::prelude::*;

/// Each present caregiver answers its robots: a real name gets that object, any other word or
/// a point or hold gets the object its bandit picks, and every gesture it sees is labelled.
pub fn respond(
    rules: Res<Rules>,
    mut caregivers: Query<(&Presence, &Wards, &Mind, &mut Stream)>,
    mut robots: Query<(&Intent, &Attempt, &mut Exchange)>,
) {
    let setup = &rules.setup;
    for (presence, wards, mind, mut rng) in &mut caregivers {
        for robot in wards.iter() {
            let Ok((intent, attempt, mut exchange)) = robots.get_mut(robot) else {
                continue;
            };
            *exchange = Exchange::default();
            if !presence.present {
                continue;
            }
            match intent.act {
                Act::Say(word) => match setup.dictionary.kind(word) {
                    WordKind::Noun(object) if setup.caregiver.understands_names => {
                        exchange.given = Some(object);
                    }
                    _ => {
                        let stimulus = Stimulus::Heard(word);
                        exchange.stimulus = Some(stimulus);
                        exchange.given = Some(mind.0.choose(stimulus, &mut rng.0));
                    }
                },
                Act::Gesture(gesture, object) if attempt.reached => {
                    exchange.label = Some((gesture, object));
                    if matches!(gesture, Gesture::Point | Gesture::Hold) {
                        let stimulus = Stimulus::Saw(gesture, object);
                        exchange.stimulus = Some(stimulus);
                        exchange.given = Some(mind.0.choose(stimulus, &mut rng.0));
                    }
                }
                Act::Gesture(..) | Act::Idle => {}
            }
        }
    }
}

/// Each caregiver reads its robots' antennas: its bandit learns from the robot's reward, and
/// after a success it names the object it gave.
pub fn observe(
    rules: Res<Rules>,
    mut caregivers: Query<(&Presence, &Wards, &mut Mind)>,
    mut robots: Query<(&Feedback, &mut Exchange)>,
) {
    let h = rules.setup.caregiver.h;
    for (presence, wards, mut mind) in &mut caregivers {
        if !presence.present {
            continue;
        }
        for robot in wards.iter() {
            let Ok((feedback, mut exchange)) = robots.get_mut(robot) else {
                continue;
            };
            if let (Some(stimulus), Some(object)) = (exchange.stimulus, exchange.given) {
                mind.0.learn(stimulus, object, feedback.reward, h);
            }
            if feedback.satisfied && exchange.given.is_some() {
                exchange.name_heard = exchange.given;
            }
        }
    }
}
