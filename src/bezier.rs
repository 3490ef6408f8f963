//! Curves made of quintic Bézier segments, as Millard et al. (2013) build
//! OpenSim's `Millard2012EquilibriumMuscle` curves (OpenSim's
//! `SmoothSegmentedFunction` and `SegmentedQuinticBezierToolkit`).
//!
//! Each segment joins two points with given slopes by a "C"-shaped corner:
//! with C the intersection of the two tangent lines and c the curviness
//! (already scaled, in (0, 1)), its six control points are
//!
//! P₀ = (x₀, y₀), P₁ = P₂ = P₀ + c (C − P₀), P₃ = P₄ = P₅ + c (C − P₅), P₅ = (x₁, y₁),
//!
//! (C at the midpoint in x where the two slopes agree to √ε). A curve is a
//! chain of segments over [x₀, x₁], extended linearly outside it with the end
//! slopes. At x inside, the segment's parameter u solves x(u) = x, a
//! quintic monotone in u (its control points' x increase): by Newton's method
//! safeguarded by bisection on [0, 1], so that it always converges, to the
//! rounding of x(u), within 64 iterations (OpenSim stops at |x(u) − x| ≤
//! 100 ε, which bounds the difference in y by 100 ε |dy/dx|). Its first guess
//! is a cubic Hermite interpolation in a 16-interval table of u(x) built with
//! the segment, and a Newton step below ¼√(ε/M) (M bounding the quintic's
//! x″/2x′) is taken without evaluating its end: about two evaluations per
//! solve. Then y = y(u) and dy/dx = y′(u) / x′(u).

use crate::error::{Error, Result};
use crate::num::lit;
use num_traits::Float;

/// The number of intervals of a segment's table of u(x) (the Newton
/// iteration's first guess, by cubic Hermite interpolation in it).
const GUESS_INTERVALS: usize = 16;

/// One quintic corner segment: per coordinate its four distinct control
/// points [P₀, P₁ = P₂, P₃ = P₄, P₅], evaluated in the Bernstein form (a
/// convex combination: exact at u = 0 and 1, rounding within a few ε of the
/// control points' size), and a table of u and du/dx at equally spaced x for
/// the solve's first guess.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment<T> {
    x: [T; 4],
    y: [T; 4],
    /// u at x = x₀ + k (x₅ − x₀)/16, k = 0 … 16.
    guess: [T; GUESS_INTERVALS + 1],
    /// du per table interval there ((x₅ − x₀)/16 / x′(u)), for a cubic
    /// Hermite interpolation of the table.
    guess_slope: [T; GUESS_INTERVALS + 1],
    /// 16/(x₅ − x₀).
    inv_step: T,
    /// A Newton step this small is taken without evaluating its end: ¼√(ε/M),
    /// M = max |x″| / (2 min x′) over the segment, so that the step's own
    /// error M · step² is below ε/16 (0 where x′ vanishes somewhere).
    accept: T,
}

#[cfg(test)]
thread_local! {
    pub(crate) static ITERATIONS: core::cell::Cell<usize> = const { core::cell::Cell::new(0) };
}

/// B(u) = (1−u)⁵ P₀ + (5u(1−u)⁴ + 10u²(1−u)³) P₁ + (10u³(1−u)² + 5u⁴(1−u)) P₃ + u⁵ P₅.
#[inline(always)]
fn bernstein<T: Float>(p: &[T; 4], u: T) -> T {
    bernstein_and_derivative(p, u).0
}

/// B(u) and B′(u) = 5 ((1−u)⁴ (P₁ − P₀) + 6u²(1−u)² (P₃ − P₁) + u⁴ (P₅ − P₃)),
/// sharing their powers.
#[inline(always)]
fn bernstein_and_derivative<T: Float>(p: &[T; 4], u: T) -> (T, T) {
    let s = T::one() - u;
    let (u2, s2) = (u * u, s * s);
    let (five, two) = (lit::<T>(5.0), lit::<T>(2.0));
    let (u4, s4) = (u2 * u2, s2 * s2);
    let value = s4 * s * p[0]
        + five * u * s2 * s * (s + two * u) * p[1]
        + five * u2 * u * s * (two * s + u) * p[2]
        + u4 * u * p[3];
    let slope = five * (s4 * (p[1] - p[0]) + lit::<T>(6.0) * u2 * s2 * (p[2] - p[1]) + u4 * (p[3] - p[2]));
    (value, slope)
}

