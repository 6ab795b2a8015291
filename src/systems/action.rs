//! Action stage: gestures act on objects, and (on tables with one robot) leave them where
//! they end up.

use crate::kinematics::Ik;
use crate::lexicon::Gesture;
use crate::motion::{Scene as MotionScene, Trajectory, plan};
use crate::placement::Place;
use crate::robot::Act;
use crate::scenario::{BodySetup, Setup};
use crate::world::{
    Attempt, Eyes, Intent, Percept, Reach, RobotId, Rules, Surroundings, Threading, Whereabouts,
    Workspace,
};
use bevy_ecs::prelude::*;
use glam::DVec3;

/// Carries out gestures: a target truly out of reach (whatever the robot judged by eye) or
/// off the table defeats a gesture that needs reach; a take within reach brings the object to
/// the robot. A gesture is planned to where its target stands now, and one made to one of the
/// scenario's places records its trajectory. In `dynamic` physics the arm plays the
/// trajectory in the robot's rapier scene (the caregiver's hand held out if it is there), and
/// a hold, take or give whose grasp or carry fails there fails.
pub fn act(
    rules: Res<Rules>,
    threading: Res<Threading>,
    objects: Query<&Whereabouts>,
    mut robots: Query<(
        &RobotId,
        &Intent,
        &Percept,
        &Reach,
        &Surroundings,
        &mut Attempt,
        Option<&mut Workspace>,
    )>,
) {
    let setup = &rules.setup;
    let moves = setup.objects_move();
    each!(threading, robots, |(
        id,
        intent,
        percept,
        reach,
        surroundings,
        mut attempt,
        mut workspace,
    )| {
        *attempt.bypass_change_detection() = match intent.act {
            Act::Gesture(gesture, target) => {
                let (lab, plans) = match workspace.as_deref_mut() {
                    Some(Workspace { lab, plans }) => (Some(lab), Some(plans.as_slice())),
                    None => (None, None),
                };
                let aim = aim(
                    setup.body_of(id.index),
                    gesture,
                    target,
                    percept,
                    reach,
                    surroundings,
                    &objects,
                    plans,
                );
                let mut reached = aim.can;
                if let (Some(planned), Some(lab)) = (aim.played(), lab) {
                    lab.hold_out_hand(0, percept.caregiver_present);
                    reached = lab.carry_out(
                        0,
                        gesture,
                        usize::from(target),
                        planned,
                        &MotionScene::default(),
                    );
                    if !moves {
                        // On a table shared by several robots, objects stay at home.
                        lab.tidy(0);
                    }
                }
                Attempt {
                    reached,
                    taken: (reached && gesture == Gesture::Take).then_some(target),
                    trajectory: aim.plan.filter(|_| reached && aim.planned.is_some()),
                }
            }
            Act::Say(_) | Act::Idle => Attempt {
                reached: true,
                taken: None,
                trajectory: None,
            },
        };
    });
}

/// A gesture at one object of a robot's table, aimed as the Action stage aims it.
pub(super) struct Aim<'a> {
    /// The gesture planned to where the target stands (`None` where the arm cannot make it).
    pub(super) planned: Option<&'a Trajectory>,
    /// At one of the scenario's places, the plan's index in its body's table of gestures.
    pub(super) plan: Option<u16>,
    /// Whether the gesture can be made: it needs no reach, or the target is on the table and
    /// within the arm's reach, whatever the robot judged.
    pub(super) can: bool,
}

impl<'a> Aim<'a> {
    /// What the arm plays: the plan, where the gesture can be made.
    pub(super) fn played(&self) -> Option<&'a Trajectory> {
        self.planned.filter(|_| self.can)
    }
}

/// Aims `gesture` at object `target` with the robot's body `own`: an object that is not away
/// (see [`Reach::away`]) stands at its home; `plans` are the robot's plans to objects at free
/// places (dynamic physics), by object.
#[allow(clippy::too_many_arguments)]
pub(super) fn aim<'a>(
    own: &'a BodySetup,
    gesture: Gesture,
    target: u8,
    percept: &Percept,
    reach: &Reach,
    surroundings: &Surroundings,
    objects: &Query<&Whereabouts>,
    plans: Option<&'a [[Option<Trajectory>; 4]]>,
) -> Aim<'a> {
    let object = usize::from(target);
    let place = match reach.away & (1 << target) {
        0 => Place::Known(target),
        _ => surroundings
            .0
            .get(object)
            .and_then(|&o| objects.get(o).ok())
            .map_or(Place::Known(target), |w| w.0),
    };
    let (planned, plan) = match place {
        Place::Known(p) => (
            own.plan(gesture, usize::from(p)),
            Some(own.plan_index(gesture, usize::from(p)) as u16),
        ),
        Place::Free(_) => (
            plans.and_then(|p| p.get(object)?[gesture as usize].as_ref()),
            None,
        ),
    };
    let within = percept.on_table & reach.reachable & (1 << target) != 0;
    Aim {
        planned,
        plan,
        can: !gesture.needs_reach() || within,
    }
}

