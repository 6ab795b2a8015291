//! Objects stay where gestures leave them, later contexts see the changed scene, and a
//! caregiver who is there puts things back.

use bevy_ecs::world::World;
use glam::Vec3;
use motorlex::lexicon::Gesture;
use motorlex::placement::Place;
use motorlex::robot::Act;
use motorlex::scenario::{self, Setup};
use motorlex::systems::schedule;
use motorlex::world::{Workspace, WorldState, new_world, snapshot, spawn_rep};
use std::path::Path;
use std::sync::Arc;

/// `paper_motor` in `physics`, with the caregiver away from the start, back at `back`.
fn away(physics: &str, back: Option<u32>) -> Setup {
    let presence = back.map_or(String::new(), |at| format!("Return(at: {at})"));
    let src = std::fs::read_to_string("scenarios/paper_motor.ron")
        .unwrap()
        .replace(
            "initially_present: true,\n            presence: [Leave(at: 71)],",
            &format!("initially_present: false,\n            presence: [{presence}],"),
        )
        .replace("physics: kinematic,", &format!("physics: {physics},"));
    scenario::parse(Path::new("scenarios/away.ron"), &src).expect("valid scenario")
}

/// Where object `object` of `state` stands.
fn place(state: &WorldState, object: usize) -> Place {
    state.objects[object].whereabouts.0
}

fn world(setup: Setup) -> (Arc<Setup>, World) {
    let setup = Arc::new(setup);
    let mut world = new_world(setup.clone(), 0);
    spawn_rep(&mut world, 0);
    (setup, world)
}

#[test]
fn objects_stay_where_gestures_leave_them_until_the_caregiver_puts_them_back() {
    let (setup, mut world) = world(away("kinematic", Some(150)));
    let taken_to = |place: Place| match place {
        Place::Known(p) => Place::Known(setup.places[usize::from(p)].taken_to),
        Place::Free(_) => unreachable!("kinematic physics knows every place"),
    };
    let mut tick = schedule();
    let (mut takes, mut gives, mut away_at_return) = (0, 0, 0);
    let mut before = snapshot(&mut world);
    for step in 1..=300 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        let robot = &state.robots[0];
        let absent = !robot.percept.caregiver_present;
        if let (Act::Gesture(gesture, target), true, true) =
            (robot.intent.act, robot.attempt.reached, absent)
        {
            let target = usize::from(target);
            match gesture {
                Gesture::Take => {
                    let (from, down) = (place(&before, target), taken_to(place(&before, target)));
                    assert_eq!(place(&state, target), down);
                    if from == Place::Known(target as u8) {
                        assert_ne!(down, from, "taken from home, it moved");
                    }
                    takes += 1;
                }
                Gesture::Give => {
                    assert_eq!(place(&state, target), Place::Known(setup.given as u8));
                    gives += 1;
                }
                Gesture::Point | Gesture::Hold => {
                    assert_eq!(place(&state, target), place(&before, target), "unmoved");
                }
            }
        }
        if step == 150 {
            away_at_return = (0..6)
                .filter(|&o| place(&before, o) != Place::Known(o as u8))
                .count();
        }
        if step >= 150 {
            for o in 0..6 {
                assert_eq!(
                    place(&state, o),
                    Place::Known(o as u8),
                    "step {step}: tidied"
                );
            }
        }
        before = state;
    }
    assert!(takes > 5 && gives > 0, "{takes} takes, {gives} gives alone");
    assert!(
        away_at_return > 0,
        "objects were away when the caregiver came back"
    );
}

