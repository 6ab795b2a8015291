//! Gestures planned per second on the Reachy-like arm (inverse kinematics for the key poses,
//! minimum-jerk sampling at 50 steps, forward kinematics of the path): `cargo bench --bench
//! embodiment`.

use divan::Bencher;
use divan::counter::ItemsCount;
use glam::DVec3;
use motorlex::kinematics::Body;
use motorlex::lexicon::Gesture;
use motorlex::motion::{Arm, Scene, plan};

fn main() {
    divan::main();
}

#[divan::bench(args = [Gesture::Point, Gesture::Take, Gesture::Give])]
fn gesture(bencher: Bencher, gesture: Gesture) {
    let body = Body::from_urdf(include_str!("../assets/reachy_arm.urdf")).expect("bundled URDF");
    let arm = Arm::new(&body, "right_tip", "r_gripper").expect("the right arm");
    let scene = Scene::default();
    let targets: Vec<DVec3> = (0..6)
        .map(|i| DVec3::new(0.40 + 0.01 * f64::from(i), -0.30 + 0.1 * f64::from(i), 0.90))
        .collect();
    bencher.counter(ItemsCount::new(targets.len())).bench(|| {
        for &t in &targets {
            let _ = divan::black_box(plan(&body, &arm, gesture, t, &scene, 50));
        }
    });
}
