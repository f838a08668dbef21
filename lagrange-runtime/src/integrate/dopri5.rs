//! Dormand-Prince 5(4), DOPRI5: adaptive steps from an embedded error estimate, FSAL, and dense output.
//!
//! The step follows Hairer's code `DOPRI5` (Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Sec. II.4–II.6): the fifth-order solution is propagated (local extrapolation), the error norm is the
//! RMS of errᵢ / (atol + rtol·max(|xᵢ|, |x_newᵢ|)), the step size comes from the separate
//! [`StepSizeController`], and the interpolant is Shampine's fourth-order continuous extension.

use core::ops::ControlFlow;

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::{DynamicsError, IntegrationError};
use crate::integrate::IntegrationFailure;
use crate::integrate::explicit::{Coefficients, Evaluator, StageFailure, first_non_finite, stages};
use crate::integrate::failure::finish;
use crate::integrate::observer::{Ends, Observer, Step, StepLoop};
use crate::integrate::step_control::{PiControl, StepDecision, StepSizeController};
use crate::integrate::tableau::{DORMAND_PRINCE_54, DORMAND_PRINCE_54_DENSE};
use crate::integrate::{Stats, Tolerances, Trajectory, check_initial_state, check_span, direction};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant, to_f64};

/// The number of stages of DOPRI5.
const STAGES: usize = 7;

/// The adaptive Dormand-Prince 5(4) method (see [`DORMAND_PRINCE_54`]) and its options.
///
/// Each attempted step costs six evaluations of the dynamics thanks to FSAL (the last stage of a step is the first
/// of the next). Over a whole integration the count is exactly
/// `rhs_evaluations = 6·(accepted_steps + rejected_steps) + 1`, plus 1 when the initial step is selected
/// automatically; a step rejected before its last stage costs fewer.
///
/// The step size is bounded below by 10·ε·max(|t|, 1): a smaller step fails with
/// [`StepSizeUnderflow`](IntegrationError::StepSizeUnderflow), which is how a finite-time blow-up is reported. A
/// step whose stages overflow, return NaN or fail to evaluate is rejected and retried smaller, because a trial step
/// may overshoot out of the region where the model is defined; if the step then underflows, the last evaluation
/// error is returned instead, so a model whose dynamics fail beyond t* reports
/// [`Dynamics`](IntegrationError::Dynamics) just after t*, with the trajectory up to just before it. Only a failure
/// at an accepted point (where no smaller step can help) is returned at once.
///
/// ```
/// use lagrange_runtime::integrate::{DormandPrince, Tolerances};
///
/// let tight = DormandPrince::<f64>::with_tolerances(1e-10, 1e-10);
/// let capped = DormandPrince::from(Tolerances::new(1e-10, 1e-10).with_max_step(0.01));
/// assert_eq!(capped.tolerances.max_step, Some(0.01));
/// # let _ = (tight, capped);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DormandPrince<T> {
    /// The tolerances and step bounds; default rtol = 10⁻³ and atol = 10⁻⁶, as SciPy's `solve_ivp` `RK45`, with
    /// the automatic first step and at most 100 000 attempted steps.
    pub tolerances: Tolerances<T>,
    /// The parameters of the step-size controller; default Hairer's.
    pub step_control: PiControl,
}

impl<T: Real> Default for DormandPrince<T> {
    fn default() -> Self {
        Self {
            tolerances: Tolerances { rtol: constant(1e-3), ..Tolerances::default() },
            step_control: PiControl::default(),
        }
    }
}

impl<T: Real> From<Tolerances<T>> for DormandPrince<T> {
    /// The method with `tolerances` and the default step-size controller.
    fn from(tolerances: Tolerances<T>) -> Self {
        Self { tolerances, ..Self::default() }
    }
}

impl<T: Real> StepLoop<T> for DormandPrince<T> {
    type Accepted<'s, const NX: usize>
        = AcceptedStep<'s, T, NX>
    where
        T: 's;

    fn observe_steps<S, C, O, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        observer: &mut O,
    ) -> (Stats, Result<(), IntegrationError>)
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        O: for<'s> Observer<T, NX, AcceptedStep<'s, T, NX>>,
    {
        self.run(system, span, x0, controller, observer)
    }
}

impl<T: Real> DormandPrince<T> {
    /// The default options: rtol = 1e-3, atol = 1e-6, automatic initial step, at most 100 000 steps.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The default options with the tolerances `rtol` and `atol`.
    #[must_use]
    pub fn with_tolerances(rtol: T, atol: T) -> Self {
        Self::from(Tolerances::new(rtol, atol))
    }

