//! `weatherly study check|run|merge|slurm`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, Result, anyhow, bail};
use clap::{Args, Subcommand};

use super::shown;
use weatherly::report::cells;
use weatherly::study::feasibility;
use weatherly::study::resolve::{
    self, EMBEDDED_DEFAULT_STUDY, RunCount, RunOverrides, StoppingRule, Study,
};
use weatherly::study::runner::{self, RunOptions, Shard};
use weatherly::study::slurm::{self, SlurmPlan};
use weatherly::study::verdict::MinimumPowerStatus;

/// `weatherly study ...`.
#[derive(Debug, Subcommand)]
pub enum StudyCommand {
    /// Validate a study file (and its ship files) without running it.
    Check(CheckArgs),
    /// Run a study (default: the embedded escape-the-storm study of the KVLCC2).
    Run(RunArgs),
    /// Merge the shards of a study run as a job array: check every part and write the verdict.
    Merge(MergeArgs),
    /// Write a Slurm job-array script for a study and the merge job that depends on it.
    Slurm(SlurmArgs),
    /// Compare two finished studies, run by run where their runs pair: significant verdict
    /// flips, pass-probability shifts and minimum-power changes (exit code 1 when a verdict
    /// flipped significantly).
    Diff(DiffArgs),
}

/// `study diff`.
#[derive(Debug, Args)]
pub struct DiffArgs {
    /// The earlier study's output folder.
    pub old: PathBuf,
    /// The later study's output folder.
    pub new: PathBuf,
    /// Significance level of the tests (McNemar's exact test when the runs pair, the
    /// two-proportion z test otherwise) [-]; paired intervals are at confidence 1 − level.
    #[arg(long, default_value_t = 0.05)]
    pub level: f64,
    /// Print the comparison as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `--runs N` and `--seed S`: a study sized or repeated without editing its file (`study run`,
/// `check`, `slurm` and `merge`).
#[derive(Debug, Args)]
pub struct OverrideArgs {
    /// Fixed run count in place of the study file's `sampling.runs`, 1 to 100000000 (a
    /// worst_case study's runs are its cells × replicates). In `study run` and `study slurm`
    /// it names the default output folder, `reports/<study name>-runsN`. Default: the study
    /// file's (`study merge`: the folder manifest's).
    #[arg(long, value_name = "N")]
    pub runs: Option<u64>,
    /// Seed of every random stream in place of the study file's `seed`, 0 to 2^63 − 1. In
    /// `study run` and `study slurm` it names the default output folder,
    /// `reports/<study name>-seedS`. Default: the study file's (`study merge`: the folder
    /// manifest's).
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
}

impl OverrideArgs {
    fn get(&self) -> RunOverrides {
        RunOverrides {
            runs: self.runs,
            seed: self.seed,
        }
    }
}

/// `study check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// Study file (TOML).
    pub file: PathBuf,
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

/// `study run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Study file (TOML). Default: the embedded `escape-storm-kvlcc2.toml`.
    pub file: Option<PathBuf>,
    /// Output folder. Default: `reports/<study name>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads, 1 to 1024. Default: all cores.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Continue a study: keep the parts already written and run the rest (what a run of
    /// identical inputs always does; kept for scripts).
    #[arg(long)]
    pub resume: bool,
    /// Remove the study files already in the output folder (parts, manifest, verdict, report,
    /// time series; nothing else) and run from the start. Whole runs only.
    #[arg(long)]
    pub overwrite: bool,
    /// Run only shard K of N (`K/N`, 0-based). Default: from SLURM_ARRAY_TASK_ID and
    /// SLURM_ARRAY_TASK_COUNT when both are set, else the whole study.
    #[arg(long)]
    pub shard: Option<String>,
    /// Print neither the header (the study, thread count and output folder, on stderr) nor the
    /// progress line. Warnings, notes and the summary on stdout are still printed.
    #[arg(long)]
    pub quiet: bool,
    /// Do not write the report at the end.
    #[arg(long)]
    pub no_report: bool,
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

/// `weatherly report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A finished study's output folder.
    pub dir: PathBuf,
}

/// Writes the report of a finished study.
pub fn report(a: &ReportArgs) -> Result<ExitCode> {
    let (md, html) = weatherly::report::build::write(&a.dir)?;
    writeln!(
        std::io::stdout(),
        "wrote {} and {}",
        shown(&html),
        shown(&md)
    )?;
    Ok(ExitCode::SUCCESS)
}

