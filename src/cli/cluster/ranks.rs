//! The ranks of an MPI run and what passes between them. At the start: the ranks on each
//! node (a communicator split), then whether every rank can start (an all-reduce of one byte,
//! rank 0's byte broadcast, a barrier), then one communicator for each repetition cut among
//! ranks whose robots meet across them (see [`Talk`]). At the end, each rank's worlds to rank
//! 0: their postcard encoding, one gathered length (with the work done before a resume) per
//! rank, then the bytes point to point in messages of at most [`CHUNK`] bytes, since MPI
//! counts are 32-bit. Rank 0 says on stderr how long it waited for the others and how long
//! their results took to arrive.

use crate::cli::play;
use crate::cli::run::{self, Job, Peers};
use crate::error::Error;
use crate::experiment::{self, Part, PlacedWorld, Shard, ShardError};
use crate::scenario::Setup;
use crate::world::{Crossing, Link};
use mpi::collective::SystemOperation;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Universe;
use mpi::topology::{Color, SimpleCommunicator};
use mpi::traits::*;
use mpi::{Count, Threading};
use std::cell::Cell;
use std::collections::BTreeMap;
use std::ops::Range;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Most bytes in one message.
const CHUNK: usize = 1 << 30;

/// This process as one rank of an MPI run.
pub struct Cluster {
    universe: Universe,
    rank: i32,
    size: i32,
    /// Worker threads for this rank's share where `--threads` does not say.
    threads: usize,
    /// Whether the ranks have agreed on starting the run (see [`Cluster::agree`]).
    agreed: Cell<bool>,
    /// Whether MPI lets every thread call it (`MPI_THREAD_MULTIPLE`), as worlds that talk
    /// across ranks need: a rank's worlds run on several threads.
    any_thread: bool,
}

impl Cluster {
    /// MPI, started where a launcher started this process as a rank; `None` otherwise. Every
    /// rank finds the ranks on its node here, before anything can fail on some ranks only.
    pub fn start() -> Result<Option<Self>, Error> {
        let Some(launched) = super::launched() else {
            return Ok(None);
        };
        let Some((universe, threading)) = mpi::initialize_with_threading(Threading::Multiple)
        else {
            return Ok(None);
        };
        let world = universe.world();
        let (rank, size) = (world.rank(), world.size());
        if launched > 1 && size == 1 {
            return Err(Error::Usage(format!(
                "the launcher started {launched} ranks, but MPI sees this one alone: is motorlex \
                 built against the launcher's MPI (for srun, which --mpi plugin)?"
            )));
        }
        let on_node = world.split_shared(0).size().max(1) as usize;
        Ok(Some(Self {
            universe,
            rank,
            size,
            threads: threads_per_rank(on_node),
            agreed: Cell::new(false),
            any_thread: threading == Threading::Multiple,
        }))
    }

    /// Whether the ranks have agreed on starting the run, either way.
    pub fn agreed(&self) -> bool {
        self.agreed.get()
    }

    /// Every rank's word on whether the run can start, `refusal` being this rank's reason
    /// not to: the run starts only where no rank refuses. Rank 0 says its reason; another
    /// rank says its own ("rank R: ...") where rank 0 had none, so that a reason that every
    /// rank shares is said once. Each rank calls this once: every rank says what it has to
    /// say before any rank leaves, since mpirun ends every rank once one exits with an error.
    pub fn agree(&self, refusal: Option<&Error>) -> Result<(), Error> {
        self.agreed.set(true);
        let world = self.universe.world();
        if let (Some(e), 0) = (refusal, self.rank) {
            eprintln!("{e}");
        }
        let mine = refusal.map_or(0, |e| e.exit_code().max(1));
        let mut worst = 0u8;
        world.all_reduce_into(&mine, &mut worst, SystemOperation::max());
        let mut root = mine;
        world.process_at_rank(0).broadcast_into(&mut root);
        if let (Some(e), true, 0) = (refusal, self.rank != 0, root) {
            eprintln!("rank {}: {e}", self.rank);
        }
        world.barrier();
        match worst {
            0 => Ok(()),
            code => Err(Error::Quiet(code)),
        }
    }

