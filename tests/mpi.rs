//! `mpirun -np K motorlex run ...` (cargo feature `mpi`): the outputs of one process for
//! K = 1, 2, 3 (a sweep, repetitions, and one world cut at caregivers), also where robots
//! meet across ranks (re-dealt, or contending for a shared table), checkpoints per rank and a
//! resume on as many ranks, bad input said once, and a rank that fails (exit 1) or dies ends
//! the run.
//!
//! These tests need a build with `--features mpi` and OpenMPI's `mpirun`. Without either they
//! say on the terminal that they were skipped, and why; `.ci/run` installs OpenMPI, sets
//! `MOTORLEX_REQUIRE_MPI` (so that a skip fails) and runs
//! `cargo test --features mpi --test mpi`.

mod common;

use common::{motorlex, outputs, robots_logged, text};
use std::io::Write as _;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn s(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Whether test `test` can run; if not, says on the terminal that it is skipped and why (a
/// failure where `MOTORLEX_REQUIRE_MPI` is set).
fn can_run(test: &str) -> bool {
    let why = if !cfg!(feature = "mpi") {
        "motorlex is built without the mpi feature (cargo test --features mpi --test mpi)"
    } else if Command::new("mpirun").arg("--version").output().is_err() {
        "OpenMPI's mpirun is not installed (.ci/run installs openmpi-bin and libopenmpi-dev)"
    } else {
        return true;
    };
    assert!(
        std::env::var_os("MOTORLEX_REQUIRE_MPI").is_none(),
        "MOTORLEX_REQUIRE_MPI is set, but {why}"
    );
    // Past the test harness's capture, so that the skip shows on the terminal.
    let _ = writeln!(std::io::stderr(), "SKIPPED {test}: {why}");
    false
}

/// `mpirun -np K motorlex ARGS`, on one machine as root if need be.
fn mpirun(ranks: u32, args: &[&str]) -> Command {
    let mut command = Command::new("mpirun");
    command
        .args(["--oversubscribe", "-np", &ranks.to_string()])
        .arg(env!("CARGO_BIN_EXE_motorlex"))
        .args(args)
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .env("OMPI_MCA_btl", "self,vader")
        // No network transports: the ranks share this machine.
        .env("OMPI_MCA_pml", "ob1");
    command
}

fn ranks_run(ranks: u32, args: &[&str]) -> Output {
    mpirun(ranks, args).output().expect("mpirun starts")
}

/// `population_100k` made small, 300 robots and 30 caregivers for 100 iterations, with
/// `population` added to its population's fields.
fn small_population(population: &str) -> String {
    let text = std::fs::read_to_string("scenarios/population_100k.ron").unwrap();
    let (from, to) = (
        "population: Population(robots: 100000, caregivers: 10000)",
        format!("population: Population(robots: 300, caregivers: 30{population})"),
    );
    assert!(text.contains(from) && text.contains("iterations: 300"));
    text.replace(from, &to)
        .replace("iterations: 300", "iterations: 100")
}

/// Asserts that `out` holds the outputs of `alone` (`runs.jsonl` compared robot by robot,
/// its lines being in the order the worlds ended), `what` saying which run.
fn same_outputs(alone: &Path, out: &Path, what: &str) {
    let (mut expected, mut got) = (outputs(alone), outputs(out));
    for files in [&mut expected, &mut got] {
        files.remove("runs.jsonl");
    }
    assert_eq!(
        expected.keys().collect::<Vec<_>>(),
        got.keys().collect::<Vec<_>>()
    );
    for (name, bytes) in &expected {
        assert!(*bytes == got[name], "{what}: {name} differs");
    }
    assert_eq!(robots_logged(alone), robots_logged(out), "{what}");
}

#[test]
fn one_two_or_three_ranks_write_the_outputs_of_one_process() {
    if !can_run("one_two_or_three_ranks_write_the_outputs_of_one_process") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // One world of 300 robots and 30 caregivers: K ranks hold 30 / K caregivers each, with
    // their robots.
    let one_world = dir.path().join("one_world.ron");
    std::fs::write(&one_world, small_population("")).unwrap();
    for (scenario, reps) in [
        ("scenarios/population_memory.ron", "2"),
        ("scenarios/paper_vocabulary.ron", "5"),
        (s(&one_world), "1"),
    ] {
        let alone = dir.path().join("alone");
        let run = motorlex(&["run", scenario, "--reps", reps, "--out", s(&alone)]);
        assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
        for k in 1..=3 {
            let out = dir.path().join(format!("ranks-{k}"));
            let run = ranks_run(k, &["run", scenario, "--reps", reps, "--out", s(&out)]);
            assert_eq!(run.status.code(), Some(0), "{k}: {}", text(&run.stderr));
            let summaries = text(&run.stdout).matches("robot-iterations in").count();
            assert_eq!(summaries, 1, "{k} ranks: one summary, by rank 0");
            same_outputs(&alone, &out, &format!("{scenario}, {k} ranks"));
            std::fs::remove_dir_all(&out).unwrap();
        }
        std::fs::remove_dir_all(&alone).unwrap();
    }
}

#[test]
fn robots_that_meet_across_ranks_give_the_outputs_of_one_process() {
    if !can_run("robots_that_meet_across_ranks_give_the_outputs_of_one_process") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        // Robots re-dealt among all 30 caregivers, on one shared table: with 2 repetitions
        // on 3 ranks, rank 1 holds parts of both.
        (", pairing: Reshuffle(every: 10)", "2", 3),
        // Robots that wait for busy caregivers, re-dealt with their own tables.
        (
            ", capacity: 3, memory: PerRobot, table: PerRobot, pairing: Reshuffle(every: 7)",
            "1",
            3,
        ),
        // Re-dealt robots contending for the objects of their shared table.
        (", pairing: Reshuffle(every: 9), in_use_steps: 3", "1", 2),
    ];
    for (population, reps, ranks) in cases {
        let scenario = dir.path().join("met.ron");
        std::fs::write(&scenario, small_population(population)).unwrap();
        let alone = dir.path().join("alone");
        let args = ["run", s(&scenario), "--reps", reps];
        let run = motorlex(&[&args[..], &["--out", s(&alone)]].concat());
        assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
        let out = dir.path().join("ranks");
        let run = ranks_run(ranks, &[&args[..], &["--out", s(&out)]].concat());
        assert_eq!(
            run.status.code(),
            Some(0),
            "{population}: {}",
            text(&run.stderr)
        );
        same_outputs(&alone, &out, &format!("{population}, {ranks} ranks"));
        for folder in [&alone, &out] {
            std::fs::remove_dir_all(folder).unwrap();
        }
    }
    // Re-dealt and contested: checkpointed on 2 ranks, and resumed from step 50.
    let scenario = dir.path().join("contested.ron");
    let population = ", pairing: Reshuffle(every: 10), in_use_steps: 2";
    std::fs::write(&scenario, small_population(population)).unwrap();
    let alone = dir.path().join("alone");
    let run = motorlex(&["run", s(&scenario), "--out", s(&alone)]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let out = dir.path().join("ranks");
    let args = [
        "run",
        s(&scenario),
        "--checkpoint-every",
        "25",
        "--out",
        s(&out),
    ];
    let run = ranks_run(2, &[&args[..], &["--checkpoint-keep", "all"]].concat());
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    for folder in ["checkpoint", "ranks/1/checkpoint"] {
        for step in [75, 100] {
            std::fs::remove_file(out.join(format!("{folder}/step-{step:010}.bin"))).unwrap();
        }
    }
    std::fs::remove_file(out.join("summary.json")).unwrap();
    let resumed = ranks_run(2, &["resume", s(&out)]);
    let stderr = text(&resumed.stderr);
    assert_eq!(resumed.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("from step 50"), "{stderr}");
    same_outputs(&alone, &out, "after the resume");
}

#[test]
fn bad_input_is_said_once_and_refused_by_every_rank() {
    if !can_run("bad_input_is_said_once_and_refused_by_every_rank") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.ron");
    let src = std::fs::read_to_string("scenarios/paper_control.ron").unwrap();
    std::fs::write(&bad, src.replace("iterations: 300", "iterations: -3")).unwrap();
    let out = dir.path().join("out");
    let cases: [(&[&str], &str); 4] = [
        (
            &["run", s(&bad), "--out", s(&out)],
            "iterations must be at least 1",
        ),
        (
            &["run", "scenarios/generations_10k.ron", "--out", s(&out)],
            "2 MPI ranks share a run's repetitions, and this run has 1 (points x conditions x \
             reps), which cannot be cut at caregivers: its generations' robots are taught",
        ),
        (
            &[
                "run",
                "scenarios/paper_control.ron",
                "--reps",
                "1",
                "--out",
                s(&out),
            ],
            "this run has 1 caregiver in all its repetitions: start at most 1 rank",
        ),
        (
            &[
                "run",
                "scenarios/paper_control.ron",
                "--shard",
                "1/2",
                "--out",
                s(&out),
            ],
            "--shard: an MPI run shares its repetitions among its ranks",
        ),
    ];
    for (args, says) in cases {
        let run = ranks_run(2, args);
        let stderr = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{args:?}: {stderr}");
        assert_eq!(
            stderr.matches(says).count(),
            1,
            "{args:?}: said once: {stderr}"
        );
        assert!(!out.exists(), "{args:?}: nothing is written");
    }
}

#[test]
fn each_rank_checkpoints_and_the_run_resumes_on_as_many_ranks() {
    if !can_run("each_rank_checkpoints_and_the_run_resumes_on_as_many_ranks") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // One world cut at caregivers between the two ranks.
    let scenario = dir.path().join("one_world.ron");
    std::fs::write(&scenario, small_population("")).unwrap();
    let scenario = s(&scenario);
    let alone = dir.path().join("alone");
    let run = motorlex(&["run", scenario, "--out", s(&alone)]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let out = dir.path().join("ranks");
    let flags = ["--checkpoint-every", "25", "--checkpoint-keep", "all"];
    let mut args = vec!["run", scenario, "--out", s(&out)];
    args.extend(flags);
    let run = ranks_run(2, &args);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    // Stopped after the checkpoints of step 50: the later ones and the outputs are gone.
    for folder in ["checkpoint", "ranks/1/checkpoint"] {
        for step in [25, 50, 75, 100] {
            let path = out.join(format!("{folder}/step-{step:010}.bin"));
            assert!(path.exists(), "{}", path.display());
            if step > 50 {
                std::fs::remove_file(&path).unwrap();
            }
        }
    }
    std::fs::remove_file(out.join("summary.json")).unwrap();
    let refusals: [(Output, &str); 3] = [
        (
            ranks_run(3, &["resume", s(&out)]),
            "a run of 2 MPI ranks, resumed on 3; resume it with: mpirun -np 2",
        ),
        (
            motorlex(&["resume", s(&out)]),
            "a run of 2 MPI ranks; resume it with: mpirun -np 2 motorlex resume",
        ),
        (
            motorlex(&["merge", s(&out), "--out", s(&dir.path().join("merged"))]),
            "a whole run of 2 MPI ranks, not a shard; it ends with: mpirun -np 2 motorlex resume",
        ),
    ];
    for (run, says) in refusals {
        let stderr = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{says}: {stderr}");
        assert_eq!(stderr.matches(says).count(), 1, "said once: {stderr}");
        assert!(!out.join("summary.json").exists());
    }
    // Rank 1 with rank 0's checkpoints, then with none: refused, rank 1 named.
    let (own, aside) = (out.join("ranks/1/checkpoint"), dir.path().join("aside"));
    std::fs::rename(&own, &aside).unwrap();
    std::fs::create_dir(&own).unwrap();
    let first = out.join("checkpoint/step-0000000050.bin");
    std::fs::copy(&first, own.join("step-0000000050.bin")).unwrap();
    for says in [
        "rank 1's checkpoints are shard 1/2 of the run, not 2/2",
        "rank 1: ",
    ] {
        let run = ranks_run(2, &["resume", s(&out)]);
        let stderr = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{says}: {stderr}");
        assert!(stderr.contains(says), "{says}: {stderr}");
        assert!(!stderr.contains("resuming"), "{stderr}");
        if own.exists() {
            std::fs::remove_dir_all(&own).unwrap();
        }
    }
    std::fs::rename(&aside, &own).unwrap();
    let resumed = ranks_run(2, &["resume", s(&out)]);
    let stderr = text(&resumed.stderr);
    assert_eq!(resumed.status.code(), Some(0), "{stderr}");
    assert_eq!(stderr.matches("resuming").count(), 1, "{stderr}");
    assert!(stderr.contains("from step 50"), "{stderr}");
    // The work of both ranks after step 50: 300 robots, 50 iterations each.
    let said = text(&resumed.stdout);
    assert!(said.contains("15000 robot-iterations in"), "{said}");
    same_outputs(&alone, &out, "after the resume");
}

/// The pid of the process that mpirun (pid `parent`) started as rank `rank`, once it runs.
fn rank_pid(parent: u32, rank: u32) -> Option<u32> {
    let wanted = format!("OMPI_COMM_WORLD_RANK={rank}");
    for entry in std::fs::read_dir("/proc").ok()?.flatten() {
        let Ok(pid) = entry.file_name().to_string_lossy().parse::<u32>() else {
            continue;
        };
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
        // The parent's pid is the fourth field, after the command's closing parenthesis.
        let ppid = stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().nth(1)?.parse::<u32>().ok());
        let environ = std::fs::read(format!("/proc/{pid}/environ")).unwrap_or_default();
        let is_rank = environ.split(|&b| b == 0).any(|v| v == wanted.as_bytes());
        if ppid == Some(parent) && is_rank {
            return Some(pid);
        }
    }
    None
}

#[test]
fn a_rank_that_dies_ends_the_run_without_a_hang() {
    if !can_run("a_rank_that_dies_ends_the_run_without_a_hang") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let mut child = mpirun(
        2,
        &[
            "run",
            "scenarios/paper_motor.ron",
            "--reps",
            "100000",
            "--out",
            s(&out),
        ],
    )
    .stdout(Stdio::null())
    .stderr(Stdio::piped())
    .spawn()
    .expect("mpirun starts");
    let started = Instant::now();
    let victim = loop {
        if let Some(pid) = rank_pid(child.id(), 1) {
            break pid;
        }
        assert!(
            started.elapsed() < Duration::from_secs(60),
            "rank 1 never started"
        );
        std::thread::sleep(Duration::from_millis(100));
    };
    std::thread::sleep(Duration::from_millis(1500));
    let killed = Command::new("kill")
        .args(["-9", &victim.to_string()])
        .status();
    assert!(killed.unwrap().success());
    let ended = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if ended.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("the run hangs after rank 1 died");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let mut stderr = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut stderr).unwrap();
    // mpirun's own status for a process killed by signal 9: no process can choose one then.
    assert_eq!(status.code(), Some(128 + 9), "{stderr}");
    assert!(
        stderr.contains("rank 1"),
        "the dead rank is named: {stderr}"
    );
    assert!(!out.join("summary.json").exists());
}

#[test]
fn a_rank_that_fails_names_itself_and_ends_every_rank_with_exit_1() {
    if !can_run("a_rank_that_fails_names_itself_and_ends_every_rank_with_exit_1") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let args = [
        "run",
        "scenarios/paper_motor.ron",
        "--reps",
        "40000",
        "--checkpoint-every",
        "10",
        "--out",
        s(&out),
    ];
    // Rank 1 alone meets a full disk writing its first checkpoint (said when the run next waits
    // for the write, at the next checkpoint or at its end): its files may hold 16 MiB
    // (32,768 blocks of 512 bytes; writes past them fail with EFBIG), room for MPI's 4 MiB
    // shared-memory segment but not for its 20,000 robots' state (about 1.5 KB each).
    let limited = "ulimit -f 32768; trap '' XFSZ; exec \"$0\" \"$@\"";
    let run = (mpirun(1, &args).args([":", "-np", "1", "sh", "-c", limited]))
        .arg(env!("CARGO_BIN_EXE_motorlex"))
        .args(args)
        .output()
        .expect("mpirun starts");
    let stderr = text(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("rank 1: "),
        "the failed rank is named: {stderr}"
    );
    assert!(!out.join("summary.json").exists(), "{stderr}");
}
