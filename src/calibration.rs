//! Calibration: bounded non-linear least squares over named parameters, with
//! the statistics a fit is judged by.
//!
//! [`least_squares`] minimises ½ Σ rᵢ(p)² over parameters p, each within its
//! bounds, by Levenberg–Marquardt (the `levenberg-marquardt` crate, a port of
//! MINPACK's `lmder`). Bounds are kept by the transformation MINUIT uses:
//! p = lo + (hi − lo)(1 + sin θ)/2 with θ unbounded, so the optimiser never
//! evaluates the model outside them. Priors (regularisation toward
//! literature values) are residuals (p − p̂)/σ appended to the model's.
//!
//! A [`Fit`] reports the values, the residuals and their RMS, the Jacobian in
//! the parameters' own units at the solution (central differences), the
//! standard errors and correlations from s² (JᵀJ)⁻¹, the condition number of
//! J with a warning where parameters are not identifiable, the parameters
//! that ended at a bound, the evaluations and why the optimiser stopped.
//! Non-finite residuals stop the fit with an error naming the parameter
//! values that produced them.
//!
//! # Example
//! ```
//! use musculotendon::calibration::{least_squares, FitSettings, Parameter};
//! // y = a e^{−k t} observed without noise: the fit recovers a and k.
//! let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.1).collect();
//! let y: Vec<f64> = t.iter().map(|t| 2.0 * (-1.5 * t).exp()).collect();
//! let parameters = [Parameter::new("a", 1.0, 0.1, 10.0)?, Parameter::new("k", 0.5, 0.01, 5.0)?];
//! let fit = least_squares(&parameters, &[], y.len(), &FitSettings::default(), |p, r| {
//!     for ((r, t), y) in r.iter_mut().zip(&t).zip(&y) {
//!         *r = p[0] * (-p[1] * t).exp() - y;
//!     }
//!     Ok(())
//! })?;
//! assert!((fit.values[0] - 2.0).abs() < 1e-8 && (fit.values[1] - 1.5).abs() < 1e-8);
//! # Ok::<(), musculotendon::Error>(())
//! ```

use crate::error::{Error, FitFault, Result, TrialFault};
use core::cell::RefCell;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra034::{DMatrix, DVector, Dyn, Owned};

/// The most parameters [`least_squares`] and [`calibrate`] fit (512): each
/// Jacobian costs a model evaluation per parameter and a decomposition of
/// O(m n²).
pub const MAX_PARAMETERS: usize = 512;

/// The most entries (residuals, priors included, × parameters) of the
/// Jacobian a fit forms (2²⁴, 128 MiB of f64; the fit keeps a few copies).
pub const MAX_JACOBIAN_ENTRIES: usize = 1 << 24;

/// The most starts [`calibrate`] runs (4096): each is a whole fit.
pub const MAX_STARTS: usize = 4096;

/// A parameter to fit: its name, starting value and bounds (lower < upper,
/// upper − lower finite; the start within them).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Parameter {
    /// The parameter's name (reported in the fit and in errors).
    pub name: String,
    /// The starting value.
    pub start: f64,
    /// The lower bound.
    pub lower: f64,
    /// The upper bound.
    pub upper: f64,
}

impl Parameter {
    /// A parameter `name` starting at `start` within [`lower`, `upper`].
    ///
    /// # Errors
    /// A bound not finite, lower ≥ upper, bounds so far apart that upper −
    /// lower overflows, or the start outside the bounds.
    pub fn new(name: &str, start: f64, lower: f64, upper: f64) -> Result<Self> {
        let p = Self { name: name.to_owned(), start, lower, upper };
        p.check()?;
        Ok(p)
    }