    /// Runs this rank's share of `job`; rank 0 writes the outputs into the folder it claims
    /// (refused if it holds an earlier run, unless `force`). A rank that fails once the run
    /// has begun says so, naming itself, and aborts every rank with its exit code.
    pub fn execute(&self, mut job: Job, force: bool) -> Result<(), Error> {
        let refusal = self.share(&mut job).err().or_else(|| match self.rank {
            0 => run::claim_folder(&job.dir, force).err(),
            _ => None,
        });
        self.agree(refusal.as_ref())?;
        let links = self.links(&run::setups(&job.points));
        self.play(job, &links)
    }

    /// Goes on with this rank's share of the MPI run in `dir` from its last complete
    /// checkpoint (rank 0's in `dir/checkpoint`, rank R's in `dir/ranks/R/checkpoint`);
    /// refused unless the run was one of as many ranks.
    pub fn resume(&self, dir: PathBuf, threads: Option<usize>) -> Result<(), Error> {
        let rank = self.rank as u32;
        let job = play::resumed(dir, threads, rank).and_then(|(mut job, resuming)| {
            job.threads = job.threads.or(Some(self.threads));
            let spec = job.spec.as_ref().expect("a resumed job has its run's spec");
            let count = spec.shard.count();
            let own = spec.shard.index() == rank + 1;
            let (dir, size) = (job.dir.display(), self.size);
            let refusal = match (spec.ranks, count == size as u32, own) {
                (false, ..) if size == 1 => None,
                (false, ..) => Some(format!(
                    "{dir}: not a run of MPI ranks; resume it without mpirun: motorlex resume {dir}"
                )),
                (true, false, _) => Some(format!(
                    "{dir}: a run of {count} MPI ranks, resumed on {size}; resume it with: \
                     mpirun -np {count} motorlex resume {dir}"
                )),
                (true, true, false) => Some(format!(
                    "{dir}: rank {rank}'s checkpoints are shard {} of the run, not {}/{count}",
                    spec.shard,
                    rank + 1
                )),
                (true, true, true) => None,
            };
            match refusal {
                Some(why) => Err(Error::Usage(why)),
                None => Ok((job, resuming)),
            }
        });
        self.agree(job.as_ref().err())?;
        let (job, resuming) = job?;
        if rank == 0 {
            eprintln!("{resuming}");
        }
        let links = self.links(&run::setups(&job.points));
        self.play(job, &links)
    }

    /// Plays this rank's share of `job` once the ranks have agreed to start, its worlds that
    /// hold part of a repetition linked by `links`.
    fn play(&self, job: Job, links: &Links) -> Result<(), Error> {
        let world = self.universe.world();
        let linked = |part: &Part| {
            let (talk, held) = links.get(&key(part))?;
            let crossing: Arc<dyn Crossing> = talk.clone();
            let held = held.clone();
            Some(Link { crossing, held })
        };
        let done = match (self.size, self.rank) {
            (1, _) => run::execute(job, None, &linked),
            (_, 0) => run::execute(job, Some(&Gather { world: &world }), &linked),
            (_, rank) => serve(&world, rank as u32, job, &linked),
        };
        if let Err(e) = done {
            eprintln!("rank {}: {e}", self.rank);
            world.abort(i32::from(e.exit_code()));
        }
        if let (0, false) = (self.rank, links.is_empty()) {
            let talks = links.values().map(|(talk, _)| talk);
            let (calls, bytes, nanos) = talks.fold((0, 0, 0), |(c, b, n), talk| {
                let (calls, bytes, nanos) = talk.spent();
                (c + calls, b + bytes, n + nanos)
            });
            eprintln!(
                "rank 0: {calls} collective calls with the ranks that share its repetitions, \
                 {bytes} bytes of robots sent, {:.3} s in them (waiting for the others included)",
                nanos as f64 * 1e-9
            );
        }
        Ok(())
    }

    /// This rank's share of a run of `setups`, where the run can be shared among the ranks
    /// (the whole run otherwise: [`Cluster::execute`] refuses it).
    pub fn share_of(&self, setups: &[Arc<Setup>]) -> Shard {
        (self.shard())
            .and_then(|s| s.fitting(setups))
            .unwrap_or(Shard::WHOLE)
    }