#[inline(always)]
fn bernstein_derivative<T: Float>(p: &[T; 4], u: T) -> T {
    bernstein_and_derivative(p, u).1
}

impl<T: Float> Segment<T> {
    /// The corner from (x0, y0) with slope `dydx0` to (x1, y1) with slope
    /// `dydx1`, curviness `c` (scaled: OpenSim's 0.1 + 0.8 × the user's).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `curve` where the points and slopes
    /// do not make a "C"-shaped corner (the tangents' intersection must be
    /// nearer to each point than the points are to each other), or where a
    /// control point is not finite.
    pub(crate) fn corner(
        curve: &'static str,
        [x0, y0, dydx0]: [T; 3],
        [x1, y1, dydx1]: [T; 3],
        c: T,
    ) -> Result<Self> {
        let finite = [x0, y0, dydx0, x1, y1, dydx1, c].iter().all(|v| v.is_finite());
        let x_c = if (dydx0 - dydx1).abs() > T::epsilon().sqrt() {
            (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
        } else {
            (x1 + x0) / lit(2.0)
        };
        let y_c = (x_c - x1) * dydx1 + y1;
        let (a, b, d) = (
            (x_c - x0).powi(2) + (y_c - y0).powi(2),
            (x_c - x1).powi(2) + (y_c - y1).powi(2),
            (x1 - x0).powi(2) + (y1 - y0).powi(2),
        );
        let corner = d > a && d > b;
        let (x0_mid, y0_mid) = (x0 + c * (x_c - x0), y0 + c * (y_c - y0));
        let (x1_mid, y1_mid) = (x1 + c * (x_c - x1), y1 + c * (y_c - y1));
        let xs = [x0, x0_mid, x1_mid, x1];
        let ys = [y0, y0_mid, y1_mid, y1];
        let increasing = xs.windows(2).all(|w| w[1] >= w[0]) && x1 > x0;
        if !(finite && corner && increasing && xs.iter().chain(&ys).all(|v| v.is_finite())) {
            return Err(Error::InvalidParameter {
                name: curve,
                value: crate::num::report(x1),
                expected: "parameters whose points and slopes make C-shaped corners (OpenSim's condition on the curve's parameters)",
            });
        }
        let x = [x0, x0_mid, x1_mid, x1];
        let inv_step = lit::<T>(GUESS_INTERVALS as f64) / (x1 - x0);
        let mut guess = [T::zero(); GUESS_INTERVALS + 1];
        for (k, g) in guess.iter_mut().enumerate() {
            let at = x0 + (x1 - x0) * lit::<T>(k as f64 / GUESS_INTERVALS as f64);
            *g = Self::solve(&x, at, ((at - x0) / (x1 - x0)).max(T::zero()).min(T::one()), T::zero());
        }
        guess[GUESS_INTERVALS] = T::one();
        let interval = (x1 - x0) / lit(GUESS_INTERVALS as f64);
        let guess_slope = guess.map(|u| interval / bernstein_derivative(&x, u));
        // Newton's error after a step of size h is about (x″/2x′) h²: bound
        // the ratio on a fine grid (with a factor 4 for what the grid misses).
        let (mut most_curved, mut least_slope) = (T::zero(), T::infinity());
        for k in 0..=64 {
            let u = lit::<T>(k as f64 / 64.0);
            let s = T::one() - u;
            let (a, b, c) = (x[1] - x[0], x[2] - x[1], x[3] - x[2]);
            let second =
                lit::<T>(20.0) * (-(s * s * s) * a + lit::<T>(3.0) * u * s * (s - u) * b + u * u * u * c);
            most_curved = most_curved.max(second.abs());
            least_slope = least_slope.min(bernstein_derivative(&x, u));
        }
        let m = lit::<T>(4.0) * most_curved / (lit::<T>(2.0) * least_slope);
        let accept = if least_slope > T::zero() && m.is_finite() {
            lit::<T>(0.25) * (T::epsilon() / m.max(T::epsilon())).sqrt()
        } else {
            T::zero()
        };
        Ok(Self { x, y: [y0, y0_mid, y1_mid, y1], guess, guess_slope, inv_step, accept })
    }

    /// The parameter u in [0, 1] where the coordinate `p` (increasing in u)
    /// takes the value `v`, from the first guess `u`: Newton's method on the
    /// bracket [0, 1], which each evaluation narrows, bisecting where a step
    /// would leave it; at most 64 iterations (the bracket alone reaches ε by
    /// then).
    #[inline]
    fn solve(p: &[T; 4], v: T, mut u: T, accept: T) -> T {
        let (mut lo, mut hi) = (T::zero(), T::one());
        let tiny = lit::<T>(4.0) * T::epsilon();
        for _iteration in 0..64 {
            #[cfg(test)]
            ITERATIONS.with(|c| c.set(c.get() + 1));
            let (value, slope) = bernstein_and_derivative(p, u);
            let f = value - v;
            if f == T::zero() {
                return u;
            }
            if f < T::zero() {
                lo = u;
            } else {
                hi = u;
            }
            let step = f / slope;
            let mut next = u - step;
            if !(next > lo && next < hi) {
                next = (lo + hi) / lit(2.0);
            } else if step.abs() <= accept {
                return next;
            }
            if (next - u).abs() <= tiny || hi - lo <= tiny {
                return next;
            }
            u = next;
        }
        u
    }

    /// The parameter where x(u) = `x` (x within the segment), from the
    /// table's linear interpolation.
    #[inline]
    fn u_at(&self, x: T) -> T {
        let at = ((x - self.x[0]) * self.inv_step).max(T::zero());
        let k = at.to_usize().unwrap_or(0).min(GUESS_INTERVALS - 1);
        let t = (at - lit(k as f64)).min(T::one());
        // Cubic Hermite in the table (its slopes from x′): within about 10⁻⁷
        // of u away from the corners' tight ends.
        let (t2, t3) = (t * t, t * t * t);
        let (two, three) = (lit::<T>(2.0), lit::<T>(3.0));
        let guess = (two * t3 - three * t2 + T::one()) * self.guess[k]
            + (t3 - two * t2 + t) * self.guess_slope[k]
            + (three * t2 - two * t3) * self.guess[k + 1]
            + (t3 - t2) * self.guess_slope[k + 1];
        Self::solve(&self.x, x, guess.max(T::zero()).min(T::one()), self.accept)
    }

    #[inline]
    fn value_and_slope(&self, x: T) -> (T, T) {
        let u = self.u_at(x);
        (bernstein(&self.y, u), bernstein_derivative(&self.y, u) / bernstein_derivative(&self.x, u))
    }

    /// The x where y(u) = `y`, for a segment whose y increases with u.
    #[inline]
    fn x_at_y(&self, y: T) -> T {
        let guess = ((y - self.y[0]) / (self.y[3] - self.y[0])).max(T::zero()).min(T::one());
        bernstein(&self.x, Self::solve(&self.y, y, guess, T::zero()))
    }
}

/// A chain of `N` segments over [x₀, x₁], linear outside it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct SegmentedCurve<T, const N: usize> {
    segments: [Segment<T>; N],
    start: [T; 3],
    end: [T; 3],
}

