//! Gestures as arm joint trajectories: key poses found by inverse kinematics, joined by
//! minimum-jerk segments, sampled at a fixed number of steps; each trajectory records its
//! joint angles and its end-effector path (root frame, metres).
//!
//! Pure code: no ECS.

use crate::kinematics::{Body, BodyError, Chain, Ik, Unreachable};
use crate::lexicon::Gesture;
use crate::placement::Table;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A limb of a body, the arm that gestures: the chain to its tip and the joint of its gripper.
#[derive(Clone, Debug, PartialEq)]
pub struct Limb {
    /// The chain from the root to the tip.
    pub chain: Chain,
    /// Indices (into the body's joints) of the chain's movable joints, shoulder first.
    pub joints: Vec<usize>,
    /// The gripper's joint.
    pub gripper: usize,
}

impl Limb {
    /// The arm ending at link `tip` with gripper joint `gripper`.
    pub fn new(body: &Body, tip: &str, gripper: &str) -> Result<Self, BodyError> {
        let tip = body
            .link(tip)
            .ok_or_else(|| BodyError::NoLink(tip.into()))?;
        let chain = body.chain_to(tip);
        let joints = chain
            .joints
            .iter()
            .copied()
            .filter(|&j| body.joints[j].kind.moves())
            .collect();
        Ok(Self {
            chain,
            joints,
            gripper: body.joint(gripper)?,
        })
    }

    /// Number of recorded joints: the arm's movable joints and the gripper.
    pub fn dof(&self) -> usize {
        self.joints.len() + 1
    }

    /// Positions for every joint of the chain (fixed ones 0) from an arm pose (movable
    /// joints in order, then the gripper, which is not on the chain).
    pub fn chain_positions(&self, pose: &[f64]) -> Vec<f64> {
        let mut arm = pose.iter();
        self.chain
            .joints
            .iter()
            .map(|j| {
                if self.joints.contains(j) {
                    arm.next().copied().unwrap_or(0.0)
                } else {
                    0.0
                }
            })
            .collect()
    }
}

/// Where a gesture goes besides its target object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene {
    /// How far in front of the body (x) and how high (z) a take brings an object, which comes
    /// straight back in its own lane (its y); above the table, which reaches under it (root
    /// frame, metres).
    pub body_point: DVec3,
    /// The caregiver's hand, where a given object goes (root frame, metres).
    pub caregiver_hand: DVec3,
    /// How far short of the object a point stops, metres.
    pub point_short: f64,
    /// Gripper joint position when open and when closed (rad).
    pub gripper: (f64, f64),
}

impl Scene {
    /// Where a take brings an object from `from`: back toward the body in its lane.
    pub fn brought(&self, from: DVec3) -> DVec3 {
        DVec3::new(self.body_point.x, from.y, self.body_point.z)
    }

    /// The table under objects of half size `half` at `homes`, reaching under the body point
    /// and the caregiver's hand, so that what a take brings or a lone give lets go lands on it.
    pub fn table(&self, homes: &[DVec3], half: f64) -> Option<Table> {
        Table::new(homes, &[self.body_point, self.caregiver_hand], half)
    }
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            body_point: DVec3::new(0.30, -0.15, 0.95),
            caregiver_hand: DVec3::new(0.55, -0.10, 1.05),
            point_short: 0.10,
            gripper: (-0.6, 0.3),
        }
    }
}

/// A sampled gesture: joint angles per step (arm joints then gripper) and the tip's path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// Joint positions, one row of `dof` values per step.
    pub angles: Vec<Vec<f64>>,
    /// The end effector's position per step (root frame, metres).
    pub path: Vec<[f64; 3]>,
}

/// The minimum-jerk time scaling: 0 at 0, 1 at 1, zero velocity and acceleration at both ends.
pub fn minimum_jerk(t: f64) -> f64 {
    let t = t.clamp(0.0, 1.0);
    t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
}

