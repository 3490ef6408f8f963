//! Every implementation of the extension traits in the crate, through the public conformance
//! checks of `musculotendon::testing`, in f64 and f32, and each f32 build against its f64 build.

use musculotendon::activation::ZajacActivation;
use musculotendon::force_length::{
    GaussianForceLength, OttenForceLength, QuadraticPassiveForceLength, TabulatedOtten,
};
use musculotendon::force_velocity::HillForceVelocity;
use musculotendon::geometry::{ConstantArea, ConstantThickness, ConstantVolume, FixedPennation};
use musculotendon::mujoco::{
    MujocoActivation, MujocoForceLength, MujocoForceVelocity, MujocoPassiveForceLength,
};
use musculotendon::muscle::{
    FascicleForce, MuscleParameters, OneElementMuscle, Scaled, SeparableActive, ThesisOneElementMuscle,
};
use musculotendon::opensim::{
    DeGrooteActivation, DeGrooteActiveForceLength, DeGrooteForceVelocity, DeGrootePassiveForceLength,
    DeGrooteTendon, DeGrooteTendonCurve, FirstOrderActivation, MillardActiveForceLength, MillardFiber,
    MillardFiberForceLength, MillardForceVelocity, MillardTendon, MillardTendonCurve, ThelenFiber,
    ThelenPassiveForceLength, ThelenTendon, ThelenTendonCurve,
};
use musculotendon::tendon::PiecewiseLinearTendon;
use musculotendon::testing::*;
use musculotendon::{ForceLength, ForceVelocity, Tendon};

