//! Runs that survive: checkpoints written as a run goes, `resume` after a stop (simulated, and
//! by SIGKILL at random moments), damaged checkpoints passed over, mismatched ones refused,
//! `fork` with changed fields, and `--force`.

mod common;

use common::{assert_same_outputs, edited, motorlex, outputs, text};

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn ok(args: &[&str]) -> Output {
    let out = motorlex(args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        text(&out.stderr)
    );
    out
}

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Bundled scenario `file` with each `(from, to)` replaced (each must occur once), written
/// into `dir` as `name`.
fn variant(dir: &Path, file: &str, name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, edited(file, edits)).unwrap();
    path
}

/// The steps of the checkpoints in `dir/checkpoint`.
fn steps(dir: &Path) -> Vec<u64> {
    let mut steps: Vec<u64> = std::fs::read_dir(dir.join("checkpoint"))
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_prefix("step-")?.split_once('.')?.0.parse().ok()
        })
        .collect();
    steps.sort_unstable();
    steps
}

/// The folder a run killed just after its checkpoint at `step` would leave: the log as far
/// as it got (here: all of it, which resuming cuts back), that checkpoint and the earlier
/// ones, and no summary.
fn stopped_after(full: &Path, step: u64, into: &Path) {
    std::fs::create_dir_all(into.join("checkpoint")).unwrap();
    for file in ["runs.jsonl", "provenance.json"] {
        std::fs::copy(full.join(file), into.join(file)).unwrap();
    }
    for entry in std::fs::read_dir(full.join("checkpoint")).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name().into_string().unwrap();
        let at: u64 = name["step-".len()..name.find('.').unwrap()]
            .parse()
            .unwrap();
        if at <= step {
            std::fs::copy(entry.path(), into.join("checkpoint").join(name)).unwrap();
        }
    }
}

/// Runs `scenario` with `flags` plainly and with checkpoints every `every` steps, stops it
/// after the checkpoint at `cut` and resumes it: the resumed outputs are the checkpointed
/// run's, byte for byte, and that run's are the plain run's (its log in completion order).
fn resumes_to_the_same_bytes(dir: &Path, scenario: &Path, flags: &[&str], every: u64, cut: u64) {
    let (plain, full, stopped) = (dir.join("plain"), dir.join("full"), dir.join("stopped"));
    let every = every.to_string();
    let run = |out: &Path, more: &[&str]| {
        let mut args = vec!["run", s(scenario), "--out", s(out)];
        args.extend_from_slice(flags);
        args.extend_from_slice(more);
        ok(&args);
    };
    run(&plain, &[]);
    run(
        &full,
        &["--checkpoint-every", &every, "--checkpoint-keep", "all"],
    );
    assert!(steps(&full).contains(&cut), "{:?}", steps(&full));
    let (a, b) = (outputs(&plain), outputs(&full));
    for (name, bytes) in &a {
        if name == "runs.jsonl" {
            let lines = |b: &[u8]| {
                let mut l: Vec<String> = text(b).lines().map(String::from).collect();
                l.sort();
                l
            };
            assert_eq!(lines(bytes), lines(&b[name]), "runs.jsonl, line by line");
        } else {
            assert!(*bytes == b[name], "{name}: checkpoints change nothing");
        }
    }
    stopped_after(&full, cut, &stopped);
    let resumed = ok(&["resume", s(&stopped), "--threads", "1"]);
    assert!(
        text(&resumed.stderr).contains(&format!("from step {cut}")),
        "{}",
        text(&resumed.stderr)
    );
    assert_same_outputs(&full, &stopped);
    assert_eq!(
        steps(&stopped),
        steps(&full),
        "the later checkpoints are written again"
    );
}

