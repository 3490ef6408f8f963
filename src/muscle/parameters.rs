//! Muscle-level parameters (thesis 3.2.1, Eq. 3-3).

use crate::error::Result;
use crate::num::lit;
use crate::series::check_positive_parameter;
use num_traits::Float;

/// Maximum isometric muscle stress σ0 the thesis uses: 225 kPa (Eq. 3-3), in Pa.
pub const THESIS_SPECIFIC_TENSION: f64 = 225_000.0;

/// What a muscle's normalising length l_0 is.
///
/// The thesis normalises fascicle length and velocity by the fascicle slack length (its v0 is
/// in those units, 3.2.1); OpenSim, MuJoCo and most Hill models normalise by the optimal fibre
/// length, where the active force-length curve peaks. The two differ by several per cent of
/// l_0, so the parameters record which one was given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum NormalizingLength {
    /// The thesis's l_{0,f}: the fascicle length at tendon slack length (3.2.1).
    FascicleSlack,
    /// The optimal fibre length l_f,opt (Eq. 3-3; OpenSim's `optimal_fiber_length`).
    OptimalFiber,
}

/// The two numbers that scale a normalised Hill model to a particular muscle.
///
/// - F_max (N) scales normalised fascicle force to muscle force (Eq. 3-1, 3-2);
/// - the normalising length l_0 (m) normalises fascicle length and velocity, and is either a
///   fascicle slack length (the thesis, 3.2.1) or an optimal fibre length (OpenSim): the
///   constructors are named for which ([`from_fascicle_slack_length`](Self::from_fascicle_slack_length),
///   [`from_optimal_fiber_length`](Self::from_optimal_fiber_length)), and
///   [`normalizing_length_kind`](Self::normalizing_length_kind) says which it was.
///
/// # Example
/// ```
/// use musculotendon::muscle::{MuscleParameters, NormalizingLength};
/// // Eq. 3-3: F_max = V / l_opt · σ0; 100 cm³ over 5 cm at 225 kPa = 450 N.
/// let p = MuscleParameters::from_volume(1e-4, 0.05)?;
/// assert!((p.max_isometric_force() - 450.0f64).abs() < 1e-9);
/// assert_eq!(p.normalizing_length_kind(), NormalizingLength::OptimalFiber);
/// // Normalise by a fascicle slack length of 52 mm instead, as the thesis does.
/// let p = p.with_fascicle_slack_length(0.052)?;
/// assert_eq!(p.normalizing_length(), 0.052);
/// assert_eq!(p.normalizing_length_kind(), NormalizingLength::FascicleSlack);
/// # Ok::<(), musculotendon::Error>(())
/// ```
///
/// There is no constructor that leaves the kind unsaid:
/// ```compile_fail,E0599
/// use musculotendon::muscle::MuscleParameters;
/// let p = MuscleParameters::new(1179.0, 0.055);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleParameters<T> {
    max_isometric_force: T,
    normalizing_length: T,
    kind: NormalizingLength,
}

// (The domain limits live with the validators that apply them, below the models.)
pub use crate::series::{MAX_ISOMETRIC_FORCE, NORMALIZING_LENGTH_RANGE};

/// The longest normalised fascicle length the muscles' trial and state APIs
/// accept: 5 l_0. No fascicle stretches to five times its optimum (the curves'
/// physiological range ends near 2); a length in mm with l_0 in m gives about
/// 1000, and is an error, not a force of 10⁹ N.
pub const MAX_NORMALIZED_LENGTH: f64 = 5.0;

