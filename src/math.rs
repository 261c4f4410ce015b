//! Numeric helpers shared by every layer: locating a value in a tabulated grid (the one
//! linear-interpolation primitive of the drift, engine, resistance, wave, wind and spectrum
//! tables), a 4×4 linear solve, a fast sincos and the FNV-1a hash. No I/O, no allocation.

/// The segment of an increasing grid that holds `x`: `(i, t)` with `grid[i] ≤ x ≤ grid[i+1]`
/// and `t = (x − grid[i])/(grid[i+1] − grid[i])` the weight of the upper node, so that a
/// linearly interpolated value is `v[i] + t·(v[i+1] − v[i])`.
///
/// Clamped: below the grid `(0, 0)`, above it `(n − 2, 1)`. A grid of fewer than two nodes gives
/// `(0, 0)`. A NaN `x` gives `(0, NaN)`: the index stays in range and the interpolated value is
/// NaN, so a diverged state propagates to the result (where the caller's divergence check sees
/// it) instead of indexing out of bounds.
#[inline]
pub(crate) fn bracket(grid: &[f64], x: f64) -> (usize, f64) {
    let n = grid.len();
    if x.is_nan() {
        return (0, f64::NAN);
    }
    if n < 2 || x <= grid[0] {
        return (0, 0.0);
    }
    if x >= grid[n - 1] {
        return (n - 2, 1.0);
    }
    let i = segment_index(grid, |&g| g <= x);
    (i, (x - grid[i]) / (grid[i + 1] - grid[i]))
}

/// Index `i ∈ [0, n − 2]` of the segment that starts at the last node for which
/// `at_or_below(node)` holds, for a predicate that is true on a prefix of `nodes` (`node ≤ x` on
/// an increasing grid; the nodes may be tuples). Clamped into the segment range, so it never
/// underflows or overflows, whatever the predicate (a NaN `x` makes every comparison false and
/// gives 0). `nodes` must hold at least 2 nodes.
#[inline]
pub fn segment_index<T>(nodes: &[T], at_or_below: impl FnMut(&T) -> bool) -> usize {
    debug_assert!(nodes.len() >= 2, "a segment needs two nodes");
    nodes
        .partition_point(at_or_below)
        .saturating_sub(1)
        .min(nodes.len().saturating_sub(2))
}

/// Linear interpolation between `a` (t = 0) and `b` (t = 1).
#[inline]
pub(crate) fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + t * (b - a)
}

/// Gaussian elimination with partial pivoting for a 4×4 system. The mass matrix of a validated
/// ship is symmetric positive definite, so a zero pivot cannot occur; should one appear the
/// corresponding unknown is set to zero rather than dividing by zero.
pub(crate) fn solve4(a: [[f64; 4]; 4], b: [f64; 4]) -> [f64; 4] {
    Factorised4::new(a).solve(b)
}

/// The elimination of [`solve4`] done once for a matrix, to be applied to many right-hand
/// sides: the row swaps, the multipliers and the reduced upper triangle. [`Factorised4::solve`]
/// performs on b exactly the operations, in the same order, that [`solve4`] interleaves with the
/// elimination of the matrix (those depend on the matrix alone), so its result is bit-identical
/// to `solve4(matrix, b)`. It keeps the matrix it was built from, so that a caller can check
/// that it still holds for the matrix at hand.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Factorised4 {
    /// The matrix that was factorised.
    matrix: [[f64; 4]; 4],
    /// Row swapped with row `col` at elimination step `col`.
    pivots: [usize; 4],
    /// Multiplier f of row `row` at step `col`, `multipliers[col][row]` (0 where the step
    /// subtracted nothing).
    multipliers: [[f64; 4]; 4],
    /// The eliminated matrix; its upper triangle is used by the back-substitution.
    upper: [[f64; 4]; 4],
}

