//! MuJoCo's muscle model as components: its length-gain, velocity and passive
//! curves (`mju_muscleGain`, `mju_muscleBias`) and its activation dynamics
//! (`mju_muscleDynamics`), parameterised as MuJoCo's `gainprm`/`biasprm` and
//! `dynprm` arrays are.
//!
//! [`MujocoMuscle`] holds one actuator's `prm` (nine numbers: `range[2]`,
//! `force`, `scale`, `lmin`, `lmax`, `vmax`, `fpmax`, `fvmax`), its
//! `lengthrange` and `acc0`, and evaluates MuJoCo's `gain` and `bias` exactly as
//! MuJoCo does, sign included: MuJoCo's actuator force is gain · act + bias and
//! a pulling muscle is negative. Its curves are also available as the crate's
//! components, positive and normalised ([`MujocoForceLength`],
//! [`MujocoForceVelocity`], [`MujocoPassiveForceLength`]), for use in
//! [`OneElementMuscle`](crate::muscle::OneElementMuscle) in place of the
//! thesis's curves; [`MujocoActivation`] implements
//! [`ActivationDynamics`].
//!
//! The tests in `tests/cross_validation.rs` compare every function here with
//! MuJoCo's own (`tests/data/generate_references.py`, `docs/validation.md`).
//!
//! Units: MuJoCo's actuator length and velocity are those of the transmission
//! (m and m/s for a tendon); L0 = (lengthrange₁ − lengthrange₀)/(range₁ − range₀)
//! is the optimal length, normalised length L = range₀ + (l − lengthrange₀)/L0
//! and normalised velocity V = v/(L0 v_max), v_max in L0/s (shortening negative).
//!
//! # Example
//! ```
//! use musculotendon::mujoco::MujocoMuscle;
//! // MuJoCo's default muscle on a tendon whose length spans 0.20–0.26 m, force = 1000 N.
//! let mut prm = MujocoMuscle::<f64>::DEFAULT_PRM;
//! prm[2] = 1000.0;
//! let muscle = MujocoMuscle::new(prm, [0.20, 0.26], 1.0)?;
//! assert!((muscle.optimal_length() - 0.2).abs() < 1e-12);       // 0.06 m / (1.05 − 0.75)
//! // At the optimal length and zero velocity the gain is −force.
//! let l_opt = 0.20 + (1.0 - 0.75) * muscle.optimal_length();
//! assert!((muscle.gain(l_opt, 0.0) + 1000.0).abs() < 1e-9);
//! assert_eq!(muscle.bias(l_opt), 0.0);
//! # Ok::<(), musculotendon::Error>(())
//! ```

use crate::activation::{Activation, ActivationDynamics, Excitation};
use crate::error::Result;
use crate::force_length::ForceLength;
use crate::force_velocity::ForceVelocity;
use crate::num::lit;
use crate::series::{check_parameter, check_positive_parameter};
use num_traits::Float;

/// MuJoCo's `mjMINVAL`, the floor of every denominator in its muscle functions.
const MINVAL: f64 = 1e-15;

/// `mjMAX(mjMINVAL, x)`.
#[inline]
fn floor_min<T: Float>(x: T) -> T {
    let m = lit::<T>(MINVAL);
    if m > x { m } else { x }
}

/// `mju_muscleGainLength`: MuJoCo's piecewise-quadratic length curve, four
/// half-parabolas joined at lmin, (lmin + 1)/2, 1, (1 + lmax)/2, lmax.
#[inline]
fn gain_length<T: Float>(length: T, lmin: T, lmax: T) -> T {
    if lmin <= length && length <= lmax {
        let half = lit::<T>(0.5);
        let one = T::one();
        let a = half * (lmin + one);
        let b = half * (one + lmax);
        if length <= a {
            let x = (length - lmin) / floor_min(a - lmin);
            half * x * x
        } else if length <= one {
            let x = (one - length) / floor_min(one - a);
            one - half * x * x
        } else if length <= b {
            let x = (length - one) / floor_min(b - one);
            one - half * x * x
        } else {
            let x = (lmax - length) / floor_min(lmax - b);
            half * x * x
        }
    } else {
        T::zero()
    }
}

