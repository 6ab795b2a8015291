//! Repetitions cut among processes that talk, played here by threads: one part per thread,
//! linked by an in-memory [`Crossing`], together give the results of the one world.

use super::{Batch, Part, PlacedWorld, Shard, WorldResults, join};
use crate::scenario::Setup;
use crate::world::{Crossing, Link};
use std::ops::Range;
use std::path::Path;
use std::sync::{Arc, Barrier, Mutex};

/// What the members of one in-memory crossing leave for each other.
struct Board {
    barrier: Barrier,
    /// Each member's values of the current call.
    values: Mutex<Vec<Vec<u64>>>,
    /// `mail[from][to]`, for the current exchange.
    mail: Mutex<Vec<Vec<Vec<u8>>>>,
}

/// One thread's end of a [`Board`].
struct Member {
    board: Arc<Board>,
    me: usize,
}

impl Member {
    /// Every member's `values`, once all have given theirs.
    fn all(&self, values: &[u64]) -> Vec<Vec<u64>> {
        self.board.values.lock().unwrap()[self.me] = values.to_vec();
        self.board.barrier.wait();
        let all = self.board.values.lock().unwrap().clone();
        self.board.barrier.wait();
        all
    }
}

impl Crossing for Member {
    fn member(&self) -> usize {
        self.me
    }

    fn min(&self, values: &mut [u64]) {
        for theirs in self.all(values) {
            (values.iter_mut().zip(theirs)).for_each(|(v, t)| *v = (*v).min(t));
        }
    }

    fn sum(&self, value: u64) -> u64 {
        self.all(&[value]).iter().map(|v| v[0]).sum()
    }

    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        self.board.mail.lock().unwrap()[self.me] = outgoing;
        self.board.barrier.wait();
        let mut mail = self.board.mail.lock().unwrap();
        let mine = mail
            .iter_mut()
            .map(|from| std::mem::take(&mut from[self.me]));
        let mine = mine.collect();
        drop(mail);
        self.board.barrier.wait();
        mine
    }
}

/// `population_100k` made small: `population` its population's fields, 80 iterations.
fn setup(population: &str) -> Arc<Setup> {
    let text = std::fs::read_to_string("scenarios/population_100k.ron").unwrap();
    let text = text
        .replace(
            "population: Population(robots: 100000, caregivers: 10000)",
            &format!("population: Population({population})"),
        )
        .replace("iterations: 300", "iterations: 80");
    Arc::new(crate::scenario::parse(Path::new("linked.ron"), &text).unwrap())
}

/// Plays `batch` to its end in stretches of `every` steps; where `link` is given, the world
/// is rebuilt from its state after each stretch, linked again, as a resumed run rebuilds it.
fn play(mut batch: Batch, every: u64, link: Option<(&Arc<Setup>, Link)>) -> WorldResults {
    let mut until = every;
    while !batch.is_done() {
        batch.advance(until, &|_| ());
        if let (Some((setup, link)), false) = (&link, batch.is_done()) {
            let state = batch.snapshot();
            batch = Batch::restore((*setup).clone(), 0, &state).unwrap();
            batch = batch.linked(link.clone());
        }
        until += every;
    }
    batch.finish()
}

/// Repetition 0 of `setup` cut among `members` threads that talk, in stretches of `every`
/// steps (each part rebuilt from its state after each where `rebuilt`), joined; with the
/// robots each part ended with that it did not start with.
fn linked(setup: &Arc<Setup>, members: u32, every: u64, rebuilt: bool) -> (WorldResults, usize) {
    let setups = [setup.clone()];
    let parts: Vec<Part> = (1..=members)
        .flat_map(|i| Shard::new(i, members).unwrap().talking().parts(&setups))
        .collect();
    let held: Vec<Range<u32>> = parts
        .iter()
        .map(|p| p.caregivers.clone().unwrap())
        .collect();
    let board = Arc::new(Board {
        barrier: Barrier::new(parts.len()),
        values: Mutex::new(vec![Vec::new(); parts.len()]),
        mail: Mutex::new(vec![Vec::new(); parts.len()]),
    });
    let worlds: Vec<PlacedWorld> = std::thread::scope(|scope| {
        let threads: Vec<_> = (parts.iter().enumerate())
            .map(|(me, part)| {
                let board = board.clone();
                let link = Link {
                    crossing: Arc::new(Member { board, me }),
                    held: held.clone(),
                };
                let batch = Batch::of(setup.clone(), part).linked(link.clone());
                let again = rebuilt.then_some((setup, link));
                scope.spawn(move || (part.clone(), play(batch, every, again)))
            })
            .collect();
        threads.into_iter().map(|t| t.join().unwrap()).collect()
    });
    let moved = (worlds.iter())
        .map(|(part, results)| {
            let carers = part.caregivers.clone().unwrap();
            let started: Vec<u32> = setup.wards_of(carers).collect();
            let robots = results.robots.iter();
            robots.filter(|r| !started.contains(&r.id.index)).count()
        })
        .sum();
    let mut joined = join(&setups, worlds).unwrap();
    (joined.remove(0).remove(0), moved)
}

#[test]
fn a_repetition_cut_among_linked_parts_runs_as_its_one_world() {
    for (population, every, moves, rebuilt) in [
        // Re-dealt on a shared table nobody contends for.
        (
            "robots: 40, caregivers: 8, pairing: Reshuffle(every: 7)",
            1000,
            true,
            false,
        ),
        // Robots that wait, carrying their own tables (which gestures move) and their
        // caregivers' memory of them staying behind.
        (
            "robots: 40, caregivers: 8, capacity: 2, memory: PerRobot, table: PerRobot, \
             pairing: Reshuffle(every: 5)",
            13,
            true,
            false,
        ),
        // The same, each part rebuilt from its state every 13 steps, as a resumed run's
        // worlds are: its moved robots' entities are numbered anew.
        (
            "robots: 40, caregivers: 8, capacity: 2, memory: PerRobot, table: PerRobot, \
             pairing: Reshuffle(every: 5)",
            13,
            true,
            true,
        ),
        // Re-dealt, on a contested shared table.
        (
            "robots: 40, caregivers: 8, pairing: Reshuffle(every: 9), in_use_steps: 3",
            17,
            true,
            true,
        ),
        // Fixed caregivers on a contested shared table: only the claims cross.
        (
            "robots: 40, caregivers: 8, in_use_steps: 2",
            1000,
            false,
            false,
        ),
    ] {
        let setup = setup(population);
        let whole = play(
            Batch::of(setup.clone(), &Part::whole(0, 0, 0..1)),
            1000,
            None,
        );
        for members in [2, 3] {
            let (cut, moved) = linked(&setup, members, every, rebuilt);
            assert!(
                cut == whole,
                "{population}, {members} parts: results differ"
            );
            assert_eq!(
                moved > 0,
                moves,
                "{population}, {members} parts: {moved} moved"
            );
        }
    }
}
