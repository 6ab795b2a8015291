//! The antennas' expressions: after each iteration the robot shows satisfaction (a quick
//! mirrored wiggle) or frustration (both antennas droop outward, hold, and rise), as short
//! joint trajectories of the two antenna joints.
//!
//! Pure code: no ECS. Radians.

use crate::motion::minimum_jerk;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What the antennas show.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Feeling {
    /// The active need was satisfied.
    Satisfied = 0,
    /// It was not.
    Frustrated = 1,
}

impl Feeling {
    /// Both feelings, in index order.
    pub const ALL: [Feeling; 2] = [Feeling::Satisfied, Feeling::Frustrated];
}

/// Peak angle of the satisfied wiggle, rad.
const WIGGLE: f64 = 0.5;
/// How far a frustrated antenna droops, rad.
const DROOP: f64 = 1.0;

/// `feeling` as `steps` samples (at least 2) of (left, right) antenna angles, each clamped to
/// its joint's `limits` (lower, upper); both start and end at 0.
pub fn antennas(feeling: Feeling, limits: [(f64, f64); 2], steps: usize) -> Vec<[f64; 2]> {
    let steps = steps.max(2);
    (0..steps)
        .map(|s| {
            let t = s as f64 / (steps - 1) as f64;
            let left = match feeling {
                // Three wiggles inside a smooth envelope.
                Feeling::Satisfied => WIGGLE * (6.0 * PI * t).sin() * (PI * t).sin(),
                // Down over the first 40 %, held, up over the last 40 %.
                Feeling::Frustrated => {
                    DROOP * minimum_jerk(t / 0.4).min(minimum_jerk((1.0 - t) / 0.4))
                }
            };
            // The antennas mirror each other.
            [left, -left]
        })
        .map(|[l, r]| {
            [
                l.clamp(limits[0].0, limits[0].1),
                r.clamp(limits[1].0, limits[1].1),
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const FREE: [(f64, f64); 2] = [(-2.6, 2.6), (-2.6, 2.6)];

    #[test]
    fn expressions_start_and_end_at_rest_and_differ() {
        let happy = antennas(Feeling::Satisfied, FREE, 40);
        let sad = antennas(Feeling::Frustrated, FREE, 40);
        for t in [&happy, &sad] {
            assert_eq!(t.len(), 40);
            for end in [t[0], t[39]] {
                assert!(end[0].abs() < 1e-12 && end[1].abs() < 1e-12, "{end:?}");
            }
            assert!(t.iter().all(|[l, r]| (l + r).abs() < 1e-12), "mirrored");
        }
        // Satisfaction swings both ways; frustration droops one way and holds.
        assert!(happy.iter().any(|a| a[0] > 0.2) && happy.iter().any(|a| a[0] < -0.2));
        assert!(sad.iter().all(|a| a[0] >= 0.0));
        assert!((sad[20][0] - DROOP).abs() < 1e-12);
    }

    #[test]
    fn expressions_respect_joint_limits() {
        let tight = [(-0.1, 0.3), (-0.3, 0.1)];
        for feeling in Feeling::ALL {
            for [l, r] in antennas(feeling, tight, 50) {
                assert!((-0.1..=0.3).contains(&l) && (-0.3..=0.1).contains(&r));
            }
        }
    }
}
