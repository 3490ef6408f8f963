//! The per-sample solver of Eq. 4-12: a bracket search from the previous
//! sample's solution, then Brent's method (bisection safeguarded by secant and
//! inverse quadratic interpolation), which cannot diverge. It stops when the
//! bracket has closed to the tolerance, or as soon as an interpolation step is
//! itself within the tolerance with |R| within its own: the root then lies
//! within that step of the current point (the interpolation converging
//! superlinearly, far closer), and the evaluations that would close the bracket
//! are saved. It also stops one interpolation step early, returning that step's
//! point unevaluated, where the quadratics through the last three evaluations
//! of R, cos β and F̂ show the root within a sixteenth of the tolerance of it
//! and cos β and F̂ there as accurate as the tolerance on length allows
//! (`Residual::beyond`): the evaluation Brent's method would spend confirming
//! it is saved too. The reported residual is then |R| at the last evaluated
//! point, an upper bound on it at the returned one.
//!
//! Unknown: the fascicle length l_f. With d = l_b − l_apo,i > 0 and
//! F = F̂_f(l_f), the belly relation l_b = l_apo,i (1 + C F cos β) + l_f cos β
//! (Eq. 4-2 corrected, with Eq. 4-6/4-11) gives
//!
//! cos β = d / (l_f + l_apo,i C F),
//!
//! and Eq. 4-12 becomes one equation,
//!
//! R(l_f) = (l_f / l_f,i)^(1−n) sin β (1 + C F cos β) − sin β_i = 0.
//!
//! Where cos β would exceed 1 (fascicle too short to span the belly) R is
//! continued by its value at β = 0, −sin β_i < 0, so R is continuous on
//! (0, ∞), negative towards 0 and positive for long fascicles: a root can
//! always be bracketed for n < 1, and every root found has 0 < β < π/2.
//!
//! When the initial state carries a fascicle force F̂_i, l_apo,i is the
//! aponeurosis stretched by K_i = 1 + C F̂_i cos β_i: the unloaded length
//! l_apo,i/K_i replaces l_apo,i above and sin β_i K_i replaces sin β_i, which
//! makes the initial state a solution. For F̂_i = 0 these are Eq. 4-12 as printed.

use super::{StepProblem, StepSolution};
use crate::error::{Error, Result};
use crate::num::{lit, report};
use crate::series::check_parameter;
use num_traits::Float;

/// Tolerances and limits of the geometry solver.
///
/// The defaults: fascicle length to 64 machine epsilons relative to l_f,i
/// (1.4e-14 for f64, 7.6e-6 for f32), residual of Eq. 4-12 below √ε
/// (1.5e-8 for f64, 3.5e-4 for f32), 100 Brent iterations and 60 bracket
/// expansions (each at least doubling the search step, more where the secant
/// through the last two probes puts the root further on).
///
/// A solve meets the length tolerance in one of three ways: the bracket closes
/// to it; an interpolation step falls within a sixteenth of it (the point
/// before the step is returned); or the quadratics through the last three
/// evaluations of the constraint, cos β and F̂ show the next interpolation step
/// within a sixteenth of it of the root, and cos β and F̂ there no less
/// accurate than the tolerance on length allows. The step is then returned
/// unevaluated, with cos β and F̂ from those quadratics, and the residual is the
/// one at the last point evaluated. In every case |residual| is within
/// `residual_tolerance`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverSettings<T> {
    tolerance: T,
    residual_tolerance: T,
    max_iterations: usize,
    max_bracket_steps: usize,
}

impl<T: Float> Default for SolverSettings<T> {
    fn default() -> Self {
        Self {
            tolerance: T::epsilon() * lit(64.0),
            residual_tolerance: T::epsilon().sqrt(),
            max_iterations: 100,
            max_bracket_steps: 60,
        }
    }
}

impl<T: Float> SolverSettings<T> {
    /// Custom settings: `tolerance` on fascicle length relative to l_f,i,
    /// `residual_tolerance` on |R|, and the iteration limits.
    ///
    /// # Errors
    /// A tolerance not finite or ≤ 0; a limit of 0.
    pub fn new(
        tolerance: T,
        residual_tolerance: T,
        max_iterations: usize,
        max_bracket_steps: usize,
    ) -> Result<Self> {
        check_parameter("tolerance", tolerance, "finite and > 0", |t| t > T::zero())?;
        check_parameter("residual_tolerance", residual_tolerance, "finite and > 0", |t| t > T::zero())?;
        for (name, n) in [("max_iterations", max_iterations), ("max_bracket_steps", max_bracket_steps)] {
            if n == 0 {
                return Err(Error::InvalidParameter { name, value: 0.0, expected: "at least 1" });
            }
        }
        Ok(Self { tolerance, residual_tolerance, max_iterations, max_bracket_steps })
    }

