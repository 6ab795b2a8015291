//! Generations of robots taught by the robots of the generation before, from the command
//! line: their measures, their determinism, and what generation 0 keeps of a plain run.

mod common;

use common::{edited, motorlex, run_into, text};
use serde_json::Value;
use std::path::Path;

fn summary(out: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap()
}

/// Writes into `dir` the bundled scenario `bundled` with every (from, to) of `edits` made,
/// each of which must occur once, and returns its path.
fn variant(dir: &Path, bundled: &str, edits: &[(&str, &str)]) -> String {
    let file = Path::new(bundled).file_name().unwrap().to_str().unwrap();
    let path = dir.join(file);
    std::fs::write(&path, edited(file, edits)).unwrap();
    path.to_str().unwrap().to_owned()
}

/// Condition `name` of the point of generation `g`.
fn condition<'a>(summary: &'a Value, g: u64, name: &str) -> &'a Value {
    let point = (summary["points"].as_array().unwrap().iter())
        .find(|p| p["parameters"]["generation"].as_f64() == Some(g as f64))
        .unwrap_or_else(|| panic!("no point of generation {g}"));
    (point["conditions"].as_array().unwrap().iter())
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no condition {name}"))
}

#[test]
fn verbs_never_heard_by_the_founders_never_reach_their_descendants() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("verbs");
    run_into("scenarios/generations_verbs.ron", &["--reps", "3"], &out);
    let summary = summary(&out);
    assert_eq!(summary["points"].as_array().unwrap().len(), 5);
    for g in 0..5 {
        let speaking = condition(&summary, g, "speaking_founders");
        assert_eq!(
            speaking["vocabulary"]["verbs"]["mean"], 0.0,
            "generation {g}"
        );
        assert_eq!(speaking["lineage"]["generation"], g);
        assert!(speaking["lineage"]["teacher_verbs"].is_null());
    }
    let motor = |g| condition(&summary, g, "motor_founders");
    assert!(motor(0)["vocabulary"]["verbs"]["mean"].as_f64().unwrap() > 1.0);
    assert!(motor(1)["vocabulary"]["verbs"]["mean"].as_f64().unwrap() > 0.0);
    assert!(motor(0)["lineage"]["teacher_words"].is_null(), "no teacher");
    let words = &motor(1)["lineage"]["teacher_words"];
    assert_eq!(
        words["n"], 30,
        "every learner of 3 x 10 has a teacher with words"
    );
    assert!(words["mean"].as_f64().unwrap() > 0.5, "{words}");
    // Generation 1's tests count its repetitions, not its robots.
    let point = &summary["points"][1];
    let verbs = (point["tests"].as_array().unwrap().iter())
        .find(|t| t["metric"] == "vocabulary.verbs")
        .expect("a test of the verbs between the conditions");
    assert_eq!(
        (verbs["n_a"].as_u64(), verbs["n_b"].as_u64()),
        (Some(3), Some(3))
    );
}

#[test]
fn shared_teachers_each_teach_a_block_of_learners() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = variant(
        dir.path(),
        "scenarios/generations_verbs.ron",
        &[(
            "Generations(count: 5, teachers: OneEach)",
            "Generations(count: 2, teachers: Shared(learners: 5))",
        )],
    );
    let out = dir.path().join("out");
    run_into(&scenario, &["--reps", "2"], &out);
    let summary = summary(&out);
    let taught = condition(&summary, 1, "motor_founders");
    assert_eq!(taught["lineage"]["teacher_words"]["n"], 20, "every learner");
    let load = &taught["population"]["caregiver_load"];
    assert_eq!(load["caregivers"], 4, "two teachers per repetition: {load}");
}

#[test]
fn generation_zero_is_the_run_without_generations() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = variant(
        dir.path(),
        "scenarios/generations_verbs.ron",
        &[
            (
                "    generations: Some(Generations(count: 5, teachers: OneEach)),\n",
                "",
            ),
            ("            founder_gestures: Some([]),\n", ""),
        ],
    );
    let (with, without) = (dir.path().join("with"), dir.path().join("without"));
    run_into("scenarios/generations_verbs.ron", &["--reps", "2"], &with);
    run_into(&scenario, &["--reps", "2"], &without);
    let (with, without) = (summary(&with), summary(&without));
    let mut first = condition(&with, 0, "motor_founders").clone();
    first.as_object_mut().unwrap().remove("lineage");
    assert_eq!(first, without["conditions"][0]);
}

