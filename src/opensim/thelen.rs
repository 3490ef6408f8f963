//! The curves of OpenSim's `Thelen2003Muscle` (Thelen 2003, as OpenSim 4.6
//! implements them): the passive fibre and tendon force-length curves and the
//! activation-dependent force-velocity relation with OpenSim's linear
//! extensions beyond its ordinary range. The active force-length curve is the
//! Gaussian exp(−(l̂ − 1)²/γ), [`GaussianForceLength::thelen2003`](crate::force_length::GaussianForceLength::thelen2003);
//! the activation dynamics are [`FirstOrderActivation::thelen2003`](super::FirstOrderActivation::thelen2003).

use crate::error::Result;
use crate::force_length::ForceLength;
use crate::num::lit;
use crate::series::check_parameter;
use crate::tendon::TendonCurve;
use num_traits::Float;

/// Thelen's passive fibre force-length curve (OpenSim `Thelen2003Muscle::calcfpe`):
///
/// F̂_p = (exp(k_PE (l̂ − 1)/ε₀) − 1) / (exp(k_PE) − 1) for l̂ > 1, else 0,
///
/// with ε₀ = `FmaxMuscleStrain` (0.6) and k_PE = `KshapePassive` (5): 1 at
/// l̂ = 1 + ε₀.
///
/// **Domain and range:** any finite l̂ up to where the exponential overflows
/// (far beyond any fibre); values ≥ 0, increasing beyond l̂ = 1.
///
/// # Example
/// ```
/// use musculotendon::{ForceLength, opensim::ThelenPassiveForceLength};
/// let fp = ThelenPassiveForceLength::<f64>::default();
/// assert_eq!(fp.force(0.9), 0.0);
/// assert!((fp.force(1.6) - 1.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThelenPassiveForceLength<T> {
    strain_at_one_norm_force: T,
    shape_factor: T,
}

impl<T: Float> ThelenPassiveForceLength<T> {
    /// From ε₀ (`FmaxMuscleStrain`) and k_PE (`KshapePassive`).
    ///
    /// # Errors
    /// ε₀ outside [0.01, 10]; k_PE outside [0.01, 50]; k_PE/ε₀ above 75 (the
    /// exponential then stays finite over the curves' domain, l̂ up to 10).
    pub fn new(strain_at_one_norm_force: T, shape_factor: T) -> Result<Self> {
        check_parameter("FmaxMuscleStrain", strain_at_one_norm_force, "in [0.01, 10]", |e| {
            e >= lit(0.01) && e <= lit(10.0)
        })?;
        check_parameter(
            "KshapePassive",
            shape_factor,
            "in [0.01, 50], and at most 75 FmaxMuscleStrain",
            |k| k >= lit(0.01) && k <= lit(50.0) && k <= lit::<T>(75.0) * strain_at_one_norm_force,
        )?;
        Ok(Self { strain_at_one_norm_force, shape_factor })
    }

    /// dF̂_p/dl̂ (`calcDfpeDlceN`).
    #[inline]
    pub fn derivative(&self, normalized_length: T) -> T {
        if normalized_length > T::one() {
            let t1 = T::one() / self.strain_at_one_norm_force;
            let t6 = (self.shape_factor * (normalized_length - T::one()) * t1).exp();
            self.shape_factor * t1 * t6 / (self.shape_factor.exp() - T::one())
        } else {
            T::zero()
        }
    }
}

impl<T: Float> Default for ThelenPassiveForceLength<T> {
    /// OpenSim's ε₀ = 0.6, k_PE = 5.
    fn default() -> Self {
        Self { strain_at_one_norm_force: lit(0.6), shape_factor: lit(5.0) }
    }
}

impl<T: Float> ForceLength<T> for ThelenPassiveForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        if normalized_length > T::one() {
            let t5 =
                (self.shape_factor * (normalized_length - T::one()) / self.strain_at_one_norm_force).exp();
            (t5 - T::one()) / (self.shape_factor.exp() - T::one())
        } else {
            T::zero()
        }
    }
}