#[test]
fn a_resumed_run_writes_what_an_uninterrupted_one_does() {
    let dir = tempfile::tempdir().unwrap();
    // Before the caregiver leaves at 71, and after.
    resumes_to_the_same_bytes(
        dir.path(),
        Path::new("scenarios/paper_motor.ron"),
        &["--reps", "4"],
        40,
        40,
    );
    let later = dir.path().join("later");
    // A resumed run replays the repetition it started to.
    resumes_to_the_same_bytes(
        &later,
        Path::new("scenarios/paper_motor.ron"),
        &["--reps", "4", "--threads", "2", "--replay", "3"],
        40,
        240,
    );
    let data = std::fs::read_to_string(later.join("stopped/replay.html")).unwrap();
    assert!(data.contains("\"rep\":3,"), "rep 3 replayed");
}

#[test]
fn a_mixed_population_resumes_with_its_groups() {
    let dir = tempfile::tempdir().unwrap();
    resumes_to_the_same_bytes(
        dir.path(),
        Path::new("scenarios/mixed_speaker_gesturer.ron"),
        &["--reps", "3"],
        50,
        150,
    );
}

/// Bundled scenario `file`, cut to 120 iterations, 2 repetitions in dynamic physics,
/// checkpointed every 30 steps, stopped after step 90 and resumed: the same bytes as a run
/// straight through.
fn resumes_in_dynamic_physics(file: &str) {
    let dir = tempfile::tempdir().unwrap();
    let cut = [("iterations: 300,", "iterations: 120,")];
    let scenario = variant(dir.path(), file, "short.ron", &cut);
    let flags = ["--reps", "2", "--physics", "dynamic"];
    resumes_to_the_same_bytes(dir.path(), &scenario, &flags, 30, 90);
}

#[test]
fn robots_of_two_bodies_resume_in_their_own_rapier_scenes() {
    resumes_in_dynamic_physics("mixed_bodies.ron");
}

#[test]
fn a_run_in_dynamic_physics_resumes_with_its_rapier_scenes() {
    resumes_in_dynamic_physics("paper_motor.ron");
}

#[test]
fn a_verb_model_resumes_mid_training() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = variant(
        dir.path(),
        "paper_verbs.ron",
        "verbs.ron",
        &[
            ("epochs: 2000,", "epochs: 40,"),
            ("training: AtEnd,", "training: Every(3),"),
        ],
    );
    resumes_to_the_same_bytes(dir.path(), &scenario, &["--reps", "2"], 100, 200);
}

#[test]
fn a_busy_reshuffled_population_and_a_sweep_resume() {
    let dir = tempfile::tempdir().unwrap();
    // A busy caregiver: worlds run more steps than iterations, and end at different steps.
    let population = variant(
        dir.path(),
        "paper_motor.ron",
        "busy.ron",
        &[(
            "population: Population(robots: 1, caregivers: 1),",
            "population: Population(robots: 12, caregivers: 3, capacity: 1, \
             pairing: Reshuffle(every: 7), table: Shared),",
        )],
    );
    resumes_to_the_same_bytes(
        &dir.path().join("busy"),
        &population,
        &["--reps", "3"],
        25,
        100,
    );
    let sweep = variant(
        dir.path(),
        "paper_control.ron",
        "sweep.ron",
        &[(
            "conditions: [",
            "sweep: [Axis(field: \"robot.h\", values: [2.0, 4.0]), \
             Axis(field: \"population.capacity\", values: [0, 1])],\n    conditions: [",
        )],
    );
    let points = dir.path().join("sweep");
    resumes_to_the_same_bytes(&points, &sweep, &["--reps", "3"], 20, 40);
}

#[test]
fn ron_checkpoints_read_by_eye_and_resume_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let full = dir.path().join("full");
    let control = "scenarios/paper_control.ron";
    let flags = [
        "--reps",
        "2",
        "--checkpoint-every",
        "50",
        "--checkpoint-keep",
        "all",
    ];
    ok(&[
        &[
            "run",
            control,
            "--out",
            s(&full),
            "--checkpoint-format",
            "ron",
        ],
        &flags[..],
    ]
    .concat());
    let first = std::fs::read_to_string(full.join("checkpoint/step-0000000050.ron")).unwrap();
    assert!(
        first.contains("header:") && first.contains("scenario_hash:"),
        "RON text"
    );
    assert!(
        first
            .trim_end()
            .rsplit_once('\n')
            .unwrap()
            .1
            .starts_with("// crc32 ")
    );
    let stopped = dir.path().join("stopped");
    stopped_after(&full, 100, &stopped);
    ok(&["resume", s(&stopped)]);
    assert_same_outputs(&full, &stopped);
}

