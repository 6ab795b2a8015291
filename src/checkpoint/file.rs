//! Checkpoint files: their names, their two encodings, atomic writing, and reading back only
//! what is whole.
//!
//! The binary layout: `MLXCKPT\0`, the format version (u32 LE), the header's length (u64 LE)
//! and the header (postcard), then the state in LZ4 blocks, each as its size, its compressed
//! size (u32 LE each) and its bytes, then two zero sizes, then a CRC-32 of everything before
//! it (u32 LE). The first block is the state without its worlds' robots, needs and objects
//! (postcard), with how many blocks of each follow per world; then, world by world, the
//! robots, the needs and the objects, [`PER_BLOCK`] to a block (postcard lists). Blocks are
//! encoded and compressed side by side, which a single postcard stream would not allow.
//! The RON layout: the checkpoint as RON text, then a line `// crc32 XXXXXXXX` over the
//! text before it.

use super::{Checkpoint, FORMAT_VERSION, Format, Header, Keep};
use crate::experiment::{ExperimentState, Progress};
use crate::world::{NeedState, ObjectState, RobotState};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

const MAGIC: &[u8; 8] = b"MLXCKPT\0";

/// Robots, needs or objects in one block.
const PER_BLOCK: usize = 2048;

/// Most bytes a block may claim to decompress to: far above what [`PER_BLOCK`] robots take.
const MOST_BLOCK_BYTES: usize = 1 << 30;

/// The comment that ends a RON checkpoint.
const RON_CRC: &str = "\n// crc32 ";

/// Why a checkpoint cannot be written or read.
#[derive(Debug, Error)]
pub enum CheckpointError {
    /// The file or folder cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying failure.
        source: std::io::Error,
    },
    /// The file is not a checkpoint of any version.
    #[error("{}: not a motorlex checkpoint", path.display())]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
    },
    /// The file was written by another version of the format.
    #[error(
        "{}: checkpoint format version {found}, but this motorlex reads version {FORMAT_VERSION} only",
        path.display()
    )]
    Version {
        /// The file.
        path: PathBuf,
        /// Its version.
        found: u32,
    },
    /// The file is torn, cut short or changed since it was written.
    #[error("{}: damaged checkpoint: {why}", path.display())]
    Damaged {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// The scenario compiles now to something else than the run the checkpoint was taken
    /// from.
    #[error(
        "{}: taken from another scenario than the run's compiles to now (the scenario, a body file it names, or motorlex changed)",
        path.display()
    )]
    OtherScenario {
        /// The checkpoint.
        path: PathBuf,
    },
    /// The checkpoint's worlds do not fit the scenario.
    #[error("{}: the checkpoint does not fit the scenario: {why}", dir.display())]
    Misfit {
        /// The checkpoint folder.
        dir: PathBuf,
        /// What does not fit.
        why: String,
    },
    /// A part of the state is larger than a block of the format can hold.
    #[error(
        "a checkpoint block of {bytes} bytes is more than the format holds (1 GiB): too many caregivers or ended worlds' results for one block"
    )]
    TooLarge {
        /// The block's size.
        bytes: usize,
    },
    /// No checkpoint in the folder is whole.
    #[error("{}: no complete checkpoint{}", dir.display(), skipped_list(skipped))]
    NoneWhole {
        /// The checkpoint folder.
        dir: PathBuf,
        /// The damaged ones, and why.
        skipped: Vec<String>,
    },
}

fn skipped_list(skipped: &[String]) -> String {
    skipped.iter().map(|s| format!("\n  {s}")).collect()
}

impl CheckpointError {
    /// Whether the machine failed (exit code 1: a full disk, a failing device) rather than
    /// the input (exit code 2: a missing file, a folder that may not be written).
    pub fn is_internal(&self) -> bool {
        use std::io::ErrorKind::{NotFound, PermissionDenied, ReadOnlyFilesystem};
        matches!(self, CheckpointError::Io { source, .. }
            if !matches!(source.kind(), NotFound | PermissionDenied | ReadOnlyFilesystem))
    }
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> CheckpointError + '_ {
    move |source| CheckpointError::Io {
        path: path.to_owned(),
        source,
    }
}