    /// Tolerance on fascicle length, relative to l_f,i.
    pub fn tolerance(&self) -> T {
        self.tolerance
    }

    /// Tolerance on |R| of Eq. 4-12.
    pub fn residual_tolerance(&self) -> T {
        self.residual_tolerance
    }

    /// Limit on Brent iterations.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// Limit on bracket expansions.
    pub fn max_bracket_steps(&self) -> usize {
        self.max_bracket_steps
    }
}

/// One evaluation of Eq. 4-12: length, R (NaN where R is continued, or the
/// force not finite), cos β and F̂.
#[derive(Clone, Copy)]
struct Evaluation<T> {
    length: T,
    residual: T,
    cos: T,
    force: T,
}

/// Eq. 4-12 at one sample. `aponeurosis` is the unloaded aponeurosis length and
/// `sin_initial` the constraint's constant sin β_i K_i.
struct Residual<'a, T> {
    /// The last three evaluations, newest first: the solution's pennation and
    /// force need no fresh evaluation, and the last interpolation step need not
    /// be evaluated where these three show it accurate (see [`Residual::beyond`]).
    recent: core::cell::Cell<[Evaluation<T>; 3]>,
    span: T,
    aponeurosis: T,
    inv_fascicle_initial: T,
    sin_initial: T,
    /// 1 / (2 sin β_i K_i).
    half_inv_sin_initial: T,
    compliance: T,
    exponent: T,
    /// The binomial coefficients of (1 + t)^(1−n) up to t⁴.
    binomial: [T; 4],
    /// (l, 1/l, (l/l_f,i)^(1−n)) at the step's first evaluation, the centre of
    /// the series for the later, nearby ones.
    anchor: core::cell::Cell<(T, T, T)>,
    force: &'a dyn Fn(T) -> T,
}