/// A paper_control run of 2 reps with every checkpoint kept, in `dir/full`; and a copy
/// stopped after step 150, in `dir/stopped`.
fn kept_run(dir: &Path) -> (PathBuf, PathBuf) {
    let (full, stopped) = (dir.join("full"), dir.join("stopped"));
    ok(&[
        "run",
        "scenarios/paper_control.ron",
        "--reps",
        "2",
        "--out",
        s(&full),
        "--checkpoint-every",
        "50",
        "--checkpoint-keep",
        "all",
    ]);
    stopped_after(&full, 150, &stopped);
    (full, stopped)
}

#[test]
fn a_damaged_checkpoint_is_passed_over_for_the_one_before() {
    let dir = tempfile::tempdir().unwrap();
    let (full, stopped) = kept_run(dir.path());
    let newest = stopped.join("checkpoint/step-0000000150.bin");
    let middle = stopped.join("checkpoint/step-0000000100.bin");
    // A torn write (cut short) and a flipped bit.
    let bytes = std::fs::read(&newest).unwrap();
    std::fs::write(&newest, &bytes[..bytes.len() / 2]).unwrap();
    let mut flipped = std::fs::read(&middle).unwrap();
    let at = flipped.len() / 3;
    flipped[at] ^= 0x10;
    std::fs::write(&middle, flipped).unwrap();
    let resumed = ok(&["resume", s(&stopped)]);
    let stderr = text(&resumed.stderr);
    assert!(
        stderr.contains("step-0000000150.bin: damaged checkpoint")
            && stderr.contains("step-0000000100.bin: damaged checkpoint")
            && stderr.contains("from step 50"),
        "{stderr}"
    );
    assert_same_outputs(&full, &stopped);
}

#[test]
fn checkpoints_that_cannot_be_trusted_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, stopped) = kept_run(dir.path());
    let refused = |folder: &Path, words: &str| {
        let out = motorlex(&["resume", s(folder)]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains(words), "{stderr:?} should say {words:?}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!folder.join("summary.json").exists());
    };
    // Another version of the format: refused, not passed over.
    let newest = stopped.join("checkpoint/step-0000000150.bin");
    let mut bytes = std::fs::read(&newest).unwrap();
    bytes[8..12].copy_from_slice(&99u32.to_le_bytes());
    std::fs::write(&newest, &bytes).unwrap();
    refused(
        &stopped,
        &format!(
            "checkpoint format version 99, but this motorlex reads version {}",
            motorlex::checkpoint::FORMAT_VERSION
        ),
    );
    // Nothing whole left.
    for step in [50, 100, 150] {
        let file = stopped.join(format!("checkpoint/step-{step:010}.bin"));
        let version = motorlex::checkpoint::FORMAT_VERSION.to_le_bytes();
        std::fs::write(&file, [&b"MLXCKPT\0"[..], &version].concat()).unwrap();
    }
    refused(&stopped, "no complete checkpoint");
    // No checkpoint at all, and no folder.
    refused(&dir.path().join("nowhere"), "no complete checkpoint");
}

