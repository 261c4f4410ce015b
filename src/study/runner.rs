//! Running a study: parts of consecutive runs fan out over the rayon pool, each part is written
//! atomically as soon as it is complete, and the verdict is computed from the part files in
//! run order. The same code serves a whole study, one shard of it (`--shard K/N`: the parts
//! p with p mod N = K) and the merge of the shards, so a merged study equals a single-process
//! one part for part.
//!
//! Resuming skips every part already on disk; a part in progress when the process was killed
//! left at most a temporary file, which is removed. An interrupt (the caller's stop flag)
//! stops new parts from starting and lets the running ones finish.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::output::names;
use crate::output::parquet::write_table_atomic;
use crate::output::timeseries::{self, meta};
use crate::output::write_text_atomic;

use super::evaluate::{RunRow, evaluate, run_scenario, weather_of};
use super::parts::{self, RUNS_DIR, part_count, part_path, part_runs, read_part};
use super::resolve::{RunCount, Study};
use super::verdict::{ImoChecks, Tally, VERDICT_FILE, imo_checks_all, verdict};

/// Errors of running or merging a study.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The output folder holds another study's results, or results a plain run would overwrite.
    #[error("output folder `{path}`: {message}")]
    Output {
        /// The folder.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A file could not be written or read.
    #[error("{0}")]
    Io(String),
}

fn io_error(what: &str, path: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Io(format!("{what} `{}`: {e}", path.display()))
}

/// Which part of a study this process runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0-based.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole study.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Whether part `p` is this shard's.
    pub(crate) fn owns(&self, part: u64) -> bool {
        part % self.count == self.index
    }
}

/// `manifest.json`: what the output folder holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Study name.
    pub(crate) study: String,
    /// The study file (absolute), or `embedded:<name>`.
    pub study_file: String,
    /// Input digest.
    pub(crate) input_digest: String,
    /// Seed.
    pub(crate) seed: u64,
    /// weatherly version.
    pub(crate) weatherly_version: String,
    /// Run-table layout version.
    pub(crate) schema_version: String,
    /// Largest number of runs.
    pub(crate) max_runs: u64,
    /// Runs per part.
    pub(crate) runs_per_part: u64,
    /// Number of parts at most.
    pub(crate) parts: u64,
}

/// Options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output folder.
    pub out: PathBuf,
    /// Skip parts already written.
    pub resume: bool,
    /// Shard.
    pub shard: Shard,
    /// Draw a progress line on stderr (only when it is a terminal).
    pub progress: bool,
    /// How the study file is named in the manifest.
    pub study_file: String,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RunSummary {
    /// Parts written now.
    pub parts_written: u64,
    /// Parts found complete on disk.
    pub parts_skipped: u64,
    /// Stopped by an interrupt before finishing.
    pub interrupted: bool,
    /// Runs in the verdict (0 when no verdict was written).
    pub verdict_runs: u64,
}

/// Writes a text file of the output folder atomically, creating the folder if need be.
fn write_atomic(path: &Path, text: &str) -> Result<(), RunError> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(|e| io_error("creating", dir, e))?;
    write_text_atomic(path, text).map_err(|e| io_error("writing", path, e))
}

fn manifest_of(study: &Study, study_file: &str) -> Manifest {
    let max_runs = study.sampling.runs.max();
    Manifest {
        study: study.name.clone(),
        study_file: study_file.to_string(),
        input_digest: study.input_digest.clone(),
        seed: study.seed,
        weatherly_version: env!("CARGO_PKG_VERSION").to_string(),
        schema_version: parts::SCHEMA_VERSION.to_string(),
        max_runs,
        runs_per_part: study.sampling.runs_per_part,
        parts: part_count(study, max_runs),
    }
}

/// Reads `manifest.json` of `out`, if there is one.
pub fn read_manifest(out: &Path) -> Result<Option<Manifest>, RunError> {
    let path = out.join("manifest.json");
    match std::fs::read_to_string(&path) {
        Ok(text) => serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| io_error("reading", &path, e)),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(io_error("reading", &path, e)),
    }
}