impl<T: Float> Residual<'_, T> {
    /// (R, cos β) at fascicle length `l`; R is NaN where the force model is not finite.
    #[inline]
    fn eval(&self, l: T) -> (T, T) {
        let f = (self.force)(l);
        let cos = self.span / (l + self.aponeurosis * self.compliance * f);
        let (residual, returned) = if !f.is_finite() {
            (T::nan(), (T::nan(), cos))
        } else if !(cos < T::one() && cos > T::zero()) {
            // Too short to span the belly (or a negative force pushing the
            // aponeurosis shorter than the span): continued by R at β = 0.
            (T::nan(), (-self.sin_initial * lit(0.5), T::one()))
        } else {
            // With A = stretch · sin β · (1 + C F̂ cos β), Eq. 4-12 is A = sin β_i K_i;
            // it is solved as (A² − (sin β_i K_i)²) / (2 sin β_i K_i) = 0, the same
            // root and, there, the same slope, without the square root of sin β
            // (and, for n = ½, of the stretch).
            let sin2 = T::one() - cos * cos;
            let g = T::one() + self.compliance * f * cos;
            let a2 = self.stretch_squared(l) * sin2 * g * g;
            let r = (a2 - self.sin_initial * self.sin_initial) * self.half_inv_sin_initial;
            (r, (r, cos))
        };
        let [newest, older, _] = self.recent.get();
        self.recent.set([Evaluation { length: l, residual, cos, force: f }, newest, older]);
        returned
    }

    /// The solution `d` beyond the newest evaluation `b`, with its cos β and F̂,
    /// where the last three evaluations show that it need not be evaluated.
    ///
    /// Through the three (b, a, z, newest first), each of R, cos β and F̂ is a
    /// quadratic in Newton's form, `g(b + d) = g_b + d g[b,a] + d (d + b − a) g[b,a,z]`.
    /// The step is taken unevaluated when (i) R's quadratic puts the root within
    /// a sixteenth of `tol` of b + d, its value there and its curvature term (a
    /// bound on the quadratic's own error, which is of the next order) both
    /// counted; and (ii) the curvature terms of cos β and F̂ are no larger than
    /// their changes over `tol`, so that they are returned as accurately as the
    /// length. The solver only asks once d is a converging interpolation step
    /// with |R(b)| within its tolerance; where a test fails it evaluates b + d
    /// as Brent's method would.
    fn beyond(&self, b: T, d: T, tol: T) -> Option<(T, T, T)> {
        let [p0, p1, p2] = self.recent.get();
        if !(p0.length == b && p1.length != p0.length && p2.length != p1.length && p2.length != p0.length) {
            return None;
        }
        // The quadratics at the length returned, b + d rounded, exactly: x − b is
        // exact (x and b are within a factor of 2), and with d itself the force
        // returned would be the force half an ulp of length away, which in f32 is
        // a relative 10⁻⁵ (the force-velocity slope, over Δt l₀, is that steep).
        let x = b + d;
        let d = x - b;
        let (h1, h2) = (p0.length - p1.length, p1.length - p2.length);
        let (i1, i2, ih) = (T::one() / h1, T::one() / h2, T::one() / (h1 + h2));
        let w = d * (d + h1);
        let margin: T = lit(16.0);
        // (value at b + d, slope, curvature term) of each quadratic.
        let quadratic = |g0: T, g1: T, g2: T| {
            let s1 = (g0 - g1) * i1;
            let curvature = w * (s1 - (g1 - g2) * i2) * ih;
            (g0 + d * s1 + curvature, s1, curvature)
        };
        let (r, r_slope, r_curvature) = quadratic(p0.residual, p1.residual, p2.residual);
        let (cos, cos_slope, cos_curvature) = quadratic(p0.cos, p1.cos, p2.cos);
        let (force, force_slope, force_curvature) = quadratic(p0.force, p1.force, p2.force);
        let converged = margin * (r.abs() + r_curvature.abs()) <= tol * r_slope.abs()
            && cos_curvature.abs() <= tol * cos_slope.abs()
            && force_curvature.abs() <= tol * force_slope.abs()
            && cos < T::one()
            && cos > T::zero();
        converged.then_some((x, cos, force))
    }
}

impl<T: Float> Residual<'_, T> {
    /// The stretch squared, ((l/l_f,i)^(1−n))², exact for n = ½.
    #[inline]
    fn stretch_squared(&self, l: T) -> T {
        if self.exponent == lit(0.5) {
            return l * self.inv_fascicle_initial;
        }
        let s = self.stretch(l);
        s * s
    }

    /// (l/l_f,i)^(1−n): exact shortcuts for n = 0, 1 and 1/2; else, within
    /// |t| ≤ 2⁻¹² of the step's first evaluation l₀ (t = l/l₀ − 1, where all but
    /// a bracket search's far probes lie), l₀'s value times the binomial series of
    /// (1 + t)^(1−n) to t⁴ (remainder below 10⁻¹⁹ for n ∈ [−1, 1]); else
    /// exp((1−n) ln(l/l_f,i)) (as accurate here as powf, and faster).
    #[inline]
    fn stretch(&self, l: T) -> T {
        let ratio = l * self.inv_fascicle_initial;
        if self.exponent == T::one() {
            return ratio;
        }
        if self.exponent == T::zero() {
            return T::one();
        }
        if self.exponent == lit(0.5) {
            return ratio.sqrt();
        }
        let (l0, inv_l0, s0) = self.anchor.get();
        let t = (l - l0) * inv_l0;
        if t.abs() <= lit(1.0 / 4096.0) {
            let [c1, c2, c3, c4] = self.binomial;
            return s0 * (T::one() + t * (c1 + t * (c2 + t * (c3 + t * c4))));
        }
        let s = (self.exponent * ratio.ln()).exp();
        if l0.is_nan() {
            self.anchor.set((l, T::one() / l, s));
        }
        s
    }
}

fn non_finite_force(sample: usize, at: f64) -> Error {
    Error::InfeasibleGeometry {
        sample,
        reason: "the fascicle force model returned a non-finite value at fascicle length",
        value: at,
    }
}

