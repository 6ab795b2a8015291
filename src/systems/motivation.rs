//! Motivation stage: the clock, who attends whom, the caregivers' presence, the robots' needs.

use crate::motivation::draw_need;
use crate::world::{
    Attendance, CaredBy, CaregiverId, Clock, Feedback, History, Link, Migrant, Motivation,
    ObjectId, RobotData, RobotId, Rules, Stream, Threading, emigrate, immigrate,
};
use bevy_ecs::prelude::*;

/// Advances the common clock to the next iteration.
pub fn advance_clock(mut clock: ResMut<Clock>) {
    clock.0 += 1;
}

/// Population extension, at the steps [`super::redeal_due`] picks: each repetition's robots
/// are dealt to its caregivers anew (see [`crate::scenario::Setup::deal`]), and each
/// caregiver serves its robots in the order they were dealt. In a repetition cut among
/// processes ([`Link`]), a robot dealt to a caregiver another process holds moves there with
/// all its state. The result does not depend on the order of the entities.
pub fn redeal(world: &mut World) {
    let rules = world.resource::<Rules>().clone();
    let setup = &rules.setup;
    let step = world.resource::<Clock>().0;
    let key = setup.conditions[rules.condition].key;
    let link = world.get_resource::<Link>().cloned();
    let mut robots: Vec<(RobotId, Entity)> = world
        .query::<(&RobotId, Entity)>()
        .iter(world)
        .map(|(id, e)| (*id, e))
        .collect();
    robots.sort();
    let mut caregivers: Vec<(CaregiverId, Entity)> = world
        .query::<(&CaregiverId, Entity)>()
        .iter(world)
        .map(|(id, e)| (*id, e))
        .collect();
    caregivers.sort();
    let mut reps: Vec<u32> = caregivers.iter().map(|(id, _)| id.rep).collect();
    reps.dedup();
    for rep in reps {
        let dealt = setup.deal(key, rep, step);
        if let Some(link) = &link {
            cross(world, link, rep, &dealt, &mut robots, &caregivers);
        }
        let robot = |index| {
            let id = RobotId { rep, index };
            let at = robots.binary_search_by_key(&id, |&(id, _)| id).ok()?;
            Some(robots[at].1)
        };
        let caregiver = |index| {
            let id = CaregiverId { rep, index };
            let at = caregivers.binary_search_by_key(&id, |&(id, _)| id).ok()?;
            Some(caregivers[at].1)
        };
        for &(r, c) in &dealt {
            if let (Some(r), Some(c)) = (robot(r), caregiver(c)) {
                world.entity_mut(r).insert(CaredBy(c));
            }
        }
    }
}

/// Sends this process's robots of repetition `rep` that `dealt` gives to another member's
/// caregivers to that member, and takes in the robots dealt to its own caregivers from the
/// others; `robots` (sorted) follows.
fn cross(
    world: &mut World,
    link: &Link,
    rep: u32,
    dealt: &[(u32, u32)],
    robots: &mut Vec<(RobotId, Entity)>,
    caregivers: &[(CaregiverId, Entity)],
) {
    let me = link.crossing.member();
    let mut outgoing: Vec<Vec<Migrant>> = link.held.iter().map(|_| Vec::new()).collect();
    let mut carer_of = vec![0; dealt.len()];
    let mut query = world.query::<RobotData>();
    for &(r, c) in dealt {
        carer_of[r as usize] = c;
        let holder = link.holder(c);
        let id = RobotId { rep, index: r };
        if let (true, Ok(at)) = (
            holder != me,
            robots.binary_search_by_key(&id, |&(id, _)| id),
        ) {
            outgoing[holder].push(emigrate(world, &mut query, robots[at].1));
        }
    }
    robots.retain(|&(_, e)| world.get_entity(e).is_ok());
    let outgoing = (outgoing.iter())
        .map(|m| postcard::to_allocvec(m).expect("robots always serialize"))
        .collect();
    let arrived = link.crossing.exchange(outgoing);
    let mut shared: Vec<(u8, Entity)> = world
        .query::<(&ObjectId, Entity)>()
        .iter(world)
        .filter(|(id, _)| id.rep == rep && id.owner.is_none())
        .map(|(id, e)| (id.index, e))
        .collect();
    shared.sort();
    let shared: Vec<Entity> = shared.into_iter().map(|(_, e)| e).collect();
    let iterations = world.resource::<Rules>().setup.iterations as usize;
    for bytes in arrived {
        let migrants: Vec<Migrant> =
            postcard::from_bytes(&bytes).expect("another process's robots decode");
        for migrant in migrants {
            let id = migrant.robot.id;
            let carer = CaregiverId {
                rep,
                index: carer_of[id.index as usize],
            };
            let at = caregivers.binary_search_by_key(&carer, |&(id, _)| id);
            let caregiver = caregivers[at.expect("dealt to a caregiver held here")].1;
            let robot = immigrate(world, migrant, caregiver, &shared);
            if let Some(mut history) = world.get_mut::<History>(robot) {
                let len = history.0.len();
                history.0.reserve_exact(iterations.saturating_sub(len));
            }
            robots.push((id, robot));
        }
    }
    robots.sort();
}

/// Sets each caregiver's presence from its schedule.
pub fn update_presence(clock: Res<Clock>, mut caregivers: Query<&mut Attendance>) {
    for mut attendance in &mut caregivers {
        let attendance = attendance.bypass_change_detection();
        attendance.present = attendance.schedule.present_at(clock.0);
    }
}

/// Draws a new need, uniformly, for every robot whose need was satisfied (or that has none).
/// The drives of its need entities follow (see [`Motivation::drive`]).
pub fn draw_needs(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut robots: Query<(&mut Motivation, &Feedback, &mut Stream)>,
) {
    let count = rules.setup.needs.len();
    each!(threading, robots, |(mut motivation, feedback, mut rng)| {
        if motivation.active.is_none() || feedback.satisfied {
            let rng = &mut rng.bypass_change_detection().0;
            motivation.bypass_change_detection().active = Some(draw_need(count, rng) as u8);
        }
    });
}