/// MuJoCo's velocity curve in V = v/(L0 v_max): 0 below −1, (V + 1)² up to 0,
/// an inverted parabola up to fvmax − 1, then fvmax.
#[inline]
fn gain_velocity<T: Float>(v: T, fvmax: T) -> T {
    let one = T::one();
    let y = fvmax - one;
    if v <= -one {
        T::zero()
    } else if v <= T::zero() {
        (v + one) * (v + one)
    } else if v <= y {
        fvmax - (y - v) * (y - v) / floor_min(y)
    } else {
        fvmax
    }
}

/// MuJoCo's passive curve over `force · fpmax`: 0 up to L = 1, a half-parabola to
/// b = (1 + lmax)/2, linear beyond.
#[inline]
fn bias_length<T: Float>(length: T, lmax: T) -> T {
    let half = lit::<T>(0.5);
    let one = T::one();
    let b = half * (one + lmax);
    if length <= one {
        T::zero()
    } else if length <= b {
        let x = (length - one) / floor_min(b - one);
        half * x * x
    } else {
        let x = (length - b) / floor_min(b - one);
        half + x
    }
}

/// One MuJoCo muscle actuator: `prm` (MuJoCo's `gainprm`, equal to its
/// `biasprm` for muscles), `lengthrange` and `acc0`; evaluates
/// `mju_muscleGain` and `mju_muscleBias`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MujocoMuscle<T> {
    range: [T; 2],
    lengthrange: [T; 2],
    force: T,
    lmin: T,
    lmax: T,
    vmax: T,
    fpmax: T,
    fvmax: T,
    optimal_length: T,
}

impl<T: Float> MujocoMuscle<T> {
    /// MuJoCo's defaults for `<muscle>`: range (0.75, 1.05), force −1 (derive it
    /// from scale/acc0), scale 200, lmin 0.5, lmax 1.6, vmax 1.5, fpmax 1.3, fvmax 1.2.
    pub const DEFAULT_PRM: [f64; 9] = [0.75, 1.05, -1.0, 200.0, 0.5, 1.6, 1.5, 1.3, 1.2];

    /// From MuJoCo's nine `prm` values, the actuator's `lengthrange` (the
    /// transmission length range, m) and `acc0` (used only when `force` < 0,
    /// when the peak force is `scale / acc0`, as in MuJoCo).
    ///
    /// # Errors
    /// A value not finite or beyond ±10⁶ (a peak force `scale / acc0` above
    /// 10⁶ N too); range₀ ≥ range₁ or lengthrange₀ ≥ lengthrange₁;
    /// lmin outside [0, 1) or lmax ≤ 1; vmax ≤ 0; fpmax < 0; fvmax < 1; and for
    /// `force` < 0, `scale` < 0 or `acc0` ≤ 0.
    pub fn new(prm: [T; 9], lengthrange: [T; 2], acc0: T) -> Result<Self> {
        // Every value within ±10⁶ (MuJoCo's models use order 1 to 10⁴; beyond,
        // products such as force · fpmax overflow): then every force is finite.
        const NAMES: [&str; 9] =
            ["range[0]", "range[1]", "force", "scale", "lmin", "lmax", "vmax", "fpmax", "fvmax"];
        let bound = lit::<T>(1e6);
        for (name, value) in NAMES.iter().zip(prm).chain(
            [("lengthrange[0]", lengthrange[0]), ("lengthrange[1]", lengthrange[1])]
                .iter()
                .map(|(n, v)| (n, *v)),
        ) {
            check_parameter(name, value, "within ±1e6", |v| v.abs() <= bound)?;
        }
        let [r0, r1, force, scale, lmin, lmax, vmax, fpmax, fvmax] = prm;
        check_parameter("range[0]", r0, "finite", |_| true)?;
        check_parameter("range[1]", r1, "finite and > range[0]", |r| r > r0)?;
        check_parameter("lengthrange[0]", lengthrange[0], "finite", |_| true)?;
        check_parameter("lengthrange[1]", lengthrange[1], "finite and > lengthrange[0]", |l| {
            l > lengthrange[0]
        })?;
        check_parameter("force", force, "finite", |_| true)?;
        let force = if force < T::zero() {
            check_parameter("scale", scale, "finite and ≥ 0 (force < 0 uses scale / acc0)", |s| {
                s >= T::zero()
            })?;
            check_positive_parameter("acc0", acc0)?;
            let derived = scale / floor_min(acc0);
            check_parameter("scale / acc0 (the peak force it gives)", derived, "at most 1e6 N", |f| {
                f <= bound
            })?;
            derived
        } else {
            force
        };
        check_parameter("lmin", lmin, "in [0, 1)", |l| l >= T::zero() && l < T::one())?;
        check_parameter("lmax", lmax, "finite and > 1", |l| l > T::one())?;
        check_positive_parameter("vmax", vmax)?;
        check_parameter("fpmax", fpmax, "finite and ≥ 0", |f| f >= T::zero())?;
        check_parameter("fvmax", fvmax, "finite and ≥ 1", |f| f >= T::one())?;
        let optimal_length = (lengthrange[1] - lengthrange[0]) / floor_min(r1 - r0);
        Ok(Self { range: [r0, r1], lengthrange, force, lmin, lmax, vmax, fpmax, fvmax, optimal_length })
    }

