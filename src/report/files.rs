//! Writing a run's files: `curves.csv`, the figure, and `summary.json` last and atomically.

use super::folder::write_page;
use super::page::{Provenance, page};
use super::plot::reward_figure;
use super::summary::{Parameters, Report};
use super::verb_plot::{paths_figure, words_figure};
use crate::error::Error;
use crate::experiment::{RobotResult, WorldResults};
use crate::scenario::Point;
use rayon::prelude::*;
use serde::Serialize;
use std::fmt::Write as _;
use std::fs;
use std::fs::File;
use std::io::{BufWriter, Seek as _, Write as _};
use std::path::Path;
use std::path::PathBuf;
use std::sync::Mutex;

fn output_error(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Output {
        path: path.to_owned(),
        source,
    }
}

/// Robots a thread writes into `runs.jsonl` at a time.
const ROBOTS_PER_CHUNK: usize = 2048;

/// Appends `value` to `bytes` as compact JSON.
fn append_json<T: Serialize + ?Sized>(bytes: &mut Vec<u8>, value: &T) {
    serde_json::to_writer(bytes, value).expect("a run line always serializes");
}

/// `runs.jsonl`: one line per finished world, written as worlds finish, so that a run cut
/// short leaves every finished world on disk (a last line may be cut off). It keeps the
/// CRC-32 of what it holds, so that a checkpoint goes on only with the log it was taken with.
pub struct RunLog {
    path: PathBuf,
    file: Mutex<Open>,
}

/// `runs.jsonl` found to be the log a checkpoint was taken with ([`RunLog::check`]).
pub struct CheckedLog {
    path: PathBuf,
    file: File,
    /// Bytes the checkpoint covers.
    bytes: u64,
    /// Their CRC-32.
    crc: crc32fast::Hasher,
}

impl CheckedLog {
    /// The log, to go on after the bytes the checkpoint covers: what was written after them
    /// (by a run stopped after its last checkpoint) is cut off.
    pub fn resume(self) -> Result<RunLog, Error> {
        let CheckedLog {
            path,
            file,
            bytes,
            crc,
        } = self;
        file.set_len(bytes).map_err(output_error(&path))?;
        let mut file = BufWriter::new(file);
        file.seek(std::io::SeekFrom::End(0))
            .map_err(output_error(&path))?;
        Ok(RunLog {
            path,
            file: Mutex::new(Open {
                file,
                failed: None,
                crc,
            }),
        })
    }
}

/// The log being written.
struct Open {
    file: BufWriter<File>,
    /// The first write that failed.
    failed: Option<std::io::Error>,
    /// The CRC-32 of every byte of the file.
    crc: crc32fast::Hasher,
}

/// The error of a log that is not the one a checkpoint was taken with.
fn other_log(path: &Path, bytes: u64) -> Error {
    Error::Usage(format!(
        "{}: its first {bytes} bytes are not those the checkpoint was taken after: the checkpoint is from another run, or the log was changed",
        path.display()
    ))
}

/// Refuses `head`, the first bytes of the log at `path`, unless their CRC-32 is `crc`.
pub fn check_log(path: &Path, head: &[u8], crc: u32) -> Result<(), Error> {
    if crc32fast::hash(head) == crc {
        Ok(())
    } else {
        Err(other_log(path, head.len() as u64))
    }
}

impl RunLog {
    /// Creates (or empties) `runs.jsonl` in `dir`.
    pub fn create(dir: &Path) -> Result<Self, Error> {
        let path = dir.join("runs.jsonl");
        let file = File::create(&path).map_err(output_error(&path))?;
        Ok(Self {
            path,
            file: Mutex::new(Open {
                file: BufWriter::new(file),
                failed: None,
                crc: crc32fast::Hasher::new(),
            }),
        })
    }

