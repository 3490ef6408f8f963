//! Metrics of thesis 3.2.6: identities and invariances, f64 and f32.

use approx::assert_relative_eq;
use musculotendon::validation::{
    Comparison, coefficient_of_determination, mean_absolute_error, normalized_rmse, peak_difference,
    pearson_r, r_squared, rmse,
};
use proptest::collection::vec;
use proptest::prelude::*;

fn spread(x: &[f64]) -> f64 {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    x.iter().map(|v| (v - mean).abs()).fold(0.0, f64::max)
}

proptest! {
    #[test]
    fn rmse_of_a_series_with_itself_is_zero(x in vec(-1e3f64..1e3, 1..200)) {
        prop_assert_eq!(rmse(&x, &x).unwrap(), 0.0);
        prop_assert_eq!(mean_absolute_error(&x, &x).unwrap(), 0.0);
        prop_assert_eq!(peak_difference(&x, &x).unwrap(), 0.0);
        let x32: Vec<f32> = x.iter().map(|&v| v as f32).collect();
        prop_assert_eq!(rmse(&x32, &x32).unwrap(), 0.0);
    }

    // r² scores shape: invariant under an affine map (non-zero gain) of either series.
    #[test]
    fn r_squared_is_affine_invariant(
        pairs in vec((-100.0f64..100.0, -100.0f64..100.0), 3..100),
        gain in prop_oneof![-50.0f64..-0.1, 0.1f64..50.0],
        offset in -1e3f64..1e3,
    ) {
        let (x, y): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        prop_assume!(spread(&x) > 1e-3 && spread(&y) > 1e-3);
        let r2 = r_squared(&x, &y).unwrap();
        let mapped: Vec<f64> = x.iter().map(|v| gain * v + offset).collect();
        prop_assert!((r_squared(&mapped, &y).unwrap() - r2).abs() < 1e-9);
        let mapped_y: Vec<f64> = y.iter().map(|v| gain * v + offset).collect();
        prop_assert!((r_squared(&x, &mapped_y).unwrap() - r2).abs() < 1e-9);
        prop_assert!((0.0..=1.0).contains(&r2));
        // Pearson's r flips sign with a negative gain.
        let r = pearson_r(&x, &y).unwrap();
        prop_assert!((pearson_r(&mapped, &y).unwrap() - gain.signum() * r).abs() < 1e-9);
    }

    #[test]
    fn r_squared_is_affine_invariant_f32(
        pairs in vec((-100.0f32..100.0, -100.0f32..100.0), 3..100),
        gain in 0.5f32..5.0, offset in -100.0f32..100.0,
    ) {
        let (x, y): (Vec<f32>, Vec<f32>) = pairs.into_iter().unzip();
        let xs: Vec<f64> = x.iter().map(|&v| v as f64).collect();
        let ys: Vec<f64> = y.iter().map(|&v| v as f64).collect();
        prop_assume!(spread(&xs) > 1.0 && spread(&ys) > 1.0);
        let mapped: Vec<f32> = x.iter().map(|v| gain * v + offset).collect();
        prop_assert!((r_squared(&mapped, &y).unwrap() - r_squared(&x, &y).unwrap()).abs() < 1e-3);
    }

    // R² ≤ r² always (R² also pays for gain and offset errors), with equality for a perfect prediction.
    #[test]
    fn determination_never_exceeds_squared_correlation(pairs in vec((-100.0f64..100.0, -100.0f64..100.0), 3..100)) {
        let (x, y): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        prop_assume!(spread(&x) > 1e-3 && spread(&y) > 1e-3);
        prop_assert!(coefficient_of_determination(&x, &y).unwrap() <= r_squared(&x, &y).unwrap() + 1e-12);
        prop_assert!((coefficient_of_determination(&y, &y).unwrap() - 1.0).abs() < 1e-12);
    }

    // RMSE is symmetric, shift-invariant, scales with |gain|, and bounds MAE from above.
    #[test]
    fn rmse_properties(pairs in vec((-100.0f64..100.0, -100.0f64..100.0), 1..100), shift in -1e3f64..1e3, gain in -10.0f64..10.0) {
        let (x, y): (Vec<f64>, Vec<f64>) = pairs.into_iter().unzip();
        let e = rmse(&x, &y).unwrap();
        prop_assert!((rmse(&y, &x).unwrap() - e).abs() < 1e-12);
        let xs: Vec<f64> = x.iter().map(|v| v + shift).collect();
        let ys: Vec<f64> = y.iter().map(|v| v + shift).collect();
        prop_assert!((rmse(&xs, &ys).unwrap() - e).abs() < 1e-9);
        let xg: Vec<f64> = x.iter().map(|v| v * gain).collect();
        let yg: Vec<f64> = y.iter().map(|v| v * gain).collect();
        prop_assert!((rmse(&xg, &yg).unwrap() - gain.abs() * e).abs() < 1e-9);
        prop_assert!(mean_absolute_error(&x, &y).unwrap() <= e + 1e-12);
    }
}

#[test]
fn constant_offset_gives_rmse_equal_to_offset_and_perfect_r2() {
    let reference: Vec<f64> = (0..100).map(|i| (i as f64 * 0.1).sin() * 500.0 + 600.0).collect();
    let predicted: Vec<f64> = reference.iter().map(|f| f + 50.0).collect();
    let c = Comparison::new(&predicted, &reference, 1000.0).unwrap();
    assert_relative_eq!(c.rmse, 50.0, epsilon = 1e-9);
    assert_relative_eq!(c.normalized_rmse, 0.05, epsilon = 1e-12);
    assert_relative_eq!(c.mean_absolute_error, 50.0, epsilon = 1e-9);
    assert_relative_eq!(c.peak_difference, 50.0, epsilon = 1e-9);
    assert_relative_eq!(c.normalized_peak_difference, 0.05, epsilon = 1e-12);
    assert_relative_eq!(c.r_squared, 1.0, epsilon = 1e-12);
    assert!(c.coefficient_of_determination < 1.0);
    assert_relative_eq!(normalized_rmse(&predicted, &reference, 1000.0).unwrap(), 0.05, epsilon = 1e-12);
    assert!(format!("{c}").contains("RMSE = 50.0000"));
}
