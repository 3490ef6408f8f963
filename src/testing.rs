//! Conformance checks for the extension traits: what every [`ForceLength`], [`ForceVelocity`],
//! [`InvertibleForceVelocity`], [`ActivationDynamics`], [`Tendon`], [`TendonCurve`],
//! [`Geometry`] and [`FascicleForce`] must do for the rest of the crate to rely on it.
//!
//! The crate runs them over every implementation it has, in f64 and f32
//! (`tests/conformance.rs`); run them over your own in your tests. Each check samples its
//! domain densely, stops at the first failure and names the property, the point and the
//! values:
//!
//! - **finite** (and, where the trait documents it, non-negative) on the documented domain;
//! - **the documented fixed points** (a force-velocity curve is 1 at rest, a tendon carries
//!   nothing at its slack length, a geometry returns its initial state at the initial belly
//!   length, activation settles where its rate is zero);
//! - **consistency between methods**: a stiffness is the slope of its force, an inverse
//!   inverts, a one-step integration agrees with the rate, an expansion agrees with the curve;
//! - **boxed equals direct**: the same value through `&dyn Trait` inside a `Box`, for every
//!   method (a forwarding impl that forgot a defaulted method would lose an override);
//!
//! and [`check_floats_agree`] compares an f32 build of a component with its f64 build.
//!
//! # Example
//! ```
//! use musculotendon::testing::{check_force_velocity, ForceVelocityChecks};
//! use musculotendon::force_velocity::HillForceVelocity;
//! let fv = HillForceVelocity::<f64>::one_element();
//! check_force_velocity(&fv, &ForceVelocityChecks::default())?;
//! # Ok::<(), musculotendon::testing::Nonconformance>(())
//! ```

use crate::activation::{Activation, ActivationDynamics, Excitation};
use crate::force_length::ForceLength;
use crate::force_velocity::{ForceVelocity, InvertibleForceVelocity};
use crate::geometry::{Geometry, InitialState, SolverSettings, StepProblem};
use crate::muscle::FascicleForce;
use crate::num::lit;
use crate::tendon::{Tendon, TendonCurve};
use num_traits::Float;

/// A property a component does not have: which, where, and what was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{property}: at {at}, {found}")]
pub struct Nonconformance {
    /// The property, as the module doc lists it ("finite on the domain", …).
    pub property: &'static str,
    /// The point, e.g. "l̂ = 0.35".
    pub at: String,
    /// What was found there, e.g. "force = NaN".
    pub found: String,
}

type Checked = core::result::Result<(), Nonconformance>;

fn fail(property: &'static str, at: String, found: String) -> Checked {
    Err(Nonconformance { property, at, found })
}

fn f<T: Float>(x: T) -> f64 {
    x.to_f64().unwrap_or(f64::NAN)
}

/// `count` + 1 points from `lo` to `hi`.
fn grid<T: Float>((lo, hi): (T, T), count: usize) -> impl Iterator<Item = T> {
    let n = lit::<T>(count as f64);
    (0..=count).map(move |i| lo + (hi - lo) * lit::<T>(i as f64) / n)
}

/// Whether two values agree to `tolerance`, relative to the larger and at least absolute.
fn close<T: Float>(a: T, b: T, tolerance: T) -> bool {
    a == b || (a - b).abs() <= tolerance * a.abs().max(b.abs()).max(T::one())
}

/// `x ≤ bound`, false where `x` is NaN.
fn at_most<T: Float>(x: T, bound: T) -> bool {
    x <= bound
}

/// Whether two results of the same call are the same value (NaN equals NaN).
fn same<T: Float>(a: T, b: T) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

/// What [`check_force_length`] samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceLengthChecks<T> {
    /// Normalised lengths l̂ on which the curve must be finite and non-negative (to rounding,
    /// −4 ε): [0, 10] by default, the crate's documented domain for every curve.
    pub domain: (T, T),
    /// Whether the curve must be non-negative on the domain (true by default; OpenSim's De
    /// Groote passive curve dips slightly below zero under its knee).
    pub non_negative: bool,
    /// Points the curve must pass through, e.g. (1, 1) for an active curve.
    pub fixed_points: Vec<(T, T)>,
    /// Tolerance of the fixed points, relative (10⁻¹² by default; 10⁻⁵ suits f32).
    pub tolerance: T,
    /// Sampled intervals over the domain (4000 by default).
    pub samples: usize,
}