    fn check(&self) -> Result<()> {
        let bad = |expected: &'static str, value: f64| Error::Fit {
            fault: FitFault::Parameter { name: self.name.clone(), expected },
            parameters: vec![(self.name.clone(), value)],
        };
        if !(self.lower.is_finite() && self.upper.is_finite() && self.lower < self.upper) {
            return Err(bad("bounds must be finite with lower < upper", self.lower));
        }
        // (The parameter is mapped through upper − lower: a width that overflows would be NaN.)
        if !(self.upper - self.lower).is_finite() {
            return Err(bad("bounds must be less than f64::MAX apart (upper − lower finite)", self.upper));
        }
        if !(self.start >= self.lower && self.start <= self.upper) {
            return Err(bad("the start is outside the bounds", self.start));
        }
        Ok(())
    }

    /// p of θ (MINUIT's transformation).
    fn of_theta(&self, theta: f64) -> f64 {
        (self.lower + (self.upper - self.lower) * (1.0 + theta.sin()) / 2.0).clamp(self.lower, self.upper)
    }

    /// θ of p.
    fn theta_of(&self, p: f64) -> f64 {
        (2.0 * (p - self.lower) / (self.upper - self.lower) - 1.0).clamp(-1.0, 1.0).asin()
    }
}

/// A prior on parameter `index`: the residual (p − value)/sigma joins the
/// model's (a Gaussian prior of mean `value` and standard deviation `sigma`;
/// regularisation toward a literature value).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Prior {
    /// The parameter's index in the parameter list.
    pub index: usize,
    /// The prior mean.
    pub value: f64,
    /// The prior standard deviation (> 0), in the parameter's units.
    pub sigma: f64,
}

/// How [`least_squares`] runs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct FitSettings {
    /// The relative tolerance on the cost and on the parameters (MINPACK's
    /// ftol and xtol; default 1e-10).
    pub tolerance: f64,
    /// The most model evaluations (default 2000; each Jacobian costs one per parameter).
    pub max_evaluations: usize,
    /// The relative step of the finite differences (default 1e-7).
    pub difference_step: f64,
    /// The condition number of J above which the fit warns that parameters
    /// are not identifiable (default 1e8).
    pub identifiability_limit: f64,
}

impl Default for FitSettings {
    fn default() -> Self {
        Self { tolerance: 1e-10, max_evaluations: 2000, difference_step: 1e-7, identifiability_limit: 1e8 }
    }
}

/// Why the optimiser stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Termination {
    /// The cost or the parameters changed by less than the tolerance.
    Converged,
    /// The residuals are orthogonal to the Jacobian's columns (a stationary point).
    Orthogonal,
    /// The residuals are zero.
    ResidualsZero,
    /// No further improvement is possible in floating point.
    NoImprovementPossible,
    /// The evaluation limit was reached (the values are the best so far; check them).
    EvaluationLimit,
}

/// A fitted calibration.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Fit {
    /// The parameter names, in order.
    pub names: Vec<String>,
    /// The fitted values.
    pub values: Vec<f64>,
    /// The model's residuals at the values (priors excluded).
    pub residuals: Vec<f64>,
    /// √(mean r²) of the model's residuals.
    pub rms: f64,
    /// The Jacobian ∂rᵢ/∂p_j at the values (rows: residuals, priors excluded).
    pub jacobian: Vec<Vec<f64>>,
    /// Standard errors √(s² (JᵀJ)⁻¹)_jj, s² = Σ r²/(m − n) (NaN where m ≤ n or J is singular).
    pub standard_errors: Vec<f64>,
    /// The parameters' correlation matrix (NaN where J is singular).
    pub correlation: Vec<Vec<f64>>,
    /// The condition number of J (its largest singular value over its smallest).
    pub condition_number: f64,
    /// Whether every parameter is identifiable: the condition number below
    /// [`FitSettings::identifiability_limit`] and J of full rank.
    pub identifiable: bool,
    /// The parameters within 1e-6 of their range from a bound.
    pub at_bound: Vec<bool>,
    /// Model evaluations (the Jacobians' included).
    pub evaluations: usize,
    /// Why the optimiser stopped.
    pub termination: Termination,
}

