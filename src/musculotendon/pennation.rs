//! Pennation models of a musculotendon unit: how the fibre sits in the
//! muscle length along the tendon.
//!
//! The muscle length along the tendon is l_M = l_MTU − l_T: for OpenSim's
//! models the fibre's projection l_f cos β, for the thesis's geometries the
//! belly length l_b = l_apo + l_f cos β (Eq. 4-2, corrected), whose aponeurosis
//! stretches with the force along the line of action (Eq. 4-5/4-6). In a unit
//! at equilibrium that force is the tendon force, f = F_T / F_max = F̂_f cos β,
//! so every model here gives the fibre from (l_M, f) without a solve of its own
//! (the 3D model with a general shape factor n excepted; see [`ThesisPennation`]).

use crate::error::Result;
use crate::geometry::{ConstantArea, ConstantVolume, InitialState};
use crate::num::{half_pi, lit};
use crate::roots::{SolverSettings, find_root};
use crate::series::check_parameter;
use num_traits::Float;

/// A fibre's configuration in its unit: length and pennation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FiberConfiguration<T> {
    /// Fibre length l_f, in m.
    pub fiber_length: T,
    /// cos β.
    pub cos_pennation: T,
    /// sin β (kept beside cos β: at small angles β from cos β alone loses digits).
    pub sin_pennation: T,
    /// Muscle length along the tendon l_M = l_MTU − l_T, in m.
    pub muscle_length: T,
}

/// How a fibre sits in the muscle length along the tendon, l_M = l_MTU − l_T.
///
/// `line_force` is the normalised force along the line of action,
/// f = F_max⁻¹ × tendon force (= F̂_f cos β at equilibrium); only the thesis's
/// force-coupled geometries read it. Object-safe.
///
/// # Implementing it
/// The models here cover OpenSim's and the thesis's; a model of one's own
/// states the two maps and the fibre velocity at constant force. A fibre at a
/// fixed pennation of 30°:
/// ```
/// use musculotendon::musculotendon::{FiberConfiguration, PennationModel};
/// struct Fixed30;
/// impl PennationModel<f64> for Fixed30 {
///     fn fiber(&self, l_m: f64, _f: f64) -> Option<FiberConfiguration<f64>> {
///         let c = 30f64.to_radians().cos();
///         (l_m > 0.0).then(|| FiberConfiguration { fiber_length: l_m / c, cos_pennation: c, sin_pennation: 0.5, muscle_length: l_m })
///     }
///     fn configuration(&self, l_f: f64, _f: f64) -> Option<FiberConfiguration<f64>> {
///         let c = 30f64.to_radians().cos();
///         (l_f > 0.0).then(|| FiberConfiguration { fiber_length: l_f, cos_pennation: c, sin_pennation: 0.5, muscle_length: l_f * c })
///     }
///     fn fiber_velocity(&self, v_m: f64, c: &FiberConfiguration<f64>) -> f64 { v_m / c.cos_pennation }
///     fn is_force_coupled(&self) -> bool { false }
/// }
/// let fibre = Fixed30.fiber(0.05, 0.0).unwrap();
/// assert!((fibre.fiber_length * fibre.cos_pennation - 0.05).abs() < 1e-15);
/// ```
pub trait PennationModel<T: Float> {
    /// The fibre at muscle length along the tendon `muscle_length` (m) and line
    /// force `line_force`; `None` where no configuration exists (the fibre would
    /// reach a pennation of π/2, or l_M ≤ 0).
    fn fiber(&self, muscle_length: T, line_force: T) -> Option<FiberConfiguration<T>>;

    /// The configuration of a fibre of length `fiber_length` (m) at line force
    /// `line_force`: the inverse of [`fiber`](Self::fiber); `None` where none exists.
    fn configuration(&self, fiber_length: T, line_force: T) -> Option<FiberConfiguration<T>>;

    /// The fibre velocity (m/s) when the muscle length along the tendon changes
    /// at `muscle_velocity` (m/s) at constant line force: dl_f/dl_M × v_M.
    fn fiber_velocity(&self, muscle_velocity: T, configuration: &FiberConfiguration<T>) -> T;

