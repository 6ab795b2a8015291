//! The ranks of an MPI run and what passes between them: at the start, whether rank 0 could
//! claim the output folder (one broadcast byte); at the end, each rank's worlds to rank 0
//! (their postcard encoding: one gathered length per rank, then the bytes, point to point,
//! in messages of at most [`CHUNK`] bytes, since MPI counts are 32-bit). Rank 0 says on
//! stderr how long it waited for the others and how long their results took to arrive.

use crate::cli::run::{self, Job, Peers};
use crate::error::Error;
use crate::experiment::{self, PlacedWorld, Shard, ShardError};
use mpi::Threading;
use mpi::environment::Universe;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;
use std::time::Instant;

/// Most bytes in one message.
const CHUNK: usize = 1 << 30;

/// This process as one rank of an MPI run.
pub struct Cluster {
    universe: Universe,
    rank: i32,
    size: i32,
}

impl Cluster {
    /// MPI, started where a launcher started this process as a rank; `None` otherwise.
    pub fn start() -> Result<Option<Self>, Error> {
        if super::launched().is_none() {
            return Ok(None);
        }
        let Some((universe, _)) = mpi::initialize_with_threading(Threading::Funneled) else {
            return Ok(None);
        };
        let world = universe.world();
        let (rank, size) = (world.rank(), world.size());
        Ok(Some(Self {
            universe,
            rank,
            size,
        }))
    }

    /// Whether this is rank 0, which writes the outputs.
    pub fn is_root(&self) -> bool {
        self.rank == 0
    }

    /// Waits for every rank to come here.
    pub fn barrier(&self) {
        self.universe.world().barrier();
    }

    /// Runs this rank's share of `job`; rank 0 writes the outputs into the folder it claims
    /// (refused if it holds an earlier run, unless `force`). A rank that fails once the run
    /// has begun says so, naming itself, and aborts every rank with its exit code.
    pub fn execute(&self, mut job: Job, force: bool) -> Result<(), Error> {
        if self.size == 1 {
            run::claim_folder(&job.dir, force)?;
            return run::execute(job, None);
        }
        if !job.shard.is_whole() {
            return Err(Error::Usage(
                "--shard: an MPI run shares its repetitions among its ranks; leave out --shard"
                    .into(),
            ));
        }
        if job.spec.is_some() {
            return Err(Error::Usage(
                "an MPI run is not checkpointed yet: leave out --checkpoint-every (and the \
                 scenario's checkpoint), or checkpoint shards (--shard I/N) instead"
                    .into(),
            ));
        }
        let setups = run::setups(&job.points);
        job.shard = (Shard::new(self.rank as u32 + 1, self.size as u32))
            .and_then(|s| s.fitting(&setups))
            .map_err(|e| match e {
                ShardError::TooMany { count, units, .. } => Error::Usage(format!(
                    "{count} MPI ranks share a run's repetitions and sweep points, and this \
                     run has {units} (points x conditions x reps); the caregiver groups of one \
                     world are not shared among ranks yet: start at most {units} rank{}",
                    if units == 1 { "" } else { "s" }
                )),
                e => Error::Usage(e.to_string()),
            })?;
        let world = self.universe.world();
        job.threads = job.threads.or_else(|| Some(threads_per_rank(&world)));
        let claimed = match self.rank {
            0 => run::claim_folder(&job.dir, force),
            _ => Ok(()),
        };
        let mut ok = u8::from(claimed.is_ok());
        world.process_at_rank(0).broadcast_into(&mut ok);
        claimed?;
        if ok == 0 {
            return Err(Error::Usage("rank 0 refused the output folder".into()));
        }
        let done = match self.rank {
            0 => run::execute(job, Some(&Gather { world: &world })),
            _ => serve(&world, job),
        };
        if let Err(e) = done {
            eprintln!("rank {}: {e}", self.rank);
            world.abort(i32::from(e.exit_code()));
        }
        Ok(())
    }
}

/// Worker threads for each rank: the cores it may run on where the launcher bound it to
/// some (mpirun's default, `--map-by slot:PE=T`, or srun's `--cpus-per-task`); otherwise the
/// node's cores shared among the ranks on it.
fn threads_per_rank(world: &SimpleCommunicator) -> usize {
    let mine = std::thread::available_parallelism().map_or(1, |n| n.get());
    let online = std::fs::read_to_string("/sys/devices/system/cpu/online")
        .ok()
        .and_then(|list| cpus_in(&list));
    if online.is_some_and(|online| mine < online) {
        return mine;
    }
    let on_node = world.split_shared(0).size().max(1) as usize;
    (mine / on_node).max(1)
}

/// How many CPUs a Linux CPU list names ("0-3,8-11" names 8), if it reads.
fn cpus_in(list: &str) -> Option<usize> {
    list.trim().split(',').try_fold(0, |n, part| {
        let (first, last) = part.split_once('-').unwrap_or((part, part));
        let (first, last): (usize, usize) = (first.parse().ok()?, last.parse().ok()?);
        Some(n + last.checked_sub(first)? + 1)
    })
}

/// A rank other than 0: runs its share and sends its worlds to rank 0.
fn serve(world: &SimpleCommunicator, job: Job) -> Result<(), Error> {
    let setups = run::setups(&job.points);
    let results = experiment::run_points(
        &setups,
        job.shard,
        job.threads.unwrap_or(0),
        &|_| (),
        &|_| (),
    )
    .map_err(|source| Error::ThreadPool {
        requested: job.threads,
        source,
    })?;
    let worlds = experiment::worlds_of(job.shard, &setups, results);
    let bytes = postcard::to_allocvec(&worlds).expect("results always serialize");
    let root = world.process_at_rank(0);
    root.gather_into(&(bytes.len() as u64));
    for chunk in bytes.chunks(CHUNK) {
        root.send(chunk);
    }
    Ok(())
}

/// Rank 0's view of the others.
struct Gather<'a> {
    world: &'a SimpleCommunicator,
}

impl Peers for Gather<'_> {
    fn gather(&self) -> Result<Vec<PlacedWorld>, Error> {
        let waiting = Instant::now();
        let mut lengths = vec![0u64; self.world.size() as usize];
        (self.world.process_at_rank(0)).gather_into_root(&0u64, &mut lengths[..]);
        let (waited, receiving) = (waiting.elapsed(), Instant::now());
        let mut worlds = Vec::new();
        for (rank, &length) in lengths.iter().enumerate().skip(1) {
            let mut bytes = vec![0u8; length as usize];
            let from = self.world.process_at_rank(rank as i32);
            for chunk in bytes.chunks_mut(CHUNK) {
                from.receive_into(chunk);
            }
            let theirs: Vec<PlacedWorld> = postcard::from_bytes(&bytes)
                .map_err(|e| Error::Ranks(format!("rank {rank}'s results do not decode: {e}")))?;
            worlds.extend(theirs);
        }
        eprintln!(
            "rank 0: waited {:.3} s for the other {} ranks to end, then received and decoded \
             their results ({} bytes) in {:.3} s",
            waited.as_secs_f64(),
            lengths.len() - 1,
            lengths.iter().sum::<u64>(),
            receiving.elapsed().as_secs_f64()
        );
        Ok(worlds)
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn cpu_lists_are_counted() {
        assert_eq!(super::cpus_in("0-1\n"), Some(2));
        assert_eq!(super::cpus_in("0-3,8-11"), Some(8));
        assert_eq!(super::cpus_in("0,2,4"), Some(3));
        assert_eq!(super::cpus_in("3-1"), None);
        assert_eq!(super::cpus_in("a"), None);
    }
}
