//! Robots of an earlier run as caregivers (`caregiver.robot`), read from that run's last
//! checkpoint: what they teach, that runs they teach repeat and resume to the same bytes,
//! and the sources that are refused.

mod common;

use common::{edited, motorlex, run_into, text};
use motorlex::experiment::Progress;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const LABEL: &str = "label: \"you {verb} the {object}\",";

/// `paper_control` (words only: its robots never hear a verb), 3 repetitions, with `edits`,
/// run with checkpoints into `dir/NAME`; returns the run folder.
fn source_run(dir: &Path, name: &str, edits: &[(&str, &str)], flags: &[&str]) -> PathBuf {
    let mut edits = edits.to_vec();
    edits.push(("reps: 20,", "reps: 3,"));
    let scenario = dir.join(format!("{name}.ron"));
    std::fs::write(&scenario, edited("paper_control.ron", &edits)).unwrap();
    let out = dir.join(name);
    let mut all = vec!["--checkpoint-every", "100"];
    all.extend_from_slice(flags);
    run_into(scenario.to_str().unwrap(), &all, &out);
    out
}

/// `paper_motor` (gestures, and a caregiver that labels them), 3 repetitions, its caregivers
/// the robots of `checkpoint` with `trained` fields more, and `edits`; written to
/// `dir/NAME.ron`.
fn taught(dir: &Path, name: &str, checkpoint: &Path, trained: &str, edits: &[&str]) -> PathBuf {
    let robot = format!(
        "{LABEL}\n        robot: Some(Trained(checkpoint: {:?}{trained})),",
        checkpoint.to_str().unwrap()
    );
    let mut all: Vec<(&str, &str)> = vec![("reps: 20,", "reps: 3,"), (LABEL, &robot)];
    all.extend(edits.chunks(2).map(|e| (e[0], e[1])));
    let path = dir.join(format!("{name}.ron"));
    std::fs::write(&path, edited("paper_motor.ron", &all)).unwrap();
    path
}

/// The words each robot of the run at `run` has for objects as it ended, by (rep, index).
fn teachers_words(run: &Path, scenario: &Path) -> BTreeMap<(u64, u64), BTreeSet<String>> {
    let (_, found, _) = motorlex::checkpoint::latest(&run.join("checkpoint")).unwrap();
    let setup = motorlex::scenario::load(scenario).unwrap();
    let mut words = BTreeMap::new();
    for job in &found.state.jobs {
        let Progress::Done(results) = &job.progress else {
            panic!("the last checkpoint holds ended worlds")
        };
        for robot in &results.robots {
            let teacher = robot
                .teacher
                .as_ref()
                .expect("a checkpointed run keeps teachers");
            let names = teacher.names().iter().flatten();
            let names = names
                .map(|&w| setup.dictionary.text(w).to_owned())
                .collect();
            words.insert((u64::from(robot.id.rep), u64::from(robot.id.index)), names);
        }
    }
    words
}

/// Each robot's words in the run at `out`, by (rep, index).
fn learners_words(out: &Path) -> BTreeMap<(u64, u64), BTreeSet<String>> {
    let log = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    let mut robots = BTreeMap::new();
    for line in log.lines() {
        let world: Value = serde_json::from_str(line).unwrap();
        for robot in world["robots"].as_array().unwrap() {
            let words = (robot["words"].as_array().unwrap().iter())
                .map(|w| w.as_str().unwrap().to_owned())
                .collect();
            let id = (
                robot["rep"].as_u64().unwrap(),
                robot["robot"].as_u64().unwrap(),
            );
            robots.insert(id, words);
        }
    }
    robots
}

/// Asserts that the runs at `a` and `b` wrote the same bytes to each of `files`.
fn same_files(a: &Path, b: &Path, files: &[&str]) {
    for file in files {
        let (x, y) = (std::fs::read(a.join(file)), std::fs::read(b.join(file)));
        assert!(x.unwrap() == y.unwrap(), "{file} differs");
    }
}