    /// Whether [`fiber`](Self::fiber) depends on the line force (the thesis's
    /// stretchy aponeurosis). A unit with a rigid tendon and an uncoupled model
    /// needs no solve at all.
    fn is_force_coupled(&self) -> bool;
}

crate::forward::forward_to_pointee!(PennationModel {
    fn fiber(&self, muscle_length: T, line_force: T) -> Option<FiberConfiguration<T>>;
    fn configuration(&self, fiber_length: T, line_force: T) -> Option<FiberConfiguration<T>>;
    fn fiber_velocity(&self, muscle_velocity: T, configuration: &FiberConfiguration<T>) -> T;
    fn is_force_coupled(&self) -> bool;
});

/// A pennation model with no force coupling: what the explicit (state-space)
/// form of a unit needs, where the fibre follows the tendon force's derivative
/// through the muscle velocity alone.
pub trait UncoupledPennation<T: Float>: PennationModel<T> {}

/// No pennation: the fibre lies along the tendon, l_f = l_M, β = 0
/// (OpenSim's "rigid" pennation, a fixed-width model of zero width).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Unpennated;

impl<T: Float> PennationModel<T> for Unpennated {
    #[inline]
    fn fiber(&self, muscle_length: T, _line_force: T) -> Option<FiberConfiguration<T>> {
        (muscle_length > T::zero()).then_some(FiberConfiguration {
            fiber_length: muscle_length,
            cos_pennation: T::one(),
            sin_pennation: T::zero(),
            muscle_length,
        })
    }
    #[inline]
    fn configuration(&self, fiber_length: T, line_force: T) -> Option<FiberConfiguration<T>> {
        self.fiber(fiber_length, line_force)
    }
    #[inline]
    fn fiber_velocity(&self, muscle_velocity: T, _configuration: &FiberConfiguration<T>) -> T {
        muscle_velocity
    }
    fn is_force_coupled(&self) -> bool {
        false
    }
}

impl<T: Float> UncoupledPennation<T> for Unpennated {}

/// OpenSim's `MuscleFixedWidthPennationModel`, the thesis's constant-thickness
/// model without an aponeurosis (Eq. 4-3): l_f sin β = h with the width
/// h = l_opt sin β_opt, so l_f = √(l_M² + h²) and cos β = l_M / l_f.
///
/// OpenSim clamps the fibre at its `maximum_pennation_angle`; this model has
/// no state for l_M ≤ 0 (β = π/2) and lets the unit's solver report it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedWidth<T> {
    width: T,
    width_squared: T,
}

impl<T: Float> FixedWidth<T> {
    /// A fixed width h (m, ≥ 0; 0 is [`Unpennated`]).
    ///
    /// # Errors
    /// h negative or not finite.
    pub fn new(width: T) -> Result<Self> {
        check_parameter("width", width, "finite and ≥ 0 m", |h| h >= T::zero())?;
        Ok(Self { width, width_squared: width * width })
    }

    /// OpenSim's parametrisation: h = l_opt sin β_opt from the optimal fibre
    /// length (m) and the pennation at optimal length (rad, in [0, π/2)).
    ///
    /// # Errors
    /// l_opt not finite or ≤ 0; β_opt outside [0, π/2).
    pub fn at_optimal(optimal_fiber_length: T, pennation_at_optimal: T) -> Result<Self> {
        crate::series::check_positive_parameter("optimal_fiber_length", optimal_fiber_length)?;
        check_parameter("pennation_angle_at_optimal", pennation_at_optimal, "in [0, π/2) rad", |b| {
            b >= T::zero() && b < half_pi()
        })?;
        Self::new(optimal_fiber_length * pennation_at_optimal.sin())
    }

    /// The width h, in m.
    pub fn width(&self) -> T {
        self.width
    }
}