    /// This rank's shard of the run.
    fn shard(&self) -> Result<Shard, ShardError> {
        Shard::new(self.rank as u32 + 1, self.size as u32).map(Shard::talking)
    }

    /// The parts of a run of `setups` that talk across ranks, by repetition, in the run's
    /// order: for each, the ranks that hold its parts and their caregivers, in rank order.
    fn talking_parts(&self, setups: &[Arc<Setup>]) -> BTreeMap<Key, Vec<(i32, Range<u32>)>> {
        let mut talking: BTreeMap<Key, Vec<(i32, Range<u32>)>> = BTreeMap::new();
        for rank in 0..self.size {
            let Ok(shard) = Shard::new(rank as u32 + 1, self.size as u32) else {
                continue;
            };
            for part in shard.talking().parts(setups) {
                if let (true, Some(carers)) = (part.talks(&setups[part.point]), &part.caregivers) {
                    talking
                        .entry(key(&part))
                        .or_default()
                        .push((rank, carers.clone()));
                }
            }
        }
        talking
    }

    /// One communicator for each repetition of a run of `setups` cut among ranks whose robots
    /// meet across them, made by every rank in the same order (a split of the world's ranks
    /// each): the links of this rank's worlds that hold a part of one.
    fn links(&self, setups: &[Arc<Setup>]) -> Links {
        let world = self.universe.world();
        let mut links = Links::new();
        for (key, holders) in self.talking_parts(setups) {
            let mine = holders.iter().any(|&(rank, _)| rank == self.rank);
            let color = if mine {
                Color::with_value(0)
            } else {
                Color::undefined()
            };
            if let Some(comm) = world.split_by_color(color) {
                let held = holders.into_iter().map(|(_, carers)| carers).collect();
                links.insert(key, (Arc::new(Talk::new(comm)), held));
            }
        }
        links
    }

    /// Gives `job` this rank's share of the run and its threads; refused where the run
    /// cannot be shared among the ranks.
    fn share(&self, job: &mut Job) -> Result<(), Error> {
        job.threads = job.threads.or(Some(self.threads));
        if self.size == 1 {
            return Ok(());
        }
        if !job.shard.is_whole() {
            return Err(Error::Usage(
                "--shard: an MPI run shares its repetitions among its ranks; leave out --shard"
                    .into(),
            ));
        }
        let setups = run::setups(&job.points);
        job.shard = (self.shard())
            .and_then(|s| s.fitting(&setups))
            .map_err(|e| match e {
                ShardError::TooMany {
                    count, caregivers, ..
                } => Error::Usage(format!(
                    "{count} MPI ranks share a run's repetitions, or where it has fewer, its \
                     caregivers, and this run has {caregivers} caregiver{} in all its \
                     repetitions: start at most {caregivers} rank{}",
                    plural(caregivers),
                    plural(caregivers)
                )),
                ShardError::Uncut {
                    count, units, why, ..
                } => Error::Usage(format!(
                    "{count} MPI ranks share a run's repetitions, and this run has {units} \
                     (points x conditions x reps), which cannot be cut at caregivers: {why}; \
                     start at most {units} rank{}",
                    plural(units)
                )),
                e => Error::Usage(e.to_string()),
            })?;
        let talking = self.talking_parts(&setups);
        if !talking.is_empty() && !self.any_thread {
            return Err(Error::Usage(
                "this run's repetitions are cut among the ranks, and their robots meet across \
                 them, which needs an MPI that lets every thread call it (MPI_THREAD_MULTIPLE): \
                 this one does not"
                    .into(),
            ));
        }
        if let Some(spec) = &mut job.spec {
            (spec.shard, spec.ranks) = (job.shard, true);
        }
        Ok(())
    }
}

/// "s" unless `n` is 1.
fn plural(n: u64) -> &'static str {
    if n == 1 { "" } else { "s" }
}

/// Worker threads for a rank, one of `on_node` on its node: the cores it may run on (those
/// the launcher bound it to, if it did), but no more than its share of the node's.
fn threads_per_rank(on_node: usize) -> usize {
    let mine = std::thread::available_parallelism().map_or(1, |n| n.get());
    let online = std::fs::read_to_string("/sys/devices/system/cpu/online")
        .ok()
        .and_then(|list| cpus_in(&list));
    mine.min(online.unwrap_or(mine) / on_node).max(1)
}