impl<T: Float> Default for ForceLengthChecks<T> {
    fn default() -> Self {
        Self {
            domain: (T::zero(), lit(10.0)),
            non_negative: true,
            fixed_points: Vec::new(),
            tolerance: lit(1e-12),
            samples: 4000,
        }
    }
}

impl<T: Float> ForceLengthChecks<T> {
    /// The default checks with a tolerance for the float type (10⁻¹² in f64, 10⁻⁵ in f32).
    pub fn for_float() -> Self {
        Self { tolerance: float_tolerance(), ..Self::default() }
    }
}

/// Whether `T` is a single-precision float (its epsilon above 10⁻¹⁰), whose checks need
/// looser tolerances and longer difference steps.
fn single_precision<T: Float>() -> bool {
    T::epsilon() > lit(1e-10)
}

/// 10⁻¹² in f64, 10⁻⁵ in f32.
fn float_tolerance<T: Float>() -> T {
    if single_precision::<T>() { lit(1e-5) } else { lit(1e-12) }
}

/// A [`ForceLength`] curve: finite and non-negative on the domain, through its fixed points,
/// the same boxed, and its [`local_expansion`](ForceLength::local_expansion) (where it offers
/// one) agreeing with the curve to rounding at every point the expansion accepts.
///
/// # Errors
/// The first [`Nonconformance`] found.
pub fn check_force_length<T: Float, C: ForceLength<T>>(curve: &C, checks: &ForceLengthChecks<T>) -> Checked {
    let boxed: Box<dyn ForceLength<T> + '_> = Box::new(curve);
    for l in grid(checks.domain, checks.samples) {
        let value = curve.force(l);
        if !(value.is_finite() && (value >= -T::epsilon() * lit(4.0) || !checks.non_negative)) {
            return fail(
                "finite and non-negative on the domain",
                format!("l̂ = {}", f(l)),
                format!("force = {}", f(value)),
            );
        }
        if !same(boxed.force(l), value) {
            return fail(
                "boxed equals direct (force)",
                format!("l̂ = {}", f(l)),
                format!("{} boxed, {} direct", f(boxed.force(l)), f(value)),
            );
        }
        let expansion = curve.local_expansion(l);
        if boxed.local_expansion(l) != expansion {
            return fail(
                "boxed equals direct (local_expansion)",
                format!("l̂ = {}", f(l)),
                "the expansions differ".into(),
            );
        }
        if let Some(e) = expansion {
            let step = l.abs().max(T::one()) * lit(1e-7);
            for near in [l - step, l + step, l + step * lit(0.01)] {
                if let Some(v) = e.value_at(near) {
                    let direct = curve.force(near);
                    if !close(v, direct, T::epsilon() * lit(16.0)) {
                        return fail(
                            "the local expansion agrees with the curve",
                            format!("l̂ = {} (expanded about {})", f(near), f(l)),
                            format!("expansion {}, curve {}", f(v), f(direct)),
                        );
                    }
                }
            }
        }
    }
    for &(x, y) in &checks.fixed_points {
        let value = curve.force(x);
        if !close(value, y, checks.tolerance) {
            return fail(
                "through its fixed points",
                format!("l̂ = {}", f(x)),
                format!("force = {}, expected {}", f(value), f(y)),
            );
        }
    }
    Ok(())
}

/// What [`check_force_velocity`] samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceVelocityChecks<T> {
    /// Normalised velocities v̂ (l_0/s) on which the curve must be finite, non-negative and
    /// non-decreasing: [−10, 10] by default.
    pub domain: (T, T),
    /// Tolerance of F̂_v(0) = 1 and of the inverse, relative (10⁻¹² by default).
    pub tolerance: T,
    /// Sampled intervals over the domain (4000 by default).
    pub samples: usize,
}

impl<T: Float> Default for ForceVelocityChecks<T> {
    fn default() -> Self {
        Self { domain: (lit(-10.0), lit(10.0)), tolerance: lit(1e-12), samples: 4000 }
    }
}

impl<T: Float> ForceVelocityChecks<T> {
    /// The default checks with a tolerance for the float type.
    pub fn for_float() -> Self {
        Self { tolerance: float_tolerance(), ..Self::default() }
    }
}