#[test]
fn a_moved_object_the_robot_cannot_see_leaves_its_context() {
    let mut setup = away("kinematic", None);
    // Where takes put objects down is, in this test, behind the head.
    let downs: Vec<usize> = setup
        .places
        .iter()
        .map(|p| usize::from(p.taken_to))
        .collect();
    for to in downs {
        let down = &mut setup.places[to];
        down.position = Vec3::new(-0.3, down.position.y, 0.9);
        setup.bodies[0].seen[to] = false;
        setup.bodies[0].reachable[to] = false;
    }
    let (_, mut world) = world(setup);
    let mut tick = schedule();
    let mut gone = 0u64;
    for _ in 0..300 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        let robot = &state.robots[0];
        // This step's context was perceived before this step's gesture.
        assert_eq!(
            robot.percept.within_reach & gone,
            0,
            "not within reach in context"
        );
        // While it sees anything, it gestures at nothing it cannot see (seeing nothing, it
        // gestures blindly, and fails).
        if let (Act::Gesture(_, target), true) = (robot.intent.act, gone != 0b111111) {
            assert_eq!(
                gone & (1 << target),
                0,
                "no gesture at an object it cannot see"
            );
        }
        if let Some(object) = robot.attempt.taken {
            gone |= 1 << object;
        }
        assert_eq!(robot.reach.seen & gone, 0);
        assert_eq!(robot.reach.judged & gone, 0);
    }
    assert!(gone.count_ones() >= 2, "takes hid {gone:b}");
}

#[test]
fn in_dynamic_physics_objects_are_where_the_scene_left_them() {
    let (setup, mut world) = world(away("dynamic", None));
    let mut tick = schedule();
    let mut takes = 0;
    let mut before = snapshot(&mut world);
    for _ in 0..120 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        let mut query = world.query::<&Workspace>();
        let lab = &query.single(&world).unwrap().lab;
        for o in 0..6 {
            let recorded = setup.position(place(&state, o));
            let off = recorded.distance(lab.object(0, o));
            assert!(
                off < 0.021,
                "object {o} is {off} m from where the world says"
            );
        }
        if let Some(object) = state.robots[0].attempt.taken {
            let object = usize::from(object);
            let at = setup.position(place(&state, object));
            let from = setup.position(place(&before, object));
            let scene = motorlex::motion::Scene::default();
            let down = motorlex::placement::rest(
                setup.table.as_ref(),
                scene.brought(from),
                setup.robot.dynamics.object_half_size,
            );
            let off = at.distance(down);
            assert!(
                off < 0.06,
                "taken object {off} m from below where it was brought"
            );
            takes += 1;
        }
        before = state;
    }
    assert!(takes >= 3, "{takes} takes");
}

#[test]
fn on_a_table_shared_by_two_robots_objects_stay_at_home_in_both_scenes() {
    let src = std::fs::read_to_string("scenarios/paper_motor.ron")
        .unwrap()
        .replace(
            "population: Population(robots: 1, caregivers: 1),",
            "population: Population(robots: 2, caregivers: 1, in_use_steps: 3),",
        )
        .replace(
            "initially_present: true,\n            presence: [Leave(at: 71)],",
            "initially_present: false,\n            presence: [],",
        )
        .replace("physics: kinematic,", "physics: dynamic,");
    let setup = scenario::parse(Path::new("scenarios/shared.ron"), &src).expect("valid scenario");
    assert!(!setup.objects_move());
    let (setup, mut world) = world(setup);
    let mut tick = schedule();
    let mut takes = 0;
    for _ in 0..60 {
        tick.run(&mut world);
        let state = snapshot(&mut world);
        takes += state
            .robots
            .iter()
            .filter(|r| r.attempt.taken.is_some())
            .count();
        assert!(
            state
                .objects
                .iter()
                .enumerate()
                .all(|(o, s)| s.whereabouts.0 == Place::Known(o as u8))
        );
        let mut query = world.query::<&Workspace>();
        for workspace in query.iter(&world) {
            for o in 0..6 {
                let home = setup.places[o].position.as_dvec3();
                let off = workspace.lab.object(0, o).distance(home);
                assert!(
                    off < 0.02,
                    "object {o} is {off} m from home in a robot's scene"
                );
            }
        }
    }
    assert!(takes > 0, "the robots took something");
}