    /// MuJoCo's default curves ([`DEFAULT_PRM`](Self::DEFAULT_PRM)) with an explicit
    /// peak force (N) on a transmission of `lengthrange` (m).
    ///
    /// # Errors
    /// As [`new`](Self::new); `force` negative.
    pub fn with_force(force: T, lengthrange: [T; 2]) -> Result<Self> {
        check_parameter("force", force, "finite and ≥ 0", |f| f >= T::zero())?;
        let mut prm = Self::DEFAULT_PRM.map(lit::<T>);
        prm[2] = force;
        Self::new(prm, lengthrange, T::one())
    }

    /// Peak active force, N (`force`, or `scale / acc0` when `force` < 0).
    pub fn peak_force(&self) -> T {
        self.force
    }

    /// Optimal length L0 = (lengthrange₁ − lengthrange₀)/(range₁ − range₀), m.
    pub fn optimal_length(&self) -> T {
        self.optimal_length
    }

    /// The operating range (range₀, range₁) in L0 units that `lengthrange` maps onto.
    pub fn range(&self) -> [T; 2] {
        self.range
    }

    /// The actuator's length range, m.
    pub fn lengthrange(&self) -> [T; 2] {
        self.lengthrange
    }

    /// Normalised length L = range₀ + (length − lengthrange₀)/L0.
    #[inline]
    pub fn normalized_length(&self, length: T) -> T {
        self.range[0] + (length - self.lengthrange[0]) / floor_min(self.optimal_length)
    }

    /// The crate's normalised velocity v̂ = velocity/L0 (in L0 per second),
    /// what [`force_velocity`](Self::force_velocity)'s component takes.
    #[inline]
    pub fn normalized_velocity(&self, velocity: T) -> T {
        velocity / floor_min(self.optimal_length)
    }

    /// MuJoCo's velocity V = velocity/(L0 v_max), what `mju_muscleGain` feeds its
    /// curve. (Not what [`force_velocity`](Self::force_velocity) takes: that is
    /// [`normalized_velocity`](Self::normalized_velocity), in L0/s.)
    #[inline]
    pub fn velocity_over_vmax(&self, velocity: T) -> T {
        velocity / floor_min(self.optimal_length * self.vmax)
    }