/// Fits `parameters` by minimising the sum of squares of the `m` residuals
/// `model(p, r)` writes (and of the `priors`').
///
/// # Errors
/// [`Error::Fit`]: a parameter's bounds or start (named); no parameters or no
/// residuals; more than [`MAX_PARAMETERS`] parameters or a Jacobian of more
/// than [`MAX_JACOBIAN_ENTRIES`] entries ([`FitFault::TooLarge`]); a prior of an unknown index or non-positive sigma; settings out
/// of range; the model failing (its error is passed on with the parameter
/// values) or writing a non-finite residual (the values that produced it).
pub fn least_squares(
    parameters: &[Parameter],
    priors: &[Prior],
    m: usize,
    settings: &FitSettings,
    mut model: impl FnMut(&[f64], &mut [f64]) -> Result<()>,
) -> Result<Fit> {
    for p in parameters {
        p.check()?;
    }
    let fail = |fault: FitFault, values: &[f64]| Error::Fit {
        fault,
        parameters: parameters.iter().map(|p| p.name.clone()).zip(values.iter().copied()).collect(),
    };
    let n = parameters.len();
    if n == 0 || m == 0 {
        return Err(fail(FitFault::Size { parameters: n, residuals: m }, &[]));
    }
    check_size(n, m, priors.len())?;
    if let Some((k, _)) =
        parameters.iter().enumerate().find(|(k, p)| parameters[..*k].iter().any(|q| q.name == p.name))
    {
        return Err(fail(FitFault::DuplicateParameter { name: parameters[k].name.clone() }, &[]));
    }
    if let Some(prior) = priors
        .iter()
        .find(|q| q.index >= n || !(q.sigma > 0.0 && q.sigma.is_finite()) || !q.value.is_finite())
    {
        return Err(fail(FitFault::Prior { index: prior.index }, &[]));
    }
    let settings_ok = settings.tolerance > 0.0
        && settings.tolerance < 1.0
        && settings.max_evaluations != 0
        && settings.difference_step > 0.0
        && settings.difference_step < 0.1
        && settings.identifiability_limit > 1.0;
    if !settings_ok {
        return Err(fail(FitFault::Settings, &[]));
    }

    let mut theta = DVector::from_iterator(n, parameters.iter().map(|p| p.theta_of(p.start)));
    // (A start exactly at a bound has dp/dθ = 0: nudge it inside.)
    for t in theta.iter_mut() {
        if t.abs() > core::f64::consts::FRAC_PI_2 - 1e-6 {
            *t = t.signum() * (core::f64::consts::FRAC_PI_2 - 1e-3);
        }
    }
    let problem = Problem {
        parameters,
        priors,
        m,
        step: settings.difference_step,
        theta,
        inner: RefCell::new(Inner { model: &mut model, failure: None, evaluations: 0 }),
    };
    let optimiser = LevenbergMarquardt::new()
        .with_ftol(settings.tolerance)
        .with_xtol(settings.tolerance)
        .with_gtol(0.0)
        .with_patience((settings.max_evaluations / (n + 1)).max(1));
    let (problem, report) = optimiser.minimize(problem);
    let values = problem.values(&problem.theta);
    let Inner { failure, evaluations, .. } = problem.inner.into_inner();
    if let Some(failure) = failure {
        return Err(fail(failure.fault(), &values));
    }
    let termination = match report.termination {
        TerminationReason::Converged { .. } => Termination::Converged,
        TerminationReason::Orthogonal => Termination::Orthogonal,
        TerminationReason::ResidualsZero => Termination::ResidualsZero,
        TerminationReason::NoImprovementPossible(_) => Termination::NoImprovementPossible,
        TerminationReason::LostPatience => Termination::EvaluationLimit,
        other => return Err(fail(FitFault::Stopped { termination: format!("{other:?}") }, &values)),
    };
    let mut evaluations = evaluations;
    let statistics = statistics(parameters, &values, m, settings, &mut model, &mut evaluations)
        .map_err(|failure| fail(FitFault::Statistics(Box::new(failure.fault())), &values))?;
    Ok(Fit { evaluations, termination, ..statistics })
}