/// Plans `gesture` at the object at `object` as `steps` samples (at least 2), from the rest
/// pose (every joint at 0, gripper open). An object the arm cannot reach defeats hold, take and
/// give; point aims at the reachable point on the way to it.
pub fn plan(
    body: &Body,
    arm: &Limb,
    gesture: Gesture,
    object: DVec3,
    scene: &Scene,
    steps: usize,
) -> Result<Trajectory, Unreachable> {
    let ik = Ik::default();
    let dof = arm.dof();
    let (open, closed) = scene.gripper;
    let mut rest = vec![0.0; dof];
    rest[dof - 1] = open;
    // A key pose: the arm's joints from IK to `at`, then the gripper.
    let reach = |at: DVec3, from: &[f64], gripper: f64| -> Result<Vec<f64>, Unreachable> {
        let q = ik.solve(body, &arm.chain, at, &arm.chain_positions(from))?;
        let mut pose: Vec<f64> = arm
            .chain
            .joints
            .iter()
            .zip(&q)
            .filter(|(j, _)| arm.joints.contains(j))
            .map(|(_, &v)| v)
            .collect();
        pose.push(gripper);
        Ok(pose)
    };
    let shoulder = body.joint_origin(arm.joints[0]);
    let keys = match gesture {
        Gesture::Point => {
            let toward = (object - shoulder).normalize_or_zero();
            let mut at = object - toward * scene.point_short;
            // Far out of reach (a metre past every pose's reach): the walk back starts there,
            // not at the object, so that it takes a few dozen steps whatever the distance.
            if let Some((from, bound)) = body.reach_bound(&arm.chain)
                && at.distance(from) > bound + 1.0
            {
                at = from + (at - from).normalize_or_zero() * (bound + 1.0);
            }
            // Out of reach: point as far along the line as the arm gets.
            let mut pose = reach(at, &rest, open);
            while pose.is_err() && (at - shoulder).length() > 0.2 {
                at -= toward * 0.05;
                pose = reach(at, &rest, open);
            }
            vec![rest.clone(), pose?, rest.clone()]
        }
        Gesture::Hold => {
            let grasp = reach(object, &rest, open)?;
            let mut held = grasp.clone();
            held[dof - 1] = closed;
            vec![rest.clone(), grasp, held]
        }
        Gesture::Take | Gesture::Give => {
            let grasp = reach(object, &rest, open)?;
            let mut held = grasp.clone();
            held[dof - 1] = closed;
            let carried = reach(scene.brought(object), &held, closed)?;
            let mut keys = vec![rest.clone(), grasp, held, carried.clone()];
            if gesture == Gesture::Give {
                let handed = reach(scene.caregiver_hand, &carried, closed)?;
                let mut released = handed.clone();
                released[dof - 1] = open;
                keys.extend([handed, released]);
            }
            keys
        }
    };
    Ok(sample(body, arm, &keys, steps.max(2)))
}

/// Minimum-jerk segments through `keys`, `steps` samples in all, with the tip path.
fn sample(body: &Body, arm: &Limb, keys: &[Vec<f64>], steps: usize) -> Trajectory {
    let segments = keys.len() - 1;
    let mut angles = Vec::with_capacity(steps);
    for s in 0..steps {
        let t = s as f64 / (steps - 1) as f64 * segments as f64;
        let k = (t.floor() as usize).min(segments - 1);
        let u = minimum_jerk(t - k as f64);
        angles.push(
            keys[k]
                .iter()
                .zip(&keys[k + 1])
                .map(|(a, b)| a + (b - a) * u)
                .collect::<Vec<f64>>(),
        );
    }
    let path = tip_path(body, arm, angles.iter().map(Vec::as_slice));
    Trajectory { angles, path }
}