/// A checkpoint file in a checkpoint folder.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Found {
    /// The file.
    pub path: PathBuf,
    /// The step it was taken at.
    pub step: u64,
}

/// The name of the checkpoint at `step`.
fn name(step: u64, format: Format) -> String {
    format!("step-{step:010}.{}", format.extension())
}

/// The checkpoints in `dir`, by step; none if the folder does not exist.
pub fn list(dir: &Path) -> Result<Vec<Found>, CheckpointError> {
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(dir)(e)),
    };
    let mut found = Vec::new();
    for entry in entries {
        let entry = entry.map_err(io(dir))?;
        let file = entry.file_name();
        let Some(file) = file.to_str() else { continue };
        let step = file
            .strip_prefix("step-")
            .and_then(|rest| rest.split_once('.'))
            .filter(|(_, ext)| *ext == "bin" || *ext == "ron")
            .and_then(|(step, _)| step.parse().ok());
        if let Some(step) = step {
            found.push(Found {
                path: entry.path(),
                step,
            });
        }
    }
    found.sort_by_key(|f| f.step);
    Ok(found)
}

/// The newest whole checkpoint in `dir` with its path, and a line for each newer one that was
/// damaged and passed over.
pub fn latest(dir: &Path) -> Result<(PathBuf, Checkpoint, Vec<String>), CheckpointError> {
    let mut skipped = Vec::new();
    for found in list(dir)?.into_iter().rev() {
        match read(&found.path) {
            Ok(checkpoint) => return Ok((found.path, checkpoint, skipped)),
            Err(e @ CheckpointError::Version { .. }) => return Err(e),
            Err(e) => skipped.push(e.to_string()),
        }
    }
    Err(CheckpointError::NoneWhole {
        dir: dir.to_owned(),
        skipped,
    })
}

/// The checkpoint as serde sees it, borrowed.
#[derive(Serialize)]
struct Borrowed<'a> {
    header: &'a Header,
    state: &'a ExperimentState,
}

/// Writes checkpoints into a folder, atomically: each to a temporary file, synced, then
/// renamed; with [`Keep::Last`] the earlier ones are removed only then. A checkpoint is
/// encoded at once and written to disk while the run goes on; the next one, or
/// [`Writer::finish`], waits for it and reports its failure.
pub struct Writer {
    dir: PathBuf,
    format: Format,
    keep: Keep,
    pending: Option<std::thread::JoinHandle<Result<PathBuf, CheckpointError>>>,
}

impl Writer {
    /// A writer into `dir` (created at the first checkpoint).
    pub fn new(dir: PathBuf, format: Format, keep: Keep) -> Self {
        Self {
            dir,
            format,
            keep,
            pending: None,
        }
    }

    /// Writes the checkpoint of `state` with `header`, once the one before is on disk.
    pub fn write(
        &mut self,
        header: &Header,
        state: ExperimentState,
    ) -> Result<(), CheckpointError> {
        self.finish()?;
        let dir = &self.dir;
        fs::create_dir_all(dir).map_err(io(dir))?;
        let final_path = dir.join(name(header.step, self.format));
        let temporary = dir.join(format!(".{}.tmp", name(header.step, self.format)));
        // The temporary file stands from before the encoding to the rename: a run stopped
        // in between leaves only it, which reading never takes for a checkpoint.
        let file = File::create(&temporary).map_err(io(&temporary))?;
        let bytes = match self.format {
            Format::Bin => encode_bin(header, state),
            Format::Ron => Ok(encode_ron(&Borrowed {
                header,
                state: &state,
            })),
        };
        let bytes = bytes.inspect_err(|_| {
            let _ = fs::remove_file(&temporary);
        })?;
        let (dir, keep) = (dir.clone(), self.keep);
        self.pending = Some(std::thread::spawn(move || {
            put(&dir, file, &bytes, (&temporary, &final_path), keep)?;
            Ok(final_path)
        }));
        Ok(())
    }