/// Refuses a fit of more than [`MAX_PARAMETERS`] parameters or a Jacobian of
/// more than [`MAX_JACOBIAN_ENTRIES`] entries, before anything is allocated.
fn check_size(parameters: usize, residuals: usize, priors: usize) -> Result<()> {
    let too_large = |what, found, limit| Error::Fit {
        fault: FitFault::TooLarge { what, found, limit },
        parameters: Vec::new(),
    };
    if parameters > MAX_PARAMETERS {
        return Err(too_large("parameters", parameters, MAX_PARAMETERS));
    }
    let entries =
        residuals.checked_add(priors).and_then(|rows| rows.checked_mul(parameters)).unwrap_or(usize::MAX);
    if entries > MAX_JACOBIAN_ENTRIES {
        return Err(too_large(
            "Jacobian entries ((residuals + priors) × parameters)",
            entries,
            MAX_JACOBIAN_ENTRIES,
        ));
    }
    Ok(())
}

/// Why the model's residuals could not be had.
enum Failure {
    Model(Error),
    NonFinite(usize),
    /// A decomposition of the Jacobian at the solution failed.
    Statistics(Error),
}

impl Failure {
    fn fault(self) -> FitFault {
        match self {
            Failure::Model(e) => FitFault::Model(Box::new(e)),
            Failure::NonFinite(index) => FitFault::NonFiniteResidual { index },
            Failure::Statistics(e) => FitFault::Decomposition(Box::new(e)),
        }
    }
}

/// The model's residuals at `values` into `r`, checked finite: the one
/// evaluation both the optimiser and the statistics use.
fn model_residuals<F: FnMut(&[f64], &mut [f64]) -> Result<()>>(
    model: &mut F,
    values: &[f64],
    r: &mut [f64],
) -> core::result::Result<(), Failure> {
    model(values, r).map_err(Failure::Model)?;
    match r.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Failure::NonFinite(i)),
    }
}

struct Inner<'a, F> {
    model: &'a mut F,
    failure: Option<Failure>,
    evaluations: usize,
}

/// The problem the optimiser sees: residuals and a forward-difference
/// Jacobian in θ. (Its trait evaluates through `&self`; the model is
/// `FnMut`, so it and the bookkeeping live in a `RefCell`.)
struct Problem<'a, F> {
    parameters: &'a [Parameter],
    priors: &'a [Prior],
    m: usize,
    step: f64,
    theta: DVector<f64>,
    inner: RefCell<Inner<'a, F>>,
}

impl<F: FnMut(&[f64], &mut [f64]) -> Result<()>> Problem<'_, F> {
    fn values(&self, theta: &DVector<f64>) -> Vec<f64> {
        self.parameters.iter().zip(theta.iter()).map(|(p, &t)| p.of_theta(t)).collect()
    }

    /// The residuals (model's, then priors') at θ; `None` (and the failure kept) where they cannot be had.
    fn evaluate(&self, theta: &DVector<f64>) -> Option<DVector<f64>> {
        let mut inner = self.inner.borrow_mut();
        if inner.failure.is_some() {
            return None;
        }
        let values = self.values(theta);
        let mut r = vec![0.0; self.m + self.priors.len()];
        inner.evaluations += 1;
        if let Err(failure) = model_residuals(&mut *inner.model, &values, &mut r[..self.m]) {
            inner.failure = Some(failure);
            return None;
        }
        for (slot, prior) in r[self.m..].iter_mut().zip(self.priors) {
            *slot = (values[prior.index] - prior.value) / prior.sigma;
        }
        Some(DVector::from_vec(r))
    }
}

impl<F: FnMut(&[f64], &mut [f64]) -> Result<()>> LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_, F> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, theta: &DVector<f64>) {
        self.theta.copy_from(theta);
    }

    fn params(&self) -> DVector<f64> {
        self.theta.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.evaluate(&self.theta)
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let r0 = self.evaluate(&self.theta)?;
        let n = self.theta.len();
        let mut jacobian = DMatrix::zeros(r0.len(), n);
        for k in 0..n {
            let h = self.step * self.theta[k].abs().max(1.0);
            let mut theta = self.theta.clone();
            theta[k] += h;
            let r = self.evaluate(&theta)?;
            jacobian.set_column(k, &((r - &r0) / h));
        }
        Some(jacobian)
    }
}

