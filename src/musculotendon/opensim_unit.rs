//! One unit type for every OpenSim muscle class the crate models: what a
//! model's muscles are, so that iterating a model needs no `match` and no
//! flag of the file can be forgotten.

use super::{
    ActivationMode, DeGrooteParameters, DeGrooteUnit, FixedStep, Millard2012Parameters, Millard2012Unit,
    MusculotendonOutput, MusculotendonTrial, RigidTendonParameters, RigidTendonUnit, TendonCompliance,
    Thelen2003Parameters, Thelen2003Unit,
};
use crate::error::{Error, Result, UnsupportedFault};
use crate::num::lit;
use num_traits::Float;

/// The flags every OpenSim muscle has (`Muscle`'s properties), as the file gives them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OpenSimFlags {
    /// `ignore_tendon_compliance`: the tendon stays at its slack length.
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics`: activation is the excitation.
    pub ignore_activation_dynamics: bool,
}

/// The unit of one of OpenSim 4.6's muscle classes.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>"
    ))
)]
pub enum OpenSimClass<T> {
    /// `DeGrooteFregly2016Muscle`.
    DeGroote(DeGrooteUnit<T>),
    /// `Millard2012EquilibriumMuscle`.
    Millard(Box<Millard2012Unit<T>>),
    /// `Thelen2003Muscle`.
    Thelen(Box<Thelen2003Unit<T>>),
    /// `RigidTendonMuscle`.
    RigidTendon(Box<RigidTendonUnit<T>>),
}

/// A unit of any OpenSim muscle class the crate models, built with every flag
/// and property of its muscle applied: what
/// [`OsimMuscle::unit`](crate::io::osim::OsimMuscle::unit) gives, and what a
/// model's muscles are as one collection.
///
/// OpenSim clamps a Millard or Thelen fibre at its minimum length (from
/// `maximum_pennation_angle` and, for Millard, the active curve's
/// `min_norm_active_fiber_length`), and so do these units
/// ([`MusculotendonUnit::with_minimum_fiber_length`](super::MusculotendonUnit::with_minimum_fiber_length)):
/// the fibre held there at rest, carrying no force, the tendon taking the
/// rest of the MTU length.
///
/// # Example
/// ```
/// use musculotendon::musculotendon::{FixedStep, MusculotendonTrial};
/// let model = musculotendon::io::read_osim(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/leg.osim"))?;
/// let mtu = vec![0.39; 200];
/// let excitation = vec![0.3; 200];
/// for (name, unit) in model.units()? {
///     let out = unit.simulate(&MusculotendonTrial::new(&mtu, &excitation, 1e-3, 0.3), &FixedStep::default())?;
///     assert!(out.tendon_force[199] > 0.0, "{name} ({})", unit.class_name());
/// }
/// # Ok::<(), musculotendon::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(bound(
        serialize = "T: num_traits::Float + serde::Serialize",
        deserialize = "T: num_traits::Float + serde::Deserialize<'de>"
    ))
)]
pub struct OpenSimUnit<T> {
    class: OpenSimClass<T>,
    /// OpenSim's least fibre length, where it clamps the fibre (0: none).
    minimum_fiber_length: T,
}

fn flag_refused(class: &str, property: &str, why: &str) -> Error {
    Error::Unsupported {
        file: String::new(),
        item: class.to_owned(),
        fault: UnsupportedFault::Property {
            property: property.into(),
            value: "true".into(),
            why: why.into(),
        },
    }
}

/// OpenSim's `MuscleFixedWidthPennationModel` minimum fibre length: the width
/// over the sine of the maximum pennation (0.01 l_opt where that angle is 0).
fn pennation_minimum<T: Float>(optimal_fiber_length: T, pennation_at_optimal: T, maximum_pennation: T) -> T {
    let width = optimal_fiber_length * pennation_at_optimal.sin();
    if maximum_pennation > T::epsilon() {
        width / maximum_pennation.sin()
    } else {
        lit::<T>(0.01) * optimal_fiber_length
    }
}

fn check_maximum_pennation<T: Float>(angle: T) -> Result<()> {
    crate::series::check_parameter("maximum_pennation_angle", angle, "in [0, π/2] rad", |a| {
        a >= T::zero() && a <= crate::num::half_pi()
    })
}