impl<T: Float> PennationModel<T> for FixedWidth<T> {
    #[inline]
    fn fiber(&self, muscle_length: T, _line_force: T) -> Option<FiberConfiguration<T>> {
        let fits = muscle_length > T::zero();
        if !fits {
            return None;
        }
        let fiber_length = (muscle_length * muscle_length + self.width_squared).sqrt();
        Some(FiberConfiguration {
            fiber_length,
            cos_pennation: muscle_length / fiber_length,
            sin_pennation: self.width / fiber_length,
            muscle_length,
        })
    }
    #[inline]
    fn configuration(&self, fiber_length: T, _line_force: T) -> Option<FiberConfiguration<T>> {
        let fits = fiber_length > self.width;
        if !fits {
            return None;
        }
        let muscle_length = (fiber_length * fiber_length - self.width_squared).sqrt();
        Some(FiberConfiguration {
            fiber_length,
            cos_pennation: muscle_length / fiber_length,
            sin_pennation: self.width / fiber_length,
            muscle_length,
        })
    }
    /// v_f = v_M cos β (d(l_f cos β)/dt = v_f / cos β).
    #[inline]
    fn fiber_velocity(&self, muscle_velocity: T, configuration: &FiberConfiguration<T>) -> T {
        muscle_velocity * configuration.cos_pennation
    }
    fn is_force_coupled(&self) -> bool {
        false
    }
}

impl<T: Float> UncoupledPennation<T> for FixedWidth<T> {}

/// The thesis's geometries as a unit's pennation model (chapter 4): the
/// aponeurosis, unloaded length l_apo at the reference state, stretches with
/// the line force, l_apo (1 + C_apo f) (Eq. 4-5/4-6, with F̂_f cos β = f); the
/// fibre bulges with shape factor n (Eq. 4-12):
///
/// sin β_r = (l_f / l_f,r)^(1−n) sin β (1 + C_apo f),  l_M = l_apo (1 + C_apo f) + l_f cos β.
///
/// The reference state (l_f,r, β_r, l_M,r) is unloaded: the aponeurosis is
/// l_M,r − l_f,r cos β_r at zero force. With C_apo = 0 and n = 0 this is the
/// 1D constant-thickness model (OpenSim's fixed width plus a rigid
/// aponeurosis); n = 0 is the 2D constant-area model, n ∈ [−1, 1] the 3D
/// constant-volume model.
///
/// The fibre at (l_M, f) is in closed form for n = 0, ½ and 1; for other n,
/// l_f² solves a monotone equation, (l_f²/l_f,r²)^(1−n) (1 − d²/l_f²) = q²
/// (d = l_f cos β, q = sin β_r / (1 + C_apo f)), by the crate's root finder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThesisPennation<T> {
    compliance: T,
    shape_factor: T,
    reference_fiber_length: T,
    sin_reference: T,
    aponeurosis_length: T,
}

impl<T: Float> ThesisPennation<T> {
    /// The 1D model (Eq. 4-3): constant thickness, rigid aponeurosis.
    pub fn constant_thickness(reference: &InitialState<T>) -> Self {
        Self::from_parts(T::zero(), T::zero(), reference)
    }

    /// The 2D model (Eq. 4-4 to 4-7) with `geometry`'s C_apo.
    pub fn constant_area(geometry: &ConstantArea<T>, reference: &InitialState<T>) -> Self {
        Self::from_parts(geometry.compliance(), T::zero(), reference)
    }

    /// The 3D model (Eq. 4-8 to 4-12) with `geometry`'s C_apo and n.
    pub fn constant_volume(geometry: &ConstantVolume<T>, reference: &InitialState<T>) -> Self {
        Self::from_parts(geometry.compliance(), geometry.shape_factor(), reference)
    }

    fn from_parts(compliance: T, shape_factor: T, reference: &InitialState<T>) -> Self {
        Self {
            compliance,
            shape_factor,
            reference_fiber_length: reference.fascicle_length(),
            sin_reference: reference.sin_pennation(),
            aponeurosis_length: reference.aponeurosis_length(),
        }
    }

    /// C_apo.
    pub fn compliance(&self) -> T {
        self.compliance
    }

    /// n.
    pub fn shape_factor(&self) -> T {
        self.shape_factor
    }

    /// The unloaded aponeurosis length l_apo, in m.
    pub fn aponeurosis_length(&self) -> T {
        self.aponeurosis_length
    }

    /// (l_f/l_f,r)^(1−n).
    #[inline]
    fn stretch(&self, fiber_length: T) -> T {
        let g = T::one() - self.shape_factor;
        if g == T::one() {
            fiber_length / self.reference_fiber_length
        } else if g == T::zero() {
            T::one()
        } else {
            (g * (fiber_length / self.reference_fiber_length).ln()).exp()
        }
    }
}