/// Checks that `out` may take this study's results, and writes its manifest.
fn prepare_output(study: &Study, opts: &RunOptions) -> Result<(), RunError> {
    let manifest = manifest_of(study, &opts.study_file);
    if let Some(old) = read_manifest(&opts.out)? {
        // A different binary may compute different numbers (and embeds the shipped tables):
        // parts of two versions must not be mixed.
        if old.input_digest != manifest.input_digest
            || old.runs_per_part != manifest.runs_per_part
            || old.schema_version != manifest.schema_version
            || old.weatherly_version != manifest.weatherly_version
        {
            return Err(RunError::Output {
                path: opts.out.clone(),
                message: format!(
                    "it holds results of different inputs or another weatherly version (study `{}`, digest {}, version {}; this study `{}`, digest {}, version {}): choose another --out or delete it",
                    old.study,
                    old.input_digest,
                    old.weatherly_version,
                    study.name,
                    study.input_digest,
                    manifest.weatherly_version
                ),
            });
        }
    }
    if !opts.resume {
        let existing = (0..manifest.parts)
            .filter(|p| opts.shard.owns(*p) && part_path(&opts.out, *p).exists())
            .count();
        if existing > 0 {
            return Err(RunError::Output {
                path: opts.out.clone(),
                message: format!(
                    "{existing} parts of this study are already written: pass --resume to continue, or choose another --out"
                ),
            });
        }
    }
    let text = serde_json::to_string_pretty(&manifest).map_err(|e| RunError::Io(e.to_string()))?;
    write_atomic(&opts.out.join("manifest.json"), &text)?;
    write_atomic(&opts.out.join("study.toml"), &study.text)
}

