//! Checkpoint files read back as written, in both encodings; damage of any kind is found.

use super::*;
use crate::experiment::{
    Batch, JobView, Progress, ProgressView, StateView, WorldResults, run_batch,
};
use crate::scenario;
use proptest::prelude::*;
use std::path::Path;
use std::sync::{Arc, OnceLock};

fn ron_text(value: &impl serde::Serialize) -> String {
    ron::ser::to_string_pretty(value, ron::ser::PrettyConfig::default()).unwrap()
}

/// An experiment of two worlds of paper_motor: one of 2,100 robots at step 40 (more robots,
/// needs and objects than fit in one block), one of two repetitions ended; and the header
/// that goes with it.
struct Fixture {
    header: Header,
    running: Batch,
    ended: WorldResults,
}

fn fixture() -> Fixture {
    let path = Path::new("scenarios/paper_motor.ron");
    let src = std::fs::read_to_string(path).unwrap();
    let crowd = src.replace(
        "population: Population(robots: 1, caregivers: 1),",
        "population: Population(robots: 2100, caregivers: 210),",
    );
    let setup = Arc::new(scenario::parse(path, &crowd).unwrap());
    let mut running = Batch::new(setup.clone(), 0, 0..1);
    running.advance(40, &|_| ());
    let small = Arc::new(scenario::parse(path, &src).unwrap());
    let header = Header {
        format: FORMAT_VERSION,
        motorlex: "test".into(),
        scenario_hash: scenario_hash(&[setup]),
        run: RunSpec {
            scenario: path.to_owned(),
            source: crowd,
            seed: None,
            reps: Some(1),
            physics: None,
            every: Some(40),
            keep: Keep::Last,
            format: Format::Bin,
            origin: None,
            shard: crate::experiment::Shard::WHOLE,
            ranks: false,
        },
        step: 40,
        log_bytes: 123,
        log_crc: 0x1234_5678,
    };
    Fixture {
        header,
        running,
        ended: run_batch(&small, 0, 1..3, &|_| ()),
    }
}

impl Fixture {
    /// The experiment's state, borrowed.
    fn view(&mut self) -> StateView<'_> {
        let jobs = vec![
            JobView {
                point: 0,
                condition: 0,
                reps: 0..1,
                caregivers: Some(0..1),
                progress: ProgressView::Running(Box::new(self.running.view())),
            },
            JobView {
                point: 0,
                condition: 0,
                reps: 1..3,
                caregivers: None,
                progress: ProgressView::Done(&self.ended),
            },
        ];
        StateView { step: 40, jobs }
    }

    /// The experiment's state, copied out.
    fn state(&mut self) -> ExperimentState {
        self.view().to_state()
    }
}

/// The bytes of the test state's checkpoint in `format`, as written to disk.
fn written(format: Format) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let mut fixture = fixture();
    let mut writer = Writer::new(dir.path().to_owned(), format, Keep::Last);
    let header = fixture.header.clone();
    writer.write(&header, &fixture.view()).unwrap();
    writer.finish().unwrap();
    let found = list(dir.path()).unwrap();
    assert_eq!(found.len(), 1);
    assert_eq!(found[0].step, 40);
    std::fs::read(&found[0].path).unwrap()
}

fn bin() -> &'static [u8] {
    static BIN: OnceLock<Vec<u8>> = OnceLock::new();
    BIN.get_or_init(|| written(Format::Bin))
}

/// Reads `bytes` as a checkpoint file.
fn read_bytes(bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
    let file = tempfile::NamedTempFile::new().unwrap();
    std::fs::write(file.path(), bytes).unwrap();
    read(file.path())
}

#[test]
fn a_borrowed_state_serializes_as_its_copy() {
    let mut fixture = fixture();
    let state = fixture.state();
    let view = fixture.view();
    assert_eq!(
        postcard::to_allocvec(&view).unwrap(),
        postcard::to_allocvec(&state).unwrap()
    );
    assert_eq!(ron_text(&view), ron_text(&state));
}

