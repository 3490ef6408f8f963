//! Branch-free exp, ln and cos for the batch kernels (f64 and f32).
//!
//! Written so that a loop of them over a slice auto-vectorises: no branches, no
//! table look-ups, integer work on the float's bits only (shifts and adds that
//! SSE2/AVX2 have for 64- and 32-bit lanes). Accuracy against the standard
//! library, checked in the tests on dense grids:
//!
//! | function | domain | f64 | f32 |
//! |---|---|---|---|
//! | [`FastMath::fast_exp`] | [−708, 709] (clamped outside) | ≤ 4e-16 relative | ≤ 3e-7 relative |
//! | [`FastMath::fast_ln`] | normal positive numbers (0 → a large negative) | ≤ 4e-16 absolute for x near 1, ≤ 2e-16 relative otherwise | ≤ 2e-7 |
//! | [`FastMath::fast_cos`] | [0, π/2] (pennation) | ≤ 4e-16 relative | ≤ 3e-7 relative |
//!
//! Method: exp by x = k ln 2 + r, |r| ≤ ln 2 / 2, a polynomial in r (degree 11
//! in f64, 6 in f32) and 2^k built in the exponent bits, k found with the
//! 1.5·2^52 rounding trick; ln by x = 2^e m, m ∈ [√½, √2),
//! ln m = 2 artanh s, s = (m − 1)/(m + 1), as 2s (1 + s² P(s²)) with P of
//! degree 6 (f64) or 2 (f32); cos x as sin y, y = π/2 − x with π/2 in two
//! parts (so y keeps its digits near π/2, where cos x → 0 and only a relative
//! bound means anything), y times the Taylor polynomial of sin y / y in y²
//! (degree 10 in f64, 6 in f32, truncated below the float's rounding);
//! Horner evaluation. The exp and ln polynomials are least-squares fits on
//! Chebyshev nodes in 40- to 50-digit arithmetic (near-minimax), of the
//! lowest degree whose error stays below the float's rounding: the f64 errors
//! in the table are rounding errors.

// The fitted coefficients are kept to the digits computed; the compiler rounds them.
#![allow(clippy::excessive_precision)]

/// Multiply-add: fused (one rounding, one instruction) in the kernels compiled
/// for FMA hardware, plain otherwise (a software `fma` would be slow).
#[inline(always)]
fn madd64<const FMA: bool>(a: f64, b: f64, c: f64) -> f64 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

#[inline(always)]
fn madd32<const FMA: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// `c[0] + c[1] x + … + c[N−1] x^(N−1)` (ascending coefficients) by Horner's
/// rule; `N` is a constant, so the loop unrolls into a chain of multiply-adds.
#[inline(always)]
pub(crate) fn poly64<const FMA: bool, const N: usize>(x: f64, c: [f64; N]) -> f64 {
    let mut p = 0.0;
    for i in (0..N).rev() {
        p = madd64::<FMA>(p, x, c[i]);
    }
    p
}

#[inline(always)]
pub(crate) fn poly32<const FMA: bool, const N: usize>(x: f32, c: [f32; N]) -> f32 {
    let mut p = 0.0;
    for i in (0..N).rev() {
        p = madd32::<FMA>(p, x, c[i]);
    }
    p
}

/// e^x (f64); `FMA` selects fused multiply-adds.
#[inline(always)]
pub(crate) fn exp64<const FMA: bool>(x: f64) -> f64 {
    const LOG2E: f64 = core::f64::consts::LOG2_E;
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    const MAGIC: f64 = 6_755_399_441_055_744.0; // 1.5 · 2^52
    let x = x.clamp(-708.0, 709.0);
    let shifted = madd64::<FMA>(x, LOG2E, MAGIC);
    let k = shifted - MAGIC;
    let r = madd64::<FMA>(-k, LN2_LO, madd64::<FMA>(-k, LN2_HI, x));
    // e^r, |r| ≤ 0.3466: a least-squares (near-minimax) polynomial of degree 11,
    // fitted in 40-digit arithmetic on Chebyshev nodes (error 4.3e-18 relative).
    let p = poly64::<FMA, 12>(
        r,
        [
            0.999_999_999_999_999_996_93,
            0.999_999_999_999_999_998_47,
            0.500_000_000_000_001_838_76,
            0.166_666_666_666_667_024_15,
            0.041_666_666_666_488_081_465,
            0.008_333_333_333_309_525_639_1,
            0.001_388_888_895_231_804_535,
            0.000_198_412_699_092_198_421_96,
            0.000_024_801_485_479_216_429_363,
            2.755_722_495_611_072_293_9e-6,
            2.763_264_067_543_023_570_7e-7,
            2.511_487_021_949_747_532_3e-8,
        ],
    );
    // 2^k: k sits in the low bits of `shifted`; add the bias and move it into the exponent.
    let k_bits = shifted.to_bits().wrapping_sub(MAGIC.to_bits());
    p * f64::from_bits(k_bits.wrapping_add(1023) << 52)
}

