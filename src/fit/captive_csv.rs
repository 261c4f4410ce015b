//! Captive-test CSV files for `weatherly fit hull`.
//!
//! ```text
//! # basis: prime_l2          (forces ÷ ½ρU²L², moments ÷ ½ρU²L³; or mmg_ld: ÷ ½ρU²Ld, ÷ ½ρU²L²d)
//! kind,speed_kn,v_prime,r_prime,x_prime,y_prime,n_prime,u_y
//! static_drift,6,-0.0872,0,-7.50e-4,6.20e-4,3.50e-4,2e-5
//! ```
//!
//! `kind` is the type of test, one of [`KINDS`]: `static_drift` (oblique towing, r' = 0),
//! `cmt` (circular motion, r' ≠ 0) or `combined` (drift and rotation, r' ≠ 0), optionally
//! followed by `_` and a label of letters, digits and `_` that keeps a series apart for
//! `--exclude-kind` (`cmt_6kn_suspect`). Every column appears once.
//!
//! Required columns: `kind`, `v_prime`, `r_prime` and at least one of `x_prime`, `y_prime`,
//! `n_prime`, `k_prime`. Optional: `speed_kn` and uncertainties `u_x`, `u_y`, `u_n`, `u_k`
//! (the fit then weights by 1/u²). An empty cell means "not measured". v' = v/U with v positive
//! to starboard, so a drift angle β > 0 (MMG: β = atan(−v/u)) has v' = −sin β; r' = rL/U
//! positive turning to starboard. The `# basis:` line is mandatory: data on the prime-L² basis
//! are converted to the MMG L·d basis (× L/d) with the ship's Lpp and draught.

use std::path::Path;

use super::CaptivePoint;
use crate::config::TableError;
use crate::config::check::TableSource;

/// What the messages call these files.
const WHAT: &str = "captive tests";

/// The test types a `kind` starts with.
pub const KINDS: [&str; 3] = ["static_drift", "cmt", "combined"];

/// The test type of `kind` (one of [`KINDS`], alone or followed by `_` and a label of ASCII
/// letters, digits and `_`), if it is one.
/// Smallest and largest standard uncertainty of a load [-]: 1/u⁴ stays a finite, normal
/// `f64` (binary64 spans about 1e±308).
const UNCERTAINTY_MIN: f64 = 1e-75;
/// See [`UNCERTAINTY_MIN`].
const UNCERTAINTY_MAX: f64 = 1e75;

fn test_type(kind: &str) -> Option<&'static str> {
    KINDS.into_iter().find(|base| {
        kind == *base
            || kind
                .strip_prefix(base)
                .and_then(|r| r.strip_prefix('_'))
                .is_some_and(|label| {
                    !label.is_empty()
                        && !label.ends_with('_')
                        && label.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                })
    })
}

/// The non-dimensionalisation of a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Basis {
    /// Forces ÷ ½ρU²L², moments ÷ ½ρU²L³ (Son & Nomoto; the seed paper's tables).
    PrimeL2,
    /// Forces ÷ ½ρU²Ld, moments ÷ ½ρU²L²d (MMG).
    MmgLd,
}