/// The end effector's position (root frame, metres) at each arm pose of `poses` (movable
/// joints in order, then the gripper).
pub fn tip_path<'a>(
    body: &Body,
    arm: &Limb,
    poses: impl IntoIterator<Item = &'a [f64]>,
) -> Vec<[f64; 3]> {
    poses
        .into_iter()
        .map(|pose| {
            body.forward(&arm.chain, &arm.chain_positions(pose))
                .translation
                .to_array()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reachy() -> (Body, Limb) {
        let body = Body::from_urdf(include_str!("../assets/reachy_arm.urdf")).unwrap();
        let arm = Limb::new(&body, "right_tip", "r_gripper").unwrap();
        (body, arm)
    }

    const CUP: DVec3 = DVec3::new(0.40, -0.30, 0.90);

    #[test]
    fn an_arm_needs_its_tip_and_gripper() {
        let body = Body::from_urdf(include_str!("../assets/reachy_arm.urdf")).unwrap();
        assert_eq!(
            Limb::new(&body, "left_tip", "r_gripper"),
            Err(BodyError::NoLink("left_tip".into()))
        );
        assert_eq!(
            Limb::new(&body, "right_tip", "l_gripper"),
            Err(BodyError::UnknownJoint("l_gripper".into()))
        );
        assert_eq!(reachy().1.dof(), 8);
    }

    #[test]
    fn minimum_jerk_starts_and_ends_at_rest() {
        assert_eq!((minimum_jerk(0.0), minimum_jerk(1.0)), (0.0, 1.0));
        assert!((minimum_jerk(0.5) - 0.5).abs() < 1e-12);
        let slope = |t: f64| (minimum_jerk(t + 1e-6) - minimum_jerk(t)) / 1e-6;
        assert!(slope(0.0).abs() < 1e-4 && slope(1.0 - 1e-6).abs() < 1e-4);
    }

    #[test]
    fn gestures_go_where_they_should() {
        let (body, arm) = reachy();
        let scene = Scene::default();
        let end = |g| {
            let t = plan(&body, &arm, g, CUP, &scene, 50).unwrap();
            assert_eq!(
                (t.angles.len(), t.angles[0].len(), t.path.len()),
                (50, 8, 50)
            );
            t
        };
        let at = |p: [f64; 3]| DVec3::from_array(p);
        let point = end(Gesture::Point);
        // Its key pose, mid-way through 50 steps, stops short of the cup, and the way there
        // and back never touches it.
        let short = (at(point.path[24]) - CUP).length();
        assert!(
            (short - scene.point_short).abs() < 0.01,
            "a point stops short: {short}"
        );
        let closest = point
            .path
            .iter()
            .map(|&p| (at(p) - CUP).length())
            .fold(f64::INFINITY, f64::min);
        assert!(closest > 0.05, "{closest}");
        assert!(
            (at(point.path[49]) - at(point.path[0])).length() < 1e-9,
            "and comes back to rest"
        );
        let take = end(Gesture::Take);
        assert!(
            take.path.iter().any(|&p| (at(p) - CUP).length() < 5e-3),
            "a take reaches the cup"
        );
        assert!(
            (at(take.path[49]) - scene.brought(CUP)).length() < 5e-3,
            "and brings it to the body"
        );
        assert!(take.angles[49][7] > 0.0, "with the gripper closed");
        let give = end(Gesture::Give);
        assert!(
            give.path
                .iter()
                .any(|&p| (at(p) - scene.caregiver_hand).length() < 5e-3)
        );
        assert!(give.angles[49][7] < 0.0, "the gripper opens to let go");
        let hold = end(Gesture::Hold);
        assert!((at(hold.path[49]) - CUP).length() < 5e-3);
    }

    #[test]
    fn out_of_reach_defeats_a_grasp_but_not_a_point() {
        let (body, arm) = reachy();
        let far = DVec3::new(0.9, -0.3, 0.9);
        let scene = Scene::default();
        assert!(plan(&body, &arm, Gesture::Take, far, &scene, 50).is_err());
        assert!(plan(&body, &arm, Gesture::Hold, far, &scene, 50).is_err());
        let point = plan(&body, &arm, Gesture::Point, far, &scene, 50).unwrap();
        let farthest = point
            .path
            .iter()
            .map(|&p| DVec3::from_array(p).x)
            .fold(f64::MIN, f64::max);
        assert!(
            farthest > 0.5,
            "the arm still extends toward it: {farthest}"
        );
    }

    #[test]
    fn a_take_trajectory_is_pinned() {
        let (body, arm) = reachy();
        let take = plan(&body, &arm, Gesture::Take, CUP, &Scene::default(), 12).unwrap();
        let rounded = |v: f64| (v * 1e4).round() / 1e4;
        let pinned = Trajectory {
            angles: take
                .angles
                .iter()
                .map(|row| row.iter().map(|&v| rounded(v)).collect())
                .collect(),
            path: take.path.iter().map(|p| p.map(rounded)).collect(),
        };
        insta::assert_ron_snapshot!("take_the_cup_12_steps", pinned);
    }
}
