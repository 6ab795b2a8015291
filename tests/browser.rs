//! `report.html` in a real browser: headless Chromium opens the reports of a paper scenario,
//! a verb model, a population and a sweep, logs no console message, and draws every figure.
//! Screenshots are kept in `target/tmp/browser/` for a reader to look at.
//!
//! Without Chromium the test says it was skipped, and why, on the terminal; `.ci/run`
//! installs Chromium and sets `MOTORLEX_REQUIRE_BROWSER`, under which a missing browser fails.

mod common;

use common::run_into;
use std::fs::File;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Chromium's path: `MOTORLEX_CHROMIUM`, or the first of its usual names on `PATH`.
fn chromium() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os("MOTORLEX_CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| {
            ["chromium", "chromium-browser", "google-chrome"].map(|name| dir.join(name))
        })
        .find(|candidate| candidate.is_file())
}

/// What Chromium printed: its standard output (a dumped page) and its log.
struct Browsed {
    stdout: String,
    log: String,
}

/// Runs Chromium headless on `page` with `extra` flags, in a process group of its own, its
/// output into files (so that no helper holding a pipe keeps it waiting); the whole group is
/// killed after a minute.
fn browse(chromium: &Path, profile: &Path, page: &Path, extra: &[String]) -> Browsed {
    use std::os::unix::process::CommandExt as _;
    let (stdout, log) = (
        profile.with_extension("stdout"),
        profile.with_extension("log"),
    );
    let mut child = Command::new(chromium)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-crash-reporter",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(extra)
        .arg(format!("file://{}", page.display()))
        .stdin(Stdio::null())
        .stdout(File::create(&stdout).unwrap())
        .stderr(File::create(&log).unwrap())
        .process_group(0)
        .spawn()
        .expect("chromium starts");
    let deadline = Instant::now() + Duration::from_secs(60);
    while child
        .try_wait()
        .expect("chromium can be waited for")
        .is_none()
    {
        if Instant::now() > deadline {
            let group = format!("-{}", child.id());
            let _ = Command::new("kill").args(["-9", "--", &group]).status();
            panic!("chromium did not finish {} within a minute", page.display());
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    Browsed {
        stdout: std::fs::read_to_string(&stdout).unwrap_or_default(),
        log: std::fs::read_to_string(&log).unwrap_or_default(),
    }
}

/// The console messages in Chromium's log.
fn console(log: &str) -> Vec<&str> {
    log.lines().filter(|l| l.contains(":CONSOLE")).collect()
}

/// The value of attribute `name` of the body in a dumped DOM.
fn body_attribute(dom: &str, name: &str) -> Option<usize> {
    let body = &dom[dom.find("<body")?..];
    let body = &body[..body.find('>')?];
    let at = body.find(&format!("{name}=\""))? + name.len() + 2;
    body[at..].split('"').next()?.parse().ok()
}

#[test]
fn reports_open_in_chromium_with_every_figure_drawn() {
    let Some(chromium) = chromium() else {
        let why = "Chromium is not installed (.ci/run installs Debian's chromium)";
        assert!(
            std::env::var_os("MOTORLEX_REQUIRE_BROWSER").is_none(),
            "MOTORLEX_REQUIRE_BROWSER is set, but {why}"
        );
        // Past the test harness's capture, so that the skip shows on the terminal.
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED reports_open_in_chromium_with_every_figure_drawn: {why}"
        );
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let crowd = dir.path().join("crowd.ron");
    let src = std::fs::read_to_string("scenarios/paper_motor.ron")
        .unwrap()
        .replace(
            "population: Population(robots: 1, caregivers: 1),",
            "population: Population(robots: 40, caregivers: 8, table: PerRobot),",
        );
    std::fs::write(&crowd, src).unwrap();
    let shots = Path::new(env!("CARGO_TARGET_TMPDIR")).join("browser");
    std::fs::create_dir_all(&shots).unwrap();
    let runs: [(&str, &str, &[&str]); 4] = [
        ("paper_motor", "scenarios/paper_motor.ron", &["--reps", "4"]),
        ("paper_verbs", "scenarios/paper_verbs.ron", &["--reps", "1"]),
        ("population", crowd.to_str().unwrap(), &["--reps", "1"]),
        (
            "caregiver_load",
            "scenarios/population_caregiver_load.ron",
            &["--reps", "2"],
        ),
    ];
    for (name, scenario, flags) in runs {
        let out = dir.path().join(name);
        run_into(scenario, flags, &out);
        let page = out.join("report.html");
        let html = std::fs::read_to_string(&page).unwrap();
        let figures = html.matches("<figure class=\"figure\"").count();
        assert!(figures >= 2, "{name}: {figures} figures");

        let profile = dir.path().join(format!("profile-{name}"));
        let dump = browse(&chromium, &profile, &page, &["--dump-dom".to_owned()]);
        let messages = console(&dump.log);
        assert!(
            messages.is_empty(),
            "{name}: the console says {messages:#?}"
        );
        let dom = dump.stdout;
        assert!(
            dom.contains("</html>"),
            "{name}: no page dumped; {}",
            dump.log
        );
        assert!(!dom.contains("data-errors=\""), "{name}: a script failed");
        assert_eq!(
            body_attribute(&dom, "data-figures"),
            Some(figures),
            "{name}: figures the browser found"
        );
        assert_eq!(
            body_attribute(&dom, "data-drawn"),
            Some(figures),
            "{name}: figures drawn"
        );

        let shot = shots.join(format!("{name}.png"));
        let _ = std::fs::remove_file(&shot);
        let taken = browse(
            &chromium,
            &profile,
            &page,
            &[
                "--window-size=1200,3000".to_owned(),
                format!("--screenshot={}", shot.display()),
            ],
        );
        let size = std::fs::metadata(&shot).map_or(0, |m| m.len());
        assert!(
            size > 20_000,
            "{name}: screenshot of {size} bytes; {}",
            taken.log
        );
    }
}