    /// Waits for the checkpoint being written, if any; returns its failure.
    pub fn finish(&mut self) -> Result<(), CheckpointError> {
        match self.pending.take().map(std::thread::JoinHandle::join) {
            None => Ok(()),
            Some(Ok(written)) => written.map(drop),
            Some(Err(panic)) => std::panic::resume_unwind(panic),
        }
    }
}

/// Writes `bytes` into `file` at `temporary`, syncs it, renames it to `final_path` and syncs
/// the folder; then removes the earlier checkpoints (with [`Keep::Last`]) and temporary
/// files left by a run killed while writing.
fn put(
    dir: &Path,
    mut file: File,
    bytes: &[u8],
    (temporary, final_path): (&Path, &Path),
    keep: Keep,
) -> Result<(), CheckpointError> {
    file.write_all(bytes)
        .and_then(|()| file.sync_all())
        .map_err(|e| {
            let _ = fs::remove_file(temporary);
            io(temporary)(e)
        })?;
    drop(file);
    fs::rename(temporary, final_path).map_err(io(final_path))?;
    File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(io(dir))?;
    if keep == Keep::Last {
        for older in list(dir)?.iter().filter(|f| f.path != final_path) {
            fs::remove_file(&older.path).map_err(io(&older.path))?;
        }
    }
    for entry in fs::read_dir(dir).map_err(io(dir))?.flatten() {
        let file = entry.file_name();
        if file
            .to_str()
            .is_some_and(|f| f.starts_with(".step-") && f.ends_with(".tmp"))
        {
            let _ = fs::remove_file(entry.path());
        }
    }
    Ok(())
}

/// Blocks of robots, needs and objects that follow the first block, per world.
type Counts = Vec<[u32; 3]>;

/// The state as blocks: the state without its worlds' robots, needs and objects, with
/// their block counts; then those, world by world, each block postcard-encoded.
fn blocks_of(mut state: ExperimentState) -> Vec<Vec<u8>> {
    let mut counts: Counts = Vec::with_capacity(state.jobs.len());
    let mut bulk = Vec::new();
    for job in &mut state.jobs {
        let Progress::Running(world) = &mut job.progress else {
            counts.push([0; 3]);
            continue;
        };
        let taken = (
            std::mem::take(&mut world.robots),
            std::mem::take(&mut world.needs),
            std::mem::take(&mut world.objects),
        );
        let blocks = |n: usize| n.div_ceil(PER_BLOCK) as u32;
        counts.push([
            blocks(taken.0.len()),
            blocks(taken.1.len()),
            blocks(taken.2.len()),
        ]);
        bulk.push(taken);
    }
    /// A block's worth of one world's robots, needs or objects.
    enum Piece<'a> {
        Robots(&'a [RobotState]),
        Needs(&'a [NeedState]),
        Objects(&'a [ObjectState]),
    }
    let mut pieces = Vec::new();
    for (robots, needs, objects) in &bulk {
        pieces.extend(robots.chunks(PER_BLOCK).map(Piece::Robots));
        pieces.extend(needs.chunks(PER_BLOCK).map(Piece::Needs));
        pieces.extend(objects.chunks(PER_BLOCK).map(Piece::Objects));
    }
    let first = postcard::to_allocvec(&(&state, &counts));
    let mut blocks = vec![first.expect("a state always serializes")];
    blocks.par_extend(pieces.into_par_iter().map(|piece| {
        match piece {
            Piece::Robots(r) => postcard::to_allocvec(r),
            Piece::Needs(n) => postcard::to_allocvec(n),
            Piece::Objects(o) => postcard::to_allocvec(o),
        }
        .expect("a state always serializes")
    }));
    blocks
}

fn encode_bin(header: &Header, state: ExperimentState) -> Result<Vec<u8>, CheckpointError> {
    let header = postcard::to_allocvec(header).expect("a header always serializes");
    let blocks = blocks_of(state);
    if let Some(block) = blocks.iter().find(|b| b.len() > MOST_BLOCK_BYTES) {
        return Err(CheckpointError::TooLarge { bytes: block.len() });
    }
    let blocks: Vec<(usize, Vec<u8>)> = (blocks.into_par_iter())
        .map(|block| (block.len(), lz4_flex::block::compress(&block)))
        .collect();
    let size = blocks.iter().map(|(_, b)| b.len() + 8).sum::<usize>() + header.len() + 40;
    let mut out = Vec::with_capacity(size);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(header.len() as u64).to_le_bytes());
    out.extend_from_slice(&header);
    for (raw, block) in &blocks {
        out.extend_from_slice(&(*raw as u32).to_le_bytes());
        out.extend_from_slice(&(block.len() as u32).to_le_bytes());
        out.extend_from_slice(block);
    }
    out.extend_from_slice(&[0; 8]);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    Ok(out)
}

fn encode_ron(checkpoint: &Borrowed) -> Vec<u8> {
    let config = ron::ser::PrettyConfig::default();
    let mut text =
        ron::ser::to_string_pretty(checkpoint, config).expect("a checkpoint always serializes");
    let crc = crc32fast::hash(text.as_bytes());
    text += &format!("{RON_CRC}{crc:08x}\n");
    text.into_bytes()
}

/// Reads the checkpoint at `path`, refusing one that is damaged or of another version.
pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
    decode(path, &fs::read(path).map_err(io(path))?)
}

