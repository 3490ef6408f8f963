//! OpenSim's one-argument `Function`s as a `.osim` gives them for a curve
//! (`RigidTendonMuscle`'s three): `SimmSpline` (also read for the old
//! `NaturalCubicSpline`, which OpenSim 4.6 renames to it),
//! `PiecewiseLinearFunction` and `Constant`.

use crate::error::Result;
use crate::series::check_parameter;
use num_traits::Float;

/// OpenSim's `TINY_NUMBER` (SimmMacros.h): the least interval width its
/// splines divide by.
const TINY: f64 = 1e-7;
/// OpenSim's `ROUNDOFF_ERROR`: an abscissa this close to an end knot takes the
/// knot's value.
const ROUNDOFF: f64 = 2e-13;

/// How an [`OpenSimFunction`] interpolates between its knots.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum FunctionKind {
    /// `SimmSpline`: the cubic spline of Forsythe, Malcolm and Moler (1977),
    /// whose end intervals' third derivatives are the third divided
    /// differences of the four end knots (not a natural spline); a line for
    /// two knots, a parabola for three.
    SimmSpline,
    /// `PiecewiseLinearFunction`: straight lines between the knots.
    PiecewiseLinear,
    /// `Constant`: one value everywhere (one knot).
    Constant,
}

/// A function of one argument as OpenSim 4.6 evaluates it: a spline or
/// polyline through knots (x strictly increasing), extrapolated beyond them
/// along the end slopes, as OpenSim's `SimmSpline::calcValue` and
/// `PiecewiseLinearFunction::calcValue` do.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenSimFunction<T> {
    kind: FunctionKind,
    x: Vec<T>,
    y: Vec<T>,
    b: Vec<T>,
    c: Vec<T>,
    d: Vec<T>,
}

impl<T: Float> OpenSimFunction<T> {
    /// A `SimmSpline` through the knots (`x`, `y`).
    ///
    /// # Errors
    /// Fewer than two knots, `x` and `y` of unequal length, a value not
    /// finite, or `x` not strictly increasing (OpenSim's search for the
    /// interval would not end).
    pub fn simm_spline(x: Vec<T>, y: Vec<T>) -> Result<Self> {
        Self::check(&x, &y, 2)?;
        let (b, c, d) = simm_coefficients(&x, &y);
        Ok(Self { kind: FunctionKind::SimmSpline, x, y, b, c, d })
    }