impl<T: Float + super::ActivationState<T>> OpenSimUnit<T> {
    /// A `DeGrooteFregly2016Muscle` ([`MusculotendonUnit::de_groote`](super::MusculotendonUnit::de_groote))
    /// with the flags applied: a rigid tendon, activation = excitation
    /// (unclamped, as OpenSim's `getControl`).
    ///
    /// # Errors
    /// As [`MusculotendonUnit::de_groote`](super::MusculotendonUnit::de_groote).
    pub fn de_groote(p: &DeGrooteParameters<T>, flags: OpenSimFlags) -> Result<Self> {
        let unit = DeGrooteUnit::de_groote(p)?
            .with_tendon_compliance(compliance(flags))
            .with_activation_mode(activation_mode(flags));
        Ok(Self { class: OpenSimClass::DeGroote(unit), minimum_fiber_length: T::zero() })
    }

    /// A `Millard2012EquilibriumMuscle` ([`MusculotendonUnit::millard2012`](super::MusculotendonUnit::millard2012))
    /// with the flags applied. Where its activation dynamics are ignored,
    /// activation is the excitation clamped to [0.01, 1], as OpenSim 4.6 does:
    /// its muscle then stops handing `minimum_activation` to its activation
    /// model, which clamps at its own default, 0.01, whatever the file's
    /// `minimum_activation` says (checked against OpenSim: 0.01 where the file
    /// says 0.02).
    ///
    /// # Errors
    /// As [`MusculotendonUnit::millard2012`](super::MusculotendonUnit::millard2012);
    /// `maximum_pennation_angle` outside [0, π/2].
    pub fn millard2012(p: &Millard2012Parameters<T>, flags: OpenSimFlags) -> Result<Self> {
        check_maximum_pennation(p.maximum_pennation_angle)?;
        let opensim_floor = Millard2012Parameters { minimum_activation: lit(0.01), ..*p };
        let built = if flags.ignore_activation_dynamics { &opensim_floor } else { p };
        let unit = Millard2012Unit::millard2012(built)?
            .with_tendon_compliance(compliance(flags))
            .with_activation_mode(activation_mode(flags));
        let by_pennation = pennation_minimum(
            p.optimal_fiber_length,
            p.pennation_angle_at_optimal,
            p.maximum_pennation_angle,
        );
        let by_curve = p.active_force_length.min_norm_active_fiber_length * p.optimal_fiber_length;
        let least = by_pennation.max(by_curve);
        let unit = unit.with_minimum_fiber_length(Some(least));
        Ok(Self { class: OpenSimClass::Millard(Box::new(unit)), minimum_fiber_length: least })
    }

    /// A `Thelen2003Muscle` ([`MusculotendonUnit::thelen2003`](super::MusculotendonUnit::thelen2003)).
    ///
    /// # Errors
    /// As [`MusculotendonUnit::thelen2003`](super::MusculotendonUnit::thelen2003);
    /// `maximum_pennation_angle` outside [0, π/2]; either flag set
    /// ([`Error::Unsupported`]: OpenSim 4.6 does not implement them for this
    /// class either, and throws).
    pub fn thelen2003(p: &Thelen2003Parameters<T>, flags: OpenSimFlags) -> Result<Self> {
        check_maximum_pennation(p.maximum_pennation_angle)?;
        let why = "OpenSim 4.6 does not implement it for Thelen2003Muscle (it throws at initSystem)";
        if flags.ignore_tendon_compliance {
            return Err(flag_refused("Thelen2003Muscle", "ignore_tendon_compliance", why));
        }
        if flags.ignore_activation_dynamics {
            return Err(flag_refused("Thelen2003Muscle", "ignore_activation_dynamics", why));
        }
        let minimum = pennation_minimum(
            p.optimal_fiber_length,
            p.pennation_angle_at_optimal,
            p.maximum_pennation_angle,
        );
        let clamp = (minimum > T::zero()).then_some(minimum);
        let unit = Thelen2003Unit::thelen2003(p)?.with_minimum_fiber_length(clamp);
        Ok(Self { class: OpenSimClass::Thelen(Box::new(unit)), minimum_fiber_length: minimum })
    }