#[test]
fn a_checkpoint_goes_on_only_with_the_log_it_was_taken_with() {
    let dir = tempfile::tempdir().unwrap();
    // Two points, one whose robots wait for their caregiver: it ends long after the other,
    // whose results are in the log by the last checkpoint.
    let scenario = variant(
        dir.path(),
        "paper_control.ron",
        "two.ron",
        &[
            (
                "population: Population(robots: 1, caregivers: 1),",
                "population: Population(robots: 4, caregivers: 1),",
            ),
            (
                "conditions: [",
                "sweep: [Axis(field: \"population.capacity\", values: [0, 1])],\n    conditions: [",
            ),
        ],
    );
    let run = |out: &Path, seed: &str| {
        ok(&[
            "run",
            s(&scenario),
            "--reps",
            "1",
            "--seed",
            seed,
            "--out",
            s(out),
            "--checkpoint-every",
            "100",
            "--checkpoint-keep",
            "all",
        ]);
    };
    let (first, other) = (dir.path().join("first"), dir.path().join("other"));
    run(&first, "1");
    run(&other, "2");
    // The last checkpoint but one: the last is taken once every world has ended.
    let kept = steps(&first);
    let last = kept[kept.len() - 2];
    assert!(
        last > 300,
        "the last checkpoint but one comes after the first point ended"
    );
    let refused = |folder: &Path| {
        let out = motorlex(&["resume", s(folder)]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains("runs.jsonl: its first")
                && stderr.contains("the checkpoint is from another run, or the log was changed"),
            "{stderr}"
        );
    };
    // The first run's checkpoint copied into the other run's folder: refused, and the other
    // run's outputs are left as they were.
    let copied = dir.path().join("copied");
    stopped_after(&other, 0, &copied);
    for file in ["summary.json", "curves.csv"] {
        std::fs::copy(other.join(file), copied.join(file)).unwrap();
    }
    let name = format!("step-{last:010}.bin");
    std::fs::copy(
        first.join("checkpoint").join(&name),
        copied.join("checkpoint").join(&name),
    )
    .unwrap();
    let before = outputs(&copied);
    refused(&copied);
    assert!(outputs(&copied) == before, "nothing in the folder changed");
    // A log changed by hand within what the checkpoint covers: refused.
    let edited = dir.path().join("edited");
    stopped_after(&first, last, &edited);
    let log = std::fs::read_to_string(edited.join("runs.jsonl")).unwrap();
    let changed = log.replacen("\"waits\":0", "\"waits\":9", 1);
    assert_ne!(changed, log);
    std::fs::write(edited.join("runs.jsonl"), changed).unwrap();
    refused(&edited);
    // Nor can it be forked.
    let fork = dir.path().join("fork");
    let out = motorlex(&[
        "fork",
        s(&edited),
        "--at",
        &last.to_string(),
        "--out",
        s(&fork),
    ]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("the checkpoint is from another run, or the log was changed"),
        "{stderr}"
    );
    // Unchanged, it goes on.
    let kept = dir.path().join("kept");
    stopped_after(&first, last, &kept);
    ok(&["resume", s(&kept)]);
    assert_same_outputs(&first, &kept);
}

#[test]
fn a_checkpoint_of_a_body_that_changed_since_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let urdf = dir.path().join("arm.urdf");
    std::fs::copy("assets/reachy_arm.urdf", &urdf).unwrap();
    let scenario = variant(
        dir.path(),
        "paper_control.ron",
        "own_body.ron",
        &[("body: \"reachy_arm\",", "body: \"arm.urdf\",")],
    );
    let out = dir.path().join("out");
    ok(&[
        "run",
        s(&scenario),
        "--reps",
        "2",
        "--out",
        s(&out),
        "--checkpoint-every",
        "100",
    ]);
    std::fs::remove_file(out.join("summary.json")).unwrap();
    // The shoulder's upper limit a little lower: the same file name, another body.
    let body = std::fs::read_to_string(&urdf).unwrap();
    let limit = "<limit lower=\"-2.618\" upper=\"1.57\"";
    assert_eq!(body.matches(limit).count(), 1);
    let edited = body.replace(limit, "<limit lower=\"-2.618\" upper=\"1.50\"");
    std::fs::write(&urdf, edited).unwrap();
    let changed = motorlex(&["resume", s(&out)]);
    let stderr = text(&changed.stderr);
    assert_eq!(changed.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("taken from another scenario"), "{stderr}");
}