/// Thelen's normalised tendon curve (OpenSim `Thelen2003Muscle::calcfse`): with strain
/// x = l_t/l_s − 1 and e₀ = `FmaxTendonStrain` (0.04),
///
/// f = F_toe (exp(k_toe x/e_toe) − 1)/(exp(k_toe) − 1) for 0 < x ≤ e_toe,
/// f = k_lin (x − e_toe) + F_toe beyond, 0 below slack,
///
/// with k_toe = 3, F_toe = 0.33, and OpenSim's exact e_toe = 99 e₀ e³/(166 e³ −
/// 67) and k_lin = 0.67/(e₀ − e_toe) (the paper's rounded 0.609 e₀ and 1.712/e₀).
/// The exponential toe meets the linear region with the same value and slope.
///
/// **Domain and range:** any finite l̃; values ≥ 0, non-decreasing, 0 up to slack
/// and 1 at l̃ = 1 + e₀, unbounded beyond.
/// [`ThelenTendon`] puts it in SI.
///
/// # Example
/// ```
/// use musculotendon::{opensim::ThelenTendonCurve, tendon::TendonCurve};
/// let curve = ThelenTendonCurve::<f64>::default(); // e₀ = 0.04
/// assert_eq!(curve.normalized_force(1.0), 0.0);
/// assert!((curve.normalized_force(1.04) - 1.0).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThelenTendonCurve<T> {
    strain_at_one_norm_force: T,
    toe_strain: T,
    linear_stiffness: T,
}

const K_TOE: f64 = 3.0;
const F_TOE: f64 = 0.33;

impl<T: Float> ThelenTendonCurve<T> {
    /// The curve with strain e₀ at one normalised force (`FmaxTendonStrain`; OpenSim's
    /// default 0.04, [`Default`]).
    ///
    /// # Errors
    /// e₀ outside [10⁻⁴, 1].
    pub fn new(strain_at_one_norm_force: T) -> Result<Self> {
        check_parameter("FmaxTendonStrain", strain_at_one_norm_force, "in [1e-4, 1]", |e| {
            e >= lit(1e-4) && e <= T::one()
        })?;
        Ok(Self::with_strain(strain_at_one_norm_force))
    }

    /// The curve of a strain already checked.
    fn with_strain(e0: T) -> Self {
        let t1 = lit::<T>(3.0).exp();
        let toe_strain = lit::<T>(99.0) * e0 * t1 / (lit::<T>(166.0) * t1 - lit(67.0));
        let linear_stiffness = lit::<T>(0.67) / (e0 - toe_strain);
        Self { strain_at_one_norm_force: e0, toe_strain, linear_stiffness }
    }

    /// e₀, the strain at one normalised force.
    pub fn strain_at_one_norm_force(&self) -> T {
        self.strain_at_one_norm_force
    }
}

impl<T: Float> Default for ThelenTendonCurve<T> {
    /// OpenSim's default, e₀ = 0.04.
    fn default() -> Self {
        Self::with_strain(lit(0.04))
    }
}

impl<T: Float> TendonCurve<T> for ThelenTendonCurve<T> {
    /// `calcfse`.
    #[inline]
    fn normalized_force(&self, normalized_length: T) -> T {
        let x = normalized_length - T::one();
        let (k_toe, f_toe) = (lit::<T>(K_TOE), lit::<T>(F_TOE));
        if x > self.toe_strain {
            self.linear_stiffness * (x - self.toe_strain) + f_toe
        } else if x > T::zero() {
            f_toe / (k_toe.exp() - T::one()) * ((k_toe * x / self.toe_strain).exp() - T::one())
        } else {
            T::zero()
        }
    }

    /// `calcDfseDtlN`.
    #[inline]
    fn normalized_stiffness(&self, normalized_length: T) -> T {
        let x = normalized_length - T::one();
        let (k_toe, f_toe) = (lit::<T>(K_TOE), lit::<T>(F_TOE));
        if x > self.toe_strain {
            self.linear_stiffness
        } else if x > T::zero() {
            f_toe / (k_toe.exp() - T::one()) * (k_toe / self.toe_strain) * (k_toe * x / self.toe_strain).exp()
        } else {
            T::zero()
        }
    }

    /// The toe's logarithm, or the linear region's line (1 at 0; NaN below 0).
    #[inline]
    fn normalized_length_at_force(&self, normalized_force: T) -> T {
        let (k_toe, f_toe) = (lit::<T>(K_TOE), lit::<T>(F_TOE));
        if normalized_force > f_toe {
            T::one() + self.toe_strain + (normalized_force - f_toe) / self.linear_stiffness
        } else if normalized_force >= T::zero() {
            let x = self.toe_strain / k_toe * (normalized_force * (k_toe.exp() - T::one()) / f_toe).ln_1p();
            T::one() + x
        } else {
            T::nan()
        }
    }
}