    /// `mju_muscleGain(len, vel, lengthrange, acc0, prm)`: −force · FL(L) · FV(V), in N.
    #[inline]
    pub fn gain(&self, length: T, velocity: T) -> T {
        let fl = gain_length(self.normalized_length(length), self.lmin, self.lmax);
        let fv = gain_velocity(self.velocity_over_vmax(velocity), self.fvmax);
        -self.force * fl * fv
    }

    /// `mju_muscleBias(len, lengthrange, acc0, prm)`: −force · fpmax · FP(L), in N.
    #[inline]
    pub fn bias(&self, length: T) -> T {
        // MuJoCo's expression and order of operations, so the values agree bit for bit.
        let l = self.normalized_length(length);
        let half = lit::<T>(0.5);
        let b = half * (T::one() + self.lmax);
        let scaled = -self.force * self.fpmax;
        if l <= T::one() {
            T::zero()
        } else if l <= b {
            let x = (l - T::one()) / floor_min(b - T::one());
            scaled * half * x * x
        } else {
            let x = (l - b) / floor_min(b - T::one());
            scaled * (half + x)
        }
    }

    /// MuJoCo's actuator force at `activation`: gain · act + bias, in N (negative pulls).
    #[inline]
    pub fn actuator_force(&self, length: T, velocity: T, activation: T) -> T {
        self.gain(length, velocity) * activation + self.bias(length)
    }

    /// The length-gain curve as a [`ForceLength`] component.
    pub fn active_force_length(&self) -> MujocoForceLength<T> {
        MujocoForceLength { lmin: self.lmin, lmax: self.lmax }
    }

    /// The velocity curve as a [`ForceVelocity`] component (v̂ in L0/s).
    pub fn force_velocity(&self) -> MujocoForceVelocity<T> {
        MujocoForceVelocity { vmax: self.vmax, fvmax: self.fvmax }
    }

    /// The passive curve, normalised by the peak force, as a [`ForceLength`] component.
    pub fn passive_force_length(&self) -> MujocoPassiveForceLength<T> {
        MujocoPassiveForceLength { lmax: self.lmax, fpmax: self.fpmax }
    }
}

/// MuJoCo's active length curve (`mju_muscleGainLength`): piecewise quadratic,
/// 0 outside [lmin, lmax], 1 at l̂ = 1, C¹ everywhere. Defaults lmin = 0.5, lmax = 1.6.
///
/// **Domain and range:** any finite l̂; values in [0, 1], 1 only at l̂ = 1.
///
/// # Example
/// ```
/// use musculotendon::{ForceLength, mujoco::MujocoForceLength};
/// let fl = MujocoForceLength::<f64>::default();
/// assert_eq!(fl.force(1.0), 1.0);
/// assert_eq!(fl.force(0.75), 0.5); // the joint of the two lower parabolas
/// assert_eq!(fl.force(1.7), 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MujocoForceLength<T> {
    lmin: T,
    lmax: T,
}

impl<T: Float> MujocoForceLength<T> {
    /// The curve on [lmin, lmax], lmin ∈ [0, 1), lmax > 1.
    ///
    /// # Errors
    /// lmin or lmax out of range or not finite.
    pub fn new(lmin: T, lmax: T) -> Result<Self> {
        check_parameter("lmin", lmin, "in [0, 1)", |l| l >= T::zero() && l < T::one())?;
        check_parameter("lmax", lmax, "finite and > 1", |l| l > T::one())?;
        Ok(Self { lmin, lmax })
    }
}

impl<T: Float> Default for MujocoForceLength<T> {
    /// MuJoCo's defaults, lmin = 0.5, lmax = 1.6.
    fn default() -> Self {
        Self { lmin: lit(0.5), lmax: lit(1.6) }
    }
}

impl<T: Float> ForceLength<T> for MujocoForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        gain_length(normalized_length, self.lmin, self.lmax)
    }
}

