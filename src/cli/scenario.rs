//! `weatherly scenario advance|escape|course-keeping`: one adverse-weather scenario with the
//! engine and the heading autopilot, scored against its criteria.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Subcommand};
use serde_json::{Value, json};

use super::{OutputArgs, check_flag, check_quantity, fmt_time, load_ship, write_timeseries};
use weatherly::config::display::printable;
use weatherly::config::ranges;
use weatherly::envfile;
use weatherly::maneuver::simulate::{DEFAULT_MAX_STEPS, IntegratorChoice};
use weatherly::physics::weather::Weather;
use weatherly::scenario::{SCENARIO_MAX_STEP_S, SCENARIO_RTOL};
use weatherly::units::*;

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
/// Flag names are the study file's scenario keys with dashes (studies/README.md section 7);
/// the older spellings are hidden aliases.
#[derive(Debug, Args)]
pub struct ScenarioCommon {
    /// Ship file (TOML): the hull, propeller, rudder and steering; a simulated `[engine]`
    /// (`mcr_kw`, `rated_rpm` and `shaft_inertia_kg_m2`, with the propeller's K_Q) for full
    /// ahead, else give --propeller-rpm; `[drift]` and `[wind]` for the waves and wind of --env.
    /// Default: the embedded KVLCC2 (studies/ships/kvlcc2.toml).
    #[arg(long)]
    pub ship: Option<PathBuf>,
    /// Environment file (TOML): sea state and wind. Default: calm water and calm air.
    #[arg(long)]
    pub env: Option<PathBuf>,
    /// Run index: the sea and gust realisation derive from (environment seed, run index).
    #[arg(long, alias = "run", default_value_t = 0)]
    pub run_index: u64,
    /// Initial speed straight ahead [kn] (propeller at its calm-water self-propulsion rate).
    #[arg(long, alias = "speed-kn", default_value_t = 5.0)]
    pub initial_speed_kn: f64,
    /// Commanded propeller rate [rpm]. Default: full ahead (the engine's rated rpm).
    #[arg(long)]
    pub propeller_rpm: Option<f64>,
    /// Simulated time [s].
    #[arg(long, default_value_t = 3600.0)]
    pub duration_s: f64,
    /// Required speed [kn]: headway through the water, or for an escape speed made good along
    /// the target heading. Default: 2.0 kn (advance, escape), 0.0 kn (course-keeping).
    #[arg(long)]
    pub min_speed_kn: Option<f64>,
    /// Largest heading error inside the evaluation window [deg].
    #[arg(long, default_value_t = 15.0)]
    pub max_heading_error_deg: f64,
    /// Largest mean |rudder| inside the window [deg].
    #[arg(long, default_value_t = 25.0)]
    pub max_mean_rudder_deg: f64,
    /// Largest |rudder| inside the window [deg]. Default: the ship's steering limit
    /// (`steering.max_angle_deg`, 35 for the KVLCC2).
    #[arg(long)]
    pub max_peak_rudder_deg: Option<f64>,
    /// Heading error at which a turn counts as done [deg]: scored by the escape's
    /// --max-turn-time-s; the other kinds only report the time to turn.
    #[arg(long, default_value_t = 10.0)]
    pub turn_tolerance_deg: f64,
    /// Length of the evaluation window at the end of the run [s]. Default: 1800 s, or half of
    /// --duration-s when that is shorter than 3600 s.
    #[arg(long)]
    pub window_s: Option<f64>,
    /// Autopilot proportional gain K_P [-] (deg rudder per deg heading error). The autopilot
    /// defaults are tuned for the KVLCC2.
    #[arg(long, default_value_t = default_gains().proportional)]
    pub autopilot_kp: f64,
    /// Autopilot integral gain K_I [1/s].
    #[arg(long, alias = "autopilot-ki", default_value_t = default_gains().integral)]
    pub autopilot_ki_per_s: f64,
    /// Autopilot yaw-rate (derivative) gain K_D [s].
    #[arg(long, alias = "autopilot-kd", default_value_t = default_gains().derivative)]
    pub autopilot_kd_s: f64,
    /// Autopilot sample interval [s].
    #[arg(long, default_value_t = default_gains().sample_s)]
    pub autopilot_sample_s: f64,
    /// Relative tolerance of the adaptive integrator [-].
    #[arg(long, default_value_t = SCENARIO_RTOL)]
    pub rtol: f64,
    /// Step budget: accepted plus rejected integrator steps; a run that needs more ends as
    /// failed (exit code 1).
    #[arg(long, default_value_t = DEFAULT_MAX_STEPS)]
    pub max_steps: u64,
    /// Output flags.
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The autopilot gains of a scenario that gives none (its rudder limit is the ship's, set
/// when the scenario is built; only the gains are read here).
fn default_gains() -> weatherly::maneuver::autopilot::AutopilotGains {
    weatherly::scenario::default_autopilot(0.0)
}

/// `scenario advance`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct AdvanceArgs {
    /// Shared flags.
    #[command(flatten)]
    pub common: ScenarioCommon,
    /// Weather on the bow to hold [deg] (0 to 30 in the Rev.3 check).
    #[arg(long, alias = "off-bow-deg", default_value_t = 0.0)]
    pub initial_weather_on_bow_deg: f64,
}

/// `scenario escape`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EscapeArgs {
    /// Shared flags.
    #[command(flatten)]
    pub common: ScenarioCommon,
    /// Weather on the bow at the start [deg] (90 beam, 135 quartering).
    #[arg(long, alias = "initial-on-bow-deg", default_value_t = 90.0)]
    pub initial_weather_on_bow_deg: f64,
    /// Weather on the bow to turn to [deg] (head to bow: 0 to 30).
    #[arg(long, alias = "target-on-bow-deg", default_value_t = 0.0)]
    pub target_weather_on_bow_deg: f64,
    /// Latest time by which the heading must be within --turn-tolerance-deg of the target [s].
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
    #[arg(long, alias = "on-bow-deg", default_value_t = 90.0)]
    pub initial_weather_on_bow_deg: f64,
}