crate::tendon::scaled_tendon!(
    /// Thelen's (2003) tendon in SI, F_t = F_max f(l_t / l_s), with the curve of
    /// [`ThelenTendonCurve`].
    ///
    /// # Example
    /// ```
    /// use musculotendon::{Tendon, opensim::{ThelenTendon, ThelenTendonCurve}};
    /// // l_s = 0.25 m, F_max = 1000 N, OpenSim's e₀ = 0.04.
    /// let tendon = ThelenTendon::new(ThelenTendonCurve::new(0.04)?, 0.25f64, 1000.0)?;
    /// assert_eq!(tendon.force(0.25), 0.0);
    /// assert!((tendon.force(0.25 * 1.04) - 1000.0).abs() < 1e-9);
    /// assert!((tendon.length_at_force(1000.0) - 0.26).abs() < 1e-14);
    /// assert_eq!(ThelenTendon::opensim(0.25, 1000.0)?, tendon);
    /// # Ok::<(), musculotendon::Error>(())
    /// ```
    ThelenTendon,
    ThelenTendonCurve
);

/// Thelen's force-velocity relation (Thelen 2003 Eq. 6–7; OpenSim
/// `Thelen2003Muscle::calcdlceN`), which depends on activation. OpenSim states
/// it as the fibre velocity at a force: with k = 0.25 + 0.75 a, the
/// normalised velocity v = v̂/v_max (v̂ in l₀/s) and f = F_m/(a F̂_a) the
/// force-velocity multiplier,
///
/// v = k (f − 1)/(1 + f/A_f) shortening (0 < f ≤ 1),
/// v = k (f − 1) / (c (f_len − f)), c = (2 + 2/A_f)/(f_len − 1), lengthening (1 < f < θ f_len),
///
/// continued linearly with the end slopes below f = 0 and beyond θ f_len
/// (θ = `fv_linear_extrap_threshold`, 0.95), with A_f = `Af` (0.25), f_len =
/// `Flen` (1.4). [`velocity`](Self::velocity) is that map (OpenSim's,
/// exactly); [`multiplier`](Self::multiplier) its inverse, f at (v, a), in
/// closed form on each piece, floored at 0 as OpenSim's `calcfvInv` floors it
/// (OpenSim inverts by Newton's method to |Δv| < 10⁻⁶).
///
/// # Example
/// ```
/// use musculotendon::opensim::ThelenForceVelocity;
/// let fv = ThelenForceVelocity::<f64>::default();
/// assert_eq!(fv.multiplier(0.0, 0.5), 1.0);
/// let v = fv.velocity(0.5, 1.0, 0.5 * 1.2); // a, F̂_a, a F̂_a f
/// assert!((fv.multiplier(v, 0.5) - 1.2).abs() < 1e-14);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThelenForceVelocity<T> {
    af: T,
    flen: T,
    threshold: T,
    max_contraction_velocity: T,
    inverse_max_velocity: T,
}

impl<T: Float> Default for ThelenForceVelocity<T> {
    /// OpenSim's A_f = 0.25, f_len = 1.4, θ = 0.95, v_max = 10 l₀/s.
    fn default() -> Self {
        Self {
            af: lit(0.25),
            flen: lit(1.4),
            threshold: lit(0.95),
            max_contraction_velocity: lit(10.0),
            inverse_max_velocity: lit(0.1),
        }
    }
}

impl<T: Float> ThelenForceVelocity<T> {
    /// From A_f (`Af`), f_len (`Flen`), θ (`fv_linear_extrap_threshold`) and
    /// v_max (l₀/s, the muscle's `max_contraction_velocity`).
    ///
    /// # Errors
    /// A_f outside [0.01, 10]; f_len outside (1, 10]; θ outside (1/f_len, 1)
    /// (the extension must start on the lengthening side); v_max not a
    /// positive normal float.
    pub fn new(af: T, flen: T, threshold: T, max_contraction_velocity: T) -> Result<Self> {
        check_parameter("Af", af, "in [0.01, 10]", |a| a >= lit(0.01) && a <= lit(10.0))?;
        check_parameter("Flen", flen, "in (1, 10]", |f| f > T::one() && f <= lit(10.0))?;
        check_parameter("fv_linear_extrap_threshold", threshold, "in (1/Flen, 1)", |t| {
            t * flen > T::one() && t < T::one()
        })?;
        crate::series::check_positive_parameter("max_contraction_velocity", max_contraction_velocity)?;
        Ok(Self {
            af,
            flen,
            threshold,
            max_contraction_velocity,
            inverse_max_velocity: T::one() / max_contraction_velocity,
        })
    }