/// The fit's statistics at `values` (the Jacobian by central differences in
/// the parameters' units, one-sided at a bound).
fn statistics<F: FnMut(&[f64], &mut [f64]) -> Result<()>>(
    parameters: &[Parameter],
    values: &[f64],
    m: usize,
    settings: &FitSettings,
    model: &mut F,
    evaluations: &mut usize,
) -> core::result::Result<Fit, Failure> {
    let n = values.len();
    let mut evaluate = |p: &[f64]| -> core::result::Result<Vec<f64>, Failure> {
        let mut r = vec![0.0; m];
        *evaluations += 1;
        model_residuals(model, p, &mut r)?;
        Ok(r)
    };
    let residuals = evaluate(values)?;
    let mut jacobian = nalgebra::DMatrix::<f64>::zeros(m, n);
    for (j, p) in parameters.iter().enumerate() {
        let h = (values[j].abs().max((p.upper - p.lower) * 1e-3) * settings.difference_step.sqrt() * 1e-2)
            .min((p.upper - p.lower) / 4.0);
        let (lo, hi) = ((values[j] - h).max(p.lower), (values[j] + h).min(p.upper));
        let at = |x: f64| {
            let mut q = values.to_vec();
            q[j] = x;
            q
        };
        let (r_lo, r_hi) = (evaluate(&at(lo))?, evaluate(&at(hi))?);
        for i in 0..m {
            jacobian[(i, j)] = (r_hi[i] - r_lo[i]) / (hi - lo);
        }
    }
    // (The norm scaled by the largest residual: no square overflows.)
    let largest_residual = residuals.iter().fold(0.0f64, |a, r| a.max(r.abs()));
    let scaled_ssr: f64 = if largest_residual > 0.0 {
        residuals.iter().map(|r| (r / largest_residual).powi(2)).sum()
    } else {
        0.0
    };
    let rms = largest_residual * (scaled_ssr / m as f64).sqrt();
    let ssr = largest_residual * largest_residual * scaled_ssr;
    let svd = crate::linalg::svd(jacobian.clone(), false, true, "the fit's Jacobian")
        .map_err(Failure::Statistics)?;
    let sigma: Vec<f64> = svd.svd.singular_values.iter().map(|s| s / svd.scale).collect();
    let (largest, smallest) =
        (sigma.iter().cloned().fold(0.0, f64::max), sigma.iter().cloned().fold(f64::INFINITY, f64::min));
    let condition_number = if smallest > 0.0 { largest / smallest } else { f64::INFINITY };
    let full_rank = sigma.len() == n && smallest > largest * 1e-14;
    let identifiable = full_rank && condition_number < settings.identifiability_limit;
    // Covariance s² V Σ⁻² Vᵀ.
    let s2 = if m > n { ssr / (m - n) as f64 } else { f64::NAN };
    let mut covariance = vec![vec![f64::NAN; n]; n];
    if let (true, Some(v_t)) = (full_rank, svd.svd.v_t.as_ref()) {
        for (a, row) in covariance.iter_mut().enumerate() {
            for (b, c) in row.iter_mut().enumerate() {
                *c = s2
                    * (0..sigma.len())
                        .map(|k| v_t[(k, a)] * v_t[(k, b)] / (sigma[k] * sigma[k]))
                        .sum::<f64>();
            }
        }
    }
    let standard_errors: Vec<f64> = (0..n).map(|j| covariance[j][j].sqrt()).collect();
    let correlation = (0..n)
        .map(|a| (0..n).map(|b| covariance[a][b] / (standard_errors[a] * standard_errors[b])).collect())
        .collect();
    let at_bound = parameters
        .iter()
        .zip(values)
        .map(|(p, &v)| (v - p.lower).min(p.upper - v) <= 1e-6 * (p.upper - p.lower))
        .collect();
    Ok(Fit {
        names: parameters.iter().map(|p| p.name.clone()).collect(),
        values: values.to_vec(),
        residuals,
        rms,
        jacobian: (0..m).map(|i| (0..n).map(|j| jacobian[(i, j)]).collect()).collect(),
        standard_errors,
        correlation,
        condition_number,
        identifiable,
        at_bound,
        evaluations: 0,
        termination: Termination::Converged,
    })
}

