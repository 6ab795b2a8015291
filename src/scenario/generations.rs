//! Generations: a point of a scenario with `generations` becomes one point per generation,
//! each with the caregivers its robots learn from.

use super::{AxisValue, CaregiverGroupSetup, Generation, Pairing, Point, Setup, Teachers};
use crate::rng::generation_key;

/// The name of the one caregiver group of a later generation of a mixed population.
pub const TEACHERS: &str = "teachers";

/// The name of the parameter that tells a generation's points apart.
pub const PARAMETER: &str = "generation";

/// The points of `point`'s generations, in order (the point itself without generations).
/// Generation 0 makes its conditions' founder gestures, with the scenario's caregivers (an
/// earlier run's robots, where `caregiver.robot` names them); every later generation has one
/// caregiver per teacher (a robot of the generation before, see [`Teachers`]) and random
/// streams of its own.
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
                if let Some(teachers) = teachers_group(&setup, caregivers) {
                    let groups = setup.groups.as_mut().expect("a mixed population");
                    groups.caregivers = vec![teachers];
                    for group in &mut groups.robots {
                        group.caregiver_group = 0;
                    }
                }
            }
            let mut parameters = point.parameters.clone();
            parameters.push((PARAMETER.to_owned(), AxisValue::Number(f64::from(index))));
            Point { parameters, setup }
        })
        .collect()
}

/// A later generation's teachers as the one caregiver group of a mixed population (none
/// without groups): every robot group attended, in index order, so that robot i is dealt as
/// without groups; the scenario's caregiver habits, capacity and memory (caregiver groups are
/// generation 0's).
fn teachers_group(setup: &Setup, caregivers: u32) -> Option<CaregiverGroupSetup> {
    let groups = setup.groups.as_ref()?;
    Some(CaregiverGroupSetup {
        name: TEACHERS.to_owned(),
        first: 0,
        count: caregivers,
        attends: (0..groups.robots.len()).collect(),
        caregiver: setup.caregiver.clone(),
        capacity: setup.population.capacity,
        memory: setup.population.memory,
        presence: None,
    })
}
