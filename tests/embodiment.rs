//! The body in the world: the gestures robots make are trajectories of the scenario's arm.

use glam::DVec3;
use motorlex::lexicon::Gesture;
use motorlex::motion::Scene;
use motorlex::scenario;
use motorlex::world::{new_world, schedule, snapshot, spawn_rep};
use std::path::Path;
use std::sync::Arc;

#[test]
fn every_gesture_made_records_its_trajectory() {
    let setup = Arc::new(scenario::load(Path::new("scenarios/paper_motor.ron")).unwrap());
    let objects = setup.objects.len();
    assert_eq!(setup.gestures.len(), 4 * objects);
    assert!(
        setup.gestures.iter().all(Option::is_some),
        "every object is within reach"
    );
    let mut world = new_world(setup.clone(), 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    let mut takes = 0;
    for _ in 0..300 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        let attempt = state.robots[0].attempt;
        let Some(index) = attempt.trajectory else {
            continue;
        };
        let trajectory = setup.gestures[usize::from(index)].as_ref().unwrap();
        assert_eq!(
            (trajectory.angles.len(), trajectory.angles[0].len()),
            (50, 8)
        );
        if let Some(object) = attempt.taken {
            assert_eq!(
                usize::from(index),
                Gesture::Take as usize * objects + usize::from(object)
            );
            let at = setup.objects[usize::from(object)].position.as_dvec3();
            let path: Vec<DVec3> = trajectory
                .path
                .iter()
                .map(|&p| DVec3::from_array(p))
                .collect();
            assert!(
                path.iter().any(|p| (*p - at).length() < 5e-3),
                "the take reaches the object"
            );
            assert!(
                (path[49] - Scene::default().body_point).length() < 5e-3,
                "and brings it to the body"
            );
            takes += 1;
        }
    }
    assert!(
        takes > 10,
        "the robot learns to take once alone: {takes} takes"
    );
}
