//! The command line as users meet it: outputs, determinism across thread counts, and every
//! kind of bad input (exit code 2, `PATH:LINE:COL: message`, no panic, no output folder).

mod common;

use common::{motorlex, text, without_free_memory};

use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs `run SCENARIO FLAGS --out OUT`, asserts that it succeeds, and returns its
/// `summary.json`.
fn run_summary(scenario: &Path, flags: &[&str], out: &Path) -> Vec<u8> {
    let mut args = vec!["run", scenario.to_str().unwrap()];
    args.extend_from_slice(flags);
    args.extend(["--out", out.to_str().unwrap()]);
    let run = motorlex(&args);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    std::fs::read(out.join("summary.json")).unwrap()
}

/// A bundled scenario's text: its robot is the bundled body, named without a path, so that
/// the text can be written anywhere.
fn bundled(file: &str) -> String {
    let text = std::fs::read_to_string(file).unwrap();
    assert!(
        text.contains("body: \"reachy_arm\","),
        "{file} names the bundled body"
    );
    text
}

/// The paper's control scenario with `from` replaced by `to` (exactly once), written to `dir`.
fn variant(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let src = bundled("scenarios/paper_control.ron");
    assert_eq!(src.matches(from).count(), 1, "{from:?} must occur once");
    let path = dir.join(name);
    std::fs::write(&path, src.replace(from, to)).unwrap();
    path
}

/// Runs `run` on a broken scenario; asserts the failure is clean and points at `line:col`.
fn assert_rejected(scenario: &Path, line_col: &str, words: &str) {
    let out_dir = scenario.with_extension("out");
    let out = motorlex(&[
        "run",
        scenario.to_str().unwrap(),
        "--out",
        out_dir.to_str().unwrap(),
    ]);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    let expected = format!("{}:{line_col}: ", scenario.display());
    assert!(
        stderr.starts_with(&expected),
        "expected {expected:?}, got {stderr:?}"
    );
    assert!(
        stderr.contains(words),
        "{stderr:?} should mention {words:?}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out_dir.exists(), "no output folder for bad input");
    let check = motorlex(&["check", scenario.to_str().unwrap()]);
    assert_eq!(check.status.code(), Some(2));
    assert_eq!(
        without_free_memory(&text(&check.stderr)),
        without_free_memory(&stderr)
    );
}

#[test]
fn syntax_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "syntax.ron",
        "    window: 50,\n",
        "    window: 50\n",
    );
    assert_rejected(&path, "10:5", "Expected comma");
}

#[test]
fn unknown_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "unknown.ron",
        "(name: \"cup\",    affords",
        "(name: \"cup\", colour: 3, affords",
    );
    assert_rejected(&path, "14:29", "`colour`");
}

#[test]
fn missing_required_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(dir.path(), "missing.ron", "    iterations: 300,\n", "");
    assert_rejected(&path, "56:1", "missing field named `iterations`");
}

#[test]
fn a_camera_link_the_body_lacks() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "eyes.ron",
        "(\"left_camera\", \"right_camera\")",
        "(\"left_eye\", \"right_camera\")",
    );
    assert_rejected(&path, "27:18", "no camera link \"left_eye\"");
}

#[test]
fn an_antenna_joint_the_body_lacks() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "antennas.ron",
        "(\"l_antenna_joint\", \"r_antenna_joint\")",
        "(\"l_antenna_joint\", \"r_ear\")",
    );
    assert_rejected(&path, "29:19", "no joint \"l_antenna_joint\" or \"r_ear\"");
}

#[test]
fn bad_dynamics() {
    let dir = tempfile::tempdir().unwrap();
    for (from, to, at, words) in [
        ("dt: 0.01,", "dt: -0.01,", "33:17", "dt must be positive"),
        (
            "gripper: (-0.6, 0.3)",
            "gripper: (0.3, 0.3)",
            "43:22",
            "two different angles",
        ),
    ] {
        let src = bundled("scenarios/paper_motor.ron");
        assert_eq!(src.matches(from).count(), 1, "{from}");
        let path = dir
            .path()
            .join(format!("dynamics_{}.ron", at.replace(':', "_")));
        std::fs::write(&path, src.replace(from, to)).unwrap();
        assert_rejected(&path, at, words);
    }
}

#[test]
fn robots_born_with_more_proto_words_than_there_are() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(dir.path(), "babbles.ron", "babbles: 0,", "babbles: 11,");
    assert_rejected(
        &path,
        "31:18",
        "babbles draws each robot's proto-words from the 10 in proto_words, not 11",
    );
}