/// MuJoCo's velocity curve (inside `mju_muscleGain`) at v̂ in L0/s, with
/// V = v̂ / v_max: 0 for V ≤ −1, (V + 1)² up to 0, then a parabola rising to
/// fvmax at V = fvmax − 1 and constant beyond. Defaults v_max = 1.5 L0/s,
/// fvmax = 1.2.
///
/// **Domain and range:** any finite v̂; values in [0, fvmax], non-decreasing, 1 at rest.
///
/// # Example
/// ```
/// use musculotendon::{ForceVelocity, mujoco::MujocoForceVelocity};
/// let fv = MujocoForceVelocity::<f64>::default();
/// assert_eq!(fv.force(0.0), 1.0);
/// assert_eq!(fv.force(-0.75), 0.25); // V = −0.5
/// assert_eq!(fv.force(2.0), 1.2);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MujocoForceVelocity<T> {
    vmax: T,
    fvmax: T,
}

impl<T: Float> MujocoForceVelocity<T> {
    /// The curve for v_max (L0/s, > 0) and fvmax (≥ 1).
    ///
    /// # Errors
    /// v_max ≤ 0, fvmax < 1 or either not finite.
    pub fn new(vmax: T, fvmax: T) -> Result<Self> {
        check_positive_parameter("vmax", vmax)?;
        check_parameter("fvmax", fvmax, "finite and ≥ 1", |f| f >= T::one())?;
        Ok(Self { vmax, fvmax })
    }
}

impl<T: Float> Default for MujocoForceVelocity<T> {
    /// MuJoCo's defaults, v_max = 1.5 L0/s, fvmax = 1.2.
    fn default() -> Self {
        Self { vmax: lit(1.5), fvmax: lit(1.2) }
    }
}

impl<T: Float> ForceVelocity<T> for MujocoForceVelocity<T> {
    #[inline]
    fn force(&self, normalized_velocity: T) -> T {
        gain_velocity(normalized_velocity / self.vmax, self.fvmax)
    }
}

/// MuJoCo's passive curve (`mju_muscleBias`, normalised by the peak force and
/// made positive): 0 up to l̂ = 1, fpmax · ½x² with x = (l̂ − 1)/(b − 1) up to
/// b = (1 + lmax)/2, then linear, fpmax (½ + (l̂ − b)/(b − 1)). Defaults
/// lmax = 1.6, fpmax = 1.3.
///
/// **Domain and range:** any finite l̂; values ≥ 0, non-decreasing, 0 up to
/// l̂ = 1, unbounded beyond (linear).
///
/// # Example
/// ```
/// use musculotendon::{ForceLength, mujoco::MujocoPassiveForceLength};
/// let fp = MujocoPassiveForceLength::<f64>::default();
/// assert_eq!(fp.force(1.0), 0.0);
/// assert!((fp.force(1.3) - 0.65).abs() < 1e-15); // at b: fpmax / 2
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MujocoPassiveForceLength<T> {
    lmax: T,
    fpmax: T,
}

impl<T: Float> MujocoPassiveForceLength<T> {
    /// The curve for lmax (> 1) and fpmax (≥ 0).
    ///
    /// # Errors
    /// lmax ≤ 1, fpmax < 0 or either not finite.
    pub fn new(lmax: T, fpmax: T) -> Result<Self> {
        check_parameter("lmax", lmax, "finite and > 1", |l| l > T::one())?;
        check_parameter("fpmax", fpmax, "finite and ≥ 0", |f| f >= T::zero())?;
        Ok(Self { lmax, fpmax })
    }
}

impl<T: Float> Default for MujocoPassiveForceLength<T> {
    /// MuJoCo's defaults, lmax = 1.6, fpmax = 1.3.
    fn default() -> Self {
        Self { lmax: lit(1.6), fpmax: lit(1.3) }
    }
}

impl<T: Float> ForceLength<T> for MujocoPassiveForceLength<T> {
    #[inline]
    fn force(&self, normalized_length: T) -> T {
        self.fpmax * bias_length(normalized_length, self.lmax)
    }
}