/// A measured series of a trial that a calibration fits: its values, the
/// weight of its residuals (1 / its noise level, in 1/units: residuals of
/// series in different units then weigh alike), and the scale its RMSE is
/// reported relative to (F_max for a force, as the thesis's Table 3-4).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Measured {
    /// The series' name (reported in the scores).
    pub name: String,
    /// The measured values.
    pub values: Vec<f64>,
    /// The residuals' weight (> 0).
    pub weight: f64,
    /// The scale of the normalised RMSE (> 0).
    pub scale: f64,
}

/// A trial of a calibration: its name and measured series.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Trial {
    /// The trial's name (a pedalling condition, a subject).
    pub name: String,
    /// Its measured series, in the order the model predicts them.
    pub measured: Vec<Measured>,
}

/// How [`calibrate`] runs: the fit's settings and the number of starts.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CalibrationSettings {
    /// The least-squares settings of each start.
    pub fit: FitSettings,
    /// Starts: the parameters' own starts, then `starts − 1` more spread over
    /// the bounds (a fixed Latin-hypercube design); the best fit is kept (default 1).
    pub starts: usize,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        Self { fit: FitSettings::default(), starts: 1 }
    }
}

/// The scores of one series of one trial (the thesis's metrics, [`crate::validation::Comparison`]).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SeriesScore {
    /// The trial's name.
    pub trial: String,
    /// The series' name.
    pub series: String,
    /// The scores of the prediction against the measurement.
    pub comparison: crate::validation::Comparison<f64>,
}

/// A calibration: the fit (at the best start) and each trial's scores.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Calibration {
    /// The fit at the best start.
    pub fit: Fit,
    /// Each trial's series scored at the fitted values.
    pub scores: Vec<SeriesScore>,
    /// Every start's values and final RMS, the best first.
    pub starts: Vec<(Vec<f64>, f64)>,
}

/// Checks `trials` (named series of finite values, positive weights and
/// scales) and returns the residual count.
fn check_trials(trials: &[Trial]) -> Result<usize> {
    let fail = |fault: TrialFault| Error::Fit { fault: FitFault::Trials(fault), parameters: Vec::new() };
    if trials.is_empty() {
        return Err(fail(TrialFault::None));
    }
    let mut m = 0usize;
    for t in trials {
        if t.measured.is_empty() {
            return Err(fail(TrialFault::NoSeries { trial: t.name.clone() }));
        }
        for s in &t.measured {
            if s.values.is_empty() {
                return Err(fail(TrialFault::EmptySeries { trial: t.name.clone(), series: s.name.clone() }));
            }
            if let Some(i) = s.values.iter().position(|v| !v.is_finite()) {
                return Err(fail(TrialFault::NonFinite {
                    trial: t.name.clone(),
                    series: s.name.clone(),
                    sample: i,
                }));
            }
            if !(s.weight > 0.0 && s.weight.is_finite() && s.scale > 0.0 && s.scale.is_finite()) {
                return Err(fail(TrialFault::WeightOrScale {
                    trial: t.name.clone(),
                    series: s.name.clone(),
                }));
            }
            m = m.saturating_add(s.values.len());
        }
    }
    Ok(m)
}