/// Coefficients of (1 − e^(−z))/z = Σₙ (−z)ⁿ/(n + 1)!, ascending, as a
/// compile-time Taylor series.
const fn one_minus_exp_over_coefficients<const N: usize>() -> [f64; N] {
    let mut c = [0.0; N];
    let mut factorial = 1.0;
    let mut i = 0;
    while i < N {
        factorial *= (i + 1) as f64;
        c[i] = if i % 2 == 0 { 1.0 / factorial } else { -1.0 / factorial };
        i += 1;
    }
    c
}

/// Largest argument of [`one_minus_exp_over64`] and [`one_minus_exp_over32`].
pub(crate) const ONE_MINUS_EXP_OVER_MAX: f64 = 0.25;

/// (1 − e^(−z))/z (f64) for z in [0, 1/4]: its Taylor series to z¹¹, whose
/// remainder is below (1/4)¹²/13! = 1e-17 of a value ≥ 0.88. With it an exact
/// exponential step needs neither an exp nor a division (see
/// `ZajacActivation::activation_batch_into`).
#[inline(always)]
pub(crate) fn one_minus_exp_over64<const FMA: bool>(z: f64) -> f64 {
    const C: [f64; 12] = one_minus_exp_over_coefficients::<12>();
    poly64::<FMA, 12>(z, C)
}

/// (1 − e^(−z))/z (f32) for z in [0, 1/4]: Taylor series to z⁶, remainder
/// below (1/4)⁷/8! = 1.5e-9.
#[inline(always)]
pub(crate) fn one_minus_exp_over32<const FMA: bool>(z: f32) -> f32 {
    const C64: [f64; 7] = one_minus_exp_over_coefficients::<7>();
    const C: [f32; 7] = [
        C64[0] as f32,
        C64[1] as f32,
        C64[2] as f32,
        C64[3] as f32,
        C64[4] as f32,
        C64[5] as f32,
        C64[6] as f32,
    ];
    poly32::<FMA, 7>(z, C)
}

/// ln x (f64, x > 0).
#[inline(always)]
pub(crate) fn ln64<const FMA: bool>(x: f64) -> f64 {
    const LN2_HI: f64 = 6.931_471_803_691_238e-1;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    const TWO_52: f64 = 4_503_599_627_370_496.0;
    let bits = x.to_bits();
    // m in [1, 2) and the biased exponent.
    let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let e_biased = f64::from_bits(0x4330_0000_0000_0000 | (bits >> 52)) - TWO_52;
    // Move m into [√½, √2).
    let big = m > core::f64::consts::SQRT_2;
    let m = if big { 0.5 * m } else { m };
    let e = e_biased - 1023.0 + if big { 1.0 } else { 0.0 };
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    // 2 artanh s = 2 s (1 + s² P(s²)), |s| ≤ 0.1716: P of degree 6, a least-squares
    // (near-minimax) fit of (artanh s / s − 1)/s² weighted by s², in 50-digit
    // arithmetic on Chebyshev nodes (error 1.3e-18 relative to ln m).
    let p = poly64::<FMA, 7>(
        s2,
        [
            0.333_333_333_333_336_815_957_47,
            0.199_999_999_997_025_370_049_01,
            0.142_857_143_720_694_447_712_58,
            0.111_110_992_095_961_928_710_04,
            0.090_917_856_920_986_592_129_459,
            0.076_569_440_211_697_774_469_524,
            0.073_987_175_547_505_100_247_225,
        ],
    );
    let ln_m = madd64::<FMA>(2.0 * s * s2, p, 2.0 * s);
    madd64::<FMA>(e, LN2_HI, madd64::<FMA>(e, LN2_LO, ln_m))
}

