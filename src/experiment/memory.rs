//! How much memory a run will take, estimated before anything is spawned: one robot and one
//! caregiver of each point are spawned alone and measured, and scaled to the worlds that a
//! run holds at once.

use crate::packed::Pack;
use crate::scenario::{MemoryScope, Population, Setup, TableScope};
use crate::world::{NeedState, ObjectState, Step, WorldState, new_world, snapshot, spawn_rep};
use std::mem::size_of;
use std::sync::Arc;

/// A run's memory, estimated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Bytes per robot in a world, with its share of needs, objects and caregivers, at the
    /// end of its iterations (the largest point's).
    pub per_robot: u64,
    /// Robots in the worlds held at once.
    pub robots_at_once: u64,
    /// Bytes in all: the worlds held at once, and every robot's results kept to the end.
    pub bytes: u64,
}

/// The robots of `setup` as setups without groups: each robot group's robot, gestures and
/// caregivers' memory scope as the whole population's (`setup` itself without groups).
fn kinds(setup: &Setup) -> Vec<Setup> {
    let Some(groups) = &setup.groups else {
        return vec![setup.clone()];
    };
    (groups.robots.iter())
        .map(|g| {
            let mut kind = Setup {
                groups: None,
                robot: g.robot.clone(),
                ..setup.clone()
            };
            kind.population.memory = groups.caregivers[g.caregiver_group].memory;
            if let Some(gestures) = &g.gestures {
                for c in &mut kind.conditions {
                    c.gestures = gestures.clone();
                }
            }
            kind
        })
        .collect()
}

/// A world of one robot and one caregiver of `setup` (of each kind of robot, the largest),
/// measured: bytes per robot (with its needs, objects and history at full length, and its
/// share of caregivers and tables), and bytes of each robot's results.
fn per_robot(setup: &Setup) -> (u64, u64) {
    (kinds(setup).iter())
        .map(one_robot)
        .fold((0, 0), |(a, b), (c, d)| (a.max(c), b.max(d)))
}

/// [`per_robot`] of a setup without groups.
fn one_robot(setup: &Setup) -> (u64, u64) {
    let population = Population {
        robots: 1,
        caregivers: 1,
        ..setup.population.clone()
    };
    let one = Arc::new(Setup {
        population,
        reps: 1,
        ..setup.clone()
    });
    let mut world = new_world(one, 0);
    spawn_rep(&mut world, 0);
    let WorldState {
        robots, caregivers, ..
    } = snapshot(&mut world);
    let robot: u64 = robots.iter().map(bytes).sum();
    // As a checkpoint encodes it (two bytes a step; one in memory), for a run that holds both.
    let history = (Step::SIZE as u64) * u64::from(setup.iterations);
    // When it acquired each word: at most every noun and every verb, in the robot and in
    // its results.
    let words = setup.objects.len() + crate::lexicon::Gesture::ALL.len();
    let acquired = (words * size_of::<(u32, crate::lexicon::WordId)>()) as u64;
    let needs = (setup.needs.len() * size_of::<NeedState>()) as u64;
    // An object's state (what a checkpoint holds of it), standing for its entity's
    // components, ticks and bookkeeping as well.
    let objects = (setup.objects.len() * size_of::<ObjectState>()) as u64;
    let p = &setup.population;
    let share = |per_thing: u64, things: u64| per_thing * things / u64::from(p.robots.max(1));
    let objects = match p.table {
        TableScope::PerRobot => objects,
        TableScope::Shared => share(objects, u64::from(p.caregivers)),
    };
    let caregiver: u64 = caregivers.iter().map(bytes).sum();
    // A caregiver with a mind per robot holds one more table per robot it meets.
    let minds = match p.memory {
        MemoryScope::Shared => share(caregiver, u64::from(p.caregivers)),
        MemoryScope::PerRobot => caregiver,
    };
    // Its result (rare parts boxed), with its history and acquisitions moved into it and its
    // words listed anew.
    let listed = (words * size_of::<crate::lexicon::WordId>()) as u64;
    let results = size_of::<super::RobotResult>() as u64 + history + acquired + listed;
    (
        robot + history + acquired + needs + objects + minds,
        results,
    )
}

/// A value's inline size plus its encoded length: a fair stand-in for what it holds on the
/// heap as well.
fn bytes<T: serde::Serialize>(value: &T) -> u64 {
    let encoded = postcard::experimental::serialized_size(value).unwrap_or(0);
    (size_of::<T>() + encoded) as u64
}

/// The memory `shard` of a run of `setups` (one per point) will take on `workers` threads; `all_at_once`
/// where every world is held side by side (a run with checkpoints, which also keeps the
/// encoded state of the last checkpoint, about as large, from one checkpoint to the next).
pub fn estimate(
    setups: &[Arc<Setup>],
    shard: super::Shard,
    workers: u64,
    all_at_once: bool,
) -> Estimate {
    let (mut largest, mut results) = (0u64, 0u64);
    for setup in setups {
        let (robot, result) = per_robot(setup);
        largest = largest.max(robot);
        let robots = u64::from(setup.population.robots);
        let reps = u64::from(setup.reps) * setup.conditions.len() as u64;
        results = results.saturating_add(robots.saturating_mul(reps).saturating_mul(result));
    }
    // The worlds as a run deals them out.
    let mut per_world: Vec<u64> = super::jobs(setups, shard, workers as u32)
        .into_iter()
        .map(|part| part.robots(&setups[part.point]))
        .collect();
    per_world.sort_unstable_by(|a, b| b.cmp(a));
    let held = if all_at_once {
        per_world.len()
    } else {
        workers as usize
    };
    let robots_at_once = (per_world.iter().take(held)).fold(0u64, |sum, &n| sum.saturating_add(n));
    let copies = if all_at_once { 2 } else { 1 };
    Estimate {
        per_robot: largest,
        robots_at_once,
        bytes: (robots_at_once.saturating_mul(largest))
            .saturating_mul(copies)
            .saturating_add(results),
    }
}

/// Bytes of memory the system can still give, where it says (Linux's `MemAvailable`).
pub fn available() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = info.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
