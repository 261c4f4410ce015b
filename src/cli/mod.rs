//! The `weatherly` command line. `main.rs` only calls [`run`].
//!
//! Flags carry their units (`--speed-kn`, `--rudder-deg`); everything is converted to SI here,
//! before the physics sees it.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use serde_json::{Value, json};

use crate::config::check::number;
use crate::config::{Range, ranges};
use crate::envfile;
use crate::environment::spectrum::{Spectrum, default_jonswap_gamma};
use crate::fit;
use crate::maneuver::simulate::{
    DEFAULT_MAX_STEP_S, DEFAULT_RK4_STEP_S, DEFAULT_RTOL, IntegratorChoice, RunStatus, Trajectory,
};
use crate::maneuver::{trim, turning, zigzag};
use crate::output::{parquet, timeseries};
use crate::physics::ship::ShipModel;
use crate::physics::weather::Weather;
use crate::shipfile;
use crate::units::*;

mod study;

/// The KVLCC2 ship file shipped with the program, used when `--ship` is not given.
pub const EMBEDDED_KVLCC2: &str = include_str!("../../studies/ships/kvlcc2.toml");

/// weatherly: can this ship steer and make headway out of a storm?
#[derive(Debug, Parser)]
#[command(name = "weatherly", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Top-level commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Standard IMO manoeuvres, in calm water or in the weather of `--env`.
    #[command(subcommand)]
    Maneuver(Maneuver),
    /// Sea states: spectra.
    #[command(subcommand)]
    Sea(Sea),
    /// Second-order wave drift data of a ship.
    #[command(subcommand)]
    Drift(Drift),
    /// Identify hull derivatives from captive tests; CFD grid verification.
    #[command(subcommand)]
    Fit(Fit),
    /// IMO minimum propulsion power checks.
    #[command(subcommand)]
    Imo(Imo),
    /// Adverse-weather scenarios with the engine and the heading autopilot, scored against
    /// their criteria with per-run margins.
    #[command(subcommand)]
    Scenario(ScenarioCommand),
    /// Monte Carlo studies: many sea states, variants and scenarios, pass probabilities and
    /// the minimum power, on all cores or as a Slurm job array.
    #[command(subcommand)]
    Study(study::StudyCommand),
    /// Write the report of a finished study: `report.html` (self-contained) and `report.md`
    /// with its figures in `report-files/`, beside the results.
    Report(study::ReportArgs),
}

/// `weatherly scenario ...`.
#[derive(Debug, Subcommand)]
pub enum ScenarioCommand {
    /// Keep a heading with the weather up to 30° off the bow and make 2.0 kn through the water
    /// (MEPC.1/Circ.850/Rev.3).
    Advance(AdvanceArgs),
    /// Turn from beam or quartering weather at low speed into head-to-bow weather and make
    /// headway (the seed paper's storm escape).
    Escape(EscapeArgs),
    /// Hold a heading with the weather from any direction.
    CourseKeeping(CourseKeepingArgs),
}

/// Flags shared by the scenarios. Directions are weather-on-bow angles: where the waves (or
/// the wind) come from, from the bow, clockwise: 0 head, 90 beam from starboard, 180 following.
#[derive(Debug, Args)]
pub struct ScenarioCommon {
    /// Ship file (TOML). Default: the embedded KVLCC2.
    #[arg(long)]
    pub ship: Option<PathBuf>,
    /// Environment file (TOML). Default: calm.
    #[arg(long)]
    pub env: Option<PathBuf>,
    /// Run index: the sea and gust realisation derive from (environment seed, run index).
    #[arg(long, default_value_t = 0)]
    pub run: u64,
    /// Initial speed straight ahead [kn] (propeller at its calm-water self-propulsion rate).
    #[arg(long, default_value_t = 5.0)]
    pub speed_kn: f64,
    /// Commanded propeller rate [rpm]. Default: the engine's MCR speed (full ahead).
    #[arg(long)]
    pub propeller_rpm: Option<f64>,
    /// Simulated time [s].
    #[arg(long, default_value_t = 3600.0)]
    pub duration_s: f64,
    /// Required speed [kn] (headway, or made good along the target heading for an escape).
    #[arg(long)]
    pub min_speed_kn: Option<f64>,
    /// Largest heading error inside the evaluation window [deg].
    #[arg(long, default_value_t = 15.0)]
    pub max_heading_error_deg: f64,
    /// Largest mean |rudder| inside the window [deg].
    #[arg(long, default_value_t = 25.0)]
    pub max_mean_rudder_deg: f64,
    /// Length of the evaluation window at the end of the run [s].
    #[arg(long, default_value_t = 1800.0)]
    pub window_s: f64,
    /// Autopilot proportional gain [deg rudder per deg heading error]. Defaults (3.0, 0.006
    /// 1/s, 150 s, 1 s) are tuned for KVLCC2.
    #[arg(long)]
    pub autopilot_kp: Option<f64>,
    /// Autopilot integral gain [1/s].
    #[arg(long)]
    pub autopilot_ki: Option<f64>,
    /// Autopilot yaw-rate (derivative) gain [s].
    #[arg(long)]
    pub autopilot_kd: Option<f64>,
    /// Autopilot sample interval [s].
    #[arg(long)]
    pub autopilot_sample_s: Option<f64>,
    /// Relative tolerance of the adaptive integrator.
    #[arg(long, default_value_t = DEFAULT_RTOL)]
    pub rtol: f64,
    /// Output flags.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// Output flags shared by the simulating commands.
#[derive(Debug, Args)]
pub struct OutputArgs {
    /// Print one JSON object on stdout instead of the summary.
    #[arg(long)]
    pub json: bool,
    /// Write the time series to this Parquet file.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Interval of the time series in `--out` [s].
    #[arg(long, default_value_t = 1.0)]
    pub output_step_s: f64,
}

/// `scenario advance`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct AdvanceArgs {
    /// Shared flags.
    #[command(flatten)]
    pub common: ScenarioCommon,
    /// Weather off the bow [deg] (0 to 30 in the Rev.3 check).
    #[arg(long, default_value_t = 0.0)]
    pub off_bow_deg: f64,
}

/// `scenario escape`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EscapeArgs {
    /// Shared flags.
    #[command(flatten)]
    pub common: ScenarioCommon,
    /// Weather on the bow at the start [deg] (90 beam, 135 quartering).
    #[arg(long, default_value_t = 90.0)]
    pub initial_on_bow_deg: f64,
    /// Weather on the bow to turn to [deg] (head to bow: 0 to 30).
    #[arg(long, default_value_t = 0.0)]
    pub target_on_bow_deg: f64,
    /// Latest time by which the heading must be within 10° of the target [s].
    #[arg(long, default_value_t = 900.0)]
    pub max_turn_time_s: f64,
}