/// Solves Eq. 4-12 with compliance C and shape factor n for one sample.
pub(super) fn solve_eq_4_12<T: Float>(
    problem: &StepProblem<'_, T>,
    compliance: T,
    shape_factor: T,
) -> Result<StepSolution<T>> {
    let initial = problem.initial;
    let settings = problem.settings;
    let sample = problem.sample;
    // The initial aponeurosis carries the initial load F̂_i: unload it, and the
    // constraint's constant becomes sin β_i K_i (both exact for F̂_i = 0).
    let initial_stretch =
        T::one() + compliance * initial.normalized_fascicle_force() * initial.cos_pennation();
    let unloaded_aponeurosis = initial.aponeurosis_length() / initial_stretch;
    let span = super::models::span(problem, unloaded_aponeurosis)?;
    let residual = Residual {
        recent: core::cell::Cell::new(
            [Evaluation { length: T::nan(), residual: T::nan(), cos: T::nan(), force: T::nan() }; 3],
        ),
        span,
        aponeurosis: unloaded_aponeurosis,
        inv_fascicle_initial: T::one() / initial.fascicle_length(),
        sin_initial: initial.sin_pennation() * initial_stretch,
        half_inv_sin_initial: lit::<T>(0.5) / (initial.sin_pennation() * initial_stretch),
        compliance,
        exponent: T::one() - shape_factor,
        binomial: {
            let g = T::one() - shape_factor;
            let c2 = g * (g - T::one()) / lit(2.0);
            let c3 = c2 * (g - lit(2.0)) / lit(3.0);
            [g, c2, c3, c3 * (g - lit(3.0)) / lit(4.0)]
        },
        anchor: core::cell::Cell::new((T::nan(), T::nan(), T::nan())),
        force: problem.fascicle_force,
    };
    let r = |l: T| residual.eval(l).0;

    // --- Bracket: expand from the warm start until R changes sign. ---
    let x0 = if problem.warm_start > T::zero() && problem.warm_start.is_finite() {
        problem.warm_start
    } else {
        initial.fascicle_length()
    };
    let mut evaluations = 1;
    let r0 = r(x0);
    if r0.is_nan() {
        return Err(non_finite_force(sample, report(x0)));
    }
    if r0 == T::zero() {
        return Ok(finish(&residual, x0, evaluations, T::zero()));
    }
    let mut step = if problem.search_step > T::zero() && problem.search_step.is_finite() {
        problem.search_step
    } else {
        x0 * lit(1e-3)
    };
    let (mut lo, mut hi, mut r_lo, mut r_hi) = (x0, x0, r0, r0);
    let mut bracketed = false;
    for _ in 0..settings.max_bracket_steps() {
        evaluations += 1;
        if r0 < T::zero() {
            lo = hi;
            r_lo = r_hi;
            hi = lo + step;
            r_hi = r(hi);
            if r_hi.is_nan() {
                return Err(non_finite_force(sample, report(hi)));
            }
            if r_hi >= T::zero() {
                bracketed = true;
                break;
            }
        } else {
            hi = lo;
            r_hi = r_lo;
            // Never step to or below zero: halve towards it instead.
            lo = if hi - step > T::zero() { hi - step } else { hi * lit(0.5) };
            r_lo = r(lo);
            if r_lo.is_nan() {
                return Err(non_finite_force(sample, report(lo)));
            }
            if r_lo <= T::zero() {
                bracketed = true;
                break;
            }
        }
        // The next step at least doubles; where the last two residuals point at
        // a root further on (the secant through them), it reaches a quarter
        // beyond that, growing at most 1024-fold: a sudden change in the data
        // is then bracketed in a few steps rather than a doubling per octave.
        // (Compared multiplied through, so that the division, on the path to the
        // next probe, is only paid where the secant's step is taken.)
        let (newest, older) = if r0 < T::zero() { (r_hi, r_lo) } else { (r_lo, r_hi) };
        let (gap, reach) = (older.abs() - newest.abs(), newest.abs() * (hi - lo) * lit(1.25));
        let doubled = step + step;
        step = if gap > T::zero() && reach > doubled * gap {
            (reach / gap).min(step * lit(1024.0))
        } else {
            doubled
        };
        if !(x0 + step).is_finite() {
            // Searched to the end of the float's range: no bracket.
            break;
        }
    }
    if !bracketed {
        return Err(Error::InfeasibleGeometry {
            sample,
            reason: "no fascicle length satisfies the geometry constraint (Eq. 4-12) in the searched range; last tried",
            value: report(if r0 < T::zero() { hi } else { lo }),
        });
    }
    if r_lo == T::zero() {
        return Ok(finish(&residual, lo, evaluations, T::zero()));
    }
    if r_hi == T::zero() {
        return Ok(finish(&residual, hi, evaluations, T::zero()));
    }

    // --- Brent's method on [lo, hi] (Brent 1973, ch. 4). ---
    let x_tol = settings.tolerance() * initial.fascicle_length();
    let two: T = lit(2.0);
    let half: T = lit(0.5);
    let three: T = lit(3.0);
    let (mut a, mut b, mut fa, mut fb) = (lo, hi, r_lo, r_hi);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..settings.max_iterations() {
        if (fb > T::zero()) == (fc > T::zero()) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = two * T::epsilon() * b.abs() + half * x_tol;
        let m = half * (c - b);
        if m.abs() <= tol || fb == T::zero() {
            let res = fb.abs();
            if res <= settings.residual_tolerance() {
                return Ok(finish(&residual, b, evaluations, res));
            }
            // Converged in l_f onto a point where R jumps: a discontinuous force model.
            return Err(no_convergence(sample, evaluations, res, b.min(c), b.max(c)));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Brent's p and q (with s = fb/fa, qa = fa/fc, rb = fb/fc) multiplied
            // through by fa (secant) or fa fc² (inverse quadratic): the one division
            // left is d = p/q. The factor's sign drops out where p is made positive
            // below, and its size from every comparison (all homogeneous in p, q).
            let (mut p, mut q);
            if a == c {
                p = two * m * fb;
                q = fa - fb;
            } else {
                p = fb * (two * m * fa * (fa - fb) - (b - a) * (fb - fc) * fc);
                q = (fa - fc) * (fb - fc) * (fb - fa);
            }
            if fa < T::zero() {
                // K = 1/(fa fc²) or 1/fa is negative: restore Brent's signs.
                p = -p;
                q = -q;
            }
            if p > T::zero() {
                q = -q;
            } else {
                p = -p;
            }
            if two * p < (three * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
                // The interpolation puts the root within |d| of b (to first order;
                // its error is far smaller, the convergence being superlinear):
                // when that is well inside the tolerance (a margin of 16 keeps the
                // rule safe where rounding noise in R slows convergence, as in f32),
                // b has converged, and the evaluations Brent would spend closing
                // the bracket are saved.
                if fb.abs() <= settings.residual_tolerance() {
                    if d.abs() <= tol * lit(0.0625) {
                        return Ok(finish(&residual, b, evaluations, fb.abs()));
                    }
                    if let Some((l, cos, force)) = residual.beyond(b, d, tol) {
                        return Ok(solution(l, cos, force, evaluations, fb.abs()));
                    }
                }
            } else {
                d = m;
                e = d;
            }
        } else {
            d = m;
            e = d;
        }
        a = b;
        fa = fb;
        b = if d.abs() > tol {
            b + d
        } else if m > T::zero() {
            b + tol
        } else {
            b - tol
        };
        fb = r(b);
        evaluations += 1;
        if fb.is_nan() {
            return Err(non_finite_force(sample, report(b)));
        }
    }
    Err(no_convergence(sample, evaluations, fb.abs(), b.min(c), b.max(c)))
}

fn no_convergence<T: Float>(sample: usize, iterations: usize, residual: T, lower: T, upper: T) -> Error {
    Error::SolverNoConvergence {
        sample,
        iterations,
        residual: report(residual),
        lower: report(lower),
        upper: report(upper),
    }
}

fn finish<T: Float>(residual: &Residual<'_, T>, l: T, iterations: usize, res: T) -> StepSolution<T> {
    let (cos, force) = match residual.recent.get().iter().find(|e| e.length == l) {
        Some(e) if e.cos < T::one() => (e.cos, e.force),
        _ => {
            residual.eval(l);
            let e = residual.recent.get()[0];
            (e.cos, e.force)
        }
    };
    solution(l, cos, force, iterations, res)
}

fn solution<T: Float>(l: T, cos: T, force: T, iterations: usize, res: T) -> StepSolution<T> {
    StepSolution {
        fascicle_length: l,
        pennation: cos.acos(),
        iterations,
        residual: res,
        normalized_fascicle_force: Some(force),
    }
}
