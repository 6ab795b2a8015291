//! Robot descriptions: any text gives a body or an error, never a panic; a body's chains and
//! reach can be computed.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|bytes: &[u8]| {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    if let Ok(body) = motorlex::kinematics::Body::from_urdf(text) {
        for chain in body.chains() {
            let _ = body.reach(&chain);
            let _ = body.reach_bound(&chain);
        }
    }
});
