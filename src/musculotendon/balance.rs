//! The force balance of a unit at one instant, as one residual in the
//! normalised tendon force f = F_T / F_max, and its solve.
//!
//! Given f: the tendon length l_T = F_T⁻¹(f F_max) (the slack length for a
//! rigid tendon), the muscle length along the tendon l_M = l_MTU − l_T, the
//! fibre from the pennation model at (l_M, f), its velocity from the rule of
//! the caller (a backward difference of fibre length in the implicit step,
//! given in an equilibrium), and
//!
//! G(f) = f − F̂_f(l̂_f, v̂_f, a) cos β.
//!
//! A larger f stretches the tendon, shortens l_M and the fibre (slower, or
//! faster shortening) and lowers cos β, so F̂_f cos β does not increase with f
//! and G′ ≥ 1: one root, bracketed by the crate's root finder. Where no fibre
//! fits (l_M too short, pennation reaching π/2: large f), G is continued by f,
//! its limit there (cos β → 0).
//!
//! A tendon that is slack below its slack length (force exactly 0 at its
//! floor, as the thesis's) can leave G(0) ≥ 0: the fibre cannot pull the
//! tendon taut. The tendon then carries no force and the fibre, at zero force,
//! is not determined by the balance: it keeps the length it would keep at zero
//! velocity (the implicit step's extrapolation; the normalising length l_0 in
//! a single equilibrium), moved only as far as the fibre must to carry no force
//! (an active Hill fibre shortens at its maximum speed) or to fit the unit. At
//! a given MTU velocity (an equilibrium start) the slack tendon takes up the
//! motion, and the fibre at rest length gets the slowest shortening at which it
//! carries no force.
//!
//! Where the search ends at f ≈ 0 with G(0) ≥ 0, the slack branch's
//! convention is applied too (the residual stop would otherwise accept any of
//! the zero-force states).

use super::fiber::UnitFiber;
use super::pennation::{FiberConfiguration, PennationModel};
use crate::error::{Error, Result};
use crate::num::{lit, report};
use crate::roots::{RootFailure, Search, SolverSettings, find_root};
use crate::tendon::Tendon;
use num_traits::Float;

/// How the fibre velocity follows from the fibre length in one balance.
#[derive(Debug, Clone, Copy)]
pub(crate) enum VelocityRule<T> {
    /// v_f = slope · l_f + offset (a backward difference formula).
    Difference { slope: T, offset: T },
    /// v_f given.
    Fiber(T),
    /// The muscle length along the tendon changes at v_M with the tendon
    /// force constant: v_f from the pennation model.
    Muscle(T),
    /// The MTU velocity v_MTU split between tendon and fibre by their
    /// stiffnesses along the tendon (OpenSim's `Thelen2003Muscle`): the muscle
    /// length along the tendon changes at k_T/(k_M + k_T) v_MTU, where the
    /// tendon is taut (else not at all).
    StiffnessSplit(T),
}

/// What a unit's balances share over a trial, computed once.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Constants<T> {
    pub f_max: T,
    pub inv_l0: T,
    /// The tendon's least normalised force, its force at zero length (0 for a
    /// tendon slack below its slack length; about −0.2 for De Groote's).
    pub floor: T,
    /// Whether the tendon carries exactly nothing at its floor (slack).
    pub slack_tendon: bool,
}

impl<T: Float> Constants<T> {
    pub fn of<M: UnitFiber<T> + ?Sized, Tn: Tendon<T> + ?Sized>(
        muscle: &M,
        tendon: &Tn,
        rigid: bool,
    ) -> Self {
        let f_max = muscle.parameters().max_isometric_force();
        let least = tendon.force(T::zero());
        Self {
            f_max,
            inv_l0: T::one() / muscle.parameters().normalizing_length(),
            // A rigid unit's line force is F̂_f cos β, above −1 for any fibre model the crate has.
            floor: if rigid { -T::one() } else { least / f_max },
            slack_tendon: !rigid && least == T::zero(),
        }
    }
}