/// The model's predictions of every trial at `values`, each series checked
/// to be as long as its measurement.
fn predictions<P>(values: &[f64], trials: &[Trial], predict: &P) -> Result<Vec<Vec<Vec<f64>>>>
where
    P: Fn(&[f64], usize, &mut [Vec<f64>]) -> Result<()> + Sync,
{
    let one = |k: usize| -> Result<Vec<Vec<f64>>> {
        let trial = &trials[k];
        let mut out = vec![Vec::new(); trial.measured.len()];
        predict(values, k, &mut out)?;
        for (o, s) in out.iter().zip(&trial.measured) {
            if o.len() != s.values.len() {
                return Err(Error::Fit {
                    fault: FitFault::Trials(TrialFault::PredictionLength {
                        trial: trial.name.clone(),
                        series: s.name.clone(),
                        predicted: o.len(),
                        measured: s.values.len(),
                    }),
                    parameters: Vec::new(),
                });
            }
        }
        Ok(out)
    };
    #[cfg(feature = "rayon")]
    {
        use rayon::prelude::*;
        (0..trials.len()).into_par_iter().map(one).collect()
    }
    #[cfg(not(feature = "rayon"))]
    {
        (0..trials.len()).map(one).collect()
    }
}

/// Each series of each trial scored at `values` ([`crate::validation::Comparison`]
/// with the series' scale).
///
/// # Errors
/// As [`calibrate`]'s checks; the model failing; a series of zero variance
/// (r² undefined).
pub fn score<P>(values: &[f64], trials: &[Trial], predict: P) -> Result<Vec<SeriesScore>>
where
    P: Fn(&[f64], usize, &mut [Vec<f64>]) -> Result<()> + Sync,
{
    check_trials(trials)?;
    let predicted = predictions(values, trials, &predict)?;
    let mut scores = Vec::new();
    for (trial, series) in trials.iter().zip(&predicted) {
        for (s, p) in trial.measured.iter().zip(series) {
            scores.push(SeriesScore {
                trial: trial.name.clone(),
                series: s.name.clone(),
                comparison: crate::validation::Comparison::new(p, &s.values, s.scale)?,
            });
        }
    }
    Ok(scores)
}

/// Calibrates `parameters` to the measured series of `trials`: the residuals
/// are weight × (prediction − measurement) over every sample of every series
/// of every trial (in parallel over trials with the `rayon` feature), with
/// the `priors`; `predict(p, k, out)` writes trial k's predictions, one
/// vector per measured series. Several starts where `settings.starts` > 1.
///
/// # Errors
/// [`Error::Fit`]: no trials, a trial without series, an empty or non-finite
/// series, a weight or scale ≤ 0, a prediction of another length than its
/// measurement; as [`least_squares`] for the parameters, priors, settings and
/// a failing model; `starts` of 0 or more than [`MAX_STARTS`]
/// ([`FitFault::TooLarge`], as for more than [`MAX_PARAMETERS`] parameters or
/// a Jacobian of more than [`MAX_JACOBIAN_ENTRIES`] entries).
pub fn calibrate<P>(
    parameters: &[Parameter],
    priors: &[Prior],
    trials: &[Trial],
    settings: &CalibrationSettings,
    predict: P,
) -> Result<Calibration>
where
    P: Fn(&[f64], usize, &mut [Vec<f64>]) -> Result<()> + Sync,
{
    let m = check_trials(trials)?;
    if settings.starts == 0 {
        return Err(Error::Fit { fault: FitFault::NoStart, parameters: Vec::new() });
    }
    if settings.starts > MAX_STARTS {
        let fault = FitFault::TooLarge { what: "starts", found: settings.starts, limit: MAX_STARTS };
        return Err(Error::Fit { fault, parameters: Vec::new() });
    }
    check_size(parameters.len(), m, priors.len())?;
    let residuals = |p: &[f64], r: &mut [f64]| -> Result<()> {
        let predicted = predictions(p, trials, &predict)?;
        let mut at = 0;
        for (trial, series) in trials.iter().zip(&predicted) {
            for (s, pred) in trial.measured.iter().zip(series) {
                for (slot, (y, v)) in r[at..at + pred.len()].iter_mut().zip(pred.iter().zip(&s.values)) {
                    *slot = s.weight * (y - v);
                }
                at += pred.len();
            }
        }
        Ok(())
    };
    let mut fits: Vec<Fit> = Vec::with_capacity(settings.starts);
    for start in latin_hypercube(parameters, settings.starts) {
        let started: Vec<Parameter> =
            parameters.iter().zip(&start).map(|(p, &s)| Parameter { start: s, ..p.clone() }).collect();
        fits.push(least_squares(&started, priors, m, &settings.fit, residuals)?);
    }
    let starts: Vec<(Vec<f64>, f64)> = {
        let mut all: Vec<(Vec<f64>, f64)> = fits.iter().map(|f| (f.values.clone(), f.rms)).collect();
        all.sort_by(|a, b| a.1.total_cmp(&b.1));
        all
    };
    let best = fits
        .into_iter()
        .min_by(|a, b| a.rms.total_cmp(&b.rms))
        .ok_or_else(|| Error::Fit { fault: FitFault::NoStart, parameters: Vec::new() })?;
    let scores = score(&best.values, trials, &predict)?;
    Ok(Calibration { fit: best, scores, starts })
}