/// A [`ForceVelocity`] curve: 1 at rest, finite, non-negative and non-decreasing on the
/// domain (faster lengthening never gives less force), and the same boxed.
///
/// # Errors
/// The first [`Nonconformance`] found.
pub fn check_force_velocity<T: Float, C: ForceVelocity<T>>(
    curve: &C,
    checks: &ForceVelocityChecks<T>,
) -> Checked {
    let boxed: Box<dyn ForceVelocity<T> + '_> = Box::new(curve);
    let at_rest = curve.force(T::zero());
    if !close(at_rest, T::one(), checks.tolerance) {
        return fail("1 at rest", "v̂ = 0".into(), format!("force = {}", f(at_rest)));
    }
    let mut previous: Option<(T, T)> = None;
    for v in grid(checks.domain, checks.samples) {
        let value = curve.force(v);
        // (Non-negative to rounding: a curve that is 0 at −v_max may round to −ε there.)
        if !(value.is_finite() && value >= -T::epsilon() * lit(4.0)) {
            return fail(
                "finite and non-negative on the domain",
                format!("v̂ = {}", f(v)),
                format!("force = {}", f(value)),
            );
        }
        if !same(boxed.force(v), value) {
            return fail(
                "boxed equals direct (force)",
                format!("v̂ = {}", f(v)),
                format!("{} boxed, {} direct", f(boxed.force(v)), f(value)),
            );
        }
        if let Some((pv, pf)) = previous
            && value < pf - T::epsilon() * lit(4.0) * pf.abs().max(T::one())
        {
            return fail(
                "non-decreasing in velocity",
                format!("v̂ = {} after {}", f(v), f(pv)),
                format!("force {} after {}", f(value), f(pf)),
            );
        }
        previous = Some((v, value));
    }
    Ok(())
}

/// An [`InvertibleForceVelocity`] curve: everything [`check_force_velocity`] checks, and
/// [`velocity_at`](InvertibleForceVelocity::velocity_at) undoing the curve wherever it rises
/// (on flat parts no single velocity gives the force), boxed as direct.
///
/// # Errors
/// The first [`Nonconformance`] found.
pub fn check_invertible_force_velocity<T: Float, C: InvertibleForceVelocity<T>>(
    curve: &C,
    checks: &ForceVelocityChecks<T>,
) -> Checked {
    check_force_velocity(curve, checks)?;
    let boxed: Box<dyn InvertibleForceVelocity<T> + '_> = Box::new(curve);
    let h = (checks.domain.1 - checks.domain.0) / lit::<T>(checks.samples as f64);
    for v in grid(checks.domain, checks.samples) {
        let force = curve.force(v);
        let back = curve.velocity_at(force);
        if !same(boxed.velocity_at(force), back) {
            return fail(
                "boxed equals direct (velocity_at)",
                format!("F̂ = {}", f(force)),
                "the velocities differ".into(),
            );
        }
        // Where the curve rises on both sides by at least 10⁻³ per unit velocity (not at the
        // end of a flat part, where the force is every velocity's), the inverse must land on v
        // to the tolerance amplified by the slope's reciprocal.
        let left = (force - curve.force(v - h)) / h;
        let right = (curve.force(v + h) - force) / h;
        let slope = left.min(right);
        if slope > lit(1e-3) {
            let allowed =
                checks.tolerance.max(T::epsilon() * lit(64.0)) / slope.min(T::one()) * v.abs().max(T::one());
            if !at_most((back - v).abs(), allowed) {
                return fail(
                    "the inverse undoes the curve",
                    format!("v̂ = {}", f(v)),
                    format!("velocity_at(force(v̂)) = {}", f(back)),
                );
            }
        }
    }
    Ok(())
}

/// What [`check_activation_dynamics`] samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ActivationChecks<T> {
    /// Excitations u to try, in [0, 1] ([0, 1] by default; a model with a minimum activation
    /// settles at it below, and its rate there need not be zero).
    pub excitation: (T, T),
    /// Activations a to try ([0, 1] by default).
    pub activation: (T, T),
    /// Tolerance of the consistency of `step` with `derivative`, relative (10⁻⁴ by default:
    /// a forward difference over 10⁻⁷ s is compared with the rate).
    pub tolerance: T,
    /// Sampled intervals of each range (40 by default).
    pub samples: usize,
}