/// One balance problem.
pub(crate) struct Balance<'a, T: Float, M: UnitFiber<T> + ?Sized, Tn: ?Sized, P: ?Sized> {
    pub muscle: &'a M,
    pub tendon: &'a Tn,
    pub pennation: &'a P,
    pub rigid: bool,
    pub mtu_length: T,
    pub activation: M::Activation,
    pub rule: VelocityRule<T>,
    /// Where a slack fibre rests (see the module doc), in m.
    pub rest_length: T,
    pub constants: Constants<T>,
}

/// The balanced state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Balanced<T> {
    pub line_force: T,
    pub tendon_length: T,
    pub configuration: FiberConfiguration<T>,
    pub fiber_velocity: T,
    pub normalized_fiber_force: T,
    pub evaluations: usize,
    pub residual: T,
    /// The secant slope of G through the solve's last two evaluations (NaN where unknown).
    pub slope: T,
}

/// One evaluation of the balance at line force f.
#[derive(Clone, Copy)]
struct Point<T> {
    residual: T,
    tendon_length: T,
    configuration: Option<FiberConfiguration<T>>,
    fiber_velocity: T,
    force: T,
}

impl<T, M, Tn, P> Balance<'_, T, M, Tn, P>
where
    T: Float,
    M: UnitFiber<T> + ?Sized,
    Tn: Tendon<T> + ?Sized,
    P: PennationModel<T> + ?Sized,
{
    #[inline]
    fn velocity(&self, configuration: &FiberConfiguration<T>, tendon_length: T) -> T {
        match self.rule {
            VelocityRule::Difference { slope, offset } => slope * configuration.fiber_length + offset,
            VelocityRule::Fiber(v) => v,
            VelocityRule::Muscle(v) => self.pennation.fiber_velocity(v, configuration),
            VelocityRule::StiffnessSplit(v) => self.split_velocity(v, configuration, tendon_length),
        }
    }

    /// The fibre velocity of [`VelocityRule::StiffnessSplit`]: OpenSim's
    /// Thelen2003Muscle's `velocityFunc` at its fixed point. The fibre's
    /// stiffness along the tendon, k_M = d(F_f cos β)/dl_M at the fibre
    /// velocity held, depends on that velocity (through F̂_v), so the split is
    /// iterated from the fibre at rest (OpenSim's first estimate, f_v = 1) as
    /// OpenSim's Newton iterations do; k_M by central differences through the
    /// pennation model.
    fn split_velocity(&self, mtu_velocity: T, configuration: &FiberConfiguration<T>, tendon_length: T) -> T {
        if tendon_length <= self.tendon.slack_length() {
            return T::zero();
        }
        let k_tendon = self.tendon.stiffness(tendon_length);
        let l = configuration.fiber_length;
        let (f_max, inv_l0) = (self.constants.f_max, self.constants.inv_l0);
        let l0 = T::one() / inv_l0;
        let mut velocity = T::zero();
        for _ in 0..8 {
            let force = |length: T| {
                self.muscle.normalized_fiber_force(length * inv_l0, velocity * inv_l0, self.activation)
            };
            let Some(k) = stiffness_along_tendon(self.pennation, force, l, T::zero(), l0) else {
                return T::zero();
            };
            let k_fiber = f_max * k;
            let sum = k_fiber + k_tendon;
            if sum.is_nan() || sum.abs() <= T::epsilon() {
                return T::zero();
            }
            let next = self.pennation.fiber_velocity(k_tendon / sum * mtu_velocity, configuration);
            if (next - velocity).abs() <= T::epsilon() * lit(16.0) * next.abs() {
                return next;
            }
            velocity = next;
        }
        velocity
    }

    /// F̂_f of a configuration.
    #[inline]
    fn fiber_force(&self, configuration: &FiberConfiguration<T>, velocity: T) -> T {
        let inv_l0 = self.constants.inv_l0;
        self.muscle.normalized_fiber_force(
            configuration.fiber_length * inv_l0,
            velocity * inv_l0,
            self.activation,
        )
    }

    #[inline]
    fn eval(&self, line_force: T) -> Point<T> {
        let tendon_length = if self.rigid {
            self.tendon.slack_length()
        } else {
            self.tendon.length_at_force(line_force * self.constants.f_max)
        };
        if tendon_length.is_nan() {
            return Point {
                residual: T::nan(),
                tendon_length,
                configuration: None,
                fiber_velocity: T::nan(),
                force: T::nan(),
            };
        }
        match self.pennation.fiber(self.mtu_length - tendon_length, line_force) {
            Some(configuration) => {
                let fiber_velocity = self.velocity(&configuration, tendon_length);
                let force = self.fiber_force(&configuration, fiber_velocity);
                Point {
                    residual: line_force - force * configuration.cos_pennation,
                    tendon_length,
                    configuration: Some(configuration),
                    fiber_velocity,
                    force,
                }
            }
            // No fibre fits: continued by f, the limit as cos β → 0.
            None => Point {
                residual: line_force,
                tendon_length,
                configuration: None,
                fiber_velocity: T::nan(),
                force: T::nan(),
            },
        }
    }

    /// Solves the balance from the warm start `start` with first search step
    /// `step`, or the Newton step where an estimate `slope` of G′ is given (> 0).
    pub fn solve(
        &self,
        sample: usize,
        start: T,
        step: T,
        slope: T,
        settings: &SolverSettings<T>,
    ) -> Result<Balanced<T>> {
        if self.rigid && !self.pennation.is_force_coupled() {
            return self.rigid_kinematic(sample);
        }
        let (floor, slack_tendon) = (self.constants.floor, self.constants.slack_tendon);
        let mut extra = 0;
        let guessed = start > T::zero();
        if slack_tendon && !guessed {
            // The last sample was slack (or no guess): look at the tendon's floor first.
            extra = 1;
            if let Some(slack) = self.slack_unless_taut(sample, settings, 0) {
                return slack;
            }
        }
        let start = if start > floor && start.is_finite() { start } else { floor + lit(0.01) };
        let last = core::cell::Cell::new(None);
        // G′ ≥ 1 (the module doc): a point where |G| is within the tolerance on f
        // is within that tolerance of the root, and the force balance holds to it.
        let search = Search { step, floor, slope, residual_stop: settings.tolerance(), ..Search::new(start) };
        let root = find_root(
            |f: T| {
                let p = self.eval(f);
                last.set(Some((f, p)));
                p.residual
            },
            &search,
            settings,
            |_, _, _| false,
        );
        match root {
            Ok(root) => {
                let point = match last.get() {
                    Some((f, p)) if f == root.x => p,
                    _ => self.eval(root.x),
                };
                let evaluations = root.evaluations + extra;
                // Where the search ended at f ≈ 0 (the residual stop would accept
                // any near-zero-force state), or where no fibre fits (the
                // continuation G = f near 0: a unit shorter than its tendon), a
                // slack tendon may be slack: the slack branch's convention applies.
                let near_zero = root.x <= settings.tolerance() || point.configuration.is_none();
                if slack_tendon
                    && near_zero
                    && let Some(slack) = self.slack_unless_taut(sample, settings, evaluations)
                {
                    return slack;
                }
                match point.configuration {
                    Some(configuration) if point.residual.is_finite() => Ok(Balanced {
                        line_force: root.x,
                        tendon_length: point.tendon_length,
                        configuration,
                        fiber_velocity: point.fiber_velocity,
                        normalized_fiber_force: point.force,
                        evaluations,
                        residual: root.residual,
                        slope: root.slope,
                    }),
                    // The root of the continuation: every fibre that fits pulls
                    // harder than the tendon (a tendon in compression, or one
                    // longer than the unit, with a fibre in tension).
                    _ => Err(Error::InfeasibleMusculotendon {
                        sample,
                        reason: "no state: the unit is too short for its tendon and fibre (no fibre that fits carries the tendon force); normalised tendon force",
                        value: report(root.x),
                    }),
                }
            }
            Err(RootFailure::NoBracket { evaluations, .. }) if slack_tendon => self
                .slack_unless_taut(sample, settings, extra + evaluations)
                .unwrap_or_else(|| Err(no_balance(sample, T::zero()))),
            Err(RootFailure::NoBracket { last_tried, .. }) => Err(no_balance(sample, last_tried)),
            Err(RootFailure::NotFinite { at }) => Err(Error::InfeasibleMusculotendon {
                sample,
                reason: "a component (tendon inverse or fibre force) returned a non-finite value at normalised tendon force",
                value: report(at),
            }),
            Err(RootFailure::NoConvergence { evaluations, residual, lower, upper }) => {
                Err(Error::MusculotendonNoConvergence {
                    sample,
                    iterations: evaluations,
                    residual: report(residual),
                    lower: report(lower),
                    upper: report(upper),
                })
            }
        }
    }

    /// A rigid tendon with an uncoupled pennation model: the fibre follows the
    /// MTU, and the tendon force is the fibre force along it (no solve).
    fn rigid_kinematic(&self, sample: usize) -> Result<Balanced<T>> {
        let tendon_length = self.tendon.slack_length();
        let configuration = self.pennation.fiber(self.mtu_length - tendon_length, T::zero()).ok_or(
            Error::InfeasibleMusculotendon {
                sample,
                reason: "the MTU is not longer than the rigid tendon (no fibre fits); MTU length",
                value: report(self.mtu_length),
            },
        )?;
        let fiber_velocity = self.velocity(&configuration, tendon_length);
        let force = self.fiber_force(&configuration, fiber_velocity);
        Ok(Balanced {
            line_force: force * configuration.cos_pennation,
            tendon_length,
            configuration,
            fiber_velocity,
            normalized_fiber_force: force,
            evaluations: 1,
            residual: T::zero(),
            slope: T::nan(),
        })
    }

    /// The slack-tendon branch if the fibre cannot pull the tendon taut at its
    /// floor (G(0) ≥ 0; one evaluation more than `evaluations`), else `None`.
    fn slack_unless_taut(
        &self,
        sample: usize,
        settings: &SolverSettings<T>,
        evaluations: usize,
    ) -> Option<Result<Balanced<T>>> {
        let taut = self.eval(T::zero()).residual < T::zero();
        (!taut).then(|| self.slack(sample, settings, evaluations + 1))
    }

    /// The slack-tendon branch (see the module doc): f = 0, the fibre at rest
    /// or at the longest length with no force.
    fn slack(&self, sample: usize, settings: &SolverSettings<T>, evaluations: usize) -> Result<Balanced<T>> {
        let slack = self.tendon.slack_length();
        let infeasible = |value: T| Error::InfeasibleMusculotendon {
            sample,
            reason: "the tendon is slack and no fibre configuration fits the musculotendon length",
            value: report(value),
        };
        // The fibre's range: from the tendon just slack (or, for a unit shorter
        // than its slack length, a vanishing muscle length) to a tendon of zero length.
        let shortest =
            if self.mtu_length > slack { self.mtu_length - slack } else { self.mtu_length * lit(1e-9) };
        let lower = self.pennation.fiber(shortest, T::zero()).ok_or_else(|| infeasible(self.mtu_length))?;
        let upper =
            self.pennation.fiber(self.mtu_length, T::zero()).ok_or_else(|| infeasible(self.mtu_length))?;
        let rest = self.rest_length.max(lower.fiber_length).min(upper.fiber_length);
        let force_at = |length: T| -> Option<(FiberConfiguration<T>, T, T)> {
            let configuration = self.pennation.configuration(length, T::zero())?;
            let velocity = self.velocity(&configuration, slack);
            let force = self.fiber_force(&configuration, velocity);
            Some((configuration, velocity, force))
        };
        let (mut configuration, mut velocity, mut force) = force_at(rest).ok_or_else(|| infeasible(rest))?;
        let mut count = evaluations + 1;
        if let (VelocityRule::Muscle(_), true) = (self.rule, force > T::zero()) {
            // At constant tendon force the fibre's velocity follows the MTU's,
            // but a slack tendon takes up the MTU's motion itself: the fibre,
            // at rest length, moves as it must to carry no force, at the
            // slowest shortening that does (0 for an inactive fibre, the
            // maximum speed for an active Hill fibre).
            let inv_l0 = T::one() / self.muscle.parameters().normalizing_length();
            let l_hat = configuration.fiber_length * inv_l0;
            let pulling = |v: T| {
                let f = self.muscle.normalized_fiber_force(l_hat, v * inv_l0, self.activation);
                if f > T::zero() { f } else { -T::one() }
            };
            let l0 = self.muscle.parameters().normalizing_length();
            let root = find_root(
                pulling,
                &crate::roots::Search { step: l0, scale: l0, ..crate::roots::Search::new(T::zero()) },
                settings,
                |_, _, _| false,
            )
            .map_err(|_| Error::InfeasibleMusculotendon {
                sample,
                reason: "the tendon is slack and the fibre carries force at every velocity; fibre length",
                value: report(configuration.fiber_length),
            })?;
            count += root.evaluations;
            velocity = root.x;
            force = self.fiber_force(&configuration, velocity).max(T::zero());
        } else if force * configuration.cos_pennation > T::zero() && rest > lower.fiber_length {
            // Shorten to the longest length with no force: the boundary of {F̂ ≤ 0}.
            let pulling = |l: T| match force_at(l) {
                Some((c, _, f)) if f * c.cos_pennation > T::zero() => f * c.cos_pennation,
                Some(_) => -T::one(),
                None => T::nan(),
            };
            let root = find_root(
                pulling,
                &crate::roots::Search {
                    step: (rest - lower.fiber_length) * lit(0.25),
                    floor: lower.fiber_length,
                    scale: rest,
                    ..crate::roots::Search::new(rest)
                },
                settings,
                |_, _, _| false,
            )
            .map_err(|_| Error::InfeasibleMusculotendon {
                sample,
                reason: "the tendon is slack and the fibre carries force at every length that fits (an active fibre at this velocity); fibre length tried",
                value: report(rest),
            })?;
            count += root.evaluations;
            (configuration, velocity, force) = force_at(root.x).ok_or_else(|| infeasible(root.x))?;
        }
        Ok(Balanced {
            line_force: T::zero(),
            tendon_length: self.mtu_length - configuration.muscle_length,
            configuration,
            fiber_velocity: velocity,
            normalized_fiber_force: force,
            evaluations: count,
            residual: (force * configuration.cos_pennation).max(T::zero()),
            slope: T::nan(),
        })
    }
}