/// `scenario course-keeping`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct CourseKeepingArgs {
    /// Shared flags.
    #[command(flatten)]
    pub common: ScenarioCommon,
    /// Weather on the bow to hold [deg].
    #[arg(long, default_value_t = 90.0)]
    pub on_bow_deg: f64,
}

/// `weatherly imo ...`.
#[derive(Debug, Subcommand)]
pub enum Imo {
    /// Level 1: minimum power lines (MEPC.232(65) as amended) against the installed MCR.
    Level1(Level1Args),
    /// Level 2: the quasi-steady minimum power assessment of MEPC.1/Circ.850/Rev.3 (2.0 kn
    /// in the adverse conditions for the ship's Lpp, Tp 7–15 s, head to 30° off the bow,
    /// against the engine's torque–speed envelope).
    Level2(Level1Args),
}

/// `imo level1`.
#[derive(Debug, Args)]
pub struct Level1Args {
    /// Ship file with `ship.ship_type`, `ship.deadweight_t` and `[engine] mcr_kw`.
    #[arg(long)]
    pub ship: PathBuf,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `weatherly fit ...`.
#[derive(Debug, Subcommand)]
pub enum Fit {
    /// Least-squares fit of the MMG hull polynomials to captive tests (CSV).
    Hull(FitHullArgs),
    /// ITTC (2002) grid-convergence study from three systematically refined grids.
    GridUncertainty(GridArgs),
}

/// `fit hull`.
#[derive(Debug, Args)]
pub struct FitHullArgs {
    /// Captive-test CSV file(s); repeat to combine static-drift, yaw and combined tests.
    #[arg(long, required = true)]
    pub tests: Vec<PathBuf>,
    /// Ship file (MMG hull): Lpp and draught for the basis conversion, and the base for --write.
    #[arg(long)]
    pub ship: PathBuf,
    /// Leave out test points of this kind (repeatable), e.g. a suspect series.
    #[arg(long)]
    pub exclude_kind: Vec<String>,
    /// Write a copy of the ship file with the fitted coefficients here.
    #[arg(long)]
    pub write: Option<PathBuf>,
    /// Print one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
}

/// `fit grid-uncertainty`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct GridArgs {
    /// Solution on the fine grid (S1).
    #[arg(long)]
    pub fine: f64,
    /// Solution on the medium grid (S2).
    #[arg(long)]
    pub medium: f64,
    /// Solution on the coarse grid (S3).
    #[arg(long)]
    pub coarse: f64,
    /// Grid refinement ratio r_G (> 1), e.g. 1.4142 for √2.
    #[arg(long)]
    pub refinement_ratio: f64,
    /// Theoretical order of accuracy p_G,est of the scheme.
    #[arg(long, default_value_t = 2.0)]
    pub order_estimate: f64,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `weatherly sea ...`.
#[derive(Debug, Subcommand)]
pub enum Sea {
    /// Evaluate a wave spectrum on a frequency grid and print it with its moments.
    Spectrum(SpectrumArgs),
}

/// Spectrum families for `sea spectrum`.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum SpectrumName {
    /// JONSWAP (DNV-RP-C205), normalised to m0 = Hs²/16.
    Jonswap,
    /// Pierson–Moskowitz in (Hs, Tp).
    PiersonMoskowitz,
    /// Bretschneider (identical to Pierson–Moskowitz in (Hs, Tp)).
    Bretschneider,
    /// ITTC two-parameter in (Hs, T1); give T1 with --tp-s.
    Ittc,
}

/// `sea spectrum`.
#[derive(Debug, Args)]
pub struct SpectrumArgs {
    /// Spectrum family.
    #[arg(long, value_enum, default_value_t = SpectrumName::Jonswap)]
    pub spectrum: SpectrumName,
    /// Significant wave height [m].
    #[arg(long)]
    pub hs_m: f64,
    /// Peak period [s] (mean period T1 for --spectrum ittc).
    #[arg(long)]
    pub tp_s: f64,
    /// JONSWAP peak enhancement γ; default from the DNV-RP-C205 rule.
    #[arg(long)]
    pub gamma: Option<f64>,
    /// Lowest frequency of the printed grid [rad/s].
    #[arg(long, default_value_t = 0.05)]
    pub omega_min: f64,
    /// Highest frequency of the printed grid [rad/s].
    #[arg(long, default_value_t = 3.0)]
    pub omega_max: f64,
    /// Number of grid points.
    #[arg(long, default_value_t = 60)]
    pub points: usize,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `weatherly drift ...`.
#[derive(Debug, Subcommand)]
pub enum Drift {
    /// Write the ship's mean-drift table (from its [drift] section) as CSV.
    Table(DriftTableArgs),
}

/// `drift table`.
#[derive(Debug, Args)]
pub struct DriftTableArgs {
    /// Ship file with a [drift] section.
    #[arg(long)]
    pub ship: PathBuf,
    /// Output CSV.
    #[arg(long)]
    pub out: PathBuf,
}

/// Manoeuvres.
#[derive(Debug, Subcommand)]
pub enum Maneuver {
    /// Turning circle (MSC.137(76)): advance, transfer, tactical and steady diameter.
    Turning(TurningArgs),
    /// Zig-zag (MSC.137(76)): overshoot angles, initial turning time, period.
    Zigzag(ZigzagArgs),
}

/// Integrator selection.
#[derive(Debug, Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum IntegratorName {
    /// Adaptive Dormand–Prince 5(4).
    Adaptive,
    /// Fixed-step RK4.
    Rk4,
}

/// Flags shared by all manoeuvres.
#[derive(Debug, Args)]
pub struct CommonArgs {
    /// Ship file (TOML). Default: the embedded KVLCC2 (studies/ships/kvlcc2.toml).
    #[arg(long)]
    pub ship: Option<PathBuf>,
    /// Environment file (TOML): sea state and wind. Default: calm water and calm air.
    #[arg(long)]
    pub env: Option<PathBuf>,
    /// Approach speed through the water [kn].
    #[arg(long, default_value_t = 15.5)]
    pub speed_kn: f64,
    /// Propeller rate [rpm]. Default: the self-propulsion point at the approach speed.
    #[arg(long)]
    pub propeller_rpm: Option<f64>,
    /// Integrator.
    #[arg(long, value_enum, default_value_t = IntegratorName::Adaptive)]
    pub integrator: IntegratorName,
    /// RK4 step [s].
    #[arg(long, default_value_t = DEFAULT_RK4_STEP_S)]
    pub step_s: f64,
    /// Relative tolerance of the adaptive integrator.
    #[arg(long, default_value_t = DEFAULT_RTOL)]
    pub rtol: f64,
    /// Output flags.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// `maneuver turning`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct TurningArgs {
    /// Shared flags.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Rudder angle [deg]; negative turns to port.
    #[arg(long, default_value_t = 35.0)]
    pub rudder_deg: f64,
    /// Simulated time after the execute [s].
    #[arg(long, default_value_t = 3000.0)]
    pub duration_s: f64,
}

