//! The mean-drift table file: CSV with the units in the header, one row per (ω, β_w, U).
//!
//! ```text
//! # comment lines start with '#'
//! omega_rad_s,heading_deg,speed_mps,surge_n_m2,sway_n_m2,roll_nm_m2,yaw_nm_m2
//! 0.30,-170,0.0,-1234.5,56.7,0.0,8901.2
//! ```
//!
//! `heading_deg` is weatherly's relative wave angle β_w (the direction the waves travel to,
//! relative to the bow): 0 following sea, 180 head sea, +90 waves travelling to starboard
//! (coming from port). Loads are per unit wave amplitude squared, about midship, body axes
//! (X forward, Y starboard, K starboard down, N bow to starboard). The grid must be complete:
//! every combination of the listed frequencies, headings and speeds.

use crate::config::TableError;
use crate::config::check::TableSource;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use crate::physics::wave_drift::{WAVE_DRIFT_DOF, WaveDriftTable, wrap_angle};

/// The header line, exactly.
pub(crate) const HEADER: &str =
    "omega_rad_s,heading_deg,speed_mps,surge_n_m2,sway_n_m2,roll_nm_m2,yaw_nm_m2";

/// Reads a drift table file; errors name the file and line.
pub fn read(path: &Path) -> Result<WaveDriftTable, TableError> {
    parse(&read_text(path)?, &path.display().to_string())
}

/// The text of a drift table file, unparsed (for [`parse`]).
pub(crate) fn read_text(path: &Path) -> Result<String, TableError> {
    crate::config::check::read_input(path).map_err(|source| TableError::Read {
        what: WHAT,
        path: path.to_path_buf(),
        source,
    })
}

/// What the messages call this table.
const WHAT: &str = "drift table";

/// Parses drift-table text; `source` names it in messages.
pub fn parse(text: &str, source: &str) -> Result<WaveDriftTable, TableError> {
    let table = TableSource {
        what: WHAT,
        name: source,
    };
    let at = |line: usize, problem: String| table.line(line, problem);
    let whole = |problem: String| table.whole(problem);
    let mut header_seen = false;
    // Keys are bit patterns of the grid values (exactly as written), kept sorted by value.
    let mut points: BTreeMap<(u64, u64, u64), [f64; WAVE_DRIFT_DOF]> = BTreeMap::new();
    let mut speeds = Vec::new();
    let mut headings = Vec::new();
    let mut omegas = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        if !header_seen {
            if line.replace(' ', "") != HEADER {
                return Err(at(
                    number,
                    format!("expected the header `{HEADER}`, found `{line}`"),
                ));
            }
            header_seen = true;
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if fields.len() != 7 {
            return Err(at(
                number,
                format!("expected 7 comma-separated numbers, found {}", fields.len()),
            ));
        }
        let mut v = [0.0; 7];
        for (slot, (field, name)) in v.iter_mut().zip(fields.iter().zip(HEADER.split(','))) {
            *slot = field
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    at(
                        number,
                        format!("column `{name}` = `{field}` is not a finite number"),
                    )
                })?;
        }
        let (omega, heading_deg, speed) = (v[0], v[1], v[2]);
        if omega <= 0.0 {
            return Err(at(
                number,
                format!(
                    "omega_rad_s = {}: must be > 0",
                    crate::config::check::number(omega)
                ),
            ));
        }
        if speed < 0.0 {
            return Err(at(
                number,
                format!(
                    "speed_mps = {}: must be ≥ 0",
                    crate::config::check::number(speed)
                ),
            ));
        }
        let beta = wrap_angle(heading_deg.to_radians());
        let key = (speed.to_bits(), beta.to_bits(), omega.to_bits());
        if points.insert(key, [v[3], v[4], v[5], v[6]]).is_some() {
            return Err(at(
                number,
                format!(
                    "the point ω = {omega}, heading = {heading_deg}°, U = {speed} appears twice"
                ),
            ));
        }
        speeds.push(speed);
        headings.push(beta);
        omegas.push(omega);
    }
    if !header_seen || points.is_empty() {
        return Err(whole(format!(
            "no data (expected the header `{HEADER}` and rows)"
        )));
    }
    for g in [&mut speeds, &mut headings, &mut omegas] {
        g.sort_by(f64::total_cmp);
        g.dedup();
    }
    let mut values = Vec::with_capacity(speeds.len() * headings.len() * omegas.len());
    for &s in &speeds {
        for &h in &headings {
            for &o in &omegas {
                let v = points.get(&(s.to_bits(), h.to_bits(), o.to_bits())).ok_or_else(|| {
                    whole(format!(
                        "the grid is incomplete: no row for ω = {o} rad/s, heading = {:.4}°, U = {s} m/s",
                        h.to_degrees()
                    ))
                })?;
                values.push(*v);
            }
        }
    }
    let table = WaveDriftTable {
        speeds_mps: speeds,
        headings_rad: headings,
        omegas_rad_s: omegas,
        values,
    };
    table.validate().map_err(|e| whole(e.to_string()))?;
    Ok(table)
}

