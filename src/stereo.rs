//! Stereo vision: two pinhole cameras side by side; an object's centre is projected into both
//! images, and the horizontal shift between them (the disparity, d = f B / Z) gives its depth.
//!
//! Pure code: no ECS. Frames: x forward (the optical axis), y left, z up; metres, radians, pixels.

use glam::{DAffine3, DVec3};
use rand::{Rng, RngExt};

/// Two identical pinhole cameras, `baseline` apart along the rig's y axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StereoRig {
    /// The rig's frame (the point between the cameras) in the root frame.
    pub pose: DAffine3,
    /// Distance between the cameras, metres (Reachy: 0.0725).
    pub baseline: f64,
    /// Image width, pixels.
    pub width: f64,
    /// Horizontal field of view, radians.
    pub hfov: f64,
    /// Vertical field of view, radians.
    pub vfov: f64,
}

/// Where an object's centre falls in the two images (pixels from each image's centre, u to
/// the right).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projection {
    /// Horizontal image coordinate in the left camera.
    pub left: f64,
    /// Horizontal image coordinate in the right camera.
    pub right: f64,
}

impl Projection {
    /// The disparity, left minus right, pixels (positive in front of the rig).
    pub fn disparity(self) -> f64 {
        self.left - self.right
    }
}

impl StereoRig {
    /// Reachy's head cameras at `pose`: 72.5 mm apart, 640 px wide, 65 deg by 50 deg.
    pub fn reachy(pose: DAffine3) -> Self {
        Self {
            pose,
            baseline: 0.0725,
            width: 640.0,
            hfov: 65f64.to_radians(),
            vfov: 50f64.to_radians(),
        }
    }

    /// Focal length in pixels, from the width and the horizontal field of view.
    pub fn focal(&self) -> f64 {
        self.width / 2.0 / (self.hfov / 2.0).tan()
    }

    /// The images of `point` (root frame), or `None` when either camera does not see it
    /// (behind the rig or outside the field of view).
    pub fn project(&self, point: DVec3) -> Option<Projection> {
        self.project_local(self.pose.inverse().transform_point3(point), self.focal())
    }

    /// [`StereoRig::project`] of `p`, a point in the rig's frame, with focal length `f`.
    fn project_local(&self, p: DVec3, f: f64) -> Option<Projection> {
        let (half_w, half_v) = ((self.hfov / 2.0).tan(), (self.vfov / 2.0).tan());
        let mut image = [0.0; 2];
        for (u, side) in image.iter_mut().zip([1.0, -1.0]) {
            let (x, y, z) = (p.x, p.y - side * self.baseline / 2.0, p.z);
            if x <= 0.0 || (y / x).abs() > half_w || (z / x).abs() > half_v {
                return None;
            }
            *u = -f * y / x;
        }
        Some(Projection {
            left: image[0],
            right: image[1],
        })
    }

    /// Depth (distance along the optical axis, metres) for a disparity of `disparity` pixels.
    pub fn depth(&self, disparity: f64) -> f64 {
        self.focal() * self.baseline / disparity
    }

    /// The position of `point` as the rig estimates it, each image coordinate perturbed by
    /// Gaussian noise of `noise` pixels (sd); `None` when not seen or the noisy disparity is
    /// not positive.
    pub fn estimate<R: Rng + ?Sized>(
        &self,
        point: DVec3,
        noise: f64,
        rng: &mut R,
    ) -> Option<DVec3> {
        // The pose's inverse and the focal length, computed once for the look.
        let (truth, f) = (self.pose.inverse().transform_point3(point), self.focal());
        let seen = self.project_local(truth, f)?;
        let left = seen.left + noise * gaussian(rng);
        let right = seen.right + noise * gaussian(rng);
        let d = left - right;
        if d <= 0.0 {
            return None;
        }
        let depth = f * self.baseline / d;
        // Lateral position from the mean image coordinate, height from the true ray.
        let u = (left + right) / 2.0;
        let local = DVec3::new(depth, -u * depth / f, truth.z / truth.x * depth);
        Some(self.pose.transform_point3(local))
    }
}

/// How a robot judges by eye whether an object is within reach: its stereo rig, the pixel
/// noise of its images, and how far its arm reaches from the shoulder.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReachByEye {
    /// The head's cameras.
    pub rig: StereoRig,
    /// Image noise, pixels (sd of each image coordinate).
    pub noise: f64,
    /// The shoulder (the arm's first movable joint), root frame, metres.
    pub shoulder: DVec3,
    /// The arm's reach from the shoulder, metres.
    pub reach: f64,
}

impl ReachByEye {
    /// Whether the object centred at `point` (root frame) looks within reach: both cameras
    /// see it and its estimated position is no farther from the shoulder than the arm reaches.
    pub fn looks_within<R: Rng + ?Sized>(&self, point: DVec3, rng: &mut R) -> bool {
        self.rig
            .estimate(point, self.noise, rng)
            .is_some_and(|seen| seen.distance(self.shoulder) <= self.reach)
    }
}

/// The pose of a rig between cameras at `left` and `right` (root frame, the head at rest)
/// once the head has turned (yaw, then pitch, no roll) to look straight at `at`: x toward
/// `at`, y level and to the left, z up from the image.
pub fn looking_at(left: DVec3, right: DVec3, at: DVec3) -> DAffine3 {
    let centre = (left + right) / 2.0;
    let x = (at - centre).normalize_or(DVec3::X);
    let y = DVec3::Z.cross(x).normalize_or(DVec3::Y);
    DAffine3::from_mat3_translation(glam::DMat3::from_cols(x, y, x.cross(y)), centre)
}