/// How far an object must be from where it stood to count as moved, and how near one of the
/// scenario's places to count as there, metres.
const MOVED: f64 = 0.02;

/// Placement extension, on tables with one robot (see [`super::objects_move`]): where this
/// step's gestures left the objects. In kinematic physics a take puts its object down in front
/// of the body in its lane, and a give with no caregiver there lets it fall where the hand
/// would be; in dynamic physics every object is where the robot's scene left it after the
/// gesture. The robot looks at each object that moved.
pub fn place_objects(
    rules: Res<Rules>,
    mut objects: Query<&mut Whereabouts>,
    mut robots: Query<(
        &RobotId,
        &Intent,
        &Attempt,
        &Percept,
        &Surroundings,
        &mut Reach,
        &mut Eyes,
        Option<&mut Workspace>,
    )>,
) {
    let setup = &rules.setup;
    for (id, intent, attempt, percept, surroundings, mut reach, mut eyes, mut workspace) in
        &mut robots
    {
        let Act::Gesture(gesture, target) = intent.act else {
            continue;
        };
        let own = setup.body_of(id.index);
        let target = usize::from(target);
        if let Some(workspace) = workspace.as_deref_mut() {
            // Anything in the scene may have moved.
            for (i, &entity) in surroundings.0.iter().enumerate() {
                let Ok(mut whereabouts) = objects.get_mut(entity) else {
                    continue;
                };
                let at = workspace.lab.object(0, i);
                if at.distance(setup.position(whereabouts.0)) > MOVED {
                    whereabouts.0 = settled(setup, at);
                    // A caregiver who is there puts it back before the robot acts again.
                    let plans = &mut workspace.plans[i];
                    *plans = Default::default();
                    let plans = (!percept.caregiver_present).then_some(plans);
                    look(setup, own, &mut reach, &mut eyes, plans, i, whereabouts.0);
                }
            }
            continue;
        }
        let moves = attempt.reached
            && (gesture == Gesture::Take || gesture == Gesture::Give && !percept.caregiver_present);
        let Some(mut whereabouts) = surroundings
            .0
            .get(target)
            .filter(|_| moves)
            .and_then(|&o| objects.get_mut(o).ok())
        else {
            continue;
        };
        let now = Place::Known(match (gesture, whereabouts.0) {
            (Gesture::Take, Place::Known(p)) => setup.places[usize::from(p)].taken_to,
            _ => setup.given as u8,
        });
        if now != whereabouts.0 {
            whereabouts.0 = now;
            look(setup, own, &mut reach, &mut eyes, None, target, now);
        }
    }
}

/// The place an object resting at `at` is at: the scenario's nearest place if it is within
/// `MOVED` of one, otherwise free.
fn settled(setup: &Setup, at: DVec3) -> Place {
    setup
        .places
        .iter()
        .enumerate()
        .map(|(p, place)| (p, place.position.as_dvec3().distance(at)))
        .filter(|&(_, d)| d <= MOVED)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(Place::Free(at.as_vec3().to_array()), |(p, _)| {
            Place::Known(p as u8)
        })
}

/// The robot, of body `own`, looks at object `object` now at `place`: whether both cameras see
/// it, whether it judges it within reach (a fresh stereo estimate; a home as at the first
/// look), and whether the arm can reach it. At a free place (dynamic physics) every gesture is
/// planned there, into `plans`, if given.
fn look(
    setup: &Setup,
    own: &BodySetup,
    reach: &mut Reach,
    eyes: &mut Eyes,
    plans: Option<&mut [Option<Trajectory>; 4]>,
    object: usize,
    place: Place,
) {
    let at = setup.position(place);
    let (seen, reachable) = match place {
        Place::Known(p) => (own.seen[usize::from(p)], own.reachable[usize::from(p)]),
        Place::Free(_) => {
            let seen = own.eyes.is_none_or(|e| e.rig.project(at).is_some());
            let reachable = own
                .limb
                .as_deref()
                .is_some_and(|(body, arm)| Ik::default().solve(body, &arm.chain, at, &[]).is_ok());
            (seen, reachable)
        }
    };
    let judged = match (place, own.eyes) {
        (Place::Known(p), _) if usize::from(p) < setup.objects.len() => eyes.homes & (1 << p) != 0,
        (_, Some(e)) => e.looks_within(at, &mut eyes.rng),
        (_, None) => reachable,
    };
    let bit = 1u64 << object;
    set(&mut reach.seen, bit, seen);
    set(&mut reach.reachable, bit, reachable);
    set(&mut reach.judged, bit, judged);
    set(&mut reach.away, bit, place != Place::Known(object as u8));
    if let (Some(plans), Some((limb, arm)), Place::Free(_)) = (plans, own.limb.as_deref(), place) {
        let steps = setup.robot.trajectory_steps as usize;
        *plans = Gesture::ALL.map(|g| plan(limb, arm, g, at, &MotionScene::default(), steps).ok());
    }
}

/// Sets or clears `bit` of `mask`.
pub(super) fn set(mask: &mut u64, bit: u64, on: bool) {
    if on {
        *mask |= bit;
    } else {
        *mask &= !bit;
    }
}
