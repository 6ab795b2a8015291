//! What a link is made of, as its URDF gives it: its mass properties.

use super::pose;
use glam::{DQuat, DVec3};

/// A link's mass properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// Mass, kilograms (0 where the URDF gives none).
    pub mass: f64,
    /// Centre of mass in the link's frame, metres.
    pub centre: DVec3,
    /// Orientation of the principal axes in the link's frame.
    pub frame: DQuat,
    /// Moments of inertia about the principal axes, kg m^2 (the inertia tensor's diagonal;
    /// products of inertia are ignored).
    pub moments: DVec3,
}

impl Inertial {
    /// Reads a URDF link's inertial element.
    pub(super) fn of(link: &urdf_rs::Link) -> Self {
        let i = &link.inertial;
        let (_, frame, centre) =
            pose(i.origin.xyz.0, i.origin.rpy.0).to_scale_rotation_translation();
        Self {
            mass: i.mass.value.max(0.0),
            centre,
            frame,
            moments: DVec3::new(i.inertia.ixx, i.inertia.iyy, i.inertia.izz).max(DVec3::ZERO),
        }
    }
}