#[test]
fn robots_that_never_heard_a_verb_teach_none_and_only_their_own_names() {
    let dir = tempfile::tempdir().unwrap();
    let teachers = source_run(dir.path(), "teachers", &[], &[]);
    let scenario = taught(dir.path(), "taught", &teachers, "", &[]);
    let out = dir.path().join("taught_out");
    run_into(scenario.to_str().unwrap(), &[], &out);
    let known = teachers_words(&teachers, &dir.path().join("teachers.ron"));
    assert_eq!(known.len(), 3);
    assert!(known.values().all(|w| !w.is_empty()), "{known:?}");
    let learners = learners_words(&out);
    assert_eq!(learners.len(), 3);
    for (id, words) in &learners {
        assert!(
            words.is_subset(&known[id]),
            "{id:?}: {words:?} are not all words of its teacher {:?}",
            known[id]
        );
    }
    let verbs = ["point", "hold", "give", "take"];
    let no_verb = |w: &BTreeSet<String>| !w.iter().any(|w| verbs.contains(&w.as_str()));
    assert!(learners.values().all(no_verb), "{learners:?}");
    // The same learners with the virtual caregiver hear verbs: the teachers made the
    // difference.
    let plain = dir.path().join("plain");
    run_into("scenarios/paper_motor.ron", &["--reps", "3"], &plain);
    let heard = learners_words(&plain);
    assert!(!heard.values().all(no_verb), "{heard:?}");
    let summary: Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["conditions"][0]["vocabulary"]["verbs"]["mean"], 0.0);
    let check = motorlex(&["check", scenario.to_str().unwrap()]);
    let described = text(&check.stdout);
    assert!(
        described.contains("caregivers: robots of an earlier run")
            && described.contains("condition words_only"),
        "{described}"
    );
}

#[test]
fn caregiver_i_of_repetition_r_is_robot_i_of_repetition_r() {
    let dir = tempfile::tempdir().unwrap();
    let two = ("robots: 1, caregivers: 1", "robots: 2, caregivers: 2");
    let teachers = source_run(dir.path(), "teachers", &[two], &[]);
    let scenario = taught(dir.path(), "taught", &teachers, "", &[two.0, two.1]);
    let out = dir.path().join("taught_out");
    run_into(scenario.to_str().unwrap(), &[], &out);
    let known = teachers_words(&teachers, &dir.path().join("teachers.ron"));
    let learners = learners_words(&out);
    assert_eq!((known.len(), learners.len()), (6, 6));
    for (id, words) in &learners {
        assert!(
            words.is_subset(&known[id]),
            "{id:?}: {words:?} against {:?}",
            known[id]
        );
    }
    // The check tells teachers apart: some learner's words are not all another's.
    let told_apart = (learners.iter()).any(|(id, words)| {
        known
            .iter()
            .any(|(other, k)| other != id && !words.is_subset(k))
    });
    assert!(told_apart, "{learners:?} {known:?}");
}

