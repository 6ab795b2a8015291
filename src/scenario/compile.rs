//! Validation of a parsed [`Scenario`] into the [`Setup`] that worlds are built from.

use super::locate::Step::{self, Field, Index};
use super::setup::{CaregiverParams, ConditionSetup, ObjectSetup, PlaceSetup, Setup, Sight};
use super::{Pairing, Presence, Scenario};
use crate::caregiver::{Phrasebook, PresenceChange, PresenceSchedule};
use crate::expression::{Feeling, antennas};
use crate::kinematics::{Body, BodyError, Ik};
use crate::lexicon::{Dictionary, Gesture, WordKind};
use crate::motion::{Arm, Scene as MotionScene, Trajectory, plan};
use crate::placement::rest;
use crate::rng::name_key;
use crate::stereo::{ReachByEye, StereoRig, looking_at};
use glam::{DVec3, Vec3};
use std::path::Path;
use std::sync::Arc;

mod verbs;

type Problems = Vec<(Vec<Step<'static>>, String)>;

fn check(
    problems: &mut Problems,
    ok: bool,
    at: Vec<Step<'static>>,
    message: impl FnOnce() -> String,
) {
    if !ok {
        problems.push((at, message()));
    }
}

fn duplicates<'a>(names: impl Iterator<Item = &'a str>) -> Vec<(usize, &'a str)> {
    let names: Vec<&str> = names.collect();
    (0..names.len())
        .filter(|&i| names[..i].contains(&names[i]))
        .map(|i| (i, names[i]))
        .collect()
}

/// The robot's eyes: its two camera links at the zero pose, turned toward the middle of its
/// table; the arm's reach is the shoulder-to-tip distance with every joint at zero.
fn eyes(
    r: &super::Robot,
    body: &Body,
    arm: &Arm,
    objects: &[super::Object],
    p: &mut Problems,
) -> Option<ReachByEye> {
    let camera = |name: &str| {
        let link = body.link(name)?;
        Some(body.forward(&body.chain_to(link), &[]).translation)
    };
    let (Some(left), Some(right)) = (camera(&r.cameras.0), camera(&r.cameras.1)) else {
        p.push((
            vec![Field("robot"), Field("cameras")],
            format!(
                "the body has no camera link \"{}\" or \"{}\"",
                r.cameras.0, r.cameras.1
            ),
        ));
        return None;
    };
    let table = objects
        .iter()
        .map(|o| Vec3::from(o.position).as_dvec3())
        .sum::<DVec3>()
        / objects.len().max(1) as f64;
    let (shoulder, reach) = body.reach(&arm.chain)?;
    Some(ReachByEye {
        rig: StereoRig::reachy(looking_at(left, right, table)),
        noise: r.pixel_noise,
        shoulder: body.joint_origin(shoulder),
        reach,
    })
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

/// The robot's body and arm, from the URDF the scenario names (relative to the scenario file).
fn load_arm(r: &super::Robot, scenario_path: &Path, p: &mut Problems) -> Option<(Body, Arm)> {
    let path = scenario_path
        .parent()
        .unwrap_or(Path::new(""))
        .join(&r.body);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) => {
            p.push((
                vec![Field("robot"), Field("body")],
                format!("cannot read the robot description {}: {e}", path.display()),
            ));
            return None;
        }
    };
    let body = match Body::from_urdf(&text) {
        Ok(body) => body,
        Err(e) => {
            p.push((
                vec![Field("robot"), Field("body")],
                format!("{}: {e}", path.display()),
            ));
            return None;
        }
    };
    match Arm::new(&body, &r.arm_tip, &r.gripper) {
        Ok(arm) => Some((body, arm)),
        Err(e) => {
            let field = if matches!(e, BodyError::NoLink(_)) {
                "arm_tip"
            } else {
                "gripper"
            };
            p.push((
                vec![Field("robot"), Field(field)],
                format!("{}: {e}", path.display()),
            ));
            None
        }
    }
}