impl<T: Float, const N: usize> SegmentedCurve<T, N> {
    /// The curve through `points` ((x, y, dy/dx) at each joint, N + 1 of
    /// them) with each corner's curviness (scaled), extended with the slopes
    /// of its end points.
    ///
    /// # Errors
    /// As [`Segment::corner`].
    pub(crate) fn through(curve: &'static str, points: &[[T; 3]], curviness: &[T; N]) -> Result<Self> {
        debug_assert_eq!(points.len(), N + 1);
        let mut segments = [Segment {
            x: [T::zero(); 4],
            y: [T::zero(); 4],
            guess: [T::zero(); GUESS_INTERVALS + 1],
            guess_slope: [T::zero(); GUESS_INTERVALS + 1],
            inv_step: T::zero(),
            accept: T::zero(),
        }; N];
        for (i, segment) in segments.iter_mut().enumerate() {
            *segment = Segment::corner(curve, points[i], points[i + 1], curviness[i])?;
        }
        Ok(Self { segments, start: points[0], end: points[N] })
    }

    /// The segment holding `x` (within [x₀, x₁]).
    #[inline]
    fn segment(&self, x: T) -> &Segment<T> {
        self.segments.iter().find(|s| x < s.x[3]).unwrap_or(&self.segments[N - 1])
    }

