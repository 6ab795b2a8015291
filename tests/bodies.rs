//! Robot groups with a body and a verb model of their own: what each body reaches, and the
//! verb model each robot learns with.

use motorlex::experiment::{self, WorldResults};
use motorlex::report::summarize;
use motorlex::robot::Act;
use motorlex::scenario::{self, Setup};
use motorlex::systems::{schedule, test_schedule};
use motorlex::world::{WorldState, new_world, snapshot, spawn_rep};
use std::path::Path;
use std::sync::Arc;

mod common;

/// `file` from `scenarios/` (or, with `at`, written into that folder) with two robots, each
/// with its own caregiver and table, in groups `a` and `b`; `b` has the fields `b` (each
/// preceded by a comma) and the file the `edits`.
fn two_groups(file: &str, b: &str, edits: &[(&str, &str)], at: Option<&Path>) -> Arc<Setup> {
    let population = format!(
        "population: Population(robots: 2, caregivers: 2, table: PerRobot,
            robot_groups: [RobotGroup(name: \"a\", count: 1), RobotGroup(name: \"b\", count: 1{b})]),"
    );
    let from = "population: Population(robots: 1, caregivers: 1),";
    let edits: Vec<(&str, &str)> = [(from, population.as_str())]
        .into_iter()
        .chain(edits.iter().copied())
        .collect();
    let src = common::edited(file, &edits);
    let path = at.map_or_else(|| Path::new("scenarios").join(file), |dir| dir.join(file));
    let mut setup = scenario::parse(&path, &src).unwrap_or_else(|e| panic!("valid scenario: {e}"));
    setup.reps = 2;
    Arc::new(setup)
}

fn run(setup: &Arc<Setup>) -> Vec<WorldResults> {
    experiment::run(setup, setup.reps, 1, &|_| ()).unwrap()
}

#[test]
fn the_scenarios_body_given_to_a_group_changes_nothing() {
    let plain = two_groups("paper_motor.ron", "", &[], None);
    let named = two_groups(
        "paper_motor.ron",
        ", body: Some(\"reachy_arm\"), arm_tip: Some(\"right_tip\")",
        &[],
        None,
    );
    // The same URDF by its path: a body of its own, compiled to the same arm.
    let copied = two_groups(
        "paper_motor.ron",
        ", body: Some(\"../assets/reachy_arm.urdf\")",
        &[],
        None,
    );
    assert_eq!((plain.bodies.len(), named.bodies.len()), (1, 1));
    assert_eq!(copied.bodies.len(), 2);
    assert_eq!(copied.body_of(1).name, "../assets/reachy_arm.urdf");
    let expected = run(&plain);
    assert_eq!(run(&named), expected);
    assert_eq!(run(&copied), expected);
}

#[test]
fn a_short_arm_never_reaches_what_lies_beyond_it() {
    let mixed = two_groups(
        "paper_motor.ron",
        ", body: Some(\"reachy_short_arm\")",
        &[],
        None,
    );
    let (long, short) = (mixed.body_of(0), mixed.body_of(1));
    let objects = mixed.objects.len();
    assert!(long.reachable[..objects].iter().all(|&r| r));
    // Cup, milk and apple stand farther from the shoulder than the short arm reaches.
    assert_eq!(
        short.reachable[..objects],
        [false, false, false, true, true, true]
    );
    assert!(short.plan(motorlex::lexicon::Gesture::Take, 0).is_none());

    // Gestures that need reach, at the far objects: [robot][reached].
    let mut far = [[0u32; 2]; 2];
    let mut world = new_world(mixed.clone(), 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    for _ in 0..mixed.iterations {
        tick.run(&mut world);
        for r in &snapshot(&mut world).robots {
            if let Act::Gesture(g, o) = r.intent.act
                && g.needs_reach()
                && o < 3
            {
                far[r.id.index as usize][usize::from(r.attempt.reached)] += 1;
            }
        }
    }
    assert!(
        far[0][1] > 0,
        "the long arm holds, gives or takes them: {far:?}"
    );
    assert!(
        far[1][0] > 0 && far[1][1] == 0,
        "the short arm tries, never reaches: {far:?}"
    );

    // Robot a has its own caregiver and table: it learns as beside a robot of its own body;
    // robot b does not.
    let both_long = run(&two_groups("paper_motor.ron", "", &[], None));
    let with_short = run(&mixed);
    for (l, s) in both_long.iter().zip(&with_short) {
        assert_eq!(l.robots[0], s.robots[0]);
        assert_ne!(l.robots[1].steps, s.robots[1].steps);
    }
}

#[test]
fn a_group_learns_verbs_with_its_own_model_in_its_own_arm() {
    let dir = tempfile::tempdir().unwrap();
    // The bundled arm with its wrist roll fixed: 7 joints move in a gesture, not 8.
    let urdf = std::fs::read_to_string("assets/reachy_arm.urdf").unwrap();
    let stiff = "<joint name=\"r_wrist_roll\" type=\"revolute\">";
    assert!(urdf.contains(stiff));
    let seven = urdf.replace(stiff, "<joint name=\"r_wrist_roll\" type=\"fixed\">");
    std::fs::write(dir.path().join("seven.urdf"), seven).unwrap();
    let setup = two_groups(
        "paper_verbs.ron",
        ", body: Some(\"seven.urdf\"),
            verb_model: Some(VerbModel(hidden: 8, epochs: 3, training: Online))",
        &[
            ("epochs: 2000,", "epochs: 40,"),
            ("iterations: 400,", "iterations: 150,"),
        ],
        Some(dir.path()),
    );
    let steps = setup.robot.trajectory_steps as usize;
    let mut world = new_world(setup.clone(), 0);
    spawn_rep(&mut world, 0);
    let shape = |state: &WorldState, robot: usize| {
        let verbs = state.robots[robot].verbs.as_ref().expect("a verb model");
        let shape = verbs.0.model().shape();
        (shape.hidden, shape.joints, shape.steps)
    };
    let updates = |state: &WorldState, robot: usize| {
        let verbs = &state.robots[robot].verbs.as_ref().expect("a verb model").0;
        (verbs.model().updates(), verbs.labels())
    };
    let state = snapshot(&mut world);
    assert_eq!(shape(&state, 0), (32, 8, steps));
    assert_eq!(shape(&state, 1), (8, 7, steps));

    let mut tick = schedule();
    for _ in 0..setup.iterations {
        tick.run(&mut world);
    }
    let state = snapshot(&mut world);
    let (a, b) = (updates(&state, 0), updates(&state, 1));
    assert!(a.1 > 0 && b.1 > 0, "both heard labels: {a:?} {b:?}");
    // The scenario's model trains at the end; the group's after each label, 3 steps each.
    assert_eq!(a.0, 0);
    assert_eq!(b.0, 3 * b.1);
    // Its demonstrations are trajectories of its own arm.
    let verbs = &state.robots[1].verbs.as_ref().unwrap().0;
    for d in verbs.demonstrations() {
        let target = setup
            .body_of(1)
            .target(d.trajectory)
            .expect("a made gesture");
        assert_eq!(target.len(), steps * 7);
    }

    test_schedule().run(&mut world);
    let state = snapshot(&mut world);
    assert_eq!(
        updates(&state, 0).0,
        40,
        "the scenario's model trained at the end"
    );
    assert_eq!(
        updates(&state, 1).0,
        3 * b.1,
        "the group's did not train again"
    );

    // Each group's verb model is measured on its own, and tested against the other's.
    let results = run(&setup);
    let summary = summarize(&setup, setup.reps, &results).summary;
    let condition = &summary.conditions[0];
    let bodies: Vec<&str> = condition.groups.iter().map(|g| g.body.as_str()).collect();
    assert_eq!(bodies, ["reachy_arm", "seven.urdf"]);
    let errors: Vec<f64> = (condition.groups.iter())
        .map(|g| {
            g.verb_model
                .as_ref()
                .and_then(|v| v.trained_error_m)
                .unwrap()
        })
        .collect();
    let tested = (condition.group_tests.iter())
        .find(|t| t.metric == "verb_model.trained_error_m")
        .expect("a test of the groups' trained error");
    let mean = |group: usize| {
        let of = (results.iter().flat_map(|w| &w.robots))
            .filter(|r| r.id.index as usize == group)
            .filter_map(|r| r.verb_model.as_ref()?.measures.trained_error_m);
        of.clone().sum::<f64>() / of.count() as f64
    };
    assert!((tested.mean_a - mean(0)).abs() < 1e-6 && (tested.mean_b - mean(1)).abs() < 1e-6);
    assert!((errors[0] - mean(0)).abs() < 1e-6, "{errors:?}");
}

#[test]
fn a_group_body_without_the_scenarios_link_names_is_refused_where_the_group_names_it() {
    let dir = tempfile::tempdir().unwrap();
    // The bundled arm with its cameras named otherwise: `robot.cameras` is not in it.
    let urdf = std::fs::read_to_string("assets/reachy_arm.urdf").unwrap();
    let renamed = urdf.replace("\"left_camera\"", "\"l_eye\"");
    assert_ne!(renamed, urdf);
    std::fs::write(dir.path().join("eyes.urdf"), renamed).unwrap();
    let population = "population: Population(robots: 1, caregivers: 1),";
    let groups = "population: Population(robots: 2, caregivers: 2,
        robot_groups: [RobotGroup(name: \"a\", count: 1), RobotGroup(name: \"b\", count: 1, body: Some(\"eyes.urdf\"))]),";
    let src = common::edited("paper_motor.ron", &[(population, groups)]);
    let file = dir.path().join("eyes.ron");
    std::fs::write(&file, &src).unwrap();
    let out = common::motorlex(&["check", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let line = src.lines().position(|l| l.contains("eyes.urdf")).unwrap() + 1;
    let column = src
        .lines()
        .nth(line - 1)
        .unwrap()
        .find("Some(\"eyes")
        .unwrap()
        + 1;
    let message = common::text(&out.stderr);
    assert!(
        message.contains(&format!(
            "eyes.ron:{line}:{column}: the body has no camera link \"left_camera\" or \"right_camera\" (robot.cameras, which the group does not set)"
        )),
        "{message}"
    );
}
