//! The verb model's part of `summary.json`: the test phase's measures over robots (the paper's
//! Fig. 6 and Fig. 8, and generalisation) and robot 0's commands one by one.

use super::summary::round;
use crate::experiment::RobotResult;
use crate::scenario::{BodySetup, Setup};
use crate::verbs::{CommandKind, Measures, Trial, word_map};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A measure's mean and sample sd over the robots that have it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spread {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (0 for one robot).
    pub sd: f64,
    /// Robots that had something to measure.
    pub robots: u32,
}

/// One command of robot 0 of rep 0 and how its generated path compares (Fig. 6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CommandSummary {
    /// The words the robot heard.
    pub words: String,
    /// What it tests.
    pub kind: CommandKind,
    /// Mean end-effector distance to the gesture's path, metres.
    pub mean_error_m: Option<f64>,
    /// End-effector distance at the path's end, metres.
    pub end_error_m: Option<f64>,
    /// End-effector distance per step, metres.
    pub error_per_step_m: Vec<f64>,
    /// The generated trajectory's end-effector path (root frame, metres, mm precision).
    pub path: Vec<[f64; 3]>,
    /// The path of the gesture the command names, as the arm plans it (the demonstrated one
    /// for a trained command); empty for single words.
    pub gesture_path: Vec<[f64; 3]>,
    /// For a single word, its trajectory in the plane of the two principal components of all
    /// single-word trajectories (Fig. 8); empty otherwise.
    pub pca_curve: Vec<[f64; 2]>,
}

/// The verb model's results for one condition; the headline fields are means over robots
/// (over reps, in the paper's one-robot scenarios), in metres where they are distances.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct VerbModelSummary {
    /// Mean end-effector error on trained commands (metres), averaged over robots.
    pub trained_error_m: Option<f64>,
    /// End-effector error at the path's end on novel verb-noun pairs (metres).
    pub generalisation_error_m: Option<f64>,
    /// Silhouette of noun-only against verb-only trajectories (PCA plane).
    pub noun_verb_silhouette: Option<f64>,
    /// Fraction of noun-only trajectories ending nearest their own object.
    pub nouns_toward_object: Option<f64>,
    /// Verb-only trajectories' distance to the demonstrated mean over the demonstrated spread.
    pub verb_mean_ratio: Option<f64>,
    /// Each measure's spread over robots.
    pub spread: BTreeMap<String, Spread>,
    /// Labels heard per robot, mean.
    pub labels: f64,
    /// Distinct demonstrations per robot, mean.
    pub demonstrations: f64,
    /// Robot 0 of rep 0, command by command (none in a robot group's summary).
    pub commands: Vec<CommandSummary>,
}

/// Reads one measure.
type Pick = fn(&Measures) -> Option<f64>;

fn spread(values: &[f64]) -> Option<Spread> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let sd = if n > 1 {
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    Some(Spread {
        mean: round(mean, 6),
        sd: round(sd, 6),
        robots: n as u32,
    })
}

/// The planned path, by `body`, of the gesture a trial's command names, if it names one.
fn planned<'s>(body: &'s BodySetup, t: &Trial) -> Option<&'s [[f64; 3]]> {
    let (g, o) = (t.command.gesture?, t.command.object?);
    if !matches!(t.command.kind, CommandKind::Trained | CommandKind::Novel) {
        return None;
    }
    body.plan(g, usize::from(o)).map(|p| p.path.as_slice())
}

/// The words of a command as text.
pub fn command_text(setup: &Setup, trial: &Trial) -> String {
    let words: Vec<&str> = trial
        .command
        .words
        .iter()
        .map(|&w| setup.dictionary.text(w))
        .collect();
    words.join(" ")
}

/// The verb model's summary of `robots`, if they have verb models, with the commands of the
/// robot that kept its trials (robot 0 of repetition 0) where `commands` says so.
pub fn verb_summary<'r>(
    setup: &Setup,
    robots: impl IntoIterator<Item = &'r RobotResult>,
    commands: bool,
) -> Option<VerbModelSummary> {
    let robots: Vec<&RobotResult> = (robots.into_iter())
        .filter(|r| r.verb_model.is_some())
        .collect();
    let results: Vec<_> = robots
        .iter()
        .filter_map(|r| r.verb_model.as_ref())
        .collect();
    if results.is_empty() {
        return None;
    }
    let fields: [(&str, Pick); 5] = [
        ("trained_error_m", |m| m.trained_error_m),
        ("generalisation_error_m", |m| m.generalisation_error_m),
        ("noun_verb_silhouette", |m| m.noun_verb_silhouette),
        ("nouns_toward_object", |m| m.nouns_toward_object),
        ("verb_mean_ratio", |m| m.verb_mean_ratio),
    ];
    let spreads: BTreeMap<String, Spread> = fields
        .iter()
        .filter_map(|(name, pick)| {
            let values: Vec<f64> = results.iter().filter_map(|r| pick(&r.measures)).collect();
            Some(((*name).to_owned(), spread(&values)?))
        })
        .collect();
    let mean_of = |name: &str| spreads.get(name).map(|s| s.mean);
    let n = results.len() as f64;
    let kept = (robots.iter().filter(|_| commands))
        .find_map(|r| Some((r.id.index, r.verb_model.as_ref()?.trials.as_ref()?)));
    let commands = kept
        .map(|(robot, trials)| {
            // Angles per step: a trial holds steps x joints angles and one path point a step.
            let joints = trials
                .first()
                .map_or(1, |t| t.angles.len() / t.path.len().max(1));
            let map = word_map(trials, joints);
            let mm = |p: &[f64; 3]| p.map(|x| round(x, 4));
            trials
                .iter()
                .enumerate()
                .map(|(i, t)| CommandSummary {
                    words: command_text(setup, t),
                    kind: t.command.kind,
                    mean_error_m: t.mean_error().map(|e| round(e, 6)),
                    end_error_m: t.end_error().map(|e| round(e, 6)),
                    error_per_step_m: t.error.iter().map(|&e| round(e, 6)).collect(),
                    path: t.path.iter().map(mm).collect(),
                    gesture_path: planned(setup.body_of(robot), t)
                        .map_or_else(Vec::new, |p| p.iter().map(mm).collect()),
                    pca_curve: map
                        .as_ref()
                        .and_then(|m| m.curves.iter().find(|c| c.0 == i))
                        .map_or_else(Vec::new, |c| {
                            c.2.iter().map(|p| p.map(|x| round(x, 4))).collect()
                        }),
                })
                .collect()
        })
        .unwrap_or_default();
    Some(VerbModelSummary {
        trained_error_m: mean_of("trained_error_m"),
        generalisation_error_m: mean_of("generalisation_error_m"),
        noun_verb_silhouette: mean_of("noun_verb_silhouette"),
        nouns_toward_object: mean_of("nouns_toward_object"),
        verb_mean_ratio: mean_of("verb_mean_ratio"),
        spread: spreads.clone(),
        labels: round(
            results.iter().map(|r| f64::from(r.labels)).sum::<f64>() / n,
            3,
        ),
        demonstrations: round(
            results
                .iter()
                .map(|r| f64::from(r.demonstrations))
                .sum::<f64>()
                / n,
            3,
        ),
        commands,
    })
}
