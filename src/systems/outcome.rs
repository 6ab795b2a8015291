//! Outcome stage: who gets contested objects, what each robot obtained and its reward, and
//! what its caregiver makes of the robot's antennas.

use super::caregiver::virtual_caregiver;
use crate::caregiver::{Caregiving, Stimulus};
use crate::expression::Feeling;
use crate::scenario::TableScope;
use crate::world::{
    Attempt, Attendance, Attention, CaregiverId, Clock, Exchange, Feedback, InUse, Link, Mind,
    Motivation, ObjectId, RobotId, Rules, Surroundings, Threading, Tutor, Wards, pack, unpack,
};
use bevy_ecs::prelude::*;

/// Population extension, where objects a robot obtains leave its table (see
/// [`super::objects_leave_table`]): each object taken or handed over this step goes to the
/// robot with the lowest id among those after it, and is off the table for `in_use_steps`
/// steps. The outcome does not depend on the order robots are visited in; in a repetition
/// cut among processes ([`Link`]), the shared table's claims are the strongest of any
/// process's robots.
pub fn claim_objects(
    rules: Res<Rules>,
    clock: Res<Clock>,
    link: Option<Res<Link>>,
    mut objects: Query<(&ObjectId, &mut InUse)>,
    robots: Query<(&RobotId, &Surroundings, &Attempt, &Exchange)>,
) {
    for (id, surroundings, attempt, exchange) in &robots {
        let Some((_, mut in_use)) = exchange
            .given
            .or(attempt.taken)
            .and_then(|o| surroundings.0.get(usize::from(o)))
            .and_then(|&o| objects.get_mut(o).ok())
        else {
            continue;
        };
        if in_use.claim.is_none_or(|best| *id < best) {
            in_use.claim = Some(*id);
        }
    }
    if let Some(link) = link
        && rules.setup.population.table == TableScope::Shared
    {
        // The shared table's objects, in object-index order: the same at every process.
        let mut table: Vec<(u8, Mut<InUse>)> = (objects.iter_mut())
            .filter(|(id, _)| id.owner.is_none())
            .map(|(id, in_use)| (id.index, in_use))
            .collect();
        table.sort_by_key(|(index, _)| *index);
        let mut claims: Vec<u64> = (table.iter())
            .map(|(_, in_use)| in_use.claim.map_or(u64::MAX, pack))
            .collect();
        link.strongest(&mut claims);
        for ((_, in_use), claim) in table.iter_mut().zip(claims) {
            in_use.bypass_change_detection().claim = (claim != u64::MAX).then(|| unpack(claim));
        }
    }
    let until = clock.0 + rules.setup.population.in_use_steps;
    for (_, mut in_use) in &mut objects {
        let in_use = in_use.bypass_change_detection();
        if let Some(winner) = in_use.claim.take() {
            in_use.by = Some(winner);
            in_use.until = until;
        }
    }
}

/// Settles each robot's iteration: the object it ended up with (the one handed over, else the
/// one it took, unless another robot got it first), whether that satisfies its need (what an
/// object affords is the scenario's), and the reward.
pub fn settle(
    rules: Res<Rules>,
    threading: Res<Threading>,
    clock: Res<Clock>,
    objects: Query<&InUse>,
    mut robots: Query<(
        &RobotId,
        &Motivation,
        &Surroundings,
        &Attempt,
        &Exchange,
        &mut Feedback,
    )>,
) {
    let setup = &rules.setup;
    // Only where objects leave the table can another robot have got one first.
    let contested = setup.objects_leave_table();
    each!(threading, robots, |(
        id,
        motivation,
        surroundings,
        attempt,
        exchange,
        mut feedback,
    )| {
        let feedback = feedback.bypass_change_detection();
        if exchange.waiting {
            *feedback = Feedback::default();
            return;
        }
        // An object off the table since this step is its winner's alone.
        let obtained = exchange.given.or(attempt.taken).filter(|&o| {
            !contested
                || surroundings.0.get(usize::from(o)).is_none_or(|&o| {
                    (objects.get(o).ok())
                        .is_none_or(|in_use| in_use.until <= clock.0 || in_use.by == Some(*id))
                })
        });
        let satisfied = match (obtained, motivation.active) {
            (Some(object), Some(need)) => setup.objects[usize::from(object)].affords == need,
            _ => false,
        };
        *feedback = Feedback {
            obtained,
            reward: setup.robot_of(id.index).reward(satisfied),
            satisfied,
            shown: Some(if satisfied {
                Feeling::Satisfied
            } else {
                Feeling::Frustrated
            }),
            name_heard: None,
        };
    });
}

/// Each caregiver reads its robots' antennas: its bandit learns from the robot's reward for
/// the object it chose (and counts the answers to a word whose meaning in its memory failed
/// the robot), and after a success it names the object it gave, with the word its
/// [`Caregiving`] has for it.
pub fn observe(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut caregivers: Query<(
        &CaregiverId,
        &Attendance,
        &Wards,
        Option<&Tutor>,
        &mut Mind,
        &mut Attention,
    )>,
    robots: Query<(&RobotId, &Exchange, &mut Feedback)>,
) {
    each!(threading, caregivers, |(
        caregiver,
        attendance,
        wards,
        tutor,
        mut mind,
        mut attention,
    )| {
        if !attendance.present {
            return;
        }
        let habits = rules.setup.caregiver_of(caregiver.index);
        let (h, virtual_) = (habits.h, virtual_caregiver(&rules.setup, habits));
        let mind = mind.bypass_change_detection();
        let (mut from_memory, mut misled) = (0, 0);
        for &robot in wards.collection() {
            // SAFETY: a robot is in exactly one caregiver's `Wards` (`CaredBy` is a
            // relationship), so no two caregivers reach the same robot's `Feedback`.
            let Ok((id, exchange, mut feedback)) = (unsafe { robots.get_unchecked(robot) }) else {
                continue;
            };
            // What it chose reached the robot (and not another robot first).
            let chosen = exchange.stimulus.zip(feedback.obtained);
            if let Some((stimulus, object)) = chosen {
                // The mind that chose exists: `respond` made it.
                if let Some(mind) = mind.0.existing(id.index) {
                    if let Stimulus::Heard(_) = stimulus {
                        from_memory += 1;
                        misled += u64::from(!feedback.satisfied && mind.means(stimulus, object));
                    }
                    mind.learn(stimulus, object, feedback.reward, h);
                }
            }
            if let (true, Some(given)) = (feedback.satisfied, exchange.given) {
                let word = match tutor {
                    Some(tutor) => tutor.0.name_after_success(given),
                    None => virtual_.name_after_success(given),
                };
                feedback.bypass_change_detection().name_heard = word.map(|w| (given, w));
            }
        }
        if from_memory > 0 {
            let attention = attention.bypass_change_detection();
            attention.from_memory += from_memory;
            attention.misled += misled;
        }
    });
}
