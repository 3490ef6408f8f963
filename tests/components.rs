//! Invariants of the component curves (Eq. 3-4 to 3-8, 2-1), for f64 and f32.

use approx::assert_relative_eq;
use musculotendon::force_length::{
    ForceLength, GaussianForceLength, OttenForceLength, QuadraticPassiveForceLength, TabulatedOtten,
};
use musculotendon::force_velocity::{ForceVelocity, HillForceVelocity};
use musculotendon::tendon::{PiecewiseLinearTendon, Tendon};
use proptest::prelude::*;

/// The root of the thesis's passive quadratic above 1 (2.64 x² − 5.30 x + 2.66 = 0).
const PASSIVE_ONSET: f64 = (5.30 + 0.02) / 5.28;

macro_rules! curve_invariants {
    ($modname:ident, $t:ty, $tol:expr) => {
        mod $modname {
            use super::*;
            type F = $t;

            proptest! {
                // Eq. 3-4: F_a(1) = 1 is the maximum of the Otten curve, for any valid parameters.
                #[test]
                fn otten_peaks_at_one(x in 0.2f64..2.5, b in 0.2f64..2.0, s in 0.1f64..1.0, a in 0.5f64..4.0) {
                    let fl = OttenForceLength::<F>::new(b as F, s as F, a as F).unwrap();
                    let v = fl.force(x as F);
                    prop_assert!(v <= fl.force(1.0) + $tol);
                    prop_assert!((0.0..=1.0).contains(&v));
                }

                // Otten rises below l0 and falls above it.
                #[test]
                fn otten_unimodal(x in 0.2f64..2.5, dx in 1e-3f64..0.2) {
                    let fl = OttenForceLength::<F>::thesis();
                    let (lo, hi) = (fl.force(x as F), fl.force((x + dx) as F));
                    if x + dx <= 1.0 { prop_assert!(hi >= lo - $tol); }
                    if x >= 1.0 { prop_assert!(hi <= lo + $tol); }
                }

                #[test]
                fn gaussian_peaks_at_one(x in 0.2f64..2.5, g in 0.05f64..2.0) {
                    let fl = GaussianForceLength::<F>::new(g as F).unwrap();
                    prop_assert!(fl.force(x as F) <= 1.0);
                    prop_assert_eq!(fl.force(1.0), 1.0);
                }

                // Eq. 3-5/3-6: F_p = 0 at and below l0; non-decreasing above; strictly
                // increasing past the quadratic's second root.
                #[test]
                fn passive_zero_below_and_increasing_above(x in 0.2f64..2.5, dx in 1e-3f64..0.3) {
                    let fp = QuadraticPassiveForceLength::<F>::thesis();
                    if x <= 1.0 { prop_assert_eq!(fp.force(x as F), 0.0); }
                    prop_assert!(fp.force(x as F) >= 0.0);
                    prop_assert!(fp.force((x + dx) as F) >= fp.force(x as F));
                    if x > PASSIVE_ONSET + 1e-3 { prop_assert!(fp.force((x + dx) as F) > fp.force(x as F)); }
                }

                // Eq. 3-7/3-8: continuous at 0 with value 1; decreasing in shortening; 0 at −v0;
                // increasing in lengthening and bounded by the eccentric plateau.
                #[test]
                fn force_velocity_shape(v0 in 1.0f64..20.0, alpha in 0.05f64..1.0, u in 0.0f64..1.0, w in 1e-3f64..0.5) {
                    let fv = HillForceVelocity::<F>::new(v0 as F, alpha as F).unwrap();
                    let plateau = fv.eccentric_plateau();
                    prop_assert_eq!(fv.force(0.0), 1.0);
                    prop_assert!(fv.force(-(v0 as F)).abs() <= $tol);
                    // Shortening: v = −u v0, and a faster one.
                    let v = -(u * v0);
                    let faster = v - w * v0;
                    prop_assert!(fv.force(faster as F) <= fv.force(v as F) + $tol);
                    prop_assert!(fv.force(v as F) >= 0.0 && fv.force(v as F) <= 1.0 + $tol);
                    // Lengthening.
                    let e = u * v0 * 5.0;
                    let more = e + w * v0;
                    prop_assert!(fv.force(more as F) >= fv.force(e as F) - $tol);
                    prop_assert!(fv.force(e as F) >= 1.0 - $tol && fv.force(e as F) <= plateau + $tol);
                }

                // Continuity of F_v at 0: a tiny step either way changes F by at most slope × step.
                #[test]
                fn force_velocity_continuous_at_zero(v0 in 1.0f64..20.0, alpha in 0.05f64..1.0, h in 1e-7f64..1e-5) {
                    let fv = HillForceVelocity::<F>::new(v0 as F, alpha as F).unwrap();
                    let slope = (1.0 + 7.56 / alpha) / v0; // larger of the two one-sided slopes, bounds both
                    prop_assert!((fv.force(h as F) - 1.0).abs() as f64 <= slope * h * 1.01 + $tol as f64);
                    prop_assert!((fv.force(-h as F) - 1.0).abs() as f64 <= slope * h * 1.01 + $tol as f64);
                }

                // Eq. 2-1: the tendon curve is continuous and non-decreasing, and
                // `length_at_force` inverts it above slack.
                #[test]
                fn tendon_monotone_and_invertible(slack in 0.15f64..0.25, k in 5e4f64..3e5, s in 0.9f64..1.05, ds in 1e-5f64..0.01) {
                    let at = PiecewiseLinearTendon::<F>::with_thesis_toe(slack as F, k as F).unwrap();
                    let l = (slack * s) as F;
                    let l2 = (slack * (s + ds)) as F;
                    prop_assert!(at.force(l2) >= at.force(l));
                    if l > at.slack_length() {
                        let back = at.length_at_force(at.force(l));
                        prop_assert!(((back - l) / l).abs() <= $tol * 10.0);
                    }
                }
            }

            #[test]
            fn tendon_continuous_at_both_breaks() {
                let at = PiecewiseLinearTendon::<F>::with_thesis_toe(0.2, 165_000.0).unwrap();
                for b in [at.slack_length(), at.toe_end_length()] {
                    let below = at.force(b * (1.0 - 1e-6));
                    let above = at.force(b * (1.0 + 1e-6));
                    // Over a 2e-6 relative step the force can change by at most k_lin · 2e-6 · b.
                    assert!((above - below).abs() <= 165_000.0 * 2e-6 * b * 1.01 + 1e-3);
                }
            }

            #[test]
            fn fv_limits_by_hand() {
                let fv = HillForceVelocity::<F>::one_element();
                assert_relative_eq!(fv.force(-7.5), 0.0, epsilon = $tol);
                assert_relative_eq!(fv.force(1e7), 1.5 - 0.5 * 0.235 / 7.56, epsilon = 1e-4);
            }
        }
    };
}

