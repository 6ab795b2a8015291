//! From a valid scenario to the [`Setup`] worlds are built from: the dictionary, the places
//! objects can stand, every gesture planned to every place, and the phrasebooks.

use super::robot::{Bodies, Embodiment};
use crate::caregiver::Phrasebook;
use crate::kinematics::Ik;
use crate::lexicon::{Dictionary, Gesture, WordKind};
use crate::motion::{Scene as MotionScene, Trajectory, plan};
use crate::placement::rest;
use crate::scenario::Scenario;
use crate::scenario::setup::{
    BodySetup, CaregiverParams, ConditionSetup, Generation, ObjectSetup, PlaceSetup, Setup, Sight,
};
use glam::{DVec3, Vec3};
use std::sync::Arc;

/// The setup of `s`, a scenario without problems, with its robots' `bodies` and its
/// `conditions`.
pub(super) fn setup(s: &Scenario, bodies: Bodies, conditions: Vec<ConditionSetup>) -> Setup {
    let (r, c, pop) = (&s.robot, &s.caregiver, &s.population);
    let mut dictionary = Dictionary::new();
    let proto_words = s
        .proto_words
        .iter()
        .map(|w| dictionary.intern(w, WordKind::Proto))
        .collect();
    let objects = s
        .objects
        .iter()
        .enumerate()
        .map(|(i, o)| ObjectSetup {
            name: dictionary.intern(&o.name, WordKind::Noun(i as u8)),
            affords: s
                .needs
                .iter()
                .position(|n| n == &o.affords)
                .unwrap_or_default() as u8,
            position: Vec3::from(o.position),
        })
        .collect::<Vec<_>>();
    // Where objects can stand: their homes, where a lone give leaves them, and where takes
    // put them down (from any of these, closed under taking).
    let scene = MotionScene::default();
    let half = r.dynamics.object_half_size;
    let homes: Vec<DVec3> = objects.iter().map(|o| o.position.as_dvec3()).collect();
    let table = scene.table(&homes, half);
    let mut spots = homes.clone();
    let given = spot(&mut spots, rest(table.as_ref(), scene.caregiver_hand, half));
    let mut taken_to = Vec::new();
    while taken_to.len() < spots.len() {
        let down = rest(table.as_ref(), scene.brought(spots[taken_to.len()]), half);
        taken_to.push(spot(&mut spots, down) as u8);
    }
    let places: Vec<PlaceSetup> = spots
        .iter()
        .zip(taken_to)
        .map(|(&at, taken_to)| PlaceSetup {
            position: at.as_vec3(),
            taken_to,
        })
        .collect();
    let Bodies { loaded, of_group } = bodies;
    let bodies = (loaded.into_iter())
        .map(|body| embodied(body, &places, &scene, r.trajectory_steps as usize))
        .collect();
    let verbs = Gesture::ALL.map(|g| dictionary.intern(g.verb(), WordKind::Verb(g)));
    let mut phrasebook = |template: &str| {
        let template: Vec<&str> = template.split_whitespace().collect();
        for token in &template {
            if !matches!(*token, "{verb}" | "{object}") {
                dictionary.intern(token, WordKind::Function);
            }
        }
        Phrasebook::new(objects.len(), |g, o| {
            template
                .iter()
                .map(|&t| match t {
                    "{verb}" => dictionary.id(g.verb()),
                    "{object}" => Some(objects[usize::from(o)].name),
                    word => dictionary.id(word),
                })
                .map(|id| id.unwrap_or_default())
                .collect()
        })
    };
    let phrases = phrasebook(&c.label);
    let commands = s.test_phase.as_ref().map(|t| phrasebook(&t.command));

    let caregiver = CaregiverParams {
        h: c.h,
        gesture_prior: c.gesture_prior,
        understands_names: c.understands_names,
        names_objects: c.names_objects,
        phrases,
    };
    Setup {
        name: s.name.clone(),
        description: s.description.clone(),
        seed: s.seed,
        reps: s.reps as u32,
        iterations: s.iterations as u32,
        window: s.window as u32,
        needs: s.needs.clone(),
        dictionary,
        proto_words,
        verbs,
        objects,
        sight: Sight::new(
            s.objects.first().map_or(0, |o| o.features.len()),
            s.objects.iter().flat_map(|o| o.features.clone()).collect(),
        ),
        population: pop.clone(),
        robot: r.clone(),
        places,
        given,
        table,
        bodies,
        verb_model: s.verb_model.clone(),
        commands,
        groups: super::groups::build(s, &caregiver, &of_group),
        tutors: None,
        caregiver,
        conditions,
        generation: s.generations.map(|g| Generation {
            index: 0,
            count: g.count,
            teachers: g.teachers,
        }),
    }
}

/// What `body` reaches and sees of `places`, with every gesture planned to each of them
/// (`steps` samples each).
fn embodied(
    body: Embodiment,
    places: &[PlaceSetup],
    scene: &MotionScene,
    steps: usize,
) -> BodySetup {
    let Embodiment {
        name,
        arm,
        eyes,
        expressions,
    } = body;
    let at = |p: &PlaceSetup| p.position.as_dvec3();
    let reachable = (places.iter())
        .map(|p| {
            (arm.as_ref()).is_some_and(|(body, arm)| {
                Ik::default().solve(body, &arm.chain, at(p), &[]).is_ok()
            })
        })
        .collect();
    let seen = (places.iter())
        .map(|p| eyes.is_none_or(|eyes| eyes.rig.project(at(p)).is_some()))
        .collect();
    // Every gesture to every place is planned once, here.
    let gestures: Vec<Option<Trajectory>> = Gesture::ALL
        .iter()
        .flat_map(|&g| places.iter().map(move |p| (g, p)))
        .map(|(g, p)| {
            let (body, arm) = arm.as_ref()?;
            plan(body, arm, g, at(p), scene, steps).ok()
        })
        .collect();
    let targets = gestures
        .iter()
        .map(|t| {
            t.as_ref()
                .map(|t| t.angles.iter().flatten().map(|&a| a as f32).collect())
        })
        .collect();
    BodySetup {
        name,
        reachable,
        seen,
        gestures,
        targets,
        limb: arm.map(Arc::new),
        expressions,
        eyes,
    }
}

/// The index of `at` among `spots`, added if it is not there yet.
fn spot(spots: &mut Vec<DVec3>, at: DVec3) -> usize {
    spots
        .iter()
        .position(|s| s.distance(at) < 1e-9)
        .unwrap_or_else(|| {
            spots.push(at);
            spots.len() - 1
        })
}