#[test]
fn a_name_listed_twice() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "twice.ron",
        "\"waba\", \"wama\"]",
        "\"waba\", \"wada\"]",
    );
    assert_rejected(&path, "11:91", "proto-word \"wada\" is listed twice");
    let path = variant(
        dir.path(),
        "twice_object.ron",
        "Object(name: \"orange\"",
        "Object(name: \"apple\"",
    );
    assert_rejected(&path, "17:22", "object \"apple\" is listed twice");
}

#[test]
fn object_affording_an_unknown_need() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "need.ron",
        "affords: \"hunger\",  features: [0.90",
        "affords: \"sleep\", features: [0.90",
    );
    assert_rejected(&path, "16:41", "\"sleep\", which is not a need");
}

#[test]
fn zero_and_negative_reps() {
    let dir = tempfile::tempdir().unwrap();
    let zero = variant(dir.path(), "zero.ron", "reps: 20", "reps: 0");
    assert_rejected(&zero, "7:11", "reps must be");
    let negative = variant(dir.path(), "negative.ron", "reps: 20", "reps: -3");
    assert_rejected(&negative, "7:11", "not -3");
}

#[test]
fn a_run_too_large_to_count_is_located() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "huge.ron",
        "population: Population(robots: 1, caregivers: 1),",
        "population: Population(robots: 4000000000, caregivers: 1),",
    );
    let path = {
        let text = std::fs::read_to_string(&path).unwrap();
        let text = text.replace("reps: 20", "reps: 1000000");
        std::fs::write(
            &path,
            text.replace("iterations: 300", "iterations: 10000000"),
        )
        .unwrap();
        path
    };
    assert_rejected(&path, "21:36", "more robot-iterations than can be counted");
}

#[test]
fn a_run_that_would_not_fit_in_memory_is_refused_before_it_starts() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(
        dir.path(),
        "billion.ron",
        "population: Population(robots: 1, caregivers: 1),",
        "population: Population(robots: 1000000000, caregivers: 100000),",
    );
    // About 3 TB: more than any machine this runs on has.
    assert_rejected(&path, "21:36", "the run would need about");
    let check = motorlex(&["check", "scenarios/population_100k.ron"]);
    let stdout = text(&check.stdout);
    assert!(
        stdout.contains("memory: about")
            && stdout.contains("100000 robots in the worlds held at once"),
        "{stdout}"
    );
}

#[test]
fn an_object_far_out_of_reach_is_judged_at_once() {
    let dir = tempfile::tempdir().unwrap();
    for z in ["1000.0", "1e30"] {
        let path = variant(
            dir.path(),
            &format!("far{z}.ron"),
            "position: (0.40, -0.05, 0.90)",
            &format!("position: (0.40, -0.05, {z})"),
        );
        // Before, 1000 m took 27 s and 1e30 m did not end: a deadline, not a timing.
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_motorlex"))
            .args(["check", path.to_str().unwrap()])
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
        while child.try_wait().unwrap().is_none() {
            if std::time::Instant::now() > deadline {
                child.kill().unwrap();
                panic!("check of an object at z = {z} m did not end within 60 s");
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(0));
        assert!(
            text(&out.stdout).contains("bear (out of reach)"),
            "{}",
            text(&out.stdout)
        );
    }
}

#[test]
fn a_named_pipe_or_a_device_is_not_read() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("pipe.ron");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    for path in [fifo.to_str().unwrap(), "/dev/zero"] {
        // Opening a pipe would wait for a writer, reading /dev/zero would never end.
        let out = motorlex(&["check", path]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(
            stderr.contains(&format!(
                "{path}:1:1: cannot read the scenario: not a regular file"
            )),
            "{stderr}"
        );
    }
}

#[test]
fn window_larger_than_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(dir.path(), "window.ron", "window: 50", "window: 500");
    assert_rejected(
        &path,
        "9:13",
        "window must be between 1 and iterations (300)",
    );
}

#[test]
fn empty_vocabulary() {
    let dir = tempfile::tempdir().unwrap();
    let src = bundled("scenarios/paper_control.ron");
    let start = src.find("proto_words: [").unwrap() + "proto_words: [".len();
    let end = start + src[start..].find(']').unwrap();
    let path = variant(dir.path(), "empty.ron", &src[start - 1..=end], "[]");
    assert_rejected(&path, "11:18", "vocabulary is empty");
}

#[test]
fn file_that_does_not_exist() {
    let dir = tempfile::tempdir().unwrap();
    assert_rejected(
        &dir.path().join("nothing.ron"),
        "1:1",
        "cannot read the scenario",
    );
}