    /// A `RigidTendonMuscle` ([`RigidTendonUnit`]; it reads neither flag, as OpenSim's).
    ///
    /// # Errors
    /// As [`RigidTendonUnit::new`].
    pub fn rigid_tendon(p: RigidTendonParameters<T>) -> Result<Self> {
        let unit = RigidTendonUnit::new(p)?;
        Ok(Self { class: OpenSimClass::RigidTendon(Box::new(unit)), minimum_fiber_length: T::zero() })
    }

    /// The unit, by class.
    pub fn class(&self) -> &OpenSimClass<T> {
        &self.class
    }

    /// OpenSim's name of its class.
    pub fn class_name(&self) -> &'static str {
        match self.class {
            OpenSimClass::DeGroote(_) => "DeGrooteFregly2016Muscle",
            OpenSimClass::Millard(_) => "Millard2012EquilibriumMuscle",
            OpenSimClass::Thelen(_) => "Thelen2003Muscle",
            OpenSimClass::RigidTendon(_) => "RigidTendonMuscle",
        }
    }

    /// F_max, in N.
    pub fn max_isometric_force(&self) -> T {
        match &self.class {
            OpenSimClass::DeGroote(u) => u.max_isometric_force(),
            OpenSimClass::Millard(u) => u.max_isometric_force(),
            OpenSimClass::Thelen(u) => u.max_isometric_force(),
            OpenSimClass::RigidTendon(u) => u.max_isometric_force(),
        }
    }

    /// The tendon slack length l_s, in m.
    pub fn tendon_slack_length(&self) -> T {
        match &self.class {
            OpenSimClass::DeGroote(u) => u.tendon_slack_length(),
            OpenSimClass::Millard(u) => u.tendon_slack_length(),
            OpenSimClass::Thelen(u) => u.tendon_slack_length(),
            OpenSimClass::RigidTendon(u) => u.tendon_slack_length(),
        }
    }

    /// OpenSim's least fibre length for this muscle, in m, where OpenSim and the
    /// unit clamp the fibre (0 where they never do: De Groote's muscle, a
    /// rigid-tendon muscle, a Thelen muscle without pennation).
    pub fn minimum_fiber_length(&self) -> T {
        self.minimum_fiber_length
    }

    /// A trial by the implicit fixed-step integrator
    /// ([`MusculotendonUnit::simulate`](super::MusculotendonUnit::simulate);
    /// for a rigid-tendon muscle [`RigidTendonUnit::simulate`], which has no
    /// state and reads neither the start nor the settings).
    ///
    /// # Errors
    /// As the unit's `simulate`.
    pub fn simulate(
        &self,
        trial: &MusculotendonTrial<'_, T>,
        settings: &FixedStep<T>,
    ) -> Result<MusculotendonOutput<T>> {
        match &self.class {
            OpenSimClass::DeGroote(u) => u.simulate(trial, settings),
            OpenSimClass::Millard(u) => u.simulate(trial, settings),
            OpenSimClass::Thelen(u) => u.simulate(trial, settings),
            OpenSimClass::RigidTendon(u) => u.simulate(trial),
        }
    }
}

impl<T: Float + super::ActivationState<T>> OpenSimUnit<T> {
    /// What OpenSim reports of a trial of this unit
    /// ([`MusculotendonUnit::details`](super::MusculotendonUnit::details),
    /// [`RigidTendonUnit::details`]).
    ///
    /// # Errors
    /// As [`MusculotendonUnit::details`](super::MusculotendonUnit::details).
    pub fn details(&self, output: &MusculotendonOutput<T>) -> Result<super::UnitDetails<T>> {
        match &self.class {
            OpenSimClass::DeGroote(u) => u.details(output),
            OpenSimClass::Millard(u) => u.details(output),
            OpenSimClass::Thelen(u) => u.details(output),
            OpenSimClass::RigidTendon(u) => u.details(output),
        }
    }
}

fn compliance(flags: OpenSimFlags) -> TendonCompliance {
    if flags.ignore_tendon_compliance { TendonCompliance::Rigid } else { TendonCompliance::Compliant }
}

fn activation_mode(flags: OpenSimFlags) -> ActivationMode {
    if flags.ignore_activation_dynamics {
        ActivationMode::FollowsExcitation
    } else {
        ActivationMode::Dynamics
    }
}