curve_invariants!(f64_curves, f64, 1e-12);
curve_invariants!(f32_curves, f32, 1e-5);

#[test]
fn f32_matches_f64_on_the_thesis_curves() {
    let (fl64, fl32) = (OttenForceLength::<f64>::thesis(), OttenForceLength::<f32>::thesis());
    let (fp64, fp32) =
        (QuadraticPassiveForceLength::<f64>::thesis(), QuadraticPassiveForceLength::<f32>::thesis());
    let (fv64, fv32) = (HillForceVelocity::<f64>::slow(), HillForceVelocity::<f32>::slow());
    for i in 0..200 {
        let x = 0.4 + i as f64 * 0.007;
        let v = -6.0 + i as f64 * 0.06;
        assert_relative_eq!(fl32.force(x as f32) as f64, fl64.force(x), epsilon = 2e-6);
        assert_relative_eq!(fp32.force(x as f32) as f64, fp64.force(x), epsilon = 2e-5);
        assert_relative_eq!(fv32.force(v as f32) as f64, fv64.force(v), epsilon = 2e-6);
    }
}

/// The Otten curve's local expansion (used by the geometry solvers) against
/// the curve itself: wherever the expansion accepts a point it agrees to a few
/// ulps of the curve's own conditioning, its centre value is the curve's
/// exactly, and it accepts the points a solver step visits (within ~10⁻⁶ of the
/// centre, away from l̂ = 1).
macro_rules! expansion_invariants {
    ($modname:ident, $t:ty, $ulps:expr) => {
        mod $modname {
            use super::*;
            type F = $t;

            proptest! {
                #[test]
                fn otten_expansion_agrees_with_the_curve(
                    x0 in 0.3f64..2.0, offset in -1.0f64..1.0, scale in -12.0f64..-2.0,
                    b in 0.3f64..1.5, s in 0.15f64..0.6, a in 1.2f64..4.0,
                ) {
                    let fl = OttenForceLength::<F>::new(b as F, s as F, a as F).unwrap();
                    let x0 = x0 as F;
                    prop_assume!(x0 != 1.0);
                    let e = fl.local_expansion(x0).unwrap();
                    prop_assert_eq!(e.value(), fl.force(x0));
                    let x = x0 * (1.0 + (offset * 10f64.powf(scale)) as F);
                    if let Some(v) = e.value_at(x) {
                        // The curve's own conditioning bounds how closely two evaluations
                        // can agree: with u = x^b, y = |u − 1|/s, z = y^a, F = exp(−z), a
                        // rounding of u is amplified by a·u/|u − 1| into z and by z into F.
                        let exact = fl.force(x);
                        let (xf, af, bf, sf) = (x as f64, a, b, s);
                        let u = xf.powf(bf);
                        let y = (u - 1.0).abs() / sf;
                        let z = y.powf(af);
                        let conditioning = 1.0
                            + z * (af * u / (u - 1.0).abs() * (1.0 + (bf * xf.ln()).abs()) + 1.0 + (af * y.ln()).abs());
                        let conditioning = conditioning as F;
                        prop_assert!(
                            (v - exact).abs() <= $ulps * F::EPSILON * conditioning * exact.abs().max(F::MIN_POSITIVE),
                            "{} vs {} at {} (centre {})", v, exact, x, x0
                        );
                    }
                }
            }

            #[test]
            fn otten_expansion_accepts_a_solver_step_and_rejects_the_kink() {
                let fl = OttenForceLength::<F>::thesis();
                for x0 in [0.6 as F, 0.85, 0.97, 1.05, 1.3] {
                    let e = fl.local_expansion(x0).unwrap();
                    let near = x0 * (1.0 + 2e-7 as F);
                    if F::EPSILON < 1e-10 {
                        assert!(e.value_at(near).is_some(), "{x0}");
                    }
                    // Never across l̂ = 1, where the curve is not three times differentiable.
                    assert!(e.value_at(1.0).is_none());
                }
                assert!(fl.local_expansion(1.0).is_none());
                assert!(fl.local_expansion(0.0).is_none());
                assert!(fl.local_expansion(F::NAN).is_none());
            }
        }
    };
}