    /// v_max, in l₀/s.
    pub fn max_contraction_velocity(&self) -> T {
        self.max_contraction_velocity
    }

    /// The lengthening piece's constant c = (2 + 2/A_f)/(f_len − 1).
    #[inline]
    fn c(&self) -> T {
        (lit::<T>(2.0) + lit::<T>(2.0) / self.af) / (self.flen - T::one())
    }

    /// The normalised velocity v (units of v_max) at activation `activation`,
    /// active force-length multiplier `active_force_length` and active force
    /// a F̂_a f = `active_force` (all normalised by F_max): OpenSim's
    /// `calcdlceN`, linear extensions included. Activation is used as given
    /// (OpenSim clamps it to [a_min, 1] first, as [`ThelenFiber`] does); the
    /// map divides by a F̂_a, and is not finite where that is 0.
    #[inline]
    pub fn velocity(&self, activation: T, active_force_length: T, active_force: T) -> T {
        let (a, afl, fm) = (activation, activation * active_force_length, active_force);
        let k = lit::<T>(0.25) + lit::<T>(0.75) * a;
        let c = self.c();
        let eccentric_end = self.threshold * afl * self.flen;
        // b and db/dF_m of Eq. 7 at F_m.
        let b_of = |fm: T| {
            if fm <= afl {
                (afl + fm / self.af, T::one() / self.af)
            } else {
                (c * (afl * self.flen - fm), -c)
            }
        };
        if fm > T::zero() && fm < eccentric_end {
            let (b, _) = b_of(fm);
            k * (fm - afl) / b
        } else {
            let fm0 = if fm <= T::zero() { T::zero() } else { eccentric_end };
            let (b, db) = b_of(fm0);
            let v0 = k * (fm0 - afl) / b;
            let slope = k / b - k * (fm0 - afl) / (b * b) * db;
            v0 + slope * (fm - fm0)
        }
    }

    /// The force-velocity multiplier f at normalised velocity
    /// `velocity_over_vmax` (v̂ / v_max) and activation `activation`: the
    /// inverse of [`velocity`](Self::velocity) (which F̂_a does not change),
    /// floored at 0 as OpenSim's `calcfvInv`.
    #[inline]
    pub fn multiplier(&self, velocity_over_vmax: T, activation: T) -> T {
        let v = velocity_over_vmax;
        let k = lit::<T>(0.25) + lit::<T>(0.75) * activation;
        let (af, flen, c) = (self.af, self.flen, self.c());
        let f = if v <= -k {
            // Below f = 0: v = −k + k (1 + 1/A_f) f.
            (v + k) / (k * (T::one() + T::one() / af))
        } else if v <= T::zero() {
            (k + v) / (k - v / af)
        } else {
            let f_end = self.threshold * flen;
            let b_end = c * (flen - f_end);
            let v_end = k * (f_end - T::one()) / b_end;
            if v < v_end {
                (k + v * c * flen) / (k + v * c)
            } else {
                let slope = k / b_end + k * (f_end - T::one()) * c / (b_end * b_end);
                f_end + (v - v_end) / slope
            }
        };
        f.max(T::zero())
    }

