//! Inverse kinematics: joint positions that put a chain's tip at a target.

use super::{Body, Chain, JointKind};
use glam::{DAffine3, DVec3};
use rand::Rng;
use std::f64::consts::PI;
use thiserror::Error;

/// Inverse kinematics by damped least squares on the tip position, within joint limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ik {
    /// Distance to the target that counts as reached, metres.
    pub tolerance: f64,
    /// Steps per attempt.
    pub steps: usize,
    /// Damping λ of the least-squares step (metres).
    pub damping: f64,
    /// Further starting poses tried when the first one does not reach.
    pub restarts: usize,
}

impl Default for Ik {
    fn default() -> Self {
        Self {
            tolerance: 1e-3,
            steps: 200,
            damping: 0.05,
            restarts: 12,
        }
    }
}

/// An inverse-kinematics target the chain cannot reach.
#[derive(Clone, Copy, Debug, PartialEq, Error)]
#[error("target out of reach: the closest pose found is {closest:.4} m away")]
pub struct Unreachable {
    /// Distance from the best pose found to the target, metres.
    pub closest: f64,
}

impl Ik {
    /// Joint positions of `chain` (one per joint, fixed ones 0) that put its tip at `target`
    /// (root frame), starting from `start` and, failing that, from `restarts` fixed poses;
    /// every position stays within its joint's limits.
    pub fn solve(
        &self,
        body: &Body,
        chain: &Chain,
        target: DVec3,
        start: &[f64],
    ) -> Result<Vec<f64>, Unreachable> {
        // Beyond every pose's reach: judged at once, not by descents that cannot arrive.
        if let Some((shoulder, bound)) = body.reach_bound(chain) {
            let beyond = target.distance(shoulder) - bound;
            if beyond > self.tolerance {
                return Err(Unreachable { closest: beyond });
            }
        }
        let n = chain.joints.len();
        // Fixed restarts: poses spread over the joint ranges by a fixed pseudo-random
        // sequence, so that a start caught at a singularity or a limit has others.
        let mut spread = rand_pcg::Pcg32::new(0x853c_49e6_748f_ea9b, 0xda3e_39cb_94b9_5bdb);
        let starts: Vec<Vec<f64>> = (0..self.restarts)
            .map(|_| {
                chain
                    .joints
                    .iter()
                    .map(|&j| {
                        let joint = &body.joints[j];
                        let (lo, hi) = (joint.lower.max(-PI), joint.upper.min(PI));
                        let u = f64::from(spread.next_u32()) / f64::from(u32::MAX);
                        if joint.kind.moves() && hi > lo {
                            lo + u * (hi - lo)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        let mut best: (f64, Vec<f64>) = (f64::INFINITY, Vec::new());
        for q0 in std::iter::once(start.to_vec()).chain(starts) {
            let mut q = q0;
            q.resize(n, 0.0);
            let error = self.descend(body, chain, target, &mut q);
            if error < best.0 {
                best = (error, q);
            }
            if best.0 <= self.tolerance {
                return Ok(best.1);
            }
        }
        Err(Unreachable { closest: best.0 })
    }

    /// Damped least-squares steps from `q`; returns the final distance to the target.
    fn descend(&self, body: &Body, chain: &Chain, target: DVec3, q: &mut [f64]) -> f64 {
        let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); chain.joints.len()];
        for _ in 0..self.steps {
            // Each movable joint's axis and position in the root frame, and the tip.
            let mut pose = DAffine3::IDENTITY;
            for (k, &j) in chain.joints.iter().enumerate() {
                let joint = &body.joints[j];
                let frame = pose * joint.origin;
                axes[k] = (frame.matrix3 * joint.axis, frame.translation);
                pose *= joint.transform(q[k]);
            }
            let error = target - pose.translation;
            if error.length() <= self.tolerance {
                return error.length();
            }
            // Columns of the position Jacobian: ω × (tip - joint) for rotations, ω for slides.
            let column = |k: usize| {
                let joint = &body.joints[chain.joints[k]];
                let (axis, at) = axes[k];
                match joint.kind {
                    JointKind::Revolute | JointKind::Continuous => {
                        axis.cross(pose.translation - at)
                    }
                    JointKind::Prismatic => axis,
                    JointKind::Fixed => DVec3::ZERO,
                }
            };
            let mut jjt = glam::DMat3::from_diagonal(DVec3::splat(self.damping * self.damping));
            for k in 0..q.len() {
                let c = column(k);
                jjt += glam::DMat3::from_cols(c * c.x, c * c.y, c * c.z);
            }
            let y = jjt.inverse() * error;
            for (k, (value, &j)) in q.iter_mut().zip(&chain.joints).enumerate() {
                let joint = &body.joints[j];
                *value = (*value + column(k).dot(y)).clamp(joint.lower, joint.upper);
            }
        }
        (target - body.forward(chain, q).translation).length()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::tests::right_arm;

    #[test]
    fn inverse_kinematics_reaches_reachable_targets_and_refuses_the_others() {
        use rand::{RngExt, SeedableRng};
        let (body, chain) = right_arm();
        let ik = Ik::default();
        let mut rng = rand_pcg::Pcg32::seed_from_u64(7);
        let arm: Vec<usize> = chain
            .joints
            .iter()
            .copied()
            .filter(|&j| body.joints[j].kind.moves())
            .collect();
        for _ in 0..100 {
            let q: Vec<f64> = chain
                .joints
                .iter()
                .map(|&j| {
                    let joint = &body.joints[j];
                    if joint.kind.moves() {
                        rng.random_range(joint.lower..=joint.upper)
                    } else {
                        0.0
                    }
                })
                .collect();
            let target = body.forward(&chain, &q).translation;
            let solved = ik
                .solve(&body, &chain, target, &vec![0.0; chain.joints.len()])
                .expect("reachable");
            let reached = body.forward(&chain, &solved).translation;
            assert!(
                (reached - target).length() < 5e-3,
                "{target} reached {reached}"
            );
            for (&j, &v) in chain.joints.iter().zip(&solved) {
                let joint = &body.joints[j];
                assert!(
                    joint.lower - 1e-12 <= v && v <= joint.upper + 1e-12 || !joint.kind.moves()
                );
            }
        }
        assert_eq!(arm.len(), 7);
        let shoulder = body.joint_origin(arm[0]);
        for far in [
            DVec3::new(1.0, -0.2, 1.0),
            shoulder + DVec3::new(0.5, -0.5, 0.3),
        ] {
            let err = ik.solve(&body, &chain, far, &[]).unwrap_err();
            assert!(err.closest > 0.05, "{far}: {err}");
        }
    }
}
