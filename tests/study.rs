//! The study runner end to end: determinism over threads and shards, resume after a kill,
//! clean interrupts, and malformed study files. Small studies (two-minute runs, few wave
//! components) keep this fast in the debug profile; the physics is the same as in a full study.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use common::{repo_path, study_parts as parts, study_verdict as verdict, tiny_study};
use serde_json::Value;

fn weatherly(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args(args)
        .output()
        .expect("run weatherly")
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("weatherly-study-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run_ok(args: &[&str]) -> Output {
    let out = weatherly(args);
    assert!(
        out.status.success(),
        "weatherly {args:?}: exit {:?}\nstdout: {}\nstderr: {}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn thread_count_and_sharding_do_not_change_results() {
    let dir = temp_dir("determinism");
    let study = tiny_study(&dir, 6);
    let s = study.to_str().unwrap();
    let one = dir.join("one");
    let two = dir.join("two");
    let sharded = dir.join("sharded");
    run_ok(&[
        "study",
        "run",
        s,
        "--out",
        one.to_str().unwrap(),
        "--threads",
        "1",
        "--quiet",
    ]);
    run_ok(&[
        "study",
        "run",
        s,
        "--out",
        two.to_str().unwrap(),
        "--threads",
        "2",
        "--quiet",
    ]);
    for k in 0..3 {
        let shard = format!("{k}/3");
        let out = run_ok(&[
            "study",
            "run",
            s,
            "--out",
            sharded.to_str().unwrap(),
            "--threads",
            "2",
            "--shard",
            &shard,
            "--quiet",
        ]);
        assert!(
            String::from_utf8_lossy(&out.stdout).contains(&format!("shard {k}/3")),
            "{}",
            String::from_utf8_lossy(&out.stdout)
        );
        // A shard writes no verdict.
        assert!(!sharded.join("verdict.json").exists());
    }
    run_ok(&["study", "merge", sharded.to_str().unwrap()]);

    let reference = parts(&one);
    assert_eq!(reference.len(), 3, "6 runs in parts of 2");
    assert!(reference.iter().all(|(n, _)| n.ends_with(".parquet")));
    assert!(
        reference == parts(&two),
        "1 and 2 threads give identical part files"
    );
    assert!(
        reference == parts(&sharded),
        "1 and 3 shards give identical part files"
    );
    assert_eq!(verdict(&one), verdict(&two));
    assert_eq!(verdict(&one), verdict(&sharded));

    let v = verdict(&one);
    let variants = v["variants"].as_array().unwrap();
    assert_eq!(variants.len(), 2);
    for var in variants {
        for key in [
            "variant",
            "runs",
            "pass_probability",
            "ci_low",
            "ci_high",
            "pass_probability_lower_bound",
            "minimum_mcr",
            "convergence",
        ] {
            assert!(
                var.get(key).is_some(),
                "verdict variant lacks `{key}`: {var}"
            );
        }
        assert_eq!(var["runs"], 6);
        let (lo, p, hi) = (
            var["ci_low"].as_f64().unwrap(),
            var["pass_probability"].as_f64().unwrap(),
            var["ci_high"].as_f64().unwrap(),
        );
        assert!(lo <= p && p <= hi, "{var}");
    }
    // The verdict also exists as Markdown, with one table row per variant.
    let md = std::fs::read_to_string(one.join("verdict.md")).unwrap();
    assert!(
        md.contains("| installed |") && md.contains("| epl |"),
        "{md}"
    );
    // Worst-run time series.
    assert!(std::fs::read_dir(one.join("timeseries")).unwrap().count() >= 2);
    // Identical studies compare equal.
    let d = run_ok(&[
        "study",
        "diff",
        one.to_str().unwrap(),
        sharded.to_str().unwrap(),
    ]);
    let text = String::from_utf8_lossy(&d.stdout);
    assert!(
        text.contains("0 verdict(s) flipped; 0 significant shift(s)"),
        "{text}"
    );
}

#[test]
fn diff_reports_known_shifts_and_fails_on_a_flip() {
    let dir = temp_dir("diff");
    use weatherly::study::verdict::{
        ImoChecks, ImoEntry, MinimumPower, MinimumPowerStatus, SearchedQuantity, VariantVerdict,
        Verdict,
    };
    let write = |name: &str, variants: &[(&str, u64, bool)]| {
        let out = dir.join(name);
        std::fs::create_dir_all(&out).unwrap();
        fn not_assessed<T>() -> ImoEntry<T> {
            ImoEntry::NotAssessed {
                error: "not in this test".to_string(),
            }
        }
        let variants = variants
            .iter()
            .map(|&(n, k, meets)| VariantVerdict {
                variant: n.to_string(),
                ship: "ship".to_string(),
                ship_file: "ship.toml".to_string(),
                mcr_kw: 29000.0,
                power_limit_kw: None,
                available_power_kw: 29000.0,
                runs: 200,
                passes: k,
                pass_probability: Some(k as f64 / 200.0),
                runs_beyond_heel_limit: 0,
                ci_low: 0.0,
                ci_high: 1.0,
                pass_probability_lower_bound: if meets { 0.8 } else { 0.0 },
                meets_target: Some(meets),
                minimum_mcr: MinimumPower {
                    searched: SearchedQuantity::Mcr,
                    status: MinimumPowerStatus::Found,
                    quantile: 0.8,
                    confidence: 0.95,
                    runs: 200,
                    min_runs_for_bound: Some(14),
                    estimate_kw: Some(20000.0),
                    interval_kw: [Some(19000.0), Some(21000.0)],
                    upper_bound_kw: Some(20000.0),
                    grid_kw: 100.0,
                    search_range_kw: [10000.0, 30000.0],
                },
                minimum_mcr_limited_kw: Some(20000.0),
                convergence: Vec::new(),
                search_range_kw: Some([10000.0, 30000.0]),
                above_search_range: 0,
                monotonicity_violations: 0,
                monotonicity_checked_runs: 0,
                monotonicity_violation_runs: Vec::new(),
                minimum_power_limit: None,
                power_curve: Vec::new(),
                scenarios: Vec::new(),
                imo: ImoChecks {
                    level1: not_assessed(),
                    level2: not_assessed(),
                    eedi: not_assessed(),
                    eedi_limits: not_assessed(),
                },
                worst_case: None,
                estimated_inputs: Vec::new(),
                reestimated_inputs: Vec::new(),
                diagnostics: None,
            })
            .collect();
        let v = Verdict {
            study: name.to_string(),
            description: String::new(),
            weatherly_version: String::new(),
            seed: 0,
            input_digest: String::new(),
            overrides: Default::default(),
            runs: 200,
            design: weatherly::study::sampling::Design::MonteCarlo,
            interval: weatherly::study::stats::IntervalMethod::Wilson,
            confidence: 0.95,
            target_pass_probability: Some(0.8),
            pass_rule: String::new(),
            variants,
            comparisons: Vec::new(),
            environment: Default::default(),
            criteria: Vec::new(),
        };
        std::fs::write(out.join("verdict.json"), v.to_json().unwrap()).unwrap();
        out
    };
    // 180/200 → 150/200: pooled 0.825, z = 0.15 / sqrt(0.825·0.175·0.01) = 3.95, p = 7.9e-5.
    let old = write("old", &[("a", 180, true), ("b", 180, true)]);
    let same = write("same", &[("a", 178, true), ("b", 180, true)]);
    let flipped = write("flipped", &[("a", 150, false), ("b", 180, true)]);
    let out = weatherly(&[
        "study",
        "diff",
        old.to_str().unwrap(),
        same.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let d: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(d["any_flip"], false);
    assert_eq!(d["variants"][0]["significant"], false);
    // Folders without run tables: the runs cannot pair, and the comparison says so.
    assert!(
        d["not_paired"]
            .as_str()
            .is_some_and(|w| w.contains("run table")),
        "{d}"
    );
    assert_eq!(d["variants"][0]["test"], "two_proportion_z");
    let out = weatherly(&[
        "study",
        "diff",
        old.to_str().unwrap(),
        flipped.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(
        out.status.code(),
        Some(1),
        "a flipped verdict fails the comparison"
    );
    let d: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(d["any_flip"], true);
    let p = d["variants"][0]["p_value"].as_f64().unwrap();
    assert!((p - 7.9e-5).abs() < 0.5e-5, "{p}");
    assert_eq!(d["variants"][1]["significant"], false);
    // A folder without a verdict is an error naming it.
    let out = weatherly(&[
        "study",
        "diff",
        dir.to_str().unwrap(),
        old.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("verdict.json"));
}

#[test]
fn run_rows_have_the_documented_columns() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let dir = temp_dir("columns");
    let study = tiny_study(&dir, 2);
    let out = dir.join("out");
    run_ok(&[
        "study",
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let file = std::fs::File::open(out.join("runs/part-00000.parquet")).unwrap();
    let reader = SerializedFileReader::new(file).unwrap();
    let meta = reader.metadata();
    let schema = meta.file_metadata().schema_descr();
    let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
    for required in [
        "run_index",
        "variant",
        "status",
        "pass",
        "mcr_kw",
        "hs_m",
        "tp_s",
        "margin_speed_mps",
        "time_to_turn_s",
        "max_heel_deg",
        "beyond_heel_limit",
    ] {
        assert!(
            names.contains(&required),
            "missing column `{required}` in {names:?}"
        );
    }
    // 2 runs × 2 variants × 2 scenarios × (1 nominal + at least 1 search row: the top of
    // the range, which ends the search when it fails).
    let rows = meta.file_metadata().num_rows();
    assert!(rows >= 16, "{rows} rows");
    let kv = meta.file_metadata().key_value_metadata().unwrap();
    assert!(kv.iter().any(|k| k.key == "weatherly.input_digest"));
    bisection_is_consistent(&out.join("runs/part-00000.parquet"));
}

/// The search rows of every (run, variant, scenario) pass exactly at the levels at or above
/// the threshold on its nominal row, and the threshold level itself was simulated (or is the
/// nominal point, which is not simulated twice); the same for the power-limit search; the
/// monotonicity rows lie below the threshold and pass only where the nominal row says so.
fn bisection_is_consistent(part: &Path) {
    use arrow_array::{Array, BooleanArray, Float64Array, StringArray, UInt64Array};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let file = std::fs::File::open(part).unwrap();
    let batch = ParquetRecordBatchReaderBuilder::try_new(file)
        .unwrap()
        .build()
        .unwrap()
        .next()
        .unwrap()
        .unwrap();
    let col = |n: &str| batch.column_by_name(n).unwrap().clone();
    let run = col("run_index");
    let run = run.as_any().downcast_ref::<UInt64Array>().unwrap();
    let variant = col("variant");
    let variant = variant.as_any().downcast_ref::<StringArray>().unwrap();
    let scenario = col("scenario");
    let scenario = scenario.as_any().downcast_ref::<StringArray>().unwrap();
    let evaluation = col("evaluation");
    let evaluation = evaluation.as_any().downcast_ref::<StringArray>().unwrap();
    let pass = col("pass");
    let pass = pass.as_any().downcast_ref::<BooleanArray>().unwrap();
    let floats = |n: &str| {
        col(n)
            .as_any()
            .downcast_ref::<Float64Array>()
            .unwrap()
            .clone()
    };
    let (mcr, limit) = (floats("mcr_kw"), floats("power_limit_kw"));
    // A threshold from its value column (null unless found) and its status column: +inf
    // above the search range.
    let threshold_of = |name: &'static str| {
        let (value, status) = (
            floats(&format!("{name}_kw")),
            col(&format!("{name}_status")),
        );
        let status = status
            .as_any()
            .downcast_ref::<StringArray>()
            .unwrap()
            .clone();
        move |i: usize| match status.value(i) {
            "found" => {
                assert!(value.is_valid(i), "row {i}: {name} found, and null");
                value.value(i)
            }
            "above_search_range" => {
                assert!(
                    value.is_null(i),
                    "row {i}: {name} above the range, and a value"
                );
                f64::INFINITY
            }
            other => panic!("row {i}: {name} status {other} on a nominal row"),
        }
    };
    let threshold = threshold_of("min_passing_mcr");
    let limit_threshold = threshold_of("min_passing_power_limit");
    let (run_mcr, run_limit) = (
        threshold_of("run_min_mcr"),
        threshold_of("run_min_power_limit"),
    );
    let below = col("passes_below_threshold");
    let below = below.as_any().downcast_ref::<StringArray>().unwrap();
    let mut i = 0;
    let mut groups = 0;
    while i < batch.num_rows() {
        assert_eq!(evaluation.value(i), "nominal", "row {i}");
        let (t, tl) = (threshold(i), limit_threshold(i));
        assert!(t.is_infinite() || t > 0.0, "threshold {t}");
        assert!(tl.is_infinite() || tl > 0.0, "power-limit threshold {tl}");
        assert!(run_mcr(i) >= t && run_limit(i) >= tl);
        // The nominal point: MCR, and its cap (none: a cap at MCR).
        let nominal_limit = if limit.is_null(i) {
            mcr.value(i)
        } else {
            limit.value(i)
        };
        let mut j = i + 1;
        let (mut visited, mut visited_limit) = (
            mcr.value(i) == t && pass.value(i),
            nominal_limit == tl && pass.value(i),
        );
        while j < batch.num_rows()
            && evaluation.value(j) != "nominal"
            && run.value(j) == run.value(i)
            && variant.value(j) == variant.value(i)
            && scenario.value(j) == scenario.value(i)
        {
            let cap = if limit.is_null(j) {
                mcr.value(j)
            } else {
                limit.value(j)
            };
            match evaluation.value(j) {
                "search" => {
                    assert_ne!(mcr.value(j), mcr.value(i), "row {j}: nominal MCR twice");
                    assert_eq!(
                        pass.value(j),
                        mcr.value(j) >= t,
                        "row {j}: {} kW vs threshold {t} kW",
                        mcr.value(j)
                    );
                    visited |= mcr.value(j) == t;
                }
                "search_power_limit" => {
                    assert_eq!(mcr.value(j), mcr.value(i), "row {j}: the MCR is fixed");
                    assert_ne!(cap, nominal_limit, "row {j}: nominal limit twice");
                    assert_eq!(
                        pass.value(j),
                        cap >= tl,
                        "row {j}: limit {cap} kW vs threshold {tl} kW"
                    );
                    visited_limit |= cap == tl;
                }
                "monotonicity_mcr" | "monotonicity_power_limit" => {
                    let (at, of, word) = if evaluation.value(j) == "monotonicity_mcr" {
                        (mcr.value(j), t, "mcr")
                    } else {
                        (cap, tl, "power_limit")
                    };
                    assert!(at < of, "row {j}: checked at {at} kW, threshold {of} kW");
                    assert!(
                        !pass.value(j) || below.value(i).split(',').any(|w| w == word),
                        "row {j}: a pass below the threshold, and the nominal row does not say so"
                    );
                }
                other => panic!("row {j}: evaluation {other}"),
            }
            j += 1;
        }
        assert!(j > i + 1, "every nominal row is followed by its search");
        assert!(
            t.is_infinite() || visited,
            "the threshold level was simulated"
        );
        assert!(
            tl.is_infinite() || visited_limit,
            "the power-limit threshold level was simulated"
        );
        groups += 1;
        i = j;
    }
    assert_eq!(groups, 2 * 2 * 2, "2 runs x 2 variants x 2 scenarios");
}

fn wait_for(mut ready: impl FnMut() -> bool, limit: Duration) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if ready() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

fn part_count(out: &Path) -> usize {
    std::fs::read_dir(out.join("runs"))
        .map(|d| {
            d.filter(|e| {
                e.as_ref()
                    .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(".parquet"))
            })
            .count()
        })
        .unwrap_or(0)
}

#[test]
fn resume_after_kill_and_interrupt_loses_and_duplicates_nothing() {
    let dir = temp_dir("resume");
    let study = tiny_study(&dir, 8);
    let s = study.to_str().unwrap();
    let reference = dir.join("reference");
    run_ok(&[
        "study",
        "run",
        s,
        "--out",
        reference.to_str().unwrap(),
        "--threads",
        "1",
        "--quiet",
    ]);

    // Killed (SIGKILL) after its first part: nothing can be cleaned up by the process.
    let killed = dir.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args([
            "study",
            "run",
            s,
            "--out",
            killed.to_str().unwrap(),
            "--threads",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    assert!(wait_for(
        || part_count(&killed) >= 1,
        Duration::from_secs(300)
    ));
    child.kill().unwrap();
    child.wait().unwrap();
    let before = part_count(&killed);
    assert!(before < 4, "killed before the end ({before} of 4 parts)");
    // The same command again continues (the inputs digest proves the parts are this study's).
    let resumed = run_ok(&[
        "study",
        "run",
        s,
        "--out",
        killed.to_str().unwrap(),
        "--quiet",
    ]);
    let text = String::from_utf8_lossy(&resumed.stdout);
    assert!(text.contains(&format!("{before} already there")), "{text}");
    assert!(
        parts(&reference) == parts(&killed),
        "resumed parts equal an uninterrupted run"
    );
    assert_eq!(verdict(&reference), verdict(&killed));

    // Interrupted (SIGINT): exit 130, every finished part kept, no temporary files.
    let interrupted = dir.join("interrupted");
    let child = Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args([
            "study",
            "run",
            s,
            "--out",
            interrupted.to_str().unwrap(),
            "--threads",
            "1",
            "--quiet",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    assert!(wait_for(
        || part_count(&interrupted) >= 1,
        Duration::from_secs(300)
    ));
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let out = child.wait_with_output().unwrap();
    if out.status.code() == Some(130) {
        assert!(String::from_utf8_lossy(&out.stderr).contains("--resume"));
        assert!(!interrupted.join("verdict.json").exists());
    } else {
        // The study finished before the signal arrived.
        assert!(out.status.success(), "{out:?}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(interrupted.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| !n.ends_with(".parquet"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    run_ok(&[
        "study",
        "run",
        s,
        "--out",
        interrupted.to_str().unwrap(),
        "--resume",
        "--quiet",
    ]);
    assert!(parts(&reference) == parts(&interrupted));
}

/// A study file with one key replaced (by text substitution on the tiny study).
fn broken(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let base = std::fs::read_to_string(tiny_study(dir, 2)).unwrap();
    assert!(base.contains(from), "{from}");
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, base.replacen(from, to, 1)).unwrap();
    path
}

#[test]
fn malformed_studies_are_rejected_with_the_key_and_write_nothing() {
    let dir = temp_dir("malformed");
    let cases: Vec<(&str, &str, &str, &[&str])> = vec![
        ("wrong-type", "seed = 42", "seed = \"forty-two\"", &["seed"]),
        (
            "unknown-key",
            "name = \"tiny\"",
            "name = \"tiny\"\ncolour = \"red\"",
            &["colour"],
        ),
        (
            "negative-hs",
            "min = 4.0, max = 6.0",
            "min = -1.0, max = 6.0",
            &["environment.hs_m", "[0, 30]"],
        ),
        (
            "empty-range",
            "mcr_fraction = [0.2, 1.2]",
            "mcr_fraction = [1.2, 0.2]",
            &["power_search.mcr_fraction", "non-empty"],
        ),
        (
            "empty-uniform",
            "min = 8.0, max = 12.0",
            "min = 12.0, max = 8.0",
            &["tp_s", "min must be < max"],
        ),
        (
            "missing-ship",
            "kvlcc2.toml",
            "no-such-ship.toml",
            &["ship", "no-such-ship.toml"],
        ),
        (
            "bad-runs",
            "runs = 2",
            "runs = \"many\"",
            &["sampling.runs"],
        ),
        (
            "bad-kind",
            "kind = \"escape\"",
            "kind = \"flee\"",
            &["scenarios[0].kind", "escape"],
        ),
        (
            "bad-override",
            "power_limit_kw = 15000.0",
            "power_limit_kw = 15000.0\n[variants.overrides.rudder]\narea_m2 = \"big\"",
            &["variant `epl`", "area_m2"],
        ),
        (
            // Accepted and ignored before: the key only acts on Newman's drift.
            "drift-coefficients-without-newman",
            "components = 24",
            "components = 24\ndrift = \"mean\"\ndrift_coefficients = \"per_evaluation\"",
            &["environment.drift_coefficients", "drift = \"newman\" only"],
        ),
    ];
    for (name, from, to, needles) in cases {
        let path = broken(&dir, name, from, to);
        let out_dir = dir.join(format!("out-{name}"));
        for args in [
            vec!["study", "check", path.to_str().unwrap()],
            vec![
                "study",
                "run",
                path.to_str().unwrap(),
                "--out",
                out_dir.to_str().unwrap(),
            ],
        ] {
            let out = weatherly(&args);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{name}: {args:?}: {err}");
            assert!(
                err.contains(&format!("{name}.toml")),
                "{name}: names the file: {err}"
            );
            for needle in needles {
                assert!(err.contains(needle), "{name}: `{needle}` in: {err}");
            }
            assert!(!err.contains("panicked"), "{err}");
        }
        assert!(!out_dir.exists(), "{name}: nothing written");
    }
    // The good file passes the check.
    let ok = weatherly(&["study", "check", tiny_study(&dir, 2).to_str().unwrap()]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(String::from_utf8_lossy(&ok.stdout).starts_with("ok: study `tiny`"));
}

#[test]
fn shipped_studies_check() {
    for name in [
        "escape-storm-kvlcc2.toml",
        "imo-rev3-kvlcc2.toml",
        "nightly.toml",
    ] {
        let path = repo_path(&format!("studies/{name}"));
        let out = weatherly(&["study", "check", path.to_str().unwrap()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{name}: {stderr}");
        // The shipped studies run where their drift update's accuracy was measured.
        assert!(!stderr.contains("drift_coefficients"), "{name}: {stderr}");
    }
}

#[test]
fn a_slow_autopilot_with_the_held_drift_is_warned_of_before_the_study_runs() {
    let dir = temp_dir("slow-autopilot");
    let text = std::fs::read_to_string(tiny_study(&dir, 4)).unwrap();
    let text = text.replacen(
        "[scenarios.criteria]",
        "[scenarios.autopilot]\nsample_s = 4.0\n[scenarios.criteria]",
        1,
    );
    let study = dir.join("slow.toml");
    std::fs::write(&study, text).unwrap();
    let out = run_ok(&["study", "check", study.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("warning: `scenarios[0].autopilot.sample_s` = 4 s")
            && stderr.contains("drift_coefficients = \"per_evaluation\""),
        "{stderr}"
    );
    assert!(!stderr.contains("scenarios[1]"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn adaptive_stopping_is_the_same_in_one_process_and_in_shards() {
    let dir = temp_dir("adaptive");
    let text = std::fs::read_to_string(tiny_study(&dir, 2))
        .unwrap()
        .replace(
            "runs = 2\n",
            // With a power search the rule is the minimum MCR's two-sided interval: for the
            // median at 95 % it has two finite ends from 6 runs on (1 − 2·0.5⁶ ≥ 0.95), so
            // no stop before 6; the shards run up to 8 and the merge drops what lies beyond
            // the stopping point.
            "runs = { min = 2, max = 8, minimum_power_half_width_fraction = 0.3 }\n",
        );
    let study = dir.join("adaptive.toml");
    std::fs::write(&study, text).unwrap();
    let s = study.to_str().unwrap();
    let single = dir.join("single");
    let sharded = dir.join("sharded");
    run_ok(&[
        "study",
        "run",
        s,
        "--out",
        single.to_str().unwrap(),
        "--threads",
        "2",
        "--quiet",
    ]);
    for k in 0..2 {
        let shard = format!("{k}/2");
        run_ok(&[
            "study",
            "run",
            s,
            "--out",
            sharded.to_str().unwrap(),
            "--shard",
            &shard,
            "--quiet",
        ]);
    }
    assert_eq!(part_count(&sharded), 4, "the shards ran to the maximum");
    run_ok(&["study", "merge", sharded.to_str().unwrap()]);
    let v = verdict(&single);
    let runs = v["runs"].as_u64().unwrap();
    assert!(
        (4..=8).contains(&runs) && runs.is_multiple_of(2),
        "a part boundary: {runs}"
    );
    assert_eq!(part_count(&single) as u64, runs / 2);
    assert!(parts(&single) == parts(&sharded));
    assert_eq!(v, verdict(&sharded));
    assert!(runs >= 6, "no two-sided interval before 6 runs: {runs}");
    for var in v["variants"].as_array().unwrap() {
        let m = &var["minimum_mcr"];
        let (lo, hi) = (m["interval_kw"][0].as_f64(), m["interval_kw"][1].as_f64());
        let half = match (lo, hi) {
            (Some(lo), Some(hi)) => {
                0.5 * (hi - lo + m["grid_kw"].as_f64().unwrap()) / var["mcr_kw"].as_f64().unwrap()
            }
            _ => f64::INFINITY,
        };
        assert!(
            half <= 0.3 || runs == 8,
            "stops only when the rule is met: {var}"
        );
    }
}

/// A study of `runs` short runs of one variant in one scenario, one run per part: its parts
/// take a fraction of a second each, a whole run a few seconds more (the IMO checks).
fn small_study(dir: &Path, runs: u64) -> PathBuf {
    let text = std::fs::read_to_string(repo_path(
        "tests/corpus/truncated-part-is-trusted/study.toml",
    ))
    .unwrap()
    .replace("@REPO@", env!("CARGO_MANIFEST_DIR"))
    .replace("runs = 2\n", &format!("runs = {runs}\n"));
    let path = dir.join("small.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

#[test]
fn one_process_per_output_folder_and_shards_share_it() {
    let dir = temp_dir("lock");
    let study = small_study(&dir, 4);
    let s = study.to_str().unwrap();
    let out = dir.join("out");
    let o = out.to_str().unwrap();
    let first = spawn(&["study", "run", s, "--out", o, "--threads", "1", "--quiet"]);
    let pid = first.id().to_string();
    let lock = out.join("weatherly.lock");
    assert!(
        wait_for(
            || std::fs::read_to_string(&lock).is_ok_and(|t| t.contains(&pid)),
            Duration::from_secs(60)
        ),
        "the running study records itself in its lock file"
    );
    // A second study into the same folder, plain or resuming, is turned away naming the
    // holder; the resume in particular must not delete the running study's temporary files.
    for extra in [None, Some("--resume")] {
        let mut args = vec!["study", "run", s, "--out", o, "--quiet", "--no-report"];
        args.extend(extra);
        let second = weatherly(&args);
        let stderr = String::from_utf8_lossy(&second.stderr);
        assert_eq!(second.status.code(), Some(2), "{extra:?}: {stderr}");
        assert!(
            stderr.contains("in use") && stderr.contains(&format!("pid {pid} on host")),
            "{extra:?}: {stderr}"
        );
    }
    let merge = weatherly(&["study", "merge", o]);
    assert_eq!(merge.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&merge.stderr).contains(&format!("pid {pid}")));
    let first = first.wait_with_output().unwrap();
    assert!(
        first.status.success(),
        "the first study is undisturbed: {}",
        String::from_utf8_lossy(&first.stderr)
    );
    assert_eq!(part_count(&out), 4);
    assert!(out.join("verdict.json").exists());

    // The shards of a job array share one folder, and run at the same time.
    let sharded = dir.join("sharded");
    let so = sharded.to_str().unwrap();
    let shards: Vec<_> = (0..2)
        .map(|k| {
            let shard = format!("{k}/2");
            spawn(&[
                "study",
                "run",
                s,
                "--out",
                so,
                "--shard",
                &shard,
                "--threads",
                "1",
                "--quiet",
            ])
        })
        .collect();
    for child in shards {
        let done = child.wait_with_output().unwrap();
        assert!(
            done.status.success(),
            "{}",
            String::from_utf8_lossy(&done.stderr)
        );
    }
    run_ok(&["study", "merge", so]);
    assert!(
        parts(&out) == parts(&sharded),
        "sharded parts equal the whole run's"
    );
    assert_eq!(verdict(&out), verdict(&sharded));
}

#[test]
fn a_worst_case_study_runs_its_case_matrix_and_names_the_governing_cell() {
    let dir = temp_dir("worst-case");
    let study = common::worst_case_study(&dir);
    let out = dir.join("out");
    let check = run_ok(&["study", "check", study.to_str().unwrap()]);
    assert!(
        String::from_utf8_lossy(&check.stdout).contains("8 runs"),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
    run_ok(&[
        "study",
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let v = verdict(&out);
    assert_eq!(v["runs"], 8);
    let var = &v["variants"][0];
    let w = &var["worst_case"];
    let cells = w["cells"].as_array().unwrap();
    assert_eq!(cells.len(), 4);
    let named: Vec<(f64, f64)> = cells
        .iter()
        .map(|c| {
            assert_eq!(c["runs"], 2, "{c}");
            (
                c["tp_s"].as_f64().unwrap(),
                c["weather_on_bow_deg"].as_f64().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        named,
        [(8.0, -20.0), (8.0, 20.0), (12.0, -20.0), (12.0, 20.0)]
    );
    // The governing cell requires the most, and it is the variant's minimum MCR.
    let g = w["governing_cell"].as_u64().expect("a governing cell") as usize;
    let need = |c: &Value| c["required_mcr_kw"].as_f64().unwrap_or(f64::INFINITY);
    for c in cells {
        assert!(
            need(c) <= need(&cells[g]),
            "{c} above the governing {}",
            cells[g]
        );
    }
    // From 2 kn the ship needs most of its MCR to keep 2 kn through the window.
    assert_eq!(w["status"], "found", "{w}");
    assert!(var["minimum_mcr"]["estimate_kw"].as_f64().is_some());
    assert_eq!(
        var["minimum_mcr"]["estimate_kw"],
        cells[g]["required_mcr_kw"]
    );
    assert_eq!(w["required_mcr_kw"], cells[g]["required_mcr_kw"]);
    assert_eq!(w["beyond_rev3"], serde_json::json!([]));
    // verdict.md names it too.
    let md = std::fs::read_to_string(out.join("verdict.md")).unwrap();
    assert!(
        md.contains("Worst case (MEPC.1/Circ.850/Rev.3 case matrix)"),
        "{md}"
    );
    assert!(md.contains("(governing)"), "{md}");
}

/// A one-scenario study of the KVLCC2 (`installed`, and `small-rudder` beside it) with an
/// advance criterion of 4 kn, so that the thresholds lie a few thousand kW up the search range;
/// `installed_mcr_kw` replaces the installed MCR.
fn paired_study(dir: &Path, name: &str, installed_mcr_kw: Option<f64>) -> PathBuf {
    let ship = repo_path("studies/ships/kvlcc2.toml");
    let mcr = installed_mcr_kw.map_or(String::new(), |p| format!("mcr_kw = {p:?}"));
    let text = format!(
        r#"
name = "{name}"
seed = 7
ship = "{ship}"

[[variants]]
name = "installed"
{mcr}

[[variants]]
name = "small-rudder"
rudder_area_m2 = 60.0

[environment]
model = "distributions"
hs_m = {{ distribution = "uniform", min = 4.0, max = 6.0 }}
tp_s = {{ distribution = "uniform", min = 8.0, max = 12.0 }}
wind_speed_kn = {{ distribution = "uniform", min = 20.0, max = 40.0 }}
spreading = "cos_n"
components = 24
gust_components = 24

[[scenarios]]
name = "advance"
kind = "advance_into_weather"
duration_s = 150.0
rtol = 1e-4
[scenarios.criteria]
window_s = 60.0
min_speed_kn = 4.0

[sampling]
design = "monte_carlo"
runs = 6
runs_per_part = 3

[power_search]
mcr_fraction = [0.1, 1.6]
tolerance_fraction = 0.03
target_pass_probability = 0.5
"#,
        ship = ship.display()
    );
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn diff_pairs_the_runs_of_two_studies_that_met_the_same_seas() {
    let dir = temp_dir("paired");
    let (a, b) = (dir.join("a"), dir.join("b"));
    // The same seed, design, environment and scenario: run i meets the same sea in both; the
    // second study has a 3000 kW engine in place of the installed 29000 kW.
    for (study, out) in [
        (paired_study(&dir, "paired-a", None), &a),
        (paired_study(&dir, "paired-b", Some(3000.0)), &b),
    ] {
        run_ok(&[
            "study",
            "run",
            study.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
            "--no-report",
        ]);
    }
    // Within one study: the second variant paired run by run with the first.
    let v = verdict(&a);
    let c = &v["comparisons"][0];
    assert_eq!(c["baseline"], "installed");
    assert_eq!(c["variant"], "small-rudder");
    assert_eq!(c["pairs"]["runs"], 6);
    let counts: u64 = ["both_pass", "first_only", "second_only", "both_fail"]
        .iter()
        .map(|k| c["pairs"][k].as_u64().unwrap())
        .sum();
    assert_eq!(counts, 6);
    // The pairs hold the variants' own pass counts.
    let pairs = |k: &str| c["pairs"][k].as_u64().unwrap();
    let passes = |i: usize| v["variants"][i]["passes"].as_u64().unwrap();
    assert_eq!(pairs("both_pass") + pairs("first_only"), passes(0), "{v}");
    assert_eq!(pairs("both_pass") + pairs("second_only"), passes(1), "{v}");
    let t = &c["pairs"]["threshold_difference"];
    let signs: u64 = ["lower", "equal", "higher", "unknown"]
        .iter()
        .map(|k| t[k].as_u64().unwrap())
        .sum();
    assert_eq!(signs, 6, "{c}");
    let md = std::fs::read_to_string(a.join("verdict.md")).unwrap();
    assert!(
        md.contains("Paired with the baseline") && md.contains("| small-rudder |"),
        "{md}"
    );
    // Between the studies: the runs pair; one run that passed at 29000 kW fails at 3000 kW,
    // which turns the verdict (the Wilson lower bound of 5/6 is below the 0.5 target), but
    // one discordant run is no evidence (McNemar p = 1): not flagged, exit 0. The rule of
    // "any change of meets_target" failed this comparison.
    let out = weatherly(&["study", "diff", a.to_str().unwrap(), b.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{text}");
    for needle in [
        "runs pair where the seed and every run's sampled inputs are equal",
        "installed: meets the target → misses the target",
        "McNemar p = 1.000 (the verdict changed, but not significantly at level 0.05: not flagged)",
        "6 paired runs: 1 pass only before, 0 only after",
        "installed/advance: pass probability 1.000 (6/6) → 0.833 (5/6), McNemar p = 1.000",
        "0 verdict(s) flipped",
    ] {
        assert!(text.contains(needle), "{needle}: {text}");
    }
    let out = weatherly(&[
        "study",
        "diff",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--json",
    ]);
    let d: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(d["not_paired"].is_null(), "{d}");
    let installed = &d["variants"][0];
    assert_eq!(installed["test"], "mcnemar_exact");
    assert_eq!(installed["paired"]["runs"], 6);
    assert_eq!(installed["paired"]["first_only"], 1);
    assert_eq!(installed["flipped"], false);
    // Every run of `installed` needs less than 29000 kW and the smaller engine's finer grid
    // places it lower: the median threshold change is negative and bounded.
    let median = installed["paired"]["threshold_difference"]["median_kw"]
        .as_f64()
        .unwrap();
    assert!(median < 0.0, "{installed}");
    // Unchanged variant: every run the same threshold.
    assert_eq!(
        d["variants"][1]["paired"]["threshold_difference"]["equal"],
        6
    );
}

/// A study whose single scenario (advance into the weather from 1 kn) passes at a found
/// minimum MCR: six runs, so that both the pass-probability rule and the 0.5-quantile's 95 %
/// upper bound (which needs n ≥ 5) land on the largest run threshold.
fn governing_study(dir: &Path) -> PathBuf {
    let ship = repo_path("studies/ships/kvlcc2.toml");
    let text = format!(
        r#"
name = "governing"
seed = 42
ship = "{}"

[environment]
model = "distributions"
hs_m = {{ distribution = "uniform", min = 4.0, max = 6.0 }}
tp_s = {{ distribution = "uniform", min = 8.0, max = 12.0 }}
wind_speed_kn = {{ distribution = "uniform", min = 20.0, max = 40.0 }}
spreading = "cos_n"
components = 24
gust_components = 24

[[scenarios]]
name = "advance"
kind = "advance_into_weather"
initial_speed_kn = 1.0
duration_s = 300.0
rtol = 1e-4
[scenarios.criteria]
window_s = 100.0

[sampling]
design = "sobol"
runs = 6
runs_per_part = 2

[power_search]
mcr_fraction = [0.02, 1.0]
tolerance_fraction = 0.125
target_pass_probability = 0.5

[output]
worst_runs = 1
variance_replicates = {{ runs = 2, seeds = 1 }}
"#,
        ship.display()
    );
    let path = dir.join("governing.toml");
    std::fs::write(&path, text).unwrap();
    path
}

/// (mcr_kw, pass) of every search row of `run`, from the part files of `out`.
fn search_rows(out: &Path, run: u64) -> Vec<(f64, bool)> {
    use arrow_array::{Array, BooleanArray, Float64Array, StringArray, UInt64Array};
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let mut rows = Vec::new();
    for entry in std::fs::read_dir(out.join("runs")).unwrap() {
        let file = std::fs::File::open(entry.unwrap().path()).unwrap();
        for batch in ParquetRecordBatchReaderBuilder::try_new(file)
            .unwrap()
            .build()
            .unwrap()
        {
            let batch = batch.unwrap();
            let col = |n: &str| batch.column_by_name(n).unwrap().clone();
            let (r, e, p, m) = (
                col("run_index"),
                col("evaluation"),
                col("pass"),
                col("mcr_kw"),
            );
            let r = r.as_any().downcast_ref::<UInt64Array>().unwrap();
            let e = e.as_any().downcast_ref::<StringArray>().unwrap();
            let p = p.as_any().downcast_ref::<BooleanArray>().unwrap();
            let m = m.as_any().downcast_ref::<Float64Array>().unwrap();
            for i in 0..batch.num_rows() {
                if r.value(i) == run && e.value(i) == "search" {
                    rows.push((m.value(i), p.value(i)));
                }
            }
        }
    }
    rows
}

#[test]
fn diagnostics_are_taken_at_the_governing_power() {
    let dir = temp_dir("governing");
    let study = governing_study(&dir);
    let out = dir.join("out");
    run_ok(&[
        "study",
        "run",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
        "--quiet",
    ]);
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verdict.json")).unwrap()).unwrap();
    let var = &v["variants"][0];
    assert_eq!(var["minimum_mcr"]["status"], "found", "{var}");
    let governing = var["minimum_mcr"]["upper_bound_kw"].as_f64().unwrap();
    let d = &var["diagnostics"];
    assert_eq!(d["at"], "minimum_mcr", "{d}");
    assert_eq!(d["mcr_kw"].as_f64().unwrap(), governing);
    let grid = d["grid_kw"].as_f64().unwrap();
    let runs = d["governing_runs"].as_array().unwrap();
    assert!(
        !runs.is_empty(),
        "the runs that set the minimum are named: {d}"
    );
    for g in runs {
        let run = g["run_index"].as_u64().unwrap();
        assert_eq!(g["threshold_kw"].as_f64().unwrap(), governing);
        // Simulated again at the governing power, it passes there...
        assert_eq!(g["pass"], true, "run {run} at {governing} kW: {g}");
        // ... and its bisection saw it fail one grid level below.
        let below = search_rows(&out, run)
            .into_iter()
            .find(|(mcr, _)| (mcr - (governing - grid)).abs() < 1e-6 * governing)
            .unwrap_or_else(|| panic!("run {run}: no search row at {} kW", governing - grid));
        assert!(
            !below.1,
            "run {run} passes one grid level below the minimum"
        );
    }
    // The failure map and failed criteria are those of the governing power: every run that
    // does not set the minimum passes there too, so none fails.
    let scenario = &d["scenarios"][0];
    let failures: u64 = scenario["failure_map"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["failures"].as_u64().unwrap())
        .sum();
    assert_eq!(
        failures,
        scenario["runs"].as_u64().unwrap() - scenario["passes"].as_u64().unwrap()
    );
    assert_eq!(d["passes"].as_u64().unwrap(), 6);
    // The bin edges of both failure maps are what they stand for, whole multiples of the
    // default bins (1 s, 30°) as written in JSON: 60, not 59.99999999999999.
    let mut edges = 0;
    for map in [
        &var["scenarios"][0]["failure_map"],
        &scenario["failure_map"],
    ] {
        for c in map.as_array().unwrap() {
            for (key, step) in [("tp_s", 1.0), ("initial_weather_on_bow_deg", 30.0)] {
                for e in c[key].as_array().unwrap() {
                    let e = e.as_f64().unwrap();
                    assert_eq!(e, (e / step).round() * step, "{key} edge {e} in {c}");
                    edges += 1;
                }
            }
        }
    }
    assert!(edges >= 8, "{edges} edges");
    // The governing runs' time series, labelled by the power they were simulated at.
    let first = runs[0]["run_index"].as_u64().unwrap();
    let series = out.join(format!(
        "timeseries/baseline-run{first:06}-advance-governing.parquet"
    ));
    assert!(series.exists(), "{}", series.display());
    // The report and verdict.md say what the minimum means and at which power they look.
    let md = std::fs::read_to_string(out.join("verdict.md")).unwrap();
    assert!(
        md.contains("the governing power (the minimum MCR)")
            && md.contains("Runs that set the minimum power"),
        "{md}"
    );
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("diagnostics at the governing power")
            && report.contains("Spearman")
            && report.contains("Project criteria")
            && report.contains("Estimated inputs of baseline")
            && report.contains("engine.mcr_kw = 29000.0"),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
