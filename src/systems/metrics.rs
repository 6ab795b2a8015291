//! Metrics stage: each robot's iteration is recorded.

use crate::robot::Act;
use crate::world::{Exchange, Feedback, History, Intent, Motivation, Step, Threading, Waits};
use bevy_ecs::prelude::*;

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
            waits.bypass_change_detection().0 += 1;
        } else if let (Some(need), Act::Say(_) | Act::Gesture(..)) = (motivation.active, intent.act)
        {
            history
                .bypass_change_detection()
                .0
                .push(Step::new(need, feedback.satisfied));
        }
    });
}
