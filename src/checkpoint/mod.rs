//! Checkpoints: a whole experiment's state in one file under `OUT/checkpoint/`, written
//! atomically, read back only when it is whole and was taken from the same scenario.
//!
//! A checkpoint holds a [`Header`] (format version, motorlex version, a hash of the compiled
//! scenario, what the run was asked, the step) and the [`ExperimentState`]: every world of
//! every point and condition, random streams included, or a world's results once it has
//! ended. Two encodings: [`Format::Bin`] (postcard, with a CRC-32 over the file) and
//! [`Format::Ron`] (RON text for reading by eye, with the same CRC in a last comment line).

mod disk;
mod file;

pub use file::{CheckpointError, Found, Writer, decode, latest, list, read};

use crate::experiment::{ExperimentState, Shard};
use crate::physics::Physics;
use crate::scenario::Setup;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The version of the checkpoint format; a checkpoint of another version is refused.
pub const FORMAT_VERSION: u32 = 8;

/// How a checkpoint is encoded.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Format {
    /// postcard: compact and fast.
    #[default]
    Bin,
    /// RON text, for reading by eye.
    Ron,
}

impl Format {
    /// The file extension.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Bin => "bin",
            Format::Ron => "ron",
        }
    }
}

/// Which checkpoints a run keeps.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum Keep {
    /// Only the latest: the one before is removed once the new one is whole.
    #[default]
    Last,
    /// Every one, so that a run can be forked at any of them.
    All,
}

/// Where a forked run came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Origin {
    /// The run folder forked.
    pub run: PathBuf,
    /// The step of the checkpoint it went on from.
    pub step: u64,
    /// The fields changed, as `FIELD=VALUE`.
    pub changes: Vec<String>,
}

/// What a run was asked: enough to compile its scenario again and go on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunSpec {
    /// The scenario file as given (a body's path in it is relative to it).
    pub scenario: PathBuf,
    /// The scenario's text when the run started.
    pub source: String,
    /// `--seed`, if given.
    pub seed: Option<u64>,
    /// `--reps`, if given.
    pub reps: Option<u32>,
    /// `--physics`, if given.
    pub physics: Option<Physics>,
    /// Steps between checkpoints, at least 1; `None` where the run writes only the
    /// checkpoint of its end (a shard's results).
    pub every: Option<u64>,
    /// Which checkpoints are kept.
    pub keep: Keep,
    /// How they are encoded.
    pub format: Format,
    /// Where the run was forked from, if it was.
    pub origin: Option<Origin>,
    /// The share of the repetitions it plays (`--shard`; [`Shard::WHOLE`] for all of them).
    pub shard: Shard,
    /// Whether the shards are the ranks of one MPI run (rank r plays shard r + 1), each
    /// checkpointing into a folder of its own.
    pub ranks: bool,
}

/// What a checkpoint says of itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// [`FORMAT_VERSION`] when it was written.
    pub format: u32,
    /// The motorlex version that wrote it.
    pub motorlex: String,
    /// [`scenario_hash`] of the run's compiled scenario.
    pub scenario_hash: u64,
    /// What the run was asked.
    pub run: RunSpec,
    /// Steps every running world had run.
    pub step: u64,
    /// Bytes of `runs.jsonl` then, every one on disk.
    pub log_bytes: u64,
    /// The CRC-32 of those bytes: a checkpoint goes on only with the log it was taken with.
    pub log_crc: u32,
}

/// A checkpoint: its header and the experiment's state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// What it says of itself.
    pub header: Header,
    /// Every world.
    pub state: ExperimentState,
}

/// A hash of compiled scenarios (64-bit FNV-1a over their postcard encoding, and over the
/// printed form of what that leaves out: the body, the eyes, the antennas' trajectories):
/// stable across runs and machines, so that a checkpoint can tell whether a scenario still
/// compiles to what it was taken from. FNV is written here because a few hundred kilobytes
/// need no faster hash.
pub fn scenario_hash(setups: &[std::sync::Arc<Setup>]) -> u64 {
    let fnv = |hash: u64, bytes: &[u8]| {
        bytes.iter().fold(hash, |hash, &b| {
            (hash ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
        })
    };
    setups.iter().fold(0xcbf2_9ce4_8422_2325, |hash, setup| {
        let encoded = postcard::to_allocvec(&**setup).expect("a compiled scenario serializes");
        let skipped: String = (setup.bodies.iter())
            .map(|b| format!("{:?}", (&b.limb, &b.eyes, &b.expressions)))
            .collect();
        fnv(fnv(hash, &encoded), skipped.as_bytes())
    })
}

#[cfg(test)]
mod tests;