macro_rules! conformance {
    ($module:ident, $t:ty) => {
        mod $module {
            use super::*;
            type T = $t;

            #[test]
            fn force_length_curves() {
                let checks = ForceLengthChecks::<T>::for_float();
                let active = ForceLengthChecks { fixed_points: vec![(1.0, 1.0)], ..checks.clone() };
                check_force_length(&OttenForceLength::<T>::thesis(), &active).unwrap();
                check_force_length(&TabulatedOtten::new(OttenForceLength::<T>::thesis()), &active).unwrap();
                check_force_length(&GaussianForceLength::<T>::thelen2003(), &active).unwrap();
                check_force_length(&DeGrooteActiveForceLength::<T>::default(), &active).unwrap();
                check_force_length(&MillardActiveForceLength::<T>::default(), &active).unwrap();
                check_force_length(&MujocoForceLength::<T>::default(), &active).unwrap();
                let passive = ForceLengthChecks { fixed_points: vec![(0.9, 0.0)], ..checks.clone() };
                check_force_length(&QuadraticPassiveForceLength::<T>::thesis(), &passive).unwrap();
                check_force_length(&ThelenPassiveForceLength::<T>::default(), &passive).unwrap();
                check_force_length(&MillardFiberForceLength::<T>::default(), &passive).unwrap();
                check_force_length(&MujocoPassiveForceLength::<T>::default(), &passive).unwrap();
                // De Groote's passive curve is OpenSim's, slightly negative below its knee.
                let signed = ForceLengthChecks { non_negative: false, ..checks.clone() };
                check_force_length(&DeGrootePassiveForceLength::<T>::default(), &signed).unwrap();
            }

            #[test]
            fn force_velocity_curves() {
                let checks = ForceVelocityChecks::<T>::for_float();
                for fv in [
                    HillForceVelocity::<T>::one_element(),
                    HillForceVelocity::slow(),
                    HillForceVelocity::fast(),
                ] {
                    check_invertible_force_velocity(&fv, &checks).unwrap();
                }
                // (The default domain stops at OpenSim's −v_max, below which its curve goes negative.)
                check_invertible_force_velocity(&DeGrooteForceVelocity::<T>::default(), &checks).unwrap();
                check_invertible_force_velocity(&MillardForceVelocity::<T>::default(), &checks).unwrap();
                check_force_velocity(&MujocoForceVelocity::<T>::default(), &checks).unwrap();
            }

            #[test]
            fn activation_dynamics() {
                let checks = ActivationChecks::<T>::for_float();
                for z in [ZajacActivation::<T>::fast(), ZajacActivation::slow(), ZajacActivation::total()] {
                    check_activation_dynamics(&z, &checks).unwrap();
                }
                check_activation_dynamics(&DeGrooteActivation::<T>::default(), &checks).unwrap();
                check_activation_dynamics(&MujocoActivation::<T>::default(), &checks).unwrap();
                // OpenSim's first-order model settles at a_min = 0.01 below it (its rate there is
                // the unclamped excitation's, not zero, as in OpenSim).
                let above_minimum =
                    ActivationChecks { excitation: (0.01, 1.0), activation: (0.01, 1.0), ..checks };
                check_activation_dynamics(&FirstOrderActivation::<T>::default(), &above_minimum).unwrap();
            }

            #[test]
            fn tendons_and_tendon_curves() {
                let checks = TendonChecks::<T>::for_float();
                check_tendon(&PiecewiseLinearTendon::<T>::with_thesis_toe(0.2, 165_000.0).unwrap(), &checks)
                    .unwrap();
                check_tendon(&DeGrooteTendon::<T>::opensim(0.3, 1000.0).unwrap(), &checks).unwrap();
                check_tendon(&ThelenTendon::<T>::opensim(0.3, 1000.0).unwrap(), &checks).unwrap();
                check_tendon(&MillardTendon::<T>::opensim(0.3, 1000.0).unwrap(), &checks).unwrap();
                check_tendon_curve(&DeGrooteTendonCurve::<T>::default(), &checks).unwrap();
                check_tendon_curve(&ThelenTendonCurve::<T>::default(), &checks).unwrap();
                check_tendon_curve(&MillardTendonCurve::<T>::default(), &checks).unwrap();
            }

            #[test]
            fn geometries() {
                let checks = GeometryChecks::<T>::for_float();
                check_geometry(&ConstantThickness, &checks).unwrap();
                check_geometry(&FixedPennation, &checks).unwrap();
                for c in [0.0, 0.05, 0.15] {
                    check_geometry(&ConstantArea::<T>::new(c).unwrap(), &checks).unwrap();
                    for n in [-0.2, 0.0, 0.3, 0.5, 0.9] {
                        check_geometry(&ConstantVolume::<T>::new(c, n).unwrap(), &checks).unwrap();
                    }
                }
            }

            #[test]
            fn fascicle_force_models() {
                let checks = FascicleForceChecks::<T>::default();
                let p = MuscleParameters::<T>::from_fascicle_slack_length(1000.0, 0.05).unwrap();
                check_fascicle_force(&OneElementMuscle::thesis(p), &checks).unwrap();
                let o = MuscleParameters::<T>::from_optimal_fiber_length(1000.0, 0.1).unwrap();
                check_fascicle_force(&ThelenFiber::opensim(o), &checks).unwrap();
                // Millard's damped fibre loses force to damping while shortening: the force
                // still rises with activation, the property checked.
                check_fascicle_force(&MillardFiber::opensim(o, 0.1).unwrap(), &checks).unwrap();
                check_fascicle_force(&MillardFiber::opensim(o, 0.0).unwrap(), &checks).unwrap();
            }
        }
    };
}

conformance!(in_f64, f64);
conformance!(in_f32, f32);

/// Each curve's f32 build against its f64 build, over the documented domains.
#[test]
fn f32_agrees_with_f64() {
    let tol = 2e-5;
    let lengths = (0.0, 10.0);
    let otten = (OttenForceLength::<f64>::thesis(), OttenForceLength::<f32>::thesis());
    check_floats_agree(|l| otten.0.force(l), |l| otten.1.force(l), lengths, 4000, tol).unwrap();
    let passive =
        (QuadraticPassiveForceLength::<f64>::thesis(), QuadraticPassiveForceLength::<f32>::thesis());
    check_floats_agree(|l| passive.0.force(l), |l| passive.1.force(l), lengths, 4000, tol).unwrap();
    let de_groote =
        (DeGrooteActiveForceLength::<f64>::default(), DeGrooteActiveForceLength::<f32>::default());
    check_floats_agree(|l| de_groote.0.force(l), |l| de_groote.1.force(l), lengths, 4000, tol).unwrap();
    let millard = (MillardActiveForceLength::<f64>::default(), MillardActiveForceLength::<f32>::default());
    check_floats_agree(|l| millard.0.force(l), |l| millard.1.force(l), lengths, 4000, tol).unwrap();
    let hill = (HillForceVelocity::<f64>::one_element(), HillForceVelocity::<f32>::one_element());
    check_floats_agree(|v| hill.0.force(v), |v| hill.1.force(v), (-10.0, 10.0), 4000, tol).unwrap();
    let tendon = (
        DeGrooteTendon::<f64>::opensim(0.3, 1000.0).unwrap(),
        DeGrooteTendon::<f32>::opensim(0.3, 1000.0).unwrap(),
    );
    check_floats_agree(
        |l| tendon.0.force(l) / 1000.0,
        |l| tendon.1.force(l) / 1000.0,
        (0.29, 0.33),
        4000,
        tol,
    )
    .unwrap();
}

