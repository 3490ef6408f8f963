//! The per-sample solve of Eq. 4-12, as a residual for the crate's root finder
//! ([`roots::find_root`](crate::roots::find_root): a bracket search from the
//! previous sample's solution, then Brent's method, which cannot diverge). It
//! also stops one interpolation step early, returning that step's point
//! unevaluated, where the quadratics through the last three evaluations of R,
//! cos β and F̂ show the root within a sixteenth of the tolerance of it and
//! cos β and F̂ there as accurate as the tolerance on length allows
//! (`Residual::beyond`, the root finder's `accept` hook): the evaluation
//! Brent's method would spend confirming it is saved. The reported residual is
//! then |R| at the last evaluated point, an upper bound on it at the returned one.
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
use crate::roots::{RootFailure, Termination, find_root};
use num_traits::Float;

/// The belly-minus-aponeurosis span l_b − l_apo, which must be positive
/// (`aponeurosis` is the unloaded aponeurosis length).
pub(super) fn span<T: Float>(problem: &StepProblem<'_, T>, aponeurosis: T) -> Result<T> {
    let d = problem.belly_length - aponeurosis;
    if d > T::zero() && problem.belly_length.is_finite() {
        Ok(d)
    } else {
        Err(Error::InfeasibleGeometry {
            sample: problem.sample,
            reason: "belly length is not longer than the initial aponeurosis length (pennation would reach π/2)",
            value: report(problem.belly_length),
        })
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
    let sample = problem.sample;
    // The initial aponeurosis carries the initial load F̂_i: unload it, and the
    // constraint's constant becomes sin β_i K_i (both exact for F̂_i = 0).
    let initial_stretch =
        T::one() + compliance * initial.normalized_fascicle_force() * initial.cos_pennation();
    let unloaded_aponeurosis = initial.aponeurosis_length() / initial_stretch;
    let span = span(problem, unloaded_aponeurosis)?;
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
    let x0 = if problem.warm_start > T::zero() && problem.warm_start.is_finite() {
        problem.warm_start
    } else {
        initial.fascicle_length()
    };
    // The step `accept` takes unevaluated, with its cos β and F̂ from the quadratics.
    let unevaluated = core::cell::Cell::new(None);
    let root = find_root(
        |l: T| residual.eval(l).0,
        &crate::roots::Search {
            step: problem.search_step,
            floor: T::zero(),
            scale: initial.fascicle_length(),
            ..crate::roots::Search::new(x0)
        },
        problem.settings,
        |b, d, tol| {
            let beyond = residual.beyond(b, d, tol);
            unevaluated.set(beyond);
            beyond.is_some()
        },
    );
    match root {
        Ok(root) => Ok(match (root.termination, unevaluated.get()) {
            (Termination::UnevaluatedStep, Some((l, cos, force))) => {
                solution(l, cos, force, root.evaluations, root.residual)
            }
            _ => finish(&residual, root.x, root.evaluations, root.residual),
        }),
        Err(RootFailure::NotFinite { at }) => Err(non_finite_force(sample, report(at))),
        Err(RootFailure::NoBracket { last_tried, .. }) => Err(Error::InfeasibleGeometry {
            sample,
            reason: "no fascicle length satisfies the geometry constraint (Eq. 4-12) in the searched range; last tried",
            value: report(last_tried),
        }),
        Err(RootFailure::NoConvergence { evaluations, residual, lower, upper }) => {
            Err(Error::SolverNoConvergence {
                sample,
                iterations: evaluations,
                residual: report(residual),
                lower: report(lower),
                upper: report(upper),
            })
        }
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
