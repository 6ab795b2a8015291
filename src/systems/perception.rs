//! Perception stage: what each robot sees of its caregiver and its table.

use crate::world::{
    Body, CaredBy, Features, Percept, Position, Presence, SceneRevision, Sight, Surroundings,
    Threading,
};
use bevy_ecs::prelude::*;

/// Sees whether the caregiver is present and, when the scene has changed, which objects are
/// within reach of the body and what they look like.
pub fn perceive(
    threading: Res<Threading>,
    revision: Res<SceneRevision>,
    caregivers: Query<&Presence>,
    objects: Query<(&Position, &Features)>,
    mut robots: Query<(&CaredBy, &Body, &Surroundings, &mut Percept, &mut Sight)>,
) {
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
        if percept.revision != revision.0 {
            let reach2 = body.reach_radius * body.reach_radius;
            let mut mask = 0u64;
            sight.features.clear();
            for (i, &object) in surroundings.0.iter().enumerate() {
                let Ok((position, features)) = objects.get(object) else {
                    continue;
                };
                if position.0.distance_squared(body.position) <= reach2 {
                    mask |= 1 << i;
                }
                sight.stride = features.0.len();
                sight.features.extend_from_slice(&features.0);
            }
            percept.within_reach = mask;
            percept.revision = revision.0;
        }
    });
}
