//! The synthetic chapter 2 lab's leg: OpenSim's Rajagopal et al. (2016) ankle
//! muscles (built on Arnold et al. 2010, the model the thesis scaled, 2.2.2)
//! as polynomial paths, scaled to a subject, and a planar pedalling linkage
//! that turns crank angle into knee and ankle angles.

use super::rajagopal;
use crate::achilles::TricepsSurae;
use crate::error::Result;
use crate::musculotendon::PolynomialPath;
use crate::series::check_input;

/// Height of the subject Rajagopal et al.'s (2016) model represents: 1.70 m.
pub const RAJAGOPAL_HEIGHT: f64 = 1.70;
/// Body mass of that subject: 75 kg.
pub const RAJAGOPAL_MASS: f64 = 75.0;
/// Specific tension the model's maximum isometric forces were built with
/// (F_max = σ V / l_opt): 60 N/cm², in Pa.
pub const RAJAGOPAL_SPECIFIC_TENSION: f64 = 6.0e5;
/// The thesis's specific tension (Spector et al. 1980; Roy et al. 1982;
/// 2.2.3, Figure 2-5): 225 kPa, in Pa.
pub const THESIS_SPECIFIC_TENSION: f64 = 2.25e5;

/// Total muscle volume of one leg (cm³) from height (m) and mass (kg):
/// V = 47 · m · h + 1285 (Handsfield et al. 2014; 2.2.3).
pub fn handsfield_leg_volume(height: f64, mass: f64) -> f64 {
    47.0 * mass * height + 1285.0
}

/// The muscles crossing the ankle in the synthetic chapter 2 lab (Rajagopal
/// et al. 2016's names in [`opensim_name`](Self::opensim_name)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AnkleMuscle {
    /// Medial gastrocnemius (`gasmed_r`).
    MedialGastrocnemius,
    /// Lateral gastrocnemius (`gaslat_r`).
    LateralGastrocnemius,
    /// Soleus (`soleus_r`).
    Soleus,
    /// Tibialis anterior (`tibant_r`), a dorsiflexor.
    TibialisAnterior,
    /// Flexor digitorum longus (`fdl_r`).
    FlexorDigitorumLongus,
    /// Flexor hallucis longus (`fhl_r`).
    FlexorHallucisLongus,
    /// Peroneus brevis (`perbrev_r`).
    PeroneusBrevis,
    /// Peroneus longus (`perlong_r`).
    PeroneusLongus,
    /// Tibialis posterior (`tibpost_r`).
    TibialisPosterior,
}

impl AnkleMuscle {
    /// Every muscle, in the model's order.
    pub const ALL: [Self; 9] = [
        Self::MedialGastrocnemius,
        Self::LateralGastrocnemius,
        Self::Soleus,
        Self::TibialisAnterior,
        Self::FlexorDigitorumLongus,
        Self::FlexorHallucisLongus,
        Self::PeroneusBrevis,
        Self::PeroneusLongus,
        Self::TibialisPosterior,
    ];

    fn index(self) -> usize {
        self as usize
    }

    /// The muscle's name in the OpenSim model.
    pub fn opensim_name(self) -> &'static str {
        rajagopal::MUSCLES[self.index()]
    }

    /// MG, LG or SOL.
    pub fn is_triceps_surae(self) -> bool {
        matches!(self, Self::MedialGastrocnemius | Self::LateralGastrocnemius | Self::Soleus)
    }

    /// Every muscle but the tibialis anterior: the thesis's eight plantarflexors (2.2.3).
    pub fn is_plantarflexor(self) -> bool {
        self != Self::TibialisAnterior
    }
}

/// A subject's ankle muscles: the Rajagopal model's paths scaled by height, and
/// muscle volumes scaled by Handsfield et al.'s (2014) regression, each
/// muscle keeping its share of the leg's volume (the thesis's procedure, 2.2.3).
#[derive(Debug, Clone, PartialEq)]
pub struct ScaledLeg {
    height: f64,
    mass: f64,
    paths: Vec<PolynomialPath<f64, 2>>,
    volumes: [f64; 9],
}

