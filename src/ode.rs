//! The crate's adaptive ODE integrator (crate-private): Dormand and Prince's
//! explicit Runge–Kutta pair of order 5(4) (Dormand & Prince 1980), with the
//! step-size control (a PI controller with Lund stabilisation), the initial
//! step estimate and the dense output of order 4 of Hairer, Nørsett and
//! Wanner's DOPRI5 (Solving ODEs I, II.4–II.6), over a state of N floats.
//!
//! Written here rather than taken from `ode_solvers` or `diffsol` (see
//! Cargo.toml): the unit's right-hand side can be undefined at a trial stage
//! (a stage state outside the fibre's feasible range), which a step must treat
//! as a rejection, not a number; the state is `[T; N]` for any
//! `num_traits::Float`, without a second linear-algebra crate; nothing is
//! allocated per step; and outputs land on the data's sample times through
//! the dense output.

use crate::num::lit;
use num_traits::Float;

/// Tolerances and limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tolerance<T, const N: usize> {
    /// Relative tolerance per component.
    pub relative: T,
    /// Absolute tolerance per component.
    pub absolute: [T; N],
    /// Most steps (accepted and rejected).
    pub max_steps: usize,
}

/// Why an integration stopped short.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum OdeFailure<T> {
    /// The step size fell below the float's resolution of the time.
    StepTooSmall { time: T, step: T },
    /// `max_steps` used up.
    TooManySteps { time: T, steps: usize },
    /// The right-hand side is not defined at the initial state.
    Undefined { time: T },
}

/// Counts of an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub(crate) struct Stats {
    pub accepted: usize,
    pub rejected: usize,
    pub evaluations: usize,
}

// Dormand–Prince 5(4) coefficients.
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A21: f64 = 0.2;
const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
const A5: [f64; 4] = [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0];
const A6: [f64; 5] = [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0];
const A7: [f64; 6] = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0];
/// Error coefficients: the 5th-order weights (A7) minus the 4th-order ones.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense output (Hairer's `contd5`).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

fn axpy<T: Float, const N: usize>(y: &[T; N], h: T, terms: &[(f64, &[T; N])]) -> [T; N] {
    let mut out = *y;
    for (i, o) in out.iter_mut().enumerate() {
        let mut s = T::zero();
        for (c, k) in terms {
            if *c != 0.0 {
                s = s + lit::<T>(*c) * k[i];
            }
        }
        *o = *o + h * s;
    }
    out
}

