//! What a checkpoint of a large world costs: `cargo bench --bench checkpoint`.
//!
//! One world of `population_100k` (100,000 robots, 10,000 caregivers) run to step 150, the
//! middle of its 300 iterations. `view` borrows its state (what a run does between two
//! stretches before writing); `write` is a whole binary checkpoint of it, from borrowing the
//! state to the file synced and renamed, as `run --checkpoint-every` makes one (the blocks of
//! the one before reused, as they are from the second checkpoint of a run on).

use divan::Bencher;
use divan::counter::BytesCount;
use motorlex::checkpoint::{Format, Header, Keep, RunSpec, Writer};
use motorlex::experiment::{Batch, JobView, Part, ProgressView, StateView};
use motorlex::scenario;
use std::path::Path;
use std::sync::{Arc, LazyLock, Mutex};

#[global_allocator]
static ALLOCATOR: motorlex::allocator::Allocator = motorlex::allocator::Allocator;

fn main() {
    divan::main();
}

/// Step of the world benchmarked.
const STEP: u64 = 150;

static WORLD: LazyLock<Mutex<Batch>> = LazyLock::new(|| {
    let path = Path::new("scenarios/population_100k.ron");
    let setup = Arc::new(scenario::load(path).expect("bundled scenario"));
    let mut batch = Batch::new(setup, 0, 0..1);
    batch.advance(STEP, &|_| ());
    Mutex::new(batch)
});

fn view_of(batch: &mut Batch) -> StateView<'_> {
    let job = JobView::new(
        &Part::whole(0, 0, 0..1),
        ProgressView::Running(Box::new(batch.view())),
    );
    StateView {
        step: STEP,
        jobs: vec![job],
    }
}

fn header() -> Header {
    let scenario = Path::new("scenarios/population_100k.ron");
    Header {
        format: motorlex::checkpoint::FORMAT_VERSION,
        motorlex: env!("CARGO_PKG_VERSION").to_owned(),
        scenario_hash: 0,
        run: RunSpec {
            scenario: scenario.to_owned(),
            source: String::new(),
            seed: None,
            reps: None,
            physics: None,
            every: Some(STEP),
            keep: Keep::Last,
            format: Format::Bin,
            origin: None,
            shard: motorlex::experiment::Shard::WHOLE,
            ranks: false,
        },
        step: STEP,
        log_bytes: 0,
        log_crc: 0,
    }
}

/// Borrowing the world's state.
#[divan::bench(sample_count = 10)]
fn view(bencher: Bencher) {
    let mut batch = WORLD.lock().expect("not poisoned");
    bencher.bench_local(|| view_of(&mut batch).jobs.len());
}

/// One binary checkpoint written, synced and renamed (`keep last`).
#[divan::bench(sample_count = 10)]
fn write(bencher: Bencher) {
    let mut batch = WORLD.lock().expect("not poisoned");
    let dir = tempfile::tempdir().expect("a temporary folder");
    let mut writer = Writer::new(dir.path().to_owned(), Format::Bin, Keep::Last);
    let header = header();
    writer
        .write(&header, &view_of(&mut batch))
        .and_then(|()| writer.finish())
        .expect("a first checkpoint");
    let bytes = std::fs::read_dir(dir.path())
        .expect("the checkpoint folder")
        .filter_map(|entry| entry.ok()?.metadata().ok())
        .map(|m| m.len())
        .sum::<u64>();
    bencher.counter(BytesCount::new(bytes)).bench_local(|| {
        writer
            .write(&header, &view_of(&mut batch))
            .and_then(|()| writer.finish())
            .expect("a checkpoint");
    });
}