/// How many CPUs a Linux CPU list names ("0-3,8-11" names 8), if it reads.
fn cpus_in(list: &str) -> Option<usize> {
    list.trim().split(',').try_fold(0, |n, part| {
        let (first, last) = part.split_once('-').unwrap_or((part, part));
        let (first, last): (usize, usize) = (first.parse().ok()?, last.parse().ok()?);
        Some(n + last.checked_sub(first)? + 1)
    })
}

/// Rank `rank` (not 0): runs its share, checkpointing into its own folder where the run
/// checkpoints, and sends rank 0 its worlds, with the robot-iterations it had made before the
/// checkpoint it resumed from.
fn serve(
    world: &SimpleCommunicator,
    rank: u32,
    job: Job,
    links: experiment::Links,
) -> Result<(), Error> {
    let setups = run::setups(&job.points);
    let share = play::Share {
        spec: job.spec.as_ref(),
        from: job.from.as_ref().map(|f| &f.state),
        checkpoints: run::checkpoints_of(&job.dir, rank),
        // Rank 0 alone writes runs.jsonl.
        log: &|| Ok((0, 0)),
    };
    let shard = (job.shard, links);
    let results = play::play(&setups, shard, job.threads, share, &|_| (), &|_| ())?;
    let done = job.from.as_ref().map_or(0, |f| run::done_in(&f.state).0);
    let worlds = experiment::worlds_of(job.shard, &setups, results);
    let bytes = postcard::to_allocvec(&worlds).expect("results always serialize");
    let root = world.process_at_rank(0);
    root.gather_into(&[bytes.len() as u64, done][..]);
    for chunk in bytes.chunks(CHUNK) {
        root.send(chunk);
    }
    Ok(())
}

/// A repetition by point, condition and repetition.
type Key = (usize, usize, u32);

/// The key of the repetition `part` plays (of its first one).
fn key(part: &Part) -> Key {
    (part.point, part.condition, part.reps.start)
}

/// The links of a rank's worlds that hold part of a repetition, by repetition: the ranks
/// that share it and the caregivers each holds.
type Links = BTreeMap<Key, (Arc<Talk>, Vec<Range<u32>>)>;

/// The ranks that hold parts of one repetition, as its worlds' [`Crossing`]: collectives on
/// their own communicator, member m being its rank m (the ranks in world order, as their
/// caregivers are). Per step, every world of the repetition makes one all-reduce of 8 bytes
/// (the robot-iterations made); where objects are contested on the shared table, one of 8
/// bytes per object (the strongest claims); and where robots are re-dealt, at those steps, an
/// all-to-all of 8 bytes per member (the lengths), then one of the robots that move (their
/// postcard encoding, in rounds of at most [`CHUNK`] bytes in all).
struct Talk {
    comm: SimpleCommunicator,
    /// Calls made.
    calls: AtomicU64,
    /// Bytes of robots sent.
    sent: AtomicU64,
    /// Nanoseconds spent in the calls.
    nanos: AtomicU64,
}

impl Talk {
    fn new(comm: SimpleCommunicator) -> Self {
        Self {
            comm,
            calls: AtomicU64::new(0),
            sent: AtomicU64::new(0),
            nanos: AtomicU64::new(0),
        }
    }

    /// Calls made, bytes of robots sent, and nanoseconds in the calls, so far.
    fn spent(&self) -> (u64, u64, u64) {
        let get = |n: &AtomicU64| n.load(Ordering::Relaxed);
        (get(&self.calls), get(&self.sent), get(&self.nanos))
    }

    /// Runs `call`, counting it and its time.
    fn timed<T>(&self, call: impl FnOnce() -> T) -> T {
        let started = Instant::now();
        let out = call();
        self.calls.fetch_add(1, Ordering::Relaxed);
        let nanos = started.elapsed().as_nanos() as u64;
        self.nanos.fetch_add(nanos, Ordering::Relaxed);
        out
    }
}

// SAFETY: MPI was started with MPI_THREAD_MULTIPLE (`Cluster::share` refuses worlds that talk
// otherwise), under which any thread may call MPI on a communicator. Each repetition's
// communicator is used by the one world that holds its part on this rank, one step at a
// time, so no two calls on it overlap.
unsafe impl Send for Talk {}
// SAFETY: as for `Send`: calls through a shared reference come from one thread at a time.
unsafe impl Sync for Talk {}

