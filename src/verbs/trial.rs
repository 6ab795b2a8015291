//! The test phase: the caregiver's commands, the trajectories the robot generates for them,
//! and how those measure up (the paper's Fig. 6 and Fig. 8, and generalisation).

use super::{Demonstration, Phrase};
use crate::lexicon::{Gesture, WordId};
use crate::projection::{Pca, silhouette};
use serde::{Deserialize, Serialize};

/// What a command tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum CommandKind {
    /// A verb and a noun heard together in a label (Fig. 6).
    Trained,
    /// A known verb and a known noun never heard together (generalisation).
    Novel,
    /// A known verb alone (Fig. 8).
    Verb,
    /// A known noun alone (Fig. 8).
    Noun,
}

/// One command of the test phase.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// What it tests.
    pub kind: CommandKind,
    /// The words the robot hears (content words, in order).
    pub words: Phrase,
    /// The gesture it names, if any.
    pub gesture: Option<Gesture>,
    /// The object it names, if any.
    pub object: Option<u8>,
}

/// The distinct gestures and the distinct objects of `demos`, each in order.
pub fn demonstrated(demos: &[Demonstration]) -> (Vec<Gesture>, Vec<u8>) {
    let mut gestures: Vec<Gesture> = demos.iter().map(|d| d.gesture).collect();
    gestures.sort();
    gestures.dedup();
    let mut objects: Vec<u8> = demos.iter().map(|d| d.object).collect();
    objects.sort();
    objects.dedup();
    (gestures, objects)
}

/// The test phase's commands for a robot that heard `demos`: every demonstrated (verb,
/// noun) pair; every pair of a heard verb and a heard noun never heard together that the arm
/// can make (`planned`); every heard verb alone; every heard noun alone. `phrase` gives the
/// content words of the command for a pair, `verb` and `noun` the single words.
pub fn commands(
    demos: &[Demonstration],
    phrase: impl Fn(Gesture, u8) -> Phrase,
    verb: impl Fn(Gesture) -> WordId,
    noun: impl Fn(u8) -> WordId,
    planned: impl Fn(Gesture, u8) -> bool,
) -> Vec<Command> {
    let (gestures, objects) = demonstrated(demos);
    let heard = |g, o| demos.iter().any(|d| d.gesture == g && d.object == o);
    let pair = |kind, g, o| Command {
        kind,
        words: phrase(g, o),
        gesture: Some(g),
        object: Some(o),
    };
    let mut out = Vec::new();
    for &g in &gestures {
        for &o in &objects {
            if heard(g, o) {
                out.push(pair(CommandKind::Trained, g, o));
            } else if planned(g, o) {
                out.push(pair(CommandKind::Novel, g, o));
            }
        }
    }
    out.extend(gestures.iter().map(|&g| Command {
        kind: CommandKind::Verb,
        words: [verb(g)].into_iter().collect(),
        gesture: Some(g),
        object: None,
    }));
    out.extend(objects.iter().map(|&o| Command {
        kind: CommandKind::Noun,
        words: [noun(o)].into_iter().collect(),
        gesture: None,
        object: Some(o),
    }));
    out
}

/// A command and what the robot made of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trial {
    /// The command.
    pub command: Command,
    /// The generated joint angles, steps x joints (rad).
    pub angles: Vec<f32>,
    /// The end effector's path when the arm executes them (root frame, metres).
    pub path: Vec<[f64; 3]>,
    /// Distance per step to the path of the gesture the command names (the demonstrated one
    /// for a trained command, the one the arm would plan for a novel one), metres; empty
    /// for single words.
    pub error: Vec<f64>,
}

impl Trial {
    /// The mean of the per-step distances (metres), if the command names a gesture.
    pub fn mean_error(&self) -> Option<f64> {
        (!self.error.is_empty()).then(|| self.error.iter().sum::<f64>() / self.error.len() as f64)
    }

    /// The distance at the path's end (metres), if the command names a gesture.
    pub fn end_error(&self) -> Option<f64> {
        self.error.last().copied()
    }
}

