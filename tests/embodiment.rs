//! The body in the world: the gestures robots make are trajectories of the scenario's arm.

use glam::DVec3;
use motorlex::expression::Feeling;
use motorlex::lexicon::Gesture;
use motorlex::motion::Scene;
use motorlex::scenario;
use motorlex::systems::schedule;
use motorlex::world::{new_world, snapshot, spawn_rep};
use std::path::Path;
use std::sync::Arc;

#[test]
fn every_gesture_made_records_its_trajectory() {
    let setup = Arc::new(scenario::load(Path::new("scenarios/paper_motor.ron")).unwrap());
    let places = setup.places.len();
    // The homes, where a lone give leaves an object, and one lane in front of the body for
    // each of those, where takes put objects down.
    let objects = setup.objects.len();
    assert_eq!(places, 2 * (objects + 1));
    assert!(
        setup.places[..=objects]
            .iter()
            .all(|p| usize::from(p.taken_to) > objects)
    );
    assert_eq!(setup.bodies[0].gestures.len(), 4 * places);
    assert!(
        setup.bodies[0].gestures.iter().all(Option::is_some),
        "every place is within reach"
    );
    let mut world = new_world(setup.clone(), 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    let mut takes = 0;
    let expressions = setup.bodies[0]
        .expressions
        .as_ref()
        .expect("the body has antennas");
    assert!(expressions.iter().all(|e| e.len() == 50));
    for _ in 0..300 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        let feedback = state.robots[0].feedback;
        let feeling = if feedback.satisfied {
            Feeling::Satisfied
        } else {
            Feeling::Frustrated
        };
        assert_eq!(
            feedback.shown,
            Some(feeling),
            "the antennas show the outcome"
        );
        let attempt = state.robots[0].attempt;
        let Some(index) = attempt.trajectory else {
            continue;
        };
        let trajectory = setup.bodies[0].gestures[usize::from(index)]
            .as_ref()
            .unwrap();
        assert_eq!(
            (trajectory.angles.len(), trajectory.angles[0].len()),
            (50, 8)
        );
        if attempt.taken.is_some() {
            let (gesture, place) = (usize::from(index) / places, usize::from(index) % places);
            assert_eq!(gesture, Gesture::Take as usize);
            let at = setup.places[place].position.as_dvec3();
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
                (path[49] - Scene::default().brought(at)).length() < 5e-3,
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

/// Each robot's `(judged, reachable, seen)` masks in repetition 0 of `setup`.
fn reach_masks(setup: scenario::Setup) -> Vec<(u64, u64, u64)> {
    let mut world = new_world(Arc::new(setup), 0);
    spawn_rep(&mut world, 0);
    let mut robots = world.query::<(&motorlex::world::RobotId, &motorlex::world::Reach)>();
    let mut masks: Vec<_> = robots
        .iter(&world)
        .map(|(id, reach)| (id.index, (reach.judged, reach.reachable, reach.seen)))
        .collect();
    masks.sort();
    masks.into_iter().map(|(_, m)| m).collect()
}

/// `paper_motor` with 40 robots and one caregiver, object `object`'s home moved to `at`.
fn forty_robots(object: &str, at: glam::Vec3) -> scenario::Setup {
    let src = std::fs::read_to_string("scenarios/paper_motor.ron").unwrap();
    let line = src
        .lines()
        .find(|l| l.contains(&format!("name: \"{object}\"")))
        .unwrap();
    let home = &line[line.find("position: (").unwrap()..];
    let moved = format!("position: ({:.4}, {:.4}, {:.4}))", at.x, at.y, at.z);
    let src = src.replace(line, &line.replace(home, &format!("{moved},")));
    let mut setup = scenario::parse(Path::new("scenarios/forty.ron"), &src).unwrap();
    setup.population.robots = 40;
    setup.population.caregivers = 1;
    setup
}

#[test]
fn robots_judge_reach_by_eye() {
    let mut setup = scenario::load(Path::new("scenarios/paper_motor.ron")).unwrap();
    setup.population.robots = 40;
    setup.population.caregivers = 1;
    // At the bundled half-pixel noise every robot sees the table as it is.
    let truth = (1u64 << setup.objects.len()) - 1;
    assert!(
        reach_masks(setup.clone())
            .iter()
            .all(|&m| m == (truth, truth, truth))
    );
    // An object behind the head is not seen, so not judged within reach either.
    let behind = forty_robots("milk", glam::Vec3::new(-0.3, -0.2, 0.9));
    for (judged, _, seen) in reach_masks(behind) {
        assert_eq!((judged & 2, seen & 2, seen | 2), (0, 0, truth));
    }
    // A far object near the edge of the arm's reach, and blurred eyes: robots disagree about
    // it, though not about the near ones.
    let eyes = setup.bodies[0].eyes.unwrap();
    let edge = eyes.shoulder
        + (setup.objects[0].position.as_dvec3() - eyes.shoulder).normalize() * eyes.reach;
    let mut setup = forty_robots("cup", edge.as_vec3());
    setup.bodies[0].eyes.as_mut().unwrap().noise = 3.0;
    let masks = reach_masks(setup);
    let judged_far = masks.iter().filter(|m| m.0 & 1 != 0).count();
    assert!(
        (5..35).contains(&judged_far),
        "{judged_far} of 40 judge it within reach"
    );
    assert!(
        masks.iter().all(|m| m.0 & !1 == truth & !1),
        "the near ones are clear"
    );
}
