//! Checkpoint files: any bytes give a checkpoint or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|bytes: &[u8]| {
    let _ = motorlex::checkpoint::decode(Path::new("fuzz.bin"), bytes);
});
