//! Mixed populations: robot groups with their own parameters and gestures, caregiver groups
//! with their own habits, load and presence, and what each group learns.

use bevy_ecs::world::World;
use motorlex::experiment::{self, WorldResults};
use motorlex::report::{Summary, summarize};
use motorlex::robot::Arm;
use motorlex::scenario::{self, Setup};
use motorlex::systems::schedule;
use motorlex::world::{CaredBy, CaregiverId, Repertoire, RobotId, new_world, spawn_rep};
use std::path::Path;
use std::sync::Arc;

mod common;

/// `file` from `scenarios/` with each `(from, to)` replaced (each `from` once), `reps`
/// repetitions.
fn variant(file: &str, edits: &[(&str, &str)], reps: u32) -> Arc<Setup> {
    let src = common::edited(file, edits);
    let path = format!("scenarios/{file}");
    let mut setup =
        scenario::parse(Path::new(&path), &src).unwrap_or_else(|e| panic!("valid scenario: {e}"));
    setup.reps = reps;
    Arc::new(setup)
}

/// The control scenario's population line replaced by `population`.
fn control(population: &str, reps: u32) -> Arc<Setup> {
    variant(
        "paper_control.ron",
        &[(
            "population: Population(robots: 1, caregivers: 1),",
            population,
        )],
        reps,
    )
}

fn run(setup: &Arc<Setup>, threads: usize) -> Vec<WorldResults> {
    experiment::run(setup, setup.reps, threads, &|_| ()).unwrap()
}

/// `summary.json` without the groups' own measures.
fn without_groups(mut summary: Summary) -> Summary {
    for c in &mut summary.conditions {
        assert!(
            !c.groups.is_empty(),
            "a population with groups measures them"
        );
        c.groups.clear();
        c.group_tests.clear();
    }
    summary
}