/// cos x (f64, x in [0, π/2]), as sin(π/2 − x): relatively accurate up to π/2,
/// where cos x → 0 (a polynomial in x² is accurate there only absolutely).
#[inline(always)]
pub(crate) fn cos64<const FMA: bool>(x: f64) -> f64 {
    // π/2 in two parts: y = π/2 − x is exact for x in [π/4, π/2] (Sterbenz),
    // within an ulp of π/2 below, and carries π/2's next 53 bits near π/2.
    const HALF_PI_HI: f64 = core::f64::consts::FRAC_PI_2;
    const HALF_PI_LO: f64 = 6.123_233_995_736_766e-17;
    let y = (HALF_PI_HI - x) + HALF_PI_LO;
    // sin y = y Σ (−1)^k y^{2k} / (2k+1)!, k ≤ 10: the next term is below 2e-18 of sin y on [0, π/2].
    y * poly64::<FMA, 11>(
        y * y,
        [
            1.0,
            -0.166_666_666_666_666_66,
            0.008_333_333_333_333_333,
            -0.000_198_412_698_412_698_4,
            2.755_731_922_398_589_3e-6,
            -2.505_210_838_544_172e-8,
            1.605_904_383_682_161_3e-10,
            -7.647_163_731_819_816e-13,
            2.811_457_254_345_520_6e-15,
            -8.220_635_246_624_33e-18,
            1.957_294_106_339_126_3e-20,
        ],
    )
}

/// e^x (f32).
#[inline(always)]
pub(crate) fn exp32<const FMA: bool>(x: f32) -> f32 {
    const LOG2E: f32 = core::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_145_75;
    const LN2_LO: f32 = 1.428_606_8e-6;
    const MAGIC: f32 = 12_582_912.0; // 1.5 · 2^23
    let x = x.clamp(-87.0, 88.0);
    let shifted = madd32::<FMA>(x, LOG2E, MAGIC);
    let k = shifted - MAGIC;
    let r = madd32::<FMA>(-k, LN2_LO, madd32::<FMA>(-k, LN2_HI, x));
    // e^r, |r| ≤ 0.3466: degree 6, least-squares (near-minimax) in 50 digits (error 1.9e-9).
    let p = poly32::<FMA, 7>(
        r,
        [
            1.000_000_000_592_020_5,
            1.000_000_036_125_898_8,
            0.499_999_914_930_367_65,
            0.166_664_208_321_192_37,
            0.041_668_358_033_027_227,
            0.008_374_771_520_111_705,
            0.001_382_942_059_568_502_6,
        ],
    );
    let k_bits = shifted.to_bits().wrapping_sub(MAGIC.to_bits());
    p * f32::from_bits(k_bits.wrapping_add(127) << 23)
}

/// ln x (f32, x > 0).
#[inline(always)]
pub(crate) fn ln32<const FMA: bool>(x: f32) -> f32 {
    const LN2_HI: f32 = 0.693_145_75;
    const LN2_LO: f32 = 1.428_606_8e-6;
    const TWO_23: f32 = 8_388_608.0;
    let bits = x.to_bits();
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let e_biased = f32::from_bits(0x4b00_0000 | (bits >> 23)) - TWO_23;
    let big = m > core::f32::consts::SQRT_2;
    let m = if big { 0.5 * m } else { m };
    let e = e_biased - 127.0 + if big { 1.0 } else { 0.0 };
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    // As ln64, P of degree 2 (error 8.3e-10).
    let p =
        poly32::<FMA, 3>(s2, [0.333_333_892_149_098_3, 0.199_886_731_692_001_7, 0.149_380_474_509_854_47]);
    let ln_m = madd32::<FMA>(2.0 * s * s2, p, 2.0 * s);
    madd32::<FMA>(e, LN2_HI, madd32::<FMA>(e, LN2_LO, ln_m))
}

/// cos x (f32, x in [0, π/2]), as [`cos64`]: sin(π/2 − x).
#[inline(always)]
pub(crate) fn cos32<const FMA: bool>(x: f32) -> f32 {
    const HALF_PI_HI: f32 = core::f32::consts::FRAC_PI_2;
    const HALF_PI_LO: f32 = -4.371_139e-8;
    let y = (HALF_PI_HI - x) + HALF_PI_LO;
    // k ≤ 6: the next term is below 1e-9 of sin y on [0, π/2].
    y * poly32::<FMA, 7>(
        y * y,
        [1.0, -0.166_666_67, 0.008_333_333, -0.000_198_412_7, 2.755_732e-6, -2.505_210_8e-8, 1.605_904_4e-10],
    )
}

/// Vectorisable transcendental functions (implemented for `f64` and `f32`, the
/// batch kernels' float types).
pub trait FastMath: Copy {
    /// e^x.
    fn fast_exp(self) -> Self;
    /// ln x for x > 0.
    fn fast_ln(self) -> Self;
    /// cos x for x in [0, π/2].
    fn fast_cos(self) -> Self;
}

/// For f64 and f32 (the batch kernels' float types), from the kernel functions
/// above (the portable build, without fused multiply-adds).
impl FastMath for f64 {
    #[inline(always)]
    fn fast_exp(self) -> f64 {
        exp64::<false>(self)
    }
    #[inline(always)]
    fn fast_ln(self) -> f64 {
        ln64::<false>(self)
    }
    #[inline(always)]
    fn fast_cos(self) -> f64 {
        cos64::<false>(self)
    }
}