impl ScaledLeg {
    /// The model scaled to a subject of `height` (m) and `mass` (kg): lengths ×
    /// height / [`RAJAGOPAL_HEIGHT`], volumes × [`handsfield_leg_volume`]
    /// ratio; the model's own volumes are F_max l_opt / [`RAJAGOPAL_SPECIFIC_TENSION`].
    ///
    /// # Errors
    /// A height outside [1, 2.5] m or a mass outside [30, 200] kg.
    pub fn new(height: f64, mass: f64) -> Result<Self> {
        check_input("height", height, "in [1, 2.5] m", |h| (1.0..=2.5).contains(&h))?;
        check_input("mass", mass, "in [30, 200] kg", |m| (30.0..=200.0).contains(&m))?;
        let length_scale = height / RAJAGOPAL_HEIGHT;
        let volume_scale =
            handsfield_leg_volume(height, mass) / handsfield_leg_volume(RAJAGOPAL_HEIGHT, RAJAGOPAL_MASS);
        let paths = rajagopal::LENGTH_POLYNOMIALS
            .iter()
            .map(|c| {
                PolynomialPath::new(
                    rajagopal::DEGREE,
                    c.iter().map(|v| v * length_scale).collect(),
                    rajagopal::BOUNDS,
                )
            })
            .collect::<Result<Vec<_>>>()?;
        let mut volumes = [0.0; 9];
        for (v, p) in volumes.iter_mut().zip(rajagopal::PROPERTIES) {
            *v = p[0] * p[1] / RAJAGOPAL_SPECIFIC_TENSION * volume_scale;
        }
        Ok(Self { height, mass, paths, volumes })
    }

    /// Height, m.
    pub fn height(&self) -> f64 {
        self.height
    }

    /// Body mass, kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The muscle's path in (knee flexion, ankle dorsiflexion), rad; its moment
    /// arms have OpenSim's sign (r = −∂l/∂q: plantarflexors negative about the ankle).
    pub fn path(&self, muscle: AnkleMuscle) -> &PolynomialPath<f64, 2> {
        &self.paths[muscle.index()]
    }

    /// MTU length (m) and plantarflexion moment arm (m, positive for a
    /// plantarflexor: −r about ankle dorsiflexion) at knee flexion and ankle
    /// dorsiflexion (rad), clamped into the path's range.
    pub fn length_and_plantarflexion_arm(
        &self,
        muscle: AnkleMuscle,
        knee_flexion: f64,
        ankle: f64,
    ) -> (f64, f64) {
        let [k, a] = rajagopal::BOUNDS;
        let q = [knee_flexion.clamp(k[0], k[1]), ankle.clamp(a[0], a[1])];
        let (l, r) = self.path(muscle).length_and_moment_arms(&q);
        (l, -r[1])
    }

    /// Muscle volume, m³.
    pub fn volume(&self, muscle: AnkleMuscle) -> f64 {
        self.volumes[muscle.index()]
    }

    /// Optimal fibre length, m (scaled with height).
    pub fn optimal_fiber_length(&self, muscle: AnkleMuscle) -> f64 {
        rajagopal::PROPERTIES[muscle.index()][1] * self.height / RAJAGOPAL_HEIGHT
    }

    /// Maximum isometric force σ V / l_opt (N) at specific tension σ (Pa; the
    /// thesis's is [`THESIS_SPECIFIC_TENSION`]).
    pub fn max_isometric_force(&self, muscle: AnkleMuscle, specific_tension: f64) -> f64 {
        specific_tension * self.volume(muscle) / self.optimal_fiber_length(muscle)
    }

