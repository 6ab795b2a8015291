//! How users pin their own scenario's behaviour: `motorlex snapshot` prints one repetition's
//! world state after some steps, and an insta snapshot (or a plain diff) keeps it. Copy this
//! file, point it at your scenario, and `cargo insta review` the first run.

use motorlex::world::WorldState;
use std::process::{Command, Output};

fn snapshot(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_motorlex"))
        .arg("snapshot")
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(out: &Output) -> String {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

#[test]
fn paper_control_after_20_iterations() {
    let ron = stdout(&snapshot(&["scenarios/paper_control.ron", "--at", "20"]));
    insta::assert_snapshot!(ron);
}

#[test]
fn json_holds_the_same_state_as_ron() {
    let args = ["scenarios/paper_vocabulary.ron", "--at", "75", "--rep", "3"];
    let condition = ["--condition", "words_and_actions"];
    let ron = stdout(&snapshot(&[&args[..], &condition[..]].concat()));
    let json = stdout(&snapshot(
        &[&args[..], &condition[..], &["--format", "json"]].concat(),
    ));
    let (a, b): (WorldState, WorldState) = (
        ron::from_str(&ron).unwrap(),
        serde_json::from_str(&json).unwrap(),
    );
    assert_eq!(a, b);
    assert_eq!(a.clock.0, 75);
    assert!(a.robots.iter().all(|r| r.id.rep == 3));
    let other = stdout(&snapshot(&args));
    assert_ne!(
        other, ron,
        "the first condition, words only, is another world"
    );
}

#[test]
fn a_snapshot_past_the_run_or_of_what_is_not_there_is_refused() {
    for (args, words) in [
        (
            &["--at", "301"][..],
            "--at 301: the scenario has 300 iterations",
        ),
        (
            &["--at", "5", "--rep", "20"],
            "--rep 20: the scenario has repetitions 0 to 19",
        ),
        (
            &["--at", "5", "--condition", "nope"],
            "the scenario's conditions are words_only",
        ),
    ] {
        let out = snapshot(&[&["scenarios/paper_control.ron"][..], args].concat());
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(words), "{stderr:?} should say {words:?}");
    }
}