impl<T: Float> Default for ActivationChecks<T> {
    fn default() -> Self {
        Self {
            excitation: (T::zero(), T::one()),
            activation: (T::zero(), T::one()),
            tolerance: lit(1e-4),
            samples: 40,
        }
    }
}

impl<T: Float> ActivationChecks<T> {
    /// The default checks with a tolerance for the float type (10⁻⁴ in f64, 10⁻² in f32,
    /// whose forward difference over a short step keeps few digits).
    pub fn for_float() -> Self {
        let tolerance = if single_precision::<T>() { lit(1e-2) } else { lit(1e-4) };
        Self { tolerance, ..Self::default() }
    }
}

/// [`ActivationDynamics`]: a finite rate; a step that stays in [0, 1] for any step length
/// from 0.1 ms to 1 s; a short step agreeing with the rate; a long step settling where the rate
/// is zero; the same boxed, for both methods.
///
/// # Errors
/// The first [`Nonconformance`] found.
pub fn check_activation_dynamics<T: Float, A: ActivationDynamics<T>>(
    dynamics: &A,
    checks: &ActivationChecks<T>,
) -> Checked {
    let boxed: Box<dyn ActivationDynamics<T> + '_> = Box::new(dynamics);
    let short = if single_precision::<T>() { lit::<T>(1e-4) } else { lit::<T>(1e-7) };
    for u in grid(checks.excitation, checks.samples) {
        for a in grid(checks.activation, checks.samples) {
            let at = || format!("a = {}, u = {}", f(a), f(u));
            let rate = dynamics.derivative(Activation(a), Excitation(u));
            if !rate.is_finite() {
                return fail("a finite rate", at(), format!("da/dt = {}", f(rate)));
            }
            if !same(boxed.derivative(Activation(a), Excitation(u)), rate) {
                return fail("boxed equals direct (derivative)", at(), "the rates differ".into());
            }
            for dt in [lit::<T>(1e-4), lit(1e-3), lit(1e-2), lit(0.1), T::one()] {
                let Activation(next) = dynamics.step(Activation(a), Excitation(u), dt);
                if !(next >= T::zero() && next <= T::one()) {
                    return fail(
                        "a step stays in [0, 1]",
                        format!("{}, Δt = {} s", at(), f(dt)),
                        format!("a = {}", f(next)),
                    );
                }
                if !same(boxed.step(Activation(a), Excitation(u), dt).0, next) {
                    return fail(
                        "boxed equals direct (step)",
                        format!("{}, Δt = {} s", at(), f(dt)),
                        "the steps differ".into(),
                    );
                }
            }
            let Activation(next) = dynamics.step(Activation(a), Excitation(u), short);
            let difference = (next - a) / short;
            // The difference is the rate to first order in Δt; compare on the scale of the
            // fastest rate the model has at this excitation.
            let scale = dynamics
                .derivative(Activation(T::zero()), Excitation(u))
                .abs()
                .max(dynamics.derivative(Activation(T::one()), Excitation(u)).abs())
                .max(T::one());
            if (difference - rate).abs() > checks.tolerance * scale {
                return fail(
                    "a short step agrees with the rate",
                    at(),
                    format!("(a(Δt) − a)/Δt = {}, da/dt = {}", f(difference), f(rate)),
                );
            }
        }
        let Activation(settled) = dynamics.step(Activation(lit(0.5)), Excitation(u), lit(10.0));
        let rate = dynamics.derivative(Activation(settled), Excitation(u));
        let scale = dynamics.derivative(Activation(T::zero()), Excitation(T::one())).abs().max(T::one());
        if rate.abs() > lit::<T>(1e-6).max(T::epsilon() * lit(64.0)) * scale {
            return fail(
                "settles where the rate is zero",
                format!("u = {}, after 10 s", f(u)),
                format!("a = {}, da/dt = {}", f(settled), f(rate)),
            );
        }
    }
    Ok(())
}

