//! Error types, each carrying the place it points at.

use std::fmt;
use std::path::PathBuf;
use thiserror::Error;

/// A problem at a place in an input file: printed as `PATH:LINE:COL: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Located {
    /// The file.
    pub path: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column.
    pub col: usize,
    /// What is wrong, in one sentence.
    pub message: String,
}

impl fmt::Display for Located {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}:{}: {}",
            self.path.display(),
            self.line,
            self.col,
            self.message
        )
    }
}

/// Every problem found in one input file, at least one.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub struct Diagnostics(pub Vec<Located>);

impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.0.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{d}")?;
        }
        Ok(())
    }
}

/// Why a command failed.
#[derive(Debug, Error)]
pub enum Error {
    /// The input is wrong: a scenario, a flag's value, a file (exit code 2).
    #[error("{0}")]
    Input(#[from] Diagnostics),
    /// A command-line value is out of range (exit code 2).
    #[error("{0}")]
    Usage(String),
    /// The output folder cannot be made or cleared (exit code 2: a bad `--out`).
    #[error("cannot use {path} as the output folder: {source}")]
    OutputFolder {
        /// The folder.
        path: PathBuf,
        /// The underlying failure.
        source: std::io::Error,
    },
    /// The worker threads cannot be started (exit code 1: the system failed, not the input).
    #[error("internal failure: cannot start {}: {source}", workers(*.requested))]
    ThreadPool {
        /// The `--threads` asked for; `None` for one thread per core.
        requested: Option<usize>,
        /// The underlying failure.
        source: rayon::ThreadPoolBuildError,
    },
    /// A checkpoint cannot be written or read (exit code 1 where the machine failed, 2 for a
    /// missing, damaged or mismatched checkpoint).
    #[error("{0}")]
    Checkpoint(#[from] crate::checkpoint::CheckpointError),
    /// Said already by the ranks of an MPI run as they agreed not to start: the process only
    /// exits with code `.0`.
    #[error("")]
    Quiet(u8),
    /// The ranks of an MPI run did not agree (exit code 1: one of them failed).
    #[error("internal failure: the ranks' results do not make the whole run: {0}")]
    Ranks(String),
    /// Shards cannot be merged into a run (exit code 2).
    #[error("{0}")]
    Merge(#[from] crate::cli::MergeError),
    /// Writing the results failed (exit code 1).
    #[error("cannot write {path}: {source}")]
    Output {
        /// The file or folder being written.
        path: PathBuf,
        /// The underlying failure.
        source: std::io::Error,
    },
}

impl Error {
    /// The process exit code for this error: 2 for bad input, 1 for internal failures.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Quiet(code) => *code,
            Error::Input(_) | Error::Usage(_) | Error::OutputFolder { .. } | Error::Merge(_) => 2,
            Error::Checkpoint(e) if !e.is_internal() => 2,
            Error::Output { .. }
            | Error::ThreadPool { .. }
            | Error::Checkpoint(_)
            | Error::Ranks(_) => 1,
        }
    }
}

/// The worker threads asked for, in words.
fn workers(requested: Option<usize>) -> String {
    match requested {
        Some(1) => "1 worker thread".to_owned(),
        Some(n) => format!("{n} worker threads"),
        None => "one worker thread per core".to_owned(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The error rayon gives when the system refuses it a thread.
    fn refused() -> rayon::ThreadPoolBuildError {
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .spawn_handler(|_| Err(std::io::Error::other("no more threads")))
            .build()
            .expect_err("a pool whose threads cannot spawn does not build")
    }

    #[test]
    fn a_thread_pool_that_cannot_start_is_an_internal_failure() {
        let e = Error::ThreadPool {
            requested: Some(4),
            source: refused(),
        };
        assert_eq!(e.exit_code(), 1);
        let text = e.to_string();
        assert!(
            text.starts_with("internal failure: cannot start 4 worker threads: ")
                && text.contains("no more threads"),
            "{text}"
        );
        let all = Error::ThreadPool {
            requested: None,
            source: refused(),
        };
        assert!(
            all.to_string()
                .starts_with("internal failure: cannot start one worker thread per core: "),
            "{all}"
        );
    }

    #[test]
    fn bad_input_stays_exit_code_2() {
        let located = Diagnostics(vec![Located {
            path: PathBuf::from("s.ron"),
            line: 3,
            col: 7,
            message: "window must be positive".into(),
        }]);
        assert_eq!(Error::Input(located).exit_code(), 2);
        assert_eq!(
            Error::Usage("--reps must be at least 1".into()).exit_code(),
            2
        );
        let folder = Error::OutputFolder {
            path: PathBuf::from("out"),
            source: std::io::Error::other("a file"),
        };
        assert_eq!(folder.exit_code(), 2);
    }
}