    /// PCSAs V / l_opt (m²) of the triceps surae (Eq. 2-2's Â are their fractions).
    pub fn triceps_surae_pcsa(&self) -> TricepsSurae<f64> {
        let a = |m: AnkleMuscle| self.volume(m) / self.optimal_fiber_length(m);
        TricepsSurae {
            medial_gastrocnemius: a(AnkleMuscle::MedialGastrocnemius),
            lateral_gastrocnemius: a(AnkleMuscle::LateralGastrocnemius),
            soleus: a(AnkleMuscle::Soleus),
        }
    }

    /// Maximum isometric plantarflexion moment (N·m) of the muscles `include`
    /// selects, at knee flexion and ankle dorsiflexion (rad): Σ F_max r
    /// (Figure 2-5's moment-generating capacity).
    pub fn max_isometric_moment(
        &self,
        include: impl Fn(AnkleMuscle) -> bool,
        knee_flexion: f64,
        ankle: f64,
        specific_tension: f64,
    ) -> f64 {
        AnkleMuscle::ALL
            .into_iter()
            .filter(|&m| include(m))
            .map(|m| {
                self.max_isometric_force(m, specific_tension)
                    * self.length_and_plantarflexion_arm(m, knee_flexion, ankle).1
            })
            .sum()
    }
}

/// A planar bicycle and leg (sagittal plane, x forward, y up, origin at the
/// bottom bracket): crank length, the hip above and behind the bracket, thigh,
/// shank and the ankle-to-pedal-spindle vector scaled with height
/// (Winter's segment proportions), and an ankle pattern over the crank cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pedalling {
    /// Crank length, m.
    pub crank_length: f64,
    /// Hip joint centre relative to the bottom bracket, m.
    pub hip: [f64; 2],
    /// Hip-to-knee length, m.
    pub thigh: f64,
    /// Knee-to-ankle length, m.
    pub shank: f64,
    /// Ankle-to-pedal-spindle distance, m.
    pub foot: f64,
    /// Angle between the shank (ankle to knee) and the ankle-to-spindle line at
    /// 0° ankle dorsiflexion, rad.
    pub foot_angle_at_neutral: f64,
    /// Mean ankle dorsiflexion over the cycle, rad.
    pub ankle_mean: f64,
    /// Ankle dorsiflexion amplitude, rad.
    pub ankle_amplitude: f64,
    /// Crank angle of the most dorsiflexed ankle, rad.
    pub ankle_phase: f64,
}

impl Pedalling {
    /// A subject of `height` (m) on a road bike fitted to them (73° seat tube,
    /// hip 0.433 × height from the bottom bracket, 170 mm cranks at 1.70 m, the
    /// whole linkage scaled with height: knee flexion 35–118°) with a typical
    /// ankling pattern (−8 ± 10°, most dorsiflexed at 60°).
    pub fn for_height(height: f64) -> Self {
        let s = height / RAJAGOPAL_HEIGHT;
        let saddle = 0.433 * height;
        let seat = 73f64.to_radians();
        Self {
            crank_length: 0.17 * s,
            hip: [-saddle * seat.cos(), saddle * seat.sin()],
            thigh: 0.245 * height,
            shank: 0.246 * height,
            foot: 0.135 * s,
            foot_angle_at_neutral: 115f64.to_radians(),
            ankle_mean: (-8f64).to_radians(),
            ankle_amplitude: 10f64.to_radians(),
            ankle_phase: 60f64.to_radians(),
        }
    }

