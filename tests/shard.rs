//! A run in shards (`run --shard I/N`) merged (`motorlex merge`) into the whole run's outputs,
//! and the shards and merges that are refused.

mod common;

use common::{motorlex, outputs, robots_logged, run_into, text};
use serde_json::Value;
use std::path::{Path, PathBuf};

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Runs shard `i` of `n` of `scenario` with `flags` into `dir/shard-i`.
fn shard(scenario: &str, flags: &[&str], (i, n): (u32, u32), dir: &Path) -> PathBuf {
    let out = dir.join(format!("shard-{i}"));
    let share = format!("{i}/{n}");
    let mut args = vec!["--shard", &share];
    args.extend_from_slice(flags);
    run_into(scenario, &args, &out);
    out
}

/// Merges `shards` into `out`: its output.
fn merge(shards: &[&Path], out: &Path) -> std::process::Output {
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(|d| s(d)));
    args.extend(["--out", s(out)]);
    motorlex(&args)
}

/// The whole run's outputs but for `runs.jsonl`, and its robots' log lines.
fn assert_merged_is_whole(whole: &Path, merged: &Path) {
    let (mut a, mut b) = (outputs(whole), outputs(merged));
    assert!(b.contains_key("summary.json"), "{:?}", b.keys());
    a.remove("runs.jsonl");
    b.remove("runs.jsonl");
    assert_eq!(a.keys().collect::<Vec<_>>(), b.keys().collect::<Vec<_>>());
    for (name, bytes) in &a {
        assert!(*bytes == b[name], "{name} differs");
    }
    assert_eq!(robots_logged(whole), robots_logged(merged));
}

#[test]
fn three_shards_of_a_sweep_merge_into_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = "scenarios/population_memory.ron";
    let flags = ["--reps", "2", "--threads", "1"];
    let whole = dir.path().join("whole");
    run_into(scenario, &["--reps", "2", "--threads", "2"], &whole);
    let shards: Vec<PathBuf> = (1..=3)
        .map(|i| shard(scenario, &flags, (i, 3), dir.path()))
        .collect();
    for shard in &shards {
        assert!(!shard.join("summary.json").exists(), "a shard is not a run");
        assert!(shard.join("runs.jsonl").exists());
    }
    let into_a_shard = merge(&[&shards[0], &shards[1], &shards[2]], &shards[1]);
    assert_eq!(into_a_shard.status.code(), Some(2));
    assert!(text(&into_a_shard.stderr).contains("a folder of its own, not shard 2/3's"));
    assert!(!shards[1].join("summary.json").exists());
    let merged = dir.path().join("merged");
    let out = merge(&[&shards[2], &shards[0], &shards[1]], &merged);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(text(&out.stdout).contains("merged 3 shards"));
    assert_merged_is_whole(&whole, &merged);
    let provenance: Value =
        serde_json::from_slice(&std::fs::read(merged.join("provenance.json")).unwrap()).unwrap();
    assert_eq!(provenance["command"][1], "merge", "{provenance}");
}

#[test]
fn the_shards_of_a_run_with_generations_carry_every_generation() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = "scenarios/generations_own_words.ron";
    let whole = dir.path().join("whole");
    run_into(scenario, &["--reps", "2"], &whole);
    let shards: Vec<PathBuf> = (1..=2)
        .map(|i| shard(scenario, &["--reps", "2"], (i, 2), dir.path()))
        .collect();
    let merged = dir.path().join("merged");
    let out = merge(&[&shards[0], &shards[1]], &merged);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_merged_is_whole(&whole, &merged);
}

#[test]
fn repetitions_cut_at_caregivers_merge_into_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    // Five points of one repetition each, with 37 caregivers among them, on seven shards;
    // the caregivers answer one robot a step, so that robots wait and parts of one
    // repetition end at different steps.
    let scenario = "scenarios/population_caregiver_load.ron";
    let whole = dir.path().join("whole");
    run_into(scenario, &["--reps", "1"], &whole);
    let shards: Vec<PathBuf> = (1..=7)
        .map(|i| shard(scenario, &["--reps", "1"], (i, 7), dir.path()))
        .collect();
    let merged = dir.path().join("merged");
    let refs: Vec<&Path> = shards.iter().rev().map(PathBuf::as_path).collect();
    let out = merge(&refs[..6], &merged);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("shard 1/7 is missing"));
    let out = merge(&refs, &merged);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_merged_is_whole(&whole, &merged);
    // A caregiver group that attends the later robots: its part holds robots 2 and 3, the
    // other part robots 0 and 1.
    let mixed = std::fs::read_to_string("scenarios/mixed_speaker_gesturer.ron").unwrap();
    let swapped = dir.path().join("swapped.ron");
    let attends = [
        "attends: [\"gesturer\", \"beside_gesturer\"]",
        "attends: [\"beside_speaker\"]",
    ];
    assert!(attends.iter().all(|a| mixed.contains(a)));
    let text_of = mixed
        .replace(attends[0], "attends: [\"@\"]")
        .replace(attends[1], attends[0])
        .replace("attends: [\"@\"]", attends[1]);
    std::fs::write(&swapped, text_of).unwrap();
    let swapped = s(&swapped);
    let whole = dir.path().join("whole-mixed");
    run_into(swapped, &["--reps", "1"], &whole);
    let one = dir.path().join("mixed-1");
    let run = motorlex(&[
        "run",
        swapped,
        "--reps",
        "1",
        "--shard",
        "1/2",
        "--out",
        s(&one),
    ]);
    let said = text(&run.stdout);
    assert!(said.contains("mixed: repetition 0, caregivers 0"), "{said}");
    let two = dir.path().join("mixed-2");
    run_into(swapped, &["--reps", "1", "--shard", "2/2"], &two);
    let merged = dir.path().join("merged-mixed");
    let out = merge(&[&one, &two], &merged);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_merged_is_whole(&whole, &merged);
}

