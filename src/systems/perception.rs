//! Perception stage: what each robot sees of its caregiver and its table.

use crate::world::{Attendance, CaredBy, Clock, InUse, Percept, Reach, Surroundings, Threading};
use bevy_ecs::prelude::*;

/// Population extension, where objects a robot obtains leave its table for a while (see
/// [`super::objects_leave_table`]): which objects are on the robot's table now. Elsewhere
/// every object stays on it (as spawned).
pub fn see_table(
    threading: Res<Threading>,
    clock: Res<Clock>,
    objects: Query<&InUse>,
    mut robots: Query<(&Surroundings, &mut Percept)>,
) {
    each!(threading, robots, |(surroundings, mut percept)| {
        let mut on_table = 0u64;
        for (i, &object) in surroundings.0.iter().enumerate() {
            if objects.get(object).is_ok_and(|o| o.until <= clock.0) {
                on_table |= 1 << i;
            }
        }
        percept.bypass_change_detection().on_table = on_table;
    });
}

/// Sees whether the caregiver is there, and which objects on the table the robot judges
/// within reach (by its [`Reach`], which follows the objects as they move). What objects look
/// like is the scenario's [`Sight`](crate::scenario::Sight), the same for every robot.
pub fn perceive(
    threading: Res<Threading>,
    caregivers: Query<&Attendance>,
    mut robots: Query<(&CaredBy, &Reach, &mut Percept)>,
) {
    each!(threading, robots, |(cared_by, reach, mut percept)| {
        let percept = percept.bypass_change_detection();
        percept.caregiver_present = caregivers.get(cared_by.0).is_ok_and(|a| a.present);
        percept.within_reach = percept.on_table & reach.judged;
    });
}