/// `study merge`.
#[derive(Debug, Args)]
pub struct MergeArgs {
    /// The study's output folder.
    pub dir: PathBuf,
    /// The study file. Default: the one named in the folder's manifest.
    #[arg(long)]
    pub study: Option<PathBuf>,
    // Default: the overrides recorded in the folder's manifest; when given, they must be those.
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

/// `study slurm`.
#[derive(Debug, Args)]
pub struct SlurmArgs {
    /// Study file (TOML).
    pub file: PathBuf,
    /// Array tasks (shards), 1 to 100000.
    #[arg(long)]
    pub shards: u64,
    /// Output folder. Default: `reports/<study name>`.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// CPUs (threads) per task, 1 to 1024.
    #[arg(long, default_value_t = 2)]
    pub threads: u64,
    /// Wall-clock limit per task, as `sbatch --time` takes it: MM, MM:SS, HH:MM:SS, D-HH,
    /// D-HH:MM or D-HH:MM:SS.
    #[arg(long, default_value = "04:00:00")]
    pub time: String,
    /// Slurm partition(s), comma-separated. Default: none (the cluster's default partition).
    #[arg(long)]
    pub partition: Option<String>,
    // Carried into every array task and the merge job.
    #[command(flatten)]
    pub overrides: OverrideArgs,
}

/// Runs a study subcommand.
pub fn run(c: &StudyCommand) -> Result<ExitCode> {
    match c {
        StudyCommand::Check(a) => check(a),
        StudyCommand::Run(a) => run_study(a),
        StudyCommand::Merge(a) => merge(a),
        StudyCommand::Slurm(a) => slurm_scripts(a),
        StudyCommand::Diff(a) => diff(a),
    }
}

fn load(file: Option<&Path>, overrides: &RunOverrides) -> Result<(Study, String)> {
    Ok(match file {
        Some(f) => {
            let study = resolve::load_with(f, overrides)?;
            let abs = std::path::absolute(f).unwrap_or_else(|_| f.to_path_buf());
            (study, abs.display().to_string())
        }
        None => (
            resolve::embedded_default_with(overrides)?,
            format!("embedded:{}", EMBEDDED_DEFAULT_STUDY.0),
        ),
    })
}

fn describe(study: &Study) -> String {
    let runs = match study.sampling.runs {
        RunCount::Fixed(n) => format!("{n} runs"),
        RunCount::Adaptive { min, max, rule } => match rule {
            StoppingRule::PassProbabilityHalfWidth(h) => format!(
                "{min}–{max} runs (until every variant's pass-probability interval half-width ≤ {h})"
            ),
            StoppingRule::MinimumPowerHalfWidthFraction(f) => format!(
                "{min}–{max} runs (until every variant's minimum-MCR two-sided interval, widened by one grid step, has a half-width ≤ {f} of its MCR)"
            ),
        },
    };
    let variants: Vec<String> = study
        .variants
        .iter()
        .map(|v| match v.power_limit_fraction {
            Some(f) => format!(
                "{} ({:.0} kW MCR, {:.0} kW limit)",
                v.name,
                v.mcr_w / 1e3,
                f * v.mcr_w / 1e3
            ),
            None => format!("{} ({:.0} kW)", v.name, v.mcr_w / 1e3),
        })
        .collect();
    let scenarios: Vec<&str> = study.scenarios.iter().map(|s| s.name.as_str()).collect();
    format!(
        "study `{}`: {runs}, {} design, seed {}{}; variants: {}; scenarios: {}{}; at most {}",
        study.name,
        serde_json::to_value(study.sampling.design)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default(),
        study.seed,
        if study.overrides.is_empty() {
            String::new()
        } else {
            format!(
                " (set on the command line in place of the study file's: {})",
                study.overrides.describe()
            )
        },
        variants.join(", "),
        scenarios.join(", "),
        feasibility::minimum_rule(study).map_or(String::new(), |rule| format!(
            "; {rule} ({} bisection steps, grid {})",
            feasibility::search_steps(study).unwrap_or(0),
            grids(study)
        )),
        study.cost().describe()
    )
}

/// The bisection grid in kW: one number when every variant has the same, else per variant.
fn grids(study: &Study) -> String {
    let grids = feasibility::grids_kw(study);
    match grids.first() {
        None => "none".to_string(),
        Some((_, g)) if grids.iter().all(|(_, h)| (h - g).abs() <= 1e-9 * g) => {
            format!("{g:.0} kW")
        }
        Some(_) => grids
            .iter()
            .map(|(name, g)| format!("{name} {g:.0} kW"))
            .collect::<Vec<_>>()
            .join(", "),
    }
}

/// The warnings of a study whose run count cannot bound the quantile it asks for (the
/// verdict then says so) or whose integration settings leave its drift update's measured
/// accuracy ([`feasibility::accuracy_warnings`]), on stderr; the study still runs.
fn warn_before_running(study: &Study) -> Result<()> {
    if let Some(w) = feasibility::quantile_feasibility(study).and_then(|f| f.warning()) {
        writeln!(std::io::stderr(), "{w}")?;
    }
    for w in feasibility::accuracy_warnings(study) {
        writeln!(std::io::stderr(), "{w}")?;
    }
    Ok(())
}

fn check(a: &CheckArgs) -> Result<ExitCode> {
    let (study, _) = load(Some(&a.file), &a.overrides.get())?;
    let mut out = std::io::stdout().lock();
    writeln!(out, "ok: {}", describe(&study))?;
    if let Some(f) = feasibility::quantile_feasibility(&study) {
        writeln!(
            out,
            "  runs: {} at most, {}: {}",
            f.max_runs,
            if f.enough() { "enough" } else { "too few" },
            f.needed()
        )?;
    }
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get().min(MAX_THREADS));
    match feasibility::measure(&study) {
        Ok(cost) => writeln!(out, "  {}", cost.describe(threads))?,
        Err(e) => writeln!(
            out,
            "  expected cost: not measured (run 0 of the first variant and scenario cannot be set up: {e})"
        )?,
    }
    drop(out);
    warn_before_running(&study)?;
    Ok(ExitCode::SUCCESS)
}