impl Factorised4 {
    /// Eliminates `a` with partial pivoting (the steps of [`solve4`]).
    pub(crate) fn new(a: [[f64; 4]; 4]) -> Self {
        let matrix = a;
        let mut a = a;
        let mut pivots = [0; 4];
        let mut multipliers = [[0.0; 4]; 4];
        for col in 0..4 {
            let pivot = (col..4)
                .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
                .unwrap_or(col);
            a.swap(col, pivot);
            pivots[col] = pivot;
            let d = a[col][col];
            if d == 0.0 {
                continue;
            }
            for row in col + 1..4 {
                let f = a[row][col] / d;
                if f != 0.0 {
                    let pivot_row = a[col];
                    for (entry, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                        *entry -= f * p;
                    }
                    multipliers[col][row] = f;
                }
            }
        }
        Factorised4 {
            matrix,
            pivots,
            multipliers,
            upper: a,
        }
    }

    /// The matrix this factorisation was built from.
    pub(crate) fn matrix(&self) -> &[[f64; 4]; 4] {
        &self.matrix
    }

    /// x with A x = b, bit-identical to `solve4(A, b)`.
    pub(crate) fn solve(&self, mut b: [f64; 4]) -> [f64; 4] {
        for col in 0..4 {
            b.swap(col, self.pivots[col]);
            for row in col + 1..4 {
                let f = self.multipliers[col][row];
                if f != 0.0 {
                    b[row] -= f * b[col];
                }
            }
        }
        let a = &self.upper;
        let mut x = [0.0; 4];
        for row in (0..4).rev() {
            let d = a[row][row];
            let tail: f64 = (row + 1..4).map(|k| a[row][k] * x[k]).sum();
            x[row] = if d == 0.0 { 0.0 } else { (b[row] - tail) / d };
        }
        x
    }
}

/// Whether this CPU runs the explicit vector kernels ([`fast_sin_cos_avx2`] and the drift
/// sums): AVX2 for the vectors and FMA for the fused multiply-adds, which the portable kernels
/// perform with `f64::mul_add` (correctly rounded both ways, so the results are bit-identical).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn vector_kernels_available() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// The minimax polynomials of fdlibm's `__kernel_sin` and `__kernel_cos` (Sun Microsystems,
/// fdlibm 5.3, `k_sin.c` and `k_cos.c`) on [−π/4, π/4], each within 2⁻⁵⁸ of sin and cos:
/// sin r = r + r³·(S1 + z·(S2 + … + z·S6)) and cos r = 1 − z/2 + z²·(C1 + z·(C2 + … + z·C6)),
/// z = r², innermost coefficient first.
const SIN_COEFFICIENTS: [f64; 6] = [
    1.589_690_995_211_55e-10,
    -2.505_076_025_340_686_3e-8,
    2.755_731_370_707_006_8e-6,
    -1.984_126_982_985_795e-4,
    8.333_333_333_322_49e-3,
    -1.666_666_666_666_663_2e-1,
];
const COS_COEFFICIENTS: [f64; 6] = [
    -1.135_964_755_778_819_5e-11,
    2.087_572_321_298_175e-9,
    -2.755_731_435_139_066_3e-7,
    2.480_158_728_947_673e-5,
    -1.388_888_888_887_411e-3,
    4.166_666_666_666_66e-2,
];

/// Horner's scheme by fused multiply-adds, innermost coefficient first: the order
/// [`fast_sin_cos_avx2`] follows lane by lane.
#[inline(always)]
fn horner(coefficients: &[f64; 6], z: f64) -> f64 {
    coefficients[1..]
        .iter()
        .fold(coefficients[0], |p, &c| p.mul_add(z, c))
}