/// Euclidean distance per step between two paths of the same length (metres).
pub fn path_distance(a: &[[f64; 3]], b: &[[f64; 3]]) -> Vec<f64> {
    a.iter()
        .zip(b)
        .map(|(p, q)| {
            p.iter()
                .zip(q)
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

/// The single-word trajectories in the plane of their two principal components (Fig. 8).
#[derive(Clone, Debug, PartialEq)]
pub struct WordMap {
    /// The projection, fitted on every step of every single-word trajectory.
    pub pca: Pca,
    /// Each single-word trial's index among the trials, whether it is a verb, and its curve.
    pub curves: Vec<(usize, bool, Vec<[f64; 2]>)>,
    /// Silhouette of nouns against verbs, each trajectory its curve in the plane.
    pub silhouette: Option<f64>,
}

/// Projects the single-word trials of `trials` (generated with `joints` angles per step).
pub fn word_map(trials: &[Trial], joints: usize) -> Option<WordMap> {
    let singles: Vec<(usize, bool)> = trials
        .iter()
        .enumerate()
        .filter_map(|(i, t)| match t.command.kind {
            CommandKind::Verb => Some((i, true)),
            CommandKind::Noun => Some((i, false)),
            _ => None,
        })
        .collect();
    let points: Vec<f64> = singles
        .iter()
        .flat_map(|&(i, _)| trials[i].angles.iter().map(|&a| f64::from(a)))
        .collect();
    let pca = Pca::fit(&points, joints, 2)?;
    let curves: Vec<(usize, bool, Vec<[f64; 2]>)> = singles
        .iter()
        .map(|&(i, verb)| {
            let curve = trials[i]
                .angles
                .chunks_exact(joints)
                .map(|step| {
                    let step: Vec<f64> = step.iter().map(|&a| f64::from(a)).collect();
                    let p = pca.project(&step);
                    [p[0], p[1]]
                })
                .collect();
            (i, verb, curve)
        })
        .collect();
    let flat: Vec<Vec<f64>> = curves
        .iter()
        .map(|(_, _, c)| c.iter().flatten().copied().collect())
        .collect();
    let labels: Vec<usize> = curves
        .iter()
        .map(|&(_, verb, _)| usize::from(verb))
        .collect();
    let silhouette = silhouette(&flat, &labels);
    Some(WordMap {
        pca,
        curves,
        silhouette,
    })
}

/// What a robot's test phase shows, each `None` where it had nothing to measure.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// Mean over trained commands of the mean per-step end-effector distance (metres).
    pub trained_error_m: Option<f64>,
    /// Mean over novel commands of the end-effector distance at the path's end (metres).
    pub generalisation_error_m: Option<f64>,
    /// Silhouette of noun-only against verb-only trajectories in the PCA plane.
    pub noun_verb_silhouette: Option<f64>,
    /// Fraction of noun-only trajectories whose path ends nearer their object than any
    /// other object.
    pub nouns_toward_object: Option<f64>,
    /// Mean distance of verb-only trajectories to the mean of the demonstrated ones, over the
    /// demonstrated ones' mean distance to it (below 1: a verb alone gives a trajectory nearer
    /// the mean than a typical learned one), in joint space.
    pub verb_mean_ratio: Option<f64>,
}

fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// The measures of one robot's `trials`, with `objects` (positions, root frame, metres), the
/// demonstrated trajectories' angles `demonstrated` (steps x joints each) and `joints`.
pub fn measure(
    trials: &[Trial],
    objects: &[[f64; 3]],
    demonstrated: &[&[f32]],
    joints: usize,
) -> Measures {
    let of = |kind| trials.iter().filter(move |t| t.command.kind == kind);
    let dist = |a: &[f64; 3], b: &[f64; 3]| path_distance(&[*a], &[*b])[0];
    let toward = |t: &Trial| -> Option<f64> {
        let (end, own) = (t.path.last()?, objects.get(usize::from(t.command.object?))?);
        let mine = dist(end, own);
        Some(f64::from(u8::from(
            objects
                .iter()
                .all(|o| std::ptr::eq(o, own) || dist(end, o) > mine),
        )))
    };
    let centre: Option<Vec<f64>> = (!demonstrated.is_empty()).then(|| {
        let n = demonstrated.len() as f64;
        let mut c = vec![0.0; demonstrated[0].len()];
        for d in demonstrated {
            for (c, &a) in c.iter_mut().zip(d.iter()) {
                *c += f64::from(a) / n;
            }
        }
        c
    });
    let to_centre = |a: &[f32], c: &[f64]| -> f64 {
        a.iter()
            .zip(c)
            .map(|(&x, y)| (f64::from(x) - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let verb_mean_ratio = centre.as_ref().and_then(|c| {
        let spread = mean(demonstrated.iter().map(|d| to_centre(d, c)))?;
        let verbs = mean(of(CommandKind::Verb).map(|t| to_centre(&t.angles, c)))?;
        (spread > 0.0).then(|| verbs / spread)
    });
    Measures {
        trained_error_m: mean(of(CommandKind::Trained).filter_map(Trial::mean_error)),
        generalisation_error_m: mean(of(CommandKind::Novel).filter_map(Trial::end_error)),
        noun_verb_silhouette: word_map(trials, joints).and_then(|m| m.silhouette),
        nouns_toward_object: mean(of(CommandKind::Noun).filter_map(toward)),
        verb_mean_ratio,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(gesture: Gesture, object: u8) -> Demonstration {
        Demonstration {
            words: [gesture as u16, 10 + u16::from(object)]
                .into_iter()
                .collect(),
            inputs: Default::default(),
            gesture,
            object,
            trajectory: 0,
        }
    }

    #[test]
    fn commands_cover_trained_novel_and_single_words() {
        let demos = [demo(Gesture::Take, 0), demo(Gesture::Give, 1)];
        let cmds = commands(
            &demos,
            |g, o| [g as u16, 10 + u16::from(o)].into_iter().collect(),
            |g| g as u16,
            |o| 10 + u16::from(o),
            |g, _| g != Gesture::Give,
        );
        let kinds: Vec<(CommandKind, Option<Gesture>, Option<u8>)> =
            cmds.iter().map(|c| (c.kind, c.gesture, c.object)).collect();
        assert_eq!(
            kinds,
            [
                (CommandKind::Trained, Some(Gesture::Give), Some(1)),
                (CommandKind::Trained, Some(Gesture::Take), Some(0)),
                (CommandKind::Novel, Some(Gesture::Take), Some(1)),
                (CommandKind::Verb, Some(Gesture::Give), None),
                (CommandKind::Verb, Some(Gesture::Take), None),
                (CommandKind::Noun, None, Some(0)),
                (CommandKind::Noun, None, Some(1)),
            ]
        );
        assert_eq!(cmds[2].words.as_slice(), [Gesture::Take as u16, 11]);
    }

    fn trial(kind: CommandKind, object: Option<u8>, angles: Vec<f32>, end: [f64; 3]) -> Trial {
        Trial {
            command: Command {
                kind,
                words: Phrase::new(),
                gesture: None,
                object,
            },
            path: vec![[0.0; 3], end],
            error: if matches!(kind, CommandKind::Trained | CommandKind::Novel) {
                vec![0.0, 0.02]
            } else {
                Vec::new()
            },
            angles,
        }
    }

    #[test]
    fn measures_read_the_trials() {
        let objects = [[0.4, -0.4, 0.9], [0.4, 0.0, 0.9]];
        let trials = [
            trial(CommandKind::Trained, Some(0), vec![0.0; 4], [0.0; 3]),
            trial(CommandKind::Novel, Some(1), vec![0.0; 4], [0.0; 3]),
            // Nouns spread out, ending at their objects (the second one at the wrong one).
            trial(
                CommandKind::Noun,
                Some(0),
                vec![1.0, 0.0, 1.0, 0.0],
                objects[0],
            ),
            trial(
                CommandKind::Noun,
                Some(1),
                vec![-1.0, 0.0, -1.0, 0.0],
                objects[0],
            ),
            // Verbs together near the middle.
            trial(CommandKind::Verb, None, vec![0.0, 0.1, 0.0, 0.1], [0.0; 3]),
            trial(CommandKind::Verb, None, vec![0.0, 0.2, 0.0, 0.2], [0.0; 3]),
        ];
        let demonstrated: [&[f32]; 2] = [&[1.0, 0.0, 1.0, 0.0], &[-1.0, 0.0, -1.0, 0.0]];
        let m = measure(&trials, &objects, &demonstrated, 2);
        assert_eq!(m.trained_error_m, Some(0.01));
        assert_eq!(m.generalisation_error_m, Some(0.02));
        assert_eq!(m.nouns_toward_object, Some(0.5));
        let ratio = m.verb_mean_ratio.unwrap();
        assert!(ratio > 0.1 && ratio < 0.3, "{ratio}");
        let map = word_map(&trials, 2).unwrap();
        assert_eq!(map.curves.len(), 4);
        assert!(m.noun_verb_silhouette.unwrap() < 0.5);
    }
}