/// Removes temporary files a killed process left for the parts of this shard.
fn remove_stale_temporaries(out: &Path, shard: Shard) {
    let Ok(entries) = std::fs::read_dir(out.join(RUNS_DIR)) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        let part = name
            .strip_prefix("part-")
            .and_then(|r| r.split_once(".parquet.tmp-"))
            .and_then(|(n, _)| n.parse::<u64>().ok());
        if let Some(p) = part
            && shard.owns(p)
        {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// A progress line on stderr: runs done, rate and time left.
struct Progress {
    done: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Progress {
    fn start(total: u64, enabled: bool) -> Progress {
        let done = Arc::new(AtomicU64::new(0));
        let stop = Arc::new(AtomicBool::new(false));
        let thread = (enabled && std::io::stderr().is_terminal() && total > 0).then(|| {
            let (done, stop) = (done.clone(), stop.clone());
            std::thread::spawn(move || {
                let start = Instant::now();
                while !stop.load(Ordering::Relaxed) {
                    std::thread::sleep(Duration::from_millis(500));
                    let n = done.load(Ordering::Relaxed);
                    let t = start.elapsed().as_secs_f64();
                    let rate = n as f64 / t.max(1e-9);
                    let eta = if rate > 0.0 {
                        format!("{:.0} s", (total.saturating_sub(n)) as f64 / rate)
                    } else {
                        "–".to_string()
                    };
                    eprint!("\r  {n}/{total} run-variants  {rate:.1}/s  ETA {eta}     ");
                }
                eprintln!();
            })
        });
        Progress { done, stop, thread }
    }

    fn finish(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Computes and writes part `part`.
fn run_part(
    study: &Study,
    out: &Path,
    part: u64,
    total_runs: u64,
    done: &AtomicU64,
) -> Result<(), RunError> {
    let runs = part_runs(study, part, total_runs);
    let tasks: Vec<(u64, usize)> = runs
        .flat_map(|r| (0..study.variants.len()).map(move |v| (r, v)))
        .collect();
    let rows: Vec<Vec<RunRow>> = tasks
        .par_iter()
        .map(|&(r, v)| {
            let rows = evaluate(study, r, v);
            done.fetch_add(1, Ordering::Relaxed);
            rows
        })
        .collect();
    let rows: Vec<RunRow> = rows.into_iter().flatten().collect();
    parts::write_part(study, out, part, &rows).map_err(|e| RunError::Io(e.to_string()))
}

/// Computes the parts in `todo` (in parallel) unless stopped; returns how many were written.
fn run_parts(
    study: &Study,
    out: &Path,
    todo: &[u64],
    total_runs: u64,
    stop: &AtomicBool,
    done: &AtomicU64,
) -> Result<u64, RunError> {
    let written = AtomicU64::new(0);
    let first_error: Mutex<Option<RunError>> = Mutex::new(None);
    todo.par_iter().for_each(|&p| {
        if stop.load(Ordering::Relaxed) || first_error.lock().map(|e| e.is_some()).unwrap_or(true) {
            return;
        }
        match run_part(study, out, p, total_runs, done) {
            Ok(()) => {
                written.fetch_add(1, Ordering::Relaxed);
            }
            Err(e) => {
                if let Ok(mut slot) = first_error.lock() {
                    slot.get_or_insert(e);
                }
            }
        }
    });
    match first_error.into_inner().ok().flatten() {
        Some(e) => Err(e),
        None => Ok(written.into_inner()),
    }
}

/// Runs `study` (or this shard of it) into `opts.out`. Without shards the verdict and the
/// requested time series are written at the end; a shard leaves that to [`merge`].
pub fn run(study: &Study, opts: &RunOptions, stop: &AtomicBool) -> Result<RunSummary, RunError> {
    prepare_output(study, opts)?;
    remove_stale_temporaries(&opts.out, opts.shard);
    let max_runs = study.sampling.runs.max();
    let n_parts = part_count(study, max_runs);
    let owned: Vec<u64> = (0..n_parts).filter(|p| opts.shard.owns(*p)).collect();
    let existing = |p: &u64| part_path(&opts.out, *p).exists();
    let mut summary = RunSummary {
        parts_skipped: owned.iter().filter(|p| existing(p)).count() as u64,
        ..RunSummary::default()
    };
    let variants = study.variants.len() as u64;
    let runs_to_do: u64 = owned
        .iter()
        .filter(|p| !existing(p))
        .map(|p| part_runs(study, *p, max_runs).count() as u64 * variants)
        .sum();
    let progress = Progress::start(runs_to_do, opts.progress);
    // The IMO checks of the verdict run beside the simulations rather than after them.
    let (imo, result) = rayon::join(
        || (opts.shard == Shard::WHOLE).then(|| imo_checks_all(study)),
        || run_all_parts(study, opts, stop, &owned, n_parts, &mut summary, &progress),
    );
    progress.finish();
    result?;
    if stop.load(Ordering::Relaxed) {
        summary.interrupted = true;
        return Ok(summary);
    }
    if let Some(imo) = imo {
        summary.verdict_runs = finish(study, &opts.out, Some(imo))?;
    }
    Ok(summary)
}

fn run_all_parts(
    study: &Study,
    opts: &RunOptions,
    stop: &AtomicBool,
    owned: &[u64],
    n_parts: u64,
    summary: &mut RunSummary,
    progress: &Progress,
) -> Result<(), RunError> {
    let max_runs = study.sampling.runs.max();
    let existing = |p: &u64| part_path(&opts.out, *p).exists();
    let adaptive = matches!(study.sampling.runs, RunCount::Adaptive { .. });
    if adaptive && opts.shard == Shard::WHOLE {
        // In waves of parts, so that the stopping rule is checked as the prefix grows; the
        // rule itself only looks at complete prefixes, so the wave size does not matter.
        let wave = (2 * rayon::current_num_threads()).max(1) as u64;
        let mut start = 0;
        let mut outcome = Ok(());
        while start < n_parts && !stop.load(Ordering::Relaxed) {
            let end = (start + wave).min(n_parts);
            let todo: Vec<u64> = (start..end).filter(|p| !existing(p)).collect();
            match run_parts(study, &opts.out, &todo, max_runs, stop, &progress.done) {
                Ok(n) => summary.parts_written += n,
                Err(e) => {
                    outcome = Err(e);
                    break;
                }
            }
            match stopping_point(study, &opts.out, end)? {
                Some(_) => break,
                None => start = end,
            }
        }
        outcome
    } else {
        let todo: Vec<u64> = owned.iter().copied().filter(|p| !existing(p)).collect();
        run_parts(study, &opts.out, &todo, max_runs, stop, &progress.done)
            .map(|n| summary.parts_written += n)
    }
}

/// With adaptive stopping: the number of parts after which the rule is met, looking only at
/// the complete prefix of parts 0..`available` (None: not met yet, or a part is missing).
fn stopping_point(study: &Study, out: &Path, available: u64) -> Result<Option<u64>, RunError> {
    let RunCount::Adaptive {
        min, half_width, ..
    } = study.sampling.runs
    else {
        return Ok(None);
    };
    let mut tally = Tally::new(study);
    for p in 0..available {
        let path = part_path(out, p);
        if !path.exists() {
            return Ok(None);
        }
        add_part(&mut tally, &path)?;
        tally.finish();
        let runs = part_runs(study, p, study.sampling.runs.max()).end;
        if runs >= min
            && tally.max_half_width(study.sampling.interval, study.sampling.confidence)
                <= half_width
        {
            return Ok(Some(p + 1));
        }
    }
    Ok(None)
}

fn add_part(tally: &mut Tally, path: &Path) -> Result<(), RunError> {
    let mut bad = None;
    read_part(path, |row| {
        if bad.is_none()
            && let Err(e) = tally.add(&row)
        {
            bad = Some(e);
        }
    })
    .map_err(|e| RunError::Io(e.to_string()))?;
    match bad {
        Some(e) => Err(io_error("reading", path, e)),
        None => Ok(()),
    }
}

/// Computes the verdict from the parts in `out` (all of them must exist), writes
/// `verdict.json` and the requested time series; returns the runs counted. Its Markdown
/// rendering, `verdict.md`, belongs to the report layer (`report::verdict_md`), which the
/// command line calls after this.
pub(crate) fn finish(
    study: &Study,
    out: &Path,
    imo: Option<Vec<ImoChecks>>,
) -> Result<u64, RunError> {
    let max_runs = study.sampling.runs.max();
    let mut n_parts = part_count(study, max_runs);
    if matches!(study.sampling.runs, RunCount::Adaptive { .. })
        && let Some(stop) = stopping_point(study, out, n_parts)?
    {
        // Parts beyond the stopping point (computed in the last wave, or by shards that
        // ran to the maximum) are not part of the result.
        for p in stop..n_parts {
            let _ = std::fs::remove_file(part_path(out, p));
        }
        n_parts = stop;
    }
    let missing: Vec<u64> = (0..n_parts)
        .filter(|p| !part_path(out, *p).exists())
        .collect();
    if !missing.is_empty() {
        let list: Vec<String> = missing.iter().take(10).map(|p| p.to_string()).collect();
        return Err(RunError::Output {
            path: out.to_path_buf(),
            message: format!(
                "{} of {n_parts} parts are missing (parts {}{}): run the missing shards, or `study run --resume`",
                missing.len(),
                list.join(", "),
                if missing.len() > 10 { ", …" } else { "" }
            ),
        });
    }
    let mut tally = Tally::new(study);
    for p in 0..n_parts {
        add_part(&mut tally, &part_path(out, p))?;
    }
    tally.finish();
    let runs = if n_parts == 0 {
        0
    } else {
        part_runs(study, n_parts - 1, max_runs).end
    };
    let imo = imo.unwrap_or_else(|| imo_checks_all(study));
    let v = verdict(study, &tally, runs, &imo);
    write_timeseries(study, out, &tally)?;
    let json = v.to_json().map_err(|e| RunError::Io(e.to_string()))?;
    write_atomic(&out.join(VERDICT_FILE), &json)?;
    Ok(runs)
}

/// Re-simulates the chosen runs at nominal power (they are reproducible from their index)
/// and writes their time series to `timeseries/`.
fn write_timeseries(study: &Study, out: &Path, tally: &Tally) -> Result<(), RunError> {
    let mut chosen: Vec<(usize, u64, usize, &str)> = tally
        .worst_runs()
        .into_iter()
        .map(|(v, r, s, _)| (v, r, s, "worst"))
        .collect();
    for &r in &study.output.timeseries_runs {
        for v in 0..study.variants.len() {
            for s in 0..study.scenarios.len() {
                chosen.push((v, r, s, "chosen"));
            }
        }
    }
    chosen.sort();
    chosen.dedup_by(|a, b| (a.0, a.1, a.2) == (b.0, b.1, b.2));
    chosen.par_iter().try_for_each(|&(v, r, s, why)| {
        let variant = &study.variants[v];
        let sc = &study.scenarios[s];
        let point = study.sampling.sampler.point(r);
        let start = sc.draw(s, &point);
        let (sea, weather) = weather_of(study, &point, variant, r, sc.templates[v].duration_s);
        let Ok(weather) = weather else {
            return Ok(());
        };
        let Ok(result) = run_scenario(&variant.ship, &weather, &sea, start, &sc.templates[v])
        else {
            return Ok(());
        };
        let columns = timeseries::columns(
            &variant.ship,
            &weather,
            &result.trajectory,
            study.output.timeseries_step_s,
        );
        let path = names::file_in(
            &out.join("timeseries"),
            &format!("{}-run{r:06}-{}.parquet", variant.name, sc.name),
        )
        .map_err(|e| RunError::Io(e.to_string()))?;
        let metadata = vec![
            (
                meta::VERSION.to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
            (meta::STUDY.to_string(), study.name.clone()),
            (meta::RUN_INDEX.to_string(), r.to_string()),
            (meta::VARIANT.to_string(), variant.name.clone()),
            (meta::SCENARIO.to_string(), sc.name.clone()),
            (meta::SELECTED.to_string(), why.to_string()),
            (meta::PASS.to_string(), result.outcome.pass.to_string()),
        ];
        write_table_atomic(&path, &columns, &metadata).map_err(|e| RunError::Io(e.to_string()))
    })
}

/// Merges the shards of a study in `out`: checks that every part exists and writes the
/// verdict, exactly as a single-process run would.
pub fn merge(study: &Study, out: &Path) -> Result<u64, RunError> {
    let manifest = read_manifest(out)?.ok_or_else(|| RunError::Output {
        path: out.to_path_buf(),
        message: "no manifest.json: not a study output folder".to_string(),
    })?;
    if manifest.input_digest != study.input_digest {
        return Err(RunError::Output {
            path: out.to_path_buf(),
            message: format!(
                "the study's inputs changed since the shards ran (digest {} then, {} now)",
                manifest.input_digest, study.input_digest
            ),
        });
    }
    finish(study, out, None)
}
