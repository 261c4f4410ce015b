//! Numbers as messages print them: the shortest form that reads back to the value, never
//! Rust's debug formatting or a 300-digit float.

/// A number as a person writes it: the shortest form that reads back to the same value, in
/// scientific notation when plain digits would be long (|x| ≥ 1e7 or < 1e-4).
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// An optional number as written, or `(not given)`.
pub(crate) fn optional(x: Option<f64>) -> String {
    x.map_or_else(|| "(not given)".to_string(), number)
}

/// A list of numbers as TOML writes it: `[1, 2.5, 1e9]`.
pub(crate) fn list(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|x| number(*x)).collect();
    format!("[{}]", items.join(", "))
}

/// A computed number (not one the user wrote) to `significant` digits, as [`number`] prints it.
pub(crate) fn rounded(x: f64, significant: usize) -> String {
    match format!("{:.*e}", significant.saturating_sub(1), x).parse::<f64>() {
        Ok(r) => number(r),
        Err(_) => number(x),
    }
}