#[test]
fn several_problems_are_all_reported() {
    let dir = tempfile::tempdir().unwrap();
    let path = variant(dir.path(), "two.ron", "window: 50", "window: 0");
    let src = std::fs::read_to_string(&path)
        .unwrap()
        .replace("epsilon: 0.0", "epsilon: 2.0");
    std::fs::write(&path, src).unwrap();
    let out = motorlex(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(
        text(&out.stderr).lines().count(),
        2,
        "{}",
        text(&out.stderr)
    );
}

#[test]
fn bad_flags() {
    for args in [
        &["run", "scenarios/paper_control.ron", "--bogus"][..],
        &["run", "scenarios/paper_control.ron", "--reps", "0"],
        &["run", "scenarios/paper_control.ron", "--reps", "-2"],
        &["run", "scenarios/paper_control.ron", "--threads", "0"],
        &["run", "scenarios/paper_control.ron", "--reps", "2000000"],
        &[
            "run",
            "scenarios/paper_control.ron",
            "--checkpoint-every",
            "0",
        ],
        &[
            "run",
            "scenarios/paper_control.ron",
            "--checkpoint-keep",
            "some",
        ],
        &[
            "run",
            "scenarios/paper_control.ron",
            "--checkpoint-format",
            "xml",
        ],
        &["resume"],
        &["fork", "runs/x", "--out", "y"],
        &["snapshot", "scenarios/paper_control.ron"],
        &["run", "scenarios/paper_control.ron", "--physics", "wobbly"],
        &["run"],
        &["fly"],
    ] {
        let out = motorlex(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            text(&out.stderr)
        );
        assert!(!text(&out.stderr).contains("panicked"));
    }
}

#[test]
fn an_output_folder_that_is_a_file() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("taken");
    std::fs::write(&file, "not a folder").unwrap();
    let out = motorlex(&[
        "run",
        "scenarios/paper_control.ron",
        "--out",
        file.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains("cannot use") && stderr.contains("as the output folder"),
        "{stderr}"
    );
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
}

#[test]
fn an_earlier_runs_folder_is_written_over_only_with_force() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("summary.json"), "{\"stale\": true}").unwrap();
    let args = [
        "run",
        "scenarios/paper_control.ron",
        "--reps",
        "2",
        "--out",
        dir.path().to_str().unwrap(),
    ];
    let refused = motorlex(&args);
    let stderr = text(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("holds an earlier run (summary.json)") && stderr.contains("--force"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("summary.json")).unwrap(),
        "{\"stale\": true}",
        "a refused run leaves the folder as it was"
    );
    let forced = motorlex(&[&args[..], &["--force"]].concat());
    assert_eq!(forced.status.code(), Some(0), "{}", text(&forced.stderr));
    let summary = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    assert!(summary.contains("\"schema\": 1") && !summary.contains("stale"));
}

#[test]
fn every_bundled_scenario_checks() {
    let mut files: Vec<PathBuf> = std::fs::read_dir("scenarios")
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 8, "{files:?}");
    for file in files {
        let out = motorlex(&["check", file.to_str().unwrap()]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}: {}",
            file.display(),
            text(&out.stderr)
        );
    }
}

#[test]
fn check_describes_the_run() {
    let out = motorlex(&["check", "scenarios/paper_vocabulary.ron"]);
    assert_eq!(out.status.code(), Some(0));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("condition words_only: gestures [], phases 1..300"),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "condition words_and_actions: gestures [point, hold, give, take], phases 1..70, 71..300"
        ),
        "{stdout}"
    );
    assert!(stdout.contains("12000 robot-iterations in all"), "{stdout}");
    assert!(stdout.contains("; 10 proto-words;"), "{stdout}");
    let own = motorlex(&["check", "scenarios/population_own_words.ron"]);
    assert_eq!(own.status.code(), Some(0));
    assert!(
        text(&own.stdout).contains("; each robot born with 3 of 6 proto-words;"),
        "{}",
        text(&own.stdout)
    );
}

