//! Perception stage: what each robot sees of its caregiver and its table.

use crate::world::{Body, CaredBy, Percept, Position, Presence, SceneRevision, Surroundings};
use bevy_ecs::prelude::*;

/// Sees whether the caregiver is present and, when the scene has changed, which objects are
/// within reach of the body.
pub fn perceive(
    revision: Res<SceneRevision>,
    caregivers: Query<&Presence>,
    objects: Query<&Position>,
    mut robots: Query<(&CaredBy, &Body, &Surroundings, &mut Percept)>,
) {
    for (cared_by, body, surroundings, mut percept) in &mut robots {
        let present = caregivers.get(cared_by.0).is_ok_and(|p| p.present);
        if percept.caregiver_present != present {
            percept.caregiver_present = present;
        }
        if percept.revision != revision.0 {
            let reach2 = body.reach_radius * body.reach_radius;
            let mut mask = 0u64;
            for (i, &object) in surroundings.0.iter().enumerate() {
                if objects.get(object).is_ok_and(|p| p.0.distance_squared(body.position) <= reach2) {
                    mask |= 1 << i;
                }
            }
            percept.within_reach = mask;
            percept.revision = revision.0;
        }
    }
}
