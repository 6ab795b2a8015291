//! Helpers the command-line tests share (each test binary uses a part of them).
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::Path;
use std::process::{Command, Output};

/// Runs the `motorlex` binary with `args`.
pub fn motorlex(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_motorlex"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Bytes as text, for messages.
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Runs `run SCENARIO FLAGS --out OUT` and asserts that it succeeds.
pub fn run_into(scenario: &str, flags: &[&str], out: &Path) {
    let mut args = vec!["run", scenario];
    args.extend_from_slice(flags);
    args.extend(["--out", out.to_str().expect("a UTF-8 path")]);
    let run = motorlex(&args);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
}

/// Where a `replay.html` page holds its data: the byte range of the JSON in its
/// `replay-data` script element.
pub fn replay_json(page: &str) -> std::ops::Range<usize> {
    let open = "id=\"replay-data\">";
    let start = page.find(open).expect("the replay's data") + open.len();
    let end = start
        + page[start..]
            .find("</script>")
            .expect("the end of its data");
    start..end
}

/// An error message without the memory the machine has left, which may move between two
/// commands run one after the other.
pub fn without_free_memory(message: &str) -> &str {
    message
        .find("and this machine has")
        .map_or(message, |at| &message[..at])
}

/// The text of the bundled scenario `scenarios/FILE` with every `(from, to)` of `edits` made,
/// each of which must occur exactly once.
pub fn edited(file: &str, edits: &[(&str, &str)]) -> String {
    let mut src = std::fs::read_to_string(format!("scenarios/{file}")).expect("a bundled file");
    for (from, to) in edits {
        assert_eq!(
            src.matches(from).count(),
            1,
            "{file}: {from:?} must occur once"
        );
        src = src.replace(from, to);
    }
    src
}

/// The output files of a run folder (not its checkpoints), by name; without the command line
/// in `provenance.json` and `report.html`, which names the folder and the flags.
pub fn outputs(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap())
        .filter(|e| e.file_type().unwrap().is_file())
        .map(|e| {
            let name = e.file_name().into_string().unwrap();
            let mut bytes = std::fs::read(e.path()).unwrap();
            if name == "provenance.json" {
                let mut p: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                assert!(p["command"].is_array(), "{p}");
                p["command"] = serde_json::Value::Null;
                bytes = p.to_string().into_bytes();
            } else if name == "report.html" {
                let page = text(&bytes);
                let command = page
                    .find("<td>command line</td>")
                    .expect("the command line");
                bytes = page.as_bytes()[..command].to_vec();
            } else if name == "replay.html" {
                let page = text(&bytes);
                let json = replay_json(&page);
                let mut data: serde_json::Value =
                    serde_json::from_str(&page[json.clone()]).unwrap();
                assert!(data["provenance"]["command"].is_array());
                data["provenance"]["command"] = serde_json::Value::Null;
                bytes = format!("{}{data}{}", &page[..json.start], &page[json.end..]).into_bytes();
            }
            (name, bytes)
        })
        .collect()
}

/// Asserts that two run folders hold the same output files, byte for byte but for the
/// command line (see [`outputs`]).
pub fn assert_same_outputs(expected: &Path, got: &Path) {
    let (a, b) = (outputs(expected), outputs(got));
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the same files"
    );
    for (name, bytes) in &a {
        assert!(
            *bytes == b[name],
            "{name} differs between {} and {}",
            expected.display(),
            got.display()
        );
    }
}

/// Every robot's line in `runs.jsonl`, with its point and condition, sorted: a run's log
/// groups robots by world, and worlds are dealt by thread count, shard and rank.
pub fn robots_logged(dir: &Path) -> Vec<String> {
    let log = std::fs::read_to_string(dir.join("runs.jsonl")).unwrap();
    let mut robots: Vec<String> = log
        .lines()
        .flat_map(|line| {
            let world: serde_json::Value = serde_json::from_str(line).unwrap();
            let at = format!("{} {}", world["parameters"], world["condition"]);
            let robots = world["robots"].as_array().unwrap().clone();
            robots.into_iter().map(move |r| format!("{at} {r}"))
        })
        .collect();
    robots.sort();
    robots
}
