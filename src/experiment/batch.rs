//! One world of repetitions on its way: spawned anew or restored from a state, run in
//! stretches of steps, and collected once every robot has had its iterations.

use super::{Part, WorldResults, collect, keep_teachers};
use crate::replay::Tape;
use crate::scenario::Setup;
use crate::systems;
use crate::world::{
    self, Clock, Link, RestoreError, RobotId, Threading, Turns, WorldState, WorldView,
};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::Schedule;
use std::ops::Range;
use std::sync::Arc;

/// Fewest robots in a world for its per-robot systems to run in parallel (below this, the
/// parallelism across worlds is the cheaper one) and to prefetch (below this, about 10 MB of
/// robot state, it fits in cache; the threshold is shared, not tuned for prefetching).
pub const PARALLEL_ROBOTS: u64 = 4096;

/// A world of repetitions of one condition, with its schedule.
pub struct Batch {
    setup: Arc<Setup>,
    world: World,
    schedule: Schedule,
    /// Robots in the world.
    robots: u64,
    /// Robot-iterations made so far (in a linked world, by all the repetition's robots).
    done: u64,
    /// Robot-iterations to make (in a linked world, by all the repetition's robots).
    target: u64,
    /// The processes it shares its repetition with, if it holds only part of one.
    link: Option<Link>,
    turns: QueryState<&'static Turns>,
}

impl Batch {
    /// The world of repetitions `reps` of condition `condition`, before its first step.
    pub fn new(setup: Arc<Setup>, condition: usize, reps: Range<u32>) -> Self {
        Self::of(setup, &Part::whole(0, condition, reps))
    }

    /// The world of `part` (of `setup`'s point), before its first step.
    pub fn of(setup: Arc<Setup>, part: &Part) -> Self {
        let mut world = world::new_world(setup.clone(), part.condition);
        let caregivers = part.caregiver_range(&setup);
        for rep in part.reps.clone() {
            world::spawn_part(&mut world, rep, caregivers.clone());
        }
        Self::ready(setup, world)
    }

    /// The world of condition `condition` rebuilt from `state`, to run on as it would have.
    pub fn restore(
        setup: Arc<Setup>,
        condition: usize,
        state: &WorldState,
    ) -> Result<Self, RestoreError> {
        let world = world::restore(setup.clone(), condition, state)?;
        Ok(Self::ready(setup, world))
    }

    fn ready(setup: Arc<Setup>, mut world: World) -> Self {
        world::reserve_histories(&mut world);
        let robots = world.query::<&RobotId>().iter(&world).count() as u64;
        let threads = bevy_tasks::ComputeTaskPool::try_get().map_or(1, |pool| pool.thread_num());
        *world.resource_mut::<Threading>() = Threading {
            parallel: robots >= PARALLEL_ROBOTS && threads > 1,
            prefetch: robots >= PARALLEL_ROBOTS,
        };
        let mut turns = world.query::<&Turns>();
        let done = sum(&mut turns, &world);
        Self {
            target: robots * u64::from(setup.iterations),
            setup,
            world,
            schedule: systems::schedule(),
            robots,
            done,
            link: None,
            turns,
        }
    }

    /// The same world, holding its part of a repetition that `link`'s processes share (as
    /// spawned, or restored from a state): it runs until every robot of the repetition has
    /// had its iterations, in step with the others. Until its next step it counts only its
    /// own robots' iterations as made (which the progress shows, and no result depends on).
    pub fn linked(mut self, link: Link) -> Self {
        self.target = u64::from(self.setup.population.robots) * u64::from(self.setup.iterations);
        self.world.insert_resource(link.clone());
        self.link = Some(link);
        self
    }

    /// Steps the world has run.
    pub fn step(&self) -> u64 {
        u64::from(self.world.resource::<Clock>().0)
    }

    /// Whether every robot has had all its iterations.
    pub fn is_done(&self) -> bool {
        self.done >= self.target
    }

    /// Runs steps until the world has run `until` steps or every robot has had its
    /// iterations, whichever comes first; `tick` hears how many robot-iterations each step
    /// made.
    pub fn advance(&mut self, until: u64, tick: &(dyn Fn(u64) + Sync)) {
        if let Some(link) = self.link.clone() {
            // Every process runs the step, and hears how many robot-iterations all made; it
            // shows its part's share of them.
            let share = |n: u64| {
                let part = u128::from(n) * u128::from(self.robots);
                (part / u128::from(self.setup.population.robots.max(1))) as u64
            };
            while !self.is_done() && self.step() < until {
                self.schedule.run(&mut self.world);
                let now = link.crossing.sum(sum(&mut self.turns, &self.world));
                tick(share(now) - share(self.done));
                self.done = now;
            }
        } else if !self.setup.anyone_waits() {
            // Nobody waits: every step is one iteration of every robot.
            let end = until.min(u64::from(self.setup.iterations));
            for _ in self.step()..end {
                self.schedule.run(&mut self.world);
                self.done += self.robots;
                tick(self.robots);
            }
        } else {
            // Steps go on until every robot has had all its iterations; each step a present
            // caregiver answers at least one robot, so this ends.
            while !self.is_done() && self.step() < until {
                self.schedule.run(&mut self.world);
                let now = sum(&mut self.turns, &self.world);
                tick(now - self.done);
                self.done = now;
            }
        }
    }

    /// The world itself.
    pub(crate) fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// The world's state now.
    pub fn snapshot(&mut self) -> WorldState {
        world::snapshot(&mut self.world)
    }

    /// The world's state now, borrowed from it.
    pub fn view(&mut self) -> WorldView<'_> {
        world::view(&mut self.world)
    }

    /// Records the steps of `tape`'s robot from the next step on (see [`crate::replay`]).
    pub fn insert_tape(&mut self, tape: Tape) {
        self.world.insert_resource(tape);
    }

    /// The tape the world recorded, taken out of it.
    pub fn take_tape(&mut self) -> Option<Tape> {
        self.world.remove_resource::<Tape>()
    }

    /// Runs the test phase where the scenario has a verb model, and collects the results.
    pub fn finish(mut self) -> WorldResults {
        self.test_and_collect()
    }

    /// As [`Batch::finish`], keeping every robot's teacher in the results (for a later
    /// generation, or a checkpoint that a later run's robot caregivers come from).
    pub fn finish_with_teachers(mut self) -> WorldResults {
        let mut results = self.test_and_collect();
        keep_teachers(&self.setup, &mut self.world, &mut results);
        results
    }

    fn test_and_collect(&mut self) -> WorldResults {
        if self.setup.verb_model.is_some() {
            systems::test_schedule().run(&mut self.world);
        }
        collect(&self.setup, &mut self.world)
    }
}

/// Iterations had by every robot of `world` together.
fn sum(turns: &mut QueryState<&'static Turns>, world: &World) -> u64 {
    turns.iter(world).map(|t| u64::from(t.0)).sum()
}