#[test]
fn a_taught_run_repeats_whatever_the_threads_and_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let teachers = source_run(dir.path(), "teachers", &[], &[]);
    let scenario = taught(dir.path(), "taught", &teachers, ", rep: Some(1)", &[]);
    let scenario = scenario.to_str().unwrap();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    run_into(scenario, &["--threads", "1"], &one);
    run_into(scenario, &["--threads", "2"], &two);
    // runs.jsonl has a line per world, and worlds are dealt by thread count.
    same_files(&one, &two, &["summary.json", "curves.csv"]);
    // Every repetition is taught by repetition 1's robot.
    let known = teachers_words(&teachers, &dir.path().join("teachers.ron"));
    for (id, words) in learners_words(&one) {
        assert!(words.is_subset(&known[&(1, 0)]), "{id:?}: {words:?}");
    }
    // Checkpointed, stopped after step 100 and resumed: the restored caregivers are the
    // robots again.
    let (full, whole) = (dir.path().join("full"), dir.path().join("whole"));
    let flags = [
        "--threads",
        "2",
        "--checkpoint-every",
        "100",
        "--checkpoint-keep",
        "all",
    ];
    run_into(scenario, &flags, &full);
    same_files(&one, &full, &["summary.json", "curves.csv"]);
    std::fs::create_dir(&whole).unwrap();
    let outputs = ["runs.jsonl", "summary.json", "curves.csv"];
    for file in outputs {
        std::fs::copy(full.join(file), whole.join(file)).unwrap();
    }
    for file in ["summary.json", "curves.csv", "report.html"] {
        std::fs::remove_file(full.join(file)).unwrap();
    }
    for step in [200, 300] {
        std::fs::remove_file(full.join(format!("checkpoint/step-{step:010}.bin"))).unwrap();
    }
    let resumed = motorlex(&["resume", full.to_str().unwrap()]);
    assert_eq!(resumed.status.code(), Some(0), "{}", text(&resumed.stderr));
    same_files(&whole, &full, &outputs);
    // The earlier run done again with another seed: its robots learned otherwise, and the
    // taught run no longer resumes.
    let again = ["--seed", "2", "--checkpoint-every", "100", "--force"];
    run_into(
        dir.path().join("teachers.ron").to_str().unwrap(),
        &again,
        &teachers,
    );
    let refused = motorlex(&["resume", full.to_str().unwrap()]);
    let stderr = text(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("taken from another scenario"), "{stderr}");
}

#[test]
fn a_first_generation_taught_by_an_earlier_run_measures_its_agreement_with_it() {
    let dir = tempfile::tempdir().unwrap();
    let teachers = source_run(dir.path(), "teachers", &[], &[]);
    let scenario = taught(
        dir.path(),
        "lineage",
        &teachers,
        "",
        &[
            "    conditions: [",
            "    generations: Some(Generations(count: 2)),\n    conditions: [",
        ],
    );
    let out = dir.path().join("lineage_out");
    run_into(scenario.to_str().unwrap(), &[], &out);
    let summary: Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let points = summary["points"].as_array().unwrap();
    let first = &points[0]["conditions"][0];
    assert_eq!(first["lineage"]["generation"], 0);
    assert_eq!(
        first["lineage"]["teacher_words"]["n"], 3,
        "generation 0 has the earlier run's robots for teachers"
    );
    assert_eq!(first["vocabulary"]["verbs"]["mean"], 0.0);
}

