//! Worlds written out as RON, read back and run on: the same results as if they had never
//! stopped; and states that cannot be a world again are refused with a reason.

use motorlex::experiment::collect;
use motorlex::scenario::{self, Setup};
use motorlex::systems::{schedule, test_schedule};
use motorlex::world::{RestoreError, WorldState, new_world, restore, snapshot, spawn_rep};
use std::path::Path;
use std::sync::Arc;

/// `file` from `scenarios/` with each `(from, to)` replaced, and `reps` repetitions.
fn scenario_with(file: &str, edits: &[(&str, &str)], reps: u32) -> Arc<Setup> {
    let path = format!("scenarios/{file}");
    let mut src = std::fs::read_to_string(&path).unwrap();
    for (from, to) in edits {
        assert!(src.contains(from), "{file} has `{from}`");
        src = src.replace(from, to);
    }
    let mut setup = scenario::parse(Path::new(&path), &src).expect("valid scenario");
    setup.reps = reps;
    Arc::new(setup)
}

/// A world of every repetition of condition 0 after `steps` ticks.
fn world_after(setup: &Arc<Setup>, steps: u32) -> bevy_ecs::world::World {
    let mut world = new_world(setup.clone(), 0);
    for rep in 0..setup.reps {
        spawn_rep(&mut world, rep);
    }
    let mut tick = schedule();
    for _ in 0..steps {
        tick.run(&mut world);
    }
    world
}

/// The state as RON text and back.
fn through_ron(state: &WorldState) -> WorldState {
    let text = ron::to_string(state).expect("a state serializes");
    ron::from_str(&text).expect("a state reads back")
}

/// Runs `setup` for `total` ticks straight, and stopped after `stop` ticks, written out, read
/// back and run on for the rest; both end states (and, with a verb model, the test phase's
/// results) must be the same.
fn resumes_exactly(setup: &Arc<Setup>, stop: u32, total: u32) {
    let mut straight = world_after(setup, total);
    let mut stopped = world_after(setup, stop);
    let saved = through_ron(&snapshot(&mut stopped));
    assert_eq!(saved, snapshot(&mut stopped), "RON keeps every value");
    let mut resumed = restore(setup.clone(), 0, &saved).expect("a state restores");
    assert_eq!(snapshot(&mut resumed), saved, "restoring changes nothing");
    let mut tick = schedule();
    for _ in stop..total {
        tick.run(&mut resumed);
    }
    assert_eq!(snapshot(&mut resumed), snapshot(&mut straight));
    if setup.verb_model.is_some() {
        test_schedule().run(&mut straight);
        test_schedule().run(&mut resumed);
    }
    assert_eq!(collect(setup, &mut resumed), collect(setup, &mut straight));
}

#[test]
fn paper_motor_resumes_where_it_stopped() {
    let setup = scenario_with("paper_motor.ron", &[], 3);
    // Before the caregiver leaves at 71, and after.
    resumes_exactly(&setup, 40, 300);
    resumes_exactly(&setup, 150, 300);
}

#[test]
fn a_reshuffled_population_on_a_shared_table_resumes_where_it_stopped() {
    // Wards served in turn by a busy caregiver, re-dealt every 7 steps, contested objects:
    // the order in which a caregiver serves its robots is part of the state.
    let population = "population: Population(robots: 12, caregivers: 3, capacity: 1, \
                      pairing: Reshuffle(every: 7), table: Shared),";
    let setup = scenario_with(
        "paper_motor.ron",
        &[(
            "population: Population(robots: 1, caregivers: 1),",
            population,
        )],
        2,
    );
    resumes_exactly(&setup, 30, 120);
}

/// Gestures played by motors in rapier scenes.
const DYNAMIC: (&str, &str) = ("physics: kinematic,", "physics: dynamic,");

#[test]
fn a_world_in_dynamic_physics_resumes_with_its_rapier_scenes() {
    // Objects taken and given fall where physics lets them, and later gestures are planned
    // to where they lie: the scenes and those plans are part of the state.
    let setup = scenario_with("paper_motor.ron", &[DYNAMIC], 2);
    resumes_exactly(&setup, 90, 130);
}

#[test]
fn a_verb_model_resumes_with_its_demonstrations_and_trains_the_same() {
    let short = ("epochs: 2000,", "epochs: 40,");
    let setup = scenario_with("paper_verbs.ron", &[short], 2);
    resumes_exactly(&setup, 200, 400);
    // Trained every few labels: the weights and Adam's moments are mid-course at the stop.
    let setup = scenario_with(
        "paper_verbs.ron",
        &[short, ("training: AtEnd,", "training: Every(3),")],
        2,
    );
    resumes_exactly(&setup, 200, 400);
}

#[test]
fn states_that_are_not_a_world_are_refused() {
    let setup = scenario_with("paper_motor.ron", &[], 2);
    let state = snapshot(&mut world_after(&setup, 10));

    // A kinematic world's state has no rapier scenes for a dynamic scenario.
    let dynamic = scenario_with("paper_motor.ron", &[DYNAMIC], 1);
    assert!(matches!(
        restore(dynamic, 0, &state),
        Err(RestoreError::Misfit { .. })
    ));
    assert_eq!(
        restore(setup.clone(), 5, &state).err(),
        Some(RestoreError::NoCondition(5))
    );

    // An object that affords another need than the scenario's object of its index.
    let mut edited = state.clone();
    edited.objects[1].affords.0 = (edited.objects[1].affords.0 + 1) % 3;
    assert_eq!(
        restore(setup.clone(), 0, &edited).err(),
        Some(RestoreError::ObjectMisfit {
            object: edited.objects[1].entity,
            index: edited.objects[1].id.index,
        })
    );

    // A table naming an object the state lacks.
    let mut lost = state.clone();
    let first = lost.objects.remove(0).entity;
    match restore(setup.clone(), 0, &lost) {
        Err(RestoreError::Dangling { entity, .. }) => assert_eq!(entity, first),
        other => panic!("a table naming a missing object: {:?}", other.err()),
    }

    // Two entities of one index.
    let mut twice = state.clone();
    twice.needs[1].entity = twice.needs[0].entity;
    assert_eq!(
        restore(setup.clone(), 0, &twice).err(),
        Some(RestoreError::Twice(twice.needs[0].entity.index_u32()))
    );

    // A ward moved to another repetition's caregiver, which its robot does not name.
    let mut moved = state.clone();
    let ward = moved.caregivers[0].wards.pop().unwrap();
    moved.caregivers[1].wards.push(ward);
    assert_eq!(
        restore(setup.clone(), 0, &moved).err(),
        Some(RestoreError::Wards(moved.caregivers[0].entity))
    );

    // A state from another scenario: the control condition's robots make no gestures.
    let control = scenario_with("paper_control.ron", &[], 1);
    let words_only = snapshot(&mut world_after(&control, 10));
    let mut misfit = words_only.clone();
    misfit.robots[0].repertoire.0.pop();
    assert!(matches!(
        restore(control.clone(), 0, &misfit),
        Err(RestoreError::Misfit { .. })
    ));
    let mut needless = words_only;
    needless.needs.pop();
    assert!(matches!(
        restore(control, 0, &needless),
        Err(RestoreError::Misfit { .. })
    ));

    // A need that names a caregiver as its robot.
    let mut crossed = state.clone();
    crossed.needs[0].need_of.0 = crossed.caregivers[0].entity;
    assert_eq!(
        restore(setup, 0, &crossed).err(),
        Some(RestoreError::Dangling {
            what: "a need's robot",
            entity: crossed.caregivers[0].entity
        })
    );
}
