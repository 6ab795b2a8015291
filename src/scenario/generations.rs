//! Generations: a point of a scenario with `generations` becomes one point per generation,
//! each with the caregivers its robots learn from.

use super::{AxisValue, Generation, Pairing, Point, Teachers};
use crate::rng::generation_key;

/// The name of the parameter that tells a generation's points apart.
pub const PARAMETER: &str = "generation";

/// The points of `point`'s generations, in order (the point itself without generations).
/// Generation 0 makes its conditions' founder gestures, with the scenario's caregivers (an
/// earlier run's robots, where `caregiver.robot` names them); every
/// later generation has one caregiver per teacher (a robot of the generation before, see
/// [`Teachers`]) and random streams of its own.
pub fn expand(point: Point) -> Vec<Point> {
    let Some(generation) = point.setup.generation else {
        return vec![point];
    };
    (0..generation.count)
        .map(|index| {
            let mut setup = point.setup.clone();
            setup.generation = Some(Generation {
                index,
                ..generation
            });
            for condition in &mut setup.conditions {
                condition.key = generation_key(condition.key, index);
                if let (0, Some(founders)) = (index, &condition.founder_gestures) {
                    condition.gestures = founders.clone();
                }
            }
            if index > 0 {
                // Taught by the generation before, not by an earlier run's robots.
                setup.tutors = None;
                let robots = setup.population.robots;
                let (caregivers, pairing) = match generation.teachers {
                    Teachers::OneEach => (robots, Pairing::Fixed),
                    Teachers::Shared { learners } => (robots / learners.max(1), Pairing::Fixed),
                    Teachers::Redealt { every } => (robots, Pairing::Reshuffle { every }),
                };
                setup.population.caregivers = caregivers;
                setup.population.pairing = pairing;
            }
            let mut parameters = point.parameters.clone();
            parameters.push((PARAMETER.to_owned(), AxisValue::Number(f64::from(index))));
            Point { parameters, setup }
        })
        .collect()
}