impl FastMath for f32 {
    #[inline(always)]
    fn fast_exp(self) -> f32 {
        exp32::<false>(self)
    }
    #[inline(always)]
    fn fast_ln(self) -> f32 {
        ln32::<false>(self)
    }
    #[inline(always)]
    fn fast_cos(self) -> f32 {
        cos32::<false>(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        if b == 0.0 { a.abs() } else { ((a - b) / b).abs() }
    }

    #[test]
    fn f64_against_std() {
        let mut worst = [0.0f64; 3];
        for i in 0..200_001 {
            let x = -700.0 + 1400.0 * i as f64 / 200_000.0;
            worst[0] = worst[0].max(rel(x.fast_exp(), x.exp()));
            let y = 10f64.powf(-300.0 + 600.0 * i as f64 / 200_000.0);
            let ln_err = (y.fast_ln() - y.ln()).abs() / y.ln().abs().max(1.0);
            worst[1] = worst[1].max(ln_err);
            let c = std::f64::consts::FRAC_PI_2 * i as f64 / 200_000.0;
            worst[2] = worst[2].max(rel(c.fast_cos(), c.cos()));
        }
        // Near 1, where ln is small, the error is absolute.
        for i in 0..100_001 {
            let y = 0.9 + 0.2 * i as f64 / 100_000.0;
            worst[1] = worst[1].max((y.fast_ln() - y.ln()).abs());
        }
        assert!(worst[0] < 4e-16, "exp {}", worst[0]);
        assert!(worst[1] < 4e-16, "ln {}", worst[1]);
        // Within ulps of π/2, where cos → 0, relatively too.
        let half_pi = std::f64::consts::FRAC_PI_2;
        for k in 0..2000u64 {
            let c = f64::from_bits(half_pi.to_bits() - k * k);
            worst[2] = worst[2].max(rel(c.fast_cos(), c.cos()));
        }
        assert!(worst[2] < 4e-16, "cos {}", worst[2]);
        assert!((0.0f64).fast_exp() == 1.0 && (1.0f64).fast_ln() == 0.0);
        assert!((-1e6f64).fast_exp() < 1e-300 && (0.0f64).fast_ln() < -700.0);
    }

    #[test]
    fn f32_against_std() {
        let mut worst = [0.0f64; 3];
        for i in 0..100_001 {
            let x = -80.0 + 160.0 * i as f32 / 100_000.0;
            worst[0] = worst[0].max(rel(x.fast_exp() as f64, (x as f64).exp()));
            let y = 10f32.powf(-30.0 + 60.0 * i as f32 / 100_000.0);
            worst[1] =
                worst[1].max((y.fast_ln() as f64 - (y as f64).ln()).abs() / (y as f64).ln().abs().max(1.0));
            let c = std::f32::consts::FRAC_PI_2 * i as f32 / 100_000.0;
            worst[2] = worst[2].max(rel(c.fast_cos() as f64, (c as f64).cos()));
        }
        for k in 0..2000u32 {
            let c = f32::from_bits(std::f32::consts::FRAC_PI_2.to_bits() - k * k);
            worst[2] = worst[2].max(rel(c.fast_cos() as f64, (c as f64).cos()));
        }
        assert!(worst[0] < 3e-7, "exp {}", worst[0]);
        assert!(worst[1] < 2e-7, "ln {}", worst[1]);
        assert!(worst[2] < 3e-7, "cos {}", worst[2]);
    }

    #[test]
    fn one_minus_exp_over_matches_its_definition() {
        // (1 − e^(−z))/z = −expm1(−z)/z, computed by std to full precision; z = 0 is the limit 1.
        let (mut w64, mut w32) = (0.0f64, 0.0f64);
        for i in 1..=100_000 {
            let z = ONE_MINUS_EXP_OVER_MAX * i as f64 / 100_000.0;
            let exact = -(-z).exp_m1() / z;
            w64 = w64.max(rel(one_minus_exp_over64::<false>(z), exact));
            w64 = w64.max(rel(one_minus_exp_over64::<true>(z), exact));
            w32 = w32.max(rel(one_minus_exp_over32::<false>(z as f32) as f64, exact));
        }
        assert!(w64 < 3e-16, "f64 {w64:e}");
        assert!(w32 < 2e-7, "f32 {w32:e}");
        assert!(one_minus_exp_over64::<false>(0.0) == 1.0 && one_minus_exp_over32::<false>(0.0) == 1.0);
    }
}