#[test]
fn both_encodings_read_back_what_was_written() {
    let mut fixture = fixture();
    let (header, state) = (fixture.header.clone(), fixture.state());
    let running = match &state.jobs[0].progress {
        Progress::Running(world) => world,
        Progress::Done(_) => unreachable!(),
    };
    assert!(
        running.robots.len() > 2048,
        "robots fill more than one block"
    );
    for format in [Format::Bin, Format::Ron] {
        let back = read_bytes(&written(format)).unwrap();
        assert_eq!(back.header, header, "{format:?}");
        assert!(
            back.state == state,
            "{format:?}: the state reads back unchanged"
        );
    }
    assert!(
        bin().len() < written(Format::Ron).len() / 4,
        "the binary form is compact"
    );
}

#[test]
fn a_later_checkpoint_replaces_the_one_before_only_with_keep_last() {
    for (keep, kept) in [(Keep::Last, vec![50]), (Keep::All, vec![40, 50])] {
        let mut fixture = fixture();
        let header = fixture.header.clone();
        let dir = tempfile::tempdir().unwrap();
        let mut writer = Writer::new(dir.path().to_owned(), Format::Bin, keep);
        writer.write(&header, &fixture.view()).unwrap();
        let earlier = fixture.state();
        // The second goes into the first one's buffers, with a state that has grown.
        fixture.running.advance(50, &|_| ());
        let later = Header {
            step: 50,
            ..header.clone()
        };
        writer.write(&later, &fixture.view()).unwrap();
        writer.finish().unwrap();
        let steps: Vec<u64> = list(dir.path()).unwrap().iter().map(|f| f.step).collect();
        assert_eq!(steps, kept, "{keep:?}");
        let (path, newest, skipped) = latest(dir.path()).unwrap();
        assert!(path.ends_with("step-0000000050.bin") && skipped.is_empty());
        assert_eq!(newest.header.step, 50);
        let state = fixture.state();
        assert!(
            newest.state == state,
            "{keep:?}: the later state reads back"
        );
        assert!(
            newest.state != earlier,
            "{keep:?}: it is not the earlier one"
        );
    }
}

#[test]
fn a_checkpoint_cut_short_anywhere_is_damaged() {
    let bytes = bin();
    let step = (bytes.len() / 97).max(1);
    for len in (0..bytes.len()).step_by(step).chain([bytes.len() - 1]) {
        match read_bytes(&bytes[..len]) {
            Err(CheckpointError::Damaged { .. } | CheckpointError::NotACheckpoint { .. }) => {}
            other => panic!("cut at {len}: {:?}", other.map(|c| c.header.step)),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn any_flipped_bit_is_found(at in any::<prop::sample::Index>(), bit in 0u8..8) {
        let mut bytes = bin().to_vec();
        let at = at.index(bytes.len());
        bytes[at] ^= 1 << bit;
        let found = read_bytes(&bytes);
        let refused = matches!(
            found,
            Err(CheckpointError::Damaged { .. }
                | CheckpointError::Version { .. }
                | CheckpointError::NotACheckpoint { .. })
        );
        prop_assert!(refused, "bit {} of byte {} flipped", bit, at);
    }
}

#[test]
fn a_ron_checkpoint_edited_by_hand_is_damaged() {
    let text = String::from_utf8(written(Format::Ron)).unwrap();
    let edited = text.replacen("step: 40", "step: 41", 1);
    assert_ne!(edited, text);
    assert!(matches!(
        read_bytes(edited.as_bytes()),
        Err(CheckpointError::Damaged { .. })
    ));
    let (body, _) = text.rsplit_once("\n// crc32 ").unwrap();
    assert!(matches!(
        read_bytes(body.as_bytes()),
        Err(CheckpointError::Damaged { .. })
    ));
    assert!(matches!(
        read_bytes(b"Scenario(name: \"x\")"),
        Err(CheckpointError::NotACheckpoint { .. })
    ));
}

#[test]
fn the_scenario_hash_tells_scenarios_apart() {
    let path = Path::new("scenarios/paper_motor.ron");
    let src = std::fs::read_to_string(path).unwrap();
    let hash = |text: &str| scenario_hash(&[Arc::new(scenario::parse(path, text).unwrap())]);
    assert_eq!(hash(&src), hash(&src), "stable");
    assert_ne!(
        hash(&src),
        hash(&src.replace("epsilon: 0.0,", "epsilon: 0.1,"))
    );
}
