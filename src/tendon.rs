//! Tendon (series elastic element) force-length relationships (thesis Eq. 2-1, Eq. 3-11).
//!
//! Lengths in m, forces in N, stiffnesses in N/m. (The thesis quotes stiffness
//! in N/mm: 40 N/mm = 40 000 N/m.)

use crate::error::Result;
use crate::num::lit;
use crate::series::{check_parameter, check_positive_parameter};
use num_traits::Float;

/// A tendon: force transmitted at a given length, its stiffness, its slack
/// length and the inverse of its force-length curve.
///
/// Object-safe. Lengths in m, forces in N; a musculotendon unit
/// ([`musculotendon`](crate::musculotendon)) reads the slack length from here,
/// so the tendon is the one place it is stated.
///
/// # Implementing it
/// A linear spring that is slack below l_s; the default
/// [`length_at_force`](Tendon::length_at_force) inverts any curve with the
/// crate's root finder, so only the three required methods are needed:
/// ```
/// use musculotendon::Tendon;
/// struct Linear { slack: f64, stiffness: f64 }
/// impl Tendon<f64> for Linear {
///     fn force(&self, l: f64) -> f64 { self.stiffness * (l - self.slack).max(0.0) }
///     fn stiffness(&self, l: f64) -> f64 { if l > self.slack { self.stiffness } else { 0.0 } }
///     fn slack_length(&self) -> f64 { self.slack }
/// }
/// let t = Linear { slack: 0.2, stiffness: 1e5 };
/// assert!((t.length_at_force(500.0) - 0.205).abs() < 1e-12);
/// ```
pub trait Tendon<T: Float> {
    /// Tendon force, in N, at tendon length `length` (m).
    fn force(&self, length: T) -> T;

    /// Tendon stiffness dF/dl, in N/m, at tendon length `length` (m).
    fn stiffness(&self, length: T) -> T;

    /// Slack length l_s, in m: the length at which the tendon starts to carry
    /// force (the thesis's l_0,AT, Eq. 2-1; OpenSim's `tendon_slack_length`).
    fn slack_length(&self) -> T;

    /// The inverse of [`force`](Tendon::force): the tendon length (m) that
    /// transmits `force` (N); a length at or below the slack length for a
    /// force of 0 where the curve is 0 below slack; NaN where no length
    /// transmits `force` (below the curve's least force, or NaN).
    ///
    /// The default inverts [`force`](Tendon::force) with
    /// [`roots::find_root`](crate::roots::find_root) from 1.01 l_s (the curve
    /// must increase with length); the crate's tendons invert in closed form.
    fn length_at_force(&self, force: T) -> T {
        let slack = self.slack_length();
        let settings = crate::roots::SolverSettings::default();
        let start = slack * lit(1.01);
        crate::roots::find_root(
            |l| self.force(l) - force,
            &crate::roots::Search {
                step: slack * lit(0.01),
                floor: T::zero(),
                scale: slack,
                ..crate::roots::Search::new(start)
            },
            &settings,
            |_, _, _| false,
        )
        .map_or(T::nan(), |root| root.x)
    }

    /// The elastic energy stored at length `length` (m), in J: ∫ F dl from the
    /// slack length, in closed form; `None`, the default, where the tendon
    /// offers none.
    fn potential_energy(&self, length: T) -> Option<T> {
        let _ = length;
        None
    }
}

crate::forward::forward_to_pointee!(Tendon {
    fn force(&self, length: T) -> T;
    fn stiffness(&self, length: T) -> T;
    fn slack_length(&self) -> T;
    fn length_at_force(&self, force: T) -> T;
    fn potential_energy(&self, length: T) -> Option<T>;
});