/// Integrates y′ = f(t, y) from (t0, y0) to `t_end`, calling `output(t, y, dy)`
/// at every `t0 + k · interval` (k = 1, 2, …, up to `t_end`) from the dense
/// output, with `dy` the interpolant's derivative. `f` returns `None` where it
/// is not defined; the step is then rejected and retried smaller.
pub(crate) fn dopri5<T: Float, const N: usize>(
    mut f: impl FnMut(T, &[T; N]) -> Option<[T; N]>,
    t0: T,
    y0: [T; N],
    t_end: T,
    interval: T,
    tolerance: &Tolerance<T, N>,
    mut output: impl FnMut(T, &[T; N]),
) -> Result<Stats, OdeFailure<T>> {
    let mut stats = Stats::default();
    let (safety, min_factor, max_factor, beta): (T, T, T, T) = (lit(0.9), lit(0.2), lit(10.0), lit(0.04));
    let expo = lit::<T>(0.2) - beta * lit(0.75);
    let scale = |y: &[T; N], z: &[T; N], i: usize| {
        tolerance.absolute[i] + tolerance.relative * y[i].abs().max(z[i].abs())
    };
    let norm = |e: &[T; N], y: &[T; N], z: &[T; N]| {
        let mut s = T::zero();
        for (i, e) in e.iter().enumerate() {
            let r = *e / scale(y, z, i);
            s = s + r * r;
        }
        (s / lit(N as f64)).sqrt()
    };
    let mut t = t0;
    let mut y = y0;
    stats.evaluations += 1;
    let mut k1 = match f(t, &y) {
        Some(k) => k,
        None => return Err(OdeFailure::Undefined { time: t }),
    };
    // Initial step (Hairer's `hinit`): from the sizes of y and y′, then refined by one Euler step.
    let mut h = {
        let (d0, d1) = (norm(&y, &y, &y), norm(&k1, &y, &y));
        let h0 = if d0 < lit(1e-5) || d1 < lit(1e-5) { lit(1e-6) } else { lit::<T>(0.01) * d0 / d1 };
        let h0 = h0.min(t_end - t0);
        let y1 = axpy(&y, h0, &[(1.0, &k1)]);
        stats.evaluations += 1;
        let h1 = match f(t + h0, &y1) {
            Some(k) => {
                let diff: [T; N] = core::array::from_fn(|i| k[i] - k1[i]);
                let d2 = norm(&diff, &y, &y) / h0;
                let big = d1.max(d2);
                if big <= lit(1e-15) {
                    (h0 * lit(1e-3)).max(lit(1e-6))
                } else {
                    (lit::<T>(0.01) / big).powf(lit(0.2))
                }
            }
            None => h0 * lit(0.1),
        };
        (h0 * lit(100.0)).min(h1).min(t_end - t0)
    };
    let mut previous_error: T = lit(1e-4);
    let mut next_output = 1usize;
    let mut rejected_last = false;
    while t < t_end {
        if stats.accepted + stats.rejected >= tolerance.max_steps {
            return Err(OdeFailure::TooManySteps { time: t, steps: stats.accepted + stats.rejected });
        }
        if t + h * lit(0.1) == t || !h.is_finite() || h <= T::zero() {
            return Err(OdeFailure::StepTooSmall { time: t, step: h });
        }
        if t + h > t_end {
            h = t_end - t;
        }
        let stages = (|| {
            let y2 = axpy(&y, h, &[(A21, &k1)]);
            let k2 = f(t + lit::<T>(C[1]) * h, &y2)?;
            let y3 = axpy(&y, h, &[(A3[0], &k1), (A3[1], &k2)]);
            let k3 = f(t + lit::<T>(C[2]) * h, &y3)?;
            let y4 = axpy(&y, h, &[(A4[0], &k1), (A4[1], &k2), (A4[2], &k3)]);
            let k4 = f(t + lit::<T>(C[3]) * h, &y4)?;
            let y5 = axpy(&y, h, &[(A5[0], &k1), (A5[1], &k2), (A5[2], &k3), (A5[3], &k4)]);
            let k5 = f(t + lit::<T>(C[4]) * h, &y5)?;
            let y6 = axpy(&y, h, &[(A6[0], &k1), (A6[1], &k2), (A6[2], &k3), (A6[3], &k4), (A6[4], &k5)]);
            let k6 = f(t + h, &y6)?;
            let y7 = axpy(&y, h, &[(A7[0], &k1), (A7[2], &k3), (A7[3], &k4), (A7[4], &k5), (A7[5], &k6)]);
            let k7 = f(t + h, &y7)?;
            Some((k2, k3, k4, k5, k6, k7, y7))
        })();
        stats.evaluations += 6;
        let Some((_k2, k3, k4, k5, k6, k7, y_new)) = stages else {
            // Undefined at a stage: reject and halve.
            stats.rejected += 1;
            h = h * lit(0.5);
            rejected_last = true;
            continue;
        };
        let error: [T; N] = core::array::from_fn(|i| {
            h * (lit::<T>(E[0]) * k1[i]
                + lit::<T>(E[2]) * k3[i]
                + lit::<T>(E[3]) * k4[i]
                + lit::<T>(E[4]) * k5[i]
                + lit::<T>(E[5]) * k6[i]
                + lit::<T>(E[6]) * k7[i])
        });
        let err = norm(&error, &y, &y_new);
        if !err.is_finite() {
            stats.rejected += 1;
            h = h * lit(0.5);
            rejected_last = true;
            continue;
        }
        let fac11 = err.powf(expo);
        if err <= T::one() {
            // Accepted: the dense output covers (t, t + h].
            let r2: [T; N] = core::array::from_fn(|i| y_new[i] - y[i]);
            let r3: [T; N] = core::array::from_fn(|i| h * k1[i] - r2[i]);
            let r4: [T; N] = core::array::from_fn(|i| r2[i] - h * k7[i] - r3[i]);
            let r5: [T; N] = core::array::from_fn(|i| {
                h * (lit::<T>(D[0]) * k1[i]
                    + lit::<T>(D[2]) * k3[i]
                    + lit::<T>(D[3]) * k4[i]
                    + lit::<T>(D[4]) * k5[i]
                    + lit::<T>(D[5]) * k6[i]
                    + lit::<T>(D[6]) * k7[i])
            });
            let t_new = t + h;
            loop {
                let t_out = t0 + interval * lit(next_output as f64);
                // The last output is at t_end, rounding of the grid notwithstanding.
                let at_end = (t_out - t_end).abs() <= interval * lit(1e-9);
                if !(t_out <= t_new || (at_end && t_new >= t_end)) {
                    break;
                }
                let theta = if at_end && t_new >= t_end { T::one() } else { (t_out - t) / h };
                let theta1 = T::one() - theta;
                let value: [T; N] = core::array::from_fn(|i| {
                    y[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])))
                });
                output(t_out.min(t_end), &value);
                next_output += 1;
                if at_end {
                    break;
                }
            }
            stats.accepted += 1;
            t = t_new;
            y = y_new;
            k1 = k7;
            let mut factor = (fac11 / previous_error.powf(beta) / safety)
                .max(T::one() / max_factor)
                .min(T::one() / min_factor);
            previous_error = err.max(lit(1e-4));
            if rejected_last {
                factor = factor.max(T::one());
            }
            h = h / factor;
            rejected_last = false;
        } else {
            stats.rejected += 1;
            h = h / (fac11 / safety).min(T::one() / min_factor);
            rejected_last = true;
        }
    }
    Ok(stats)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn tolerance<const N: usize>(relative: f64) -> Tolerance<f64, N> {
        Tolerance { relative, absolute: [relative; N], max_steps: 100_000 }
    }

    /// The harmonic oscillator y″ = −y: values and dense output on a grid
    /// against sin and cos, and the error falling with the tolerance.
    #[test]
    fn harmonic_oscillator_to_tolerance() {
        let mut worst = Vec::new();
        for relative in [1e-6, 1e-9, 1e-12] {
            let mut max_error = 0.0f64;
            let stats = dopri5(
                |_t, y: &[f64; 2]| Some([y[1], -y[0]]),
                0.0,
                [0.0, 1.0],
                10.0,
                0.01,
                &tolerance(relative),
                |t, y| max_error = max_error.max((y[0] - t.sin()).abs()).max((y[1] - t.cos()).abs()),
            )
            .unwrap();
            assert!(stats.accepted > 5);
            worst.push(max_error);
        }
        assert!(worst[0] < 2e-5 && worst[1] < 2e-8 && worst[2] < 2e-11, "{worst:?}");
    }

    /// Every grid time is reported once, in order, the last at t_end.
    #[test]
    fn outputs_land_on_the_grid() {
        let mut times = Vec::new();
        dopri5(
            |_t, y: &[f64; 1]| Some([-y[0]]),
            0.0,
            [1.0],
            1.0,
            0.001,
            &tolerance(1e-8),
            |t, y| {
                assert_relative_eq!(y[0], (-t).exp(), max_relative = 1e-7);
                times.push(t);
            },
        )
        .unwrap();
        assert_eq!(times.len(), 1000);
        for (k, t) in times.iter().enumerate() {
            assert_relative_eq!(*t, (k + 1) as f64 * 0.001, max_relative = 1e-12);
        }
        assert_eq!(*times.last().unwrap(), 1.0);
    }

    /// A right-hand side undefined beyond a bound is stepped around by
    /// rejection; one undefined everywhere is an error.
    #[test]
    fn undefined_stages_are_rejected() {
        // y′ = 1 − y towards 1; undefined where y > 1 (never, on the true path).
        let mut last = 0.0;
        dopri5(
            |_t, y: &[f64; 1]| if y[0] > 1.0 { None } else { Some([1.0 - y[0]]) },
            0.0,
            [0.0],
            5.0,
            0.5,
            &tolerance(1e-9),
            |_, y| last = y[0],
        )
        .unwrap();
        assert_relative_eq!(last, 1.0 - (-5.0f64).exp(), max_relative = 1e-8);
        assert!(dopri5(|_t, _y: &[f64; 1]| None, 0.0, [0.0], 1.0, 0.1, &tolerance(1e-9), |_, _| ()).is_err());
    }
}