/// MuJoCo's muscle activation dynamics (`mju_muscleDynamics`, after Millard et
/// al. 2013), `dynprm` = (τ_act, τ_deact, smoothing width w):
///
/// da/dt = (ũ − a)/τ,  τ_a = τ_act (0.5 + 1.5 ã),  τ_d = τ_deact / (0.5 + 1.5 ã),
///
/// with ũ and ã the control and activation clipped to [0, 1]. τ switches from
/// τ_d to τ_a where ũ − a crosses 0 (w = 0), or smoothly over |ũ − a| < w/2
/// through MuJoCo's quintic sigmoid (w > 0): τ = τ_d + (τ_a − τ_d) σ((ũ − a)/w + ½).
/// Defaults τ_act = 10 ms, τ_deact = 40 ms, w = 0.
///
/// [`step`](ActivationDynamics::step) integrates the equation over one step
/// with τ frozen at its start-of-step value (exact for a frozen τ: it never
/// overshoots ũ). MuJoCo's `mj_step` takes an explicit Euler step of the same
/// derivative; the two agree to O(Δt²) per step.
///
/// # Example
/// ```
/// use musculotendon::{Activation, ActivationDynamics, Excitation, mujoco::MujocoActivation};
/// let dynamics = MujocoActivation::<f64>::default();
/// // act = 0.2, ctrl = 0.7: τ = 0.01 (0.5 + 0.3) s.
/// assert!((dynamics.derivative(Activation(0.2), Excitation(0.7)) - 0.5 / 0.008).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MujocoActivation<T> {
    tau_act: T,
    tau_deact: T,
    smoothing_width: T,
}

impl<T: Float> MujocoActivation<T> {
    /// MuJoCo's default `dynprm`: (0.01, 0.04, 0).
    pub const DEFAULT_DYNPRM: [f64; 3] = [0.01, 0.04, 0.0];

    /// From `dynprm` = (τ_act, τ_deact, smoothing width): time constants in s (> 0),
    /// width ≥ 0 (0: hard switching).
    ///
    /// # Errors
    /// A time constant outside [10⁻⁴, 10] s ([`TIME_CONSTANT_RANGE`](crate::series::TIME_CONSTANT_RANGE)); a negative or non-finite width.
    pub fn new(dynprm: [T; 3]) -> Result<Self> {
        let [tau_act, tau_deact, smoothing_width] = dynprm;
        crate::series::check_time_constant("tau_act", tau_act)?;
        crate::series::check_time_constant("tau_deact", tau_deact)?;
        check_parameter("smoothing_width", smoothing_width, "finite and ≥ 0", |w| w >= T::zero())?;
        Ok(Self { tau_act, tau_deact, smoothing_width })
    }

    /// `dynprm` = (τ_act, τ_deact, smoothing width).
    pub fn dynprm(&self) -> [T; 3] {
        [self.tau_act, self.tau_deact, self.smoothing_width]
    }

    /// `mju_muscleDynamicsTimescale` at clipped activation `act_clipped` and
    /// excess excitation `dctrl` = ũ − a.
    #[inline]
    fn timescale(&self, act_clipped: T, dctrl: T) -> T {
        let factor = lit::<T>(0.5) + lit::<T>(1.5) * act_clipped;
        let tau_a = self.tau_act * factor;
        let tau_d = self.tau_deact / factor;
        if self.smoothing_width < lit(MINVAL) {
            if dctrl > T::zero() { tau_a } else { tau_d }
        } else {
            tau_d + (tau_a - tau_d) * sigmoid(dctrl / self.smoothing_width + lit(0.5))
        }
    }
}

impl<T: Float> Default for MujocoActivation<T> {
    /// MuJoCo's defaults, [`DEFAULT_DYNPRM`](Self::DEFAULT_DYNPRM).
    fn default() -> Self {
        Self { tau_act: lit(0.01), tau_deact: lit(0.04), smoothing_width: T::zero() }
    }
}

/// `mju_sigmoid`: 0 below 0, 1 above 1, the quintic smoothstep 6x⁵ − 15x⁴ + 10x³ between.
#[inline]
fn sigmoid<T: Float>(x: T) -> T {
    if x <= T::zero() {
        T::zero()
    } else if x >= T::one() {
        T::one()
    } else {
        x * x * x * (lit::<T>(3.0) * x * (lit::<T>(2.0) * x - lit(5.0)) + lit(10.0))
    }
}

