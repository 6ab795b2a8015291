//! How far apart nouns and verbs could lie (Fig. 8) given what the robots were shown: the
//! noun-verb silhouette of the trained models, beside the silhouettes of two idealised
//! answers to single words, computed from each robot's own demonstrations.
//!
//! `cargo run --release --example silhouette_bounds -- [SCENARIO]` (default
//! `scenarios/paper_verbs.ron`): runs every repetition of every condition (at every point of
//! the scenario's sweep, if it has one), each repetition in a world of its own, on all cores,
//! and prints, as means over robots:
//! - `model`: the silhouette the test phase measured (`noun_verb_silhouette`);
//! - `conditional means`: a verb alone answered by the mean of its demonstrations, a noun
//!   alone by the mean of its object's, which is what a model fitting the demonstrations by
//!   mean-squared error and combining the two words additively would answer;
//! - `paper's reading`: a verb alone answered by the mean of all demonstrations ("a neutral
//!   trajectory equivalent to the mean of all learned trajectories") and a noun alone by the
//!   arm's own gesture toward its object ("it directs its action towards the corresponding
//!   object"), once as a point and once as a hold.

use motorlex::lexicon::Gesture;
use motorlex::scenario::{self, Setup};
use motorlex::verbs::{Command, CommandKind, Demonstration, Trial, demonstrated, word_map};
use motorlex::world::{self, History, Trials, Verbs};
use rayon::prelude::*;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;

#[global_allocator]
static ALLOCATOR: motorlex::allocator::Allocator = motorlex::allocator::Allocator;

/// The element-wise mean of `rows` (all of one length), `None` for no rows.
fn mean_of<'a>(rows: impl IntoIterator<Item = &'a [f32]>) -> Option<Vec<f32>> {
    let mut sum: Vec<f64> = Vec::new();
    let mut n = 0usize;
    for row in rows {
        sum.resize(row.len(), 0.0);
        for (s, &x) in sum.iter_mut().zip(row) {
            *s += f64::from(x);
        }
        n += 1;
    }
    (n > 0).then(|| sum.iter().map(|s| (s / n as f64) as f32).collect())
}

/// The silhouette of single-word answers `verbs` and `nouns` (angles, steps x `joints`),
/// projected as the test phase projects the model's.
fn silhouette(verbs: Vec<Vec<f32>>, nouns: Vec<Vec<f32>>, joints: usize) -> Option<f64> {
    let trial = |kind, angles| Trial {
        command: Command {
            kind,
            words: Default::default(),
            gesture: None,
            object: None,
        },
        angles,
        path: Vec::new(),
        error: Vec::new(),
    };
    let trials: Vec<Trial> = verbs
        .into_iter()
        .map(|a| trial(CommandKind::Verb, a))
        .chain(nouns.into_iter().map(|a| trial(CommandKind::Noun, a)))
        .collect();
    word_map(&trials, joints)?.silhouette
}

/// The four silhouettes of one robot: model, conditional means, paper's reading with points,
/// with holds.
fn robot_silhouettes(setup: &Setup, verbs: &Verbs, trials: &Trials) -> [Option<f64>; 4] {
    let learner = &verbs.0;
    let joints = learner.model().shape().joints;
    let demos = learner.demonstrations();
    let body = &setup.bodies[0];
    let angles = |t: u16| body.target(t);
    let (gestures, objects) = demonstrated(demos);
    let mean_where = |keep: &dyn Fn(&Demonstration) -> bool| {
        mean_of(
            demos
                .iter()
                .filter(|d| keep(d))
                .filter_map(|d| angles(d.trajectory)),
        )
    };
    let toward = |g: Gesture| -> Vec<Vec<f32>> {
        objects
            .iter()
            .filter_map(|&o| body.target(body.plan_index(g, usize::from(o)) as u16))
            .map(<[f32]>::to_vec)
            .collect()
    };
    let Some(all) = mean_where(&|_| true) else {
        return [None; 4];
    };
    let neutral = vec![all; gestures.len()];
    [
        word_map(&trials.0, joints).and_then(|m| m.silhouette),
        silhouette(
            (gestures.iter())
                .filter_map(|&g| mean_where(&|d| d.gesture == g))
                .collect(),
            (objects.iter())
                .filter_map(|&o| mean_where(&|d| d.object == o))
                .collect(),
            joints,
        ),
        silhouette(neutral.clone(), toward(Gesture::Point), joints),
        silhouette(neutral, toward(Gesture::Hold), joints),
    ]
}

/// Repetition `rep` of condition `condition` in a world of its own, trained and tested.
fn run(setup: &Arc<Setup>, condition: usize, rep: u32) -> Vec<[Option<f64>; 4]> {
    let mut w = world::new_world(setup.clone(), condition);
    let robots = world::spawn_rep(&mut w, rep).len();
    let mut schedule = motorlex::systems::schedule();
    let mut histories = w.query::<&History>();
    let iterations = setup.iterations as usize;
    while histories.iter(&w).map(|h| h.0.len()).sum::<usize>() < robots * iterations {
        schedule.run(&mut w);
    }
    motorlex::systems::test_schedule().run(&mut w);
    w.query::<(&Verbs, &Trials)>()
        .iter(&w)
        .map(|(verbs, trials)| robot_silhouettes(setup, verbs, trials))
        .collect()
}

fn main() -> ExitCode {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenarios/paper_verbs.ron".into());
    let points = match scenario::load_plan(Path::new(&path)) {
        Ok(points) if points.iter().all(|p| p.setup.verb_model.is_some()) => points,
        Ok(_) => {
            eprintln!("{path}: the scenario has no verb model");
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let names = [
        "model",
        "conditional means",
        "paper's reading, points",
        "paper's reading, holds",
    ];
    for point in points {
        let setup = Arc::new(point.setup);
        let at: String = point
            .parameters
            .iter()
            .map(|(field, value)| format!(", {field} = {value}"))
            .collect();
        for (c, condition) in setup.conditions.iter().enumerate() {
            let robots: Vec<[Option<f64>; 4]> = (0..setup.reps)
                .into_par_iter()
                .flat_map_iter(|rep| run(&setup, c, rep))
                .collect();
            println!("{}{at}: noun-verb silhouette", condition.name);
            for (k, name) in names.iter().enumerate() {
                let values: Vec<f64> = robots.iter().filter_map(|r| r[k]).collect();
                let mean = values.iter().sum::<f64>() / values.len().max(1) as f64;
                let (low, high) = values
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                        (l.min(v), h.max(v))
                    });
                println!(
                    "  {name:24} {mean:6.3} (from {low:.3} to {high:.3}, {} robots)",
                    values.len()
                );
            }
        }
    }
    ExitCode::SUCCESS
}