/// sin and cos of `x` to about 1e-15 absolute: reduction to [−π/4, π/4] by quadrant
/// (two-part π/2, Cody & Waite 1980, *Software Manual for the Elementary Functions*) and the
/// minimax polynomials of degree 13 and 14 of [`SIN_COEFFICIENTS`] and [`COS_COEFFICIENTS`],
/// evaluated by fused multiply-adds. Several times faster than libm's, which matters because
/// the drift synthesis needs one per wave component per node or evaluation. For |x| beyond
/// about 1e9 the reduction loses accuracy as any f64 phase does. [`fast_sin_cos_avx2`] and
/// [`fast_sin_cos_avx512`] are the same on four and eight lanes: the three change together
/// (`the_avx2_sin_cos_is_the_scalar_one_bit_for_bit` and its AVX-512 twin).
/// Without hardware FMA, `mul_add` is a (correctly rounded, slower) library call.
#[inline]
pub(crate) fn fast_sin_cos(x: f64) -> (f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    // Nearest quadrant q by the 1.5·2⁵² trick: pure floating-point arithmetic (no libm
    // `round`, which is a function call on baseline x86-64, and no float-to-int conversion,
    // which has no vector form before AVX-512), and q mod 4 is left in the low mantissa bits.
    const MAGIC: f64 = 6_755_399_441_055_744.0;
    let shifted = x.mul_add(1.0 / FRAC_PI_2, MAGIC);
    let q = shifted - MAGIC;
    let qbits = shifted.to_bits();
    const PI_2_HI: f64 = FRAC_PI_2;
    const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
    let r = (-q).mul_add(PI_2_LO, (-q).mul_add(PI_2_HI, x));
    let z = r * r;
    let s = (r * z).mul_add(horner(&SIN_COEFFICIENTS, z), r);
    let c = (z * z).mul_add(horner(&COS_COEFFICIENTS, z), (-0.5_f64).mul_add(z, 1.0));
    // Quadrant q mod 4 selects (s, c), (c, −s), (−s, −c), (−c, s); done with bit masks
    // rather than branches, which the random phases would mispredict.
    let odd = 0u64.wrapping_sub(qbits & 1);
    let (s_bits, c_bits) = (s.to_bits(), c.to_bits());
    let sin_sel = (s_bits & !odd) | (c_bits & odd);
    let cos_sel = (c_bits & !odd) | (s_bits & odd);
    let sin_sign = ((qbits >> 1) & 1) << 63;
    let cos_sign = ((qbits.wrapping_add(1) >> 1) & 1) << 63;
    (
        f64::from_bits(sin_sel ^ sin_sign),
        f64::from_bits(cos_sel ^ cos_sign),
    )
}

/// The reduction and the polynomials of [`fast_sin_cos`] on a vector `x`, by the vector
/// intrinsics given (those of [`fast_sin_cos_avx2`] or [`fast_sin_cos_avx512`], so that both
/// run the same operations): the sine and cosine of the reduced argument and the shifted
/// quadrant, whose low bits select and sign them. A macro, as the intrinsics of the two widths
/// have different names.
#[cfg(target_arch = "x86_64")]
macro_rules! sin_cos_polynomials {
    ($x:ident; $fmadd:ident, $mul:ident, $sub:ident, $set1:ident, $setzero:ident) => {{
        use std::f64::consts::FRAC_PI_2;
        const MAGIC: f64 = 6_755_399_441_055_744.0;
        const PI_2_HI: f64 = FRAC_PI_2;
        const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
        let shifted = $fmadd($x, $set1(1.0 / FRAC_PI_2), $set1(MAGIC));
        let q = $sub(shifted, $set1(MAGIC));
        let minus_q = $sub($setzero(), q);
        let r = $fmadd(minus_q, $set1(PI_2_LO), $fmadd(minus_q, $set1(PI_2_HI), $x));
        let z = $mul(r, r);
        let mut ps = $set1(SIN_COEFFICIENTS[0]);
        for coefficient in &SIN_COEFFICIENTS[1..] {
            ps = $fmadd(ps, z, $set1(*coefficient));
        }
        let s = $fmadd($mul(r, z), ps, r);
        let mut pc = $set1(COS_COEFFICIENTS[0]);
        for coefficient in &COS_COEFFICIENTS[1..] {
            pc = $fmadd(pc, z, $set1(*coefficient));
        }
        let c = $fmadd($mul(z, z), pc, $fmadd($set1(-0.5), z, $set1(1.0)));
        (s, c, shifted)
    }};
}