/// The checkpoint in `bytes`, read from `path` (named in errors), refusing one that is
/// damaged or of another version.
pub fn decode(path: &Path, bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
    if bytes.starts_with(MAGIC) {
        decode_bin(path, bytes)
    } else {
        decode_ron(path, bytes)
    }
}

fn damaged(path: &Path, why: impl Into<String>) -> CheckpointError {
    CheckpointError::Damaged {
        path: path.to_owned(),
        why: why.into(),
    }
}

/// Takes `n` bytes from the front of `rest`.
fn take<'a>(rest: &mut &'a [u8], n: usize) -> Option<&'a [u8]> {
    let (front, back) = rest.split_at_checked(n)?;
    *rest = back;
    Some(front)
}

fn u32_of(bytes: &[u8]) -> u32 {
    u32::from_le_bytes(bytes.try_into().expect("four bytes"))
}

fn decode_bin(path: &Path, bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
    let cut = || damaged(path, "the file is cut short");
    let mut rest = &bytes[MAGIC.len()..];
    let found = u32_of(take(&mut rest, 4).ok_or_else(cut)?);
    if found != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            path: path.to_owned(),
            found,
        });
    }
    let (body, crc) = bytes
        .split_at_checked(bytes.len().saturating_sub(4))
        .ok_or_else(cut)?;
    if body.len() < MAGIC.len() + 12 || crc32fast::hash(body) != u32_of(crc) {
        return Err(damaged(
            path,
            "its checksum does not match: it is torn, cut short or was changed",
        ));
    }
    let mut rest = &body[MAGIC.len() + 4..];
    let length = u64::from_le_bytes(take(&mut rest, 8).ok_or_else(cut)?.try_into().expect("8"));
    let header = usize::try_from(length)
        .ok()
        .and_then(|n| take(&mut rest, n))
        .ok_or_else(cut)?;
    let header: Header = postcard::from_bytes(header)
        .map_err(|e| damaged(path, format!("its header does not decode: {e}")))?;
    let mut blocks: Vec<(usize, &[u8])> = Vec::new();
    loop {
        let raw = u32_of(take(&mut rest, 4).ok_or_else(cut)?) as usize;
        let size = u32_of(take(&mut rest, 4).ok_or_else(cut)?) as usize;
        if raw == 0 && size == 0 {
            break;
        }
        let block = take(&mut rest, size);
        blocks.push((
            raw,
            block.filter(|_| raw <= MOST_BLOCK_BYTES).ok_or_else(cut)?,
        ));
    }
    let blocks: Vec<Vec<u8>> = blocks
        .into_par_iter()
        .map(|(raw, block)| lz4_flex::block::decompress(block, raw))
        .collect::<Result<_, _>>()
        .map_err(|e| damaged(path, format!("a block does not decompress: {e}")))?;
    let state =
        assemble(&blocks).map_err(|e| damaged(path, format!("its state does not decode: {e}")))?;
    Ok(Checkpoint { header, state })
}