    /// Integrates like [`Integrator::integrate`](super::Integrator::integrate) but returns the solution at the times `t_eval` only, from the
    /// fourth-order dense output of each step.
    ///
    /// The steps are the same as without `t_eval` and cost no extra evaluations. The times must lie within the span
    /// and be ordered in the direction of integration (repeats are allowed); a time equal to the start or to the
    /// end of a step returns that step's solution exactly. The returned trajectory holds one state per time in
    /// `t_eval` and the statistics of the steps.
    ///
    /// # Errors
    /// As [`Integrator::integrate`](super::Integrator::integrate), with the samples computed before the failure as the partial trajectory, and
    /// [`InvalidArgument`](IntegrationError::InvalidArgument) when `t_eval` is out of the span or out of order.
    pub fn integrate_dense<S, C, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        t_eval: &[T],
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        if let Err(error) = check_span(span).and_then(|()| check_samples(span, t_eval)) {
            return Err(IntegrationFailure { error, partial: Trajectory::default() });
        }
        let mut sampler = Sampler::new(span, t_eval);
        let (stats, result) = self.run(system, span, x0, controller, &mut sampler);
        finish(sampler.trajectory, stats, result)
    }

    /// Checks the options.
    pub(crate) fn validate(&self) -> Result<(), IntegrationError> {
        self.tolerances.validate()?;
        self.step_control.validate()
    }

    /// Runs the integration, reporting the initial point and every accepted step to `observer`, until the end of
    /// the span or until the observer asks to stop.
    pub(crate) fn run<S, C, O, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        observer: &mut O,
    ) -> (Stats, Result<(), IntegrationError>)
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        O: for<'s> Observer<T, NX, AcceptedStep<'s, T, NX>>,
    {
        let mut stats = Stats::default();
        let mut rhs = Evaluator::new(system, controller);
        let result = self.step_loop(&mut rhs, span, x0, observer, &mut stats);
        stats.rhs_evaluations = rhs.evaluations;
        (stats, result)
    }

    /// The body of [`run`](Self::run): validation, the first evaluation, then the loop of attempted steps.
    fn step_loop<S, C, O, const NX: usize, const NU: usize>(
        &self,
        rhs: &mut Evaluator<'_, S, C, NU>,
        (t0, t1): (T, T),
        x0: SVector<T, NX>,
        observer: &mut O,
        stats: &mut Stats,
    ) -> Result<(), IntegrationError>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        O: for<'s> Observer<T, NX, AcceptedStep<'s, T, NX>>,
    {
        self.validate()?;
        check_span((t0, t1))?;
        check_initial_state(t0, &x0)?;
        self.tolerances.check_precision(&x0)?;
        observer.start(t0, &x0);
        if t0 == t1 {
            return Ok(());
        }

        let pair = &DORMAND_PRINCE_54;
        let coefficients = Coefficients::new(&pair.method);
        let e: [T; STAGES] = pair.e.map(constant);
        let dense: [T; STAGES] = DORMAND_PRINCE_54_DENSE.map(constant);
        let mut control = StepSizeController::new(&self.step_control, pair.embedded_order)?;
        let dir = direction(t0, t1);
        let length = (t1 - t0).abs();
        let max_step = self.tolerances.max_step.map_or(length, |h| h.min(length));
        // Hairer's code stretches a step by up to 1% rather than leave a sliver before the end of the span.
        let stretch = constant::<T>(1.01);
        let resolution = constant::<T>(10.0) * T::default_epsilon();

        let mut k = [SVector::<T, NX>::zeros(); STAGES];
        k[0] = rhs.eval(t0, &x0)?;
        // An accepted step always ends with a finite derivative (otherwise its error is not finite), so this
        // check is needed only once: a non-finite first derivative would otherwise reject every step.
        if let Some((index, value)) = first_non_finite(&k[0]) {
            return Err(IntegrationError::Dynamics {
                t: to_f64(t0),
                source: DynamicsError::NonFiniteOutput { index, value },
            });
        }
        let mut h = match self.tolerances.initial_step {
            Some(h) => h.min(max_step),
            None => self.initial_step_size(rhs, t0, &x0, &k[0], dir, max_step),
        };

        let (mut t, mut x) = (t0, x0);
        let mut attempts = 0;
        // The last failed evaluation inside a step since the last accepted step, reported if the step underflows.
        let mut stage_failure = None;
        while t != t1 {
            if attempts >= self.tolerances.max_steps {
                return Err(IntegrationError::TooManySteps { t: to_f64(t), steps: self.tolerances.max_steps });
            }
            let remaining = (t1 - t).abs();
            let last = h * stretch >= remaining;
            // The last step may be shorter than the resolution of t; any other step may not. NaN is not resolved.
            let resolved = h >= resolution * t.abs().max(T::one());
            if !last && !resolved {
                return Err(
                    stage_failure.unwrap_or(IntegrationError::StepSizeUnderflow { t: to_f64(t), step: to_f64(h) })
                );
            }
            let step = if last { remaining } else { h };
            let signed = dir * step;
            attempts += 1;
            let x_new = match stages(&coefficients, rhs, t, &x, signed, &mut k) {
                Ok(x_new) => x_new,
                Err(failure) => {
                    // The trial step overshot into overflow or out of the model's domain: retry with a smaller one.
                    if let StageFailure::Failed(error) = failure {
                        stage_failure = Some(error);
                    }
                    stats.rejected_steps += 1;
                    h = control.reject(step);
                    continue;
                }
            };
            let error = self.error_norm(&x, &x_new, &k, &e, signed);
            match control.decide(error, step) {
                StepDecision::Accept { next_step } => {
                    let t_new = if last { t1 } else { t + signed };
                    stats.accepted_steps += 1;
                    let flow = observer.step(&mut AcceptedStep {
                        t0: t,
                        t1: t_new,
                        h: signed,
                        x0: &x,
                        x1: &x_new,
                        k: &k,
                        dense: &dense,
                    })?;
                    // A terminal event ends the integration inside this step.
                    if flow.is_break() {
                        return Ok(());
                    }
                    (t, x) = (t_new, x_new);
                    k[0] = k[STAGES - 1];
                    stage_failure = None;
                    h = next_step.min(max_step);
                }
                StepDecision::Reject { next_step } => {
                    stats.rejected_steps += 1;
                    h = next_step;
                }
            }
        }
        Ok(())
    }

    /// The scaled RMS norm of the error estimate h·Σⱼ eⱼ·kⱼ of a step from `x` to `x_new`.
    fn error_norm<const NX: usize>(
        &self,
        x: &SVector<T, NX>,
        x_new: &SVector<T, NX>,
        k: &[SVector<T, NX>; STAGES],
        e: &[T; STAGES],
        h: T,
    ) -> T {
        if NX == 0 {
            return T::zero();
        }
        let mut sum = T::zero();
        for i in 0..NX {
            let mut estimate = T::zero();
            for (ej, kj) in e.iter().zip(k) {
                if *ej != T::zero() {
                    estimate += *ej * kj[i];
                }
            }
            let ratio = h * estimate / (self.tolerances.atol + self.tolerances.rtol * x[i].abs().max(x_new[i].abs()));
            sum += ratio * ratio;
        }
        (sum / constant(NX as f64)).sqrt()
    }

    /// Hairer's automatic selection of the first step (Hairer, Nørsett & Wanner, Sec. II.4, "Starting step
    /// size"): an explicit Euler trial step estimates the second derivative, at the cost of one evaluation.
    fn initial_step_size<S, C, const NX: usize, const NU: usize>(
        &self,
        rhs: &mut Evaluator<'_, S, C, NU>,
        t0: T,
        x0: &SVector<T, NX>,
        f0: &SVector<T, NX>,
        dir: T,
        max_step: T,
    ) -> T
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        let norm = |v: &SVector<T, NX>| {
            if NX == 0 {
                return T::zero();
            }
            let mut sum = T::zero();
            for i in 0..NX {
                let ratio = v[i] / (self.tolerances.atol + self.tolerances.rtol * x0[i].abs());
                sum += ratio * ratio;
            }
            (sum / constant(NX as f64)).sqrt()
        };
        let (d0, d1) = (norm(x0), norm(f0));
        let tiny = constant::<T>(1e-5);
        let h0 = if d0 < tiny || d1 < tiny { constant(1e-6) } else { constant::<T>(0.01) * d0 / d1 };
        let h0 = h0.min(max_step);
        let x1 = x0 + f0 * (dir * h0);
        // An overflowing trial state says nothing about the second derivative: keep the first guess.
        if first_non_finite(&x1).is_some() {
            return h0;
        }
        // A trial point outside the model's domain is no reason to fail: the step controller will shrink h0.
        let Ok(f1) = rhs.eval(t0 + dir * h0, &x1) else {
            return h0;
        };
        let d2 = norm(&(f1 - f0)) / h0;
        if !d2.is_finite() {
            return h0;
        }
        let d = d1.max(d2);
        let h1 = if d <= constant(1e-15) {
            constant::<T>(1e-6).max(h0 * constant(1e-3))
        } else {
            // The exponent is 1/(p + 1) with p = 4, the order of the error estimate.
            (constant::<T>(0.01) / d).powf(constant(1.0 / (DORMAND_PRINCE_54.embedded_order as f64 + 1.0)))
        };
        (constant::<T>(100.0) * h0).min(h1).min(max_step)
    }
}

