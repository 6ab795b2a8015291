//! Perception stage: what each robot sees of its caregiver and its table.

use crate::world::{
    Body, CaredBy, Clock, Features, InUse, Percept, Presence, Rules, SceneRevision, Sight,
    Surroundings, Threading,
};
use bevy_ecs::prelude::*;

/// Sees whether the caregiver is present, which objects on the table the robot judges within
/// reach (its `Body`, updated whenever an object moves) and, when objects have left or come
/// back to the table, which are on it and what they look like.
pub fn perceive(
    threading: Res<Threading>,
    rules: Res<Rules>,
    clock: Res<Clock>,
    revision: Res<SceneRevision>,
    caregivers: Query<&Presence>,
    objects: Query<(&Features, &InUse)>,
    mut robots: Query<(&CaredBy, &Body, &Surroundings, &mut Percept, &mut Sight)>,
) {
    // Objects that leave the table come back with time, so then the table is looked at anew
    // every step; otherwise only when something moved.
    let every_step = rules.setup.population.in_use_steps > 0;
    each!(threading, robots, |(
        cared_by,
        body,
        surroundings,
        mut percept,
        mut sight,
    )| {
        let present = caregivers.get(cared_by.0).is_ok_and(|p| p.present);
        if percept.caregiver_present != present {
            percept.caregiver_present = present;
        }
        if every_step || percept.revision != revision.0 {
            let mut on_table = 0u64;
            sight.features.clear();
            for (i, &object) in surroundings.0.iter().enumerate() {
                let Ok((features, in_use)) = objects.get(object) else {
                    continue;
                };
                if in_use.until <= clock.0 {
                    on_table |= 1 << i;
                }
                sight.stride = features.0.len();
                sight.features.extend_from_slice(&features.0);
            }
            percept.on_table = on_table;
            percept.revision = revision.0;
        }
        let within_reach = percept.on_table & body.judged;
        if percept.within_reach != within_reach {
            percept.within_reach = within_reach;
        }
    });
}