    /// Knee flexion and ankle dorsiflexion (rad) at crank angle `theta` (rad, 0 at
    /// top dead centre, increasing through the downstroke): the ankle from the
    /// pattern, the knee from the hip-knee-spindle triangle closed by it.
    /// `None` where the leg cannot reach the pedal.
    pub fn joint_angles(&self, theta: f64) -> Option<(f64, f64)> {
        let ankle = self.ankle_mean + self.ankle_amplitude * (theta - self.ankle_phase).cos();
        let pedal = [self.crank_length * theta.sin(), self.crank_length * theta.cos()];
        // Knee-to-spindle distance across the ankle.
        let gamma = self.foot_angle_at_neutral - ankle;
        let knee_spindle = (self.shank * self.shank + self.foot * self.foot
            - 2.0 * self.shank * self.foot * gamma.cos())
        .sqrt();
        let (dx, dy) = (pedal[0] - self.hip[0], pedal[1] - self.hip[1]);
        let reach = dx.hypot(dy);
        if reach >= self.thigh + knee_spindle || reach <= (self.thigh - knee_spindle).abs() {
            return None;
        }
        // Angle at the hip between hip→spindle and hip→knee (knee forward).
        let at_hip = ((self.thigh * self.thigh + reach * reach - knee_spindle * knee_spindle)
            / (2.0 * self.thigh * reach))
            .acos();
        let direction = dy.atan2(dx) + at_hip;
        let knee = [self.hip[0] + self.thigh * direction.cos(), self.hip[1] + self.thigh * direction.sin()];
        // Angle at the knee between knee→spindle and knee→ankle (ankle behind the spindle line).
        let at_knee = ((self.shank * self.shank + knee_spindle * knee_spindle - self.foot * self.foot)
            / (2.0 * self.shank * knee_spindle))
            .acos();
        let to_spindle = (pedal[1] - knee[1]).atan2(pedal[0] - knee[0]);
        let shank_direction = to_spindle - at_knee;
        let thigh_direction = (knee[1] - self.hip[1]).atan2(knee[0] - self.hip[0]);
        let flexion = (thigh_direction - shank_direction).rem_euclid(core::f64::consts::TAU);
        Some((flexion.min(core::f64::consts::TAU - flexion), ankle))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_triceps_surae_are_about_91_percent_of_the_plantarflexors() {
        // Figure 2-5 / 2.2.3: 91 % of the capacity, consistent across angles.
        let leg = ScaledLeg::new(1.67, 65.8).unwrap();
        for ankle in [5.0f64, 0.0, -10.0, -20.0] {
            let (k, a) = (50f64.to_radians(), ankle.to_radians());
            let all = leg.max_isometric_moment(AnkleMuscle::is_plantarflexor, k, a, THESIS_SPECIFIC_TENSION);
            let ts = leg.max_isometric_moment(AnkleMuscle::is_triceps_surae, k, a, THESIS_SPECIFIC_TENSION);
            assert!((0.88..0.93).contains(&(ts / all)), "{ankle}: {}", ts / all);
        }
    }

    #[test]
    fn scaled_forces_are_near_table_2_1() {
        // Subject 1 of Table 2-1: 1.67 m, 65.8 kg, F_max (MG + LG + SOL) 3650 N.
        let leg = ScaledLeg::new(1.67, 65.8).unwrap();
        let f: f64 =
            [AnkleMuscle::MedialGastrocnemius, AnkleMuscle::LateralGastrocnemius, AnkleMuscle::Soleus]
                .into_iter()
                .map(|m| leg.max_isometric_force(m, THESIS_SPECIFIC_TENSION))
                .sum();
        assert_relative_eq!(f, 3650.0, max_relative = 0.05);
    }

    #[test]
    fn pedalling_kinematics_are_in_the_cycling_range() {
        let p = Pedalling::for_height(1.67);
        let knee: Vec<f64> =
            (0..360).map(|d| p.joint_angles(f64::from(d).to_radians()).unwrap().0.to_degrees()).collect();
        let (lo, hi) = knee.iter().fold((f64::MAX, f64::MIN), |(a, b), &k| (a.min(k), b.max(k)));
        // Knee flexion ~30–40° near bottom dead centre, ~105–115° near top dead centre.
        assert!((25.0..45.0).contains(&lo) && (100.0..120.0).contains(&hi), "{lo} {hi}");
        let at = |d: usize| knee[d];
        assert!(at(0) > at(180));
        assert!(ScaledLeg::new(0.5, 60.0).is_err() && ScaledLeg::new(1.7, f64::NAN).is_err());
    }
}