fn parse_shard(text: &str, what: &str) -> Result<Shard> {
    let (k, n) = text
        .split_once('/')
        .ok_or_else(|| anyhow!("{what} = `{text}`: expected K/N, e.g. 0/4"))?;
    let k: u64 = k
        .trim()
        .parse()
        .map_err(|_| anyhow!("{what} = `{text}`: K is not a number"))?;
    let n: u64 = n
        .trim()
        .parse()
        .map_err(|_| anyhow!("{what} = `{text}`: N is not a number"))?;
    if n == 0 || k >= n {
        bail!("{what} = `{text}`: need 0 ≤ K < N");
    }
    Ok(Shard { index: k, count: n })
}

fn shard_from(flag: Option<&str>) -> Result<Shard> {
    if let Some(s) = flag {
        return parse_shard(s, "--shard");
    }
    match (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) {
        (Ok(k), Ok(n)) => parse_shard(
            &format!("{k}/{n}"),
            "SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT",
        ),
        _ => Ok(Shard::WHOLE),
    }
}

/// `--out`, or `reports/<study name>` (placed by `output::names::file_in`, like every path
/// built from a name), with the overrides that differ from the file in its name:
/// `reports/<study name>-runs512-seed7`.
fn default_out(study: &Study, out: Option<&Path>) -> Result<PathBuf> {
    match out {
        Some(out) => Ok(out.to_path_buf()),
        None => Ok(weatherly::output::names::file_in(
            Path::new("reports"),
            &format!("{}{}", study.name, study.overrides.folder_suffix()),
        )?),
    }
}

/// Worker threads of `study run` at most (as `study slurm --threads`): more than a node has
/// cores only adds memory and scheduling, not speed.
const MAX_THREADS: usize = 1024;