/// A standard normal sample (Box-Muller).
fn gaussian<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    let u1: f64 = rng.random::<f64>().max(f64::MIN_POSITIVE);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Role, stream};

    fn rig() -> StereoRig {
        StereoRig::reachy(DAffine3::IDENTITY)
    }

    #[test]
    fn disparity_follows_f_b_over_z() {
        let rig = rig();
        assert!((rig.focal() - 502.3).abs() < 0.5, "{}", rig.focal());
        let d = |z: f64| rig.project(DVec3::new(z, 0.0, 0.0)).unwrap().disparity();
        assert!((d(0.5) - 72.8).abs() < 0.2 && (d(1.0) - 36.4).abs() < 0.1);
        assert!((rig.depth(d(0.7)) - 0.7).abs() < 1e-12);
    }

    #[test]
    fn unseen_objects_give_nothing() {
        let rig = rig();
        assert!(rig.project(DVec3::new(-0.5, 0.0, 0.0)).is_none(), "behind");
        assert!(
            rig.project(DVec3::new(0.5, 0.5, 0.0)).is_none(),
            "45 deg to the side, beyond 32.5"
        );
        assert!(rig.project(DVec3::new(0.5, 0.0, 0.4)).is_none(), "too high");
        assert!(rig.project(DVec3::new(0.5, 0.2, 0.1)).is_some());
    }

    #[test]
    fn depth_error_grows_with_distance_as_the_disparity_model_predicts() {
        // With noise sd σ per image, the disparity's sd is √2 σ and the depth's about
        // Z² / (f B) · √2 σ: ~7 mm per pixel at 0.5 m, four times that at 1 m.
        let rig = rig();
        let mut rng = stream(3, 0, 0, Role::Robot, 0);
        let spread = |z: f64, rng: &mut crate::rng::AgentRng| {
            let depths: Vec<f64> = (0..4000)
                .filter_map(|_| rig.estimate(DVec3::new(z, 0.05, -0.1), 1.0, rng))
                .map(|p| p.x)
                .collect();
            crate::stats::mean_sd(&depths).1
        };
        let (near, far) = (spread(0.5, &mut rng), spread(1.0, &mut rng));
        let per_pixel = |z: f64| z * z / (rig.focal() * rig.baseline);
        assert!((per_pixel(0.5) - 0.0069).abs() < 2e-4, "{}", per_pixel(0.5));
        assert!(
            (near / (per_pixel(0.5) * 2f64.sqrt()) - 1.0).abs() < 0.1,
            "{near}"
        );
        assert!((far / near - 4.0).abs() < 0.5, "{far} / {near}");
    }

    #[test]
    fn estimates_are_exact_without_noise() {
        // The head 1.15 m up, looking 0.4 rad down at the table.
        let pose = DAffine3::from_rotation_translation(
            glam::DQuat::from_rotation_y(0.4),
            DVec3::new(0.02, 0.0, 1.15),
        );
        let rig = StereoRig::reachy(pose);
        let mut rng = stream(1, 0, 0, Role::Robot, 0);
        let cup = DVec3::new(0.45, -0.10, 0.90);
        let seen = rig.estimate(cup, 0.0, &mut rng).unwrap();
        assert!((seen - cup).length() < 1e-9, "{seen}");
    }

    #[test]
    fn a_head_turned_toward_a_point_sees_it_centred() {
        let (left, right) = (DVec3::new(0.05, 0.036, 1.2), DVec3::new(0.05, -0.036, 1.2));
        let table = DVec3::new(0.45, -0.2, 0.9);
        let rig = StereoRig::reachy(looking_at(left, right, table));
        let seen = rig.project(table).unwrap();
        assert!((seen.left + seen.right).abs() < 1e-9, "centred: {seen:?}");
        let local = rig.pose.inverse().transform_point3(table);
        assert!(
            local.y.abs() < 1e-12 && local.z.abs() < 1e-12 && local.x > 0.5,
            "{local}"
        );
        // No roll: the rig's y axis stays level.
        assert!(rig.pose.matrix3.y_axis.z.abs() < 1e-12);
        // Straight ahead, the rig is the head at rest.
        let ahead = looking_at(left, right, DVec3::new(1.0, 0.0, 1.2));
        assert!((ahead.matrix3 - glam::DMat3::IDENTITY).abs_diff_eq(glam::DMat3::ZERO, 1e-12));
    }

    #[test]
    fn reach_by_eye_errs_only_near_the_edge_of_reach() {
        let (left, right) = (DVec3::new(0.05, 0.036, 1.2), DVec3::new(0.05, -0.036, 1.2));
        let shoulder = DVec3::new(0.0, -0.19, 1.0);
        let eye = ReachByEye {
            rig: StereoRig::reachy(looking_at(left, right, DVec3::new(0.45, -0.2, 0.9))),
            noise: 1.0,
            shoulder,
            reach: 0.6,
        };
        let mut rng = stream(5, 0, 0, Role::Robot, 0);
        let share = |point: DVec3, rng: &mut crate::rng::AgentRng| {
            (0..1000).filter(|_| eye.looks_within(point, rng)).count() as f64 / 1000.0
        };
        let toward = (DVec3::new(0.45, -0.2, 0.9) - shoulder).normalize();
        assert_eq!(
            share(shoulder + toward * 0.45, &mut rng),
            1.0,
            "well within"
        );
        assert_eq!(
            share(shoulder + toward * 0.75, &mut rng),
            0.0,
            "well beyond"
        );
        let edge = share(shoulder + toward * 0.6, &mut rng);
        assert!((0.2..0.8).contains(&edge), "at the edge: {edge}");
        assert_eq!(
            share(DVec3::new(-0.5, 0.0, 1.0), &mut rng),
            0.0,
            "behind the head"
        );
    }
}