/// `mju_clip(x, 0, 1)`.
#[inline]
fn clip_unit<T: Float>(x: T) -> T {
    if x < T::zero() {
        T::zero()
    } else if x > T::one() {
        T::one()
    } else {
        x
    }
}

impl<T: Float> ActivationDynamics<T> for MujocoActivation<T> {
    #[inline]
    fn derivative(&self, Activation(activation): Activation<T>, Excitation(excitation): Excitation<T>) -> T {
        let dctrl = clip_unit(excitation) - activation;
        dctrl / floor_min(self.timescale(clip_unit(activation), dctrl))
    }

    #[inline]
    fn step(
        &self,
        Activation(activation): Activation<T>,
        Excitation(excitation): Excitation<T>,
        dt: T,
    ) -> Activation<T> {
        let u = clip_unit(excitation);
        let tau = floor_min(self.timescale(clip_unit(activation), u - activation));
        Activation(u + (activation - u) * (-dt / tau).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn the_muscles_normalized_velocity_is_what_its_force_velocity_component_takes() {
        // (It was MuJoCo's V = v/(L0 vmax), which the component divides by vmax again.)
        let m = MujocoMuscle::<f64>::with_force(1000.0, [0.2, 0.35]).unwrap();
        let length = 0.3;
        for v in [-0.9, -0.3, -0.05, 0.0, 0.1, 0.4] {
            let from_component = m.force_velocity().force(m.normalized_velocity(v));
            let from_gain = m.gain(length, v) / m.gain(length, 0.0);
            assert_relative_eq!(from_component, from_gain, max_relative = 1e-12);
            assert_relative_eq!(
                m.velocity_over_vmax(v) * 1.5,
                m.normalized_velocity(v),
                max_relative = 1e-12
            ); // default vmax 1.5
        }
    }

    #[test]
    fn curves_are_continuous_at_their_joints() {
        let fl = MujocoForceLength::<f64>::default();
        for joint in [0.5, 0.75, 1.0, 1.3, 1.6] {
            assert_relative_eq!(fl.force(joint - 1e-9), fl.force(joint + 1e-9), epsilon = 1e-8);
        }
        let fv = MujocoForceVelocity::<f64>::default();
        for joint in [-1.5, 0.0, 0.3] {
            assert_relative_eq!(fv.force(joint - 1e-9), fv.force(joint + 1e-9), epsilon = 1e-8);
        }
        let fp = MujocoPassiveForceLength::<f64>::default();
        for joint in [1.0, 1.3] {
            assert_relative_eq!(fp.force(joint - 1e-9), fp.force(joint + 1e-9), epsilon = 1e-8);
        }
    }

    #[test]
    fn components_reproduce_gain_and_bias() {
        let m =
            MujocoMuscle::new([0.6, 1.2, 1179.0, 200.0, 0.4, 1.8, 7.5, 1.0, 1.5], [0.04, 0.08], 1.0).unwrap();
        let (fl, fv, fp) = (m.active_force_length(), m.force_velocity(), m.passive_force_length());
        for i in 0..50 {
            let len = 0.03 + 0.001 * i as f64;
            let vel = -0.3 + 0.013 * i as f64;
            let l_hat = m.normalized_length(len);
            let v_hat = vel / m.optimal_length(); // L0/s
            assert_relative_eq!(
                m.gain(len, vel),
                -m.peak_force() * fl.force(l_hat) * fv.force(v_hat),
                max_relative = 1e-12,
                epsilon = 1e-9
            );
            assert_relative_eq!(m.bias(len), -m.peak_force() * fp.force(l_hat), max_relative = 1e-12);
        }
    }

    #[test]
    fn force_from_scale_and_acc0() {
        let m = MujocoMuscle::new(MujocoMuscle::<f64>::DEFAULT_PRM, [0.2, 0.26], 25.0).unwrap();
        assert_relative_eq!(m.peak_force(), 8.0);
        assert!(MujocoMuscle::new(MujocoMuscle::<f64>::DEFAULT_PRM, [0.2, 0.26], 0.0).is_err());
        assert!(MujocoMuscle::new(MujocoMuscle::<f64>::DEFAULT_PRM, [0.26, 0.2], 1.0).is_err());
        let mut bad = MujocoMuscle::<f64>::DEFAULT_PRM;
        bad[5] = 0.9; // lmax ≤ 1
        assert!(MujocoMuscle::new(bad, [0.2, 0.26], 1.0).is_err());
    }

    #[test]
    fn smooth_switching_lies_between_the_time_constants() {
        let hard = MujocoActivation::<f64>::default();
        let smooth = MujocoActivation::new([0.01, 0.04, 0.4]).unwrap();
        // Far from the switch (|ũ − a| > w/2) the two agree.
        assert_relative_eq!(
            smooth.derivative(Activation(0.1), Excitation(0.9)),
            hard.derivative(Activation(0.1), Excitation(0.9)),
            max_relative = 1e-15
        );
        assert_relative_eq!(
            smooth.derivative(Activation(0.9), Excitation(0.1)),
            hard.derivative(Activation(0.9), Excitation(0.1)),
            max_relative = 1e-15
        );
        // Near it the rate lies between the pure activation and deactivation rates.
        let (a, u) = (0.5, 0.55);
        let factor = 0.5 + 1.5 * a;
        let (fast, slow) = ((u - a) / (0.01 * factor), (u - a) * factor / 0.04);
        let rate = smooth.derivative(Activation(a), Excitation(u));
        assert!(rate < fast && rate > slow, "{slow} < {rate} < {fast}");
        let mut act = 0.0;
        for _ in 0..1000 {
            act = smooth.step(Activation(act), Excitation(0.6), 1e-3).0;
        }
        assert_relative_eq!(act, 0.6, epsilon = 1e-12);
    }
}

crate::persist::serde_via_constructor!(
    MujocoMuscle {
        range: [T; 2],
        lengthrange: [T; 2],
        force: T,
        lmin: T,
        lmax: T,
        vmax: T,
        fpmax: T,
        fvmax: T,
    },
    |s| Record {
        range: s.range,
        lengthrange: s.lengthrange,
        force: s.force,
        lmin: s.lmin,
        lmax: s.lmax,
        vmax: s.vmax,
        fpmax: s.fpmax,
        fvmax: s.fvmax,
    },
    // (The stored force is the peak force itself: `scale` and `acc0` are not needed again.)
    |r| MujocoMuscle::new(
        [r.range[0], r.range[1], r.force, T::zero(), r.lmin, r.lmax, r.vmax, r.fpmax, r.fvmax],
        r.lengthrange,
        T::one(),
    ),
);

crate::persist::serde_via_constructor!(
    MujocoForceLength { lmin: T, lmax: T },
    |s| Record { lmin: s.lmin, lmax: s.lmax },
    |r| MujocoForceLength::new(r.lmin, r.lmax),
);

crate::persist::serde_via_constructor!(
    MujocoForceVelocity { vmax: T, fvmax: T },
    |s| Record { vmax: s.vmax, fvmax: s.fvmax },
    |r| MujocoForceVelocity::new(r.vmax, r.fvmax),
);

crate::persist::serde_via_constructor!(
    MujocoPassiveForceLength { lmax: T, fpmax: T },
    |s| Record { lmax: s.lmax, fpmax: s.fpmax },
    |r| MujocoPassiveForceLength::new(r.lmax, r.fpmax),
);

crate::persist::serde_via_constructor!(
    MujocoActivation { dynprm: [T; 3] },
    |s| Record { dynprm: [s.tau_act, s.tau_deact, s.smoothing_width] },
    |r| MujocoActivation::new(r.dynprm),
);
