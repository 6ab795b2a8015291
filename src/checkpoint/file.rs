//! Checkpoint files: their names, their two encodings, atomic writing, and reading back only
//! what is whole.
//!
//! The binary layout: `MLXCKPT\0`, the format version (u32 LE), the header's length (u64 LE)
//! and the header (postcard), then the state in blocks, each as its length (u32 LE) and its
//! bytes, then a zero length, then a CRC-32 of everything before it (u32 LE). The first block
//! is the state's outline (postcard): its worlds, each with its results if it has ended, or
//! its clock, its caregivers and how many blocks of robots, needs and objects follow for it;
//! then, world by world, its robots, needs and objects, [`PER_BLOCK`] to a block (postcard
//! lists). Blocks are encoded side by side, straight from the worlds, which a single postcard
//! stream would not allow. They are not compressed: LZ4 halves them, but costs about twice
//! the encoding's core time, on cores that the run needs (see `docs/performance.md`).
//! The RON layout: the checkpoint as RON text, then a line `// crc32 XXXXXXXX` over the
//! text before it.

use super::{Checkpoint, FORMAT_VERSION, Format, Header, Keep, disk};
use crate::experiment::{
    ExperimentState, JobState, Progress, ProgressView, StateView, WorldResults,
};
use crate::packed::Pack;
use crate::world::{CaregiverState, Clock, NeedState, ObjectState, RobotState, Step, WorldState};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fs::{self, File};
use std::ops::Range;
use std::path::{Path, PathBuf};
use thiserror::Error;

const MAGIC: &[u8; 8] = b"MLXCKPT\0";

/// Robots, needs or objects in one block.
const PER_BLOCK: usize = 2048;

/// Most bytes in a block, checked when writing: far above what [`PER_BLOCK`] robots take.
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
    state: &'a StateView<'a>,
}

/// Writes checkpoints into a folder, atomically: each to a temporary file, synced, then
/// renamed; with [`Keep::Last`] the earlier ones are removed only then. A checkpoint is
/// encoded (its blocks side by side) at once; it is written (by direct I/O where the
/// filesystem takes it, see `disk`) and synced to disk while the run goes on, and the next
/// one, or [`Writer::finish`], waits for that and reports its failure.
/// The blocks of a checkpoint are kept, for the next one to encode into.
pub struct Writer {
    dir: PathBuf,
    format: Format,
    keep: Keep,
    pending: Option<std::thread::JoinHandle<Result<Written, CheckpointError>>>,
    spare: Vec<Vec<u8>>,
    stage: Vec<u8>,
}

/// What writing a checkpoint hands back for the next one: its pieces and the stage of its
/// direct writes.
type Written = (Vec<Vec<u8>>, Vec<u8>);

impl Writer {
    /// A writer into `dir` (created at the first checkpoint).
    pub fn new(dir: PathBuf, format: Format, keep: Keep) -> Self {
        Self {
            dir,
            format,
            keep,
            pending: None,
            spare: Vec::new(),
            stage: Vec::new(),
        }
    }

    /// Writes the checkpoint of `state` with `header`, once the one before is on disk.
    pub fn write(&mut self, header: &Header, state: &StateView) -> Result<(), CheckpointError> {
        self.finish()?;
        let dir = &self.dir;
        fs::create_dir_all(dir).map_err(io(dir))?;
        let final_path = dir.join(name(header.step, self.format));
        let temporary = dir.join(format!(".{}.tmp", name(header.step, self.format)));
        // The temporary file stands from before the encoding to the rename: a run stopped
        // in between leaves only it, which reading never takes for a checkpoint.
        let file = disk::create(&temporary).map_err(io(&temporary))?;
        let pieces = match self.format {
            Format::Bin => encode_bin(header, state, std::mem::take(&mut self.spare)),
            Format::Ron => Ok(vec![encode_ron(&Borrowed { header, state })]),
        };
        let pieces = pieces.inspect_err(|_| {
            let _ = fs::remove_file(&temporary);
        })?;
        let (dir, keep, mut stage) = (dir.clone(), self.keep, std::mem::take(&mut self.stage));
        self.pending = Some(std::thread::spawn(move || {
            settle(
                &dir,
                (file, &pieces, &mut stage),
                (&temporary, &final_path),
                keep,
            )?;
            Ok((pieces, stage))
        }));
        Ok(())
    }

