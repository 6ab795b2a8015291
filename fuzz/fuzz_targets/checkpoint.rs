//! Checkpoint files: any bytes give a checkpoint or an error, never a panic. Each input is
//! read twice: as it is, and with its checksum made right (the CRC-32 at the end of a binary
//! checkpoint, or the last line of a RON one), so that mutations get past the checksum to the
//! decoding behind it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

/// `bytes` with the checksum that the format puts after them made right.
fn summed(bytes: &[u8]) -> Vec<u8> {
    if bytes.starts_with(b"MLXCKPT\0") && bytes.len() >= 12 {
        let (body, _) = bytes.split_at(bytes.len() - 4);
        let crc = crc32fast::hash(body);
        return [body, &crc.to_le_bytes()].concat();
    }
    let text = String::from_utf8_lossy(bytes);
    let body = text.rsplit_once("\n// crc32 ").map_or(&*text, |(body, _)| body);
    let crc = crc32fast::hash(body.as_bytes());
    format!("{body}\n// crc32 {crc:08x}\n").into_bytes()
}

fuzz_target!(|bytes: &[u8]| {
    let path = Path::new("fuzz.bin");
    let _ = motorlex::checkpoint::decode(path, bytes);
    let _ = motorlex::checkpoint::decode(path, &summed(bytes));
});
