//! `[environment]`: the sea-state model, spectrum, spreading, wind, gusts and drift loads.

use super::check::Ctx;
use super::digest::Fnv1a;
use super::embedded::FileSource;
use super::{
    EnvironmentModel, SampledInput, SeaModel, SpectrumShape, SpreadingFamily, StudyError, Variant,
    WindSpeedModel,
};
use crate::environment::gust::GustSpectrum;
use crate::environment::scatter::ScatterDiagram;
use crate::physics::waves::DriftMode;
use crate::study::distribution::Distribution;
use crate::study::raw::RawEnvironment;
use crate::units::MPS_PER_KNOT;

pub(super) fn resolve_environment(
    e: &RawEnvironment,
    ctx: &Ctx,
    files: &FileSource,
    digest: &mut Fnv1a,
) -> Result<EnvironmentModel, StudyError> {
    let model = e.model.as_str();
    let not_for = |key: &str, present: bool| -> Result<(), StudyError> {
        if present {
            Err(ctx.invalid(
                &format!("environment.{key}"),
                "(given)",
                &format!("is not used by model = \"{model}\""),
            ))
        } else {
            Ok(())
        }
    };
    let deg = std::f64::consts::PI / 180.0;
    let sea = match model {
        "imo_adverse" => {
            not_for("hs_m", e.hs_m.is_some())?;
            not_for("table", e.table.is_some())?;
            not_for("hs_min_m", e.hs_min_m.is_some())?;
            not_for("hs_max_m", e.hs_max_m.is_some())?;
            let tp = match &e.tp_s {
                Some(d) => ctx.dist("environment.tp_s", d, 1.0, 40.0)?,
                // Rev.3: T_p from 7.0 to 15.0 s (regulation.md §1.4).
                None => Distribution::Uniform {
                    min: 7.0,
                    max: 15.0,
                },
            };
            SeaModel::ImoAdverse {
                tp_s: SampledInput::si(tp, (1.0, 40.0)),
            }
        }
        "scatter" => {
            not_for("hs_m", e.hs_m.is_some())?;
            not_for("tp_s", e.tp_s.is_some())?;
            let table = e.table.as_deref().unwrap_or("iacs-rec34-north-atlantic");
            let diagram = if table == "iacs-rec34-north-atlantic" {
                ScatterDiagram::iacs_rec34_north_atlantic()
            } else {
                let (text, p) = files.read(table).map_err(|err| {
                    ctx.invalid(
                        "environment.table",
                        table,
                        &format!("cannot read the table: {err}"),
                    )
                })?;
                digest.add(text.as_bytes());
                ScatterDiagram::parse(&text, &p.display().to_string())
                    .map_err(|m| ctx.invalid("environment.table", table, &m))?
            };
            let lo = ctx.range("environment.hs_min_m", e.hs_min_m.unwrap_or(0.0), 0.0, 30.0)?;
            let hi = ctx.range(
                "environment.hs_max_m",
                e.hs_max_m.unwrap_or(30.0),
                0.0,
                30.0,
            )?;
            if lo >= hi {
                return Err(ctx.invalid(
                    "environment.hs_min_m",
                    lo,
                    &format!("must be below hs_max_m = {hi}"),
                ));
            }
            let diagram = if e.hs_min_m.is_some() || e.hs_max_m.is_some() {
                diagram
                    .conditioned(lo, hi)
                    .map_err(|m| ctx.invalid("environment.hs_min_m", lo, &m))?
            } else {
                diagram
            };
            SeaModel::Scatter {
                diagram,
                name: table.to_string(),
            }
        }
        "distributions" => {
            not_for("table", e.table.is_some())?;
            not_for("hs_min_m", e.hs_min_m.is_some())?;
            not_for("hs_max_m", e.hs_max_m.is_some())?;
            let hs = e.hs_m.as_ref().ok_or_else(|| {
                ctx.invalid(
                    "environment.hs_m",
                    "(missing)",
                    "model = \"distributions\" needs hs_m",
                )
            })?;
            let tp = e.tp_s.as_ref().ok_or_else(|| {
                ctx.invalid(
                    "environment.tp_s",
                    "(missing)",
                    "model = \"distributions\" needs tp_s",
                )
            })?;
            let hs = ctx.dist("environment.hs_m", hs, 1e-3, 30.0)?;
            let tp = ctx.dist("environment.tp_s", tp, 1.0, 40.0)?;
            SeaModel::Distributions {
                hs_m: SampledInput::si(hs, (1e-3, 30.0)),
                tp_s: SampledInput::si(tp, (1.0, 40.0)),
            }
        }
        other => {
            return Err(ctx.invalid(
                "environment.model",
                format!("\"{other}\""),
                "one of \"imo_adverse\", \"scatter\", \"distributions\"",
            ));
        }
    };
    let spectrum = match e.spectrum.as_deref() {
        None if model == "scatter" => SpectrumShape::PiersonMoskowitz,
        None | Some("jonswap") => SpectrumShape::Jonswap,
        Some("pierson_moskowitz") => SpectrumShape::PiersonMoskowitz,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.spectrum",
                format!("\"{other}\""),
                "\"jonswap\" or \"pierson_moskowitz\"",
            ));
        }
    };
    if spectrum == SpectrumShape::PiersonMoskowitz {
        not_for(
            "gamma (with spectrum = \"pierson_moskowitz\")",
            e.gamma.is_some(),
        )?;
    }
    let gamma = ctx.input("environment.gamma", e.gamma.as_ref(), 3.3, (1.0, 10.0), 1.0)?;
    let spreading = match e.spreading.as_deref() {
        None | Some("cos_n") => SpreadingFamily::CosN,
        Some("cos_2s") => SpreadingFamily::Cos2s,
        Some("long_crested") => SpreadingFamily::LongCrested,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.spreading",
                format!("\"{other}\""),
                "\"cos_n\", \"cos_2s\" or \"long_crested\"",
            ));
        }
    };
    let default_exponent = if spreading == SpreadingFamily::Cos2s {
        1.0
    } else {
        2.0
    };
    if spreading == SpreadingFamily::LongCrested {
        not_for(
            "spreading_exponent (long-crested)",
            e.spreading_exponent.is_some(),
        )?;
    }
    let spreading_exponent = ctx.input(
        "environment.spreading_exponent",
        e.spreading_exponent.as_ref(),
        default_exponent,
        (0.1, 100.0),
        1.0,
    )?;
    let wave_from_rad = ctx.input(
        "environment.wave_from_deg",
        e.wave_from_deg.as_ref(),
        0.0,
        (-720.0, 720.0),
        deg,
    )?;
    let wind_speed = match (
        &e.wind_speed_mps,
        &e.wind_speed_kn,
        e.wind_speed_from.as_deref(),
    ) {
        (None, None, None) if model == "imo_adverse" => WindSpeedModel::ImoAdverse,
        (None, None, None) => {
            return Err(ctx.invalid(
                "environment.wind_speed_mps",
                "(missing)",
                "give wind_speed_mps, wind_speed_kn or wind_speed_from = \"pierson_moskowitz\" (or 0 for no wind)",
            ));
        }
        (Some(d), None, None) => WindSpeedModel::Sampled(ctx.input(
            "environment.wind_speed_mps",
            Some(d),
            0.0,
            (0.0, 80.0),
            1.0,
        )?),
        (None, Some(d), None) => WindSpeedModel::Sampled(ctx.input(
            "environment.wind_speed_kn",
            Some(d),
            0.0,
            (0.0, 155.0),
            MPS_PER_KNOT,
        )?),
        (None, None, Some("pierson_moskowitz")) => WindSpeedModel::PiersonMoskowitz,
        (None, None, Some("imo_adverse")) => WindSpeedModel::ImoAdverse,
        (None, None, Some(other)) => {
            return Err(ctx.invalid(
                "environment.wind_speed_from",
                format!("\"{other}\""),
                "\"pierson_moskowitz\" or \"imo_adverse\"",
            ));
        }
        _ => {
            return Err(ctx.invalid(
                "environment.wind_speed_mps",
                "(several)",
                "give only one of wind_speed_mps, wind_speed_kn and wind_speed_from",
            ));
        }
    };
    let wind_relative_rad = ctx.input(
        "environment.wind_relative_deg",
        e.wind_relative_deg.as_ref(),
        0.0,
        (-360.0, 360.0),
        deg,
    )?;
    let gust = match e.gust.as_deref() {
        None | Some("npd") => GustSpectrum::Npd,
        // κ = 0.005, the open-sea surface drag coefficient environment files use too.
        Some("davenport") => GustSpectrum::Davenport {
            surface_drag_coefficient_kappa: 0.005,
        },
        Some("none") => GustSpectrum::None,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.gust",
                format!("\"{other}\""),
                "\"npd\", \"davenport\" or \"none\"",
            ));
        }
    };
    let components = e.components.unwrap_or(200);
    if !(1..=5000).contains(&components) {
        return Err(ctx.invalid("environment.components", components, "must be in [1, 5000]"));
    }
    let gust_components = e.gust_components.unwrap_or(200);
    if !(1..=5000).contains(&gust_components) {
        return Err(ctx.invalid(
            "environment.gust_components",
            gust_components,
            "must be in [1, 5000]",
        ));
    }
    let drift = match e.drift.as_deref() {
        None | Some("newman") => DriftMode::Newman,
        Some("mean") => DriftMode::Mean,
        Some("qtf") => DriftMode::FullQtf,
        Some(other) => {
            return Err(ctx.invalid(
                "environment.drift",
                format!("\"{other}\""),
                "\"newman\", \"mean\" or \"qtf\"",
            ));
        }
    };
    if drift == DriftMode::FullQtf && spreading != SpreadingFamily::LongCrested {
        return Err(ctx.invalid(
            "environment.drift",
            "\"qtf\"",
            "the full QTF is for long-crested seas only: set spreading = \"long_crested\"",
        ));
    }
    Ok(EnvironmentModel {
        sea,
        spectrum,
        gamma,
        spreading,
        spreading_exponent,
        wave_from_rad,
        wind_speed,
        wind_relative_rad,
        gust,
        components,
        gust_components,
        drift,
    })
}

pub(super) fn check_environment_needs(
    env: &EnvironmentModel,
    variants: &[Variant],
    ctx: &Ctx,
) -> Result<(), StudyError> {
    let windless = matches!(&env.wind_speed, WindSpeedModel::Sampled(s)
        if s.distribution == Distribution::Constant(0.0));
    for v in variants {
        let lacks = |what: &str| {
            ctx.invalid(
                "environment",
                &v.name,
                &format!(
                    "variant `{}`: the ship file `{}` has no {what}",
                    v.name, v.ship_source
                ),
            )
        };
        match &v.ship.drift {
            None => return Err(lacks("[drift] section (wave drift loads)")),
            Some(d) if env.drift == DriftMode::FullQtf && d.qtf.is_none() => {
                return Err(lacks("difference-frequency QTF ([drift] qtf_file)"));
            }
            _ => {}
        }
        if !windless && v.ship.wind.is_none() {
            return Err(lacks("[wind] section (wind loads)"));
        }
    }
    Ok(())
}