/// Reads a captive-test file and converts it to the MMG L·d basis for a ship of `lpp_m`,
/// `draught_m`.
pub fn read(
    path: &Path,
    lpp_m: f64,
    draught_m: f64,
) -> Result<(Vec<CaptivePoint>, Basis), TableError> {
    let text = crate::config::check::read_input(path).map_err(|source| TableError::Read {
        what: WHAT,
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, &path.display().to_string(), lpp_m, draught_m)
}

/// Parses captive-test text; `source` names it in messages.
pub fn parse(
    text: &str,
    source: &str,
    lpp_m: f64,
    draught_m: f64,
) -> Result<(Vec<CaptivePoint>, Basis), TableError> {
    let table = TableSource {
        what: WHAT,
        name: source,
    };
    let at = |line: usize, problem: String| table.line(line, problem);
    let whole = |problem: String| table.whole(problem);
    let mut basis = None;
    let mut header: Option<Vec<String>> = None;
    let mut points = vec![];
    for (index, raw_line) in text.lines().enumerate() {
        let number = index + 1;
        let line = raw_line.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            if let Some(value) = comment.trim().strip_prefix("basis:") {
                let value = value.split_whitespace().next().unwrap_or("");
                basis = Some(match value {
                    "prime_l2" => Basis::PrimeL2,
                    "mmg_ld" => Basis::MmgLd,
                    other => {
                        return Err(at(
                            number,
                            format!("basis `{other}`: must be `prime_l2` or `mmg_ld`"),
                        ));
                    }
                });
            }
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let Some(names) = &header else {
            let names: Vec<String> = fields.iter().map(|s| s.to_string()).collect();
            for required in ["kind", "v_prime", "r_prime"] {
                if !names.iter().any(|n| n == required) {
                    return Err(at(number, format!("the header has no `{required}` column")));
                }
            }
            let known = [
                "kind", "speed_kn", "v_prime", "r_prime", "x_prime", "y_prime", "n_prime",
                "k_prime", "u_x", "u_y", "u_n", "u_k",
            ];
            if let Some(unknown) = names.iter().find(|n| !known.contains(&n.as_str())) {
                return Err(at(
                    number,
                    format!("unknown column `{unknown}` (allowed: {})", known.join(", ")),
                ));
            }
            // A repeated column would leave it open which value is the measurement (only the
            // first was read).
            for (j, name) in names.iter().enumerate() {
                if let Some(first) = names[..j].iter().position(|n| n == name) {
                    return Err(at(
                        number,
                        format!(
                            "column `{name}` appears twice (columns {} and {}); each column appears once",
                            first + 1,
                            j + 1
                        ),
                    ));
                }
            }
            header = Some(names);
            continue;
        };
        if fields.len() != names.len() {
            return Err(at(
                number,
                format!("{} fields for {} columns", fields.len(), names.len()),
            ));
        }
        let get = |name: &str| -> Result<Option<f64>, TableError> {
            match names.iter().position(|n| n == name) {
                None => Ok(None),
                Some(i) if fields[i].is_empty() => Ok(None),
                Some(i) => fields[i]
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .map(Some)
                    .ok_or_else(|| {
                        at(
                            number,
                            format!("column `{name}` = `{}` is not a finite number", fields[i]),
                        )
                    }),
            }
        };
        let kind_index = names.iter().position(|n| n == "kind").unwrap_or(0);
        let v = get("v_prime")?.ok_or_else(|| at(number, "`v_prime` is empty".to_string()))?;
        let r = get("r_prime")?.ok_or_else(|| at(number, "`r_prime` is empty".to_string()))?;
        // v' = v/U with U = √(u² + v²) (MMG, Yasukawa & Yoshimura 2015, §2), so |v'| ≤ 1; a
        // value beyond is a wrong column or unit, and made the fit look singular.
        if !(-1.0..=1.0).contains(&v) {
            return Err(at(
                number,
                format!(
                    "v_prime = {}: allowed range is -1 to 1 (v' = v/U)",
                    crate::config::format::number(v)
                ),
            ));
        }
        let loads = [
            get("x_prime")?,
            get("y_prime")?,
            get("n_prime")?,
            get("k_prime")?,
        ];
        if loads.iter().all(Option::is_none) {
            return Err(at(number, "no load measured".to_string()));
        }
        let uncertainty = [get("u_x")?, get("u_y")?, get("u_n")?, get("u_k")?];
        if let Some(u) = uncertainty.iter().flatten().find(|u| **u <= 0.0) {
            return Err(at(
                number,
                format!(
                    "uncertainty {} must be > 0",
                    crate::config::format::number(*u)
                ),
            ));
        }
        // The fit weights a point by 1/u², and its normal equations square that again: beyond
        // these bounds a weight overflows (or vanishes), and the fit reported a "singular"
        // problem instead of the value that caused it.
        if let Some(u) = uncertainty
            .iter()
            .flatten()
            .find(|u| !(UNCERTAINTY_MIN..=UNCERTAINTY_MAX).contains(*u))
        {
            return Err(at(
                number,
                format!(
                    "uncertainty {}: {} (the fit weights by 1/u²)",
                    crate::config::format::number(*u),
                    crate::config::Range::new(UNCERTAINTY_MIN, UNCERTAINTY_MAX)
                ),
            ));
        }
        let kind = fields[kind_index];
        let Some(test) = test_type(kind) else {
            return Err(at(
                number,
                format!(
                    "column `kind` = `{}`: allowed are {}, alone or followed by `_` and a label of letters, digits and `_` (e.g. cmt_6kn_suspect)",
                    kind.escape_debug(),
                    KINDS.join(", ")
                ),
            ));
        };
        // The kind must describe the motion: only a rotating test has r' ≠ 0.
        let rotates = r != 0.0;
        if rotates != (test != "static_drift") {
            return Err(at(
                number,
                format!(
                    "kind `{kind}` with r_prime = {}: a static_drift test has r_prime = 0, a cmt or combined test r_prime ≠ 0",
                    crate::config::format::number(r)
                ),
            ));
        }
        points.push(CaptivePoint {
            kind: kind.to_string(),
            speed_kn: get("speed_kn")?,
            v_prime: v,
            r_prime: r,
            loads,
            uncertainty,
        });
    }
    let basis = basis.ok_or_else(|| {
        whole(
            "no `# basis: prime_l2` or `# basis: mmg_ld` line (the non-dimensionalisation must be stated)"
                .to_string(),
        )
    })?;
    if points.is_empty() {
        return Err(whole("no data rows".to_string()));
    }
    if basis == Basis::PrimeL2 {
        // X'(MMG) = X'(L²)·L/d, the same factor for every load: the two bases differ only in the
        // reference area (L² against L·d) and length (L in both).
        let factor = lpp_m / draught_m;
        for p in &mut points {
            for v in p.loads.iter_mut().chain(p.uncertainty.iter_mut()).flatten() {
                *v *= factor;
            }
        }
    }
    Ok((points, basis))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_converts_the_basis() {
        let text = "# basis: prime_l2\nkind,v_prime,r_prime,y_prime,u_y\nstatic_drift,-0.1,0,0.001,1e-5\ncmt,0,0.2,,\n";
        let err = parse(text, "t.csv", 355.0, 14.5);
        // The second row measures nothing: rejected with its line number.
        assert!(err.unwrap_err().to_string().contains("line 4"));
        let text =
            "# basis: prime_l2\nkind,v_prime,r_prime,y_prime,u_y\nstatic_drift,-0.1,0,0.001,1e-5\n";
        let (pts, basis) = parse(text, "t.csv", 355.0, 14.5).unwrap();
        assert_eq!(basis, Basis::PrimeL2);
        assert!((pts[0].loads[1].unwrap() - 0.001 * 355.0 / 14.5).abs() < 1e-15);
        assert!((pts[0].uncertainty[1].unwrap() - 1e-5 * 355.0 / 14.5).abs() < 1e-18);
    }

    #[test]
    fn unknown_kinds_and_repeated_columns_are_refused() {
        let parse_rows = |header: &str, rows: &str| {
            parse(
                &format!("# basis: mmg_ld\n{header}\n{rows}"),
                "t.csv",
                1.0,
                1.0,
            )
        };
        let header = "kind,v_prime,r_prime,y_prime";
        // A misspelt kind was fitted as a kind of its own (and escaped --exclude-kind).
        for (rows, needles) in [
            (
                "statc_drift,-0.1,0,1\n",
                &["line 3", "column `kind` = `statc_drift`", "static_drift"][..],
            ),
            (",-0.1,0,1\n", &["line 3", "column `kind` = ``"]),
            ("static_drift_,-0.1,0,1\n", &["`static_drift_`"]),
            ("cmt label,0,0.2,1\n", &["`cmt label`"]),
            // The kind must fit the motion: a static drift test does not rotate, a circular
            // motion test does.
            (
                "static_drift,-0.1,0.2,1\n",
                &["line 3", "static_drift", "r_prime"],
            ),
            ("cmt,0,0,1\n", &["line 3", "cmt", "r_prime"]),
        ] {
            let e = parse_rows(header, rows).unwrap_err().to_string();
            for n in needles {
                assert!(e.contains(n), "{rows:?}: {e}");
            }
        }
        for kind in [
            "static_drift",
            "static_drift_efd",
            "cmt_6kn_suspect",
            "combined_2",
        ] {
            let r = if kind.starts_with("static") { 0.0 } else { 0.2 };
            let (pts, _) = parse_rows(header, &format!("{kind},-0.1,{r},1\n")).unwrap();
            assert_eq!(pts[0].kind, kind);
        }
        // A repeated column: which of the two values is the measurement?
        let e = parse_rows("kind,v_prime,r_prime,y_prime,y_prime", "cmt,0,0.2,1,2\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 2") && e.contains("`y_prime`") && e.contains("columns 4 and 5"),
            "{e}"
        );
        // Numbers in messages read as written.
        let e = parse_rows("kind,v_prime,r_prime,y_prime,u_y", "cmt,0,0.2,1,-1e-300\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("-1e-300"), "{e}");
    }

    #[test]
    fn errors_name_the_problem() {
        let e = parse(
            "kind,v_prime,r_prime,y_prime\nstatic_drift,0.1,0,1\n",
            "t.csv",
            1.0,
            1.0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("basis"), "{e}");
        let e = parse(
            "# basis: mmg_ld\nkind,v_prime,r_prime,z_prime\n",
            "t.csv",
            1.0,
            1.0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("z_prime"), "{e}");
        let e = parse(
            "# basis: mmg_ld\nkind,v_prime,r_prime,y_prime\nstatic_drift,x,0,1\n",
            "t.csv",
            1.0,
            1.0,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("line 3") && e.contains("v_prime"), "{e}");
    }

    #[test]
    fn an_uncertainty_whose_weight_overflows_is_refused() {
        // u_y = 1e-300 gave the weight 1/u = 1e300, whose square overflows: the fit then
        // reported the tests as "singular" instead of naming the value.
        let text = |u: &str| {
            format!("# basis: mmg_ld\nkind,v_prime,r_prime,y_prime,u_y\nstatic_drift,0.1,0,1,{u}\n")
        };
        for u in ["1e-300", "1e-76", "1e300"] {
            let e = parse(&text(u), "t.csv", 1.0, 1.0).unwrap_err().to_string();
            assert!(
                e.contains("line 3")
                    && e.contains(&format!("uncertainty {u}"))
                    && e.contains("allowed range is 1e-75 to 1e75"),
                "{e}"
            );
        }
        for u in ["1e-75", "0.01", "1e75"] {
            parse(&text(u), "t.csv", 1.0, 1.0).unwrap();
        }
    }
}
