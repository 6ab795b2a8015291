//! Scenario text, parsed and compiled: any input gives a setup or located diagnostics, never
//! a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    if let Err(diagnostics) = motorlex::scenario::plan(Path::new("fuzz.ron"), text) {
        assert!(!diagnostics.0.is_empty());
        for d in &diagnostics.0 {
            assert!(d.line >= 1 && d.col >= 1, "{d}");
        }
    }
});