/// What [`check_tendon`] and [`check_tendon_curve`] sample.
#[derive(Debug, Clone, PartialEq)]
pub struct TendonChecks<T> {
    /// Strains (l − l_s)/l_s on which force and stiffness must be finite and the force
    /// non-decreasing: [−5 %, 10 %] by default.
    pub strain: (T, T),
    /// Tolerance of the inverse and of the slack fixed point, relative (10⁻⁹ by default).
    pub tolerance: T,
    /// Tolerance of the stiffness against the force's central difference, relative (10⁻⁵).
    pub stiffness_tolerance: T,
    /// Sampled intervals (2000 by default).
    pub samples: usize,
}

impl<T: Float> Default for TendonChecks<T> {
    fn default() -> Self {
        Self {
            strain: (lit(-0.05), lit(0.1)),
            tolerance: lit(1e-9),
            stiffness_tolerance: lit(1e-5),
            samples: 2000,
        }
    }
}

impl<T: Float> TendonChecks<T> {
    /// The default checks with tolerances for the float type (f32: 10⁻⁴ and 10⁻²).
    pub fn for_float() -> Self {
        if single_precision::<T>() {
            Self { tolerance: lit(1e-4), stiffness_tolerance: lit(1e-2), ..Self::default() }
        } else {
            Self::default()
        }
    }
}

/// The shared tendon checks over normalised functions of l̃ = l/l_s (force over `scale`).
fn check_tendon_functions<T: Float>(
    force: impl Fn(T) -> T,
    stiffness: impl Fn(T) -> T,
    inverse: impl Fn(T) -> T,
    checks: &TendonChecks<T>,
) -> Checked {
    let at_slack = force(T::one());
    if at_slack.abs() > checks.tolerance {
        return fail(
            "no force at the slack length",
            "l = l_s".into(),
            format!("F / F_scale = {}", f(at_slack)),
        );
    }
    let mut previous: Option<(T, T)> = None;
    for strain in grid(checks.strain, checks.samples) {
        let x = T::one() + strain;
        let at = || format!("strain {}", f(strain));
        let (value, slope) = (force(x), stiffness(x));
        if !(value.is_finite() && slope.is_finite()) {
            return fail(
                "finite force and stiffness",
                at(),
                format!("force {}, stiffness {}", f(value), f(slope)),
            );
        }
        if let Some((_, pf)) = previous
            && value < pf - T::epsilon() * lit(4.0) * pf.abs().max(T::one())
        {
            return fail("non-decreasing with length", at(), format!("force {} after {}", f(value), f(pf)));
        }
        previous = Some((strain, value));
        // The stiffness is the force's slope (a central difference), where the slope has no
        // kink (the one-sided differences agree to 1 %; the crate's curves have kinks at the
        // slack length and the end of the toe, where either side's slope is the stiffness).
        let step = if single_precision::<T>() { lit::<T>(1e-3) } else { lit::<T>(1e-6) };
        let (left, right) = ((value - force(x - step)) / step, (force(x + step) - value) / step);
        let central = (left + right) * lit(0.5);
        let kinked = !close(left, right, lit(1e-2));
        if !kinked && !close(slope, central, checks.stiffness_tolerance) {
            return fail(
                "the stiffness is the force's slope",
                at(),
                format!("stiffness {}, slope of the force {}", f(slope), f(central)),
            );
        }
        // The inverse undoes the force wherever the curve rises.
        if value > lit(1e-6) && slope > lit(1e-3) {
            let back = inverse(value);
            let allowed = checks.tolerance.max(T::epsilon() * lit(64.0)) / slope.min(T::one()) * x;
            if !at_most((back - x).abs(), allowed) {
                return fail(
                    "the inverse undoes the force",
                    at(),
                    format!("length at force(l) = {} l_s", f(back)),
                );
            }
        }
    }
    Ok(())
}