#[test]
fn run_writes_its_files_and_is_identical_across_thread_counts() {
    let dir = tempfile::tempdir().unwrap();
    let (one, two) = (dir.path().join("one"), dir.path().join("two"));
    for (threads, out) in [("1", &one), ("2", &two)] {
        let run = motorlex(&[
            "run",
            "scenarios/paper_motor.ron",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
        let stdout = text(&run.stdout);
        assert!(stdout.contains("phase 71..300: converges at"), "{stdout}");
        assert!(
            stdout.contains("thirst, caregiver absent"),
            "the Q-table is printed: {stdout}"
        );
        // 6,000 robot-iterations take well under a second: the rate is in a unit that shows
        // it, not 0.0 millions.
        let timing = stdout
            .lines()
            .find(|l| l.starts_with("6000 robot-iterations in "))
            .unwrap_or_else(|| panic!("{stdout}"));
        let rate = &timing[timing.find('(').unwrap() + 1..timing.find(')').unwrap()];
        let (number, unit) = rate.split_once([' ', '/']).unwrap();
        assert!(number.parse::<f64>().unwrap() >= 1.0, "{timing}");
        assert!(["M/s", "k/s", "s"].contains(&unit), "{timing}");
    }
    let a = std::fs::read(one.join("summary.json")).unwrap();
    assert_eq!(
        a,
        std::fs::read(two.join("summary.json")).unwrap(),
        "summary.json differs by thread count"
    );
    assert_eq!(
        std::fs::read(one.join("curves.csv")).unwrap(),
        std::fs::read(two.join("curves.csv")).unwrap()
    );

    let summary: serde_json::Value = serde_json::from_slice(&a).unwrap();
    assert_eq!(summary["schema"], 1);
    assert_eq!(summary["scenario"], "paper_motor");
    assert_eq!(
        (summary["seed"].as_u64(), summary["reps"].as_u64()),
        (Some(1), Some(20))
    );
    let condition = &summary["conditions"][0];
    assert_eq!(condition["reward_curve"].as_array().unwrap().len(), 300);
    assert_eq!(condition["convergence"][1]["phase_start"], 71);
    assert_eq!(
        condition["vocabulary"]["total"]["per_rep"]
            .as_array()
            .unwrap()
            .len(),
        20
    );
    let first_context = condition["qtable"]["contexts"][0]["label"]
        .as_str()
        .unwrap();
    assert!(
        first_context.ends_with(", caregiver present"),
        "{first_context}"
    );

    let csv = std::fs::read_to_string(one.join("curves.csv")).unwrap();
    assert_eq!(
        csv.lines().next(),
        Some("condition,iteration,reward_ma_mean,reward_ma_sd")
    );
    assert_eq!(csv.lines().count(), 301);
    assert!(
        csv.lines()
            .nth(300)
            .unwrap()
            .starts_with("words_and_actions,300,")
    );
    let svg = std::fs::read_to_string(one.join("reward.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("words_and_actions"));
    assert!(!one.join(".summary.json.tmp").exists());
}

/// Mean reward over the last 100 iterations of the words-and-actions condition, from a
/// `paper_motor` run with `extra` flags and `scenario` (default: the bundled file).
fn late_reward(dir: &Path, scenario: &Path, extra: &[&str]) -> f64 {
    let stem = scenario.file_stem().unwrap().to_str().unwrap();
    let out = dir.join(format!("{stem}{}", extra.join("_")));
    let mut args = vec![
        "run",
        scenario.to_str().unwrap(),
        "--reps",
        "4",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let run = motorlex(&args);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let curve: Vec<f64> = summary["conditions"][0]["reward_curve"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    curve[curve.len() - 100..].iter().sum::<f64>() / 100.0
}

#[test]
fn dynamic_physics_decides_whether_a_grasp_holds() {
    let dir = tempfile::tempdir().unwrap();
    let motor = Path::new("scenarios/paper_motor.ron");
    let kinematic = late_reward(dir.path(), motor, &[]);
    let dynamic = late_reward(dir.path(), motor, &["--physics", "dynamic"]);
    assert!(kinematic > 0.5 && dynamic > 0.5, "{kinematic} {dynamic}");
    // A gripper that must close within 0.1 mm of an object's centre never holds one: alone,
    // the robot's takes fail, but only where physics decides them.
    let slippery = dir.path().join("slippery.ron");
    let text =
        bundled("scenarios/paper_motor.ron").replace("grasp_radius: 0.05", "grasp_radius: 0.0001");
    std::fs::write(&slippery, text).unwrap();
    assert_eq!(late_reward(dir.path(), &slippery, &[]), kinematic);
    let failing = late_reward(dir.path(), &slippery, &["--physics", "dynamic"]);
    assert!(failing < 0.0, "takes should fail: late reward {failing}");
}

#[test]
fn flags_override_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let run = motorlex(&[
        "run",
        "scenarios/paper_control.ron",
        "--reps",
        "3",
        "--seed",
        "9",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(
        (summary["seed"].as_u64(), summary["reps"].as_u64()),
        (Some(9), Some(3))
    );
}

#[test]
fn a_large_world_is_identical_across_thread_counts() {
    // 5,000 robots in one world: past the size where per-robot systems run in parallel.
    const { assert!(5_000 >= motorlex::experiment::PARALLEL_ROBOTS) };
    let dir = tempfile::tempdir().unwrap();
    let src = bundled("scenarios/population_100k.ron")
        .replace(
            "robots: 100000, caregivers: 10000",
            "robots: 5000, caregivers: 500",
        )
        .replace("iterations: 300,", "iterations: 100,")
        .replace("window: 50,", "window: 20,");
    let scenario = dir.path().join("population_5k.ron");
    std::fs::write(&scenario, src).unwrap();
    let mut summaries = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.path().join(threads);
        summaries.push(run_summary(&scenario, &["--threads", threads], &out));
    }
    assert_eq!(
        summaries[0], summaries[1],
        "summary.json differs by thread count"
    );
    let summary: serde_json::Value = serde_json::from_slice(&summaries[0]).unwrap();
    assert_eq!(
        summary["conditions"][0]["vocabulary"]["total"]["per_rep"]
            .as_array()
            .unwrap()
            .len(),
        5000
    );
}

#[test]
fn a_sweep_reports_every_grid_point_and_streams_its_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("load");
    let run = motorlex(&[
        "run",
        "scenarios/population_caregiver_load.ron",
        "--reps",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let points = summary["points"].as_array().unwrap();
    let ks: Vec<f64> = points
        .iter()
        .map(|p| {
            p["parameters"]["population.robots_per_caregiver"]
                .as_f64()
                .unwrap()
        })
        .collect();
    assert_eq!(ks, [1.0, 2.0, 5.0, 10.0, 20.0]);
    for p in points {
        assert_eq!(p["conditions"].as_array().unwrap().len(), 2);
        assert_eq!(p["conditions"][0]["population"]["robots"], 40);
        assert!(
            p["tests"]
                .as_array()
                .unwrap()
                .iter()
                .any(|t| t["metric"] == "vocabulary.total")
        );
    }
    assert_eq!(
        summary["conditions"].as_array().unwrap().len(),
        0,
        "with a sweep, results are per point"
    );
    // Loaded caregivers: robots wait more as a caregiver attends more of them.
    let waits: Vec<f64> = points
        .iter()
        .map(|p| {
            p["conditions"][0]["population"]["waits"]["mean"]
                .as_f64()
                .unwrap()
        })
        .collect();
    assert!(waits.windows(2).all(|w| w[0] < w[1]), "waits {waits:?}");

    let runs = std::fs::read_to_string(out.join("runs.jsonl")).unwrap();
    let lines: Vec<serde_json::Value> = runs
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    let robots: usize = lines
        .iter()
        .map(|l| l["robots"].as_array().unwrap().len())
        .sum();
    assert_eq!(
        robots,
        5 * 2 * 2 * 20,
        "every robot of every point, condition and rep"
    );
    let steps = lines[0]["robots"][0]["steps"].as_str().unwrap();
    assert_eq!(steps.len(), 300);
    assert!(steps.chars().all(|c| "abcABC".contains(c)));

    // Phases whose mean curve never settles say so in words.
    let stdout = text(&run.stdout);
    let unconverged = points
        .iter()
        .flat_map(|p| p["conditions"].as_array().unwrap())
        .flat_map(|c| c["convergence"].as_array().unwrap())
        .filter(|phase| phase["iteration"].is_null())
        .count();
    assert_eq!(
        stdout.matches(": does not converge; ").count(),
        unconverged,
        "{stdout}"
    );
    assert!(!stdout.contains("at never"), "{stdout}");

    let csv = std::fs::read_to_string(out.join("curves.csv")).unwrap();
    assert!(csv.contains("\nwords_only[population.robots_per_caregiver=20],300,"));
    assert_eq!(csv.lines().count(), 1 + 5 * 2 * 300);
    let table = std::fs::read_to_string(out.join("robots.csv")).unwrap();
    assert_eq!(table.lines().count(), 1 + 5 * 2 * 2 * 20);
}

#[test]
fn a_bad_sweep_field_is_located() {
    let dir = tempfile::tempdir().unwrap();
    let src = bundled("scenarios/population_caregiver_load.ron").replace(
        "\"population.robots_per_caregiver\"",
        "\"population.colour\"",
    );
    let path = dir.path().join("sweep.ron");
    std::fs::write(&path, src).unwrap();
    let out = motorlex(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = text(&out.stderr);
    assert!(
        stderr.starts_with(&format!("{}:", path.display()))
            && stderr.contains("\"population.colour\" cannot be swept"),
        "{stderr}"
    );
    let bad_value = bundled("scenarios/population_caregiver_load.ron")
        .replace("values: [1, 2, 5, 10, 20]", "values: [1, 2.5]");
    std::fs::write(&path, bad_value).unwrap();
    let out = motorlex(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("takes a whole number, not 2.5"),
        "{}",
        text(&out.stderr)
    );
    // Each axis replaces the load sweep's; the message follows `PATH:`.
    for (axis, message) in [
        (
            "field: \"population.memory\", values: [Shared, Sharde]",
            "67:59: population.memory takes one of Shared, PerRobot, not Sharde",
        ),
        (
            "field: \"population.memory\", values: [Shared, (1, 2)]",
            "67:64: a sweep value is a number",
        ),
        (
            "field: \"robot.babbles\", values: [3, 11]",
            "34:18: at sweep point robot.babbles = 11: babbles draws",
        ),
        (
            "field: \"verb_model.hidden\", values: [16]",
            "67:21: \"verb_model.hidden\" is swept, but the scenario has no verb_model",
        ),
    ] {
        let bad = bundled("scenarios/population_caregiver_load.ron").replace(
            "field: \"population.robots_per_caregiver\", values: [1, 2, 5, 10, 20]",
            axis,
        );
        std::fs::write(&path, bad).unwrap();
        let out = motorlex(&["check", path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            text(&out.stderr).starts_with(&format!("{}:{message}", path.display())),
            "{}",
            text(&out.stderr)
        );
    }
}

#[test]
fn a_verb_model_sweep_reports_each_points_measures() {
    let dir = tempfile::tempdir().unwrap();
    let src = bundled("scenarios/verbs_sensitivity.ron")
        .replace("reps: 20", "reps: 1")
        .replace("values: [16, 32, 64]", "values: [8]")
        .replace("values: [500, 2000]", "values: [20, 300]");
    let path = dir.path().join("verbs.ron");
    std::fs::write(&path, src).unwrap();
    let out = dir.path().join("out");
    let run = motorlex(&[
        "run",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let stdout = text(&run.stdout);
    for epochs in [20, 300] {
        let block = format!("== verb_model.hidden = 8, verb_model.epochs = {epochs}\n");
        let at = stdout
            .find(&block)
            .unwrap_or_else(|| panic!("{block:?} in {stdout}"));
        assert!(
            stdout[at..].contains("  verb model: error "),
            "each point prints its verb model's measures: {stdout}"
        );
    }
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    let errors: Vec<f64> = summary["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            p["conditions"][0]["verb_model"]["trained_error_m"]
                .as_f64()
                .unwrap()
        })
        .collect();
    assert_eq!(errors.len(), 2);
    assert!(
        errors[1] < errors[0] / 2.0,
        "more training steps, closer trained commands: {errors:?}"
    );
}

#[test]
fn a_sweep_cut_short_leaves_its_finished_runs_and_no_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("cut");
    let mut child = Command::new(env!("CARGO_BIN_EXE_motorlex"))
        .args([
            "run",
            "scenarios/population_caregiver_load.ron",
            "--reps",
            "40",
            "--threads",
            "1",
        ])
        .args(["--out", out.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let runs = out.join("runs.jsonl");
    let started = std::time::Instant::now();
    while std::fs::read_to_string(&runs).map_or(0, |s| s.lines().count()) < 2 {
        assert!(
            started.elapsed().as_secs() < 120,
            "no finished run appeared"
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it could be cut"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // SIGINT, as Ctrl-C sends it.
    Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    let status = child.wait().unwrap();
    assert!(!status.success());
    assert!(
        !out.join("summary.json").exists(),
        "a cut run never claims completeness"
    );
    let text = std::fs::read_to_string(&runs).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Every line but possibly a last one cut mid-write is a whole finished world.
    for line in &lines[..lines.len() - 1] {
        let run: serde_json::Value = serde_json::from_str(line).unwrap();
        assert!(run["robots"].as_array().is_some_and(|r| !r.is_empty()));
    }
}

#[test]
fn robot_prints_the_chains_of_a_description() {
    let out = motorlex(&["robot", "assets/reachy_arm.urdf"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("chain to right_tip (7 movable joints)"),
        "{stdout}"
    );
    assert!(
        stdout.contains(
            "r_elbow_pitch            Revolute axis (0.000, 1.000, 0.000) limits -2.182 .. 0.000"
        ),
        "{stdout}"
    );
    assert!(
        stdout.contains("tip at zero pose: (0.0000, -0.2020, 0.3525) m"),
        "{stdout}"
    );
    assert!(
        stdout.contains("reach from r_shoulder_pitch: 0.6476 m"),
        "{stdout}"
    );
}

#[test]
fn a_broken_robot_description_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let arm = std::fs::read_to_string("assets/reachy_arm.urdf").unwrap();
    let cases = [
        (
            "malformed.urdf",
            arm.replace("</robot>", ""),
            "not a valid URDF",
        ),
        (
            "unknown.urdf",
            arm.replace("<child link=\"right_tip\"/>", "<child link=\"hand\"/>"),
            "refers to link \"hand\"",
        ),
        (
            "loop.urdf",
            arm.replace(
                "<parent link=\"r_gripper_thumb\"/>\n    <child link=\"right_tip\"/>",
                "<parent link=\"r_gripper_thumb\"/>\n    <child link=\"r_forearm\"/>",
            ),
            "kinematic loop",
        ),
    ];
    for (name, content, words) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        let out = motorlex(&["robot", path.to_str().unwrap()]);
        let stderr = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
        assert!(
            stderr.starts_with(&format!("{}: ", path.display())) && stderr.contains(words),
            "{name}: {stderr}"
        );
        assert!(!stderr.contains("panicked"));
    }
    let out = motorlex(&["robot", dir.path().join("none.urdf").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot read the robot description"));
}

#[test]
fn a_closed_output_pipe_ends_quietly() {
    // `motorlex run ... | head -1` closes the pipe before the summary is written.
    let dir = tempfile::tempdir().unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_motorlex"))
        .args([
            "run",
            "scenarios/paper_control.ron",
            "--reps",
            "2",
            "--out",
            dir.path().to_str().unwrap(),
        ])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    assert!(
        !text(&out.stderr).contains("panicked"),
        "{}",
        text(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(0));
    assert!(dir.path().join("summary.json").exists());
}

#[test]
fn a_scenario_names_a_body_that_must_exist() {
    let dir = tempfile::tempdir().unwrap();
    let missing = variant(
        dir.path(),
        "missing.ron",
        "\"reachy_arm\"",
        "\"bodies/nobody.urdf\"",
    );
    // A path is the user's own URDF, found next to the scenario file.
    let expected = dir.path().join("bodies/nobody.urdf");
    assert_rejected(
        &missing,
        "23:15",
        &format!("cannot read the robot description {}", expected.display()),
    );
    assert_rejected(
        &missing,
        "23:15",
        "or \"reachy_arm\" or \"reachy_short_arm\", a bundled body",
    );
    let tip = variant(
        dir.path(),
        "tip.ron",
        "arm_tip: \"right_tip\"",
        "arm_tip: \"left_tip\"",
    );
    assert_rejected(&tip, "24:18", "no link named \"left_tip\"");
    let gripper = variant(
        dir.path(),
        "gripper.ron",
        "gripper: \"r_gripper\"",
        "gripper: \"claw\"",
    );
    assert_rejected(&gripper, "25:18", "no joint named \"claw\"");
    let broken = dir.path().join("broken.urdf");
    std::fs::write(&broken, "<robot name=\"x\"><link name=\"a\">").unwrap();
    let body = format!("{:?}", broken.display().to_string());
    let src = bundled("scenarios/paper_control.ron").replace("\"reachy_arm\"", &body);
    let path = dir.path().join("broken.ron");
    std::fs::write(&path, src).unwrap();
    assert_rejected(&path, "23:15", "not a valid URDF");
}

#[test]
fn a_bundled_scenario_copied_anywhere_runs_with_the_built_in_body() {
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("my_motor.ron");
    std::fs::copy("scenarios/paper_motor.ron", &copy).unwrap();
    let mut summaries = Vec::new();
    for scenario in [Path::new("scenarios/paper_motor.ron"), copy.as_path()] {
        let out = dir.path().join(format!("out{}", summaries.len()));
        summaries.push(run_summary(scenario, &["--reps", "2"], &out));
    }
    assert_eq!(
        summaries[0], summaries[1],
        "the copy runs the same body as the bundled file"
    );
}

#[test]
fn a_users_own_urdf_is_found_next_to_the_scenario() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("bodies")).unwrap();
    std::fs::copy(
        "assets/reachy_arm.urdf",
        dir.path().join("bodies/my_arm.urdf"),
    )
    .unwrap();
    let path = variant(
        dir.path(),
        "mine.ron",
        "\"reachy_arm\"",
        "\"bodies/my_arm.urdf\"",
    );
    let out = motorlex(&["check", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    // A file that happens to sit where the name would be is not the bundled body: the name
    // alone never reads a file.
    let named = variant(
        dir.path(),
        "named.ron",
        "arm_tip: \"right_tip\"",
        "arm_tip: \"left_tip\"",
    );
    std::fs::write(dir.path().join("reachy_arm"), "not a URDF").unwrap();
    let stderr = text(&motorlex(&["check", named.to_str().unwrap()]).stderr);
    assert!(
        stderr.contains("the bundled body reachy_arm: ") && stderr.contains("\"left_tip\""),
        "{stderr}"
    );
}

#[test]
fn robot_takes_the_bundled_body_by_name() {
    let by_name = motorlex(&["robot", "reachy_arm"]);
    assert_eq!(by_name.status.code(), Some(0), "{}", text(&by_name.stderr));
    let by_path = motorlex(&["robot", "assets/reachy_arm.urdf"]);
    assert_eq!(text(&by_name.stdout), text(&by_path.stdout));
    assert!(text(&by_name.stdout).contains("chain to right_tip (7 movable joints)"));
}

#[test]
fn check_marks_objects_out_of_reach() {
    let dir = tempfile::tempdir().unwrap();
    let far = variant(
        dir.path(),
        "far.ron",
        "position: (0.40, -0.45, 0.90)",
        "position: (0.95, -0.45, 0.90)",
    );
    let out = motorlex(&["check", far.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("objects: cup (out of reach), milk, apple"),
        "{}",
        text(&out.stdout)
    );
}

#[test]
fn a_test_phase_needs_a_verb_model_and_the_model_sane_sizes() {
    let dir = tempfile::tempdir().unwrap();
    let anchor = "    conditions: [";
    let line = |path: &Path| {
        let text = std::fs::read_to_string(path).unwrap();
        text.lines().position(|l| l == anchor).unwrap() + 1
    };
    let lonely = variant(
        dir.path(),
        "lonely_test.ron",
        anchor,
        &format!("    test_phase: Some(TestPhase()),\n{anchor}"),
    );
    let at = format!("{}:17", line(&lonely) - 1);
    assert_rejected(&lonely, &at, "needs a verb_model");
    let tiny = variant(
        dir.path(),
        "tiny_model.ron",
        anchor,
        &format!("    verb_model: Some(VerbModel(hidden: 0)),\n{anchor}"),
    );
    let at = format!("{}:40", line(&tiny) - 1);
    assert_rejected(&tiny, &at, "hidden must be between 1 and 256");
}

#[test]
fn verb_models_are_identical_across_thread_counts_in_both_physics_modes() {
    let dir = tempfile::tempdir().unwrap();
    for physics in ["kinematic", "dynamic"] {
        let mut summaries = Vec::new();
        for threads in ["1", "2"] {
            let out = dir.path().join(format!("{physics}{threads}"));
            let flags = ["--reps", "3", "--threads", threads, "--physics", physics];
            let scenario = Path::new("scenarios/paper_verbs.ron");
            summaries.push(run_summary(scenario, &flags, &out));
        }
        assert_eq!(
            summaries[0], summaries[1],
            "{physics}: summary.json differs by thread count"
        );
        let summary: serde_json::Value = serde_json::from_slice(&summaries[0]).unwrap();
        let verbs = &summary["conditions"][0]["verb_model"];
        assert!(
            verbs["trained_error_m"].as_f64().unwrap() < 0.02,
            "{physics}: {verbs}"
        );
        assert!(verbs["commands"].as_array().unwrap().len() > 4);
    }
}

#[test]
fn the_readme_template_runs_where_it_is_copied() {
    // docs/template.ron is the README's quickstart: copied anywhere, it runs as a scenario
    // of its own, with the paper motor experiment's condition.
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("my_experiment.ron");
    std::fs::copy("docs/template.ron", &scenario).unwrap();
    let check = motorlex(&["check", scenario.to_str().unwrap()]);
    assert!(check.status.success(), "{}", text(&check.stderr));
    let summary = run_summary(&scenario, &["--reps", "3"], &dir.path().join("out"));
    let summary: serde_json::Value = serde_json::from_slice(&summary).unwrap();
    assert_eq!(summary["scenario"], "my_experiment");
    assert_eq!(summary["reps"], 3);
    assert_eq!(summary["conditions"][0]["name"], "words_and_actions");
}
