//! The robot bodies compiled into the binary, named in a scenario's `robot.body` (and by
//! `motorlex robot`) without a path, so that a scenario works wherever its file is.

/// The name of the bundled Reachy-like upper body, `assets/reachy_arm.urdf`.
pub const REACHY_ARM: &str = "reachy_arm";

/// The name of the same body with a shorter arm, `assets/reachy_short_arm.urdf`.
pub const REACHY_SHORT_ARM: &str = "reachy_short_arm";

/// Every bundled body: its name and its URDF text.
const BUNDLED: [(&str, &str); 2] = [
    (REACHY_ARM, include_str!("../../assets/reachy_arm.urdf")),
    (
        REACHY_SHORT_ARM,
        include_str!("../../assets/reachy_short_arm.urdf"),
    ),
];

/// The bundled bodies' names, quoted, e.g. `"reachy_arm" or "reachy_short_arm"`.
pub fn names() -> String {
    let quoted: Vec<String> = BUNDLED
        .iter()
        .map(|(name, _)| format!("\"{name}\""))
        .collect();
    quoted.join(" or ")
}

/// The URDF text of the bundled body called `name`, or `None` where `name` is not one (it is
/// then a path to a user's URDF).
pub fn bundled(name: &str) -> Option<&'static str> {
    BUNDLED
        .iter()
        .find(|(bundled, _)| *bundled == name)
        .map(|(_, urdf)| *urdf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_bundled_arm_is_the_assets_file_and_paths_are_not_names() {
        let file = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/assets/reachy_arm.urdf"
        ))
        .expect("the bundled URDF is in assets/");
        assert_eq!(bundled(REACHY_ARM), Some(file.as_str()));
        let short = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/assets/reachy_short_arm.urdf"
        ))
        .expect("the short-armed URDF is in assets/");
        assert_eq!(bundled(REACHY_SHORT_ARM), Some(short.as_str()));
        assert_eq!(bundled("../assets/reachy_arm.urdf"), None);
        assert_eq!(bundled("reachy_arm.urdf"), None);
        assert_eq!(bundled("Reachy_Arm"), None);
    }
}