/// A [`Tendon`] in SI: no force at its slack length, finite and non-decreasing force and a
/// stiffness that is its slope over the strain range, an inverse that undoes it, and the same
/// boxed for every method.
///
/// # Errors
/// The first [`Nonconformance`] found.
pub fn check_tendon<T: Float, D: Tendon<T>>(tendon: &D, checks: &TendonChecks<T>) -> Checked {
    let boxed: Box<dyn Tendon<T> + '_> = Box::new(tendon);
    let slack = tendon.slack_length();
    if !(slack.is_finite() && slack > T::zero()) || boxed.slack_length() != slack {
        return fail(
            "a positive slack length, boxed as direct",
            "slack_length()".into(),
            format!("{}", f(slack)),
        );
    }
    // Forces on the scale of the force at the top of the strain range.
    let scale = tendon.force(slack * (T::one() + checks.strain.1)).abs().max(T::epsilon());
    for strain in grid(checks.strain, 200) {
        let l = slack * (T::one() + strain);
        let at = format!("l = {} m", f(l));
        for (name, a, b) in [
            ("force", tendon.force(l), boxed.force(l)),
            ("stiffness", tendon.stiffness(l), boxed.stiffness(l)),
            (
                "length_at_force",
                tendon.length_at_force(tendon.force(l)),
                boxed.length_at_force(tendon.force(l)),
            ),
        ] {
            if !same(a, b) {
                return fail("boxed equals direct", at, format!("{name}: {} boxed, {} direct", f(b), f(a)));
            }
        }
    }
    check_tendon_functions(
        |x| tendon.force(slack * x) / scale,
        |x| tendon.stiffness(slack * x) * slack / scale,
        |y| tendon.length_at_force(y * scale) / slack,
        checks,
    )
}

/// A normalised [`TendonCurve`]: as [`check_tendon`] on l̃ and F̃, and the combined
/// `normalized_force_and_stiffness` equal to the two separate methods, boxed as direct.
///
/// # Errors
/// The first [`Nonconformance`] found.
pub fn check_tendon_curve<T: Float, C: TendonCurve<T>>(curve: &C, checks: &TendonChecks<T>) -> Checked {
    let boxed: Box<dyn TendonCurve<T> + '_> = Box::new(curve);
    for strain in grid(checks.strain, 200) {
        let x = T::one() + strain;
        let (value, slope) = curve.normalized_force_and_stiffness(x);
        let at = || format!("l̃ = {}", f(x));
        if !(close(value, curve.normalized_force(x), T::epsilon() * lit(4.0))
            && close(slope, curve.normalized_stiffness(x), T::epsilon() * lit(4.0)))
        {
            return fail(
                "force and stiffness together equal each alone",
                at(),
                format!("({}, {})", f(value), f(slope)),
            );
        }
        if boxed.normalized_force_and_stiffness(x) != (value, slope)
            || !same(boxed.normalized_length_at_force(value), curve.normalized_length_at_force(value))
        {
            return fail("boxed equals direct", at(), "a method differs".into());
        }
    }
    check_tendon_functions(
        |x| curve.normalized_force(x),
        |x| curve.normalized_stiffness(x),
        |y| curve.normalized_length_at_force(y),
        checks,
    )
}

/// What [`check_geometry`] solves.
#[derive(Debug, Clone, PartialEq)]
pub struct GeometryChecks<T> {
    /// The initial state: fascicle length (m), pennation (rad), belly length (m); an MG-like
    /// 55 mm, 18°, 250 mm by default.
    pub initial: (T, T, T),
    /// The normalised fascicle force the solver is handed, constant (0.3 by default; the
    /// initial state is loaded by it).
    pub fascicle_force: T,
    /// Belly length changes to solve at, relative to the initial: ±3 % by default.
    pub belly_change: (T, T),
    /// Tolerance of the initial state's fixed point, relative (10⁻⁹ by default).
    pub tolerance: T,
    /// Sampled intervals of the belly change (60 by default).
    pub samples: usize,
}

impl<T: Float> Default for GeometryChecks<T> {
    fn default() -> Self {
        Self {
            initial: (lit(0.055), lit(18f64.to_radians()), lit(0.25)),
            fascicle_force: lit(0.3),
            belly_change: (lit(-0.03), lit(0.03)),
            tolerance: lit(1e-9),
            samples: 60,
        }
    }
}

impl<T: Float> GeometryChecks<T> {
    /// The default checks with a tolerance for the float type (10⁻⁴ in f32).
    pub fn for_float() -> Self {
        let tolerance = if single_precision::<T>() { lit(1e-4) } else { lit(1e-9) };
        Self { tolerance, ..Self::default() }
    }
}

