//! `mpirun -np K motorlex run SCENARIO`: the run shared among K MPI ranks. Rank r plays
//! shard r + 1 of K (its share of the repetitions and sweep points, or of the caregivers of
//! a repetition, talking to the ranks that share it), and rank 0 gathers every rank's worlds
//! and writes the outputs, byte-identical to one process. A build without the `mpi` feature
//! has no [`Cluster`], and refuses to be started as several ranks.

#[cfg(feature = "mpi")]
mod ranks;

#[cfg(feature = "mpi")]
pub(super) use ranks::Cluster;

#[cfg(not(feature = "mpi"))]
pub(super) use without::Cluster;

/// The environment variables by which MPI launchers (OpenMPI's mpirun, Slurm's srun with
/// PMI or PMIx) tell a process how many ranks were started.
const LAUNCHED: [&str; 3] = ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"];

/// How many ranks the launcher says it started, if this process was launched as one.
fn launched() -> Option<u32> {
    LAUNCHED
        .iter()
        .find_map(|var| std::env::var(var).ok()?.parse().ok())
}

#[cfg(not(feature = "mpi"))]
mod without {
    use crate::cli::run::Job;
    use crate::error::Error;

    /// No MPI in this build: never a value.
    pub enum Cluster {}

    impl Cluster {
        /// None, or a refusal where a launcher started this process as one of several ranks.
        pub fn start() -> Result<Option<Self>, Error> {
            match super::launched() {
                Some(ranks) if ranks > 1 => Err(Error::Usage(format!(
                    "started as one of {ranks} MPI ranks, but this motorlex was built without \
                     MPI: build it with `cargo build --release --features mpi`"
                ))),
                _ => Ok(None),
            }
        }

        /// Whether the ranks have agreed on starting the run.
        pub fn agreed(&self) -> bool {
            match *self {}
        }

        /// Every rank's word on whether the run can start.
        pub fn agree(&self, _: Option<&Error>) -> Result<(), Error> {
            match *self {}
        }

        /// Runs `job` across the ranks.
        pub fn execute(&self, _: Job, _: bool) -> Result<(), Error> {
            match *self {}
        }

        /// This rank's share of a run.
        pub fn share_of(
            &self,
            _: &[std::sync::Arc<crate::scenario::Setup>],
        ) -> crate::experiment::Shard {
            match *self {}
        }

        /// Goes on with the MPI run in a folder across the ranks.
        pub fn resume(&self, _: std::path::PathBuf, _: Option<usize>) -> Result<(), Error> {
            match *self {}
        }
    }
}
