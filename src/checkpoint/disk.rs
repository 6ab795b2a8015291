//! How a checkpoint's bytes reach the disk: by direct I/O where the filesystem takes it, so
//! that they go from the run's buffers to the disk without passing through pages of the
//! system's cache, which the kernel would first have to allocate and clear (on a machine
//! that hands free memory back to its host, that costs more than writing: see
//! docs/performance.md, "Checkpoints"); through the cache on filesystems and systems without
//! it.

use std::fs::File;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// Direct I/O writes whole blocks from and to addresses aligned to this many bytes (a
/// multiple of every logical block size in common use).
const ALIGN: usize = 4096;

/// Bytes a direct write hands over at a time (a multiple of [`ALIGN`]).
pub(super) const RUN: usize = 8 << 20;

/// A file being written, and how.
pub(super) struct Target {
    file: File,
    path: PathBuf,
    direct: bool,
}

/// Creates (or empties) the file at `path` for writing, for direct I/O where the filesystem
/// takes it.
pub(super) fn create(path: &Path) -> io::Result<Target> {
    #[cfg(target_os = "linux")]
    {
        use std::os::unix::fs::OpenOptionsExt;
        let mut options = std::fs::OpenOptions::new();
        options.write(true).create(true).truncate(true);
        match options.custom_flags(libc::O_DIRECT).open(path) {
            Ok(file) => {
                let path = path.to_path_buf();
                return Ok(Target {
                    file,
                    path,
                    direct: true,
                });
            }
            // A filesystem without direct I/O refuses the flag.
            Err(e) if e.kind() == io::ErrorKind::InvalidInput => {}
            Err(e) => return Err(e),
        }
    }
    Ok(Target {
        file: File::create(path)?,
        path: path.to_path_buf(),
        direct: false,
    })
}

impl Target {
    /// Whether its writes bypass the system's cache.
    #[cfg(test)]
    fn direct(&self) -> bool {
        self.direct
    }

    /// Writes `pieces` one after another from the file's start, then syncs it. Direct writes
    /// go through `stage` (kept by the caller for the next file) in runs of `run` bytes (a
    /// multiple of 4096), the last one padded with zeros that are then cut off. Should the
    /// system refuse one (a device with larger blocks, a short write at a file-size limit),
    /// the file is written again through the cache, so that a failure says what the disk
    /// says.
    pub(super) fn write_and_sync(
        self,
        pieces: &[Vec<u8>],
        stage: &mut Vec<u8>,
        run: usize,
    ) -> io::Result<()> {
        if self.direct {
            match write_direct(&self.file, pieces, stage, run) {
                Ok(()) => return self.file.sync_all(),
                Err(e) if e.kind() != io::ErrorKind::InvalidInput => return Err(e),
                Err(_) => {}
            }
        }
        let file = match self.direct {
            true => File::create(&self.path)?,
            false => self.file,
        };
        let mut out = &file;
        pieces.iter().try_for_each(|piece| out.write_all(piece))?;
        file.sync_all()
    }
}

/// Writes `pieces` into `file` (open for direct I/O, empty) through `stage`, in aligned runs
/// of `run` bytes; the last run padded to whole blocks, the file then cut to the pieces'
/// length. Refuses (as the system would) runs that are not whole blocks.
fn write_direct(
    mut file: &File,
    pieces: &[Vec<u8>],
    stage: &mut Vec<u8>,
    run: usize,
) -> io::Result<()> {
    if run == 0 || !run.is_multiple_of(ALIGN) {
        return Err(io::ErrorKind::InvalidInput.into());
    }
    stage.resize(run + ALIGN, 0);
    let start = stage.as_ptr().align_offset(ALIGN);
    let Some(run) = stage.get_mut(start..start.saturating_add(run)) else {
        // No aligned address in the stage (`align_offset` may give up).
        return Err(io::ErrorKind::InvalidInput.into());
    };
    let (mut filled, mut length) = (0, 0u64);
    for piece in pieces {
        let mut rest = piece.as_slice();
        while !rest.is_empty() {
            let n = rest.len().min(run.len() - filled);
            run[filled..filled + n].copy_from_slice(&rest[..n]);
            (filled, rest, length) = (filled + n, &rest[n..], length + n as u64);
            if filled == run.len() {
                file.write_all(run)?;
                filled = 0;
            }
        }
    }
    if filled > 0 {
        let padded = filled.next_multiple_of(ALIGN);
        run[filled..padded].fill(0);
        file.write_all(&run[..padded])?;
    }
    file.set_len(length)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Pieces of awkward lengths (empty, one byte, across and exactly at run ends), each
    /// byte telling its place.
    fn pieces() -> Vec<Vec<u8>> {
        let mut at = 0u32;
        [0, 1, 4095, 4096, 3 * 4096, 10_000, 0, 12_289, 7]
            .into_iter()
            .map(|n| {
                (0..n)
                    .map(|_| {
                        at += 1;
                        (at % 251) as u8
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_file_holds_its_pieces_end_to_end_written_directly_or_not() {
        let dir = tempfile::tempdir().unwrap();
        let pieces = pieces();
        let whole = pieces.concat();
        let mut stage = Vec::new();
        for run in [4096, 2 * 4096, RUN] {
            let path = dir.path().join(format!("run{run}"));
            let target = create(&path).unwrap();
            let direct = target.direct();
            target.write_and_sync(&pieces, &mut stage, run).unwrap();
            let read = std::fs::read(&path).unwrap();
            assert!(read == whole, "runs of {run} (direct I/O: {direct})");
        }
        // Written again from its start, a file keeps nothing of its longer past.
        let path = dir.path().join("again");
        create(&path)
            .unwrap()
            .write_and_sync(&pieces, &mut stage, RUN)
            .unwrap();
        create(&path)
            .unwrap()
            .write_and_sync(&pieces[..3], &mut stage, RUN)
            .unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), pieces[..3].concat());
    }

    #[test]
    fn a_refused_direct_write_is_done_again_through_the_cache() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("refused");
        let pieces = pieces();
        // A longer file taken for direct I/O whatever its filesystem, written in runs of part
        // of a block, which are refused as the system refuses writes of part of a block: it
        // still comes out whole, and holds nothing of what it held.
        std::fs::write(&path, vec![9u8; 100_000]).unwrap();
        let file = File::options().write(true).open(&path).unwrap();
        let target = Target {
            file,
            path: path.clone(),
            direct: true,
        };
        let mut stage = Vec::new();
        target.write_and_sync(&pieces, &mut stage, 1000).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), pieces.concat());
    }
}