fn run_study(a: &RunArgs) -> Result<ExitCode> {
    // The first Ctrl-C (or SIGTERM, which Slurm sends before it kills a job) stops new parts
    // and lets the running ones finish; a second one exits at once. Installed first, so that
    // a signal during start-up (reading the inputs, listing the parts) is honoured too.
    let stop = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_conditional_shutdown(signal, 130, stop.clone())
            .context("installing the interrupt handler")?;
        signal_hook::flag::register(signal, stop.clone())
            .context("installing the interrupt handler")?;
    }
    let threads = match a.threads {
        Some(n) if (1..=MAX_THREADS).contains(&n) => n,
        Some(n) => bail!("--threads = {n}: must be in [1, {MAX_THREADS}]"),
        None => std::thread::available_parallelism().map_or(1, |n| n.get().min(MAX_THREADS)),
    };
    let shard = shard_from(a.shard.as_deref())?;
    let (study, study_file) = load(a.file.as_deref(), &a.overrides.get())?;
    warn_before_running(&study)?;
    let out = default_out(&study, a.out.as_deref())?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting the worker threads")?;
    let same_flags = if study.overrides.is_empty() {
        String::new()
    } else {
        format!(" and the same {}", study.overrides.describe())
    };
    let interrupted = |err: &mut std::io::Stderr, written: u64, skipped: u64| {
        writeln!(
            err,
            "interrupted: {written} parts written this time ({skipped} were already there); every finished part is kept: continue with --resume{same_flags}"
        )
        .map(|_| ExitCode::from(130))
    };
    if stop.load(Ordering::Relaxed) {
        return Ok(interrupted(&mut std::io::stderr(), 0, 0)?);
    }
    // Held until the reports are written: one process per output folder.
    let lock = runner::OutputLock::acquire(&out, shard)?;
    let opts = RunOptions {
        out: out.clone(),
        resume: a.resume,
        overwrite: a.overwrite,
        shard,
        progress: !a.quiet,
        study_file,
    };
    let mut err = std::io::stderr();
    if !a.quiet {
        writeln!(
            err,
            "{}\n  {} thread(s){}; output in {}",
            describe(&study),
            threads,
            if shard == Shard::WHOLE {
                String::new()
            } else {
                format!(", shard {}/{}", shard.index, shard.count)
            },
            shown(&out)
        )?;
    }
    let summary = pool.install(|| runner::run_locked(&study, &opts, &stop, &lock))?;
    if summary.interrupted || stop.load(Ordering::Relaxed) {
        return Ok(interrupted(
            &mut err,
            summary.parts_written,
            summary.parts_skipped,
        )?);
    }
    for path in &summary.parts_recomputed {
        writeln!(
            err,
            "note: run part `{}` could not be read (truncated or corrupt): recomputed",
            path.display()
        )?;
    }
    let mut stdout = std::io::stdout().lock();
    if shard == Shard::WHOLE {
        let verdict = weatherly::study::verdict::read(&out)?;
        let md = weatherly::report::verdict_md::write(&out, &verdict)?;
        if !a.no_report {
            let (_, html) = weatherly::report::build::write(&out)?;
            writeln!(stdout, "report: {}", shown(&html))?;
        }
        writeln!(
            stdout,
            "{} parts written, {} already there; verdict of {} runs in {}:",
            summary.parts_written,
            summary.parts_skipped,
            summary.verdict_runs,
            shown(&md)
        )?;
        let c = feasibility::percent(verdict.confidence);
        for v in &verdict.variants {
            let m = &v.minimum_mcr;
            writeln!(
                stdout,
                "  {}: pass probability {:.3} at {} (two-sided {c} interval [{:.3}, {:.3}], one-sided {c} lower bound {:.3}); minimum MCR{}",
                v.variant,
                v.pass_probability.unwrap_or(f64::NAN),
                match v.power_limit_kw {
                    Some(limit) => format!("{:.0} kW MCR, {limit:.0} kW limit", v.mcr_kw),
                    None => format!("{:.0} kW", v.mcr_kw),
                },
                v.ci_low,
                v.ci_high,
                v.pass_probability_lower_bound,
                match m.status {
                    MinimumPowerStatus::NoSearch => ": not searched".to_string(),
                    _ => format!(
                        "{}{} (estimate [two-sided {c} interval] {} kW, grid {:.0} kW)",
                        if m.has_bound() { " " } else { ": " },
                        if m.has_bound() {
                            format!(
                                "{} kW, the one-sided {c} upper bound of the {}-quantile",
                                cells::minimum_power_value_cell(m),
                                m.quantile
                            )
                        } else {
                            cells::minimum_power_value_cell(m)
                        },
                        cells::minimum_power_estimate_cell(m),
                        m.grid_kw
                    ),
                }
            )?;
            if let Some(m) = &v.minimum_power_limit {
                let status = weatherly::report::cells::word(&m.status).replace('_', " ");
                writeln!(
                    stdout,
                    "    lowest power limit at {:.0} kW MCR: {}",
                    v.mcr_kw,
                    match m.upper_bound_kw {
                        Some(p) => format!("{p:.0} kW (upper bound; {status})"),
                        None => status,
                    }
                )?;
            }
        }
    } else {
        writeln!(
            stdout,
            "shard {}/{}: {} parts written, {} already there; merge with `weatherly study merge {}` when every shard is done",
            shard.index,
            shard.count,
            summary.parts_written,
            summary.parts_skipped,
            shown(&out)
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn merge(a: &MergeArgs) -> Result<ExitCode> {
    let manifest = runner::read_manifest(&a.dir)?.ok_or_else(|| {
        anyhow!(
            "`{}` has no manifest.json: not a study output folder",
            a.dir.display()
        )
    })?;
    // The shards ran with the manifest's overrides; flags given here must be those
    // (`runner::merge` refuses others, naming both).
    let given = a.overrides.get();
    let overrides = if given.is_empty() {
        manifest.overrides
    } else {
        given
    };
    let study = match &a.study {
        Some(f) => resolve::load_with(f, &overrides)?,
        None => match manifest.study_file.strip_prefix("embedded:") {
            Some(name) if name == EMBEDDED_DEFAULT_STUDY.0 => {
                resolve::embedded_default_with(&overrides)?
            }
            // Any other embedded name is not a study this binary holds: merging the default
            // study instead would only fail later on a digest that says nothing of why.
            Some(_) => bail!(
                "`{}`: study_file = `{}` is not a study this weatherly embeds (it embeds \
                 embedded:{}): give the study file with --study",
                a.dir.join("manifest.json").display(),
                shown(Path::new(&manifest.study_file)),
                EMBEDDED_DEFAULT_STUDY.0
            ),
            None => resolve::load_with(Path::new(&manifest.study_file), &overrides)?,
        },
    };
    let lock = runner::OutputLock::acquire(&a.dir, Shard::WHOLE)?;
    let runs = runner::merge(&study, &a.dir, &lock)?;
    let md =
        weatherly::report::verdict_md::write(&a.dir, &weatherly::study::verdict::read(&a.dir)?)?;
    let (_, html) = weatherly::report::build::write(&a.dir)?;
    writeln!(
        std::io::stdout(),
        "merged {runs} runs of study `{}`: {} and {}",
        study.name,
        shown(&md),
        shown(&html)
    )?;
    Ok(ExitCode::SUCCESS)
}

fn slurm_scripts(a: &SlurmArgs) -> Result<ExitCode> {
    let (study, _) = load(Some(&a.file), &a.overrides.get())?;
    let out = std::path::absolute(default_out(&study, a.out.as_deref())?)?;
    let binary = std::env::current_exe().context("locating the weatherly binary")?;
    let study_file = std::path::absolute(&a.file)?;
    let plan = SlurmPlan {
        binary: &binary,
        study_file: &study_file,
        out: &out,
        shards: a.shards,
        threads: a.threads,
        time_limit: &a.time,
        partition: a.partition.as_deref(),
        job_name: &study.name,
        overrides: study.overrides,
    };
    // Every value is checked (and every script built) before anything is written.
    let scripts = [
        ("study.sbatch", slurm::array_script(&plan)?, false),
        ("merge.sbatch", slurm::merge_script(&plan)?, false),
        ("submit.sh", slurm::submit_script(&plan)?, true),
    ];
    // The scripts are written into `slurm/` in place: through a link they would land outside.
    runner::check_no_links(&out)?;
    let dir = out.join("slurm");
    std::fs::create_dir_all(&dir).with_context(|| format!("creating `{}`", dir.display()))?;
    for (name, text, exec) in scripts {
        let path = dir.join(name);
        std::fs::write(&path, text).with_context(|| format!("writing `{}`", path.display()))?;
        if exec {
            use std::os::unix::fs::PermissionsExt;
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755))?;
        }
    }
    writeln!(
        std::io::stdout(),
        "wrote {0}/study.sbatch ({1} array tasks), {0}/merge.sbatch and {0}/submit.sh; submit with `{0}/submit.sh` (add --wait to wait for the merge)",
        shown(&dir),
        a.shards
    )?;
    Ok(ExitCode::SUCCESS)
}

fn diff(a: &DiffArgs) -> Result<ExitCode> {
    if !(a.level > 0.0 && a.level < 1.0) {
        bail!(
            "--level = {}: must be in (0, 1)",
            weatherly::config::check::number(a.level)
        );
    }
    let d = weatherly::study::diff::compare(&a.old, &a.new, a.level)?;
    let mut out = std::io::stdout().lock();
    if a.json {
        writeln!(out, "{}", serde_json::to_string(&d)?)?;
    } else {
        // Names come from the two verdict files: their control characters are shown escaped.
        let text = weatherly::study::diff::text(&d);
        writeln!(
            out,
            "{}",
            weatherly::config::display::printable_lines(&text)
        )?;
    }
    Ok(if d.any_flip {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}
