//! Writing a run's files: `curves.csv`, the figure, and `summary.json` last and atomically.

use super::plot::reward_figure;
use super::summary::Report;
use crate::error::Error;
use std::fmt::Write as _;
use std::fs;
use std::path::Path;

fn output_error(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Output {
        path: path.to_owned(),
        source,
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

/// Writes the results into `dir` (see [`prepare_output`]); `summary.json` comes last, written
/// to a temporary name and then renamed, so a folder with a `summary.json` holds a whole run.
pub fn write_outputs(dir: &Path, report: &Report) -> Result<(), Error> {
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

    let json = serde_json::to_string_pretty(summary).expect("a summary always serializes") + "\n";
    let tmp = dir.join(".summary.json.tmp");
    fs::write(&tmp, json).map_err(output_error(&tmp))?;
    fs::rename(&tmp, &final_path).map_err(output_error(&final_path))
}
