//! The table's share of the outcome: objects robots obtained leave the table for a while, and
//! a contested object goes to the robot with the lowest id.

use crate::world::{Attempt, Clock, Exchange, InUse, RobotId, Rules, SceneRevision, Surroundings};
use bevy_ecs::prelude::*;

/// Settles who gets the objects taken or handed over this step (when objects leave the table
/// at all, `in_use_steps` > 0): the robot with the lowest id among those after one object gets
/// it, the others go without, and the object is off the table for `in_use_steps` steps. The
/// outcome does not depend on the order robots are visited in.
pub fn claim_objects(
    rules: Res<Rules>,
    clock: Res<Clock>,
    mut revision: ResMut<SceneRevision>,
    mut objects: Query<&mut InUse>,
    mut robots: Query<(Entity, &RobotId, &Surroundings, &mut Attempt, &mut Exchange)>,
) {
    let steps = rules.setup.population.in_use_steps;
    if steps == 0 {
        return;
    }
    let wanted = |surroundings: &Surroundings, attempt: &Attempt, exchange: &Exchange| {
        let object = exchange.given.or(attempt.taken)?;
        surroundings.0.get(usize::from(object)).copied()
    };
    for (robot, id, surroundings, attempt, exchange) in &robots {
        let Some(mut in_use) =
            wanted(surroundings, attempt, exchange).and_then(|o| objects.get_mut(o).ok())
        else {
            continue;
        };
        if in_use.claim.is_none_or(|(best, _)| *id < best) {
            in_use.claim = Some((*id, robot));
        }
    }
    let mut moved = false;
    for (robot, _, surroundings, mut attempt, mut exchange) in &mut robots {
        let Some(mut in_use) =
            wanted(surroundings, &attempt, &exchange).and_then(|o| objects.get_mut(o).ok())
        else {
            continue;
        };
        if in_use.claim.is_some_and(|(_, winner)| winner == robot) {
            in_use.by = Some(robot);
            in_use.until = clock.0 + steps;
            moved = true;
        } else {
            attempt.taken = None;
            exchange.given = None;
            exchange.stimulus = None;
        }
    }
    for mut in_use in &mut objects {
        if in_use.claim.is_some() {
            in_use.claim = None;
        }
    }
    if moved {
        revision.0 += 1;
    }
}