/// Validates `s` (read from `scenario_path`), returning every problem with the path of the
/// offending value.
pub(super) fn compile(s: &Scenario, scenario_path: &Path) -> Result<Setup, Problems> {
    let mut p = Problems::new();
    check(
        &mut p,
        !s.name.trim().is_empty(),
        vec![Field("name")],
        || "the scenario needs a name".into(),
    );
    check(
        &mut p,
        (1..=1_000_000).contains(&s.reps),
        vec![Field("reps")],
        || format!("reps must be between 1 and 1000000, not {}", s.reps),
    );
    check(&mut p, s.iterations >= 1, vec![Field("iterations")], || {
        format!("iterations must be at least 1, not {}", s.iterations)
    });
    check(
        &mut p,
        s.iterations <= 10_000_000,
        vec![Field("iterations")],
        || "iterations must be at most 10000000".into(),
    );
    check(
        &mut p,
        s.window >= 1 && s.window <= s.iterations.max(1),
        vec![Field("window")],
        || {
            format!(
                "window must be between 1 and iterations ({}), not {}",
                s.iterations, s.window
            )
        },
    );

    check(&mut p, !s.needs.is_empty(), vec![Field("needs")], || {
        "at least one need is required".into()
    });
    check(&mut p, s.needs.len() <= 26, vec![Field("needs")], || {
        format!("at most 26 needs, not {}", s.needs.len())
    });
    for (i, name) in duplicates(s.needs.iter().map(String::as_str)) {
        p.push((
            vec![Field("needs"), Index(i)],
            format!("need \"{name}\" is listed twice"),
        ));
    }
    check(
        &mut p,
        !s.proto_words.is_empty(),
        vec![Field("proto_words")],
        || "the vocabulary is empty: give at least one proto-word".into(),
    );
    for (i, word) in duplicates(s.proto_words.iter().map(String::as_str)) {
        p.push((
            vec![Field("proto_words"), Index(i)],
            format!("proto-word \"{word}\" is listed twice"),
        ));
    }
    for (i, word) in s.proto_words.iter().enumerate() {
        check(
            &mut p,
            !word.is_empty() && !word.contains(char::is_whitespace),
            vec![Field("proto_words"), Index(i)],
            || format!("proto-word \"{word}\" must be one word without spaces"),
        );
    }

    check(
        &mut p,
        !s.objects.is_empty(),
        vec![Field("objects")],
        || "at least one object is required".into(),
    );
    check(
        &mut p,
        s.objects.len() <= 255,
        vec![Field("objects")],
        || "at most 255 objects".into(),
    );
    check(
        &mut p,
        s.needs.len() + s.objects.len() < 64,
        vec![Field("objects")],
        || "needs and objects together must be fewer than 64 (a context is a 64-bit set)".into(),
    );
    for (i, name) in duplicates(s.objects.iter().map(|o| o.name.as_str())) {
        p.push((
            vec![Field("objects"), Index(i), Field("name")],
            format!("object \"{name}\" is listed twice"),
        ));
    }
    let features = s.objects.first().map_or(0, |o| o.features.len());
    for (i, o) in s.objects.iter().enumerate() {
        let at = |f| vec![Field("objects"), Index(i), Field(f)];
        check(&mut p, s.needs.contains(&o.affords), at("affords"), || {
            format!(
                "object \"{}\" affords \"{}\", which is not a need (needs: {})",
                o.name,
                o.affords,
                s.needs.join(", ")
            )
        });
        check(
            &mut p,
            !o.name.is_empty() && !o.name.contains(char::is_whitespace),
            at("name"),
            || format!("object name \"{}\" must be one word without spaces", o.name),
        );
        check(&mut p, !s.proto_words.contains(&o.name), at("name"), || {
            format!("object name \"{}\" is also a proto-word", o.name)
        });
        check(
            &mut p,
            Gesture::ALL.iter().all(|g| g.verb() != o.name),
            at("name"),
            || format!("object name \"{}\" is also a verb", o.name),
        );
        check(
            &mut p,
            !o.features.is_empty() && o.features.len() == features,
            at("features"),
            || {
                format!(
                    "object \"{}\" has {} features; every object needs the same number (at least 1)",
                    o.name,
                    o.features.len()
                )
            },
        );
        check(
            &mut p,
            o.features.iter().all(|f| f.is_finite()),
            at("features"),
            || "features must be finite".into(),
        );
        let (x, y, z) = o.position;
        check(
            &mut p,
            [x, y, z].iter().all(|v| v.is_finite()),
            at("position"),
            || "position must be finite".into(),
        );
    }
    for (i, need) in s.needs.iter().enumerate() {
        check(
            &mut p,
            s.objects.iter().any(|o| &o.affords == need),
            vec![Field("needs"), Index(i)],
            || format!("no object affords need \"{need}\": it could never be satisfied"),
        );
    }
    for (i, word) in s.proto_words.iter().enumerate() {
        check(
            &mut p,
            Gesture::ALL.iter().all(|g| g.verb() != word),
            vec![Field("proto_words"), Index(i)],
            || format!("proto-word \"{word}\" is also a verb"),
        );
    }

    let pop = &s.population;
    check(
        &mut p,
        pop.robots >= 1,
        vec![Field("population"), Field("robots")],
        || "at least one robot".into(),
    );
    check(
        &mut p,
        pop.caregivers >= 1 && pop.caregivers <= pop.robots.max(1),
        vec![Field("population"), Field("caregivers")],
        || format!("caregivers must be between 1 and robots ({})", pop.robots),
    );
    check(
        &mut p,
        pop.pairing != Pairing::Reshuffle { every: 0 },
        vec![Field("population"), Field("pairing")],
        || "a reshuffle needs every >= 1".into(),
    );

    let r = &s.robot;
    let at = |f| vec![Field("robot"), Field(f)];
    let arm = load_arm(r, scenario_path, &mut p);
    let eyes = arm
        .as_ref()
        .and_then(|(body, arm)| eyes(r, body, arm, &s.objects, &mut p));
    let expressions = arm.as_ref().and_then(|(body, _)| {
        let limits = |name: &str| {
            let joint = &body.joints[body.joint(name).ok()?];
            Some((joint.lower, joint.upper))
        };
        match (limits(&r.antennas.0), limits(&r.antennas.1)) {
            (Some(left), Some(right)) => {
                Some(Feeling::ALL.map(|f| antennas(f, [left, right], r.trajectory_steps as usize)))
            }
            _ => {
                p.push((
                    at("antennas"),
                    format!(
                        "the body has no joint \"{}\" or \"{}\"",
                        r.antennas.0, r.antennas.1
                    ),
                ));
                None
            }
        }
    });
    check(
        &mut p,
        r.pixel_noise >= 0.0 && r.pixel_noise.is_finite(),
        at("pixel_noise"),
        || format!("pixel_noise is a standard deviation, not {}", r.pixel_noise),
    );
    check(
        &mut p,
        r.trajectory_steps >= 2,
        at("trajectory_steps"),
        || "trajectory_steps must be at least 2".into(),
    );
    let d = &r.dynamics;
    for (f, v) in [
        ("dt", d.dt),
        ("stiffness", d.stiffness),
        ("damping", d.damping),
        ("object_half_size", d.object_half_size),
        ("object_mass", d.object_mass),
        ("grasp_radius", d.grasp_radius),
        ("spacing", d.spacing),
    ] {
        check(
            &mut p,
            v > 0.0 && v.is_finite(),
            vec![Field("robot"), Field("dynamics"), Field(f)],
            || format!("{f} must be positive, not {v}"),
        );
    }
    check(
        &mut p,
        d.gripper.0 != d.gripper.1 && d.gripper.0.is_finite() && d.gripper.1.is_finite(),
        vec![Field("robot"), Field("dynamics"), Field("gripper")],
        || "gripper is (open, closed), two different angles".into(),
    );
    for (f, v) in [
        ("steps_per_sample", d.steps_per_sample),
        ("solver_iterations", d.solver_iterations),
        ("approach_steps", d.approach_steps),
    ] {
        check(
            &mut p,
            v >= 1,
            vec![Field("robot"), Field("dynamics"), Field(f)],
            || format!("{f} must be at least 1"),
        );
    }
    check(&mut p, r.h >= 1.0 && r.h.is_finite(), at("h"), || {
        format!("h must be at least 1, not {}", r.h)
    });
    check(
        &mut p,
        (0.0..=1.0).contains(&r.epsilon),
        at("epsilon"),
        || format!("epsilon is a probability, not {}", r.epsilon),
    );
    check(
        &mut p,
        r.initial_q.0 <= r.initial_q.1 && r.initial_q.0.is_finite() && r.initial_q.1.is_finite(),
        at("initial_q"),
        || "initial_q is (min, max) with min <= max".into(),
    );
    for (f, v) in [
        ("affordance_rate", r.affordance_rate),
        ("naming_rate", r.naming_rate),
    ] {
        check(&mut p, v > 0.0 && v.is_finite(), at(f), || {
            format!("{f} must be positive, not {v}")
        });
    }
    for (f, v) in [
        ("new_word_q", r.new_word_q),
        ("reward_success", r.reward_success),
        ("reward_failure", r.reward_failure),
    ] {
        check(&mut p, v.is_finite(), at(f), || {
            format!("{f} must be finite")
        });
    }
    let c = &s.caregiver;
    let at = |f| vec![Field("caregiver"), Field(f)];
    check(&mut p, c.h >= 1.0 && c.h.is_finite(), at("h"), || {
        format!("h must be at least 1, not {}", c.h)
    });
    check(
        &mut p,
        c.gesture_prior.is_finite(),
        at("gesture_prior"),
        || "gesture_prior must be finite".into(),
    );
    check(
        &mut p,
        c.label.contains("{verb}") && c.label.contains("{object}"),
        at("label"),
        || format!("label \"{}\" must contain {{verb}} and {{object}}", c.label),
    );

    check(
        &mut p,
        !s.conditions.is_empty(),
        vec![Field("conditions")],
        || "at least one condition is required".into(),
    );
    for (i, name) in duplicates(s.conditions.iter().map(|c| c.name.as_str())) {
        p.push((
            vec![Field("conditions"), Index(i), Field("name")],
            format!("condition \"{name}\" is listed twice"),
        ));
    }
    let mut conditions = Vec::new();
    for (i, cond) in s.conditions.iter().enumerate() {
        let at = |f| vec![Field("conditions"), Index(i), Field(f)];
        check(&mut p, !cond.name.is_empty(), at("name"), || {
            "a condition needs a name".into()
        });
        let mut gestures = cond.gestures.clone();
        gestures.sort();
        gestures.dedup();
        check(
            &mut p,
            gestures.len() == cond.gestures.len(),
            at("gestures"),
            || "a gesture is listed twice".into(),
        );
        let mut present = cond.initially_present;
        let mut last = 0;
        let mut changes = Vec::new();
        for (k, change) in cond.presence.iter().enumerate() {
            let (at_iter, now) = match *change {
                Presence::Leave { at } => (at, false),
                Presence::Return { at } => (at, true),
            };
            let here = vec![Field("conditions"), Index(i), Field("presence"), Index(k)];
            if now == present {
                p.push((
                    here,
                    format!(
                        "the caregiver is already {} before iteration {at_iter}",
                        if now { "present" } else { "absent" }
                    ),
                ));
            } else if at_iter <= last || i64::from(at_iter) > s.iterations || at_iter < 1 {
                p.push((
                    here,
                    format!(
                        "iteration {at_iter} must be after {last} and within 1..={}",
                        s.iterations
                    ),
                ));
            }
            present = now;
            last = at_iter;
            changes.push(PresenceChange {
                at: at_iter,
                present: now,
            });
        }
        conditions.push(ConditionSetup {
            name: cond.name.clone(),
            key: name_key(&cond.name),
            gestures: cond.gestures.clone(),
            presence: PresenceSchedule {
                initially_present: cond.initially_present,
                changes,
            },
        });
    }
    verbs::validate(s, &mut p);
    if !p.is_empty() {
        return Err(p);
    }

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
            reachable: arm
                .as_ref()
                .is_some_and(|(body, arm)| Ik::default().solve(body, &arm.chain, at, &[]).is_ok()),
            seen: eyes.is_none_or(|eyes| eyes.rig.project(at).is_some()),
            taken_to,
        })
        .collect();
    // Every gesture to every place is planned once, here.
    let gestures: Vec<Option<Trajectory>> = Gesture::ALL
        .iter()
        .flat_map(|&g| places.iter().map(move |p| (g, p)))
        .map(|(g, p)| {
            let (body, arm) = arm.as_ref()?;
            plan(
                body,
                arm,
                g,
                p.position.as_dvec3(),
                &scene,
                r.trajectory_steps as usize,
            )
            .ok()
        })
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
    let targets = gestures
        .iter()
        .map(|t| {
            t.as_ref()
                .map(|t| t.angles.iter().flatten().map(|&a| a as f32).collect())
        })
        .collect();

    Ok(Setup {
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
        gestures,
        targets,
        limb: arm.map(Arc::new),
        eyes,
        expressions,
        verb_model: s.verb_model.clone(),
        commands,
        caregiver: CaregiverParams {
            h: c.h,
            gesture_prior: c.gesture_prior,
            understands_names: c.understands_names,
            names_objects: c.names_objects,
            phrases,
        },
        conditions,
    })
}