    /// Checks `runs.jsonl` in `dir` before a run goes on after its first `bytes` bytes:
    /// refused unless it has them and their CRC-32 is `crc`. Nothing is changed yet.
    pub fn check(dir: &Path, bytes: u64, crc: u32) -> Result<CheckedLog, Error> {
        let path = dir.join("runs.jsonl");
        let file = fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(bytes == 0)
            .truncate(false)
            .open(&path)
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::NotFound => Error::Usage(format!(
                    "{}: missing, but the checkpoint was taken after {bytes} bytes of it: the run folder was changed",
                    path.display()
                )),
                _ => output_error(&path)(e),
            })?;
        let len = file.metadata().map_err(output_error(&path))?.len();
        if len < bytes {
            return Err(Error::Usage(format!(
                "{}: {len} bytes, but the checkpoint was taken after {bytes}: the run folder was changed",
                path.display()
            )));
        }
        let mut head = crc32fast::Hasher::new();
        let mut reader = std::io::Read::take(&file, bytes);
        let mut buffer = vec![0; 1 << 20];
        loop {
            let n = std::io::Read::read(&mut reader, &mut buffer).map_err(output_error(&path))?;
            if n == 0 {
                break;
            }
            head.update(&buffer[..n]);
        }
        if head.clone().finalize() != crc {
            return Err(other_log(&path, bytes));
        }
        Ok(CheckedLog {
            path,
            file,
            bytes,
            crc: head,
        })
    }

    /// Flushes the log and syncs it to disk; returns its length in bytes and its CRC-32, or
    /// the first write that failed.
    pub fn sync(&self) -> Result<(u64, u32), Error> {
        let mut guard = self
            .file
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let Open { file, failed, crc } = &mut *guard;
        // A failed write stays failed: the file no longer holds what the CRC covers.
        if let Some(e) = failed {
            let again = std::io::Error::new(e.kind(), e.to_string());
            return Err(output_error(&self.path)(again));
        }
        let length = file
            .flush()
            .and_then(|()| file.get_ref().sync_data())
            .and_then(|()| file.stream_position())
            .map_err(output_error(&self.path))?;
        Ok((length, crc.clone().finalize()))
    }

    /// Appends a finished world of point `point`, condition `condition`: each robot's words,
    /// when it acquired them (its turn and the word), waits and steps (one letter per
    /// iteration: its need, `a` for need 0, capital when the need was satisfied). The robots
    /// are written in parallel, in chunks joined in order, so the line is the same whatever
    /// the thread count. A failed write is reported by [`RunLog::finish`].
    pub fn record(&self, point: &Point, condition: usize, batch: &WorldResults) {
        #[derive(Serialize)]
        struct Robot<'a> {
            rep: u32,
            robot: u32,
            waits: u32,
            words: Vec<&'a str>,
            acquired: Vec<(u32, &'a str)>,
            steps: String,
        }
        let setup = &point.setup;
        let robot = |r: &'_ RobotResult| Robot {
            rep: r.id.rep,
            robot: r.id.index,
            waits: r.waits,
            words: r.words.iter().map(|&w| setup.dictionary.text(w)).collect(),
            acquired: (r.acquired.iter())
                .map(|&(turn, w)| (turn, setup.dictionary.text(w)))
                .collect(),
            steps: String::from_utf8(
                r.steps
                    .iter()
                    .map(|s| {
                        // A scenario has at most 26 needs.
                        let letter = b'a' + s.need();
                        if s.satisfied() {
                            letter.to_ascii_uppercase()
                        } else {
                            letter
                        }
                    })
                    .collect(),
            )
            .expect("need letters are ASCII"),
        };
        let chunks: Vec<Vec<u8>> = batch
            .robots
            .par_chunks(ROBOTS_PER_CHUNK)
            .map(|chunk| {
                let mut bytes = Vec::new();
                for (i, r) in chunk.iter().enumerate() {
                    if i > 0 {
                        bytes.push(b',');
                    }
                    append_json(&mut bytes, &robot(r));
                }
                bytes
            })
            .collect();
        // The line is `{"parameters":..,"condition":..,"robots":[..]}`, as serde_json writes
        // a struct of those fields.
        let mut bytes = b"{\"parameters\":".to_vec();
        append_json(&mut bytes, &Parameters(point.parameters.clone()));
        bytes.extend_from_slice(b",\"condition\":");
        append_json(&mut bytes, &setup.conditions[condition].name);
        bytes.extend_from_slice(b",\"robots\":[");
        for (i, chunk) in chunks.iter().enumerate() {
            if i > 0 {
                bytes.push(b',');
            }
            bytes.extend_from_slice(chunk);
        }
        bytes.extend_from_slice(b"]}\n");
        let mut guard = self
            .file
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        let Open { file, failed, crc } = &mut *guard;
        match file.write_all(&bytes).and_then(|()| file.flush()) {
            Ok(()) => crc.update(&bytes),
            Err(e) => {
                failed.get_or_insert(e);
            }
        }
    }

    /// Flushes the log; reports a write that failed.
    pub fn finish(self) -> Result<(), Error> {
        let Open {
            mut file, failed, ..
        } = (self.file.into_inner()).unwrap_or_else(|poisoned| poisoned.into_inner());
        match failed {
            Some(e) => Err(output_error(&self.path)(e)),
            None => file.flush().map_err(output_error(&self.path)),
        }
    }
}

/// Makes `dir` ready before a run: created if needed, and any `summary.json` of an earlier run
/// removed, so that the folder never claims a run that is not (yet) there.
pub fn prepare_output(dir: &Path) -> Result<(), Error> {
    let folder_error = |source| Error::OutputFolder {
        path: dir.to_owned(),
        source,
    };
    fs::create_dir_all(dir).map_err(folder_error)?;
    match fs::remove_file(dir.join("summary.json")) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(folder_error(e)),
        _ => Ok(()),
    }
}