impl<T: Float> MuscleParameters<T> {
    /// From F_max (N) and a normalising length l_0 (m) of the given kind.
    ///
    /// # Errors
    /// F_max outside (0, 10⁶] N ([`MAX_ISOMETRIC_FORCE`]; no muscle is
    /// stronger, and forces then stay finite); l_0 outside
    /// [10⁻⁴, 10] m ([`NORMALIZING_LENGTH_RANGE`]: 0.1 mm to 10 m, so that
    /// an l_0 typed in mm, or F_max and l_0 swapped, is caught).
    pub fn with_kind(max_isometric_force: T, normalizing_length: T, kind: NormalizingLength) -> Result<Self> {
        crate::series::check_max_isometric_force("max_isometric_force", max_isometric_force)?;
        let name = match kind {
            NormalizingLength::FascicleSlack => "fascicle_slack_length",
            NormalizingLength::OptimalFiber => "optimal_fiber_length",
        };
        crate::series::check_length_parameter(name, normalizing_length)?;
        Ok(Self { max_isometric_force, normalizing_length, kind })
    }

    /// From F_max (N) and the fascicle slack length l_{0,f} (m), the thesis's normalising
    /// length (3.2.1; the thesis's muscles and v0 assume it).
    ///
    /// # Errors
    /// As [`with_kind`](Self::with_kind).
    pub fn from_fascicle_slack_length(max_isometric_force: T, fascicle_slack_length: T) -> Result<Self> {
        Self::with_kind(max_isometric_force, fascicle_slack_length, NormalizingLength::FascicleSlack)
    }

    /// From F_max (N) and the optimal fibre length l_f,opt (m), OpenSim's and MuJoCo's
    /// normalising length (their curves peak at l̃ = 1).
    ///
    /// # Errors
    /// As [`with_kind`](Self::with_kind).
    pub fn from_optimal_fiber_length(max_isometric_force: T, optimal_fiber_length: T) -> Result<Self> {
        Self::with_kind(max_isometric_force, optimal_fiber_length, NormalizingLength::OptimalFiber)
    }

    /// Eq. 3-3 with the thesis's σ0 = 225 kPa: F_max = (V_m / l_f,opt) σ0, from
    /// muscle volume V_m (m³) and optimal fibre length l_f,opt (m). The
    /// normalising length is l_f,opt; change it with
    /// [`with_fascicle_slack_length`](Self::with_fascicle_slack_length).
    ///
    /// # Errors
    /// Either argument not finite or ≤ 0.
    pub fn from_volume(volume: T, optimal_fiber_length: T) -> Result<Self> {
        Self::from_volume_and_stress(volume, optimal_fiber_length, lit(THESIS_SPECIFIC_TENSION))
    }

    /// Eq. 3-3 with a given maximum isometric stress σ0 (Pa).
    ///
    /// # Errors
    /// Any argument not finite or ≤ 0.
    pub fn from_volume_and_stress(volume: T, optimal_fiber_length: T, specific_tension: T) -> Result<Self> {
        let f_max = max_isometric_force_from_volume(volume, optimal_fiber_length, specific_tension)?;
        // Name the inputs where the F_max they give is out of range, not F_max as if passed.
        crate::series::check_max_isometric_force(
            "volume / optimal_fiber_length × specific_tension (the F_max they give)",
            f_max,
        )?;
        Self::from_optimal_fiber_length(f_max, optimal_fiber_length)
    }

    /// The same F_max normalised by a fascicle slack length l_{0,f} (m), as the thesis
    /// normalises (3.2.1).
    ///
    /// # Errors
    /// As [`with_kind`](Self::with_kind).
    pub fn with_fascicle_slack_length(self, fascicle_slack_length: T) -> Result<Self> {
        Self::from_fascicle_slack_length(self.max_isometric_force, fascicle_slack_length)
    }

    /// The same F_max normalised by an optimal fibre length (m).
    ///
    /// # Errors
    /// As [`with_kind`](Self::with_kind).
    pub fn with_optimal_fiber_length(self, optimal_fiber_length: T) -> Result<Self> {
        Self::from_optimal_fiber_length(self.max_isometric_force, optimal_fiber_length)
    }

