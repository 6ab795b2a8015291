//! The robot: its body (a URDF), its eyes and antennas, its arm's dynamics and its learning
//! parameters.

use super::{Problems, check};
use crate::expression::{Feeling, antennas};
use crate::kinematics::{Body, BodyError};
use crate::motion::Limb;
use crate::scenario::locate::PathStep::{self, Field, Index};
use crate::scenario::{Object, Robot, Scenario, bodies};
use crate::stereo::{ReachByEye, StereoRig, looking_at};
use glam::{DVec3, Vec3};
use std::path::Path;

/// What a robot body gives the world, each `None` where the body lacks it (and a problem
/// says so).
pub(super) struct Embodiment {
    /// The body as the scenario names it.
    pub name: String,
    /// The body and its arm.
    pub arm: Option<(Body, Limb)>,
    /// The cameras and the arm's reach.
    pub eyes: Option<ReachByEye>,
    /// The antennas' trajectory for each feeling.
    pub expressions: Option<[Vec<[f64; 2]>; 2]>,
}

/// The fields that make a robot's body: its URDF, arm tip, gripper, cameras and antennas.
type BodyKey<'a> = (
    &'a str,
    &'a str,
    &'a str,
    &'a (String, String),
    &'a (String, String),
);

/// The fields of `r` that make its body.
fn body_key(r: &Robot) -> BodyKey<'_> {
    (&r.body, &r.arm_tip, &r.gripper, &r.cameras, &r.antennas)
}

/// Every robot's body, loaded: the distinct bodies, the scenario's `robot` first, and which
/// of them each robot group has.
pub(super) struct Bodies {
    /// Each distinct body, loaded.
    pub loaded: Vec<Embodiment>,
    /// The index in `loaded` of each robot group's body, in group order.
    pub of_group: Vec<usize>,
}

/// Checks `robot`, and loads every robot's body: a bundled one by name, or the file it names
/// (relative to `scenario_path`). Groups whose five body fields are the same share one body.
pub(super) fn validate(s: &Scenario, scenario_path: &Path, p: &mut Problems) -> Bodies {
    let r = &s.robot;
    let at = |f| vec![Field("robot"), Field(f)];
    let mut loaded = vec![embody(r, &s.objects, scenario_path, &at, p)];
    let mut keys = vec![body_key(r)];
    let mut of_group = Vec::new();
    let robots: Vec<Robot> = (s.population.robot_groups.iter())
        .map(|g| g.robot(r))
        .collect();
    for (i, (g, robot)) in s.population.robot_groups.iter().zip(&robots).enumerate() {
        if let Some(found) = keys.iter().position(|k| *k == body_key(robot)) {
            of_group.push(found);
            continue;
        }
        let group = |f| {
            let at = vec![Field("population"), Field("robot_groups"), Index(i)];
            [at, vec![Field(f)]].concat()
        };
        let before = p.len();
        loaded.push(embody(robot, &s.objects, scenario_path, &group, p));
        // A field the group does not set is the scenario's: said, and located at the group.
        let sets: Vec<&str> = g.fields_set().into_iter().map(|(f, _)| f).collect();
        for (path, message) in &mut p[before..] {
            if let Some(&PathStep::Field(f)) = path.last()
                && !sets.contains(&f)
            {
                path.pop();
                if sets.contains(&"body") {
                    path.push(Field("body"));
                }
                message.push_str(&format!(" (robot.{f}, which the group does not set)"));
            }
        }
        keys.push(body_key(robot));
        of_group.push(loaded.len() - 1);
    }
    check(
        p,
        r.pixel_noise >= 0.0 && r.pixel_noise.is_finite(),
        at("pixel_noise"),
        || format!("pixel_noise is a standard deviation, not {}", r.pixel_noise),
    );
    check(p, r.trajectory_steps >= 2, at("trajectory_steps"), || {
        "trajectory_steps must be at least 2".into()
    });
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
            p,
            v > 0.0 && v.is_finite(),
            vec![Field("robot"), Field("dynamics"), Field(f)],
            || format!("{f} must be positive, not {v}"),
        );
    }
    check(
        p,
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
            p,
            v >= 1,
            vec![Field("robot"), Field("dynamics"), Field(f)],
            || format!("{f} must be at least 1"),
        );
    }
    for (field, problem) in learning(r, s.proto_words.len()) {
        p.push((at(field), problem));
    }
    Bodies { loaded, of_group }
}