/// Writes the results into `dir` (see [`prepare_output`]), `report.html` (showing
/// `provenance`) among them; `summary.json` comes last, written to a temporary name and
/// then renamed, so a folder with a `summary.json` holds a whole run.
pub fn write_outputs(dir: &Path, report: &Report, provenance: &Provenance) -> Result<(), Error> {
    let (summary, curves) = (&report.summary, &report.curves);
    let final_path = dir.join("summary.json");

    let mut csv = String::from("condition,iteration,reward_ma_mean,reward_ma_sd\n");
    for (name, curve) in curves.names.iter().zip(&curves.curves) {
        for (i, (mean, sd)) in curve.iter().enumerate() {
            let _ = writeln!(csv, "{name},{},{mean},{sd}", i + 1);
        }
    }
    let csv_path = dir.join("curves.csv");
    fs::write(&csv_path, csv).map_err(output_error(&csv_path))?;

    let mut table =
        String::from("condition,rep,robot,nouns,verbs,total,waits,mean_reward,convergence,words\n");
    for (name, rows) in &report.robots {
        for r in rows {
            let convergence: Vec<String> = r
                .convergence
                .iter()
                .map(|c| c.map_or("never".to_owned(), |i| i.to_string()))
                .collect();
            let _ = writeln!(
                table,
                "{name},{},{},{},{},{},{},{},{},{}",
                r.rep,
                r.robot,
                r.nouns,
                r.verbs,
                r.nouns + r.verbs,
                r.waits,
                r.mean_reward,
                convergence.join(";"),
                r.words.join(" ")
            );
        }
    }
    let table_path = dir.join("robots.csv");
    fs::write(&table_path, table).map_err(output_error(&table_path))?;

    let svg_path = dir.join("reward.svg");
    fs::write(&svg_path, reward_figure(summary, curves)).map_err(output_error(&svg_path))?;
    for c in &summary.conditions {
        let Some(verbs) = &c.verb_model else {
            continue;
        };
        let title = format!("{} / {}", summary.scenario, c.name);
        for (figure, svg) in [
            ("paths", paths_figure(&title, verbs)),
            ("words", words_figure(&title, verbs)),
        ] {
            let path = dir.join(format!("verbs_{}_{figure}.svg", c.name));
            fs::write(&path, svg).map_err(output_error(&path))?;
        }
    }

    write_page(dir, &page(summary, curves, Some(provenance)))?;

    let json = serde_json::to_string_pretty(summary).expect("a summary always serializes") + "\n";
    let tmp = dir.join(".summary.json.tmp");
    fs::write(&tmp, json).map_err(output_error(&tmp))?;
    fs::rename(&tmp, &final_path).map_err(output_error(&final_path))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::{RobotId, Step};

    #[test]
    fn a_run_line_joins_its_chunks_of_robots_in_order() {
        let setup = crate::scenario::load(Path::new("scenarios/paper_control.ron")).unwrap();
        let word = setup.objects[0].name;
        let robots = (0..2 * ROBOTS_PER_CHUNK as u32 + 3)
            .map(|index| RobotResult {
                steps: vec![Step::new(1, index % 2 == 0); 4],
                nouns: 1,
                waits: index,
                words: vec![word],
                acquired: vec![(1, word)],
                ..RobotResult::blank(RobotId { rep: 1, index })
            })
            .collect();
        let point = Point {
            parameters: Vec::new(),
            setup,
        };
        let dir = tempfile::tempdir().unwrap();
        let log = RunLog::create(dir.path()).unwrap();
        let batch = WorldResults {
            robots,
            ..WorldResults::default()
        };
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| log.record(&point, 0, &batch));
        log.finish().unwrap();
        let text = fs::read_to_string(dir.path().join("runs.jsonl")).unwrap();
        assert!(text.starts_with("{\"parameters\":{},\"condition\":\"words_only\",\"robots\":[{"));
        assert_eq!(text.lines().count(), 1);
        let line: serde_json::Value = serde_json::from_str(&text).unwrap();
        let robots = line["robots"].as_array().unwrap();
        assert_eq!(robots.len(), batch.robots.len());
        for (i, robot) in robots.iter().enumerate() {
            assert_eq!(robot["robot"], i, "robots stay in order across chunks");
            assert_eq!(robot["waits"], i);
        }
        assert_eq!(robots[ROBOTS_PER_CHUNK]["steps"], "BBBB");
        assert_eq!(robots[ROBOTS_PER_CHUNK + 1]["steps"], "bbbb");
        assert_eq!(robots[0]["words"][0], "cup");
    }
}
