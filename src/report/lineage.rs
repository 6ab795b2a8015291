//! The measures of a generation, where the scenario has generations: how its robots speak
//! against their teachers, the real names and generation 0.

use super::summary::{Dist, round};
use crate::experiment::RobotResult;
use crate::experiment::WorldResults;
use crate::lexicon::WordId;
use crate::scenario::Setup;
use crate::stats::mean_sd;
use serde::{Deserialize, Serialize};

/// A share (0..=1) over units: its mean, sample sd and how many units had it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Share {
    /// Mean over the units.
    pub mean: f64,
    /// Sample standard deviation over the units.
    pub sd: f64,
    /// Units it is defined for.
    pub n: u32,
}

impl Share {
    fn of(values: impl Iterator<Item = f64>) -> Option<Self> {
        let values: Vec<f64> = values.collect();
        let (mean, sd) = mean_sd(&values);
        (!values.is_empty()).then(|| Self {
            mean: round(mean, 6),
            sd: round(sd, 6),
            n: values.len() as u32,
        })
    }
}

/// One generation of one condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LineageSummary {
    /// The generation (0: taught by the virtual caregiver).
    pub generation: u32,
    /// Per robot: words of its lexicon that are not real names or verbs.
    pub other_words: Dist,
    /// Per robot: the share of objects whose word, for it, is the real name.
    pub real_names: Option<Share>,
    /// Per robot, after generation 0: the share of objects either has a word for on which it
    /// and its teacher use the same word.
    pub teacher_words: Option<Share>,
    /// Per robot, after generation 0: the same for the verbs of the condition's gestures.
    pub teacher_verbs: Option<Share>,
    /// Per repetition: the share of generation 0's words for objects still in use.
    pub founders_kept: Option<Share>,
    /// Per repetition: how shared its robots' words for the objects are (see
    /// [`crate::experiment::RepLineage::consensus`]).
    pub consensus: Option<Share>,
}

/// The lineage measures of `batch` (one condition's robots of every rep), where `setup` has
/// generations.
pub fn lineage_summary(setup: &Setup, batch: &WorldResults) -> Option<LineageSummary> {
    let generation = setup.generation?.index;
    let robots: Vec<(&RobotResult, &crate::experiment::Lineage)> = (batch.robots.iter())
        .filter_map(|r| r.lineage.as_deref().map(|l| (r, l)))
        .collect();
    let real = |names: &[Option<WordId>]| {
        let objects = &setup.objects;
        let same = (names.iter().zip(objects)).filter(|(n, o)| **n == Some(o.name));
        same.count() as f64 / objects.len().max(1) as f64
    };
    Some(LineageSummary {
        generation,
        other_words: Dist::of(robots.iter().map(|(_, l)| l.others).collect()),
        real_names: Share::of(robots.iter().map(|(_, l)| real(&l.names))),
        teacher_words: Share::of(robots.iter().filter_map(|(_, l)| l.teacher_words)),
        teacher_verbs: Share::of(robots.iter().filter_map(|(_, l)| l.teacher_verbs)),
        founders_kept: Share::of(batch.lineage.iter().filter_map(|r| r.founders_kept)),
        consensus: Share::of(batch.lineage.iter().map(|r| r.consensus)),
    })
}

/// One line of `summary`'s measures for the human summary.
pub fn lineage_line(summary: &LineageSummary) -> String {
    let share = |s: &Option<Share>| match s {
        Some(s) => format!("{:.0} % ± {:.0}", 100.0 * s.mean, 100.0 * s.sd),
        None => "-".to_owned(),
    };
    format!(
        "generation {}: other words {:.2} ± {:.2}; real names for {} of objects; agrees with its teacher on {} of words, {} of verbs; generation 0's words in use {}; consensus {}",
        summary.generation,
        summary.other_words.mean,
        summary.other_words.sd,
        share(&summary.real_names),
        share(&summary.teacher_words),
        share(&summary.teacher_verbs),
        share(&summary.founders_kept),
        share(&summary.consensus),
    )
}
