//! The `motorlex` binary: parses the command line and maps errors to exit codes
//! (0 ok, 2 bad input, 1 internal failure).

use clap::Parser;
use motorlex::cli::{Cli, execute};
use std::process::ExitCode;

#[global_allocator]
static ALLOCATOR: motorlex::allocator::Allocator = motorlex::allocator::Allocator;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => e.exit(),
    };
    match execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if !matches!(e, motorlex::error::Error::Quiet(_)) {
                eprintln!("{e}");
            }
            ExitCode::from(e.exit_code())
        }
    }
}
