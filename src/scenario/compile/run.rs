//! The run's size: its name, repetitions, iterations and averaging window, and how often it
//! is checkpointed.

use super::{Problems, check};
use crate::scenario::Scenario;
use crate::scenario::locate::PathStep::Field;

/// Checks `name`, `reps`, `iterations`, `window` and `checkpoint`.
pub(super) fn validate(s: &Scenario, p: &mut Problems) {
    check(p, !s.name.trim().is_empty(), vec![Field("name")], || {
        "the scenario needs a name".into()
    });
    check(
        p,
        (1..=1_000_000).contains(&s.reps),
        vec![Field("reps")],
        || format!("reps must be between 1 and 1000000, not {}", s.reps),
    );
    check(p, s.iterations >= 1, vec![Field("iterations")], || {
        format!("iterations must be at least 1, not {}", s.iterations)
    });
    check(
        p,
        s.iterations <= 10_000_000,
        vec![Field("iterations")],
        || "iterations must be at most 10000000".into(),
    );
    check(
        p,
        s.window >= 1 && s.window <= s.iterations.max(1),
        vec![Field("window")],
        || {
            format!(
                "window must be between 1 and iterations ({}), not {}",
                s.iterations, s.window
            )
        },
    );
    // Every count of the run's work and outputs is a u64.
    let work = [
        s.reps,
        s.iterations,
        i64::from(s.population.robots),
        s.conditions.len() as i64,
    ]
    .iter()
    .map(|&n| u128::try_from(n.max(0)).unwrap_or(0))
    .fold(1u128, |product, n| product.saturating_mul(n));
    check(
        p,
        work <= u128::from(u64::MAX),
        vec![Field("population"), Field("robots")],
        || {
            format!(
                "reps x iterations x robots x conditions is {work}, more robot-iterations than can be counted (2^64)"
            )
        },
    );
    if let Some(policy) = &s.checkpoint {
        check(
            p,
            policy.every >= 1,
            vec![Field("checkpoint"), Field("every")],
            || "checkpoint.every must be at least 1 step".into(),
        );
    }
}
