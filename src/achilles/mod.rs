//! In vivo Achilles tendon (AT) force from ultrasound: the thesis's chapter 2
//! method (sections 2.2.2–2.2.5, Eq. 2-1, 2-2; section 3.2.5, Eq. 3-11).
//!
//! The pipeline a user follows:
//!
//! 1. **Tendon length in 3D** ([`calcaneus_insertion`], [`probe_pose`],
//!    [`image_point_to_lab`], [`tendon_length`]): the AT insertion from the
//!    calcaneus marker corrected for marker height and skin thickness; the
//!    muscle-tendon junction (MTJ) digitised in the ultrasound image, mapped
//!    through the image-to-probe calibration and the probe's marker triad;
//!    AT length is the distance between them (2.2.3–2.2.4).
//! 2. **Tendon properties**: slack length from cycling data, the mean AT length
//!    at 310° of the crank cycle ([`slack_length_from_cycling`]); linear
//!    stiffness from isometric ramps ([`linear_region_stiffness`],
//!    [`isometric_stiffness`]); the toe + linear two-segment fit of Figure 2-6
//!    ([`two_segment_fit`]). The thesis's tendon curve is
//!    [`PiecewiseLinearTendon`] (Eq. 2-1 / 3-11).
//! 3. **Force**: F_AT = c_e · F(l_AT), with the EMG scale factor c_e of Eq. 2-2
//!    ([`emg_scale_factor`]) from the trial excitations ([`trial_excitation`])
//!    and PCSA fractions ([`pcsa`](fn@pcsa), [`TricepsSurae::fractions`])
//!    ([`scaled_tendon_force`]); per muscle, the stiffness share of 3.2.5
//!    ([`muscle_specific_stiffness`]).
//! 4. **Checks against inverse dynamics** (2.2.5): tendon moment = force ×
//!    PCSA-weighted effective moment arm ([`effective_moment_arm`],
//!    [`tendon_moment`]); the ratio of peak moments ([`peak_moment_ratio`]);
//!    the "within 91 ± 10 %" classification ([`MomentCriterion`]); Fisher's
//!    exact test on the 2 × 2 tables of Figure 2-13 ([`fisher_exact`]).
//! 5. **Sensitivity** (Figure 2-14): peak-force change and onset shift over a
//!    grid of slack-length and stiffness changes ([`sensitivity`](fn@sensitivity)).
//!
//! Units: SI (m, N, N/m, N·m, rad). Crank angles in rad, increasing with
//! forward pedalling, 0 at top dead centre; any multiple of 2π is accepted.

mod fit;
mod geometry3d;
mod moments;
mod pcsa;
mod sensitivity;
mod slack;

pub use crate::emg::trial_excitation;
pub use crate::tendon::{PiecewiseLinearTendon, THESIS_TOE_STIFFNESS, THESIS_TOE_STRAIN};
pub use fit::{
    IsometricStiffness, LineFit, RampSelection, THESIS_TOE_FORCE_THRESHOLD, TwoSegmentFit,
    isometric_stiffness, line_fit, linear_region_stiffness, two_segment_fit,
};
pub use geometry3d::{calcaneus_insertion, image_point_to_lab, probe_pose, tendon_length};
pub use moments::{
    MAX_FISHER_COUNT, MomentCriterion, effective_moment_arm, effective_moment_arm_series, fisher_exact,
    peak_moment_ratio, tendon_moment,
};
pub use pcsa::{
    THESIS_GROUP_STIFFNESS, THESIS_TRICEPS_SURAE_SHARE, TricepsSurae, emg_scale_factor,
    muscle_specific_stiffness, pcsa, scaled_tendon_force,
};
pub use sensitivity::{
    Sensitivity, force_onset_angle, linear_onset_shift_force_change, sensitivity, slack_change_force_change,
};
pub use slack::{THESIS_SLACK_CRANK_ANGLE, slack_length_from_cycling, tendon_length_at_crank_angle};