#[test]
fn groups_that_change_nothing_give_the_results_of_no_groups() {
    // A busy caregiver, re-dealing and caregivers of several robots: every path that groups
    // touch. Two robot groups without fields of their own, and either no caregiver groups
    // (one group of every caregiver) or two that deal as the blocks without groups do.
    let plain = "population: Population(robots: 6, caregivers: 2, capacity: 1, pairing: Reshuffle(every: 7)),";
    let reference = control(plain, 3);
    let expected = run(&reference, 1);
    let grouped = control(
        "population: Population(robots: 6, caregivers: 2, capacity: 1, pairing: Reshuffle(every: 7),
            robot_groups: [RobotGroup(name: \"a\", count: 2), RobotGroup(name: \"b\", count: 4)]),",
        3,
    );
    let results = run(&grouped, 1);
    assert_eq!(results, expected);
    assert_eq!(
        without_groups(summarize(&grouped, 3, &results).summary),
        summarize(&reference, 3, &expected).summary
    );

    let fixed = control("population: Population(robots: 6, caregivers: 2),", 3);
    let blocks = control(
        "population: Population(robots: 6, caregivers: 2,
            robot_groups: [RobotGroup(name: \"a\", count: 3), RobotGroup(name: \"b\", count: 3)],
            caregiver_groups: [
                CaregiverGroup(name: \"first\", count: 1, attends: [\"a\"]),
                CaregiverGroup(name: \"second\", count: 1, attends: [\"b\"]),
            ]),",
        3,
    );
    assert_eq!(run(&blocks, 1), run(&fixed, 1));
}

#[test]
fn a_groups_parameter_reaches_its_robots_only() {
    // Two robots, each with its own caregiver and table: robot 1 explores at random.
    let plain = control(
        "population: Population(robots: 2, caregivers: 2, table: PerRobot),",
        4,
    );
    let mixed = control(
        "population: Population(robots: 2, caregivers: 2, table: PerRobot,
            robot_groups: [
                RobotGroup(name: \"greedy\", count: 1),
                RobotGroup(name: \"random\", count: 1, epsilon: Some(1.0)),
            ]),",
        4,
    );
    let (plain, mixed) = (run(&plain, 1), run(&mixed, 1));
    let robot = |results: &[WorldResults], index: u32| -> Vec<_> {
        (results[0].robots.iter())
            .filter(|r| r.id.index == index)
            .map(|r| r.steps.clone())
            .collect()
    };
    assert_eq!(
        robot(&mixed, 0),
        robot(&plain, 0),
        "the greedy robot is as before"
    );
    assert_ne!(robot(&mixed, 1), robot(&plain, 1), "the random one is not");
}

#[test]
fn a_speaker_beside_a_gesturer_learns_no_verb() {
    let setup = variant("mixed_speaker_gesturer.ron", &[], 6);
    // Only the gesturer has gesture arms.
    let mut world = new_world(setup.clone(), 0);
    spawn_rep(&mut world, 0);
    let mut gestures: Vec<(u32, usize)> = world
        .query::<(&RobotId, &Repertoire)>()
        .iter(&world)
        .map(|(id, r)| {
            let made = r.0.iter().filter(|a| matches!(a, Arm::Gesture(_))).count();
            (id.index, made)
        })
        .collect();
    gestures.sort();
    assert_eq!(gestures, [(0, 4), (1, 0), (2, 0), (3, 0)]);

    let results = run(&setup, 2);
    let summary = summarize(&setup, setup.reps, &results).summary;
    let groups = &summary.conditions[0].groups;
    let names: Vec<(&str, u32, &str)> = groups
        .iter()
        .map(|g| (g.name.as_str(), g.robots, g.caregiver_group.as_str()))
        .collect();
    assert_eq!(
        names,
        [
            ("gesturer", 1, "mixed"),
            ("beside_gesturer", 1, "mixed"),
            ("beside_speaker", 2, "speakers")
        ]
    );
    assert!(
        groups[0].vocabulary.verbs.mean > 0.5,
        "{:?}",
        groups[0].vocabulary
    );
    for speaker in &groups[1..] {
        assert!(speaker.vocabulary.verbs.per_robot.iter().all(|&v| v == 0));
        assert!(speaker.vocabulary.nouns.mean > 0.0);
        assert_eq!(
            speaker.vocabulary.nouns.per_robot.len(),
            6 * speaker.robots as usize
        );
    }
    // Three pairs of groups, four measures each (three vocabularies and convergence), on
    // the six repetitions.
    let tests = &summary.conditions[0].group_tests;
    assert_eq!(tests.len(), 12);
    let converges = (tests.iter())
        .filter(|t| t.metric == "convergence.first_phase")
        .map(|t| (t.mean_a, t.mean_b));
    assert!(
        converges.clone().count() == 3 && converges.clone().all(|(a, b)| a > 1.0 && b > 1.0),
        "{tests:?}"
    );
    assert!(tests.iter().all(|t| t.n == 6 && t.test == "paired_t"));
    let verbs = (tests.iter())
        .find(|t| t.metric == "vocabulary.verbs" && t.b == "beside_gesturer")
        .unwrap();
    assert_eq!((verbs.a.as_str(), verbs.mean_b), ("gesturer", 0.0));
    assert!(verbs.p < 0.05 && verbs.cohen_dz.unwrap() > 0.0, "{verbs:?}");
}

#[test]
fn a_mixed_world_is_the_same_on_one_thread_or_two() {
    let setup = variant("mixed_speaker_gesturer.ron", &[], 4);
    assert_eq!(run(&setup, 1), run(&setup, 2));
}

#[test]
fn caregiver_groups_keep_their_own_load_and_presence() {
    let setup = control(
        "population: Population(robots: 6, caregivers: 2,
            robot_groups: [RobotGroup(name: \"crowded\", count: 3), RobotGroup(name: \"served\", count: 3)],
            caregiver_groups: [
                CaregiverGroup(name: \"busy\", count: 1, attends: [\"crowded\"], capacity: Some(1)),
                CaregiverGroup(name: \"leaving\", count: 1, attends: [\"served\"], presence: Some([Leave(at: 71)])),
            ]),",
        2,
    );
    let results = run(&setup, 1);
    let robots = &results[0].robots;
    assert!(robots.iter().all(|r| r.steps.len() == 300));
    let waits = |index: std::ops::Range<u32>| {
        (robots.iter())
            .filter(|r| index.contains(&r.id.index))
            .map(|r| r.waits)
            .min()
            .unwrap()
    };
    assert!(waits(0..3) > 100, "one answer a step for three robots");
    assert_eq!(waits(3..6), 0);
    let summary = summarize(&setup, 2, &results).summary;
    let phases = |g: usize| -> Vec<(u32, u32)> {
        (summary.conditions[0].groups[g].convergence.iter())
            .map(|p| (p.phase_start, p.phase_end))
            .collect()
    };
    assert_eq!(phases(0), [(1, 300)]);
    assert_eq!(phases(1), [(1, 70), (71, 300)]);
}

#[test]
fn re_dealing_stays_within_each_caregiver_group() {
    let setup = control(
        "population: Population(robots: 8, caregivers: 4, pairing: Reshuffle(every: 5),
            robot_groups: [RobotGroup(name: \"a\", count: 2), RobotGroup(name: \"b\", count: 6)],
            caregiver_groups: [
                CaregiverGroup(name: \"few\", count: 1, attends: [\"a\"]),
                CaregiverGroup(name: \"many\", count: 3, attends: [\"b\"]),
            ]),",
        1,
    );
    let mut world = new_world(setup, 0);
    spawn_rep(&mut world, 0);
    let pairs = |world: &mut World| {
        let carers: std::collections::BTreeMap<_, u32> = world
            .query::<(bevy_ecs::entity::Entity, &CaregiverId)>()
            .iter(world)
            .map(|(e, id)| (e, id.index))
            .collect();
        let mut pairs: Vec<(u32, u32)> = world
            .query::<(&RobotId, &CaredBy)>()
            .iter(world)
            .map(|(id, c)| (id.index, carers[&c.0]))
            .collect();
        pairs.sort();
        pairs
    };
    let first = pairs(&mut world);
    assert_eq!(
        first,
        [
            (0, 0),
            (1, 0),
            (2, 1),
            (3, 1),
            (4, 2),
            (5, 2),
            (6, 3),
            (7, 3)
        ]
    );
    let mut tick = schedule();
    let mut changed = false;
    for _ in 0..20 {
        tick.run(&mut world);
        let now = pairs(&mut world);
        assert!(now[..2].iter().all(|&(_, c)| c == 0), "{now:?}");
        assert!(
            now[2..].iter().all(|&(_, c)| (1..4).contains(&c)),
            "{now:?}"
        );
        for c in 1..4 {
            assert_eq!(now.iter().filter(|p| p.1 == c).count(), 2, "{now:?}");
        }
        changed |= now != first;
    }
    assert!(changed, "four re-dealings kept the first blocks");
}

#[test]
fn a_caregiver_group_deals_its_robot_groups_in_the_order_it_lists_them() {
    let setup = control(
        "population: Population(robots: 4, caregivers: 2,
            robot_groups: [RobotGroup(name: \"a\", count: 1), RobotGroup(name: \"b\", count: 3)],
            caregiver_groups: [CaregiverGroup(name: \"both\", count: 2, attends: [\"b\", \"a\"])]),",
        1,
    );
    // Robots 1, 2, 3 (group b) then robot 0 (group a), in two even blocks.
    let dealt: Vec<u32> = (0..4).map(|r| setup.caregiver_for(r)).collect();
    assert_eq!(dealt, [1, 0, 0, 1]);
}

#[test]
fn the_groups_are_in_the_summary_the_report_and_the_text() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("mixed");
    let run = common::motorlex(&[
        "run",
        "scenarios/mixed_speaker_gesturer.ron",
        "--reps",
        "3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", common::text(&run.stderr));
    let text = common::text(&run.stdout);
    assert!(
        text.contains(
            "group beside_gesturer (1 a rep, body reachy_arm, attended by mixed; words only)"
        ),
        "{text}"
    );
    assert!(
        text.contains("vocabulary.verbs: gesturer vs beside_gesturer, 3 paired repetitions"),
        "{text}"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let condition = &summary["conditions"][0];
    assert_eq!(condition["groups"].as_array().unwrap().len(), 3);
    assert_eq!(condition["groups"][2]["name"], "beside_speaker");
    assert_eq!(condition["group_tests"].as_array().unwrap().len(), 12);
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(page.contains("<h2>Groups</h2>") && page.contains("<th>Cohen's d_z</th>"));
    assert!(page.contains("beside_gesturer"));
}

#[test]
fn caregiver_groups_listed_in_another_order_than_their_robots_check_and_run() {
    // The two speakers' caregiver first: robot 0 (the gesturer) is attended by caregiver 1.
    let src = std::fs::read_to_string("scenarios/mixed_speaker_gesturer.ron").unwrap();
    let mixed = r#"            CaregiverGroup(name: "mixed", count: 1, attends: ["gesturer", "beside_gesturer"]),
"#;
    let speakers = r#"            CaregiverGroup(name: "speakers", count: 1, attends: ["beside_speaker"]),
"#;
    assert!(src.contains(mixed) && src.contains(speakers));
    let swapped = src
        .replace(mixed, "MIXED")
        .replace(speakers, mixed)
        .replace("MIXED", speakers);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("swapped.ron");
    std::fs::write(&file, swapped).unwrap();
    let file = file.to_str().unwrap();
    let check = common::motorlex(&["check", file]);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        common::text(&check.stderr)
    );
    let out = dir.path().join("out");
    common::run_into(file, &["--reps", "2"], &out);
    let setup = scenario::parse(Path::new(file), &std::fs::read_to_string(file).unwrap()).unwrap();
    let dealt: Vec<u32> = (0..4).map(|r| setup.caregiver_for(r)).collect();
    assert_eq!(dealt, [1, 1, 0, 0]);
}

#[test]
fn a_sweep_changes_the_groups_that_do_not_set_the_swept_field() {
    let src = std::fs::read_to_string("scenarios/mixed_speaker_gesturer.ron").unwrap();
    let edits = [
        (
            r#"RobotGroup(name: "gesturer", count: 1),"#,
            r#"RobotGroup(name: "gesturer", count: 1, epsilon: Some(0.0)),"#,
        ),
        (
            "    conditions: [",
            "    sweep: [Axis(field: \"robot.epsilon\", values: [0.0, 0.5])],\n    conditions: [",
        ),
    ];
    let swept = edits.iter().fold(src, |s, (from, to)| {
        assert_eq!(s.matches(from).count(), 1, "{from}");
        s.replace(from, to)
    });
    let points = scenario::plan(Path::new("scenarios/mixed_speaker_gesturer.ron"), &swept).unwrap();
    assert_eq!(points.len(), 2);
    let epsilons =
        |p: &scenario::Point| -> Vec<f32> { (0..4).map(|r| p.setup.robot_of(r).epsilon).collect() };
    assert_eq!(epsilons(&points[0]), [0.0, 0.0, 0.0, 0.0]);
    assert_eq!(
        epsilons(&points[1]),
        [0.0, 0.5, 0.5, 0.5],
        "the gesturer keeps its own"
    );
}

#[test]
fn check_lists_the_groups_and_their_own_fields() {
    let src = std::fs::read_to_string("scenarios/mixed_speaker_gesturer.ron").unwrap();
    let from = r#"RobotGroup(name: "gesturer", count: 1)"#;
    assert_eq!(src.matches(from).count(), 1);
    let own = src.replace(
        from,
        r#"RobotGroup(name: "gesturer", count: 1, epsilon: Some(0.1))"#,
    );
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("own.ron");
    std::fs::write(&file, own).unwrap();
    let check = common::motorlex(&["check", file.to_str().unwrap()]);
    let text = common::text(&check.stdout);
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        common::text(&check.stderr)
    );
    assert!(text.contains("robot group gesturer: 1 robot(s), robots 0..0, the condition's gestures, attended by mixed; own epsilon 0.1"), "{text}");
    assert!(text.contains("robot group beside_speaker: 2 robot(s), robots 2..3, gestures [], attended by speakers\n"), "{text}");
    assert!(
        text.contains(
            "caregiver group speakers: 1 caregiver(s), capacity unlimited, memory Shared\n"
        ),
        "{text}"
    );
}