/// `maneuver zigzag`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ZigzagArgs {
    /// Shared flags.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Rudder angle [deg]; negative starts to port.
    #[arg(long, default_value_t = 20.0)]
    pub rudder_deg: f64,
    /// Heading change at which the rudder is reversed [deg].
    #[arg(long, default_value_t = 20.0)]
    pub switch_deg: f64,
    /// Longest simulated time [s].
    #[arg(long, default_value_t = 3000.0)]
    pub duration_s: f64,
}

/// Runs the command line; the exit code is 0 on success, 1 if a run diverged.
pub fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Maneuver(Maneuver::Turning(a)) => run_turning(&a),
        Command::Maneuver(Maneuver::Zigzag(a)) => run_zigzag(&a),
        Command::Sea(Sea::Spectrum(a)) => run_spectrum(&a),
        Command::Drift(Drift::Table(a)) => run_drift_table(&a),
        Command::Fit(Fit::Hull(a)) => run_fit_hull(&a),
        Command::Fit(Fit::GridUncertainty(a)) => run_grid(&a),
        Command::Imo(Imo::Level1(a)) => run_level1(&a),
        Command::Imo(Imo::Level2(a)) => run_level2(&a),
        Command::Scenario(c) => run_scenario(&c),
        Command::Study(c) => study::run(&c),
        Command::Report(a) => study::report(&a),
    }
}

struct Prepared {
    ship: ShipModel,
    ship_label: String,
    weather: Weather,
    env_label: String,
    speed_mps: f64,
    rate_rps: f64,
    rate_trimmed: bool,
    integrator: IntegratorChoice,
}

/// Upper bound on RK4 steps and time-series rows of one run, to keep memory bounded.
const MAX_SAMPLES: f64 = 1.0e7;

impl Prepared {
    fn rate_source(&self) -> &'static str {
        if self.rate_trimmed {
            "self-propulsion point"
        } else {
            "given"
        }
    }

    /// Largest heel for the summary; a 3-DOF ship has none.
    fn heel_text(&self, max_heel_rad: f64) -> String {
        if self.ship.has_roll() {
            format!("{:8.2} deg", rad_to_deg(max_heel_rad))
        } else {
            "(3-DOF ship, roll not simulated)".to_string()
        }
    }

    /// Largest heel for JSON: null for a 3-DOF ship.
    fn heel_json(&self, max_heel_rad: f64) -> Value {
        if self.ship.has_roll() {
            json!(rad_to_deg(max_heel_rad))
        } else {
            Value::Null
        }
    }
}

fn check_flag(name: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && (lo..=hi).contains(&value) {
        Ok(value)
    } else {
        bail!("--{name} = {}: {}", number(value), Range::new(lo, hi))
    }
}

/// A flag checked against the quantity's range, the same as in the input files.
fn check_quantity(name: &str, value: f64, range: Range) -> Result<f64> {
    check_flag(name, value, range.lo, range.hi)
}

/// The ship file at `path`, or the embedded KVLCC2; with its label for messages and outputs.
fn load_ship(path: Option<&Path>) -> Result<(ShipModel, String)> {
    Ok(match path {
        Some(path) => (shipfile::load(path)?, path.display().to_string()),
        None => (
            shipfile::parse_and_resolve(EMBEDDED_KVLCC2, Path::new("<embedded kvlcc2.toml>"))?,
            "embedded kvlcc2.toml".to_string(),
        ),
    })
}

