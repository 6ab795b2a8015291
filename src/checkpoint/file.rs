//! Checkpoint files: their names, their two encodings, atomic writing, and reading back only
//! what is whole.
//!
//! The binary layout: `MLXCKPT\0`, the format version (u32 LE), the header's length (u64 LE)
//! and the header (postcard), then the state (postcard) in LZ4 blocks of at most
//! [`BLOCK`] bytes, each as its size, its compressed size (u32 LE each) and its bytes, then
//! two zero sizes, then a CRC-32 of everything before it (u32 LE). The RON layout: the
//! checkpoint as RON text, then a line `// crc32 XXXXXXXX` over the text before it.

use super::{Checkpoint, FORMAT_VERSION, Format, Header, Keep};
use crate::experiment::ExperimentState;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

const MAGIC: &[u8; 8] = b"MLXCKPT\0";

/// Most bytes of the encoded state in one LZ4 block.
const BLOCK: usize = 8 << 20;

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

/// Writes a checkpoint into `dir` (created if need be), atomically: to a temporary file,
/// synced, then renamed; with [`Keep::Last`] the earlier ones are removed only then. Returns
/// the file's path.
pub fn write(
    dir: &Path,
    header: &Header,
    state: &ExperimentState,
    format: Format,
    keep: Keep,
) -> Result<PathBuf, CheckpointError> {
    fs::create_dir_all(dir).map_err(io(dir))?;
    let final_path = dir.join(name(header.step, format));
    let temporary = dir.join(format!(".{}.tmp", name(header.step, format)));
    // The temporary file stands from before the encoding to the rename: a run stopped in
    // between leaves only it, which reading never takes for a checkpoint.
    let mut file = File::create(&temporary).map_err(io(&temporary))?;
    let checkpoint = Borrowed { header, state };
    let bytes = match format {
        Format::Bin => encode_bin(&checkpoint),
        Format::Ron => encode_ron(&checkpoint),
    };
    file.write_all(&bytes)
        .and_then(|()| file.sync_all())
        .map_err(|e| {
            let _ = fs::remove_file(&temporary);
            io(&temporary)(e)
        })?;
    drop(file);
    fs::rename(&temporary, &final_path).map_err(io(&final_path))?;
    File::open(dir)
        .and_then(|d| d.sync_all())
        .map_err(io(dir))?;
    if keep == Keep::Last {
        for older in list(dir)?.iter().filter(|f| f.path != final_path) {
            fs::remove_file(&older.path).map_err(io(&older.path))?;
        }
    }
    // Temporary files left by a run killed while writing.
    for entry in fs::read_dir(dir).map_err(io(dir))?.flatten() {
        let file = entry.file_name();
        if file
            .to_str()
            .is_some_and(|f| f.starts_with(".step-") && f.ends_with(".tmp"))
        {
            let _ = fs::remove_file(entry.path());
        }
    }
    Ok(final_path)
}

fn encode_bin(checkpoint: &Borrowed) -> Vec<u8> {
    let header = postcard::to_allocvec(checkpoint.header).expect("a header always serializes");
    let state = postcard::to_allocvec(checkpoint.state).expect("a state always serializes");
    let blocks: Vec<(usize, Vec<u8>)> = state
        .par_chunks(BLOCK)
        .map(|block| (block.len(), lz4_flex::block::compress(block)))
        .collect();
    drop(state);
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
    out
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
    let bytes = fs::read(path).map_err(io(path))?;
    if bytes.starts_with(MAGIC) {
        decode_bin(path, &bytes)
    } else {
        decode_ron(path, &bytes)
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
    let mut state = Vec::new();
    loop {
        let raw = u32_of(take(&mut rest, 4).ok_or_else(cut)?) as usize;
        let size = u32_of(take(&mut rest, 4).ok_or_else(cut)?) as usize;
        if raw == 0 && size == 0 {
            break;
        }
        let block = take(&mut rest, size)
            .filter(|_| raw <= BLOCK)
            .ok_or_else(cut)?;
        let block = lz4_flex::block::decompress(block, raw)
            .map_err(|e| damaged(path, format!("a block does not decompress: {e}")))?;
        state.extend_from_slice(&block);
    }
    let state = postcard::from_bytes(&state)
        .map_err(|e| damaged(path, format!("its state does not decode: {e}")))?;
    Ok(Checkpoint { header, state })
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