/// A [`Geometry`]: the initial state back at the initial belly length (with the force that
/// loads it), a finite state with l_f > 0 and β in (0, π/2) over the belly lengths, fascicles
/// that shorten as the belly shortens, and the same boxed.
///
/// # Errors
/// The first [`Nonconformance`] found, or a model's error where it has none to give.
pub fn check_geometry<T: Float, G: Geometry<T>>(geometry: &G, checks: &GeometryChecks<T>) -> Checked {
    let (l_f, beta, belly) = checks.initial;
    let initial = InitialState::new(l_f, beta, belly)
        .and_then(|s| s.with_fascicle_force(checks.fascicle_force))
        .map_err(|e| Nonconformance {
            property: "a valid initial state (the checks' own)",
            at: "initial".into(),
            found: e.to_string(),
        })?;
    let settings = SolverSettings::default();
    let force_value = checks.fascicle_force;
    let force = move |_: T| force_value;
    let boxed: Box<dyn Geometry<T> + '_> = Box::new(geometry);
    let solve = |g: &dyn Geometry<T>, belly_length: T, k: usize| {
        g.solve(&StepProblem {
            sample: k,
            initial: &initial,
            belly_length,
            fascicle_force: &force,
            warm_start: l_f,
            search_step: T::zero(),
            settings: &settings,
        })
    };
    let at_start = solve(geometry, belly, 0).map_err(|e| Nonconformance {
        property: "the initial state at the initial belly length",
        at: "the initial belly length".into(),
        found: e.to_string(),
    })?;
    if !(close(at_start.fascicle_length, l_f, checks.tolerance)
        && close(at_start.pennation, beta, checks.tolerance))
    {
        return fail(
            "the initial state at the initial belly length",
            format!("l_b = {} m", f(belly)),
            format!(
                "l_f = {} m, β = {} rad (initial {} m, {} rad)",
                f(at_start.fascicle_length),
                f(at_start.pennation),
                f(l_f),
                f(beta)
            ),
        );
    }
    let mut previous: Option<T> = None;
    for (k, change) in grid(checks.belly_change, checks.samples).enumerate() {
        let belly_length = belly * (T::one() + change);
        let at = || format!("l_b = {} m", f(belly_length));
        let s = solve(geometry, belly_length, k).map_err(|e| Nonconformance {
            property: "a solution over the belly lengths",
            at: at(),
            found: e.to_string(),
        })?;
        let b = solve(boxed.as_ref(), belly_length, k).map_err(|e| Nonconformance {
            property: "boxed equals direct",
            at: at(),
            found: e.to_string(),
        })?;
        if !(same(b.fascicle_length, s.fascicle_length) && same(b.pennation, s.pennation)) {
            return fail("boxed equals direct", at(), "the solutions differ".into());
        }
        let half_pi = lit::<T>(core::f64::consts::FRAC_PI_2);
        if !(s.fascicle_length.is_finite()
            && s.fascicle_length > T::zero()
            && s.pennation > T::zero()
            && s.pennation < half_pi)
        {
            return fail(
                "a physical state (l_f > 0, 0 < β < π/2)",
                at(),
                format!("l_f = {} m, β = {} rad", f(s.fascicle_length), f(s.pennation)),
            );
        }
        if let Some(p) = previous
            && s.fascicle_length < p
        {
            return fail(
                "fascicles lengthen with the belly",
                at(),
                format!("l_f = {} m after {} m", f(s.fascicle_length), f(p)),
            );
        }
        previous = Some(s.fascicle_length);
    }
    Ok(())
}

/// What [`check_fascicle_force`] samples.
#[derive(Debug, Clone, PartialEq)]
pub struct FascicleForceChecks<T> {
    /// Normalised lengths l̂ ([0.4, 1.8] by default).
    pub length: (T, T),
    /// Normalised velocities v̂, l_0/s ([−5, 5] by default).
    pub velocity: (T, T),
    /// Sampled intervals of each range (30 by default; activations 0, ½ and 1).
    pub samples: usize,
}

impl<T: Float> Default for FascicleForceChecks<T> {
    fn default() -> Self {
        Self { length: (lit(0.4), lit(1.8)), velocity: (lit(-5.0), lit(5.0)), samples: 30 }
    }
}