#[test]
fn a_run_does_not_write_over_an_earlier_one_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let args = [
        "run",
        "scenarios/paper_control.ron",
        "--reps",
        "2",
        "--out",
        s(&out),
    ];
    ok(&args);
    let before = outputs(&out);
    let again = motorlex(&args);
    let stderr = text(&again.stderr);
    assert_eq!(again.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("holds an earlier run") && stderr.contains("--force"),
        "{stderr}"
    );
    assert_eq!(outputs(&out), before, "the earlier run is untouched");
    ok(&[&args[..], &["--force", "--seed", "5"]].concat());
    assert_ne!(outputs(&out)["summary.json"], before["summary.json"]);
}

/// Mean of `curve` over iterations `from..=to` (1-based).
fn mean(curve: &[f64], from: usize, to: usize) -> f64 {
    curve[from - 1..to].iter().sum::<f64>() / (to + 1 - from) as f64
}

fn reward_curve(dir: &Path) -> Vec<f64> {
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
    summary["conditions"][0]["reward_curve"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect()
}

#[test]
fn a_fork_where_the_caregiver_stays_has_no_second_dip() {
    let dir = tempfile::tempdir().unwrap();
    let (original, stays, same) = (
        dir.path().join("o"),
        dir.path().join("s"),
        dir.path().join("x"),
    );
    ok(&[
        "run",
        "scenarios/paper_motor.ron",
        "--out",
        s(&original),
        "--checkpoint-every",
        "10",
        "--checkpoint-keep",
        "all",
    ]);
    let forked = ok(&[
        "fork",
        s(&original),
        "--at",
        "70",
        "--set",
        "words_and_actions.presence=[]",
        "--out",
        s(&stays),
    ]);
    assert!(
        text(&forked.stdout).contains("at step 70: words_and_actions.presence=[]"),
        "{}",
        text(&forked.stdout)
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(stays.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["forked_from"]["step"], 70);
    // Its first 70 steps ran under the original's rules: a replay run from the start would
    // not be the fork's.
    assert!(original.join("replay.html").exists());
    assert!(
        !stays.join("replay.html").exists(),
        "a fork writes no replay"
    );
    assert_eq!(
        summary["conditions"][0]["convergence"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    let (left, stayed) = (reward_curve(&original), reward_curve(&stays));
    assert_eq!(left[..70], stayed[..70], "the same run up to the fork");
    // The caregiver gone, rewards drop after 70 and climb back; with it there, they do not.
    assert!(
        mean(&stayed, 100, 150) > mean(&left, 100, 150) + 0.2,
        "stayed {} left {}",
        mean(&stayed, 100, 150),
        mean(&left, 100, 150)
    );
    // A fork that changes nothing runs on as the original did.
    ok(&["fork", s(&original), "--at", "70", "--out", s(&same)]);
    for file in ["curves.csv", "robots.csv", "runs.jsonl"] {
        assert!(
            std::fs::read(original.join(file)).unwrap() == std::fs::read(same.join(file)).unwrap(),
            "{file}"
        );
    }
}

#[test]
fn a_mixed_population_forks_with_its_groups() {
    let dir = tempfile::tempdir().unwrap();
    let (original, same, leaves) = (
        dir.path().join("o"),
        dir.path().join("x"),
        dir.path().join("l"),
    );
    ok(&[
        "run",
        "scenarios/mixed_speaker_gesturer.ron",
        "--reps",
        "3",
        "--out",
        s(&original),
        "--checkpoint-every",
        "50",
        "--checkpoint-keep",
        "all",
    ]);
    ok(&["fork", s(&original), "--at", "100", "--out", s(&same)]);
    for file in ["curves.csv", "robots.csv", "runs.jsonl"] {
        assert!(
            std::fs::read(original.join(file)).unwrap() == std::fs::read(same.join(file)).unwrap(),
            "{file}"
        );
    }
    // The condition's schedule reaches every caregiver group that has none of its own.
    ok(&[
        "fork",
        s(&original),
        "--at",
        "100",
        "--set",
        "mixed.presence=[Leave(at: 150)]",
        "--out",
        s(&leaves),
    ]);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(leaves.join("summary.json")).unwrap()).unwrap();
    for group in summary["conditions"][0]["groups"].as_array().unwrap() {
        let phases = group["convergence"].as_array().unwrap();
        assert_eq!(phases.len(), 2, "{group}");
        assert_eq!(phases[1]["phase_start"], 150);
    }
    // And the caregivers do leave: a speaker alone gets nothing.
    let last = |dir: &Path, group: usize| {
        let summary: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join("summary.json")).unwrap()).unwrap();
        summary["conditions"][0]["groups"][group]["reward_curve"][299]
            .as_f64()
            .unwrap()
    };
    assert!(last(&same, 1) > 0.5 && last(&leaves, 1) < -0.5);
}

#[test]
fn a_fork_refuses_what_cannot_change_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let (full, _) = kept_run(dir.path());
    let refused = |at: &str, set: &str, words: &str| {
        let out = dir.path().join("fork");
        let run = motorlex(&["fork", s(&full), "--at", at, "--set", set, "--out", s(&out)]);
        let stderr = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{set}: {stderr}");
        assert!(
            stderr.contains(words),
            "{set}: {stderr:?} should say {words:?}"
        );
        assert!(!out.join("summary.json").exists());
    };
    refused(
        "60",
        "robot.h=2",
        "no checkpoint at step 60 (kept: 50, 100, 150, 200, 250, 300)",
    );
    refused(
        "300",
        "robot.h=2",
        "every world had ended by step 300, the run's last checkpoint",
    );
    refused(
        "50",
        "robot.affordance_rate=0.2",
        "perceptrons were made with their rate",
    );
    refused(
        "50",
        "population.robots=4",
        "spawned and paired at the start",
    );
    refused("50", "objects=[]", "cannot change after the start");
    refused("50", "robot.colour=1", "not a field a fork can change");
    refused(
        "50",
        "robot.h=abc",
        "robot.h takes a finite number, not abc",
    );
    refused(
        "50",
        "iterations=20",
        "the checkpoint is at step 50, past it",
    );
    refused(
        "50",
        "nobody.presence=[]",
        "no condition nobody; the conditions: words_only",
    );
    refused(
        "50",
        "words_only.presence=[Leave]",
        "a presence schedule is a list",
    );
    refused("50", "robot.h", "write FIELD=VALUE");
    refused(
        "50",
        "robot.h=0.5",
        "with robot.h=0.5: h must be at least 1, not 0.5",
    );
    // Not into the run it forks, even with --force: that would remove what it reads.
    let own = motorlex(&["fork", s(&full), "--at", "50", "--out", s(&full), "--force"]);
    assert_eq!(own.status.code(), Some(2), "{}", text(&own.stderr));
    assert!(text(&own.stderr).contains("a folder of its own"));
    assert!(full.join("summary.json").exists() && full.join("checkpoint").exists());
    // What can change does: a longer run.
    let longer = dir.path().join("longer");
    ok(&[
        "fork",
        s(&full),
        "--at",
        "100",
        "--set",
        "iterations=400",
        "--out",
        s(&longer),
    ]);
    assert_eq!(reward_curve(&longer).len(), 400);
}