    /// y(x) and dy/dx. NaN for a NaN `x`.
    #[inline]
    pub(crate) fn value_and_derivative(&self, x: T) -> (T, T) {
        let ([x0, y0, k0], [x1, y1, k1]) = (self.start, self.end);
        if x < x0 {
            (y0 + k0 * (x - x0), k0)
        } else if x > x1 {
            (y1 + k1 * (x - x1), k1)
        } else if x.is_nan() {
            (x, x)
        } else {
            self.segment(x).value_and_slope(x)
        }
    }

    /// y(x).
    #[inline]
    pub(crate) fn value(&self, x: T) -> T {
        self.value_and_derivative(x).0
    }

    /// The x where the curve, increasing, takes the value `y` (linear beyond
    /// its ends; NaN where an end's slope is 0 and `y` is beyond it).
    pub(crate) fn inverse(&self, y: T) -> T {
        let ([x0, y0, k0], [x1, y1, k1]) = (self.start, self.end);
        if y < y0 {
            if k0 > T::zero() { x0 + (y - y0) / k0 } else { T::nan() }
        } else if y > y1 {
            if k1 > T::zero() { x1 + (y - y1) / k1 } else { T::nan() }
        } else if y.is_nan() {
            y
        } else {
            let segment = self.segments.iter().find(|s| y < s.y[3]).unwrap_or(&self.segments[N - 1]);
            segment.x_at_y(y)
        }
    }

    /// The joints' x: where each segment starts, and the curve's end.
    #[cfg(test)]
    pub(crate) fn joints(&self) -> Vec<T> {
        self.segments.iter().map(|s| s.x[0]).chain(core::iter::once(self.end[0])).collect()
    }
}