/// Formats a table in the file format, with a comment line describing its origin.
pub(crate) fn format(table: &WaveDriftTable, comment: &str) -> String {
    let mut out = String::new();
    for line in comment.lines() {
        let _ = writeln!(out, "# {line}");
    }
    let _ = writeln!(
        out,
        "# heading_deg: relative wave travel direction (0 following, 180 head, +90 to starboard); loads per unit amplitude squared about midship"
    );
    let _ = writeln!(out, "{HEADER}");
    let (nh, no) = (table.headings_rad.len(), table.omegas_rad_s.len());
    for (s, speed) in table.speeds_mps.iter().enumerate() {
        for (h, beta) in table.headings_rad.iter().enumerate() {
            for (o, omega) in table.omegas_rad_s.iter().enumerate() {
                let v = table.values[(s * nh + h) * no + o];
                let _ = writeln!(
                    out,
                    "{omega},{},{speed},{},{},{},{}",
                    beta.to_degrees(),
                    v[0],
                    v[1],
                    v[2],
                    v[3]
                );
            }
        }
    }
    out
}

/// Writes a table atomically (temporary file, then rename).
pub fn write(path: &Path, table: &WaveDriftTable, comment: &str) -> Result<(), TableError> {
    crate::output::write_text_atomic(path, &format(table, comment)).map_err(|source| {
        TableError::Write {
            what: WHAT,
            path: path.to_path_buf(),
            source,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> String {
        let mut s = String::from("# test\n");
        s.push_str(HEADER);
        s.push('\n');
        for u in [0.0, 2.0] {
            for h in [-90.0, 0.0, 90.0, 180.0] {
                for w in [0.5, 1.0] {
                    s.push_str(&format!(
                        "{w},{h},{u},{},{},0,{}\n",
                        -w - u,
                        h / 90.0,
                        h * w
                    ));
                }
            }
        }
        s
    }

    #[test]
    fn round_trip() {
        let t = parse(&sample(), "sample").unwrap();
        assert_eq!(t.speeds_mps, vec![0.0, 2.0]);
        assert_eq!(t.omegas_rad_s, vec![0.5, 1.0]);
        assert_eq!(t.headings_rad.len(), 4);
        let again = parse(&format(&t, "again"), "again").unwrap();
        assert_eq!(t.values, again.values);
        assert_eq!(t.coefficients(1.0, 0.0, 2.0)[0], -3.0);
    }

    #[test]
    fn errors_name_the_problem() {
        let e = parse(&sample().replace("0.5,0,0,", "0.5,0,0,x"), "f.csv")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("f.csv") && e.contains("line") && e.contains("surge_n_m2"),
            "{e}"
        );
        let text = sample();
        let mut lines: Vec<&str> = text.lines().collect();
        lines.remove(5);
        let e = parse(&lines.join("\n"), "f.csv").unwrap_err().to_string();
        assert!(e.contains("incomplete"), "{e}");
        let e = parse("omega,heading\n1,2", "f.csv")
            .unwrap_err()
            .to_string();
        assert!(e.contains("header"), "{e}");
        // Numbers in messages as written, not with hundreds of digits.
        for (row, needle) in [
            ("-1e300,0,0,0,0,0,0", "omega_rad_s = -1e300: must be > 0"),
            ("1,0,-1e-300,0,0,0,0", "speed_mps = -1e-300: must be ≥ 0"),
        ] {
            let e = parse(&format!("{HEADER}\n{row}\n"), "f.csv")
                .unwrap_err()
                .to_string();
            assert!(e.contains(needle), "{e}");
        }
    }
}