fn no_balance<T: Float>(sample: usize, last_tried: T) -> Error {
    Error::InfeasibleMusculotendon {
        sample,
        reason: "no tendon force balances the fibre force along the tendon in the searched range; last normalised tendon force tried",
        value: report(last_tried),
    }
}

/// The step of the central differences of a fibre's force in its length: 10⁻⁶
/// l_0, or ε^⅓ l_0 where coarser (f32), the step whose truncation and rounding
/// errors balance.
fn difference_step<T: Float>(l0: T) -> T {
    lit::<T>(1e-6).max(T::epsilon().cbrt()) * l0
}

/// The fibre's stiffness along the tendon, d(F̂_f cos β)/dl_M at the fibre
/// velocity held (per m, normalised force: times F_max in N/m), by central
/// differences of `force` (F̂_f at a fibre length) through the pennation
/// model's configurations at line force `line_force`; `None` where a
/// configuration does not exist. What OpenSim's `getFiberStiffnessAlongTendon`
/// and Thelen's velocity split (`calcDFmATDlce` × cos β) compute in closed form.
pub(super) fn stiffness_along_tendon<T: Float, P: PennationModel<T> + ?Sized>(
    pennation: &P,
    force: impl Fn(T) -> T,
    fiber_length: T,
    line_force: T,
    l0: T,
) -> Option<T> {
    let h = difference_step(l0);
    let longer = pennation.configuration(fiber_length + h, line_force)?;
    let shorter = pennation.configuration(fiber_length - h, line_force)?;
    Some(
        (force(fiber_length + h) * longer.cos_pennation - force(fiber_length - h) * shorter.cos_pennation)
            / (longer.muscle_length - shorter.muscle_length),
    )
}