    /// A `PiecewiseLinearFunction` through the knots (`x`, `y`).
    ///
    /// # Errors
    /// As [`simm_spline`](Self::simm_spline).
    pub fn piecewise_linear(x: Vec<T>, y: Vec<T>) -> Result<Self> {
        Self::check(&x, &y, 2)?;
        let tiny = T::from(TINY).unwrap_or_else(T::epsilon);
        let n = x.len();
        let mut b: Vec<T> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]).max(tiny)).collect();
        b.push(b[n - 2]);
        Ok(Self {
            kind: FunctionKind::PiecewiseLinear,
            x,
            y,
            b,
            c: vec![T::zero(); n],
            d: vec![T::zero(); n],
        })
    }

    /// A `Constant` of value `value`.
    ///
    /// # Errors
    /// `value` not finite.
    pub fn constant(value: T) -> Result<Self> {
        check_parameter("value", value, "finite", |_| true)?;
        let zero = vec![T::zero()];
        Ok(Self {
            kind: FunctionKind::Constant,
            x: zero.clone(),
            y: vec![value],
            b: zero.clone(),
            c: zero.clone(),
            d: zero,
        })
    }

    fn check(x: &[T], y: &[T], least: usize) -> Result<()> {
        crate::series::check_min_len("x", x, least)?;
        crate::series::check_same_len("y", y, "x", x)?;
        crate::series::check_finite("x", x)?;
        crate::series::check_finite("y", y)?;
        match x.windows(2).position(|w| w[1] <= w[0]) {
            None => Ok(()),
            Some(i) => Err(crate::Error::OutOfRange {
                series: "x",
                index: i + 1,
                value: crate::num::report(x[i + 1]),
                expected: "strictly increasing knots",
            }),
        }
    }

    /// Which function it is.
    pub fn kind(&self) -> FunctionKind {
        self.kind
    }

    /// The knots' abscissae.
    pub fn x(&self) -> &[T] {
        &self.x
    }

    /// The knots' values.
    pub fn y(&self) -> &[T] {
        &self.y
    }

    /// The value at `x`: the interval's cubic (line), or beyond the knots the
    /// end knot's value plus its slope times the distance, as OpenSim.
    #[inline]
    pub fn value(&self, x: T) -> T {
        let n = self.x.len();
        if self.kind == FunctionKind::Constant {
            return self.y[0];
        }
        let (first, last) = (self.x[0], self.x[n - 1]);
        if x < first {
            return self.y[0] + (x - first) * self.b[0];
        }
        if x > last {
            return self.y[n - 1] + (x - last) * self.b[n - 1];
        }
        let roundoff = T::from(ROUNDOFF).unwrap_or_else(T::epsilon);
        if (x - first).abs() <= roundoff {
            return self.y[0];
        }
        if (x - last).abs() <= roundoff {
            return self.y[n - 1];
        }
        // The interval k with x[k] ≤ x ≤ x[k+1] (x is within the knots here).
        let k = self.x.partition_point(|&xi| xi <= x).saturating_sub(1).min(n - 2);
        let dx = x - self.x[k];
        self.y[k] + dx * (self.b[k] + dx * (self.c[k] + dx * self.d[k]))
    }
}

crate::persist::serde_via_constructor!(
    OpenSimFunction { kind: FunctionKind, x: Vec<T>, y: Vec<T> },
    |s| Record { kind: s.kind, x: s.x.clone(), y: s.y.clone() },
    |r| match r.kind {
        FunctionKind::SimmSpline => OpenSimFunction::simm_spline(r.x, r.y),
        FunctionKind::PiecewiseLinear => OpenSimFunction::piecewise_linear(r.x, r.y),
        FunctionKind::Constant => match r.y.as_slice() {
            [value] => OpenSimFunction::constant(*value),
            _ => Err(crate::Error::InvalidParameter {
                name: "y",
                value: r.y.len() as f64,
                expected: "one value for a Constant",
            }),
        },
    },
);