/// Rejects sample times outside the span or out of order.
pub(crate) fn check_samples<T: Real>((t0, t1): (T, T), t_eval: &[T]) -> Result<(), IntegrationError> {
    let (low, high) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    let dir = direction(t0, t1);
    for (i, &t) in t_eval.iter().enumerate() {
        // The negated comparison also rejects NaN.
        if !(t >= low && t <= high) {
            return Err(IntegrationError::InvalidArgument { reason: "the sample times must lie within the span" });
        }
        if i > 0 && (t - t_eval[i - 1]) * dir < T::zero() {
            return Err(IntegrationError::InvalidArgument {
                reason: "the sample times must be ordered in the direction of integration",
            });
        }
    }
    Ok(())
}

/// The fourth-order continuous extension of one DOPRI5 step, valid for t between `t0` and `t0 + h`.
///
/// With θ = (t − t0)/h and θ₁ = 1 − θ, the solution is
/// c₀ + θ(c₁ + θ₁(c₂ + θ(c₃ + θ₁c₄))), where c₀ = x₀ is the state at the start of the step and
/// c₀ + c₁ = x₁ the state at its end (see [`DORMAND_PRINCE_54_DENSE`]). It is C¹ across steps: its derivative at
/// both ends is the step's FSAL derivative. Evaluating it outside the step extrapolates, with no accuracy
/// guarantee.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dopri5Interpolant<T: Real, const NX: usize> {
    /// The start of the step.
    pub t0: T,
    /// The signed size of the step: negative when integrating backwards.
    pub h: T,
    /// The coefficients c₀..c₄ of the polynomial in θ.
    pub coefficients: [SVector<T, NX>; 5],
}

