//! Golden test: a tiny study (4 Sobol runs, two variants, two scenarios, a power search) and a
//! digest of a canonical form of everything it concludes, compared with a committed
//! `(size, digest)` pair in `tests/golden/tiny_study.digest`, the way rapier's snapshot tests
//! keep one.
//!
//! The canonical form is independent of byte layout and key order: every column value of every
//! run row (rows sorted, columns by name) and every verdict field (keys sorted), numbers
//! printed to 9 significant digits so that a refactor that only reorders floating-point
//! operations (last-bit noise) keeps the digest, while any change of a result does not.
//! Fields that name the checkout (`ship_file`), the tool version and the input digest (which
//! hashes the absolute ship path) are left out.
//!
//! A deliberate behaviour change updates the committed pair in its own commit that says which
//! results changed and why. On a mismatch the test writes the canonical text it computed to
//! `$CARGO_TARGET_TMPDIR/golden/tiny_study.txt`, to diff against the same file from the parent
//! commit.

mod common;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

use arrow_array::{Array, BooleanArray, Float64Array, Int64Array, StringArray, UInt64Array};
use arrow_schema::DataType;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde_json::Value;

const DIGEST_FILE: &str = "tests/golden/tiny_study.digest";

/// Verdict fields that depend on the checkout or the build, not on the results.
const VOLATILE_VERDICT_KEYS: &[&str] = &["weatherly_version", "input_digest", "ship_file"];

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("weatherly-golden-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A number as the canonical form writes it: 9 significant digits, -0 as 0.
fn number(x: f64) -> String {
    if x.is_nan() {
        "NaN".to_string()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_string()
    } else if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:.8e}")
    }
}

fn cell(column: &dyn Array, row: usize) -> String {
    if column.is_null(row) {
        return "null".to_string();
    }
    let any = column.as_any();
    match column.data_type() {
        DataType::Float64 => number(any.downcast_ref::<Float64Array>().unwrap().value(row)),
        DataType::UInt64 => any
            .downcast_ref::<UInt64Array>()
            .unwrap()
            .value(row)
            .to_string(),
        DataType::Int64 => any
            .downcast_ref::<Int64Array>()
            .unwrap()
            .value(row)
            .to_string(),
        DataType::Boolean => any
            .downcast_ref::<BooleanArray>()
            .unwrap()
            .value(row)
            .to_string(),
        DataType::Utf8 => format!(
            "{:?}",
            any.downcast_ref::<StringArray>().unwrap().value(row)
        ),
        other => panic!("golden test: add a canonical form for column type {other:?}"),
    }
}

/// Every run row of every part, one line each: `name=value` by column name; lines sorted.
fn canonical_rows(out: &Path) -> Vec<String> {
    let mut lines = Vec::new();
    let mut parts: Vec<PathBuf> = std::fs::read_dir(out.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "parquet"))
        .collect();
    parts.sort();
    assert!(!parts.is_empty(), "no part files in {}", out.display());
    for part in parts {
        let file = std::fs::File::open(&part).unwrap();
        let reader = ParquetRecordBatchReaderBuilder::try_new(file)
            .unwrap()
            .build()
            .unwrap();
        for batch in reader {
            let batch = batch.unwrap();
            let schema = batch.schema();
            let mut order: Vec<usize> = (0..schema.fields().len()).collect();
            order.sort_by(|&a, &b| schema.field(a).name().cmp(schema.field(b).name()));
            for row in 0..batch.num_rows() {
                let fields: Vec<String> = order
                    .iter()
                    .map(|&c| {
                        format!(
                            "{}={}",
                            schema.field(c).name(),
                            cell(batch.column(c).as_ref(), row)
                        )
                    })
                    .collect();
                lines.push(fields.join(";"));
            }
        }
    }
    lines.sort();
    lines
}

/// A JSON value with sorted keys and canonical numbers, one leaf per line (`path=value`).
fn canonical_json(value: &Value, path: &str, lines: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            let mut keys: Vec<&String> = map.keys().collect();
            keys.sort();
            for k in keys {
                if VOLATILE_VERDICT_KEYS.contains(&k.as_str()) {
                    continue;
                }
                canonical_json(&map[k], &format!("{path}.{k}"), lines);
            }
            if map.is_empty() {
                lines.push(format!("{path}={{}}"));
            }
        }
        Value::Array(items) => {
            for (i, item) in items.iter().enumerate() {
                canonical_json(item, &format!("{path}[{i}]"), lines);
            }
            if items.is_empty() {
                lines.push(format!("{path}=[]"));
            }
        }
        Value::Number(n) => lines.push(format!("{path}={}", number(n.as_f64().unwrap()))),
        Value::String(s) => lines.push(format!("{path}={s:?}")),
        Value::Bool(b) => lines.push(format!("{path}={b}")),
        Value::Null => lines.push(format!("{path}=null")),
    }
}

#[test]
fn tiny_study_results_match_the_committed_digest() {
    let dir = temp_dir("tiny");
    let study = common::tiny_study(&dir, 4);
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args(["study", "run"])
        .arg(&study)
        .arg("--out")
        .arg(&out)
        .args(["--threads", "2", "--quiet", "--no-report"])
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "study run failed: {}",
        String::from_utf8_lossy(&run.stderr)
    );

    let mut text = String::from("# run rows\n");
    for line in canonical_rows(&out) {
        writeln!(text, "{line}").unwrap();
    }
    text.push_str("# verdict\n");
    let verdict: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("verdict.json")).unwrap()).unwrap();
    let mut lines = Vec::new();
    canonical_json(&verdict, "", &mut lines);
    for line in lines {
        writeln!(text, "{line}").unwrap();
    }

    let actual = format!(
        "{} {:016x}",
        text.len(),
        weatherly::math::fnv1a(text.as_bytes())
    );
    let expected = std::fs::read_to_string(common::repo_path(DIGEST_FILE))
        .unwrap_or_else(|e| panic!("{DIGEST_FILE}: {e}"));
    let expected = expected
        .lines()
        .find(|l| !l.starts_with('#') && !l.trim().is_empty())
        .unwrap_or("")
        .trim();
    if actual != expected {
        let dump = Path::new(env!("CARGO_TARGET_TMPDIR")).join("golden");
        std::fs::create_dir_all(&dump).unwrap();
        let dump = dump.join("tiny_study.txt");
        std::fs::write(&dump, &text).unwrap();
        panic!(
            "the tiny study's results changed: (size, digest) {actual}, committed {expected} in \
             {DIGEST_FILE}. The canonical text is in {}. If the change is deliberate, commit the \
             new pair on its own and say which results changed and why.",
            dump.display()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