#[test]
fn a_shared_vocabulary_grows_where_no_real_name_is_heard() {
    let dir = tempfile::tempdir().unwrap();
    let mut runs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        run_into(
            "scenarios/generations_own_words.ron",
            &["--reps", "4", "--threads", threads],
            &out,
        );
        runs.push(std::fs::read(out.join("summary.json")).unwrap());
    }
    assert_eq!(runs[0], runs[1], "summary.json differs by thread count");
    let summary: Value = serde_json::from_slice(&runs[0]).unwrap();
    let lineage = |g| &condition(&summary, g, "words_only")["lineage"];
    for g in 0..6 {
        assert_eq!(lineage(g)["real_names"]["mean"], 0.0, "generation {g}");
    }
    let consensus = |g| lineage(g)["consensus"]["mean"].as_f64().unwrap();
    assert!(
        consensus(5) > consensus(0) + 0.2,
        "{} -> {}",
        consensus(0),
        consensus(5)
    );
    assert!(lineage(1)["other_words"]["mean"].as_f64().unwrap() > 1.0);
}

#[test]
fn a_run_with_generations_is_not_checkpointed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("refused");
    let run = motorlex(&[
        "run",
        "scenarios/generations_verbs.ron",
        "--checkpoint-every",
        "50",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(2));
    assert!(!out.exists(), "nothing written");
    assert!(
        text(&run.stderr).contains("a run with generations cannot be checkpointed yet"),
        "{}",
        text(&run.stderr)
    );
}

#[test]
fn a_large_world_of_teachers_is_identical_across_thread_counts() {
    // 5,000 robots per world: past the size where per-robot systems run in parallel, so
    // robot caregivers answer from several threads.
    const { assert!(5_000 >= motorlex::experiment::PARALLEL_ROBOTS) };
    let dir = tempfile::tempdir().unwrap();
    let scenario = variant(
        dir.path(),
        "scenarios/generations_10k.ron",
        &[
            (
                "robots: 10000, caregivers: 1000",
                "robots: 5000, caregivers: 500",
            ),
            ("iterations: 300,", "iterations: 80,"),
            ("window: 50,", "window: 20,"),
            ("count: 10,", "count: 2,"),
        ],
    );
    let mut runs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        run_into(&scenario, &["--threads", threads], &out);
        runs.push(std::fs::read(out.join("summary.json")).unwrap());
    }
    assert_eq!(runs[0], runs[1], "summary.json differs by thread count");
    let summary: Value = serde_json::from_slice(&runs[0]).unwrap();
    let taught = &condition(&summary, 1, "words_and_actions")["lineage"]["teacher_words"];
    assert_eq!(taught["n"], 5000, "{taught}");
}

#[test]
fn check_lists_one_point_per_generation() {
    let check = motorlex(&["check", "scenarios/generations_verbs.ron"]);
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stderr));
    let out = text(&check.stdout);
    assert!(
        out.contains("5 points (5 generations, teachers OneEach):"),
        "{out}"
    );
    assert!(out.contains("    generation = 4\n"), "{out}");
    assert!(
        out.contains("condition speaking_founders: gestures []"),
        "{out}"
    );
}

#[test]
fn robot_groups_keep_their_gestures_across_generations_taught_by_one_group_of_teachers() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = variant(
        dir.path(),
        "scenarios/mixed_speaker_gesturer.ron",
        &[(
            "    conditions: [",
            "    generations: Some(Generations(count: 3)),\n    conditions: [",
        )],
    );
    let mut runs = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        run_into(&scenario, &["--reps", "3", "--threads", threads], &out);
        runs.push(std::fs::read(out.join("summary.json")).unwrap());
    }
    assert_eq!(runs[0], runs[1], "summary.json differs by thread count");
    let summary: Value = serde_json::from_slice(&runs[0]).unwrap();
    for g in 0..3 {
        let groups = condition(&summary, g, "mixed")["groups"]
            .as_array()
            .unwrap();
        let names: Vec<&str> = groups.iter().map(|x| x["name"].as_str().unwrap()).collect();
        assert_eq!(names, ["gesturer", "beside_gesturer", "beside_speaker"]);
        let carers: Vec<&str> = (groups.iter())
            .map(|x| x["caregiver_group"].as_str().unwrap())
            .collect();
        let expected = if g == 0 {
            ["mixed", "mixed", "speakers"]
        } else {
            ["teachers"; 3]
        };
        assert_eq!(carers, expected, "generation {g}");
        for speaker in &groups[1..] {
            assert_eq!(speaker["gestures"], Value::Array(Vec::new()));
            assert_eq!(
                speaker["vocabulary"]["verbs"]["mean"], 0.0,
                "generation {g}"
            );
        }
    }
    let gesturer = &condition(&summary, 0, "mixed")["groups"][0];
    assert!(gesturer["vocabulary"]["verbs"]["mean"].as_f64().unwrap() > 0.0);
}