impl<T: Real, const NX: usize> Dopri5Interpolant<T, NX> {
    /// The interpolant of the step of size `h` from (t0, x0) to x1 with stages `k` (k₇ = f(t0 + h, x1)).
    fn new(
        t0: T,
        h: T,
        x0: &SVector<T, NX>,
        x1: &SVector<T, NX>,
        k: &[SVector<T, NX>; STAGES],
        dense: &[T; STAGES],
    ) -> Self {
        let delta = x1 - x0;
        let c2 = k[0] * h - delta;
        let c3 = delta - k[STAGES - 1] * h - c2;
        let mut c4 = SVector::<T, NX>::zeros();
        for (d, kj) in dense.iter().zip(k) {
            if *d != T::zero() {
                c4.axpy(h * *d, kj, T::one());
            }
        }
        Self { t0, h, coefficients: [*x0, delta, c2, c3, c4] }
    }

    /// The end of the step, t0 + h.
    #[must_use]
    pub fn t_end(&self) -> T {
        self.t0 + self.h
    }

    /// The interpolated state at time `t`.
    #[must_use]
    pub fn eval(&self, t: T) -> SVector<T, NX> {
        let theta = (t - self.t0) / self.h;
        let theta1 = T::one() - theta;
        let [c0, c1, c2, c3, c4] = &self.coefficients;
        c0 + (c1 + (c2 + (c3 + c4 * theta1) * theta) * theta1) * theta
    }
}

/// One accepted step of Dormand-Prince, as the step loop reports it to its [`Observer`].
pub(crate) struct AcceptedStep<'a, T: Real, const NX: usize> {
    pub(crate) t0: T,
    pub(crate) t1: T,
    pub(crate) h: T,
    pub(crate) x0: &'a SVector<T, NX>,
    pub(crate) x1: &'a SVector<T, NX>,
    pub(crate) k: &'a [SVector<T, NX>; STAGES],
    dense: &'a [T; STAGES],
}

impl<'a, T: Real, const NX: usize> Step<T, NX> for AcceptedStep<'a, T, NX> {
    fn ends(&self) -> Ends<'_, T, NX> {
        Ends { t0: self.t0, t1: self.t1, x1: self.x1 }
    }

    /// The dense output of this step, computed on demand: five vector operations, no evaluation.
    fn extension(&mut self) -> Result<impl Fn(T) -> SVector<T, NX> + use<'a, T, NX>, IntegrationError> {
        let interpolant = Dopri5Interpolant::new(self.t0, self.h, self.x0, self.x1, self.k, self.dense);
        Ok(move |t| interpolant.eval(t))
    }
}