/// The coefficients (b, c, d) of `SimmSpline::calcCoefficients` (OpenSim 4.6,
/// after Forsythe, Malcolm and Moler's `spline`): on [x_i, x_{i+1}],
/// s(x) = y_i + b_i dx + c_i dx² + d_i dx³. Interval widths are at least
/// OpenSim's 10⁻⁷.
fn simm_coefficients<T: Float>(x: &[T], y: &[T]) -> (Vec<T>, Vec<T>, Vec<T>) {
    let n = x.len();
    let tiny = T::from(TINY).unwrap_or_else(T::epsilon);
    let width = |i: usize, j: usize| (x[i] - x[j]).max(tiny);
    let (mut b, mut c, mut d) = (vec![T::zero(); n], vec![T::zero(); n], vec![T::zero(); n]);
    if n == 2 {
        let slope = (y[1] - y[0]) / width(1, 0);
        return (vec![slope; 2], c, d);
    }
    let two: T = crate::num::lit(2.0);
    let three: T = crate::num::lit(3.0);
    let (nm1, nm2) = (n - 1, n - 2);
    // The tridiagonal system: b the diagonal, d the off-diagonal, c the right side.
    d[0] = width(1, 0);
    c[1] = (y[1] - y[0]) / d[0];
    for i in 1..nm1 {
        d[i] = width(i + 1, i);
        b[i] = two * (d[i - 1] + d[i]);
        c[i + 1] = (y[i + 1] - y[i]) / d[i];
        c[i] = c[i + 1] - c[i];
    }
    // End conditions: the third derivatives at the ends from divided differences.
    b[0] = -d[0];
    b[nm1] = -d[nm2];
    c[0] = T::zero();
    c[nm1] = T::zero();
    if n > 3 {
        c[0] = c[2] / width(3, 1) - c[1] / width(2, 0);
        c[nm1] = c[nm2] / width(nm1, n - 3) - c[n - 3] / width(nm2, n - 4);
        c[0] = c[0] * d[0] * d[0] / width(3, 0);
        c[nm1] = -c[nm1] * d[nm2] * d[nm2] / width(nm1, n - 4);
    }
    for i in 1..n {
        let t = d[i - 1] / b[i - 1];
        b[i] = b[i] - t * d[i - 1];
        c[i] = c[i] - t * c[i - 1];
    }
    c[nm1] = c[nm1] / b[nm1];
    for i in (0..nm1).rev() {
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }
    b[nm1] = (y[nm1] - y[nm2]) / d[nm2] + d[nm2] * (c[nm2] + two * c[nm1]);
    for i in 0..nm1 {
        b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + two * c[i]);
        d[i] = (c[i + 1] - c[i]) / d[i];
        c[i] = c[i] * three;
    }
    c[nm1] = c[nm1] * three;
    d[nm1] = d[nm2];
    (b, c, d)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_spline_through_a_cubic_reproduces_it() {
        // The end conditions match the third divided differences, which are exact
        // for a cubic: the spline is the cubic itself (FMM's property).
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x + 0.25 * x * x * x;
        let x: Vec<f64> = vec![-1.0, -0.3, 0.4, 1.0, 1.7, 2.5];
        let y: Vec<f64> = x.iter().map(|&x| f(x)).collect();
        let s = OpenSimFunction::simm_spline(x, y).unwrap();
        for i in 0..=70 {
            let t = -1.0 + 0.05 * i as f64;
            assert_relative_eq!(s.value(t), f(t), epsilon = 1e-12);
        }
        // Beyond the knots: the end slope, f'(2.5) = −2 + 2.5 + 0.75 · 6.25.
        let slope = -2.0 + 2.5 + 0.75 * 6.25;
        assert_relative_eq!(s.value(3.0), f(2.5) + 0.5 * slope, epsilon = 1e-11);
    }

    #[test]
    fn two_knots_are_a_line_three_a_parabola_and_a_polyline_is_linear() {
        let line = OpenSimFunction::simm_spline(vec![0.0, 2.0], vec![1.0, 5.0]).unwrap();
        assert_relative_eq!(line.value(0.5), 2.0, epsilon = 1e-15);
        assert_relative_eq!(line.value(-1.0), -1.0, epsilon = 1e-15);
        let p = |x: f64| 3.0 - x + 2.0 * x * x;
        let parabola =
            OpenSimFunction::simm_spline(vec![0.0, 1.0, 3.0], vec![p(0.0), p(1.0), p(3.0)]).unwrap();
        assert_relative_eq!(parabola.value(2.2), p(2.2), epsilon = 1e-12);
        let poly = OpenSimFunction::piecewise_linear(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, 3.0]).unwrap();
        assert_relative_eq!(poly.value(2.0), 2.5, epsilon = 1e-15);
        assert_relative_eq!(poly.value(5.0), 4.0, epsilon = 1e-15); // the last interval's slope
        assert_eq!(OpenSimFunction::constant(0.7).unwrap().value(1e9), 0.7);
    }

    #[test]
    fn knots_that_do_not_increase_are_refused() {
        assert!(OpenSimFunction::simm_spline(vec![0.0, 1.0, 1.0], vec![0.0; 3]).is_err());
        assert!(OpenSimFunction::simm_spline(vec![0.0], vec![0.0]).is_err());
        assert!(OpenSimFunction::piecewise_linear(vec![0.0, f64::NAN], vec![0.0; 2]).is_err());
        assert!(OpenSimFunction::simm_spline(vec![0.0, 1.0], vec![0.0]).is_err());
    }
}
