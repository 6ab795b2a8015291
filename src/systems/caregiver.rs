//! Caregiver stage: caregivers answer their robots, and put back what gestures moved.

use super::action::set;
use crate::caregiver::{CaregiverMind, Virtual, answer, asks, waits};
use crate::placement::Place;
use crate::scenario::{CaregiverParams, Setup};
use crate::world::{
    Attempt, Attendance, Attention, CaregiverId, Exchange, Eyes, Intent, Mind, Percept, Reach,
    RobotId, Rules, Stream, Surroundings, Threading, Tutor, Wards, Whereabouts, Workspace,
};
use bevy_ecs::prelude::*;

/// Each present caregiver answers its robots (see [`answer`]), at most `capacity` per step
/// (0: all), starting after the last robot it answered so that every robot gets its turn. A
/// robot asking a busy caregiver waits (see [`waits`]). A caregiver with a [`Tutor`] speaks
/// and understands as that robot learned to, otherwise as the virtual caregiver.
pub fn respond(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut caregivers: Query<(
        &CaregiverId,
        &Attendance,
        &Wards,
        Option<&Tutor>,
        &mut Mind,
        &mut Stream,
        &mut Attention,
    )>,
    robots: Query<(&RobotId, &Intent, &Attempt, &Percept, &mut Exchange)>,
) {
    let setup = &rules.setup;
    each!(threading, caregivers, |(
        caregiver,
        attendance,
        wards,
        tutor,
        mut mind,
        mut rng,
        mut attention,
    )| {
        let (mind, rng, attention) = (
            mind.bypass_change_detection(),
            &mut rng.bypass_change_detection().0,
            attention.bypass_change_detection(),
        );
        let habits = setup.caregiver_of(caregiver.index);
        let (virtual_, capacity) = (
            virtual_caregiver(setup, habits),
            setup.capacity_of(caregiver.index),
        );
        let fresh = || {
            CaregiverMind::new(
                setup.dictionary.len(),
                setup.objects.len(),
                habits.gesture_prior,
            )
        };
        let count = wards.len();
        let start = attention.next as usize % count.max(1);
        let mut served = 0;
        for k in 0..count {
            let slot = (start + k) % count;
            // SAFETY: a robot is in exactly one caregiver's `Wards` (`CaredBy` is a
            // relationship), so no two caregivers reach the same robot's `Exchange`.
            let Some(Ok((id, intent, attempt, percept, mut exchange))) = wards
                .collection()
                .get(slot)
                .map(|&robot| unsafe { robots.get_unchecked(robot) })
            else {
                continue;
            };
            let exchange = exchange.bypass_change_detection();
            *exchange = Exchange::default();
            if !attendance.present || !asks(intent.act, attempt.reached) {
                continue;
            }
            if capacity > 0 && served == capacity {
                exchange.waiting = waits(intent.act);
                continue;
            }
            served += 1;
            attention.next = (slot + 1) as u32;
            let mind = mind.0.for_robot(id.index, fresh);
            let (act, on_table) = (intent.act, percept.on_table);
            let answer = match tutor {
                Some(tutor) => answer(&*tutor.0, mind, act, on_table, rng),
                None => answer(&virtual_, mind, act, on_table, rng),
            };
            *exchange = Exchange {
                stimulus: answer.stimulus,
                given: answer.given,
                label: answer.label,
                waiting: false,
            };
        }
        attention.served += u64::from(served);
        attention.peak = attention.peak.max(served);
    });
}

/// The virtual caregiver of `setup` with the habits `habits`.
pub(super) fn virtual_caregiver<'s>(setup: &'s Setup, habits: &CaregiverParams) -> Virtual<'s> {
    Virtual {
        dictionary: &setup.dictionary,
        objects: &setup.objects,
        understands_names: habits.understands_names,
        names_objects: habits.names_objects,
    }
}

/// Placement extension, on tables with one robot (see [`super::objects_move`]): a caregiver
/// who is there puts back home every object its robot moved (in dynamic physics, every object
/// of the scene, exactly); the robot, who remembers its table, judges them as at its first
/// look.
pub fn tidy(
    rules: Res<Rules>,
    mut objects: Query<&mut Whereabouts>,
    mut robots: Query<(
        &RobotId,
        &Percept,
        &Surroundings,
        &mut Reach,
        &Eyes,
        Option<&mut Workspace>,
    )>,
) {
    let setup = &rules.setup;
    for (id, percept, surroundings, mut reach, eyes, workspace) in &mut robots {
        // In a rapier scene the caregiver also straightens what moved less than `MOVED`.
        let scene = workspace.is_some();
        if reach.away == 0 && !scene || !percept.caregiver_present {
            continue;
        }
        let body = setup.body_of(id.index);
        for (i, &entity) in surroundings.0.iter().enumerate() {
            let bit = 1u64 << i;
            if reach.away & bit == 0 {
                continue;
            }
            let Ok(mut whereabouts) = objects.get_mut(entity) else {
                continue;
            };
            whereabouts.0 = Place::Known(i as u8);
            set(&mut reach.seen, bit, body.seen[i]);
            set(&mut reach.reachable, bit, body.reachable[i]);
            set(&mut reach.judged, bit, eyes.homes & bit != 0);
        }
        reach.away = 0;
        if let Some(mut workspace) = workspace {
            workspace.lab.tidy(0);
        }
    }
}