/// Samples the solution at the validated times `t_eval` from the continuous extension of each step; shared by the
/// dense output of Dormand-Prince and of Radau IIA.
pub(crate) struct Sampler<'a, T: Real, const NX: usize> {
    t_eval: &'a [T],
    next: usize,
    dir: T,
    /// The samples taken so far.
    pub(crate) trajectory: Trajectory<T, NX>,
}

impl<'a, T: Real, const NX: usize> Sampler<'a, T, NX> {
    /// A sampler of the times `t_eval`, already checked by [`check_samples`] against `span`.
    pub(crate) fn new(span: (T, T), t_eval: &'a [T]) -> Self {
        Self { t_eval, next: 0, dir: direction(span.0, span.1), trajectory: Trajectory::with_capacity(t_eval.len()) }
    }
}

impl<T: Real, const NX: usize, S: Step<T, NX>> Observer<T, NX, S> for Sampler<'_, T, NX> {
    fn start(&mut self, t: T, x: &SVector<T, NX>) {
        while let Some(&sample) = self.t_eval.get(self.next) {
            if sample != t {
                break;
            }
            self.trajectory.push(sample, *x);
            self.next += 1;
        }
    }

    fn step(&mut self, step: &mut S) -> Result<ControlFlow<()>, IntegrationError> {
        let Ends { t1, x1, .. } = step.ends();
        let x1 = *x1;
        let mut extension = None;
        while let Some(&sample) = self.t_eval.get(self.next) {
            if (sample - t1) * self.dir > T::zero() {
                break;
            }
            let x = if sample == t1 {
                x1
            } else {
                let x_of = match extension {
                    Some(ref x_of) => x_of,
                    None => extension.insert(step.extension()?),
                };
                x_of(sample)
            };
            self.trajectory.push(sample, x);
            self.next += 1;
        }
        Ok(ControlFlow::Continue(()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    /// ẋ = 4t³, so x = t⁴: a polynomial of degree 4, which the fourth-order dense output reproduces exactly.
    struct Quartic;

    impl FirstOrderSystem<1, 0> for Quartic {
        type Scalar = f64;
        const STATES: [&'static str; 1] = ["x"];
        const INPUTS: [&'static str; 0] = [];
        fn rhs(&self, t: f64, _x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
            Ok(Vector1::new(4.0 * t * t * t))
        }
    }

    #[test]
    fn interpolant_reproduces_a_quartic_and_matches_the_step_ends() {
        let (t0, h): (f64, f64) = (0.5, 0.75);
        let pair = &DORMAND_PRINCE_54;
        let coefficients = Coefficients::<f64, STAGES>::new(&pair.method);
        let mut rhs = Evaluator::new(&Quartic, crate::controller::ZeroInput);
        let x0 = Vector1::new(t0.powi(4));
        let mut k = [Vector1::zeros(); STAGES];
        k[0] = rhs.eval(t0, &x0).unwrap();
        let x1 = stages(&coefficients, &mut rhs, t0, &x0, h, &mut k).ok().unwrap();
        assert!((x1[0] - (t0 + h).powi(4)).abs() < 1e-14);
        let interpolant = Dopri5Interpolant::new(t0, h, &x0, &x1, &k, &DORMAND_PRINCE_54_DENSE);
        assert_eq!(interpolant.eval(t0), x0);
        assert!((interpolant.eval(t0 + h) - x1).norm() < 1e-15);
        assert_eq!(interpolant.t_end(), t0 + h);
        for i in 1..10 {
            let t = t0 + h * f64::from(i) / 10.0;
            assert!((interpolant.eval(t)[0] - t.powi(4)).abs() < 1e-14, "t = {t}");
        }
    }

    #[test]
    fn sample_times_are_validated() {
        let ok = |span, t: &[f64]| check_samples(span, t).is_ok();
        assert!(ok((0.0, 1.0), &[0.0, 0.5, 0.5, 1.0]));
        assert!(ok((1.0, 0.0), &[1.0, 0.5, 0.0]));
        assert!(ok((0.0, 1.0), &[]));
        assert!(!ok((0.0, 1.0), &[0.5, 0.25]));
        assert!(!ok((1.0, 0.0), &[0.25, 0.5]));
        assert!(!ok((0.0, 1.0), &[1.5]));
        assert!(!ok((0.0, 1.0), &[-0.1]));
        assert!(!ok((0.0, 1.0), &[f64::NAN]));
    }
}