/// Whether `out` holds a whole checkpoint (or what looks like one).
fn has_checkpoint(out: &Path) -> bool {
    std::fs::read_dir(out.join("checkpoint")).is_ok_and(|e| {
        e.flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("step-"))
    })
}

/// Starts `motorlex ARGS`, which writes into `out`, waits `delay` (or, with `None`, until a
/// checkpoint is being written after an earlier one) and kills it with SIGKILL. Whether it
/// had finished first.
fn run_and_kill(args: &[&str], out: &Path, delay: Option<Duration>) -> bool {
    let mut child = Command::new(env!("CARGO_BIN_EXE_motorlex"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        if child.try_wait().unwrap().is_some() {
            return true;
        }
        let due = match delay {
            Some(delay) => started.elapsed() >= delay,
            None => {
                let writing = std::fs::read_dir(out.join("checkpoint")).is_ok_and(|entries| {
                    entries
                        .flatten()
                        .any(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
                });
                writing && has_checkpoint(out)
            }
        };
        if due {
            child.kill().unwrap();
            child.wait().unwrap();
            return false;
        }
        std::thread::sleep(Duration::from_micros(200));
    }
}

#[test]
fn a_run_killed_at_random_moments_resumes_to_the_same_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = variant(
        dir.path(),
        "paper_motor.ron",
        "crowd.ron",
        &[(
            "population: Population(robots: 1, caregivers: 1),",
            "population: Population(robots: 3000, caregivers: 300),",
        )],
    );
    let run_args = |out: &Path| -> Vec<String> {
        let args = [
            "run",
            s(&scenario),
            "--reps",
            "1",
            "--checkpoint-every",
            "20",
        ];
        let mut args: Vec<String> = args.map(String::from).to_vec();
        args.extend(["--out".into(), s(out).into()]);
        args
    };
    let reference = dir.path().join("reference");
    let started = Instant::now();
    let args = run_args(&reference);
    ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    let whole = started.elapsed();
    // A generator of the test's own (xorshift), so that the moments are drawn alike on
    // every machine.
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut fraction = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state % 1000) as f64 / 1000.0
    };
    for trial in 0..4 {
        let out = dir.path().join(format!("killed{trial}"));
        let fresh = run_args(&out);
        let fresh: Vec<&str> = fresh.iter().map(String::as_str).collect();
        let forced = [&fresh[..], &["--force"]].concat();
        // Trial 0 is killed while a checkpoint is being written; the others at random.
        let mut moment = || (trial > 0).then(|| whole.mul_f64(0.9 * fraction()));
        let mut delay = moment();
        let mut finished = run_and_kill(&fresh, &out, delay);
        // A run faster than the reference (on a machine less busy than it was) may end
        // before its moment: it is run again and killed sooner.
        for _ in 0..6 {
            if !finished {
                break;
            }
            delay = delay.map(|d| d / 2);
            finished = run_and_kill(&forced, &out, delay);
        }
        assert!(
            !finished,
            "trial {trial}: the run always ended before it could be killed"
        );
        // The resumed run is killed once more, then left to finish.
        let mut kills = 1;
        while !finished {
            let next: Vec<&str> = if has_checkpoint(&out) {
                vec!["resume", s(&out)]
            } else {
                // Killed before its first checkpoint: nothing to resume, so run again.
                forced.clone()
            };
            finished = if kills > 0 {
                kills -= 1;
                run_and_kill(&next, &out, moment())
            } else {
                ok(&next);
                true
            };
        }
        assert_same_outputs(&reference, &out);
    }
}