/// The checks find what they name: a curve that is NaN somewhere, a force-velocity curve that
/// is not 1 at rest, a tendon whose stiffness is not its slope, a geometry that does not
/// return its initial state.
#[test]
fn the_checks_fail_where_they_should() {
    struct Holed;
    impl ForceLength<f64> for Holed {
        fn force(&self, l: f64) -> f64 {
            if (2.0..2.01).contains(&l) { f64::NAN } else { 0.5 }
        }
    }
    let e = check_force_length(&Holed, &ForceLengthChecks::default()).unwrap_err();
    assert_eq!(e.property, "finite and non-negative on the domain", "{e}");

    struct Tired;
    impl ForceVelocity<f64> for Tired {
        fn force(&self, v: f64) -> f64 {
            0.9 + 0.01 * v
        }
    }
    let e = check_force_velocity(&Tired, &ForceVelocityChecks::default()).unwrap_err();
    assert_eq!(e.property, "1 at rest", "{e}");

    struct Stiff;
    impl Tendon<f64> for Stiff {
        fn force(&self, l: f64) -> f64 {
            1e5 * (l - 0.2).max(0.0)
        }
        fn stiffness(&self, _: f64) -> f64 {
            2e5
        }
        fn slack_length(&self) -> f64 {
            0.2
        }
    }
    let e = check_tendon(&Stiff, &TendonChecks::default()).unwrap_err();
    assert_eq!(e.property, "the stiffness is the force's slope", "{e}");

    struct Drifting;
    impl musculotendon::geometry::Geometry<f64> for Drifting {
        fn solve(
            &self,
            p: &musculotendon::geometry::StepProblem<'_, f64>,
        ) -> musculotendon::Result<musculotendon::geometry::StepSolution<f64>> {
            Ok(musculotendon::geometry::StepSolution {
                fascicle_length: 1.01 * p.initial.fascicle_length(),
                pennation: p.initial.pennation(),
                iterations: 0,
                residual: 0.0,
                normalized_fascicle_force: None,
            })
        }
    }
    let e = check_geometry(&Drifting, &GeometryChecks::default()).unwrap_err();
    assert_eq!(e.property, "the initial state at the initial belly length", "{e}");

    // A fast path that drops the passive force.
    struct Shortcut(ThesisOneElementMuscle<f64>);
    impl Scaled<f64> for Shortcut {
        fn parameters(&self) -> &MuscleParameters<f64> {
            self.0.parameters()
        }
    }
    impl FascicleForce<f64> for Shortcut {
        fn normalized_fascicle_force(&self, l: f64, v: f64, a: f64) -> f64 {
            self.0.normalized_fascicle_force(l, v, a)
        }
        fn separable_active(&self) -> Option<&dyn SeparableActive<f64>> {
            Some(self)
        }
    }
    impl SeparableActive<f64> for Shortcut {
        fn active_expansion(&self, l: f64) -> Option<musculotendon::force_length::LocalExpansion<f64>> {
            self.0.active_expansion(l)
        }
        fn normalized_fascicle_force_with_active(&self, fa: f64, l: f64, v: f64, a: f64) -> f64 {
            self.0.normalized_fascicle_force_with_active(fa, l, v, a)
                - QuadraticPassiveForceLength::thesis().force(l)
        }
    }
    let muscle = Shortcut(OneElementMuscle::thesis(
        MuscleParameters::from_fascicle_slack_length(1000.0, 0.05).unwrap(),
    ));
    let e = check_fascicle_force(&muscle, &FascicleForceChecks::default()).unwrap_err();
    assert_eq!(e.property, "the expansion hook agrees with the force", "{e}");
}