impl Crossing for Talk {
    fn member(&self) -> usize {
        self.comm.rank() as usize
    }

    fn min(&self, values: &mut [u64]) {
        let mine = values.to_vec();
        self.timed(|| (self.comm).all_reduce_into(&mine[..], values, SystemOperation::min()));
    }

    fn sum(&self, value: u64) -> u64 {
        let mut all = 0u64;
        self.timed(|| (self.comm).all_reduce_into(&value, &mut all, SystemOperation::sum()));
        all
    }

    fn exchange(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let bytes: usize = outgoing.iter().map(Vec::len).sum();
        self.sent.fetch_add(bytes as u64, Ordering::Relaxed);
        self.timed(|| self.all_to_all(outgoing))
    }
}

impl Talk {
    /// Sends `outgoing[m]` to member m, and returns what each member sent.
    fn all_to_all(&self, outgoing: Vec<Vec<u8>>) -> Vec<Vec<u8>> {
        let members = outgoing.len();
        let lengths: Vec<u64> = outgoing.iter().map(|m| m.len() as u64).collect();
        let mut incoming = vec![0u64; members];
        (self.comm).all_to_all_into(&lengths[..], &mut incoming[..]);
        // In rounds of at most CHUNK bytes sent or received in all, since MPI counts and
        // displacements are 32-bit.
        let piece = (CHUNK / members.max(1)) as u64;
        let most = lengths.iter().chain(&incoming).max().copied().unwrap_or(0);
        let mut rounds = 0u64;
        (self.comm).all_reduce_into(&most.div_ceil(piece), &mut rounds, SystemOperation::max());
        let mut received: Vec<Vec<u8>> = (incoming.iter())
            .map(|&n| Vec::with_capacity(n as usize))
            .collect();
        let cut = |round: u64, length: u64| {
            let start = (round * piece).min(length) as usize;
            start..((round + 1) * piece).min(length) as usize
        };
        for round in 0..rounds {
            let sent: Vec<&[u8]> = (outgoing.iter())
                .map(|m| &m[cut(round, m.len() as u64)])
                .collect();
            let send_counts: Vec<Count> = sent.iter().map(|m| m.len() as Count).collect();
            let recv_counts: Vec<Count> = (incoming.iter())
                .map(|&n| cut(round, n).len() as Count)
                .collect();
            let starts = |counts: &[Count]| -> Vec<Count> {
                (counts.iter())
                    .scan(0, |at, &n| Some(std::mem::replace(at, *at + n)))
                    .collect()
            };
            let (send_displs, recv_displs) = (starts(&send_counts), starts(&recv_counts));
            let bytes: Vec<u8> = sent.concat();
            let total = recv_counts.iter().map(|&n| n as usize).sum();
            let mut into = vec![0u8; total];
            let from = Partition::new(&bytes[..], &send_counts[..], &send_displs[..]);
            let mut to = PartitionMut::new(&mut into[..], &recv_counts[..], &recv_displs[..]);
            self.comm.all_to_all_varcount_into(&from, &mut to);
            for (m, (&at, &n)) in recv_displs.iter().zip(&recv_counts).enumerate() {
                received[m].extend_from_slice(&into[at as usize..(at + n) as usize]);
            }
        }
        received
    }
}

/// Rank 0's view of the others.
struct Gather<'a> {
    world: &'a SimpleCommunicator,
}

impl Peers for Gather<'_> {
    fn gather(&self) -> Result<(Vec<PlacedWorld>, u64), Error> {
        let waiting = Instant::now();
        // Each rank's length of results and work done before its resume.
        let mut sent = vec![0u64; 2 * self.world.size() as usize];
        (self.world.process_at_rank(0)).gather_into_root(&[0u64, 0][..], &mut sent[..]);
        let (waited, receiving) = (waiting.elapsed(), Instant::now());
        let lengths: Vec<u64> = sent.iter().step_by(2).copied().collect();
        let done: u64 = sent.iter().skip(1).step_by(2).sum();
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
        Ok((worlds, done))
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