    /// Maximum isometric force F_max, in N.
    pub fn max_isometric_force(&self) -> T {
        self.max_isometric_force
    }

    /// The normalising length l_0, in m: the length that fascicle lengths and velocities are
    /// divided by; [`normalizing_length_kind`](Self::normalizing_length_kind) says what it is.
    pub fn normalizing_length(&self) -> T {
        self.normalizing_length
    }

    /// Whether l_0 is a fascicle slack length or an optimal fibre length.
    pub fn normalizing_length_kind(&self) -> NormalizingLength {
        self.kind
    }
}

/// Eq. 3-3: F_max = (V_m / l_f,opt) σ0, in N, from volume (m³), optimal fibre
/// length (m) and maximum isometric stress (Pa).
///
/// # Errors
/// Any argument not finite or ≤ 0.
pub fn max_isometric_force_from_volume<T: Float>(
    volume: T,
    optimal_fiber_length: T,
    specific_tension: T,
) -> Result<T> {
    check_positive_parameter("volume", volume)?;
    check_positive_parameter("optimal_fiber_length", optimal_fiber_length)?;
    check_positive_parameter("specific_tension", specific_tension)?;
    Ok(volume / optimal_fiber_length * specific_tension)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use approx::assert_relative_eq;

    #[test]
    fn eq_3_3_by_hand() {
        assert_relative_eq!(
            max_isometric_force_from_volume(1e-4, 0.05, 225e3).unwrap(),
            450.0,
            epsilon = 1e-9
        );
        // MG-sized: 250 cm³ over 55 mm at 225 kPa = 1022.7 N (Table 3-1 range).
        let p = MuscleParameters::from_volume(250e-6f64, 0.055).unwrap();
        assert_relative_eq!(p.max_isometric_force(), 250e-6 / 0.055 * 225e3, epsilon = 1e-9);
        assert_eq!(p.normalizing_length(), 0.055);
    }

    #[test]
    fn rejects_invalid_parameters() {
        assert!(matches!(
            MuscleParameters::from_fascicle_slack_length(0.0f64, 0.05),
            Err(Error::InvalidParameter { name: "max_isometric_force", .. })
        ));
        assert!(matches!(
            MuscleParameters::from_optimal_fiber_length(-100.0f64, 0.05),
            Err(Error::InvalidParameter { name: "max_isometric_force", .. })
        ));
        assert!(matches!(
            MuscleParameters::from_fascicle_slack_length(100.0f64, 0.0),
            Err(Error::InvalidParameter { name: "fascicle_slack_length", .. })
        ));
        // F_max and l_0 swapped: 1000 m is no fascicle.
        assert!(matches!(
            MuscleParameters::from_optimal_fiber_length(0.055f64, 1000.0),
            Err(Error::InvalidParameter { name: "optimal_fiber_length", .. })
        ));
        assert!(matches!(
            MuscleParameters::from_volume_and_stress(1e-4f64, 0.05, -1.0),
            Err(Error::InvalidParameter { name: "specific_tension", .. })
        ));
        assert!(matches!(
            MuscleParameters::from_volume(1e-4f64, 0.05).unwrap().with_fascicle_slack_length(-0.01),
            Err(Error::InvalidParameter { name: "fascicle_slack_length", .. })
        ));
        assert!(matches!(
            max_isometric_force_from_volume(f64::NAN, 0.05, 225e3),
            Err(Error::InvalidParameter { name: "volume", .. })
        ));
    }
}

crate::persist::serde_via_constructor!(
    MuscleParameters {
        max_isometric_force: T,
        normalizing_length: T,
        normalizing_length_kind: NormalizingLength
    },
    |s| Record {
        max_isometric_force: s.max_isometric_force,
        normalizing_length: s.normalizing_length,
        normalizing_length_kind: s.kind,
    },
    |r| MuscleParameters::with_kind(r.max_isometric_force, r.normalizing_length, r.normalizing_length_kind),
);