/// Runs `motorlex ARGS` with files limited to `blocks` 512-byte blocks (a full disk, as the
/// process meets it: writes past the limit fail with EFBIG).
fn with_file_limit(blocks: u32, args: &[&str]) -> Output {
    Command::new("sh")
        .arg("-c")
        .arg(format!(
            "ulimit -f {blocks}; trap '' XFSZ; exec \"$0\" \"$@\""
        ))
        .arg(env!("CARGO_BIN_EXE_motorlex"))
        .args(args)
        .output()
        .expect("sh runs")
}

#[test]
fn a_full_disk_fails_the_run_as_the_machines_fault_and_leaves_no_summary() {
    let dir = tempfile::tempdir().unwrap();
    for (blocks, file, replay) in [
        (4, "checkpoint/.step-0000000050.bin.tmp", "--replay=0"),
        (30, ".replay.html.tmp", "--replay=0"),
        (30, "reward.svg", "--no-replay"),
    ] {
        let out = dir.path().join(format!("out{blocks}{replay}"));
        let run = with_file_limit(
            blocks,
            &[
                "run",
                "scenarios/paper_control.ron",
                "--reps",
                "2",
                "--out",
                s(&out),
                "--checkpoint-every",
                "50",
                replay,
            ],
        );
        let stderr = text(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains(file) && stderr.contains("File too large"),
            "{stderr:?} should name {file}"
        );
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(
            !out.join("summary.json").exists(),
            "no summary claims the run"
        );
        assert!(
            !out.join(file).exists() || !file.ends_with(".tmp"),
            "no temporary file left"
        );
    }
}