/// Runs `scenario` with `flags`; asserts it is refused with exit 2, at the line holding
/// `marker`, with a message saying `words`, and that nothing was written.
fn refused(scenario: &Path, marker: &str, words: &str, flags: &[&str]) {
    let src = std::fs::read_to_string(scenario).unwrap();
    let line = 1 + src[..src.find(marker).expect("the marker")]
        .matches('\n')
        .count();
    let out = scenario.with_extension("out");
    let mut args = vec![
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(flags);
    let run = motorlex(&args);
    let stderr = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "{stderr}");
    if flags.is_empty() {
        let at = format!("{}:{line}:", scenario.display());
        assert!(stderr.starts_with(&at), "{stderr:?} should start {at:?}");
    }
    assert!(stderr.contains(words), "{stderr:?} should say {words:?}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "nothing written");
}

#[test]
fn robot_caregivers_that_do_not_fit_are_refused_where_they_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let teachers = source_run(d, "teachers", &[], &[]);
    let robot = "robot: Some(";
    let case = |name: &str, from: &Path, trained: &str, edits: &[&str]| {
        taught(d, name, from, trained, edits)
    };
    refused(
        &case("missing", &d.join("nowhere"), "", &[]),
        robot,
        "cannot read the robot caregivers",
        &[],
    );
    let needs = source_run(
        d,
        "needs",
        &[
            (
                "needs: [\"thirst\", \"hunger\", \"boredom\"],",
                "needs: [\"thirst\", \"hunger\", \"play\"],",
            ),
            (
                "affords: \"boredom\", features: [0.90",
                "affords: \"play\", features: [0.90",
            ),
            (
                "affords: \"boredom\", features: [0.60",
                "affords: \"play\", features: [0.60",
            ),
        ],
        &[],
    );
    refused(&case("needs", &needs, "", &[]), robot, "needs", &[]);
    let objects = source_run(d, "objects", &[("name: \"bear\"", "name: \"doll\"")], &[]);
    refused(
        &case("objects", &objects, "", &[]),
        robot,
        "other objects",
        &[],
    );
    let seen = source_run(d, "seen", &[("features: [0.20,", "features: [0.25,")], &[]);
    refused(
        &case("seen", &seen, "", &[]),
        robot,
        "with other features",
        &[],
    );
    let words = source_run(d, "words", &[("\"wama\"]", "\"wamo\"]")], &[]);
    refused(&case("words", &words, "", &[]), robot, "other words", &[]);
    let urdf = d.join("arm.urdf");
    let wider = std::fs::read_to_string("assets/reachy_arm.urdf").unwrap();
    let wider = wider.replacen("<origin xyz=\"0 -0.19 0\"", "<origin xyz=\"0 -0.21 0\"", 1);
    std::fs::write(&urdf, wider).unwrap();
    let body = source_run(
        d,
        "body",
        &[("body: \"reachy_arm\"", "body: \"arm.urdf\"")],
        &[],
    );
    refused(&case("body", &body, "", &[]), robot, "another body", &[]);
    let kept = source_run(d, "kept", &[], &["--checkpoint-keep", "all"]);
    let mid = kept.join("checkpoint/step-0000000100.bin");
    refused(
        &case("running", &mid, "", &[]),
        robot,
        "had not ended at step 100",
        &[],
    );
    refused(
        &case("condition", &teachers, ", condition: Some(\"motor\")", &[]),
        "condition: Some",
        "the run has no condition \"motor\"",
        &[],
    );
    refused(
        &case("rep", &teachers, ", rep: Some(3)", &[]),
        "rep: Some",
        "0 to 2",
        &[],
    );
    refused(
        &case(
            "few",
            &teachers,
            "",
            &["robots: 1, caregivers: 1", "robots: 2, caregivers: 2"],
        ),
        "caregivers: 2",
        "1 robot per repetition, too few for 2 caregivers",
        &[],
    );
    refused(
        &case("reps", &teachers, "", &["reps: 3,", "reps: 4,"]),
        "reps: 4",
        "4 repetitions, but the robot caregivers' run has 3",
        &[],
    );
    refused(
        &case("flag", &teachers, "", &[]),
        robot,
        "--reps 5: the robot caregivers' run",
        &["--reps", "5"],
    );
    let two = source_run(
        d,
        "two_conditions",
        &[(
            "    conditions: [",
            "    conditions: [\n        Condition(name: \"other\"),",
        )],
        &[],
    );
    refused(
        &case("which", &two, "", &[]),
        robot,
        "name the one that teaches",
        &[],
    );
}

#[test]
fn teachers_of_two_bodies_fit_a_world_with_those_bodies_only() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let one = "population: Population(robots: 1, caregivers: 1),";
    let two = "population: Population(robots: 2, caregivers: 2,
        robot_groups: [RobotGroup(name: \"long\", count: 1),
            RobotGroup(name: \"short\", count: 1, body: Some(\"reachy_short_arm\"))]),";
    let plain = "population: Population(robots: 2, caregivers: 2),";
    let teachers = source_run(d, "bodies", &[(one, two)], &[]);
    let alike = taught(d, "alike", &teachers, "", &[one, two]);
    let check = motorlex(&["check", alike.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(0), "{}", text(&check.stderr));
    let unlike = taught(d, "unlike", &teachers, "", &[one, plain]);
    refused(
        &unlike,
        "robot: Some(",
        "another body (\"reachy_short_arm\", this scenario's \"reachy_arm\")",
        &[],
    );
}
