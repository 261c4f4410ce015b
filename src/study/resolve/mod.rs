//! Resolution of a raw study file into the validated SI [`Study`] that the runner sees.
//!
//! Every check names the file, the key, the value and what is allowed; nothing is written
//! before a study resolves. Ship files are resolved here, once per variant, with the
//! variant's overrides merged in, so a bad override is reported like a bad ship file.
//!
//! [`types`] holds the resolved study, [`embedded`] the compiled-in files, [`digest`] the input
//! digest; one file per section of the study file does the resolving.

use std::path::Path;

use super::raw::RawStudy;

mod assessment;
mod check;
mod digest;
mod embedded;
mod environment;
mod overrides;
mod sampling;
mod scenarios;
mod types;
mod variants;

pub(crate) use assessment::CaseMatrix;
pub(crate) use digest::Fnv1a;
pub use embedded::{EMBEDDED_DEFAULT_STUDY, EMBEDDED_SHIPS, FileSource};
pub use overrides::{MAX_SEED, RunOverrides};
pub use sampling::{MAX_PART_ROWS, MAX_PARTS, MAX_SIMULATIONS, StudyCost};
pub use types::*;

use crate::config::{Check, FileKind};
use crate::output::names;

/// Everything that can be wrong with a study file: the one input-file error.
pub(crate) use crate::config::FileError;

/// Bisection steps are at most this many (2^20 grid cells is far below any useful MCR
/// resolution).
const MAX_SEARCH_STEPS: u32 = 20;

/// Reads and resolves a study file.
pub fn load(path: &Path) -> Result<Study, FileError> {
    load_with(path, &RunOverrides::NONE)
}

/// Reads and resolves a study file with the command line's overrides (`--runs`, `--seed`).
pub fn load_with(path: &Path, overrides: &RunOverrides) -> Result<Study, FileError> {
    let text = Check::new(FileKind::Study, path).read()?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    resolve_text_with(&text, path, &FileSource::Disk(base), overrides)
}

/// The embedded default study.
pub fn embedded_default() -> Result<Study, FileError> {
    embedded_default_with(&RunOverrides::NONE)
}

/// The embedded default study with the command line's overrides.
pub fn embedded_default_with(overrides: &RunOverrides) -> Result<Study, FileError> {
    let (name, text) = EMBEDDED_DEFAULT_STUDY;
    resolve_text_with(
        text,
        Path::new(&format!("<embedded {name}>")),
        &FileSource::Embedded,
        overrides,
    )
}

/// Resolves study-file text; `path` names it in messages.
pub fn resolve_text(text: &str, path: &Path, files: &FileSource) -> Result<Study, FileError> {
    resolve_text_with(text, path, files, &RunOverrides::NONE)
}