#[test]
fn a_shard_stopped_after_a_checkpoint_resumes_and_merges() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = "scenarios/paper_motor.ron";
    let flags = ["--reps", "4"];
    let whole = dir.path().join("whole");
    run_into(scenario, &flags, &whole);
    let first = shard(scenario, &flags, (1, 2), dir.path());
    let second = dir.path().join("second");
    run_into(
        scenario,
        &[
            "--reps",
            "4",
            "--shard",
            "2/2",
            "--checkpoint-every",
            "100",
            "--checkpoint-keep",
            "all",
        ],
        &second,
    );
    // Stopped after its checkpoint at step 100: the later checkpoints are gone.
    for step in [200, 300] {
        let path = second.join(format!("checkpoint/step-{step:010}.bin"));
        std::fs::remove_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
    let merged = dir.path().join("merged");
    let early = merge(&[&first, &second], &merged);
    assert_eq!(early.status.code(), Some(2));
    assert!(
        text(&early.stderr).contains("shard 2/2 has not ended (its last checkpoint is at step 100); go on with: motorlex resume"),
        "{}",
        text(&early.stderr)
    );
    assert!(!merged.join("summary.json").exists());
    let resumed = motorlex(&["resume", s(&second)]);
    assert_eq!(resumed.status.code(), Some(0), "{}", text(&resumed.stderr));
    assert!(text(&resumed.stdout).contains("shard 2/2 played"));
    let out = merge(&[&first, &second], &merged);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_merged_is_whole(&whole, &merged);
}

#[test]
fn shard_values_out_of_range_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    for (value, says) in [
        ("0/3", "I runs from 1 to N"),
        ("4/3", "I runs from 1 to N"),
        ("1/0", "I runs from 1 to N"),
        ("2", "is not I/N"),
        ("a/3", "is not I/N"),
        (
            "1/41",
            "--shard 1/41: the run has 40 repetitions in all (points x conditions x reps) and 40 caregivers in them, fewer than 41 shards",
        ),
        (
            "1/9 generations",
            "--shard 1/9: the run has 1 repetition in all (points x conditions x reps), fewer than 9 shards, and it cannot be cut at caregivers: its generations' robots are taught",
        ),
    ] {
        let (value, scenario, reps) = match value.split_once(' ') {
            Some((value, _)) => (value, "scenarios/generations_own_words.ron", "1"),
            None => (value, "scenarios/paper_vocabulary.ron", "20"),
        };
        let run = motorlex(&[
            "run",
            scenario,
            "--reps",
            reps,
            "--shard",
            value,
            "--out",
            s(&out),
        ]);
        assert_eq!(run.status.code(), Some(2), "{value}: {}", text(&run.stderr));
        assert!(
            text(&run.stderr).contains(says),
            "{value}: {}",
            text(&run.stderr)
        );
        assert!(!out.exists(), "{value}: nothing is written");
    }
}

#[test]
fn shards_that_do_not_make_one_run_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = "scenarios/paper_control.ron";
    let flags = ["--reps", "3"];
    let one = shard(scenario, &flags, (1, 3), dir.path());
    let two = shard(scenario, &flags, (2, 3), dir.path());
    let other_seed = dir.path().join("other-seed");
    run_into(
        scenario,
        &["--reps", "3", "--seed", "9", "--shard", "3/3"],
        &other_seed,
    );
    let other_count = dir.path().join("other-count");
    run_into(scenario, &["--reps", "3", "--shard", "2/2"], &other_count);
    let whole = dir.path().join("whole");
    run_into(
        scenario,
        &["--reps", "3", "--checkpoint-every", "300"],
        &whole,
    );
    let plain = dir.path().join("plain");
    run_into(scenario, &["--reps", "3"], &plain);
    let merged = dir.path().join("merged");
    let cases: [(&[&Path], String); 6] = [
        (&[&one, &two], "shard 3/3 is missing".into()),
        (
            &[&one, &two, &two],
            format!(
                "shard 2/3 is given twice: {} and {}",
                two.display(),
                two.display()
            ),
        ),
        (
            &[&one, &two, &other_seed],
            format!(
                "{}: another scenario, seed, number of repetitions or physics than {}",
                other_seed.display(),
                one.display()
            ),
        ),
        (
            &[&one, &other_count],
            "shard 2/2 of another count of shards".into(),
        ),
        (
            &[&whole],
            format!("{}: a whole run, not a shard", whole.display()),
        ),
        (
            &[&one, &plain],
            format!("{}", plain.join("checkpoint").display()),
        ),
    ];
    for (dirs, says) in cases {
        let out = merge(dirs, &merged);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{dirs:?}: {}",
            text(&out.stderr)
        );
        assert!(
            text(&out.stderr).contains(&says),
            "{dirs:?}: {}",
            text(&out.stderr)
        );
        assert!(!merged.exists(), "{dirs:?}: nothing is written");
    }
}