/// A normalised tendon force-length curve: F̃ = F_t/F_max at l̃ = l_t/l_s, its slope and its
/// inverse. OpenSim's tendon curves are stated this way (`TendonForceLengthCurve`,
/// `calcTendonForceMultiplier`, `calcfse`); a [`Tendon`] in SI is one of them with a slack
/// length and F_max (the crate's [`DeGrooteTendon`](crate::opensim::DeGrooteTendon),
/// [`ThelenTendon`](crate::opensim::ThelenTendon) and
/// [`MillardTendon`](crate::opensim::MillardTendon)).
///
/// # Implementing it
/// ```
/// use musculotendon::tendon::TendonCurve;
/// /// Linear from slack, F̃ = 1 at 4 % strain.
/// struct Linear;
/// impl TendonCurve<f64> for Linear {
///     fn normalized_force(&self, l: f64) -> f64 { ((l - 1.0) / 0.04).max(0.0) }
///     fn normalized_stiffness(&self, l: f64) -> f64 { if l > 1.0 { 25.0 } else { 0.0 } }
///     fn normalized_length_at_force(&self, f: f64) -> f64 { if f < 0.0 { f64::NAN } else { 1.0 + 0.04 * f } }
/// }
/// assert_eq!(Linear.normalized_length_at_force(Linear.normalized_force(1.02)), 1.02);
/// ```
pub trait TendonCurve<T: Float> {
    /// F_t/F_max at l̃ = l_t/l_s.
    fn normalized_force(&self, normalized_length: T) -> T;

    /// d(F_t/F_max)/dl̃ at l̃.
    fn normalized_stiffness(&self, normalized_length: T) -> T;

    /// Both at once (a curve that shares the work overrides it).
    #[inline]
    fn normalized_force_and_stiffness(&self, normalized_length: T) -> (T, T) {
        (self.normalized_force(normalized_length), self.normalized_stiffness(normalized_length))
    }

    /// The inverse: the l̃ at which the curve gives F̃ = `normalized_force` (1, the slack
    /// length, at 0 where the curve is 0 below slack; NaN where no length gives it).
    fn normalized_length_at_force(&self, normalized_force: T) -> T;

    /// ∫ F̃ dl̃ from the slack length (l̃ = 1) to l̃, in closed form: the normalised
    /// elastic energy (OpenSim's `calcTendonForceMultiplierIntegral`); `None`, the
    /// default, where the curve offers none.
    fn normalized_energy(&self, normalized_length: T) -> Option<T> {
        let _ = normalized_length;
        None
    }
}

crate::forward::forward_to_pointee!(TendonCurve {
    fn normalized_force(&self, normalized_length: T) -> T;
    fn normalized_stiffness(&self, normalized_length: T) -> T;
    fn normalized_force_and_stiffness(&self, normalized_length: T) -> (T, T);
    fn normalized_length_at_force(&self, normalized_force: T) -> T;
    fn normalized_energy(&self, normalized_length: T) -> Option<T>;
});

