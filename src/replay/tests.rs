use super::*;
use crate::experiment::run_batch;
use crate::scenario;
use std::path::Path;

fn paper(name: &str) -> Arc<Setup> {
    let path = Path::new("scenarios").join(format!("{name}.ron"));
    let source = std::fs::read_to_string(&path).unwrap();
    let mut points = scenario::plan(&path, &source).unwrap();
    Arc::new(points.remove(0).setup)
}

#[test]
fn the_tape_is_the_repetition_the_run_made() {
    let setup = paper("paper_motor");
    let rep = 3;
    let tape = record(&setup, 0, rep);
    let results = run_batch(&setup, 0, 2..5, &|_| ());
    let robot = results
        .robots
        .iter()
        .find(|r| r.id == RobotId { rep, index: 0 })
        .unwrap();
    let acted: Vec<_> = tape.frames.iter().filter(|f| f.act.is_some()).collect();
    assert_eq!(acted.len(), robot.steps.len());
    for (frame, step) in acted.iter().zip(&robot.steps) {
        assert_eq!(
            (frame.need, frame.satisfied),
            (Some(step.need()), step.satisfied())
        );
    }
    let learned: Vec<_> = tape.frames.iter().flat_map(|f| f.learned.clone()).collect();
    let mut sorted = learned.clone();
    sorted.sort();
    assert_eq!(sorted, robot.words, "every word learned once");
    assert_eq!(tape.frames.len(), setup.iterations as usize);
    let moved = tape.frames.iter().filter(|f| f.motion.is_some()).count();
    assert!(moved > 20, "{moved} gestures played");
    // The caregiver leaves at iteration 71.
    assert!(tape.frames[..70].iter().all(|f| f.present));
    assert!(tape.frames[70..].iter().all(|f| !f.present));
}

#[test]
fn gestures_play_the_scenario_plans_and_the_caregiver_tidies() {
    let setup = paper("paper_motor");
    let tape = record(&setup, 0, 0);
    assert!(tape.complete);
    let plans: Vec<Vec<Vec<f32>>> = (setup.bodies[0].gestures.iter().flatten())
        .map(|t| {
            (t.angles.iter())
                .map(|r| r.iter().map(|&a| a as f32).collect())
                .collect()
        })
        .collect();
    for (k, motion) in tape.motions.iter().enumerate() {
        assert!(
            plans.contains(motion),
            "motion {k} is one of the scenario's plans"
        );
        assert!(
            !tape.motions[..k].contains(motion),
            "motion {k} is stored once"
        );
    }
    let homes: Vec<[f32; 3]> = setup
        .objects
        .iter()
        .map(|o| o.position.to_array())
        .collect();
    let mut played = 0;
    for frame in &tape.frames {
        if let Some(m) = frame.motion {
            assert!(matches!(frame.act, Some(crate::robot::Act::Gesture(..))));
            assert_eq!(
                tape.motions[m as usize].len(),
                setup.robot.trajectory_steps as usize
            );
            played += 1;
        }
        if frame.present {
            assert_eq!(frame.objects, homes, "step {}: tidied", frame.step);
        }
    }
    assert!(played > 100, "{played} gestures played");
    let page = page(&setup, &[tape], None);
    let open = "id=\"replay-data\">";
    let start = page.find(open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
    assert_eq!(
        data["runs"][0]["tape"]["frames"].as_array().unwrap().len(),
        300
    );
}

#[test]
fn a_long_repetition_replays_its_first_steps() {
    let mut setup = (*paper("paper_control")).clone();
    setup.iterations = MAX_STEPS as u32 + 50;
    let tape = record(&Arc::new(setup), 0, 0);
    assert_eq!(tape.frames.len() as u64, MAX_STEPS);
    assert!(!tape.complete);
}

#[test]
fn a_name_that_would_end_the_script_is_escaped() {
    let mut setup = (*paper("paper_motor")).clone();
    setup.name = "a</script><script>alert(1)</script>".into();
    let setup = Arc::new(setup);
    let page = page(&setup, &[record(&setup, 0, 0)], None);
    assert_eq!(
        page.matches("</script>").count(),
        3,
        "the error hook, the data, the player"
    );
}