/// A [`FascicleForce`]: valid parameters; a finite force that does not fall as activation
/// rises; where the model is [`SeparableActive`](crate::muscle::SeparableActive), its
/// methods agreeing with the plain force
/// ([`normalized_fascicle_force_with_active`](crate::muscle::SeparableActive::normalized_fascicle_force_with_active)
/// fed the expansion's value gives the force to rounding); the same boxed for every method.
///
/// # Errors
/// The first [`Nonconformance`] found.
pub fn check_fascicle_force<T: Float, M: FascicleForce<T>>(
    muscle: &M,
    checks: &FascicleForceChecks<T>,
) -> Checked {
    let boxed: Box<dyn FascicleForce<T> + '_> = Box::new(muscle);
    let p = muscle.parameters();
    if boxed.parameters() != p || !(p.max_isometric_force() > T::zero() && p.normalizing_length() > T::zero())
    {
        let found = format!("F_max {} N, l_0 {} m", f(p.max_isometric_force()), f(p.normalizing_length()));
        return fail("valid parameters, boxed as direct", "parameters()".into(), found);
    }
    let (split, boxed_split) = (muscle.separable_active(), boxed.separable_active());
    if split.is_some() != boxed_split.is_some() {
        return fail("boxed equals direct (separable_active)", "the model".into(), "one is None".into());
    }
    for l in grid(checks.length, checks.samples) {
        let expansion = split.and_then(|s| s.active_expansion(l));
        if boxed_split.and_then(|s| s.active_expansion(l)) != expansion {
            return fail(
                "boxed equals direct (active_expansion)",
                format!("l̂ = {}", f(l)),
                "the expansions differ".into(),
            );
        }
        for v in grid(checks.velocity, checks.samples) {
            let mut previous = T::neg_infinity();
            for a in [T::zero(), lit(0.5), T::one()] {
                let at = || format!("l̂ = {}, v̂ = {}, a = {}", f(l), f(v), f(a));
                let value = muscle.normalized_fascicle_force(l, v, a);
                if !value.is_finite() {
                    return fail("a finite force", at(), format!("F̂ = {}", f(value)));
                }
                if !same(boxed.normalized_fascicle_force(l, v, a), value) {
                    return fail(
                        "boxed equals direct (normalized_fascicle_force)",
                        at(),
                        "the forces differ".into(),
                    );
                }
                if value < previous - T::epsilon() * lit(4.0) * previous.abs().max(T::one()) {
                    return fail(
                        "no less force with more activation",
                        at(),
                        format!("F̂ = {} after {}", f(value), f(previous)),
                    );
                }
                previous = value;
                if let (Some(split), Some(boxed_split), Some(active)) =
                    (split, boxed_split, expansion.and_then(|e| e.value_at(l)))
                {
                    let hooked = split.normalized_fascicle_force_with_active(active, l, v, a);
                    if !same(boxed_split.normalized_fascicle_force_with_active(active, l, v, a), hooked) {
                        return fail(
                            "boxed equals direct (normalized_fascicle_force_with_active)",
                            at(),
                            "the forces differ".into(),
                        );
                    }
                    if !close(hooked, value, T::epsilon() * lit(16.0)) {
                        return fail(
                            "the expansion hook agrees with the force",
                            at(),
                            format!("{} with the expansion, {} without", f(hooked), f(value)),
                        );
                    }
                }
            }
        }
    }
    Ok(())
}

/// An f32 build of a component against its f64 build: `f32_value(x)` within `tolerance`
/// (relative, at least absolute) of `f64_value(x)` at `samples` + 1 points of `domain`.
///
/// # Errors
/// The first point where they differ by more.
///
/// # Example
/// ```
/// use musculotendon::ForceLength;
/// use musculotendon::force_length::OttenForceLength;
/// let (c64, c32) = (OttenForceLength::<f64>::thesis(), OttenForceLength::<f32>::thesis());
/// musculotendon::testing::check_floats_agree(|l| c64.force(l), |l| c32.force(l), (0.0, 10.0), 4000, 1e-5)?;
/// # Ok::<(), musculotendon::testing::Nonconformance>(())
/// ```
pub fn check_floats_agree(
    f64_value: impl Fn(f64) -> f64,
    f32_value: impl Fn(f32) -> f32,
    domain: (f64, f64),
    samples: usize,
    tolerance: f64,
) -> Checked {
    for x in grid(domain, samples) {
        let x32 = x as f32;
        let (a, b) = (f64_value(f64::from(x32)), f64::from(f32_value(x32)));
        if !(same(a, b) || close(a, b, tolerance)) {
            return fail("f32 agrees with f64", format!("x = {x32}"), format!("{b} in f32, {a} in f64"));
        }
    }
    Ok(())
}