    /// [`multiplier`](Self::multiplier) at v̂ in l₀/s (shortening negative).
    #[inline]
    pub fn force(&self, normalized_velocity: T, activation: T) -> T {
        self.multiplier(normalized_velocity * self.inverse_max_velocity, activation)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// The multiplier inverts OpenSim's velocity map on every piece, and the
    /// pieces meet continuously.
    #[test]
    fn multiplier_inverts_the_velocity_map() {
        let fv = ThelenForceVelocity::<f64>::default();
        for a in [0.01, 0.2, 0.5, 1.0] {
            for fal in [0.3, 1.0] {
                for f in [-0.3, 0.0, 1e-9, 0.2, 0.7, 1.0, 1.1, 1.3, 1.33, 1.34, 1.5, 2.0] {
                    let v = fv.velocity(a, fal, a * fal * f);
                    assert_relative_eq!(fv.multiplier(v, a), f.max(0.0), epsilon = 1e-13);
                }
                // Continuity at the joints of the velocity map.
                for f in [0.0, 1.0, 0.95 * 1.4] {
                    let (below, above) = (
                        fv.velocity(a, fal, a * fal * (f - 1e-9)),
                        fv.velocity(a, fal, a * fal * (f + 1e-9)),
                    );
                    assert!((above - below).abs() < 1e-7, "a = {a}, f = {f}: {below} to {above}");
                }
            }
            assert_eq!(fv.multiplier(0.0, a), 1.0);
            assert_eq!(fv.multiplier(-0.25 - 0.75 * a, a), 0.0);
        }
    }

    /// The tendon's toe meets its linear region with the same value and
    /// slope, F_max at e₀; the inverse inverts.
    #[test]
    fn tendon_regions_meet() {
        use crate::tendon::Tendon;
        let t = ThelenTendon::new(ThelenTendonCurve::new(0.04).unwrap(), 0.2, 500.0).unwrap();
        let c = t.curve();
        let toe = 1.0 + c.toe_strain;
        assert_relative_eq!(c.normalized_force(toe), 0.33, epsilon = 1e-13);
        assert_relative_eq!(c.normalized_force(toe + 1e-12), 0.33, epsilon = 1e-10);
        let toe_slope = 0.33 / (3f64.exp() - 1.0) * 3.0 / c.toe_strain * 3f64.exp();
        assert_relative_eq!(toe_slope, c.linear_stiffness, max_relative = 1e-12);
        assert_relative_eq!(c.normalized_force(1.04), 1.0, epsilon = 1e-14);
        for l in [0.2, 0.2001, 0.203, 0.206, 0.21] {
            assert_relative_eq!(t.length_at_force(t.force(l)), l, epsilon = 1e-15);
        }
        assert!(t.length_at_force(-1.0).is_nan());
    }
}

/// `Thelen2003Muscle`'s fibre as a fascicle force model: F̂ = ã F̂_a(l̂)
/// f(v̂, ã) + F̂_p(l̂), with the Gaussian active curve, [`ThelenPassiveForceLength`],
/// [`ThelenForceVelocity`] and the activation clamped to ã ∈ [a_min, 1]
/// as OpenSim clamps it (a_min = `minimum_activation`, 0.01). The force-velocity
/// multiplier depends on activation, so this is a [`FascicleForce`](crate::muscle::FascicleForce)
/// of its own rather than a [`OneElementMuscle`](crate::muscle::OneElementMuscle);
/// it drops into every function that takes one (trials, geometry, and the
/// musculotendon units through [`Fascicle`](crate::musculotendon::Fascicle)).
///
/// # Example
/// ```
/// use musculotendon::muscle::{FascicleForce, MuscleParameters};
/// use musculotendon::opensim::ThelenFiber;
/// let fiber = ThelenFiber::opensim(MuscleParameters::from_optimal_fiber_length(1000.0f64, 0.1)?);
/// // Isometric at l₀ and full activation: F_max (the passive curve is 0 at l₀).
/// assert!((fiber.normalized_fascicle_force(1.0, 0.0, 1.0) - 1.0).abs() < 1e-15);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThelenFiber<T> {
    parameters: crate::muscle::MuscleParameters<T>,
    active_force_length: crate::force_length::GaussianForceLength<T>,
    passive_force_length: ThelenPassiveForceLength<T>,
    force_velocity: ThelenForceVelocity<T>,
    minimum_activation: T,
}

impl<T: Float> ThelenFiber<T> {
    /// The fibre of F_max and l₀ (`parameters`, l₀ the optimal fibre length)
    /// with the given curves and minimum activation a_min.
    ///
    /// # Errors
    /// a_min outside [0, 1).
    pub fn new(
        parameters: crate::muscle::MuscleParameters<T>,
        active_force_length: crate::force_length::GaussianForceLength<T>,
        passive_force_length: ThelenPassiveForceLength<T>,
        force_velocity: ThelenForceVelocity<T>,
        minimum_activation: T,
    ) -> Result<Self> {
        check_parameter("minimum_activation", minimum_activation, "in [0, 1)", |a| {
            a >= T::zero() && a < T::one()
        })?;
        Ok(Self { parameters, active_force_length, passive_force_length, force_velocity, minimum_activation })
    }

    /// OpenSim's defaults: γ = 0.45, ε₀ = 0.6, k_PE = 5, A_f = 0.25, f_len = 1.4,
    /// θ = 0.95, v_max = 10 l₀/s, a_min = 0.01.
    pub fn opensim(parameters: crate::muscle::MuscleParameters<T>) -> Self {
        Self {
            parameters,
            active_force_length: crate::force_length::GaussianForceLength::thelen2003(),
            passive_force_length: ThelenPassiveForceLength::default(),
            force_velocity: ThelenForceVelocity::default(),
            minimum_activation: lit(0.01),
        }
    }

