//! What stays put through a replay: the robot's body from its URDF (links, joints, solids),
//! its arm, cameras and antennas, the table, the objects and the caregiver's hand; and the
//! names the page shows. Root frame, metres, radians; a pose is 12 numbers, the rotation's
//! three columns then the translation.

use crate::kinematics::{JointKind, Solid};
use crate::lexicon::Gesture;
use crate::motion::Scene as Points;
use crate::scenario::Setup;
use glam::DAffine3;
use serde::Serialize;

/// The scene of a replay, as the page reads it.
#[derive(Clone, Debug, Serialize)]
pub struct Scene {
    /// The scenario's name.
    pub scenario: String,
    /// The robot's body, if the scenario has one.
    pub body: Option<BodyView>,
    /// The head's stereo cameras, if the robot judges reach by eye.
    pub cameras: Option<CamerasView>,
    /// The table's top: its lowest and highest x and y, and its height.
    pub table: Option<[f64; 5]>,
    /// The objects, by index.
    pub objects: Vec<ObjectView>,
    /// Half the side of an object's cube.
    pub half: f64,
    /// Where the caregiver holds out its hand.
    pub hand: [f64; 3],
    /// Where a take brings an object (its lane's y aside).
    pub body_point: [f64; 3],
    /// Gripper joint positions open and closed.
    pub gripper: (f64, f64),
    /// kinematic or dynamic.
    pub physics: String,
    /// The needs' names, by index.
    pub needs: Vec<String>,
    /// Every word of the dictionary, by id.
    pub words: Vec<String>,
    /// The gestures' verbs, by gesture index.
    pub gestures: Vec<&'static str>,
    /// The caregiver's label for each (gesture, object), at `gesture * objects + object`.
    pub labels: Vec<String>,
}

/// A body as the page draws and moves it.
#[derive(Clone, Debug, Serialize)]
pub struct BodyView {
    /// The robot's name.
    pub name: String,
    /// Link names, by index.
    pub links: Vec<String>,
    /// Each link's solids, by link index.
    pub shapes: Vec<Vec<ShapeView>>,
    /// The joints.
    pub joints: Vec<JointView>,
    /// The root link.
    pub root: usize,
    /// The joints a trajectory row drives: the arm's movable joints in order, then the
    /// gripper's.
    pub driven: Vec<usize>,
    /// The arm's tip link.
    pub tip: usize,
    /// The antennas' joints, left then right, if the robot has both.
    pub antennas: Option<[usize; 2]>,
    /// The antennas' trajectories, satisfied then frustrated: (left, right) per sample.
    pub expressions: Option<[Vec<[f64; 2]>; 2]>,
}

/// A solid of a link.
#[derive(Clone, Debug, Serialize)]
pub struct ShapeView {
    /// box, cylinder, capsule or sphere.
    pub kind: &'static str,
    /// Its pose in the link's frame.
    pub origin: [f64; 12],
    /// A box's sides; a cylinder's or capsule's radius and length; a sphere's radius.
    pub size: Vec<f64>,
}

/// A joint of the body.
#[derive(Clone, Debug, Serialize)]
pub struct JointView {
    /// Its name.
    pub name: String,
    /// revolute, prismatic or fixed (continuous joints are revolute here).
    pub kind: &'static str,
    /// Parent link.
    pub parent: usize,
    /// Child link.
    pub child: usize,
    /// The joint frame in the parent link's frame.
    pub origin: [f64; 12],
    /// Unit axis in the joint frame.
    pub axis: [f64; 3],
}

/// The two cameras of the head.
#[derive(Clone, Debug, Serialize)]
pub struct CamerasView {
    /// The rig's frame (between the cameras, x along the optical axis).
    pub pose: [f64; 12],
    /// Distance between the cameras along the rig's y.
    pub baseline: f64,
    /// Horizontal and vertical fields of view.
    pub fov: [f64; 2],
}

