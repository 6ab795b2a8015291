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
            Error::Input(_) | Error::Usage(_) | Error::OutputFolder { .. } => 2,
            Error::Output { .. } => 1,
        }
    }
}
