//! The geometric models of thesis 4.2.3 (Figure 4-2) and fixed pennation.

use super::solver::solve_eq_4_12;
use super::{Geometry, InitialState, StepProblem, StepSolution};
use crate::error::Result;
use crate::num::lit;
use crate::series::{check_input, check_parameter};
use num_traits::Float;

/// Lowest shape factor n accepted by [`ConstantVolume`]: −1 (the fascicle narrows
/// while it thickens twice as fast as it shortens). The thesis explores −0.2 to 1.
pub const MIN_SHAPE_FACTOR: f64 = -1.0;

/// Highest shape factor n accepted by [`ConstantVolume`]: 1 (all bulging in width,
/// thickness constant). Above 1 the thickness would shrink as the fascicle
/// shortens, and Eq. 4-12 may have no root or two.
pub const MAX_SHAPE_FACTOR: f64 = 1.0;

/// 1D model, constant thickness (Eq. 4-3): l_f sin β = l_f,i sin β_i, aponeurosis
/// length fixed at l_apo,i. The traditional Hill-model geometry (Zajac 1989;
/// OpenSim's fixed-width pennation model). Closed form:
///
/// l_f = sqrt((l_b − l_apo,i)² + t²), β = atan2(t, l_b − l_apo,i), t = l_f,i sin β_i.
///
/// Gearing v_b/v_f = 1/cos β ≥ 1. Independent of force.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConstantThickness;

impl<T: Float> Geometry<T> for ConstantThickness {
    #[inline]
    fn solve(&self, problem: &StepProblem<'_, T>) -> Result<StepSolution<T>> {
        let d = super::solver::span(problem, problem.initial.aponeurosis_length())?;
        let t = problem.initial.thickness();
        // d > 0 (checked) and both are lengths of centimetres: no overflow, so the
        // plain forms are exact enough and cheaper than hypot/atan2 (the angle
        // inline, within 2 ulp of atan2's).
        Ok(StepSolution {
            fascicle_length: (d * d + t * t).sqrt(),
            pennation: crate::num::atan_of_ratio(t, d),
            iterations: 0,
            residual: T::zero(),
            normalized_fascicle_force: None,
        })
    }
}

impl<T: Float> super::ForceFree<T> for ConstantThickness {}

/// Pennation from fascicle length under constant thickness (Eq. 4-3):
/// sin β = t / l_f. With t = l_opt sin β_opt this is OpenSim's
/// `MuscleFixedWidthPennationModel`.
///
/// # Errors
/// `thickness` not finite or ≤ 0; `fascicle_length` not finite or not longer than the thickness.
///
/// # Example
/// ```
/// use musculotendon::geometry::constant_thickness_pennation;
/// // Thickness 17.1 mm, fascicle 50 mm: β = asin(0.342) = 20°.
/// let beta = constant_thickness_pennation(0.05 * 20f64.to_radians().sin(), 0.05)?;
/// assert!((beta.to_degrees() - 20.0).abs() < 1e-12);
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn constant_thickness_pennation<T: Float>(thickness: T, fascicle_length: T) -> Result<T> {
    check_input("thickness", thickness, "finite and > 0 m", |t| t > T::zero())?;
    check_input("fascicle_length", fascicle_length, "finite and longer than the thickness", |l| {
        l > thickness
    })?;
    Ok((thickness / fascicle_length).asin())
}

/// 2D model, constant area with a stretchy aponeurosis (Eq. 4-4 to 4-7): the
/// muscle is a panel between two parallel aponeuroses whose area
/// l_f sin β l_apo stays constant, and the aponeurosis stretches with the fascicle
/// force along the line of action, l_apo/l_apo,i = 1 + C_apo F̂_f cos β.
///
/// `compliance` C_apo is the aponeurosis strain at F̂_f = 1 (the thesis varies it
/// from 0 to 0.15). With C_apo = 0 the model is the 1D model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantArea<T> {
    compliance: T,
}

impl<T: Float> ConstantArea<T> {
    /// A 2D model with aponeurosis compliance C_apo ≥ 0.
    ///
    /// # Errors
    /// C_apo negative or not finite.
    pub fn new(compliance: T) -> Result<Self> {
        check_compliance(compliance)?;
        Ok(Self { compliance })
    }

    /// C_apo.
    pub fn compliance(&self) -> T {
        self.compliance
    }
}

impl<T: Float> Geometry<T> for ConstantArea<T> {
    #[inline]
    fn solve(&self, problem: &StepProblem<'_, T>) -> Result<StepSolution<T>> {
        solve_eq_4_12(problem, self.compliance, T::zero())
    }
}

/// 3D model, constant fascicle volume (Eq. 4-8 to 4-12): fascicles bulge in
/// thickness and width as they shorten, keeping
/// (l_f/l_f,i)(l_ft/l_ft,i)(l_fw/l_fw,i) = 1, with the split set by the shape
/// factor n, (l_ft/l_ft,i)^n = (l_fw/l_fw,i)^(1−n); the aponeurosis stretches
/// as in the 2D model. Combined (Eq. 4-12):
///
/// sin β_i = (l_f/l_f,i)^(1−n) sin β (1 + C_apo F̂_f cos β)
///
/// n = 0: all bulging in thickness (the 2D model); n = 0.5: equal; n = 1: all in
/// width, and with C_apo = 0 pennation stays at β_i. Accepted range
/// [`MIN_SHAPE_FACTOR`] ≤ n ≤ [`MAX_SHAPE_FACTOR`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantVolume<T> {
    compliance: T,
    shape_factor: T,
}