/// A tendon in SI from a normalised [`TendonCurve`]: F_t = F_max F̃(l_t / l_s). Declares the
/// struct, its constructor from (curve, slack length, F_max), its [`Tendon`] impl and its
/// serde form, the same for every curve.
macro_rules! scaled_tendon {
    ($(#[$doc:meta])* $name:ident, $curve:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct $name<T> {
            curve: $curve<T>,
            slack_length: T,
            max_isometric_force: T,
        }

        impl<T: num_traits::Float> $name<T> {
            /// `curve` for a tendon of slack length l_s (m) whose muscle has maximum
            /// isometric force F_max (N).
            ///
            /// # Errors
            /// l_s outside [10⁻⁴, 10] m (a length in mm is caught); F_max outside (0, 10⁶] N
            /// (so that swapping the two is an error too).
            pub fn new(curve: $curve<T>, slack_length: T, max_isometric_force: T) -> crate::Result<Self> {
                crate::series::check_length_parameter("slack_length", slack_length)?;
                crate::series::check_max_isometric_force("max_isometric_force", max_isometric_force)?;
                Ok(Self { curve, slack_length, max_isometric_force })
            }

            /// OpenSim's default curve for a tendon of slack length l_s (m) whose muscle has
            /// maximum isometric force F_max (N).
            ///
            /// # Errors
            /// As [`new`](Self::new).
            pub fn opensim(slack_length: T, max_isometric_force: T) -> crate::Result<Self> {
                Self::new($curve::default(), slack_length, max_isometric_force)
            }

            /// The normalised curve.
            pub fn curve(&self) -> &$curve<T> {
                &self.curve
            }

            /// F_max, in N.
            pub fn max_isometric_force(&self) -> T {
                self.max_isometric_force
            }
        }

        impl<T: num_traits::Float> crate::tendon::Tendon<T> for $name<T> {
            #[inline]
            fn force(&self, length: T) -> T {
                use crate::tendon::TendonCurve;
                self.max_isometric_force * self.curve.normalized_force(length / self.slack_length)
            }

            #[inline]
            fn stiffness(&self, length: T) -> T {
                use crate::tendon::TendonCurve;
                self.max_isometric_force / self.slack_length * self.curve.normalized_stiffness(length / self.slack_length)
            }

            #[inline]
            fn slack_length(&self) -> T {
                self.slack_length
            }

            /// The curve's closed-form inverse, in SI.
            #[inline]
            fn length_at_force(&self, force: T) -> T {
                use crate::tendon::TendonCurve;
                self.slack_length * self.curve.normalized_length_at_force(force / self.max_isometric_force)
            }

            /// The curve's energy in SI: l_s F_max ∫ F̃ dl̃.
            fn potential_energy(&self, length: T) -> Option<T> {
                use crate::tendon::TendonCurve;
                self.curve
                    .normalized_energy(length / self.slack_length)
                    .map(|e| e * self.slack_length * self.max_isometric_force)
            }
        }

        crate::persist::serde_via_constructor!(
            $name { curve: $curve<T>, slack_length: T, max_isometric_force: T },
            |s| Record { curve: s.curve, slack_length: s.slack_length, max_isometric_force: s.max_isometric_force },
            |r| $name::new(r.curve, r.slack_length, r.max_isometric_force),
        );
    };
}

pub(crate) use scaled_tendon;

/// Toe stiffness the thesis uses for every subject: 40 N/mm (Eq. 2-1), in N/m.
pub const THESIS_TOE_STIFFNESS: f64 = 40_000.0;

/// Strain at the end of the toe region: 1.03 % of slack length (Eq. 2-1).
pub const THESIS_TOE_STRAIN: f64 = 0.0103;

/// The thesis's piecewise-linear Achilles tendon, Eq. 2-1 / Eq. 3-11:
///
/// - F = 0 for l ≤ l_0 (slack);
/// - F = k_toe (l − l_0) for l_0 < l ≤ (1 + ε_toe) l_0 (toe region);
/// - F = k_lin (l − (1 + ε_toe) l_0) + k_toe ε_toe l_0 above (linear region),
///
/// with ε_toe = 0.0103 and k_toe = 40 N/mm by default. The curve is continuous
/// at both breaks.
///
/// **Domain and range:** any finite length, m; force ≥ 0 N, non-decreasing, 0 up
/// to slack, unbounded beyond (linear).
///
/// # Example
/// ```
/// use musculotendon::tendon::{PiecewiseLinearTendon, Tendon};
/// // Table 2-1, subject 1: slack 180.0 mm, linear stiffness 203.0 N/mm.
/// let at = PiecewiseLinearTendon::<f64>::with_thesis_toe(0.1800, 203_000.0)?;
/// assert!((at.toe_end_length() - 0.18185).abs() < 1e-5);    // Table 2-1: 181.9 mm
/// let f = at.force(0.185);
/// assert!((at.length_at_force(f) - 0.185).abs() < 1e-12);
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PiecewiseLinearTendon<T> {
    slack_length: T,
    linear_stiffness: T,
    toe_stiffness: T,
    toe_strain: T,
    toe_end_length: T,
    toe_end_force: T,
}

