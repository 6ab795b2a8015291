//! The replay's tape: the systems that record one robot's steps into the world's [`Tape`],
//! where it has one (see [`crate::replay`]).

use super::action::aim;
use crate::caregiver::Label;
use crate::placement::Place;
use crate::replay::{Frame, Played, Tape};
use crate::robot::Act;
use crate::world::{
    Attempt, Clock, Exchange, Feedback, Intent, Lexicon, Motivation, Percept, Reach, RobotId,
    Rules, Surroundings, Whereabouts, Workspace,
};
use bevy_ecs::prelude::*;

/// Action stage, right after the gestures and before anything moves the objects: which
/// trajectory the taped robot's arm played (aimed as [`act`](super::act) aimed it), and in
/// dynamic physics where its rapier scene left the objects.
pub fn tape_gesture(
    rules: Res<Rules>,
    mut tape: ResMut<Tape>,
    objects: Query<&Whereabouts>,
    robots: Query<(
        &RobotId,
        &Intent,
        &Percept,
        &Reach,
        &Surroundings,
        Option<&Workspace>,
    )>,
) {
    let tape = tape.bypass_change_detection();
    let Some((_, intent, percept, reach, surroundings, workspace)) =
        robots.iter().find(|(id, ..)| **id == tape.robot)
    else {
        return;
    };
    let motion = match intent.act {
        Act::Gesture(gesture, target) => {
            let plans = workspace.map(|w| w.plans.as_slice());
            aim(
                rules.setup.body_of(tape.robot.index),
                gesture,
                target,
                percept,
                reach,
                surroundings,
                &objects,
                plans,
            )
            .played()
            .map(|t| tape.motion(&t.angles))
        }
        Act::Say(_) | Act::Idle => None,
    };
    let left = workspace.filter(|_| motion.is_some()).map(|w| {
        (0..surroundings.0.len())
            .map(|i| w.lab.object(0, i).as_vec3().to_array())
            .collect()
    });
    tape.pending = Played { motion, left };
}

/// Metrics stage: the rest of the taped robot's step, and the step onto the tape.
pub fn tape_step(
    rules: Res<Rules>,
    clock: Res<Clock>,
    mut tape: ResMut<Tape>,
    objects: Query<&Whereabouts>,
    robots: Query<(
        &RobotId,
        &Motivation,
        &Intent,
        &Attempt,
        &Percept,
        &Exchange,
        &Feedback,
        &Lexicon,
        &Surroundings,
    )>,
) {
    let setup = &rules.setup;
    let tape = tape.bypass_change_detection();
    let Some((_, motivation, intent, attempt, percept, exchange, feedback, lexicon, surroundings)) =
        robots.iter().find(|(id, ..)| **id == tape.robot)
    else {
        return;
    };
    let played = std::mem::take(&mut tape.pending);
    // A robot kept waiting by a busy caregiver made its gesture all the same (see `act`).
    let act = match intent.act {
        Act::Idle => None,
        act => motivation.active.and(Some(act)),
    };
    let learned: Vec<_> = (lexicon.0.iter())
        .filter(|&w| !tape.known.contains(w))
        .collect();
    for &w in &learned {
        tape.known.insert(w);
    }
    let positions = surroundings.0.iter().enumerate().map(|(i, &o)| {
        let place = objects.get(o).map_or(Place::Known(i as u8), |w| w.0);
        setup.position(place).as_vec3().to_array()
    });
    tape.frames.push(Frame {
        step: clock.0,
        need: motivation.active,
        act,
        reached: attempt.reached,
        motion: played.motion.filter(|_| act.is_some()),
        present: percept.caregiver_present,
        waiting: exchange.waiting,
        given: exchange.given,
        label: exchange.label.map(Label::target),
        obtained: feedback.obtained,
        reward: feedback.reward,
        satisfied: feedback.satisfied,
        feeling: feedback.shown,
        heard: feedback.name_heard.map(|(object, _)| object),
        learned,
        left: played.left.filter(|_| act.is_some()),
        objects: positions.collect(),
        on_table: (0..surroundings.0.len())
            .map(|i| percept.on_table & (1 << i) != 0)
            .collect(),
    });
}