/// [`fast_sin_cos`] on the four lanes of an AVX2 vector: the same IEEE operations in the same
/// order (fused multiply-adds where the scalar one has `mul_add`), so each lane is
/// bit-identical to the scalar function.
///
/// # Safety
/// The CPU must support AVX2 and FMA ([`vector_kernels_available`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) unsafe fn fast_sin_cos_avx2(
    x: std::arch::x86_64::__m256d,
) -> (std::arch::x86_64::__m256d, std::arch::x86_64::__m256d) {
    use std::arch::x86_64::*;
    let (s, c, qbits) = sin_cos_polynomials!(
        x; _mm256_fmadd_pd, _mm256_mul_pd, _mm256_sub_pd, _mm256_set1_pd, _mm256_setzero_pd
    );
    let qbits = _mm256_castpd_si256(qbits);
    // The scalar selection in fewer operations: bit 0 of q, shifted to the sign bit that
    // `blendv` reads, picks (c, s) over (s, c); bits 1 of q and of q + 1, shifted to the sign
    // bit, are the signs of the sine and the cosine. The same bits as the scalar masks.
    let odd = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(qbits));
    let sin_sel = _mm256_blendv_pd(s, c, odd);
    let cos_sel = _mm256_blendv_pd(c, s, odd);
    let sign_bit = _mm256_set1_epi64x(i64::MIN);
    let sin_sign = _mm256_and_si256(_mm256_slli_epi64::<62>(qbits), sign_bit);
    let cos_sign = _mm256_and_si256(
        _mm256_slli_epi64::<62>(_mm256_add_epi64(qbits, _mm256_set1_epi64x(1))),
        sign_bit,
    );
    (
        _mm256_xor_pd(sin_sel, _mm256_castsi256_pd(sin_sign)),
        _mm256_xor_pd(cos_sel, _mm256_castsi256_pd(cos_sign)),
    )
}

/// Whether this CPU runs the AVX-512 build of the sine and cosine ([`fast_sin_cos_avx512`]):
/// AVX-512F on top of [`vector_kernels_available`].
#[cfg(target_arch = "x86_64")]
#[inline]
pub(crate) fn wide_vector_kernels_available() -> bool {
    vector_kernels_available() && std::arch::is_x86_feature_detected!("avx512f")
}

/// [`fast_sin_cos`] on the eight lanes of an AVX-512 vector: the same IEEE operations in the
/// same order as [`fast_sin_cos_avx2`], with the quadrant's selection by mask registers (which
/// pick the same bits), so each lane is bit-identical to the scalar function.
///
/// # Safety
/// The CPU must support AVX-512F, AVX2 and FMA ([`wide_vector_kernels_available`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
#[inline]
pub(crate) unsafe fn fast_sin_cos_avx512(
    x: std::arch::x86_64::__m512d,
) -> (std::arch::x86_64::__m512d, std::arch::x86_64::__m512d) {
    use std::arch::x86_64::*;
    let (s, c, qbits) = sin_cos_polynomials!(
        x; _mm512_fmadd_pd, _mm512_mul_pd, _mm512_sub_pd, _mm512_set1_pd, _mm512_setzero_pd
    );
    let qbits = _mm512_castpd_si512(qbits);
    // Bit 0 of q set (odd quadrant) picks (c, s) over (s, c); bits 1 of q and of q + 1,
    // shifted to the sign bit, are the signs of the sine and the cosine.
    let odd = _mm512_test_epi64_mask(qbits, _mm512_set1_epi64(1));
    let sin_sel = _mm512_castpd_si512(_mm512_mask_blend_pd(odd, s, c));
    let cos_sel = _mm512_castpd_si512(_mm512_mask_blend_pd(odd, c, s));
    let sign_bit = _mm512_set1_epi64(i64::MIN);
    let sin_sign = _mm512_and_si512(_mm512_slli_epi64::<62>(qbits), sign_bit);
    let cos_sign = _mm512_and_si512(
        _mm512_slli_epi64::<62>(_mm512_add_epi64(qbits, _mm512_set1_epi64(1))),
        sign_bit,
    );
    (
        _mm512_castsi512_pd(_mm512_xor_si512(sin_sel, sin_sign)),
        _mm512_castsi512_pd(_mm512_xor_si512(cos_sel, cos_sign)),
    )
}