impl<T: Float> PiecewiseLinearTendon<T> {
    /// Builds the tendon from slack length l_0 (m), linear-region stiffness
    /// k_lin (N/m), toe-region stiffness k_toe (N/m) and toe-region strain ε_toe.
    ///
    /// # Errors
    /// A slack length outside [10⁻⁴, 10] m (0.1 mm to 10 m: a length in mm is
    /// caught); a stiffness outside (0, 10⁹] N/m (an Achilles tendon's is about
    /// 2·10⁵); ε_toe outside (0, 0.1) (a toe region of 10 %
    /// strain or more is beyond any reported tendon).
    pub fn new(slack_length: T, linear_stiffness: T, toe_stiffness: T, toe_strain: T) -> Result<Self> {
        crate::series::check_length_parameter("slack_length", slack_length)?;
        for (name, k) in [("linear_stiffness", linear_stiffness), ("toe_stiffness", toe_stiffness)] {
            check_positive_parameter(name, k)?;
            check_parameter(name, k, "in (0, 1e9] N/m", |k| k <= lit(1e9))?;
        }
        check_parameter("toe_strain", toe_strain, "in (0, 0.1)", |e| e > T::zero() && e < lit(0.1))?;
        let toe_end_length = slack_length * (T::one() + toe_strain);
        let toe_end_force = toe_stiffness * toe_strain * slack_length;
        Ok(Self { slack_length, linear_stiffness, toe_stiffness, toe_strain, toe_end_length, toe_end_force })
    }

    /// The thesis's tendon with k_toe = 40 N/mm and ε_toe = 0.0103.
    ///
    /// # Errors
    /// As [`new`](Self::new).
    pub fn with_thesis_toe(slack_length: T, linear_stiffness: T) -> Result<Self> {
        Self::new(slack_length, linear_stiffness, lit(THESIS_TOE_STIFFNESS), lit(THESIS_TOE_STRAIN))
    }

    /// Linear-region stiffness, in N/m.
    pub fn linear_stiffness(&self) -> T {
        self.linear_stiffness
    }

    /// Toe-region stiffness, in N/m.
    pub fn toe_stiffness(&self) -> T {
        self.toe_stiffness
    }

    /// Toe-region strain ε_toe.
    pub fn toe_strain(&self) -> T {
        self.toe_strain
    }

    /// Length at which the linear region starts, (1 + ε_toe) l_0, in m
    /// (Table 2-1, "AT Length (linear)").
    pub fn toe_end_length(&self) -> T {
        self.toe_end_length
    }

    /// Force at the end of the toe region, k_toe ε_toe l_0, in N.
    pub fn toe_end_force(&self) -> T {
        self.toe_end_force
    }
}

impl<T: Float> Tendon<T> for PiecewiseLinearTendon<T> {
    #[inline]
    fn force(&self, length: T) -> T {
        if length <= self.slack_length {
            T::zero()
        } else if length <= self.toe_end_length {
            self.toe_stiffness * (length - self.slack_length)
        } else {
            self.linear_stiffness * (length - self.toe_end_length) + self.toe_end_force
        }
    }

    #[inline]
    fn stiffness(&self, length: T) -> T {
        if length <= self.slack_length {
            T::zero()
        } else if length <= self.toe_end_length {
            self.toe_stiffness
        } else {
            self.linear_stiffness
        }
    }

    #[inline]
    fn slack_length(&self) -> T {
        self.slack_length
    }