    /// The force-velocity relation.
    pub fn force_velocity(&self) -> &ThelenForceVelocity<T> {
        &self.force_velocity
    }

    /// The passive curve.
    pub fn passive_force_length(&self) -> &ThelenPassiveForceLength<T> {
        &self.passive_force_length
    }

    /// The active curve.
    pub fn active_force_length(&self) -> &crate::force_length::GaussianForceLength<T> {
        &self.active_force_length
    }

    /// a_min.
    pub fn minimum_activation(&self) -> T {
        self.minimum_activation
    }

    /// The normalised fibre velocity v̂ (l₀/s) at which the fibre at
    /// normalised length `normalized_length` and activation `activation`
    /// carries normalised fibre force `normalized_fiber_force` (OpenSim's
    /// `calcFiberVelocityInfo`: `calcdlceN` at ã F̂_a f = F̂ − F̂_p, times v_max).
    #[inline]
    pub fn velocity_carrying(&self, normalized_length: T, normalized_fiber_force: T, activation: T) -> T {
        let a = activation.max(self.minimum_activation).min(T::one());
        let fal = self.active_force_length.force(normalized_length);
        let active = normalized_fiber_force - self.passive_force_length.force(normalized_length);
        self.force_velocity.velocity(a, fal, active) * self.force_velocity.max_contraction_velocity()
    }
}

impl<T: Float> crate::muscle::Scaled<T> for ThelenFiber<T> {
    #[inline]
    fn parameters(&self) -> &crate::muscle::MuscleParameters<T> {
        &self.parameters
    }
}

impl<T: Float> crate::muscle::FascicleForce<T> for ThelenFiber<T> {
    #[inline]
    fn normalized_fascicle_force(&self, normalized_length: T, normalized_velocity: T, activation: T) -> T {
        let a = activation.max(self.minimum_activation).min(T::one());
        a * self.active_force_length.force(normalized_length)
            * self.force_velocity.force(normalized_velocity, a)
            + self.passive_force_length.force(normalized_length)
    }

    fn force_parts(
        &self,
        normalized_length: T,
        normalized_velocity: T,
        activation: T,
    ) -> Option<crate::muscle::FiberForceParts<T>> {
        let a = activation.max(self.minimum_activation).min(T::one());
        Some(crate::muscle::FiberForceParts {
            activation: a,
            active_force_length_multiplier: self.active_force_length.force(normalized_length),
            force_velocity_multiplier: self.force_velocity.force(normalized_velocity, a),
            passive_force_multiplier: self.passive_force_length.force(normalized_length),
            damping: T::zero(),
        })
    }
}

crate::persist::serde_via_constructor!(
    ThelenPassiveForceLength { strain_at_one_norm_force: T, shape_factor: T },
    |s| Record { strain_at_one_norm_force: s.strain_at_one_norm_force, shape_factor: s.shape_factor },
    |r| ThelenPassiveForceLength::new(r.strain_at_one_norm_force, r.shape_factor),
);

crate::persist::serde_via_constructor!(
    ThelenTendonCurve { strain_at_one_norm_force: T },
    |s| Record { strain_at_one_norm_force: s.strain_at_one_norm_force },
    |r| ThelenTendonCurve::new(r.strain_at_one_norm_force),
);

crate::persist::serde_via_constructor!(
    ThelenForceVelocity { af: T, flen: T, threshold: T, max_contraction_velocity: T },
    |s| Record {
        af: s.af,
        flen: s.flen,
        threshold: s.threshold,
        max_contraction_velocity: s.max_contraction_velocity
    },
    |r| ThelenForceVelocity::new(r.af, r.flen, r.threshold, r.max_contraction_velocity),
);

crate::persist::serde_via_constructor!(
    ThelenFiber {
        parameters: crate::muscle::MuscleParameters<T>,
        active_force_length: crate::force_length::GaussianForceLength<T>,
        passive_force_length: ThelenPassiveForceLength<T>,
        force_velocity: ThelenForceVelocity<T>,
        minimum_activation: T,
    },
    |s| Record {
        parameters: s.parameters,
        active_force_length: s.active_force_length,
        passive_force_length: s.passive_force_length,
        force_velocity: s.force_velocity,
        minimum_activation: s.minimum_activation,
    },
    |r| ThelenFiber::new(r.parameters, r.active_force_length, r.passive_force_length, r.force_velocity, r.minimum_activation),
);