impl<T: Float> PennationModel<T> for ThesisPennation<T> {
    fn fiber(&self, muscle_length: T, line_force: T) -> Option<FiberConfiguration<T>> {
        let load = T::one() + self.compliance * line_force;
        let span = muscle_length - self.aponeurosis_length * load;
        if !(span > T::zero() && load > T::zero() && span.is_finite()) {
            return None;
        }
        let q = self.sin_reference / load;
        let r = self.reference_fiber_length;
        let n = self.shape_factor;
        let fiber_length = if n == T::zero() {
            // l_f sin β = q l_f,r: the thickness.
            let t = q * r;
            (span * span + t * t).sqrt()
        } else if n == T::one() {
            // sin β = q.
            let fits = q < T::one();
            if !fits {
                return None;
            }
            span / (T::one() - q * q).sqrt()
        } else if n == lit(0.5) {
            // l_f² − q² l_f,r l_f − d² = 0.
            let b = q * q * r;
            (b + (b * b + lit::<T>(4.0) * span * span).sqrt()) * lit(0.5)
        } else {
            // (x/l_f,r²)^(1−n) (1 − d²/x) = q² in x = l_f², increasing from −q² at x = d².
            let (d2, r2, q2, g) = (span * span, r * r, q * q, T::one() - n);
            let residual = |x: T| (g * (x / r2).ln()).exp() * (T::one() - d2 / x) - q2;
            let thickness = q * r;
            let guess = d2 + thickness * thickness;
            let root = find_root(
                residual,
                &crate::roots::Search {
                    step: guess * lit(1e-3),
                    floor: d2,
                    scale: guess,
                    ..crate::roots::Search::new(guess)
                },
                &SolverSettings::default(),
                |_, _, _| false,
            )
            .ok()?;
            root.x.sqrt()
        };
        let sin_pennation = if n == T::one() { q } else { q / self.stretch(fiber_length) };
        Some(FiberConfiguration {
            fiber_length,
            cos_pennation: span / fiber_length,
            sin_pennation,
            muscle_length,
        })
    }

    fn configuration(&self, fiber_length: T, line_force: T) -> Option<FiberConfiguration<T>> {
        let load = T::one() + self.compliance * line_force;
        if !(fiber_length > T::zero() && load > T::zero()) {
            return None;
        }
        let sin = self.sin_reference / (load * self.stretch(fiber_length));
        if !(sin < T::one() && sin >= T::zero()) {
            return None;
        }
        let cos = (T::one() - sin * sin).sqrt();
        let muscle_length = self.aponeurosis_length * load + fiber_length * cos;
        Some(FiberConfiguration { fiber_length, cos_pennation: cos, sin_pennation: sin, muscle_length })
    }

    /// At constant force the aponeurosis is fixed and d = l_f cos β with
    /// sin β ∝ l_f^(n−1): dd/dl_f = (cos²β + (1 − n) sin²β)/cos β, so
    /// v_f = v_M cos β / (cos²β + (1 − n) sin²β).
    fn fiber_velocity(&self, muscle_velocity: T, configuration: &FiberConfiguration<T>) -> T {
        let cos = configuration.cos_pennation;
        let sin2 = configuration.sin_pennation * configuration.sin_pennation;
        muscle_velocity * cos / (cos * cos + (T::one() - self.shape_factor) * sin2)
    }