/// Runs `scenario ...`; the exit code is 1 unless the run completed (it diverged or ran out of
/// its step budget).
pub(super) fn run(cmd: &ScenarioCommand) -> Result<ExitCode> {
    use weatherly::scenario::{self, Propulsion, Scenario};
    let c = match cmd {
        ScenarioCommand::Advance(a) => &a.common,
        ScenarioCommand::Escape(a) => &a.common,
        ScenarioCommand::CourseKeeping(a) => &a.common,
    };
    let (ship, ship_label) = load_ship(c.ship.as_deref())?;
    if let Some(out) = &c.output.out {
        let inputs = super::run_inputs(c.ship.as_deref(), c.env.as_deref())?;
        super::refuse_output_over_input("out", out, &inputs)?;
    }
    let angle =
        |name: &str, v: f64| -> Result<f64> { Ok(deg_to_rad(check_flag(name, v, -180.0, 180.0)?)) };
    let mut s = match cmd {
        ScenarioCommand::Advance(a) => Scenario::advance_into_weather(
            &ship,
            angle("initial-weather-on-bow-deg", a.initial_weather_on_bow_deg)?,
        ),
        ScenarioCommand::Escape(a) => {
            let mut s = Scenario::escape(
                &ship,
                angle("initial-weather-on-bow-deg", a.initial_weather_on_bow_deg)?,
                angle("target-weather-on-bow-deg", a.target_weather_on_bow_deg)?,
            );
            s.criteria.max_turn_time_s = Some(check_flag(
                "max-turn-time-s",
                a.max_turn_time_s,
                1.0,
                1.0e6,
            )?);
            s
        }
        ScenarioCommand::CourseKeeping(a) => Scenario::course_keeping(
            &ship,
            angle("initial-weather-on-bow-deg", a.initial_weather_on_bow_deg)?,
        ),
    };
    s.initial_speed_mps = knots_to_mps(check_quantity(
        "initial-speed-kn",
        c.initial_speed_kn,
        ranges::SHIP_SPEED_KN,
    )?);
    s.duration_s = check_quantity("duration-s", c.duration_s, ranges::DURATION_S)?;
    // As a study scenario without `criteria.window_s`: the kind's window (1800 s), at most
    // half the run.
    s.criteria.window_s = match c.window_s {
        Some(w) => check_flag("window-s", w, 1.0, s.duration_s)?,
        None => s.criteria.window_s.min(0.5 * s.duration_s),
    };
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
    if let Some(v) = c.max_peak_rudder_deg {
        s.criteria.max_peak_rudder_rad =
            deg_to_rad(check_flag("max-peak-rudder-deg", v, 0.0, 90.0)?);
    }
    s.criteria.turn_tolerance_rad = deg_to_rad(check_flag(
        "turn-tolerance-deg",
        c.turn_tolerance_deg,
        0.1,
        90.0,
    )?);
    s.integrator = IntegratorChoice::Adaptive {
        rtol: check_quantity("rtol", c.rtol, ranges::RTOL)?,
        max_step_s: SCENARIO_MAX_STEP_S,
    };
    s.max_steps = super::maneuver::check_max_steps(c.max_steps)?;
    check_quantity(
        "timeseries-step-s",
        c.output.timeseries_step_s,
        ranges::TIMESERIES_STEP_S,
    )?;
    let gains = &mut s.autopilot;
    gains.proportional = check_flag("autopilot-kp", c.autopilot_kp, 0.0, 100.0)?;
    gains.integral = check_flag("autopilot-ki-per-s", c.autopilot_ki_per_s, 0.0, 10.0)?;
    gains.derivative = check_flag("autopilot-kd-s", c.autopilot_kd_s, 0.0, 1.0e4)?;
    gains.sample_s = check_flag("autopilot-sample-s", c.autopilot_sample_s, 0.01, 60.0)?;
    if let Some(rpm) = c.propeller_rpm {
        s.propulsion = Propulsion::Rate(rpm_to_rps(check_quantity(
            "propeller-rpm",
            rpm,
            ranges::SHAFT_RPM,
        )?));
    }
    let commanded = s
        .commanded_rate_rps(&ship)
        .map_err(|why| anyhow::anyhow!("{ship_label}: {why}"))?;
    let (weather, env_label, from) = match &c.env {
        None => (Weather::calm(), "calm".to_string(), 0.0),
        Some(path) => {
            let env = envfile::load(path)?;
            (
                env.weather_for(&ship, c.run_index, s.duration_s)?,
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
        "run_index": c.run_index,
        "weather_from_deg": rad_to_deg(from),
        "initial_heading_deg": rad_to_deg(result.initial_heading_rad),
        "target_heading_deg": rad_to_deg(result.target_heading_rad),
        "initial_speed_kn": mps_to_knots(s.initial_speed_mps),
        "initial_propeller_rpm": rps_to_rpm(result.initial_rate_rps),
        "commanded_propeller_rpm": rps_to_rpm(commanded),
        "pass": o.pass,
        "status": o.status,
        "reason": o.reason,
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
        "max_heel_deg": rad_to_deg(o.max_heel_rad),
        "heel_limit_deg": o.heel_limit_rad.map(rad_to_deg),
        "beyond_heel_limit": o.beyond_heel_limit,
        "margins": {
            "speed_kn": mps_to_knots(o.margins.speed_mps),
            "heading_deg": rad_to_deg(o.margins.heading_rad),
            "mean_rudder_deg": rad_to_deg(o.margins.mean_rudder_rad),
            "peak_rudder_deg": rad_to_deg(o.margins.peak_rudder_rad),
            "turn_time_s": o.margins.turn_time_s.map(|t| if t.is_finite() { json!(t) } else { Value::Null }),
        },
        "steps": result.trajectory.samples.len() - 1,
        "max_steps": s.max_steps,
        "simulated_s": result.trajectory.end_time(),
    });
    if let Some(path) = &c.output.out {
        write_timeseries(
            path,
            &ship,
            &weather,
            &result.trajectory,
            c.output.timeseries_step_s,
            ("scenario", &json_out["scenario"].to_string()),
            (&ship_label, &env_label),
            &json_out,
        )?;
    }
    let mut stdout = std::io::stdout().lock();
    if c.output.json {
        writeln!(stdout, "{json_out}")?;
    } else {
        let header = format!(
            "{kind}, {ship}: from {v0:.1} kn, heading {h0:.0} -> {h1:.0} deg (weather from {from:.0} deg), commanded {rpm:.1} rpm",
            // The scenario's word as study files write it (`advance_into_weather`).
            kind = json!(s.kind).as_str().unwrap_or_default(),
            ship = printable(&ship.name),
            v0 = mps_to_knots(s.initial_speed_mps),
            h0 = rad_to_deg(result.initial_heading_rad),
            h1 = rad_to_deg(result.target_heading_rad),
            from = rad_to_deg(from),
            rpm = rps_to_rpm(commanded),
        );
        print_summary(&mut stdout, &header, &s, o)?;
    }
    Ok(match o.status {
        "ok" => ExitCode::SUCCESS,
        _ => ExitCode::from(1),
    })
}

/// The text summary of a scenario run under its `header` line.
fn print_summary(
    stdout: &mut impl Write,
    header: &str,
    s: &weatherly::scenario::Scenario,
    o: &weatherly::scenario::Outcome,
) -> std::io::Result<()> {
    if let Some(why) = &o.reason {
        // No measures: what the run recorded before it stopped says nothing about them.
        writeln!(
            stdout,
            "{header}\n\
             status           {status}\n\
             measures         no measures: the run did not complete (--out still writes the time series up to then)\n\
             verdict          FAIL ({failed})",
            status = match o.status {
                "diverged" => format!("DIVERGED {why}"),
                other => format!("{}: {why}", other.to_uppercase()),
            },
            failed = o.failed.join(", "),
        )
    } else {
        writeln!(
            stdout,
            "{header}\n\
             speed            {speed:8.2} kn (required {req:.2} kn; headway mean {hw:.2}, min {hmin:.2} kn)\n\
             heading error    {err:8.2} deg (max in the last {win:.0} s)\n\
             rudder           {mr:8.2} deg mean, {pr:.2} deg peak\n\
             time to turn     {turn}\n\
             engine           {load}\n\
             heel             {heel}\n\
             verdict          {verdict}",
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
            heel = match o.heel_limit_rad {
                None => "not simulated".to_string(),
                Some(limit) => format!(
                    "{:.1} deg max (validity limit {:.1} deg{})",
                    rad_to_deg(o.max_heel_rad),
                    rad_to_deg(limit),
                    if o.beyond_heel_limit {
                        ": BEYOND the limit, the run does not pass"
                    } else {
                        ""
                    }
                ),
            },
            verdict = if o.pass {
                "PASS".to_string()
            } else {
                format!("FAIL ({})", o.failed.join(", "))
            },
        )
    }
}