expansion_invariants!(expansion_f64, f64, 4.0);
expansion_invariants!(expansion_f32, f32, 4.0);

/// `TabulatedOtten` is Otten's curve to 2e-13 relative inside its domain (the
/// tolerance its pieces are checked to), the formula itself outside it, and a
/// curve that cannot be tabulated is the formula everywhere.
#[test]
fn tabulated_otten_is_the_curve() {
    for (b, s, a) in [(0.6, 0.3, 2.3), (0.9, 0.45, 1.8), (0.4, 0.2, 3.5)] {
        let exact = OttenForceLength::<f64>::new(b, s, a).unwrap();
        let table = TabulatedOtten::new(exact);
        let (lo, hi) = table.domain().expect("these curves tabulate");
        assert!(lo < 0.6 && hi > 1.6, "({b}, {s}, {a}): {lo} {hi}");
        let exact32 = OttenForceLength::<f32>::new(b as f32, s as f32, a as f32).unwrap();
        let table32 = TabulatedOtten::new(exact32);
        // The f32 curve's parameters, exactly, in f64.
        let widened =
            OttenForceLength::<f64>::new(b as f32 as f64, s as f32 as f64, a as f32 as f64).unwrap();
        let (lo32, hi32) = table32.domain().expect("these curves tabulate");
        for i in 0..=200_000 {
            let l = 0.05 + 4.0 * i as f64 / 200_000.0;
            let (v, e) = (table.force(l), exact.force(l));
            if l > lo && l < hi {
                assert!((v - e).abs() <= 2e-13 * e, "({b}, {s}, {a}) at {l}: {v} vs {e}");
            } else {
                assert_eq!(v, e, "outside the table the formula runs");
            }
            // f32 reads the (f64) table inside its domain and runs its own formula outside.
            let l32 = l as f32;
            if l32 > lo32 && l32 < hi32 {
                let e = widened.force(l32 as f64);
                assert!((table32.force(l32) as f64 - e).abs() <= 1e-7 * e, "f32 at {l}");
            } else {
                assert_eq!(table32.force(l32), exact32.force(l32));
            }
        }
    }
    // Roundness 0.5: |l̂ − 1|^0.5 does not reach F̂_a = 1 within 64 octaves of l̂ = 1.
    let cusp = OttenForceLength::<f64>::new(0.6, 0.3, 0.5).unwrap();
    let table = TabulatedOtten::new(cusp);
    assert!(table.domain().is_none());
    for l in [0.3, 0.99, 1.0, 1.01, 1.7] {
        assert_eq!(table.force(l), cusp.force(l));
    }
}

/// Inside its table `TabulatedOtten` offers no local expansion (reading the
/// table is cheaper); outside it, Otten's.
#[test]
fn tabulated_otten_expands_only_outside_its_table() {
    let exact = OttenForceLength::<f64>::thesis();
    let table = TabulatedOtten::new(exact);
    let (lo, hi) = table.domain().unwrap();
    assert!(table.local_expansion(0.5 * (lo + 1.0)).is_none());
    assert!(table.local_expansion(1.5).is_none());
    let outside = 0.5 * lo;
    assert_eq!(table.local_expansion(outside), exact.local_expansion(outside));
    assert_eq!(table.local_expansion(hi + 0.1), exact.local_expansion(hi + 0.1));
}