/// Loads the body `r` describes, with its eyes and antennas; a problem is located at the
/// field `at` gives.
fn embody(
    r: &Robot,
    objects: &[Object],
    scenario_path: &Path,
    at: &dyn Fn(&'static str) -> Vec<PathStep<'static>>,
    p: &mut Problems,
) -> Embodiment {
    let arm = load_arm(r, scenario_path, at, p);
    let eyes = arm
        .as_ref()
        .and_then(|(body, arm)| eyes(r, body, arm, objects, at, p));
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
    Embodiment {
        name: r.body.clone(),
        arm,
        eyes,
        expressions,
    }
}

/// The problems of `r`'s learning parameters, each with its field (a robot born with some of
/// `proto_words` proto-words).
pub(super) fn learning(r: &Robot, proto_words: usize) -> Vec<(&'static str, String)> {
    let mut problems = Vec::new();
    let mut check = |ok: bool, field, problem: &dyn Fn() -> String| {
        if !ok {
            problems.push((field, problem()));
        }
    };
    check(r.babbles as usize <= proto_words, "babbles", &|| {
        format!(
            "babbles draws each robot's proto-words from the {proto_words} in proto_words, not {}",
            r.babbles
        )
    });
    check(r.h >= 1.0 && r.h.is_finite(), "h", &|| {
        format!("h must be at least 1, not {}", r.h)
    });
    check((0.0..=1.0).contains(&r.epsilon), "epsilon", &|| {
        format!("epsilon is a probability, not {}", r.epsilon)
    });
    check(
        r.initial_q.0 <= r.initial_q.1 && r.initial_q.0.is_finite() && r.initial_q.1.is_finite(),
        "initial_q",
        &|| "initial_q is (min, max) with min <= max".into(),
    );
    for (f, v) in [
        ("affordance_rate", r.affordance_rate),
        ("naming_rate", r.naming_rate),
    ] {
        check(v > 0.0 && v.is_finite(), f, &|| {
            format!("{f} must be positive, not {v}")
        });
    }
    for (f, v) in [
        ("new_word_q", r.new_word_q),
        ("reward_success", r.reward_success),
        ("reward_failure", r.reward_failure),
    ] {
        check(v.is_finite(), f, &|| format!("{f} must be finite"));
    }
    problems
}

/// The robot's eyes: its two camera links at the zero pose, turned toward the middle of its
/// table; the arm's reach is the shoulder-to-tip distance with every joint at zero.
fn eyes(
    r: &Robot,
    body: &Body,
    arm: &Limb,
    objects: &[Object],
    at: &dyn Fn(&'static str) -> Vec<PathStep<'static>>,
    p: &mut Problems,
) -> Option<ReachByEye> {
    let camera = |name: &str| {
        let link = body.link(name)?;
        Some(body.forward(&body.chain_to(link), &[]).translation)
    };
    let (Some(left), Some(right)) = (camera(&r.cameras.0), camera(&r.cameras.1)) else {
        p.push((
            at("cameras"),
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

/// The robot's body and arm: the bundled body `robot.body` names, or else the URDF at that
/// path, relative to the scenario file.
fn load_arm(
    r: &Robot,
    scenario_path: &Path,
    at: &dyn Fn(&'static str) -> Vec<PathStep<'static>>,
    p: &mut Problems,
) -> Option<(Body, Limb)> {
    // What messages call the body: its name, or its file's path.
    let (source, body) = match bodies::bundled(&r.body) {
        Some(urdf) => (
            format!("the bundled body {}", r.body),
            Body::from_urdf(urdf).map_err(|e| format!("the bundled body {}: {e}", r.body)),
        ),
        None => {
            let path = scenario_path
                .parent()
                .unwrap_or(Path::new(""))
                .join(&r.body);
            let body = crate::scenario::read_text(&path)
                .map_err(|e| {
                    format!(
                        "cannot read the robot description {}: {e} (a body is a URDF's \
                         path relative to the scenario file, or {}, a bundled body)",
                        path.display(),
                        bodies::names()
                    )
                })
                .and_then(|text| {
                    Body::from_urdf(&text).map_err(|e| format!("{}: {e}", path.display()))
                });
            (path.display().to_string(), body)
        }
    };
    let body = match body {
        Ok(body) => body,
        Err(message) => {
            p.push((at("body"), message));
            return None;
        }
    };
    match Limb::new(&body, &r.arm_tip, &r.gripper) {
        Ok(arm) => Some((body, arm)),
        Err(e) => {
            let field = if matches!(e, BodyError::NoLink(_)) {
                "arm_tip"
            } else {
                "gripper"
            };
            p.push((at(field), format!("{source}: {e}")));
            None
        }
    }
}