/// 64-bit FNV-1a of `bytes`, continuing from `state` (start with [`FNV1A_OFFSET`]). Not a
/// cryptographic hash: used for the study's input digest and the SVG element ids, where it only
/// has to change when the input does.
pub(crate) fn fnv1a_continue(state: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(state, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The FNV-1a 64 offset basis.
pub(crate) const FNV1A_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// 64-bit FNV-1a of `bytes`.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    fnv1a_continue(FNV1A_OFFSET, bytes)
}

/// Reads a JSON number that may have been written as `null` back as an `f64`: serde_json writes
/// NaN and ±∞ as `null`, so a file field that can be non-finite reads `null` as NaN (use with
/// `#[serde(deserialize_with = "crate::math::nan_if_null")]`).
pub(crate) fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    use serde::Deserialize;
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The elimination with the right-hand side carried along, as `solve4` was written before
    /// the factorisation was split from it: the reference the split must reproduce bit for bit.
    fn interleaved_elimination(mut a: [[f64; 4]; 4], mut b: [f64; 4]) -> [f64; 4] {
        for col in 0..4 {
            let pivot = (col..4)
                .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
                .unwrap_or(col);
            a.swap(col, pivot);
            b.swap(col, pivot);
            let d = a[col][col];
            if d == 0.0 {
                continue;
            }
            for row in col + 1..4 {
                let f = a[row][col] / d;
                if f != 0.0 {
                    let pivot_row = a[col];
                    for (entry, p) in a[row][col..].iter_mut().zip(&pivot_row[col..]) {
                        *entry -= f * p;
                    }
                    b[row] -= f * b[col];
                }
            }
        }
        let mut x = [0.0; 4];
        for row in (0..4).rev() {
            let d = a[row][row];
            let tail: f64 = (row + 1..4).map(|k| a[row][k] * x[k]).sum();
            x[row] = if d == 0.0 { 0.0 } else { (b[row] - tail) / d };
        }
        x
    }

    #[test]
    fn a_factorisation_solves_with_the_bits_of_the_interleaved_elimination() {
        // A 3-DOF mass matrix (roll row replaced), a heeled 4-DOF one, one that needs row
        // swaps, and a singular one (a zero column: the unknown is set to 0).
        let matrices = [
            [
                [3.4e8, 0.0, 0.0, 0.0],
                [0.0, 5.6e8, 0.0, 3.6e9],
                [0.0, 0.0, 1.0, 0.0],
                [0.0, 3.6e9, 0.0, 2.3e12],
            ],
            [
                [1.0e7, 0.0, 0.0, 1.9e6],
                [0.0, 1.6e7, -8.0e6, 2.0e6],
                [0.0, -8.0e6, 3.1e9, -1.6e7],
                [1.9e6, 2.0e6, -1.6e7, 5.2e10],
            ],
            [
                [1.0e-3, 2.0, 3.0, 4.0],
                [5.0, 1.0e-2, 7.0, 8.0],
                [9.0, 10.0, 0.5, 12.0],
                [13.0, 14.0, 15.0, 0.25],
            ],
            [
                [1.0, 0.0, 2.0, 3.0],
                [4.0, 0.0, 5.0, 6.0],
                [7.0, 0.0, 8.0, 9.5],
                [1.5, 0.0, 2.5, 3.5],
            ],
        ];
        for a in matrices {
            let f = Factorised4::new(a);
            assert_eq!(f.matrix(), &a);
            for k in 0..50 {
                let t = k as f64;
                let b = [
                    1.0e6 * (0.37 * t).sin(),
                    -2.0e6 + 1.0e5 * t,
                    3.0e9 * (0.11 * t).cos(),
                    -1.0e9 * t.sqrt(),
                ];
                let expected = interleaved_elimination(a, b);
                for (got, want) in [f.solve(b), solve4(a, b)]
                    .into_iter()
                    .flatten()
                    .zip(expected.into_iter().cycle())
                {
                    assert_eq!(got.to_bits(), want.to_bits(), "{a:?} {b:?}");
                }
            }
        }
    }

    #[test]
    fn bracket_finds_the_segment_and_clamps() {
        let g = [0.0, 1.0, 3.0];
        assert_eq!(bracket(&g, 0.5), (0, 0.5));
        assert_eq!(bracket(&g, 2.0), (1, 0.5));
        assert_eq!(bracket(&g, 1.0), (1, 0.0));
        assert_eq!(bracket(&g, -1.0), (0, 0.0));
        assert_eq!(bracket(&g, 3.0), (1, 1.0));
        assert_eq!(bracket(&g, 9.0), (1, 1.0));
        assert_eq!(bracket(&[2.0], 9.0), (0, 0.0));
        let (i, t) = bracket(&g, f64::NAN);
        assert_eq!(i, 0);
        assert!(t.is_nan());
    }

    #[test]
    fn segment_index_never_leaves_the_segments() {
        let g = [0.0, 1.0, 3.0, 4.0];
        for (x, want) in [
            (-5.0, 0),
            (0.0, 0),
            (0.5, 0),
            (1.0, 1),
            (3.5, 2),
            (4.0, 2),
            (7.0, 2),
        ] {
            assert_eq!(segment_index(&g, |&v| v <= x), want, "x = {x}");
        }
        let nan = f64::NAN;
        assert_eq!(segment_index(&g, |&v| v <= nan), 0);
        // Same as the standard library's partition point inside the grid.
        for x in [0.2, 1.7, 3.9] {
            assert_eq!(
                segment_index(&g, |&v| v <= x),
                g.partition_point(|&v| v <= x) - 1
            );
        }
    }

    #[test]
    fn solve4_against_known_solution() {
        let a = [
            [4.0, 1.0, 0.0, 2.0],
            [1.0, 5.0, 1.0, 0.0],
            [0.0, 1.0, 6.0, 1.0],
            [2.0, 0.0, 1.0, 7.0],
        ];
        let x = [1.0, -2.0, 0.5, 3.0];
        let b: Vec<f64> = a
            .iter()
            .map(|row| row.iter().zip(&x).map(|(p, q)| p * q).sum())
            .collect();
        let got = solve4(a, [b[0], b[1], b[2], b[3]]);
        for i in 0..4 {
            assert!((got[i] - x[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn fast_sin_cos_matches_libm() {
        // Within 2e-15 plus the rounding of the phase itself (about one ulp of x).
        let mut worst: f64 = 0.0;
        for k in -200_000..200_000 {
            let x = k as f64 * 0.0137 + 0.001 * (k % 7) as f64;
            let (s, c) = fast_sin_cos(x);
            let err = (s - x.sin()).abs().max((c - x.cos()).abs());
            worst = worst.max(err / (2e-15 + 1e-15 * x.abs()));
        }
        assert!(worst < 1.0, "worst {worst}");
        // Large phases, as after hours at high frequency.
        let (s, c) = fast_sin_cos(123_456.789);
        assert!(
            (s - 123_456.789f64.sin()).abs() < 1e-11 && (c - 123_456.789f64.cos()).abs() < 1e-11
        );
    }

    /// Phases for the vector sine and cosine tests, padded to a multiple of `lanes`: a sweep of
    /// a few thousand periods, signed zeros, large and tiny phases, NaN, ∞ and quadrant edges.
    #[cfg(target_arch = "x86_64")]
    fn vector_test_phases(lanes: usize) -> Vec<f64> {
        let mut xs: Vec<f64> = (-50_000..50_000)
            .map(|k| k as f64 * 0.0137 + 0.001 * (k % 7) as f64)
            .collect();
        xs.extend([
            0.0,
            -0.0,
            123_456.789,
            -9.8e5,
            1e-300,
            f64::NAN,
            f64::INFINITY,
            std::f64::consts::FRAC_PI_4,
            -std::f64::consts::FRAC_PI_2,
        ]);
        while !xs.len().is_multiple_of(lanes) {
            xs.push(0.5);
        }
        xs
    }

    /// Each lane of a vector build's (`sin`, `cos`) of `x` against [`fast_sin_cos`], bit for bit.
    #[cfg(target_arch = "x86_64")]
    fn assert_lanes_are_the_scalar_ones(x: &[f64], sin: &[f64], cos: &[f64]) {
        for l in 0..x.len() {
            let (s, c) = fast_sin_cos(x[l]);
            if !x[l].is_finite() {
                // A NaN stays NaN; its sign and payload are not specified by IEEE 754 and
                // differ between the fused and the library multiply-add.
                assert!(sin[l].is_nan() && s.is_nan() && cos[l].is_nan() && c.is_nan());
                continue;
            }
            assert_eq!(sin[l].to_bits(), s.to_bits(), "sin {}", x[l]);
            assert_eq!(cos[l].to_bits(), c.to_bits(), "cos {}", x[l]);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_sin_cos_is_the_scalar_one_bit_for_bit() {
        if !vector_kernels_available() {
            eprintln!("skipped: this CPU has no AVX2 and FMA");
            return;
        }
        use std::arch::x86_64::*;
        for x4 in vector_test_phases(4).chunks_exact(4) {
            let (mut s, mut c) = ([0.0; 4], [0.0; 4]);
            // SAFETY: AVX2 and FMA checked above; the arrays hold four f64 each.
            unsafe {
                let (sv, cv) = fast_sin_cos_avx2(_mm256_loadu_pd(x4.as_ptr()));
                _mm256_storeu_pd(s.as_mut_ptr(), sv);
                _mm256_storeu_pd(c.as_mut_ptr(), cv);
            }
            assert_lanes_are_the_scalar_ones(x4, &s, &c);
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx512_sin_cos_is_the_scalar_one_bit_for_bit() {
        if !wide_vector_kernels_available() {
            eprintln!("skipped: this CPU has no AVX-512F");
            return;
        }
        use std::arch::x86_64::*;
        for x8 in vector_test_phases(8).chunks_exact(8) {
            let (mut s, mut c) = ([0.0; 8], [0.0; 8]);
            // SAFETY: AVX-512F, AVX2 and FMA checked above; the arrays hold eight f64 each.
            unsafe {
                let (sv, cv) = fast_sin_cos_avx512(_mm512_loadu_pd(x8.as_ptr()));
                _mm512_storeu_pd(s.as_mut_ptr(), sv);
                _mm512_storeu_pd(c.as_mut_ptr(), cv);
            }
            assert_lanes_are_the_scalar_ones(x8, &s, &c);
        }
    }

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // Fowler, Noll, Vo: FNV-1a 64 test vectors (IETF draft-eastlake-fnv).
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
        assert_eq!(fnv1a_continue(fnv1a(b"foo"), b"bar"), fnv1a(b"foobar"));
    }
}
