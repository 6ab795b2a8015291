//! The verb model: `paper_verbs` learns its trained commands, a trained model's output is
//! pinned, and the model's weights and Adam state are part of the world state.

use motorlex::experiment::run_batch;
use motorlex::lexicon::Gesture;
use motorlex::lstm::{Adam, Pass, Shape};
use motorlex::rng::AgentRng;
use motorlex::scenario::{self, Setup};
use motorlex::systems::{schedule, test_schedule};
use motorlex::verbs::{CommandKind, Phrase, VerbLearner, content_words};
use motorlex::world::{WorldState, new_world, snapshot, spawn_rep};
use rand::SeedableRng;
use std::path::Path;
use std::sync::Arc;

fn paper_verbs() -> Arc<Setup> {
    Arc::new(scenario::load(Path::new("scenarios/paper_verbs.ron")).unwrap())
}

/// The label words of `gesture` at `object` and that gesture's index in the gesture table.
fn label(setup: &Setup, gesture: Gesture, object: u8) -> (Phrase, u16) {
    let words = content_words(
        &setup.dictionary,
        setup.caregiver.phrases.label(gesture, object),
    );
    let index = setup.bodies[0].plan_index(gesture, usize::from(object));
    assert!(
        setup.bodies[0].gestures[index].is_some(),
        "{gesture} at {object} is planned"
    );
    (words, index as u16)
}

#[test]
fn paper_verbs_executes_its_trained_commands_within_2_cm() {
    let setup = paper_verbs();
    let batch = run_batch(&setup, 0, 0..2, &|_| ());
    for robot in &batch.robots {
        let verbs = robot
            .verb_model
            .as_ref()
            .expect("every robot has a verb model");
        assert!(verbs.demonstrations >= 3, "{verbs:?}");
        let trained = verbs.measures.trained_error_m.unwrap();
        assert!(trained < 0.02, "rep {}: {trained} m", robot.id.rep);
        assert!(verbs.measures.generalisation_error_m.is_some());
        assert!(verbs.measures.noun_verb_silhouette.is_some());
    }
    let trials = batch.robots[0]
        .verb_model
        .as_ref()
        .unwrap()
        .trials
        .as_ref()
        .unwrap();
    for kind in [
        CommandKind::Trained,
        CommandKind::Novel,
        CommandKind::Verb,
        CommandKind::Noun,
    ] {
        assert!(trials.iter().any(|t| t.command.kind == kind), "{kind:?}");
    }
    let steps = setup.robot.trajectory_steps as usize;
    for t in trials {
        assert_eq!((t.path.len(), t.angles.len()), (steps, steps * 8));
        let names_a_gesture = matches!(t.command.kind, CommandKind::Trained | CommandKind::Novel);
        assert_eq!(t.error.len(), if names_a_gesture { steps } else { 0 });
    }
    assert!(
        batch.robots[1]
            .verb_model
            .as_ref()
            .unwrap()
            .trials
            .is_none(),
        "trials are kept for robot 0 of rep 0 only"
    );
}

#[test]
fn a_trained_model_output_is_pinned() {
    let setup = paper_verbs();
    let shape = Shape {
        hidden: 16,
        joints: 8,
        steps: setup.robot.trajectory_steps as usize,
    };
    let mut learner = VerbLearner::new(shape, Adam::default(), AgentRng::seed_from_u64(11));
    // Trained on "take cup" and "give apple"; "take apple" is never heard.
    for (g, o) in [(Gesture::Take, 0), (Gesture::Give, 2)] {
        let (words, trajectory) = label(&setup, g, o);
        learner.hear(&words, g, o, trajectory);
    }
    let target = |t: u16| setup.bodies[0].target(t).unwrap();
    let mut pass = Pass::new();
    let first = learner.train(0..2, 1, target, &mut pass);
    let last = learner.train(0..2, 300, target, &mut pass);
    assert!(last < first / 10.0, "{first} -> {last}");
    let phrases = [
        label(&setup, Gesture::Take, 0).0,
        label(&setup, Gesture::Take, 2).0,
    ];
    let slots = learner.generate(&phrases, &mut pass);
    let mut angles = vec![0.0f32; shape.steps * shape.joints];
    let mut pinned = Vec::new();
    for slot in slots {
        pass.generated(slot.unwrap(), &mut angles);
        // Every 7th step, to 3 decimals (rad).
        let rows: Vec<Vec<f32>> = angles
            .chunks_exact(shape.joints)
            .step_by(7)
            .map(|r| r.iter().map(|a| (a * 1000.0).round() / 1000.0).collect())
            .collect();
        pinned.push(rows);
    }
    insta::assert_ron_snapshot!("take_cup_and_take_apple_after_300_steps", pinned);
}

#[test]
fn the_world_state_holds_the_verb_model() {
    let setup = paper_verbs();
    let mut world = new_world(setup.clone(), 0);
    spawn_rep(&mut world, 0);
    let mut tick = schedule();
    for _ in 0..setup.iterations {
        tick.run(&mut world);
    }
    test_schedule().run(&mut world);
    let state = snapshot(&mut world);
    let verbs = &state.robots[0]
        .verbs
        .as_ref()
        .expect("the robot has a verb model")
        .0;
    assert!(!verbs.demonstrations().is_empty());
    let epochs = setup.verb_model.as_ref().unwrap().epochs;
    assert_eq!(verbs.model().updates(), epochs);
    let text = ron::to_string(&state).unwrap();
    let back: WorldState = ron::from_str(&text).unwrap();
    assert_eq!(back.robots[0].verbs, state.robots[0].verbs);
}
