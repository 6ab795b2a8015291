//! Motivation stage: the clock, the caregivers' presence, the robots' needs.

use crate::motivation::draw_need;
use crate::world::{Clock, Drive, Feedback, Motivation, Need, Needs, Presence, Rules, Stream};
use bevy_ecs::prelude::*;

/// Advances the common clock to the next iteration.
pub fn advance_clock(mut clock: ResMut<Clock>) {
    clock.0 += 1;
}

/// Sets each caregiver's presence from its schedule.
pub fn update_presence(clock: Res<Clock>, mut caregivers: Query<&mut Presence>) {
    for mut presence in &mut caregivers {
        let present = presence.schedule.present_at(clock.0);
        if presence.present != present {
            presence.present = present;
        }
    }
}

/// Draws a new need, uniformly, for every robot whose need was satisfied (or that has none),
/// and sets the drive of its need entities.
pub fn draw_needs(
    rules: Res<Rules>,
    mut robots: Query<(&mut Motivation, &Feedback, &mut Stream, &Needs)>,
    mut needs: Query<(&Need, &mut Drive)>,
) {
    let count = rules.setup.needs.len();
    for (mut motivation, feedback, mut rng, my_needs) in &mut robots {
        if motivation.active.is_some() && !feedback.satisfied {
            continue;
        }
        let active = draw_need(count, &mut rng.0) as u8;
        let previous = motivation.active.replace(active);
        // Only the need that stops and the need that starts change their drive.
        for (index, level) in [(previous, 0.0), (Some(active), 1.0)] {
            let entity = index.and_then(|i| my_needs.iter().nth(usize::from(i)));
            if let Some(Ok((need, mut drive))) = entity.map(|e| needs.get_mut(e)) {
                debug_assert_eq!(Some(need.index), index);
                drive.0 = level;
            }
        }
    }
}