/// Writes the time series of `traj` to `path` (Parquet, atomic rename) with the run's
/// description in the file metadata; `what` is (`maneuver` or `scenario`, its name).
#[allow(clippy::too_many_arguments)]
fn write_timeseries(
    path: &Path,
    ship: &ShipModel,
    weather: &Weather,
    traj: &Trajectory,
    step_s: f64,
    what: (&str, &str),
    labels: (&str, &str),
    result: &Value,
) -> Result<()> {
    let columns = timeseries::columns(ship, weather, traj, step_s);
    let metadata = vec![
        (
            "weatherly.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        (format!("weatherly.{}", what.0), what.1.to_string()),
        ("weatherly.ship".to_string(), ship.name.clone()),
        ("weatherly.ship_file".to_string(), labels.0.to_string()),
        ("weatherly.environment".to_string(), labels.1.to_string()),
        ("weatherly.result".to_string(), result.to_string()),
    ];
    parquet::write_table_atomic(path, &columns, &metadata).map_err(anyhow::Error::new)
}

fn prepare(c: &CommonArgs, duration_s: f64) -> Result<Prepared> {
    let (ship, ship_label) = load_ship(c.ship.as_deref())?;
    let speed_kn = check_flag("speed-kn", c.speed_kn, 0.1, 40.0)?;
    let speed_mps = knots_to_mps(speed_kn);
    check_quantity("duration-s", duration_s, ranges::DURATION_S)?;
    check_flag("output-step-s", c.output.output_step_s, 1e-3, 1e4)?;
    if duration_s / c.output.output_step_s > MAX_SAMPLES {
        bail!(
            "--output-step-s = {}: {duration_s} s would give more than {MAX_SAMPLES:e} rows; use a larger interval",
            c.output.output_step_s
        );
    }
    let integrator = match c.integrator {
        IntegratorName::Rk4 => {
            let step_s = check_flag("step-s", c.step_s, 1e-4, 60.0)?;
            if duration_s / step_s > MAX_SAMPLES {
                bail!(
                    "--step-s = {step_s}: {duration_s} s would take more than {MAX_SAMPLES:e} steps; use a larger step"
                );
            }
            IntegratorChoice::Rk4 { step_s }
        }
        IntegratorName::Adaptive => IntegratorChoice::Adaptive {
            rtol: check_flag("rtol", c.rtol, 1e-13, 1e-2)?,
            max_step_s: DEFAULT_MAX_STEP_S,
        },
    };
    let (rate_rps, rate_trimmed) = match c.propeller_rpm {
        Some(rpm) => (
            rpm_to_rps(check_flag("propeller-rpm", rpm, 0.0, 3000.0)?),
            false,
        ),
        None => match trim::self_propulsion_rate(&ship, speed_mps) {
            Some(n) => (n, true),
            None => bail!(
                "{}: the propeller cannot balance the resistance at {speed_kn} kn at any rate up to {} rpm; give --propeller-rpm",
                ship_label,
                rps_to_rpm(trim::MAX_TRIM_RATE_RPS)
            ),
        },
    };
    let (weather, env_label) = match &c.env {
        None => (Weather::calm(), "calm".to_string()),
        Some(path) => {
            let env = envfile::load(path)?;
            (
                env.weather_for(&ship, 0, duration_s)?,
                path.display().to_string(),
            )
        }
    };
    Ok(Prepared {
        ship,
        ship_label,
        weather,
        env_label,
        speed_mps,
        rate_rps,
        rate_trimmed,
        integrator,
    })
}

fn common_json(p: &Prepared, traj: &Trajectory) -> serde_json::Map<String, Value> {
    let mut m = serde_json::Map::new();
    m.insert("ship".into(), json!(p.ship.name));
    m.insert("ship_file".into(), json!(p.ship_label));
    m.insert("environment".into(), json!(p.env_label));
    m.insert("lpp_m".into(), json!(p.ship.lpp_m));
    m.insert("approach_speed_kn".into(), json!(mps_to_knots(p.speed_mps)));
    m.insert("approach_speed_mps".into(), json!(p.speed_mps));
    m.insert("propeller_rate_rpm".into(), json!(rps_to_rpm(p.rate_rps)));
    m.insert(
        "propeller_rate_source".into(),
        json!(if p.rate_trimmed {
            "self_propulsion"
        } else {
            "given"
        }),
    );
    m.insert(
        "degrees_of_freedom".into(),
        json!(if p.ship.has_roll() { 4 } else { 3 }),
    );
    // Delivered power on the straight approach, where the ship's K_Q is known.
    let approach = crate::physics::state::MotionState::straight_ahead(p.speed_mps, 0.0).to_vector();
    let op = p
        .ship
        .propeller
        .operating_point(&ShipModel::kinematics(&approach), p.rate_rps);
    m.insert(
        "approach_delivered_power_kw".into(),
        p.ship
            .propeller
            .torque_and_power(&op)
            .map_or(Value::Null, |(_, w)| json!(w / 1e3)),
    );
    m.insert(
        "integrator".into(),
        json!(match p.integrator {
            IntegratorChoice::Rk4 { step_s } => format!("rk4 (step {step_s} s)"),
            IntegratorChoice::Adaptive { rtol, .. } =>
                format!("dormand-prince 5(4) (rtol {rtol:e})"),
        }),
    );
    m.insert("steps".into(), json!(traj.samples.len() - 1));
    m.insert("simulated_s".into(), json!(traj.end_time()));
    m.insert(
        "status".into(),
        json!(match traj.status {
            RunStatus::Completed => "ok".to_string(),
            RunStatus::Diverged { t_s } => format!("diverged at t = {t_s:.1} s"),
        }),
    );
    m
}

fn finish(
    p: &Prepared,
    c: &CommonArgs,
    traj: &Trajectory,
    kind: &str,
    json_out: Value,
    summary: String,
) -> Result<ExitCode> {
    if let Some(path) = &c.output.out {
        write_timeseries(
            path,
            &p.ship,
            &p.weather,
            traj,
            c.output.output_step_s,
            ("maneuver", kind),
            (&p.ship_label, &p.env_label),
            &json_out,
        )?;
    }
    let mut stdout = std::io::stdout().lock();
    if c.output.json {
        writeln!(stdout, "{json_out}")?;
    } else {
        write!(stdout, "{summary}")?;
    }
    Ok(match traj.status {
        RunStatus::Completed => ExitCode::SUCCESS,
        RunStatus::Diverged { .. } => ExitCode::from(1),
    })
}

fn opt_deg(v: Option<f64>) -> Value {
    v.map_or(Value::Null, |x| json!(rad_to_deg(x)))
}

fn fmt_len(v: Option<f64>, lpp: f64) -> String {
    v.map_or("not reached".to_string(), |x| {
        format!("{x:8.1} m  ({:.2} Lpp)", x / lpp)
    })
}

fn fmt_time(v: Option<f64>) -> String {
    v.map_or("not reached".to_string(), |x| format!("{x:8.1} s"))
}

fn run_turning(a: &TurningArgs) -> Result<ExitCode> {
    let p = prepare(&a.common, a.duration_s)?;
    let rudder = deg_to_rad(check_flag("rudder-deg", a.rudder_deg, -90.0, 90.0)?);
    let spec = turning::TurningSpec {
        approach_speed_mps: p.speed_mps,
        rudder_rad: rudder,
        propeller_rate_rps: p.rate_rps,
        duration_s: a.duration_s,
        integrator: p.integrator,
    };
    let traj = turning::run_in(&p.ship, &p.weather, &spec);
    let r = turning::indices(&traj);
    let l = p.ship.lpp_m;
    let mut m = common_json(&p, &traj);
    let per_l = |v: Option<f64>| v.map_or(Value::Null, |x| json!(x / l));
    m.insert("maneuver".into(), json!("turning"));
    m.insert("rudder_deg".into(), json!(a.rudder_deg));
    m.insert(
        "turn".into(),
        json!(if r.turn_to_starboard {
            "starboard"
        } else {
            "port"
        }),
    );
    m.insert("advance_m".into(), json!(r.advance_m));
    m.insert("transfer_m".into(), json!(r.transfer_m));
    m.insert("tactical_diameter_m".into(), json!(r.tactical_diameter_m));
    m.insert("steady_diameter_m".into(), json!(r.steady_diameter_m));
    m.insert("advance_lpp".into(), per_l(r.advance_m));
    m.insert("transfer_lpp".into(), per_l(r.transfer_m));
    m.insert("tactical_diameter_lpp".into(), per_l(r.tactical_diameter_m));
    m.insert("steady_diameter_lpp".into(), per_l(r.steady_diameter_m));
    m.insert("time_to_90_deg_s".into(), json!(r.time_to_90_deg_s));
    m.insert("time_to_180_deg_s".into(), json!(r.time_to_180_deg_s));
    m.insert(
        "steady_speed_kn".into(),
        json!(mps_to_knots(r.steady_speed_mps)),
    );
    m.insert(
        "steady_yaw_rate_deg_s".into(),
        json!(rad_to_deg(r.steady_yaw_rate_rad_s)),
    );
    m.insert(
        "steady_drift_deg".into(),
        json!(rad_to_deg(r.steady_drift_rad)),
    );
    m.insert("speed_loss_percent".into(), json!(100.0 * r.speed_loss));
    m.insert("max_heel_deg".into(), p.heel_json(r.max_heel_rad));
    let summary = format!(
        "Turning circle, {ship}: {rudder:+.1} deg rudder at {speed:.2} kn, propeller {rpm:.2} rpm ({src})\n\
         turn               {turn}\n\
         advance            {adv}\n\
         transfer           {tr}\n\
         tactical diameter  {td}\n\
         steady diameter    {sd}\n\
         time to  90 deg    {t90}\n\
         time to 180 deg    {t180}\n\
         steady speed       {vs:8.2} kn  (speed loss {loss:.1} %)\n\
         steady drift       {drift:8.2} deg\n\
         max heel           {heel}\n\
         {status}\n",
        ship = p.ship.name,
        rudder = a.rudder_deg,
        speed = mps_to_knots(p.speed_mps),
        rpm = rps_to_rpm(p.rate_rps),
        src = p.rate_source(),
        turn = if r.turn_to_starboard {
            "starboard"
        } else {
            "port"
        },
        adv = fmt_len(r.advance_m, l),
        tr = fmt_len(r.transfer_m, l),
        td = fmt_len(r.tactical_diameter_m, l),
        sd = fmt_len(r.steady_diameter_m, l),
        t90 = fmt_time(r.time_to_90_deg_s),
        t180 = fmt_time(r.time_to_180_deg_s),
        vs = mps_to_knots(r.steady_speed_mps),
        loss = 100.0 * r.speed_loss,
        drift = rad_to_deg(r.steady_drift_rad),
        heel = p.heel_text(r.max_heel_rad),
        status = status_line(&traj),
    );
    finish(&p, &a.common, &traj, "turning", Value::Object(m), summary)
}

fn status_line(traj: &Trajectory) -> String {
    match traj.status {
        RunStatus::Completed => format!(
            "simulated {:.0} s in {} steps",
            traj.end_time(),
            traj.samples.len() - 1
        ),
        RunStatus::Diverged { t_s } => format!("DIVERGED at t = {t_s:.1} s; results up to then"),
    }
}

fn run_zigzag(a: &ZigzagArgs) -> Result<ExitCode> {
    let p = prepare(&a.common, a.duration_s)?;
    let rudder = deg_to_rad(check_flag("rudder-deg", a.rudder_deg, -90.0, 90.0)?);
    if rudder == 0.0 {
        bail!("--rudder-deg = 0: a zig-zag needs a non-zero rudder angle");
    }
    let switch = deg_to_rad(check_flag("switch-deg", a.switch_deg, 0.1, 90.0)?);
    let spec = zigzag::ZigzagSpec {
        approach_speed_mps: p.speed_mps,
        rudder_rad: rudder,
        switch_rad: switch,
        propeller_rate_rps: p.rate_rps,
        duration_s: a.duration_s,
        integrator: p.integrator,
    };
    let traj = zigzag::run_in(&p.ship, &p.weather, &spec);
    let r = zigzag::indices(&traj, switch);
    let mut m = common_json(&p, &traj);
    m.insert("maneuver".into(), json!("zigzag"));
    m.insert("rudder_deg".into(), json!(a.rudder_deg));
    m.insert("switch_deg".into(), json!(a.switch_deg));
    m.insert("first_overshoot_deg".into(), opt_deg(r.first_overshoot_rad));
    m.insert(
        "second_overshoot_deg".into(),
        opt_deg(r.second_overshoot_rad),
    );
    m.insert(
        "initial_turning_time_s".into(),
        json!(r.initial_turning_time_s),
    );
    m.insert("period_s".into(), json!(r.period_s));
    m.insert("execute_times_s".into(), json!(r.execute_times_s));
    m.insert("max_heel_deg".into(), p.heel_json(r.max_heel_rad));
    let fmt_deg = |v: Option<f64>| {
        v.map_or("not reached".to_string(), |x| {
            format!("{:8.2} deg", rad_to_deg(x))
        })
    };
    let summary = format!(
        "Zig-zag {rd:.0}/{sw:.0}, {ship}: at {speed:.2} kn, propeller {rpm:.2} rpm ({src})\n\
         first overshoot       {os1}\n\
         second overshoot      {os2}\n\
         initial turning time  {itt}\n\
         period                {per}\n\
         max heel              {heel}\n\
         {status}\n",
        rd = a.rudder_deg,
        sw = a.switch_deg,
        ship = p.ship.name,
        speed = mps_to_knots(p.speed_mps),
        rpm = rps_to_rpm(p.rate_rps),
        src = p.rate_source(),
        os1 = fmt_deg(r.first_overshoot_rad),
        os2 = fmt_deg(r.second_overshoot_rad),
        itt = fmt_time(r.initial_turning_time_s),
        per = fmt_time(r.period_s),
        heel = p.heel_text(r.max_heel_rad),
        status = status_line(&traj),
    );
    finish(&p, &a.common, &traj, "zigzag", Value::Object(m), summary)
}

fn run_spectrum(a: &SpectrumArgs) -> Result<ExitCode> {
    let hs = check_quantity("hs-m", a.hs_m, ranges::WAVE_HEIGHT_M)?;
    let tp = check_quantity("tp-s", a.tp_s, ranges::WAVE_PERIOD_S)?;
    let lo = check_flag("omega-min", a.omega_min, 0.0, 20.0)?;
    let hi = check_flag("omega-max", a.omega_max, lo, 20.0)?;
    if !(2..=100_000).contains(&a.points) || hi <= lo {
        bail!(
            "--points = {}: need 2 to 100000 points and --omega-max > --omega-min",
            a.points
        );
    }
    let gamma = match a.gamma {
        Some(g) => check_flag("gamma", g, 1.0, 10.0)?,
        None => default_jonswap_gamma(hs, tp),
    };
    let spectrum = match a.spectrum {
        SpectrumName::Jonswap => Spectrum::jonswap(hs, tp, gamma),
        SpectrumName::PiersonMoskowitz => Spectrum::pierson_moskowitz(hs, tp),
        SpectrumName::Bretschneider => Spectrum::bretschneider(hs, tp),
        SpectrumName::Ittc => Spectrum::ittc(hs, tp),
    };
    let omega: Vec<f64> = (0..a.points)
        .map(|i| lo + (hi - lo) * i as f64 / (a.points - 1) as f64)
        .collect();
    let s: Vec<f64> = omega.iter().map(|&w| spectrum.density(w)).collect();
    let m = spectrum.moments();
    let mut out = std::io::stdout().lock();
    if a.json {
        let v = json!({
            "spectrum": format!("{:?}", a.spectrum).to_lowercase(),
            "hs_m": hs,
            "tp_s": tp,
            "gamma": if a.spectrum == SpectrumName::Jonswap { json!(gamma) } else { Value::Null },
            "omega_rad_s": omega,
            "s_m2_s_rad": s,
            "m0": m.m0,
            "m1": m.m1,
            "m2": m.m2,
            "hm0_m": m.significant_height_m(),
            "t1_s": m.mean_period_s(),
            "tz_s": m.zero_crossing_period_s(),
            "peak_frequency_rad_s": spectrum.peak_frequency(),
        });
        writeln!(out, "{v}")?;
    } else {
        writeln!(out, "{:>12} {:>14}", "omega_rad_s", "S_m2_s_rad")?;
        for (w, v) in omega.iter().zip(&s) {
            writeln!(out, "{w:12.4} {v:14.6}")?;
        }
        writeln!(
            out,
            "m0 = {:.6} m², m1 = {:.6} m²/s, m2 = {:.6} m²/s², Hm0 = {:.4} m, T1 = {:.3} s, Tz = {:.3} s",
            m.m0,
            m.m1,
            m.m2,
            m.significant_height_m(),
            m.mean_period_s(),
            m.zero_crossing_period_s()
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn run_drift_table(a: &DriftTableArgs) -> Result<ExitCode> {
    let ship = shipfile::load(&a.ship)?;
    let Some(drift) = &ship.drift else {
        bail!("ship file `{}` has no [drift] section", a.ship.display());
    };
    let comment = format!(
        "weatherly {} mean wave drift table of {} ({}), source: {}",
        env!("CARGO_PKG_VERSION"),
        ship.name,
        a.ship.display(),
        drift.source
    );
    shipfile::drift_csv::write(&a.out, &drift.table, &comment)?;
    eprintln!(
        "wrote {} ({} speeds × {} headings × {} frequencies)",
        a.out.display(),
        drift.table.speeds_mps.len(),
        drift.table.headings_rad.len(),
        drift.table.omegas_rad_s.len()
    );
    Ok(ExitCode::SUCCESS)
}

fn run_fit_hull(a: &FitHullArgs) -> Result<ExitCode> {
    let ship = shipfile::load(&a.ship)?;
    let crate::physics::hull::Hull::Mmg(hull) = &ship.hull else {
        bail!(
            "ship file `{}`: `fit hull` fits the MMG polynomials; its [hull] is not model = \"mmg\"",
            a.ship.display()
        );
    };
    let mut points = vec![];
    let mut sources = vec![];
    for path in &a.tests {
        let (p, _) = fit::captive_csv::read(path, ship.lpp_m, ship.draught_m)?;
        sources.push(path.display().to_string());
        points.extend(p.into_iter().filter(|p| !a.exclude_kind.contains(&p.kind)));
    }
    let fits = fit::fit_hull(&points)?;
    // The fit sees total hydrodynamic loads; weatherly's MMG hull adds the added-mass terms
    // m_y v r (X) and −m_x u r (Y) itself, so the written X'_vr and Y'_r exclude them.
    let half_rho_l2d = 0.5 * ship.density_kg_m3 * ship.lpp_m * ship.lpp_m * ship.draught_m;
    let (mx, my) = (
        hull.added_mass_surge_kg / half_rho_l2d,
        hull.added_mass_sway_kg / half_rho_l2d,
    );
    let ship_value = |c: &fit::Coefficient| -> Option<f64> {
        let v = c.value?;
        Some(match c.name.as_str() {
            "x_vr" => v - my,
            "y_r" => v + mx,
            _ => v,
        })
    };
    let mut out = std::io::stdout().lock();
    if a.json {
        let comps: Vec<Value> = fits
            .iter()
            .map(|f| {
                json!({
                    "component": f.component.prefix(),
                    "points": f.points,
                    "rms_residual": f.rms_residual,
                    "coefficients": f.coefficients.iter().map(|c| json!({
                        "name": c.name,
                        "value": c.value,
                        "standard_error": c.standard_error,
                        "ship_file_value": ship_value(c),
                    })).collect::<Vec<_>>(),
                    "residuals": f.residuals.iter().map(|(i, r)| json!({"point": i, "residual": r})).collect::<Vec<_>>(),
                })
            })
            .collect();
        writeln!(
            out,
            "{}",
            json!({"basis": "mmg_ld", "tests": sources, "points": points.len(), "fits": comps})
        )?;
    } else {
        writeln!(
            out,
            "Hull derivatives on the MMG L·d basis from {} test points ({})",
            points.len(),
            sources.join(", ")
        )?;
        for f in &fits {
            writeln!(
                out,
                "\n{}' ({} points, rms residual {:.3e})",
                f.component.prefix().to_uppercase(),
                f.points,
                f.rms_residual
            )?;
            writeln!(
                out,
                "  {:<8} {:>12} {:>12} {:>14}",
                "term", "value", "std error", "in ship file"
            )?;
            for c in &f.coefficients {
                match (c.value, c.standard_error) {
                    (Some(v), Some(se)) => writeln!(
                        out,
                        "  {:<8} {v:>12.5} {se:>12.5} {:>14.5}",
                        c.name,
                        ship_value(c).unwrap_or(v)
                    )?,
                    _ => writeln!(
                        out,
                        "  {:<8} {:>12} (no test excites this term)",
                        c.name, "—"
                    )?,
                }
            }
            write!(out, "  residuals:")?;
            for (i, r) in &f.residuals {
                write!(out, " #{i}:{r:+.2e}")?;
            }
            writeln!(out)?;
        }
        if let Some(x0) = fits
            .iter()
            .find(|f| f.component == fit::Component::Surge)
            .and_then(|f| f.coefficients[0].value)
        {
            writeln!(
                out,
                "\nX'_0 = {x0:.5}: R'_0 = {:.5} at the test speed (not written: resistance is the [resistance] section's)",
                -x0
            )?;
        }
    }
    if let Some(path) = &a.write {
        let text = std::fs::read_to_string(&a.ship)
            .map_err(|e| anyhow::anyhow!("cannot read `{}`: {e}", a.ship.display()))?;
        let mut values = vec![];
        for f in &fits {
            for c in &f.coefficients {
                if c.name == "x_0" || c.name.starts_with("k_") {
                    continue;
                }
                if let (Some(v), Some(se)) = (ship_value(c), c.standard_error) {
                    values.push((c.name.clone(), v, se));
                }
            }
        }
        let edited = replace_hull_keys(&text, &values, &sources.join(", "))
            .map_err(|e| anyhow::anyhow!("ship file `{}`: {e}", a.ship.display()))?;
        // The written file must itself be a valid ship file.
        shipfile::parse_and_resolve(&edited, path)?;
        crate::output::write_text_atomic(path, &edited)
            .map_err(|e| anyhow::anyhow!("cannot write `{}`: {e}", path.display()))?;
        eprintln!("wrote {} ({} coefficients)", path.display(), values.len());
    }
    Ok(ExitCode::SUCCESS)
}

/// Replaces `key = value` lines of the `[hull]` section, keeping everything else.
fn replace_hull_keys(
    text: &str,
    values: &[(String, f64, f64)],
    source: &str,
) -> Result<String, String> {
    let mut section = String::new();
    let mut done = vec![false; values.len()];
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let trimmed = line.trim();
        if trimmed.starts_with('[') {
            section = trimmed
                .trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string();
        }
        let key = trimmed.split('=').next().unwrap_or("").trim();
        match values
            .iter()
            .position(|(k, _, _)| section == "hull" && trimmed.contains('=') && k == key)
        {
            Some(i) => {
                let (k, v, se) = &values[i];
                out.push_str(&format!(
                    "{k} = {v:.6}  # fitted: ±{se:.2e} (weatherly fit hull, {source})\n"
                ));
                done[i] = true;
            }
            None => {
                out.push_str(line);
                out.push('\n');
            }
        }
    }
    if let Some(i) = done.iter().position(|d| !d) {
        return Err(format!(
            "no `{}` key in its [hull] section to replace",
            values[i].0
        ));
    }
    Ok(out)
}

fn run_grid(a: &GridArgs) -> Result<ExitCode> {
    for (name, v) in [("fine", a.fine), ("medium", a.medium), ("coarse", a.coarse)] {
        check_flag(name, v, -1e300, 1e300)?;
    }
    let r = check_flag("refinement-ratio", a.refinement_ratio, 1.0 + 1e-9, 100.0)?;
    let p_est = check_flag("order-estimate", a.order_estimate, 0.1, 10.0)?;
    let g = fit::grid_uncertainty(a.fine, a.medium, a.coarse, r, p_est);
    let class = match g.class {
        fit::ConvergenceClass::Monotonic => "monotonic",
        fit::ConvergenceClass::Oscillatory => "oscillatory",
        fit::ConvergenceClass::Divergent => "divergent",
    };
    let mut out = std::io::stdout().lock();
    if a.json {
        writeln!(
            out,
            "{}",
            json!({
                "convergence_ratio": g.convergence_ratio,
                "class": class,
                "order": g.order,
                "richardson_error": g.richardson_error,
                "correction_factor": g.correction_factor,
                "corrected_solution": g.corrected_solution,
                "uncertainty": g.uncertainty,
            })
        )?;
    } else {
        let f = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x:.6e}"));
        writeln!(out, "convergence ratio R_G   {}", f(g.convergence_ratio))?;
        writeln!(out, "class                   {class}")?;
        writeln!(out, "order p_G               {}", f(g.order))?;
        writeln!(out, "Richardson error δ_RE   {}", f(g.richardson_error))?;
        writeln!(out, "correction factor C_G   {}", f(g.correction_factor))?;
        writeln!(out, "corrected solution S_C  {}", f(g.corrected_solution))?;
        writeln!(
            out,
            "grid uncertainty U_G    {}{}",
            f(g.uncertainty),
            if g.class == fit::ConvergenceClass::Divergent {
                " (no estimate for a divergent study)"
            } else {
                ""
            }
        )?;
    }
    Ok(ExitCode::SUCCESS)
}

fn run_level1(a: &Level1Args) -> Result<ExitCode> {
    use crate::rules::level1::{Level1ShipType, assess};
    let ship = shipfile::load(&a.ship)?;
    let file = a.ship.display();
    let r = &ship.rating;
    let kind = match r.ship_type.as_deref() {
        Some(name) if let Some(kind) = Level1ShipType::from_ship_type(name) => kind,
        Some(other) => bail!(
            "ship file `{file}`: ship.ship_type = \"{other}\": the Level 1 minimum power lines exist only for tanker, bulk_carrier and combination_carrier"
        ),
        None => bail!("ship file `{file}`: Level 1 needs ship.ship_type"),
    };
    let dwt = r
        .deadweight_t
        .ok_or_else(|| anyhow::anyhow!("ship file `{file}`: Level 1 needs ship.deadweight_t"))?;
    let mcr = ship
        .engine
        .as_ref()
        .map(|e| e.mcr_w / 1e3)
        .ok_or_else(|| anyhow::anyhow!("ship file `{file}`: Level 1 needs [engine] mcr_kw"))?;
    let result = assess(kind, dwt, mcr);
    let mut out = std::io::stdout().lock();
    if a.json {
        writeln!(
            out,
            "{}",
            json!({
                "ship": ship.name,
                "ship_type": r.ship_type,
                "deadweight_t": dwt,
                "required_power_kw": result.required_power_kw,
                "available_power_kw": result.available_power_kw,
                "pass": result.pass,
                "line_a_kw_per_t": result.line.a_kw_per_t,
                "line_b_kw": result.line.b_kw,
                "rule": "MEPC.232(65) as amended (MEPC.255(67), MEPC.262(68)), minimum power lines",
            })
        )?;
    } else {
        writeln!(
            out,
            "IMO Level 1 minimum power line, {}: {:.4} kW/t × {dwt:.0} t + {:.1} kW = {:.0} kW required; installed MCR {mcr:.0} kW: {}",
            ship.name,
            result.line.a_kw_per_t,
            result.line.b_kw,
            result.required_power_kw,
            if result.pass { "PASS" } else { "FAIL" }
        )?;
    }
    Ok(if result.pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn run_level2(a: &Level1Args) -> Result<ExitCode> {
    use crate::rules::level2::{Level2Config, assess};
    let ship = shipfile::load(&a.ship)?;
    let file = a.ship.display();
    // The engine with its envelope line and any EPL, simulated or not.
    let engine = ship.engine.as_ref().ok_or_else(|| {
        anyhow::anyhow!("ship file `{file}`: Level 2 needs [engine] mcr_kw and rated_rpm")
    })?;
    let result = assess(&ship, engine, &Level2Config::default())
        .map_err(|e| anyhow::anyhow!("ship file `{file}`: Level 2: {e}"))?;
    let mut out = std::io::stdout().lock();
    if a.json {
        writeln!(out, "{}", serde_json::to_string(&result)?)?;
    } else {
        writeln!(
            out,
            "IMO Level 2 (Rev.3 minimum power assessment), {}: {:.0} kW required at {:.1} rpm \
             (Tp {:.1} s, {:.0} deg off the bow; resistance {:.0} kN), {:.0} kW available at that \
             speed: {}",
            ship.name,
            result.required_power_kw,
            result.propeller_rpm,
            result.tp_s,
            result.heading_off_bow_deg,
            result.resistance.total_kn,
            result.available_power_kw,
            if result.pass { "PASS" } else { "FAIL" }
        )?;
    }
    Ok(if result.pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn run_scenario(cmd: &ScenarioCommand) -> Result<ExitCode> {
    use crate::scenario::{self, Propulsion, Scenario};
    let c = match cmd {
        ScenarioCommand::Advance(a) => &a.common,
        ScenarioCommand::Escape(a) => &a.common,
        ScenarioCommand::CourseKeeping(a) => &a.common,
    };
    let (ship, ship_label) = load_ship(c.ship.as_deref())?;
    let angle =
        |name: &str, v: f64| -> Result<f64> { Ok(deg_to_rad(check_flag(name, v, -180.0, 180.0)?)) };
    let mut s = match cmd {
        ScenarioCommand::Advance(a) => {
            Scenario::advance_into_weather(&ship, angle("off-bow-deg", a.off_bow_deg)?)
        }
        ScenarioCommand::Escape(a) => {
            let mut s = Scenario::escape(
                &ship,
                angle("initial-on-bow-deg", a.initial_on_bow_deg)?,
                angle("target-on-bow-deg", a.target_on_bow_deg)?,
            );
            s.criteria.max_turn_time_s = Some(check_flag(
                "max-turn-time-s",
                a.max_turn_time_s,
                1.0,
                1.0e6,
            )?);
            s
        }
        ScenarioCommand::CourseKeeping(a) => {
            Scenario::course_keeping(&ship, angle("on-bow-deg", a.on_bow_deg)?)
        }
    };
    s.initial_speed_mps = knots_to_mps(check_quantity(
        "speed-kn",
        c.speed_kn,
        ranges::SHIP_SPEED_KN,
    )?);
    s.duration_s = check_quantity("duration-s", c.duration_s, ranges::DURATION_S)?;
    s.criteria.window_s = check_flag("window-s", c.window_s, 1.0, s.duration_s)?;
    if let Some(v) = c.min_speed_kn {
        s.criteria.min_speed_mps = knots_to_mps(check_quantity(
            "min-speed-kn",
            v,
            ranges::SPEED_THRESHOLD_KN,
        )?);
    }
    s.criteria.max_heading_error_rad = deg_to_rad(check_flag(
        "max-heading-error-deg",
        c.max_heading_error_deg,
        0.0,
        180.0,
    )?);
    s.criteria.max_mean_rudder_rad = deg_to_rad(check_flag(
        "max-mean-rudder-deg",
        c.max_mean_rudder_deg,
        0.0,
        90.0,
    )?);
    s.integrator = IntegratorChoice::Adaptive {
        rtol: check_flag("rtol", c.rtol, 1e-13, 1e-2)?,
        max_step_s: DEFAULT_MAX_STEP_S,
    };
    check_flag("output-step-s", c.output.output_step_s, 1e-3, 1e4)?;
    let gains = &mut s.autopilot;
    if let Some(k) = c.autopilot_kp {
        gains.proportional = check_flag("autopilot-kp", k, 0.0, 100.0)?;
    }
    if let Some(k) = c.autopilot_ki {
        gains.integral = check_flag("autopilot-ki", k, 0.0, 10.0)?;
    }
    if let Some(k) = c.autopilot_kd {
        gains.derivative = check_flag("autopilot-kd", k, 0.0, 1.0e4)?;
    }
    if let Some(dt) = c.autopilot_sample_s {
        gains.sample_s = check_flag("autopilot-sample-s", dt, 0.01, 60.0)?;
    }
    if let Some(rpm) = c.propeller_rpm {
        s.propulsion = Propulsion::Rate(rpm_to_rps(check_flag("propeller-rpm", rpm, 0.0, 3000.0)?));
    }
    let commanded = s
        .commanded_rate_rps(&ship)
        .map_err(|why| anyhow::anyhow!("{ship_label}: {why}"))?;
    let (weather, env_label, from) = match &c.env {
        None => (Weather::calm(), "calm".to_string(), 0.0),
        Some(path) => {
            let env = envfile::load(path)?;
            (
                env.weather_for(&ship, c.run, s.duration_s)?,
                path.display().to_string(),
                env.weather_from_rad(),
            )
        }
    };
    let result = scenario::run(&ship, &weather, from, &s, commanded);
    let o = &result.outcome;
    let json_out = json!({
        "scenario": s.kind,
        "ship": ship.name,
        "ship_file": ship_label,
        "environment": env_label,
        "run_index": c.run,
        "weather_from_deg": rad_to_deg(from),
        "initial_heading_deg": rad_to_deg(result.initial_heading_rad),
        "target_heading_deg": rad_to_deg(result.target_heading_rad),
        "initial_speed_kn": mps_to_knots(s.initial_speed_mps),
        "initial_propeller_rpm": rps_to_rpm(result.initial_rate_rps),
        "commanded_propeller_rpm": rps_to_rpm(commanded),
        "pass": o.pass,
        "status": o.status,
        "failed": o.failed,
        "speed_kn": mps_to_knots(o.speed_mps),
        "required_speed_kn": mps_to_knots(s.criteria.min_speed_mps),
        "mean_headway_kn": mps_to_knots(o.mean_headway_mps),
        "min_headway_kn": mps_to_knots(o.min_headway_mps),
        "speed_made_good_kn": mps_to_knots(o.speed_made_good_mps),
        "max_heading_error_deg": rad_to_deg(o.max_heading_error_rad),
        "mean_abs_rudder_deg": rad_to_deg(o.mean_abs_rudder_rad),
        "max_abs_rudder_deg": rad_to_deg(o.max_abs_rudder_rad),
        "time_to_turn_s": o.time_to_turn_s,
        "max_engine_load": o.max_engine_load,
        "max_torque_utilisation": o.max_torque_utilisation,
        "margins": {
            "speed_kn": mps_to_knots(o.margins.speed_mps),
            "heading_deg": rad_to_deg(o.margins.heading_rad),
            "mean_rudder_deg": rad_to_deg(o.margins.mean_rudder_rad),
            "peak_rudder_deg": rad_to_deg(o.margins.peak_rudder_rad),
            "turn_time_s": o.margins.turn_time_s.map(|t| if t.is_finite() { json!(t) } else { Value::Null }),
        },
        "steps": result.trajectory.samples.len() - 1,
        "simulated_s": result.trajectory.end_time(),
    });
    if let Some(path) = &c.output.out {
        write_timeseries(
            path,
            &ship,
            &weather,
            &result.trajectory,
            c.output.output_step_s,
            ("scenario", &json_out["scenario"].to_string()),
            (&ship_label, &env_label),
            &json_out,
        )?;
    }
    let mut stdout = std::io::stdout().lock();
    if c.output.json {
        writeln!(stdout, "{json_out}")?;
    } else {
        writeln!(
            stdout,
            "{kind:?}, {ship}: from {v0:.1} kn, heading {h0:.0} -> {h1:.0} deg (weather from {from:.0} deg), commanded {rpm:.1} rpm\n\
             speed            {speed:8.2} kn (required {req:.2} kn; headway mean {hw:.2}, min {hmin:.2} kn)\n\
             heading error    {err:8.2} deg (max in the last {win:.0} s)\n\
             rudder           {mr:8.2} deg mean, {pr:.2} deg peak\n\
             time to turn     {turn}\n\
             engine           {load}\n\
             verdict          {verdict}",
            kind = s.kind,
            ship = ship.name,
            v0 = mps_to_knots(s.initial_speed_mps),
            h0 = rad_to_deg(result.initial_heading_rad),
            h1 = rad_to_deg(result.target_heading_rad),
            from = rad_to_deg(from),
            rpm = rps_to_rpm(commanded),
            speed = mps_to_knots(o.speed_mps),
            req = mps_to_knots(s.criteria.min_speed_mps),
            hw = mps_to_knots(o.mean_headway_mps),
            hmin = mps_to_knots(o.min_headway_mps),
            err = rad_to_deg(o.max_heading_error_rad),
            win = s.criteria.window_s,
            mr = rad_to_deg(o.mean_abs_rudder_rad),
            pr = rad_to_deg(o.max_abs_rudder_rad),
            turn = fmt_time(o.time_to_turn_s),
            load = o
                .max_engine_load
                .map_or("not simulated".to_string(), |l| format!(
                    "peak {:.1} % MCR",
                    100.0 * l
                )),
            verdict = if o.pass {
                "PASS".to_string()
            } else {
                format!("FAIL ({})", o.failed.join(", "))
            },
        )?;
    }
    Ok(match o.status {
        "ok" => ExitCode::SUCCESS,
        _ => ExitCode::from(1),
    })
}