    /// Waits for the checkpoint being written, if any; returns its failure.
    pub fn finish(&mut self) -> Result<(), CheckpointError> {
        match self.pending.take().map(std::thread::JoinHandle::join) {
            None => Ok(()),
            Some(Ok(written)) => {
                let (pieces, stage) = written?;
                self.stage = stage;
                if self.format == Format::Bin {
                    // The blocks: not the file's opening, closing length and CRC.
                    let blocks = pieces.len().saturating_sub(3);
                    self.spare = pieces.into_iter().skip(1).take(blocks).collect();
                }
                Ok(())
            }
            Some(Err(panic)) => std::panic::resume_unwind(panic),
        }
    }
}

/// Writes `pieces` into `file` at `temporary` (one after another: ext4 takes a file's writes
/// one at a time; direct ones through `stage`) and syncs it (removing it if either fails),
/// renames it to `final_path` and syncs the folder; then removes the earlier checkpoints
/// (with [`Keep::Last`]) and temporary files left by a run killed while writing.
fn settle(
    dir: &Path,
    (file, pieces, stage): (disk::Target, &[Vec<u8>], &mut Vec<u8>),
    (temporary, final_path): (&Path, &Path),
    keep: Keep,
) -> Result<(), CheckpointError> {
    (file.write_and_sync(pieces, stage, disk::RUN)).map_err(|e| {
        let _ = fs::remove_file(temporary);
        io(temporary)(e)
    })?;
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

/// A state's outline, the first block: its worlds without their robots, needs and objects,
/// which follow in blocks. Written borrowed (`R`, `C` references) and read owned.
#[derive(Serialize, Deserialize)]
struct Outline<R, C> {
    step: u64,
    jobs: Vec<JobOutline<R, C>>,
}

/// One world of an outline.
#[derive(Serialize, Deserialize)]
struct JobOutline<R, C> {
    point: usize,
    condition: usize,
    reps: Range<u32>,
    caregivers: Option<Range<u32>>,
    standing: Standing<R, C>,
}

/// Where one world of an outline stands.
#[derive(Serialize, Deserialize)]
enum Standing<R, C> {
    /// Running: its clock, its caregivers, and the blocks of robots, needs and objects that
    /// follow for it.
    Running {
        clock: Clock,
        caregivers: C,
        blocks: [u32; 3],
    },
    /// Ended: its results.
    Done(R),
}

/// The blocks of `state`, each as its length and its bytes: its outline, then its worlds'
/// robots, needs and objects, postcard-encoded side by side, into the buffers of `spare`
/// while they last.
fn blocks_of(state: &StateView, spare: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
    /// A block's worth of one world's robots, needs or objects.
    enum Piece<'a> {
        Robots(crate::world::RobotSlice<'a>),
        Needs(&'a [NeedState]),
        Objects(&'a [ObjectState]),
    }
    impl Piece<'_> {
        /// Bytes its block takes (its length included), estimated: now, and by its world's
        /// end. For robots, what the first of them takes now, for each of them, and a
        /// sixteenth more; by the end, with the steps its world has yet to add to each
        /// history. Nothing for needs and objects, which are few and do not grow.
        fn room(&self) -> (usize, usize) {
            let Piece::Robots(robots) = self else {
                return (0, 0);
            };
            let size = postcard::ser_flavors::Size::default();
            let now = postcard::serialize_with_flavor(&robots.first(), size).unwrap_or(0);
            let later = Step::SIZE * robots.steps_left() as usize;
            let room = |each: usize| 4 + robots.len() * each * 17 / 16;
            (room(now), room(now + later))
        }
    }
    let blocks = |n: usize| n.div_ceil(PER_BLOCK) as u32;
    let mut pieces = Vec::new();
    let mut jobs = Vec::with_capacity(state.jobs.len());
    for job in &state.jobs {
        let standing = match &job.progress {
            ProgressView::Done(results) => Standing::Done(*results),
            ProgressView::Running(world) => {
                pieces.extend(world.robots.chunks(PER_BLOCK).map(Piece::Robots));
                pieces.extend(world.needs.chunks(PER_BLOCK).map(Piece::Needs));
                pieces.extend(world.objects.chunks(PER_BLOCK).map(Piece::Objects));
                Standing::Running {
                    clock: world.clock,
                    caregivers: world.caregivers.as_slice(),
                    blocks: [
                        blocks(world.robots.len()),
                        blocks(world.needs.len()),
                        blocks(world.objects.len()),
                    ],
                }
            }
        };
        jobs.push(JobOutline {
            point: job.point,
            condition: job.condition,
            reps: job.reps.clone(),
            caregivers: job.caregivers.clone(),
            standing,
        });
    }
    let outline = Outline {
        step: state.step,
        jobs,
    };
    // Block i goes into the buffer that held block i last time, where that has room for it
    // now; otherwise into one with room for what it will take by its world's end. So
    // encoding seldom reallocates, and a run's later checkpoints write into memory its first
    // one touched (fresh pages can cost more than the encoding: see docs/performance.md).
    let mut spare = spare.into_iter();
    let mut buffer = |(now, end): (usize, usize)| {
        let mut buffer = match spare.next() {
            Some(mut buffer) if buffer.capacity() >= now => {
                buffer.clear();
                buffer
            }
            _ => Vec::with_capacity(end),
        };
        buffer.extend_from_slice(&[0; 4]);
        buffer
    };
    let framed = |encoded: postcard::Result<Vec<u8>>| {
        let mut block = encoded.expect("a state always serializes");
        let length = u32::try_from(block.len() - 4).unwrap_or(u32::MAX);
        block[..4].copy_from_slice(&length.to_le_bytes());
        block
    };
    let first = framed(postcard::to_extend(&outline, buffer((0, 0))));
    let buffers: Vec<Vec<u8>> = pieces.iter().map(|piece| buffer(piece.room())).collect();
    let mut blocks = vec![first];
    blocks.par_extend(pieces.into_par_iter().zip(buffers).map(|(piece, buffer)| {
        framed(match piece {
            Piece::Robots(r) => postcard::to_extend(&r, buffer),
            Piece::Needs(n) => postcard::to_extend(n, buffer),
            Piece::Objects(o) => postcard::to_extend(o, buffer),
        })
    }));
    blocks
}

/// The binary checkpoint of `state` with `header`, as the pieces of the file in order: its
/// opening (up to the header), its blocks, the closing zero length and the CRC.
fn encode_bin(
    header: &Header,
    state: &StateView,
    spare: Vec<Vec<u8>>,
) -> Result<Vec<Vec<u8>>, CheckpointError> {
    let header = postcard::to_allocvec(header).expect("a header always serializes");
    let mut opening = Vec::with_capacity(MAGIC.len() + 12 + header.len());
    opening.extend_from_slice(MAGIC);
    opening.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    opening.extend_from_slice(&(header.len() as u64).to_le_bytes());
    opening.extend_from_slice(&header);
    let mut pieces = vec![opening];
    pieces.extend(blocks_of(state, spare));
    if let Some(block) = pieces[1..].iter().find(|b| b.len() - 4 > MOST_BLOCK_BYTES) {
        return Err(CheckpointError::TooLarge {
            bytes: block.len() - 4,
        });
    }
    pieces.push(vec![0; 4]);
    let sums: Vec<crc32fast::Hasher> = (pieces.par_iter())
        .map(|piece| {
            let mut sum = crc32fast::Hasher::new();
            sum.update(piece);
            sum
        })
        .collect();
    let mut crc = crc32fast::Hasher::new();
    sums.iter().for_each(|sum| crc.combine(sum));
    pieces.push(crc.finalize().to_le_bytes().to_vec());
    Ok(pieces)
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
    let mut blocks: Vec<&[u8]> = Vec::new();
    loop {
        let length = u32_of(take(&mut rest, 4).ok_or_else(cut)?) as usize;
        if length == 0 {
            break;
        }
        blocks.push(take(&mut rest, length).ok_or_else(cut)?);
    }
    if !rest.is_empty() {
        return Err(damaged(path, "it has bytes after its last block"));
    }
    let state =
        assemble(&blocks).map_err(|e| damaged(path, format!("its state does not decode: {e}")))?;
    Ok(Checkpoint { header, state })
}

/// The value that `block` holds, with nothing after it.
fn whole<T: serde::de::DeserializeOwned>(block: &[u8]) -> Result<T, String> {
    match postcard::take_from_bytes(block) {
        Ok((value, [])) => Ok(value),
        Ok((_, rest)) => Err(format!("a block has {} bytes after its value", rest.len())),
        Err(e) => Err(e.to_string()),
    }
}

/// The state from its blocks, as [`blocks_of`] made them.
fn assemble(blocks: &[&[u8]]) -> Result<ExperimentState, String> {
    let (first, rest) = blocks.split_first().ok_or("it has no blocks")?;
    let outline: Outline<WorldResults, Vec<CaregiverState>> = whole(first)?;
    let mut rest = rest.iter();
    let mut next = |n: u32| -> Result<Vec<&[u8]>, String> {
        (0..n)
            .map(|_| {
                rest.next()
                    .copied()
                    .ok_or_else(|| "blocks are missing".to_owned())
            })
            .collect()
    };
    fn decode<T: serde::de::DeserializeOwned + Send>(blocks: Vec<&[u8]>) -> Result<Vec<T>, String> {
        let parts: Vec<Vec<T>> = (blocks.into_par_iter())
            .map(whole)
            .collect::<Result<_, _>>()?;
        Ok(parts.into_iter().flatten().collect())
    }
    let mut jobs = Vec::with_capacity(outline.jobs.len());
    for job in outline.jobs {
        let progress = match job.standing {
            Standing::Done(results) => Progress::Done(results),
            Standing::Running {
                clock,
                caregivers,
                blocks: [robots, needs, objects],
            } => {
                let (r, n, o) = (next(robots)?, next(needs)?, next(objects)?);
                Progress::Running(WorldState {
                    clock,
                    robots: decode::<RobotState>(r)?,
                    needs: decode(n)?,
                    objects: decode(o)?,
                    caregivers,
                })
            }
        };
        jobs.push(JobState {
            point: job.point,
            condition: job.condition,
            reps: job.reps,
            caregivers: job.caregivers,
            progress,
        });
    }
    if next(1).is_ok() {
        return Err("it has blocks left over".into());
    }
    Ok(ExperimentState {
        step: outline.step,
        jobs,
    })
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
    // Text that opens as a checkpoint does is a damaged one where it does not read.
    let begun = text.trim_start().starts_with('(') && text.contains("header:");
    let torn = || {
        damaged(
            path,
            "its checksum does not match: it is torn, cut short or was changed",
        )
    };
    let Some((body, crc)) = text.rsplit_once(RON_CRC) else {
        return Err(if begun {
            damaged(
                path,
                "its last line, the checksum, is missing: it is cut short",
            )
        } else {
            not_one()
        });
    };
    let crc = u32::from_str_radix(crc.trim_end(), 16)
        .map_err(|_| damaged(path, "its checksum line does not read"));
    let whole = crc.map(|crc| crc32fast::hash(body.as_bytes()) == crc);
    let probe: Probe = match ron::from_str(body) {
        Ok(probe) => probe,
        Err(_) if !begun => return Err(not_one()),
        Err(e) => {
            return Err(if whole? {
                damaged(path, format!("it does not decode: {e}"))
            } else {
                torn()
            });
        }
    };
    if probe.header.format != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            path: path.to_owned(),
            found: probe.header.format,
        });
    }
    if !whole? {
        return Err(torn());
    }
    ron::from_str(body).map_err(|e| damaged(path, format!("it does not decode: {e}")))
}