    fn is_force_coupled(&self) -> bool {
        self.compliance != T::zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn reference() -> InitialState<f64> {
        InitialState::new(0.05, 20f64.to_radians(), 0.25).unwrap()
    }

    #[test]
    fn fixed_width_by_hand() {
        // l_opt = 50 mm at 20°: h = 17.101 mm; l_M = 40 mm → l_f = √(40² + 17.101²) mm.
        let p = FixedWidth::at_optimal(0.05, 20f64.to_radians()).unwrap();
        let h = 0.05 * 20f64.to_radians().sin();
        let c = p.fiber(0.04, 0.0).unwrap();
        assert_relative_eq!(c.fiber_length, (0.04f64 * 0.04 + h * h).sqrt(), max_relative = 1e-15);
        assert_relative_eq!(c.fiber_length * (1.0 - c.cos_pennation.powi(2)).sqrt(), h, max_relative = 1e-14);
        let back = p.configuration(c.fiber_length, 0.0).unwrap();
        assert_relative_eq!(back.muscle_length, 0.04, max_relative = 1e-14);
        assert!(p.fiber(0.0, 0.0).is_none() && p.configuration(h, 0.0).is_none());
        assert!(FixedWidth::at_optimal(0.05f64, std::f64::consts::FRAC_PI_2).is_err());
        assert!(FixedWidth::new(-1e-3f64).is_err());
    }

    /// Every shape factor: `fiber` and `configuration` are inverse, the
    /// configuration satisfies Eq. 4-12 with the line force, and the reference
    /// state is a configuration at zero force.
    #[test]
    fn thesis_geometry_inverts_and_satisfies_eq_4_12() {
        let r = reference();
        for n in [-1.0, -0.2, 0.0, 0.3, 0.5, 0.8, 1.0] {
            let p = ThesisPennation::constant_volume(&ConstantVolume::new(0.08, n).unwrap(), &r);
            let at_ref = p.fiber(0.25, 0.0).unwrap();
            assert_relative_eq!(at_ref.fiber_length, 0.05, max_relative = 1e-12);
            for (l_m, f) in [(0.245, 0.3), (0.252, 0.0), (0.24, 0.9), (0.249, 0.05)] {
                let c = p.fiber(l_m, f).unwrap();
                let sin = (1.0 - c.cos_pennation.powi(2)).sqrt();
                let lhs = (c.fiber_length / 0.05).powf(1.0 - n) * sin * (1.0 + 0.08 * f);
                assert_relative_eq!(lhs, r.sin_pennation(), max_relative = 1e-11);
                let back = p.configuration(c.fiber_length, f).unwrap();
                assert_relative_eq!(back.muscle_length, l_m, max_relative = 1e-12);
            }
        }
    }

    /// The fibre velocity at constant force against a difference of `fiber`.
    #[test]
    fn fiber_velocity_is_the_derivative_at_constant_force() {
        let r = reference();
        let models: [Box<dyn PennationModel<f64>>; 4] = [
            Box::new(Unpennated),
            Box::new(FixedWidth::at_optimal(0.05, 0.4).unwrap()),
            Box::new(ThesisPennation::constant_volume(&ConstantVolume::new(0.05, 0.3).unwrap(), &r)),
            Box::new(ThesisPennation::constant_thickness(&r)),
        ];
        for p in &models {
            let (l_m, f, h) = (0.247, 0.4, 1e-7);
            let c = p.fiber(l_m, f).unwrap();
            let numeric = (p.fiber(l_m + h, f).unwrap().fiber_length
                - p.fiber(l_m - h, f).unwrap().fiber_length)
                / (2.0 * h);
            assert_relative_eq!(p.fiber_velocity(1.0, &c), numeric, max_relative = 1e-6);
        }
    }
}

crate::persist::serde_via_constructor!(FixedWidth { width: T }, |s| Record { width: s.width }, |r| {
    FixedWidth::new(r.width)
},);

crate::persist::serde_via_constructor!(
    ThesisPennation {
        compliance: T,
        shape_factor: T,
        reference_fiber_length: T,
        reference_pennation: T,
        reference_belly_length: T,
    },
    |s| Record {
        compliance: s.compliance,
        shape_factor: s.shape_factor,
        reference_fiber_length: s.reference_fiber_length,
        reference_pennation: s.sin_reference.asin(),
        reference_belly_length: s.aponeurosis_length
            + s.reference_fiber_length * (T::one() - s.sin_reference * s.sin_reference).sqrt(),
    },
    |r| {
        let reference =
            InitialState::new(r.reference_fiber_length, r.reference_pennation, r.reference_belly_length);
        reference.and_then(|reference| {
            Ok(ThesisPennation::constant_volume(
                &ConstantVolume::new(r.compliance, r.shape_factor)?,
                &reference,
            ))
        })
    },
);