/// Resolves study-file text with the command line's overrides applied to the parsed file
/// before anything reads it; [`Study::overrides`] keeps those that differ from the file.
pub fn resolve_text_with(
    text: &str,
    path: &Path,
    files: &FileSource,
    given: &RunOverrides,
) -> Result<Study, FileError> {
    let ctx = Check::new(FileKind::Study, path);
    let mut raw: RawStudy = ctx.parse(text)?;
    let worst_case = assessment::assessment_kind(&raw, &ctx)?
        == crate::study::verdict::AssessmentKind::WorstCase;
    let overrides = overrides::apply(&mut raw, &ctx, given, worst_case)?;
    // A worst_case study's case matrix sets the swept keys before anything reads them.
    let (raw, assessment) = assessment::resolve_assessment(&raw, &ctx)?;
    if let Some(m) = &assessment.case_matrix {
        overrides::check_worst_case_runs(&ctx, given, m.cells(), m.replicates)?;
    }
    let mut digest = Fnv1a::default();
    digest.add(text.as_bytes());
    overrides.add_to(&mut digest);

    let name = match &raw.name {
        Some(n) => n.clone(),
        // `<embedded x.toml>` or `dir/x.toml`: the file name without `.toml`.
        None => path
            .to_string_lossy()
            .trim_start_matches("<embedded ")
            .trim_end_matches('>')
            .rsplit('/')
            .next()
            .unwrap_or("study")
            .trim_end_matches(".toml")
            .to_string(),
    };
    check_name(&ctx, "name", &name)?;

    let sampling_power = raw.power_search.as_ref();
    let variants = variants::resolve_variants(&raw, &ctx, files, &mut digest, sampling_power)?;
    let environment = environment::resolve_environment(&raw.environment, &ctx, files, &mut digest)?;
    if raw.scenarios.is_empty() {
        return Err(ctx.invalid("scenarios", "[]", "give at least one [[scenarios]]"));
    }
    let mut scenarios: Vec<StudyScenario> = Vec::new();
    for (i, s) in raw.scenarios.iter().enumerate() {
        let sc = scenarios::resolve_scenario(s, i, &ctx, &variants)?;
        check_unique_name(
            &ctx,
            &format!("scenarios[{i}].name"),
            "scenario",
            &sc.name,
            scenarios.iter().map(|o| o.name.as_str()),
        )?;
        scenarios.push(sc);
    }
    // `<variant>-<scenario>` names a report figure (and, with the run, a time series): two
    // pairs that join to the same text would share one file, the second replacing the first.
    let mut joined: std::collections::HashMap<String, (&str, &str)> =
        std::collections::HashMap::new();
    for (i, v) in variants.iter().enumerate() {
        for s in &scenarios {
            let name = format!("{}-{}", v.name, s.name);
            if let Some((ov, os)) = joined.get(&name.to_ascii_lowercase()) {
                return Err(ctx.invalid(
                    &format!("variants[{i}].name"),
                    &v.name,
                    format!(
                        "variant `{ov}` with scenario `{os}` and variant `{}` with scenario `{}` \
                         both name the files `{name}`: rename one so that no two \
                         <variant>-<scenario> pairs read the same",
                        v.name, s.name
                    ),
                ));
            }
            joined.insert(name.to_ascii_lowercase(), (&v.name, &s.name));
        }
    }
    environment::check_environment_needs(&environment, &variants, &ctx)?;

    let power_search = match &raw.power_search {
        None => None,
        Some(p) => Some(variants::resolve_search_target(p, &ctx, &variants)?),
    };
    let mut sampling = sampling::resolve_sampling(
        &raw,
        &ctx,
        (variants.len(), &scenarios),
        power_search.as_ref(),
        &overrides,
    )?;
    if let Some(m) = &assessment.case_matrix {
        sampling.sampler = sampling.sampler.clone().with_case_matrix(m.design.clone());
    }
    let output = sampling::resolve_output(&raw, &ctx, sampling.runs.max(), &overrides)?;
    Ok(Study {
        name,
        description: raw.description.clone(),
        text: text.to_string(),
        seed: raw.seed,
        variants,
        environment,
        scenarios,
        sampling,
        power_search,
        output,
        input_digest: digest.hex(),
        assessment,
        overrides,
    })
}

/// Names become folder and file names: keep them to a portable character set.
fn check_name(ctx: &Check, key: &str, name: &str) -> Result<(), FileError> {
    if !names::is_portable_name(name) {
        return Err(ctx.invalid(key, format!("\"{name}\""), names::PORTABLE_NAME_RULE));
    }
    Ok(())
}

/// A `what` name (`variant`, `scenario`) must differ from the `earlier` ones of its kind, also
/// ignoring case: names name files, and the file systems of macOS and Windows ignore case.
fn check_unique_name<'a>(
    ctx: &Check,
    key: &str,
    what: &str,
    name: &str,
    mut earlier: impl Iterator<Item = &'a str>,
) -> Result<(), FileError> {
    let Some(other) = earlier.find(|o| o.eq_ignore_ascii_case(name)) else {
        return Ok(());
    };
    Err(ctx.invalid(
        key,
        name,
        if other == name {
            format!("{what} names must be unique")
        } else {
            format!(
                "{what} names must be unique, also ignoring case (this one is `{other}`'s): \
                 they name files, and macOS and Windows file systems do not tell them apart"
            )
        },
    ))
}

#[cfg(test)]
mod tests {
    use std::path::PathBuf;

    use super::*;
    use crate::scenario::ScenarioKind;
    use crate::units::MPS_PER_KNOT;