    /// Closed form: the slack length for 0 N, NaN for a negative force.
    #[inline]
    fn length_at_force(&self, force: T) -> T {
        let taut_or_slack = force >= T::zero();
        if !taut_or_slack {
            T::nan()
        } else if force <= self.toe_end_force {
            self.slack_length + force / self.toe_stiffness
        } else {
            self.toe_end_length + (force - self.toe_end_force) / self.linear_stiffness
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use approx::assert_relative_eq;

    #[test]
    fn hand_values_eq_2_1() {
        // Slack 195.1 mm (Table 2-1 mean), k_lin = 165 N/mm (group mean).
        let at = PiecewiseLinearTendon::with_thesis_toe(0.1951, 165_000.0).unwrap();
        assert_eq!(at.force(0.19), 0.0);
        assert_eq!(at.force(0.1951), 0.0);
        // Toe region: 1 mm of stretch at 40 N/mm = 40 N.
        assert_relative_eq!(at.force(0.1961), 40.0, epsilon = 1e-9);
        // End of toe: 40 000 · 0.0103 · 0.1951 = 80.3812 N.
        assert_relative_eq!(at.toe_end_force(), 80.3812, epsilon = 1e-9);
        // 2 mm past the toe end at 165 N/mm adds 330 N.
        assert_relative_eq!(at.force(at.toe_end_length() + 0.002), 330.0 + 80.3812, epsilon = 1e-8);
        assert_eq!(at.stiffness(0.1), 0.0);
        assert_eq!(at.stiffness(0.1955), 40_000.0);
        assert_eq!(at.stiffness(0.2), 165_000.0);
    }

    #[test]
    fn table_2_1_linear_lengths_are_1_0103_slack() {
        // (slack, linear) in mm from Table 2-1, isometric columns.
        for (slack, linear) in
            [(180.0, 181.9), (218.5, 220.8), (172.9, 174.7), (225.3, 227.6), (164.6, 166.3)]
        {
            let at = PiecewiseLinearTendon::with_thesis_toe(slack * 1e-3, 165_000.0).unwrap();
            assert_relative_eq!(at.toe_end_length() * 1e3, linear, epsilon = 0.051);
        }
    }

    #[test]
    fn tendon_is_object_safe() {
        let at: Box<dyn Tendon<f64>> =
            Box::new(PiecewiseLinearTendon::with_thesis_toe(0.2, 150_000.0).unwrap());
        assert_relative_eq!(at.force(0.201), 40.0, epsilon = 1e-9);
        assert_eq!(at.stiffness(0.201), 40_000.0);
    }

    /// The trait's default inverse (the root finder on `force`) against the closed form.
    #[test]
    fn default_inverse_is_the_closed_form() {
        struct ViaDefault(PiecewiseLinearTendon<f64>);
        impl Tendon<f64> for ViaDefault {
            fn force(&self, l: f64) -> f64 {
                self.0.force(l)
            }
            fn stiffness(&self, l: f64) -> f64 {
                self.0.stiffness(l)
            }
            fn slack_length(&self) -> f64 {
                self.0.slack_length()
            }
        }
        let at = PiecewiseLinearTendon::with_thesis_toe(0.1951, 165_000.0).unwrap();
        let default = ViaDefault(at);
        for force in [1.0, 40.0, 80.0, 80.3812, 100.0, 1500.0, 6000.0] {
            assert_relative_eq!(
                default.length_at_force(force),
                at.length_at_force(force),
                max_relative = 1e-13
            );
        }
        assert!(default.length_at_force(0.0) <= 0.1951);
        assert!(default.length_at_force(-5.0).is_nan());
    }

    #[test]
    fn inverse_and_rejections() {
        let at = PiecewiseLinearTendon::with_thesis_toe(0.2f64, 150_000.0).unwrap();
        assert_eq!(at.length_at_force(0.0), 0.2);
        assert_relative_eq!(at.length_at_force(40.0), 0.201, epsilon = 1e-12);
        assert!(at.length_at_force(-1.0).is_nan() && at.length_at_force(f64::NAN).is_nan());
        assert!(matches!(
            PiecewiseLinearTendon::with_thesis_toe(0.0f64, 1.0),
            Err(Error::InvalidParameter { name: "slack_length", .. })
        ));
        for strain in [-0.01, 0.0, 0.1, 0.5] {
            assert!(matches!(
                PiecewiseLinearTendon::new(0.2f64, 1.0, 1.0, strain),
                Err(Error::InvalidParameter { name: "toe_strain", .. })
            ));
        }
    }
}

crate::persist::serde_via_constructor!(
    PiecewiseLinearTendon { slack_length: T, linear_stiffness: T, toe_stiffness: T, toe_strain: T },
    |s| Record {
        slack_length: s.slack_length,
        linear_stiffness: s.linear_stiffness,
        toe_stiffness: s.toe_stiffness,
        toe_strain: s.toe_strain,
    },
    |r| PiecewiseLinearTendon::new(r.slack_length, r.linear_stiffness, r.toe_stiffness, r.toe_strain),
);
