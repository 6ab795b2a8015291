//! The test phase, after the iterations: verb models that train at the end do so, caregivers
//! give their commands, and robots execute, through their arm, what their model generates.

use super::learning::{PASS, target};
use crate::motion::tip_path;
use crate::verbs::{self, CommandKind, Phrase, Training, Trial, content_words, path_distance};
use crate::world::{Instructions, RobotId, Rules, Threading, Trials, Verbs, Wards, Workspace};
use bevy_ecs::prelude::*;

/// The end of the training phase (see [`super::trains_at_end`]): every model that trains
/// at the end learns every demonstration.
pub fn finish_training(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut robots: Query<(&RobotId, &mut Verbs)>,
) {
    let setup = &rules.setup;
    each!(threading, robots, |(id, mut verbs)| {
        let model = (setup.verb_model_of(id.index)).expect("a robot with Verbs has a model");
        if model.training != Training::AtEnd {
            return;
        }
        let all = 0..verbs.0.demonstrations().len();
        let target = target(setup.body_of(id.index));
        PASS.with_borrow_mut(|pass| verbs.0.train(all, model.epochs, target, pass));
    });
}

/// Each caregiver commands its robots: every gesture it labelled for them, the untried
/// combinations of their verbs and nouns, and each of those words alone.
pub fn issue_commands(
    rules: Res<Rules>,
    caregivers: Query<&Wards>,
    mut robots: Query<(&RobotId, &Verbs, &mut Instructions)>,
) {
    let setup = &rules.setup;
    let book = (setup.commands.as_ref()).expect("gated on has_test_phase");
    for wards in &caregivers {
        for robot in wards.iter() {
            let Ok((id, verbs, mut commands)) = robots.get_mut(robot) else {
                continue;
            };
            let body = setup.body_of(id.index);
            commands.0 = verbs::commands(
                verbs.0.demonstrations(),
                |g, o| content_words(&setup.dictionary, book.label(g, o)),
                |g| setup.verbs[g as usize],
                |o| setup.objects[usize::from(o)].name,
                |g, o| body.plan(g, usize::from(o)).is_some(),
            );
        }
    }
}

/// Each robot runs its model on its commands (one batch) and executes the generated angles
/// through its arm (in dynamic physics, played by its motors in its rapier scene); a command
/// naming a gesture is compared, step by step, with the path of that gesture as the arm
/// plans it (the demonstrated one, for a trained command).
pub fn execute_commands(
    rules: Res<Rules>,
    threading: Res<Threading>,
    mut robots: Query<(
        &RobotId,
        &Verbs,
        &Instructions,
        &mut Trials,
        Option<&mut Workspace>,
    )>,
) {
    let setup = &rules.setup;
    each!(threading, robots, |(
        id,
        verbs,
        commands,
        mut trials,
        mut workspace,
    )| {
        let own = setup.body_of(id.index);
        let (body, arm) = (own.limb.as_deref()).expect("a robot with Verbs has an arm");
        let shape = verbs.0.model().shape();
        let phrases: Vec<Phrase> = commands.0.iter().map(|c| c.words.clone()).collect();
        trials.0 = PASS.with_borrow_mut(|pass| {
            let slots = verbs.0.generate(&phrases, pass);
            commands
                .0
                .iter()
                .zip(slots)
                .filter_map(|(command, slot)| {
                    let mut angles = vec![0.0f32; shape.steps * shape.joints];
                    pass.generated(slot?, &mut angles);
                    let poses: Vec<Vec<f64>> = angles
                        .chunks_exact(shape.joints)
                        .map(|p| p.iter().map(|&a| f64::from(a)).collect())
                        .collect();
                    // In dynamic physics the arm plays the trajectory; the path is the tip's.
                    let path = match workspace.as_mut() {
                        Some(workspace) => {
                            let path = workspace.lab.perform(0, &poses);
                            workspace.lab.tidy(0);
                            path
                        }
                        None => tip_path(body, arm, poses.iter().map(Vec::as_slice)),
                    };
                    let planned = match (command.kind, command.gesture, command.object) {
                        (CommandKind::Trained | CommandKind::Novel, Some(g), Some(o)) => {
                            own.plan(g, usize::from(o))
                        }
                        _ => None,
                    };
                    let error = planned.map_or_else(Vec::new, |t| path_distance(&path, &t.path));
                    Some(Trial {
                        command: command.clone(),
                        angles,
                        path,
                        error,
                    })
                })
                .collect()
        });
    });
}