/// An object on the table.
#[derive(Clone, Debug, Serialize)]
pub struct ObjectView {
    /// Its name.
    pub name: String,
    /// Where it stands at the start.
    pub home: [f64; 3],
}

/// A pose as the page reads it.
fn pose(a: DAffine3) -> [f64; 12] {
    let m = a.matrix3.to_cols_array();
    let t = a.translation.to_array();
    std::array::from_fn(|i| if i < 9 { m[i] } else { t[i - 9] })
}

impl Scene {
    /// The scene of robot `robot` of `setup` (an index of a repetition) and its table.
    pub fn of(setup: &Setup, robot: u32) -> Self {
        let embodied = setup.body_of(robot);
        let dictionary = &setup.dictionary;
        let words = (0..dictionary.len())
            .map(|w| dictionary.text(w as u16).to_owned())
            .collect();
        let labels = Gesture::ALL
            .iter()
            .flat_map(|&g| (0..setup.objects.len()).map(move |o| (g, o as u8)))
            .map(|(g, o)| {
                let label = setup.caregiver.phrases.label(g, o);
                let words: Vec<&str> = label.iter().map(|&w| dictionary.text(w)).collect();
                words.join(" ")
            })
            .collect();
        let points = Points::default();
        Self {
            scenario: setup.name.clone(),
            body: embodied.limb.as_deref().map(|(body, arm)| {
                let named = &setup.robot_of(robot).antennas;
                let antennas = [&named.0, &named.1].map(|name| body.joint(name).ok());
                let mut driven = arm.joints.clone();
                driven.push(arm.gripper);
                BodyView {
                    name: body.name.clone(),
                    links: body.links.clone(),
                    shapes: body
                        .shapes
                        .iter()
                        .map(|s| s.iter().map(shape).collect())
                        .collect(),
                    joints: body.joints.iter().map(joint).collect(),
                    root: body.root,
                    driven,
                    tip: arm.chain.tip,
                    antennas: match antennas {
                        [Some(l), Some(r)] => Some([l, r]),
                        _ => None,
                    },
                    expressions: embodied.expressions.clone(),
                }
            }),
            cameras: embodied.eyes.map(|e| CamerasView {
                pose: pose(e.rig.pose),
                baseline: e.rig.baseline,
                fov: [e.rig.hfov, e.rig.vfov],
            }),
            table: setup.table.map(|t| [t.lo.x, t.lo.y, t.hi.x, t.hi.y, t.top]),
            objects: setup
                .objects
                .iter()
                .map(|o| ObjectView {
                    name: dictionary.text(o.name).to_owned(),
                    home: o.position.as_dvec3().to_array(),
                })
                .collect(),
            half: setup.robot.dynamics.object_half_size,
            hand: points.caregiver_hand.to_array(),
            body_point: points.body_point.to_array(),
            gripper: setup.robot.dynamics.gripper,
            physics: format!("{:?}", setup.robot.physics).to_lowercase(),
            needs: setup.needs.clone(),
            words,
            gestures: Gesture::ALL.iter().map(|g| g.verb()).collect(),
            labels,
        }
    }
}

fn shape(s: &crate::kinematics::Shape) -> ShapeView {
    let kind = match s.solid {
        Solid::Cuboid(_) => "box",
        Solid::Cylinder { .. } => "cylinder",
        Solid::Capsule { .. } => "capsule",
        Solid::Sphere(_) => "sphere",
    };
    ShapeView {
        kind,
        origin: pose(s.origin),
        size: s.solid.sizes(),
    }
}

fn joint(j: &crate::kinematics::Joint) -> JointView {
    JointView {
        name: j.name.clone(),
        kind: match j.kind {
            JointKind::Revolute | JointKind::Continuous => "revolute",
            JointKind::Prismatic => "prismatic",
            JointKind::Fixed => "fixed",
        },
        parent: j.parent,
        child: j.child,
        origin: pose(j.origin),
        axis: j.axis.to_array(),
    }
}