impl<T: Float> ConstantVolume<T> {
    /// A 3D model with aponeurosis compliance C_apo ≥ 0 and shape factor n.
    ///
    /// # Errors
    /// C_apo negative or not finite; n outside [−1, 1] or not finite.
    pub fn new(compliance: T, shape_factor: T) -> Result<Self> {
        check_compliance(compliance)?;
        let (lo, hi) = (lit::<T>(MIN_SHAPE_FACTOR), lit::<T>(MAX_SHAPE_FACTOR));
        check_parameter("shape_factor", shape_factor, "in [−1, 1]", |n| n >= lo && n <= hi)?;
        Ok(Self { compliance, shape_factor })
    }

    /// C_apo.
    pub fn compliance(&self) -> T {
        self.compliance
    }

    /// n.
    pub fn shape_factor(&self) -> T {
        self.shape_factor
    }
}

impl<T: Float> Geometry<T> for ConstantVolume<T> {
    #[inline]
    fn solve(&self, problem: &StepProblem<'_, T>) -> Result<StepSolution<T>> {
        solve_eq_4_12(problem, self.compliance, self.shape_factor)
    }
}

/// Pennation fixed at its initial value β_i, aponeurosis length fixed:
/// l_f = (l_b − l_apo,i) / cos β_i. The limit n = 1, C_apo = 0 of the 3D model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FixedPennation;

impl<T: Float> Geometry<T> for FixedPennation {
    #[inline]
    fn solve(&self, problem: &StepProblem<'_, T>) -> Result<StepSolution<T>> {
        let d = super::solver::span(problem, problem.initial.aponeurosis_length())?;
        let initial: &InitialState<T> = problem.initial;
        Ok(StepSolution {
            fascicle_length: d / initial.cos_pennation(),
            pennation: initial.pennation(),
            iterations: 0,
            residual: T::zero(),
            normalized_fascicle_force: None,
        })
    }
}

impl<T: Float> super::ForceFree<T> for FixedPennation {}

fn check_compliance<T: Float>(compliance: T) -> Result<()> {
    check_parameter("compliance", compliance, "finite and ≥ 0", |c| c >= T::zero())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use crate::geometry::SolverSettings;
    use approx::assert_relative_eq;

    fn problem<'a>(
        initial: &'a InitialState<f64>,
        belly_length: f64,
        force: &'a dyn Fn(f64) -> f64,
        settings: &'a SolverSettings<f64>,
    ) -> StepProblem<'a, f64> {
        StepProblem {
            sample: 3,
            initial,
            belly_length,
            fascicle_force: force,
            warm_start: initial.fascicle_length(),
            search_step: 0.0,
            settings,
        }
    }

    #[test]
    fn one_d_closed_form_by_hand() {
        // l_f,i = 50 mm, β_i = 20°, l_b,i = 240 mm; belly shortens by 5 mm.
        let init = InitialState::new(0.05, 20f64.to_radians(), 0.24).unwrap();
        let settings = SolverSettings::default();
        let zero = |_: f64| 0.0;
        let s = ConstantThickness.solve(&problem(&init, 0.235, &zero, &settings)).unwrap();
        let d = 0.235 - init.aponeurosis_length();
        let t = 0.05 * 20f64.to_radians().sin();
        assert_relative_eq!(s.fascicle_length, (d * d + t * t).sqrt(), epsilon = 1e-15);
        assert_relative_eq!(s.fascicle_length * s.pennation.sin(), t, epsilon = 1e-15);
        // Belly shortening shortens the fascicle and raises pennation (corrected Eq. 4-2).
        assert!(s.fascicle_length < 0.05 && s.pennation > 20f64.to_radians());
    }

    #[test]
    fn infeasible_belly_names_the_sample() {
        let init = InitialState::new(0.05, 20f64.to_radians(), 0.24).unwrap();
        let settings = SolverSettings::default();
        let zero = |_: f64| 0.0;
        let short = init.aponeurosis_length() * 0.99;
        for g in [
            &ConstantThickness as &dyn Geometry<f64>,
            &ConstantVolume::new(0.05, 0.5).unwrap(),
            &FixedPennation,
        ] {
            assert!(matches!(
                g.solve(&problem(&init, short, &zero, &settings)),
                Err(Error::InfeasibleGeometry { sample: 3, .. })
            ));
        }
    }

    #[test]
    fn parameter_rejections() {
        assert!(matches!(
            ConstantArea::new(-0.01f64),
            Err(Error::InvalidParameter { name: "compliance", .. })
        ));
        assert!(matches!(
            ConstantVolume::new(0.05f64, 1.01),
            Err(Error::InvalidParameter { name: "shape_factor", .. })
        ));
        assert!(matches!(
            ConstantVolume::new(0.05f64, -1.5),
            Err(Error::InvalidParameter { name: "shape_factor", .. })
        ));
        assert!(matches!(
            ConstantVolume::new(f64::NAN, 0.5),
            Err(Error::InvalidParameter { name: "compliance", .. })
        ));
        assert!(matches!(
            constant_thickness_pennation(0.02f64, 0.019),
            Err(Error::InvalidInput { name: "fascicle_length", .. })
        ));
        assert!(matches!(
            constant_thickness_pennation(0.0f64, 0.05),
            Err(Error::InvalidInput { name: "thickness", .. })
        ));
    }
}

crate::persist::serde_via_constructor!(
    ConstantArea { compliance: T },
    |s| Record { compliance: s.compliance },
    |r| ConstantArea::new(r.compliance),
);

crate::persist::serde_via_constructor!(
    ConstantVolume { compliance: T, shape_factor: T },
    |s| Record { compliance: s.compliance, shape_factor: s.shape_factor },
    |r| ConstantVolume::new(r.compliance, r.shape_factor),
);