/// The parameters' own starts, then `count − 1` points of a fixed Latin
/// hypercube over the bounds (stratum j of each parameter, permuted by a
/// fixed odd multiplier so the columns differ).
fn latin_hypercube(parameters: &[Parameter], count: usize) -> Vec<Vec<f64>> {
    let mut out = vec![parameters.iter().map(|p| p.start).collect::<Vec<_>>()];
    let strata = count.saturating_sub(1);
    for j in 0..strata {
        out.push(
            parameters
                .iter()
                .enumerate()
                .map(|(k, p)| {
                    let stratum = (j * (2 * k + 1) + k) % strata;
                    let u = (stratum as f64 + 0.5) / strata as f64;
                    p.lower + (p.upper - p.lower) * u
                })
                .collect(),
        );
    }
    out
}

/// A calibration on some trials and its scores on the others.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CrossValidation {
    /// The calibration on the training trials (its scores are theirs).
    pub calibration: Calibration,
    /// The held-out trials' series scored at the calibrated values.
    pub held_out: Vec<SeriesScore>,
}

/// Calibrates on the trials at indices `training` and predicts the others
/// (e.g. calibrate on 60, 100 and 140 r.p.m. and predict 80 and 120: the
/// thesis's design); `predict` takes indices into `trials`.
///
/// # Errors
/// As [`calibrate`]; [`Error::Fit`] for a training index out of range or
/// given twice, and for no training or no held-out trial.
pub fn cross_validate<P>(
    parameters: &[Parameter],
    priors: &[Prior],
    trials: &[Trial],
    training: &[usize],
    settings: &CalibrationSettings,
    predict: P,
) -> Result<CrossValidation>
where
    P: Fn(&[f64], usize, &mut [Vec<f64>]) -> Result<()> + Sync,
{
    let fail = |fault: TrialFault| Error::Fit { fault: FitFault::Trials(fault), parameters: Vec::new() };
    if let Some(&index) = training.iter().find(|&&k| k >= trials.len()) {
        return Err(fail(TrialFault::TrainingIndex { index, trials: trials.len() }));
    }
    if let Some(i) = (1..training.len()).find(|&i| training[..i].contains(&training[i])) {
        return Err(fail(TrialFault::DuplicateTraining { index: training[i] }));
    }
    let held: Vec<usize> = (0..trials.len()).filter(|k| !training.contains(k)).collect();
    if training.is_empty() || held.is_empty() {
        return Err(fail(TrialFault::Split { training: training.len(), held_out: held.len() }));
    }
    let subset = |indices: &[usize]| indices.iter().map(|&k| trials[k].clone()).collect::<Vec<_>>();
    let calibration =
        calibrate(parameters, priors, &subset(training), settings, |p, k, out| predict(p, training[k], out))?;
    let held_out = score(&calibration.fit.values, &subset(&held), |p, k, out| predict(p, held[k], out))?;
    Ok(CrossValidation { calibration, held_out })
}