/// OpenSim's curviness scaling: 0.1 + 0.8 c, keeping corners away from the
/// degenerate c = 0 and c = 1 (`SmoothSegmentedFunctionFactory::scaleCurviness`).
pub(crate) fn scaled_curviness<T: Float>(curviness: T) -> T {
    lit::<T>(0.1) + lit::<T>(0.8) * curviness
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// A corner from (0, 0) with slope 0 to (1, 1) with slope 2: the tangents
    /// meet at C = (0.5, 0); with c = 0.5 the control points are (0, 0),
    /// (0.25, 0) twice, (0.75, 0.5) twice and (1, 1).
    #[test]
    fn corner_control_points_by_hand() {
        let s = Segment::corner("test", [0.0, 0.0, 0.0], [1.0, 1.0, 2.0], 0.5).unwrap();
        assert_eq!(s.x, [0.0, 0.25, 0.75, 1.0]);
        assert_eq!(s.y, [0.0, 0.0, 0.5, 1.0]);
        // Ends: the points, with their slopes.
        let c =
            SegmentedCurve::<f64, 1>::through("test", &[[0.0, 0.0, 0.0], [1.0, 1.0, 2.0]], &[0.5]).unwrap();
        assert_eq!(c.value(0.0), 0.0);
        assert_eq!(c.value(1.0), 1.0);
        assert_relative_eq!(c.value_and_derivative(1e-9).1, 0.0, epsilon = 1e-6);
        assert_relative_eq!(c.value_and_derivative(1.0 - 1e-12).1, 2.0, epsilon = 1e-9);
        // Linear beyond.
        assert_eq!(c.value_and_derivative(2.0), (3.0, 2.0));
        assert_eq!(c.value_and_derivative(-1.0), (0.0, 0.0));
        // u solves x(u) = x to the last bits, and the inverse inverts.
        for x in [0.01, 0.2, 0.5, 0.77, 0.999] {
            let s = &c.segments[0];
            let u = s.u_at(x);
            assert!(
                (bernstein(&s.x, u) - x).abs() <= 2.0 * f64::EPSILON,
                "x({u}) = {} for {x}",
                bernstein(&s.x, u)
            );
            assert_relative_eq!(c.inverse(c.value(x)), x, max_relative = 1e-12);
        }
        // The corner form is the full Bernstein form with P₁ = P₂, P₃ = P₄.
        let p = [0.3, -1.0, -1.0, 0.5, 0.5, 1.5];
        let full = |u: f64| {
            let b = [1.0, 5.0, 10.0, 10.0, 5.0, 1.0];
            (0..6).map(|k| b[k] * u.powi(k as i32) * (1.0 - u).powi(5 - k as i32) * p[k]).sum::<f64>()
        };
        for u in [0.0, 0.1, 0.45, 0.9, 1.0] {
            assert_relative_eq!(bernstein(&[0.3, -1.0, 0.5, 1.5], u), full(u), epsilon = 1e-15);
            let h = 1e-6;
            let numeric = (full(u + h) - full(u - h)) / (2.0 * h);
            assert_relative_eq!(bernstein_derivative(&[0.3, -1.0, 0.5, 1.5], u), numeric, epsilon = 1e-8);
        }
    }

    /// The slope from y′(u)/x′(u) agrees with a central difference of y(x).
    #[test]
    fn derivative_matches_a_difference() {
        let c = SegmentedCurve::<f64, 2>::through(
            "test",
            &[[0.0, 0.0, 0.0], [0.5, 0.2, 1.0], [1.0, 1.0, 3.0]],
            &[scaled_curviness(0.7); 2],
        )
        .unwrap();
        for x in [0.05, 0.3, 0.49, 0.51, 0.8, 0.97] {
            let h = 1e-6;
            let numeric = (c.value(x + h) - c.value(x - h)) / (2.0 * h);
            assert_relative_eq!(c.value_and_derivative(x).1, numeric, max_relative = 1e-7);
        }
        assert_eq!(c.joints(), vec![0.0, 0.5, 1.0]);
    }

    /// The table's guess and the unevaluated last Newton step keep the solve
    /// to the rounding of x(u) (as the fully iterated solve), in about two
    /// evaluations.
    #[test]
    fn the_fast_solve_is_the_full_solve() {
        let curves = [
            crate::opensim::MillardActiveForceLength::<f64>::default().curve.segments.to_vec(),
            crate::opensim::MillardFiberForceLength::<f64>::default().curve.segments.to_vec(),
            crate::opensim::MillardForceVelocity::<f64>::default().curve.segments.to_vec(),
            crate::opensim::MillardTendonCurve::<f64>::default().curve.segments.to_vec(),
        ];
        ITERATIONS.with(|i| i.set(0));
        let mut solves = 0;
        for segment in curves.iter().flatten() {
            for k in 0..=2000 {
                let x = segment.x[0] + (segment.x[3] - segment.x[0]) * k as f64 / 2000.0;
                let fast = segment.u_at(x);
                solves += 1;
                let full = Segment::solve(&segment.x, x, 0.5, 0.0);
                let scale = segment.x[0].abs().max(segment.x[3].abs());
                // (The evaluation of x(u) rounds to a few ε: the full solve's
                // residual is the reference.)
                let (ours, best) =
                    ((bernstein(&segment.x, fast) - x).abs(), (bernstein(&segment.x, full) - x).abs());
                assert!(
                    ours <= 2.0 * best.max(8.0 * f64::EPSILON * scale),
                    "{x}: residual {ours:e} against {best:e}"
                );
                assert!((fast - full).abs() <= 1e-12, "{x}: fast {fast}, full {full}");
            }
        }
        let per_solve = ITERATIONS.with(|i| i.get()) as f64 / solves as f64;
        // (The full solves are counted too: subtract their share.)
        assert!(per_solve < 12.0, "{per_solve} evaluations per pair of solves");
    }

    /// An "S" (the tangents meet beyond the points) is not a corner.
    #[test]
    fn s_shapes_are_rejected() {
        assert!(Segment::corner("test", [0.0, 0.0, 3.0], [1.0, 1.0, 3.0], 0.5).is_err());
        assert!(Segment::corner("test", [0.0, 0.0, 0.0], [1.0, 1.0, -1.0], 0.5).is_err());
        assert!(Segment::corner("test", [0.0, 0.0, f64::NAN], [1.0, 1.0, 2.0], 0.5).is_err());
    }
}