/// The state from its blocks, as [`blocks_of`] made them.
fn assemble(blocks: &[Vec<u8>]) -> Result<ExperimentState, String> {
    let (first, rest) = blocks.split_first().ok_or("it has no blocks")?;
    let (mut state, counts): (ExperimentState, Counts) =
        postcard::from_bytes(first).map_err(|e| e.to_string())?;
    if counts.len() != state.jobs.len() {
        return Err("its block counts do not match its worlds".into());
    }
    let mut rest = rest.iter();
    let mut next = |n: u32| -> Result<Vec<&Vec<u8>>, String> {
        (0..n)
            .map(|_| rest.next().ok_or_else(|| "blocks are missing".to_owned()))
            .collect()
    };
    fn decode<T: serde::de::DeserializeOwned + Send>(
        blocks: Vec<&Vec<u8>>,
    ) -> Result<Vec<T>, String> {
        let parts: Vec<Vec<T>> = blocks
            .into_par_iter()
            .map(|b| postcard::from_bytes(b))
            .collect::<Result<_, _>>()
            .map_err(|e| e.to_string())?;
        Ok(parts.into_iter().flatten().collect())
    }
    for (job, [robots, needs, objects]) in state.jobs.iter_mut().zip(counts) {
        let (r, n, o) = (next(robots)?, next(needs)?, next(objects)?);
        if let Progress::Running(world) = &mut job.progress {
            world.robots = decode(r)?;
            world.needs = decode(n)?;
            world.objects = decode(o)?;
        }
    }
    if next(1).is_ok() {
        return Err("it has blocks left over".into());
    }
    Ok(state)
}

/// The version of a RON checkpoint, read before the rest.
#[derive(Deserialize)]
struct Probe {
    header: ProbeHeader,
}

#[derive(Deserialize)]
struct ProbeHeader {
    format: u32,
}

fn decode_ron(path: &Path, bytes: &[u8]) -> Result<Checkpoint, CheckpointError> {
    let not_one = || CheckpointError::NotACheckpoint {
        path: path.to_owned(),
    };
    let text = std::str::from_utf8(bytes).map_err(|_| not_one())?;
    let Some((body, crc)) = text.rsplit_once(RON_CRC) else {
        let begun = text.trim_start().starts_with('(') && text.contains("header:");
        return Err(if begun {
            damaged(
                path,
                "its last line, the checksum, is missing: it is cut short",
            )
        } else {
            not_one()
        });
    };
    let probe: Probe = ron::from_str(body).map_err(|_| not_one())?;
    if probe.header.format != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            path: path.to_owned(),
            found: probe.header.format,
        });
    }
    let crc = u32::from_str_radix(crc.trim_end(), 16)
        .map_err(|_| damaged(path, "its checksum line does not read"))?;
    if crc32fast::hash(body.as_bytes()) != crc {
        return Err(damaged(
            path,
            "its checksum does not match: it is torn, cut short or was changed",
        ));
    }
    ron::from_str(body).map_err(|e| damaged(path, format!("it does not decode: {e}")))
}
