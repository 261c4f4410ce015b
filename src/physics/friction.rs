//! The ITTC-1957 model–ship correlation line, the skin-friction coefficient shared by the
//! resistance models ([`super::resistance`]'s ITTC-1978 scaling and [`super::holtrop`]). It
//! sits below both so that neither imports the other for it.

/// Reynolds numbers below this are clamped before the ITTC-1957 line is evaluated: the line
/// has a pole at Rn = 100 and no meaning in laminar flow.
pub(crate) const MIN_FRICTION_REYNOLDS: f64 = 1.0e5;

/// ITTC-1957 model–ship correlation line C_F = 0.075/(log₁₀Rn − 2)² [-] (8th ITTC, Madrid
/// 1957), with the Reynolds number Rn [-] clamped below at [`MIN_FRICTION_REYNOLDS`].
pub(crate) fn ittc1957_friction(reynolds: f64) -> f64 {
    let l = reynolds.max(MIN_FRICTION_REYNOLDS).log10() - 2.0;
    0.075 / (l * l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ittc1957_reference_value() {
        // Rn = 2.14e9: log₁₀Rn − 2 = 7.3304, 0.075/7.3304² = 1.3957e-3.
        assert!((ittc1957_friction(2.14e9) - 1.395e-3).abs() < 2e-6);
        // Clamped below: no pole at Rn = 100.
        assert_eq!(
            ittc1957_friction(1.0),
            ittc1957_friction(MIN_FRICTION_REYNOLDS)
        );
    }
}