    fn studies_dir() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("studies")
    }

    fn resolve(text: &str) -> Result<Study, FileError> {
        resolve_text(
            text,
            Path::new("test.toml"),
            &FileSource::Disk(studies_dir()),
        )
    }

    fn nightly_text() -> String {
        std::fs::read_to_string(studies_dir().join("nightly.toml")).unwrap()
    }

    fn message(text: &str) -> String {
        resolve(text).expect_err("should be rejected").to_string()
    }

    #[test]
    fn nightly_resolves_with_its_overrides_and_defaults() {
        let s = resolve(&nightly_text()).unwrap();
        assert_eq!(s.name, "nightly");
        assert_eq!(s.variants.len(), 3);
        let base = &s.variants[0];
        assert_eq!(base.mcr_w, 29.0e6);
        assert_eq!(base.power_limit_fraction, None);
        assert_eq!(s.variants[1].power_limit_fraction, Some(0.5));
        assert_eq!(s.variants[2].ship.rudder.area_m2, 90.0);
        assert_ne!(base.ship.rudder.area_m2, 90.0);
        // mcr_fraction = [0.25, 1.25], tolerance 1/8 of the range: 3 halvings.
        assert_eq!(base.search_range_w, Some((0.25 * 29.0e6, 1.25 * 29.0e6)));
        assert_eq!(s.power_search.as_ref().unwrap().steps, 3);
        assert_eq!(s.scenarios[0].templates[0].kind, ScenarioKind::Escape);
        assert_eq!(s.scenarios[0].templates[2].duration_s, 900.0);
        assert_eq!(
            s.scenarios[0].templates[1].criteria.max_turn_time_s,
            Some(600.0)
        );
        // The advance holds the heading it starts on.
        assert!(s.scenarios[1].target_on_bow_rad == s.scenarios[1].initial_on_bow_rad);
        assert_eq!(s.sampling.runs, RunCount::Fixed(12));
        assert_eq!(s.sampling.runs_per_part, 4);
        // Knots in the file, m/s inside.
        let w = match &s.environment.wind_speed {
            WindSpeedModel::Sampled(w) => w.value(0.5),
            other => panic!("{other:?}"),
        };
        assert!((w - 35.0 * MPS_PER_KNOT).abs() < 1e-9);
    }

    #[test]
    fn the_scenario_integrator_key_chooses_the_pair_and_keeps_rtol() {
        use crate::maneuver::simulate::IntegratorChoice;
        use crate::scenario::{SCENARIO_MAX_STEP_S, SCENARIO_RTOL};
        let default = resolve(&nightly_text()).unwrap();
        let adaptive = |rtol| IntegratorChoice::Adaptive {
            rtol,
            max_step_s: SCENARIO_MAX_STEP_S,
        };
        assert_eq!(
            default.scenarios[0].templates[0].integrator,
            adaptive(SCENARIO_RTOL)
        );
        let with = |lines: &str| {
            nightly_text().replacen(
                "kind = \"escape\"\n",
                &format!("kind = \"escape\"\n{lines}\n"),
                1,
            )
        };
        let cheap = |rtol| IntegratorChoice::BogackiShampine {
            rtol,
            max_step_s: SCENARIO_MAX_STEP_S,
        };
        // The pair is chosen and the scenario's rtol kept.
        let s = resolve(&with("integrator = \"bogacki_shampine\"\nrtol = 1e-7")).unwrap();
        for t in &s.scenarios[0].templates {
            assert_eq!(t.integrator, cheap(1e-7));
        }
        assert_eq!(
            s.scenarios[1].templates[0].integrator,
            adaptive(SCENARIO_RTOL)
        );
        let s = resolve(&with("integrator = \"dormand_prince\"")).unwrap();
        assert_eq!(
            s.scenarios[0].templates[0].integrator,
            adaptive(SCENARIO_RTOL)
        );
        let m = message(&with("integrator = \"rk45\""));
        assert!(m.contains("scenarios[0].integrator"), "{m}");
        assert!(m.contains("rk45"), "{m}");
        assert!(
            m.contains("dormand_prince") && m.contains("bogacki_shampine"),
            "{m}"
        );
    }

    #[test]
    fn unbounded_distributions_are_usable_within_a_tail_probability() {
        let t = nightly_text().replace(
            "hs_m = { distribution = \"uniform\", min = 4.0, max = 6.0 }",
            "hs_m = { distribution = \"lognormal\", median = 5.0, sigma_ln = 0.15 }",
        );
        let s = resolve(&t).unwrap();
        let SeaModel::Distributions { hs_m, .. } = &s.environment.sea else {
            panic!("distributions");
        };
        assert!((hs_m.value(0.5) - 5.0).abs() < 1e-9);
        // Far tails are clamped to the key's range instead of giving an unphysical sea.
        assert!(hs_m.value(1.0 - 1e-17) <= 30.0);
        // sigma_ln = 0.6 puts more than 1e-6 above 30 m (exp(ln 5 + 4.75 * 0.6) = 86 m).
        let m = message(&t.replace("sigma_ln = 0.15", "sigma_ln = 0.6"));
        assert!(
            m.contains("environment.hs_m") && m.contains("quantiles"),
            "{m}"
        );
    }

    #[test]
    fn embedded_default_resolves_and_digest_tracks_inputs() {
        let a = embedded_default().unwrap();
        assert_eq!(a.name, "escape-storm-kvlcc2");
        let from_disk = load(&studies_dir().join("escape-storm-kvlcc2.toml")).unwrap();
        assert_eq!(
            a.input_digest, from_disk.input_digest,
            "same texts, same digest"
        );
        let changed = resolve(&nightly_text().replace("seed = 1", "seed = 2")).unwrap();
        assert_ne!(
            changed.input_digest,
            resolve(&nightly_text()).unwrap().input_digest
        );
    }

    fn small_text() -> String {
        std::fs::read_to_string(
            PathBuf::from(env!("CARGO_MANIFEST_DIR"))
                .join("tests/corpus/truncated-part-is-trusted/study.toml"),
        )
        .unwrap()
        .replace("@REPO@/studies/", "")
    }

    fn with(text: &str, runs: Option<u64>, seed: Option<u64>) -> Result<Study, FileError> {
        resolve_text_with(
            text,
            Path::new("test.toml"),
            &FileSource::Disk(studies_dir()),
            &RunOverrides { runs, seed },
        )
    }

    #[test]
    fn without_overrides_the_digest_is_of_the_files_alone() {
        // The digest of a study without overrides is what it was before the flags existed:
        // the study text, then per variant the ship text, its (empty) overrides table and the
        // count of files the ship file names, so that existing output folders still resume.
        let text = small_text();
        let ship = std::fs::read_to_string(studies_dir().join("ships/kvlcc2.toml")).unwrap();
        let mut expected = Fnv1a::default();
        expected.add(text.as_bytes());
        expected.add(ship.as_bytes());
        expected.add(b"");
        expected.add(&0u64.to_le_bytes());
        let plain = resolve(&text).unwrap();
        assert_eq!(plain.input_digest, expected.hex());
        assert!(plain.overrides.is_empty());
        // Flags equal to the file's values are no overrides.
        let same = with(&text, Some(2), Some(1)).unwrap();
        assert!(same.overrides.is_empty());
        assert_eq!(same.input_digest, plain.input_digest);
        // Each override enters the digest, each its own way.
        let digests: Vec<String> = [(Some(3), None), (None, Some(7)), (Some(3), Some(7))]
            .into_iter()
            .map(|(r, s)| with(&text, r, s).unwrap().input_digest)
            .collect();
        assert!(!digests.contains(&plain.input_digest), "{digests:?}");
        assert!(digests[0] != digests[1] && digests[1] != digests[2] && digests[0] != digests[2]);
    }

    #[test]
    fn an_overridden_study_is_the_study_of_the_edited_file() {
        let text = nightly_text().replace("design = \"latin_hypercube\"", "design = \"sobol\"");
        let adaptive = text.replace(
            "runs = 12",
            "runs = { min = 8, max = 64, minimum_power_half_width_fraction = 0.05 }",
        );
        let s = with(&adaptive, Some(16), Some(9)).unwrap();
        let edited = resolve(
            &text
                .replace("runs = 12", "runs = 16")
                .replace("seed = 1\n", "seed = 9\n"),
        )
        .unwrap();
        assert_eq!(s.sampling.runs, RunCount::Fixed(16));
        assert_eq!(s.seed, 9);
        assert_eq!(
            s.overrides,
            RunOverrides {
                runs: Some(16),
                seed: Some(9)
            }
        );
        assert_eq!(s.sampling.runs, edited.sampling.runs);
        for run in [0, 5, 15] {
            assert_eq!(
                s.sampling.sampler.point(run),
                edited.sampling.sampler.point(run)
            );
        }
        assert_eq!(s.cost(), edited.cost());
        // The text kept is the file's.
        assert_eq!(s.text, adaptive);
    }

    #[test]
    fn override_values_are_judged_by_the_ranges_of_the_keys_they_replace() {
        let text = small_text();
        let m = with(&text, Some(0), None).unwrap_err().to_string();
        assert!(
            m.contains("test.toml") && m.contains("--runs = 0") && m.contains("1 to 100000000"),
            "{m}"
        );
        let m = with(&text, None, Some(MAX_SEED + 1))
            .unwrap_err()
            .to_string();
        assert!(m.contains("--seed = 9223372036854775808"), "{m}");
        assert_eq!(with(&text, None, Some(MAX_SEED)).unwrap().seed, MAX_SEED);
        // A run count beyond the size limits names the flag, not the file's key.
        let m = with(&text, Some(100_000_000), None)
            .unwrap_err()
            .to_string();
        assert!(
            m.contains("--runs") && !m.contains("key `sampling.runs`"),
            "{m}"
        );
        // output.timeseries_runs beyond the overridden runs says where the count came from.
        let t = text.replace("worst_runs = 1", "worst_runs = 1\ntimeseries_runs = [1]");
        assert!(resolve(&t).is_ok());
        let m = with(&t, Some(1), None).unwrap_err().to_string();
        assert!(
            m.contains("output.timeseries_runs") && m.contains("(--runs 1)"),
            "{m}"
        );
    }

    #[test]
    fn shorthands_are_judged_by_the_ship_file_range() {
        // One range per quantity: the study's mcr_kw shorthand meets the ship file's MCR range.
        let t = nightly_text().replace("name = \"epl-50\"", "name = \"epl-50\"\nmcr_kw = 1.0e300");
        let m = message(&t);
        assert!(
            m.contains("variant `epl-50`")
                && m.contains("engine.mcr_kw")
                && m.contains("= 1e300")
                && m.contains("allowed range is 1 to 200000"),
            "{m}"
        );
    }

    #[test]
    fn gamma_defaults_to_the_dnv_rule_except_for_the_rev3_sea() {
        // Without `gamma`, a study follows DNV-RP-C205 §3.5.5.5 per sea state, as environment
        // files do; the Rev.3 adverse conditions keep their prescribed 3.3.
        let t = nightly_text().replace("gamma = 3.3\n", "");
        assert!(!t.contains("gamma ="));
        let s = resolve(&t).unwrap();
        assert!(matches!(s.environment.gamma, JonswapGamma::Dnv));
        let ship = &s.variants[0].ship;
        let u = [0.5; ENVIRONMENT_DIMENSIONS];
        let draw = s.environment.draw(&u, ship);
        let rule = crate::environment::spectrum::default_jonswap_gamma(draw.hs_m, draw.tp_s);
        assert_eq!(draw.gamma, rule);
        let t = t
            .replace("model = \"distributions\"", "model = \"imo_adverse\"")
            .lines()
            .filter(|l| !l.starts_with("hs_m =") && !l.starts_with("wind_speed_kn ="))
            .collect::<Vec<_>>()
            .join("\n");
        let s = resolve(&t).unwrap();
        assert_eq!(s.environment.draw(&u, ship).gamma, 3.3);
    }

    #[test]
    fn spreading_defaults_follow_the_sea_model() {
        use crate::config::vocabulary::SpreadingModel;
        // Without `spreading`, independent distributions are long-crested (as environment
        // files), the Rev.3 and Rec. 34 sea states carry their rules' cos².
        let t = nightly_text().replace("spreading = \"cos_2s\"\nspreading_exponent = 4.0\n", "");
        assert!(!t.contains("spreading ="));
        let s = resolve(&t).unwrap();
        assert_eq!(s.environment.spreading, SpreadingModel::LongCrested);
        let t = t
            .replace("model = \"distributions\"", "model = \"imo_adverse\"")
            .lines()
            .filter(|l| !l.starts_with("hs_m =") && !l.starts_with("wind_speed_kn ="))
            .collect::<Vec<_>>()
            .join("\n");
        let s = resolve(&t).unwrap();
        assert_eq!(s.environment.spreading, SpreadingModel::CosN);
        assert_eq!(s.environment.spreading_exponent.value(0.5), 2.0);
    }

    #[test]
    fn inconsistent_studies_are_rejected() {
        let t = nightly_text();
        let m = message(&t.replace("name = \"epl-50\"", "name = \"installed\""));
        assert!(
            m.contains("variants[1].name") && m.contains("unique"),
            "{m}"
        );
        let m = message(&t.replace(
            "runs = 12",
            "runs = { min = 8, max = 64, minimum_power_half_width_fraction = 0.1 }",
        ));
        assert!(m.contains("Latin hypercube"), "{m}");
        // With a power search, adaptive runs stop on the minimum power's interval, without one
        // on the pass probability's.
        let sobol = t.replace("design = \"latin_hypercube\"", "design = \"sobol\"");
        let m = message(&sobol.replace(
            "runs = 12",
            "runs = { min = 8, max = 64, half_width = 0.1 }",
        ));
        assert!(
            m.contains("sampling.runs.half_width")
                && m.contains("[power_search]")
                && m.contains("minimum_power_half_width_fraction"),
            "{m}"
        );
        let s = resolve(&sobol.replace(
            "runs = 12",
            "runs = { min = 8, max = 64, minimum_power_half_width_fraction = 0.05 }",
        ))
        .unwrap();
        assert_eq!(
            s.sampling.runs,
            RunCount::Adaptive {
                min: 8,
                max: 64,
                rule: StoppingRule::MinimumPowerHalfWidthFraction(0.05)
            }
        );
        let no_search = sobol
            .lines()
            .take_while(|l| *l != "[power_search]")
            .collect::<Vec<_>>()
            .join("\n");
        let m = message(&no_search.replace(
            "runs = 12",
            "runs = { min = 8, max = 64, minimum_power_half_width_fraction = 0.05 }",
        ));
        assert!(
            m.contains("sampling.runs.minimum_power_half_width_fraction")
                && m.contains("needs a [power_search]"),
            "{m}"
        );
        let m = message(&sobol.replace(
            "runs = 12",
            "runs = { min = 8, max = 64, minimum_power_half_width_fraction = 1.5 }",
        ));
        assert!(m.contains("= 1.5") && m.contains("(0, 1]"), "{m}");
        let m = message(
            &t.replace("design = \"latin_hypercube\"", "design = \"sobol\"")
                .replace("runs = 12", "runs = { min = 8, max = 4, half_width = 0.1 }"),
        );
        assert!(m.contains("sampling.runs.min"), "{m}");
        let m = message(&t.replace("model = \"distributions\"", "model = \"imo_adverse\""));
        assert!(
            m.contains("environment.hs_m") && m.contains("not used"),
            "{m}"
        );
        let m = message(&t.replace(
            "target_pass_probability = 0.6",
            "target_pass_probability = 1.0",
        ));
        assert!(m.contains("strictly between 0 and 1"), "{m}");
        let m = message(&t.replace(
            "window_s = 300.0\nmax_turn_time_s",
            "window_s = 3000.0\nmax_turn_time_s",
        ));
        assert!(m.contains("scenarios[0].criteria.window_s"), "{m}");
        let m = message(&t.replace(
            "kind = \"advance_into_weather\"",
            "kind = \"advance_into_weather\"\ntarget_weather_on_bow_deg = 10.0",
        ));
        assert!(m.contains("only an escape"), "{m}");
        let m = message(&t.replace(
            "min = 4.0, max = 6.0 }\ntp_s",
            "min = 4.0, max = 60.0 }\ntp_s",
        ));
        assert!(
            m.contains("environment.hs_m") && m.contains("[0, 30]"),
            "{m}"
        );
        let m = message(&t.replace("area_m2 = 90.0", "area_m2 = -90.0"));
        assert!(
            m.contains("variant `small-rudder`") && m.contains("rudder.area_m2"),
            "{m}"
        );
    }
}
