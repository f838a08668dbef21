//! Radau IIA of order 5 with error control, for stiff systems: simplified Newton on the stage equations with the
//! Jacobian ∂f/∂x kept over several steps, after Hairer & Wanner's code `RADAU5`.
//!
//! A step of size h from (t₀, x₀) solves the collocation equations for the stage increments zᵢ = Xᵢ − x₀,
//!
//! ```text
//! zᵢ = h Σⱼ aᵢⱼ f(t₀ + cⱼh, x₀ + zⱼ),   i = 1, 2, 3,        x₁ = x₀ + z₃,
//! ```
//!
//! (A and c in [`RADAU_IIA_5`]) by simplified Newton iterations whose matrix I ⊗ I/h·A⁻¹ − I ⊗ J uses one Jacobian
//! J ≈ ∂f/∂x(t₀, x₀). In the variables W = (T⁻¹ ⊗ I) Z the matrix decouples into the real NX × NX matrix
//! γ̂/h·I − J and the complex one (α + iβ)/h·I − J, each factored once per step size (Hairer & Wanner, *Solving
//! Ordinary Differential Equations II*, 2nd ed., Sec. IV.8). The rest follows `RADAU5` (ibid.) closely:
//!
//! - **Tolerances**: like `RADAU5`, the user's tolerances are mapped to rtol′ = 0.1·rtol^(2/3) and
//!   atol′ = rtol′·atol/rtol, so that a tolerance means about the same accuracy as for an explicit method; errors
//!   and Newton corrections are measured in the RMS norm scaled by atol′ + rtol′·|x₀ᵢ|.
//! - **Newton**: at most `max_newton_iterations` iterations (default 7); the contraction θ of the corrections is
//!   estimated from the second iteration on, and an iteration that will not reach the tolerance
//!   κ = max(10ε/rtol′, min(0.03, √rtol′)) in the iterations left, or that diverges, rejects the step with a
//!   smaller size predicted from θ. The first iterate extrapolates the collocation polynomial of the last step.
//! - **Error estimate**: (γ̂/h·I − J)⁻¹ (f(t₀, x₀) + Σᵢ dᵢ·zᵢ/h), an embedded formula of order 3 filtered by the
//!   real Newton matrix so that it stays bounded on stiff components (ibid., eq. (8.19)), with the second filtering
//!   (8.20) after a rejected or first step.
//! - **Step size**: h_new = h·min(5, max(1/8, fac/err^(1/4))) with fac = 0.9·(1 + 2·nit)/(newt + 2·nit), combined
//!   with Gustafsson's predictive controller; the Jacobian is evaluated again only when θ > 0.001, and the Newton
//!   matrices are kept when the step size would change by a factor in [1, 1.2].
//!
//! The Jacobian comes from a [`JacobianSource`]: [`FiniteDifferences`] of the closed-loop dynamics for
//! [`Integrator::integrate`](super::Integrator::integrate), or the symbolic linearisation of a mechanical system ([`Linearized`](super::Linearized))
//! through [`Radau5::integrate_with`]. The statistics count the evaluations of the dynamics (those of a
//! finite-difference Jacobian included), the Jacobians, the pairs of factorizations and the Newton iterations.

use core::cmp::Ordering;

use nalgebra::{Complex, SMatrix, SVector};

use crate::controller::Controller;
use crate::error::{DynamicsError, IntegrationError};
use crate::integrate::dopri5::{Sampler, check_samples};
use crate::integrate::explicit::{Evaluator, first_non_finite};
use crate::integrate::failure::finish;
use crate::integrate::jacobian::{FiniteDifferences, JacobianSource, infinity_norm};
use crate::integrate::lu::Lu;
use crate::integrate::observer::{Ends, Observer, Recorder, Step, StepLoop};
use crate::integrate::radau_tableau::RADAU_IIA_5;
use crate::integrate::{IntegrationFailure, Stats, Tolerances, Trajectory, check_initial_state, check_span, direction};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant, to_f64};

/// The Radau IIA method of order 5 with adaptive steps (see the module documentation of `integrate/radau.rs`) and its options.
///
/// ```
/// use lagrange_runtime::integrate::{Radau5, Tolerances};
///
/// let tight = Radau5::<f64>::with_tolerances(1e-8, 1e-10);
/// let capped = Radau5::from(Tolerances::default().with_max_step(0.1));
/// assert_eq!(capped.tolerances.rtol, 1e-6);
/// # let _ = (tight, capped);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radau5<T> {
    /// The tolerances and step bounds; default rtol = atol = 10⁻⁶, first step 10⁻⁶, at most 100 000 attempted
    /// steps. The relative tolerance must be positive.
    pub tolerances: Tolerances<T>,
    /// The most Newton iterations per step attempt, at least 1; default 7, as `RADAU5`.
    pub max_newton_iterations: usize,
}

impl<T: Real> Default for Radau5<T> {
    fn default() -> Self {
        Self::from(Tolerances::default())
    }
}

impl<T: Real> From<Tolerances<T>> for Radau5<T> {
    /// The method with `tolerances` and 7 Newton iterations.
    fn from(tolerances: Tolerances<T>) -> Self {
        Self { tolerances, max_newton_iterations: 7 }
    }
}

/// One accepted step of Radau IIA, as the step loop reports it to its [`Observer`].
pub(crate) struct RadauStep<'a, T: Real, const NX: usize> {
    t0: T,
    t1: T,
    /// The signed step size t₁ − t₀.
    h: T,
    x1: &'a SVector<T, NX>,
    /// The coefficients of the step's collocation polynomial about (t₁, x₁), in Newton form.
    cont: &'a [SVector<T, NX>; 3],
    /// |h|·‖J‖∞, an upper bound of |h| times the spectral radius of the Jacobian in use: below about 3.3 the step
    /// is inside the stability region of Dormand-Prince.
    pub(crate) stiffness: T,
}

impl<'a, T: Real, const NX: usize> Step<T, NX> for RadauStep<'a, T, NX> {
    fn ends(&self) -> Ends<'_, T, NX> {
        Ends { t0: self.t0, t1: self.t1, x1: self.x1 }
    }

    /// The collocation polynomial of the step, the dense output of `RADAU5` (its `CONTR5`): a cubic through x₀
    /// and the three stages, the last of which is x₁, of order 3 between them; it costs no evaluation.
    fn extension(&mut self) -> Result<impl Fn(T) -> SVector<T, NX> + use<'a, T, NX>, IntegrationError> {
        let [c1, c2, _] = RADAU_IIA_5.c.map(constant::<T>);
        let (c1m1, c2m1) = (c1 - T::one(), c2 - T::one());
        let (t1, h, x1, cont) = (self.t1, self.h, *self.x1, *self.cont);
        Ok(move |t| {
            let s = (t - t1) / h;
            x1 + (cont[0] + (cont[1] + cont[2] * (s - c1m1)) * (s - c2m1)) * s
        })
    }
}

impl<T: Real> StepLoop<T> for Radau5<T> {
    type Accepted<'s, const NX: usize>
        = RadauStep<'s, T, NX>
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
        O: for<'s> Observer<T, NX, RadauStep<'s, T, NX>>,
    {
        self.observe(system, span, x0, controller, &mut FiniteDifferences, observer)
    }
}

/// Why a step attempt failed before its error could be estimated.
enum AttemptFailure {
    /// Newton's method will not converge or diverges: retry with the step multiplied by this factor.
    Shrink(f64),
}

impl<T: Real> Radau5<T> {
    /// The default options: rtol = atol = 1e-6, first step 10⁻⁶, at most 100 000 steps, 7 Newton iterations.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The default options with the tolerances `rtol` and `atol`.
    #[must_use]
    pub fn with_tolerances(rtol: T, atol: T) -> Self {
        Self::from(Tolerances::new(rtol, atol))
    }

    /// Integrates like [`Integrator::integrate`](super::Integrator::integrate) with the Jacobian from `jacobian`, for example
    /// [`Linearized`](super::Linearized) for a system declared with `lagrangian!`.
    ///
    /// # Errors
    /// As [`Integrator::integrate`](super::Integrator::integrate). A step whose Newton iteration fails is retried smaller; when the step size
    /// then underflows, the error is the last [`NewtonNotConverged`](IntegrationError::NewtonNotConverged) (or
    /// [`SingularNewtonMatrix`](IntegrationError::SingularNewtonMatrix), or failed evaluation) rather than a bare
    /// [`StepSizeUnderflow`](IntegrationError::StepSizeUnderflow).
    pub fn integrate_with<S, C, J, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        mut jacobian: J,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        J: JacobianSource<S, NX, NU>,
    {
        let mut recorder = Recorder::with_capacity(0);
        let (stats, result) = self.observe(system, span, x0, controller, &mut jacobian, &mut recorder);
        finish(recorder.trajectory, stats, result)
    }

    /// Integrates like [`Integrator::integrate`](super::Integrator::integrate) but returns the solution at the times `t_eval` only, from the
    /// collocation polynomial of each step (the continuous extension of `RADAU5`, its `CONTR5`), with the Jacobian
    /// by finite differences; [`integrate_dense_with`](Self::integrate_dense_with) takes another source.
    ///
    /// The polynomial interpolates x₀ and the three stages; it is of order 3 between the step's ends (a local
    /// error O(h⁴), where the step's end points are of order 5), so between the ends it is about as accurate as
    /// the tolerance rtol′ = 0.1·rtol^(2/3) to which the local error is controlled (see the
    /// module documentation of `integrate/radau.rs`), coarser than the ends: 4.6·10⁻⁷ for rtol = 10⁻⁸. On the slow manifold of a stiff problem the filtered error
    /// estimate lets steps grow far beyond what the cubic between the ends resolves (on the Prothero-Robinson
    /// problem, steps of 2.4 s with an interpolation error of 10⁻² at rtol = 10⁻⁶): bound
    /// [`max_step`](Tolerances::max_step) by the time scale of the slow motion when the values between the steps
    /// matter. The steps are the same as without `t_eval` and cost no extra evaluations. The times must
    /// lie within the span and be ordered in the direction of integration (repeats are allowed); a time equal to
    /// the end of a step returns that step's solution exactly. The trajectory holds one state per time in
    /// `t_eval` and the statistics of the steps, as for
    /// [`DormandPrince::integrate_dense`](super::DormandPrince::integrate_dense).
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
        self.integrate_dense_with(system, span, x0, controller, FiniteDifferences, t_eval)
    }

    /// [`integrate_dense`](Self::integrate_dense) with the Jacobian from `jacobian`, for example
    /// [`Linearized`](super::Linearized).
    ///
    /// # Errors
    /// As [`integrate_dense`](Self::integrate_dense).
    pub fn integrate_dense_with<S, C, J, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        mut jacobian: J,
        t_eval: &[T],
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        J: JacobianSource<S, NX, NU>,
    {
        if let Err(error) = check_span(span).and_then(|()| check_samples(span, t_eval)) {
            return Err(IntegrationFailure { error, partial: Trajectory::default() });
        }
        let mut sampler = Sampler::new(span, t_eval);
        let (stats, result) = self.observe(system, span, x0, controller, &mut jacobian, &mut sampler);
        finish(sampler.trajectory, stats, result)
    }

    /// Runs the step loop with a fresh evaluator, reporting every accepted step to `observer`, and returns the
    /// statistics with the evaluations counted.
    pub(crate) fn observe<S, C, J, O, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        jacobian: &mut J,
        observer: &mut O,
    ) -> (Stats, Result<(), IntegrationError>)
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        J: JacobianSource<S, NX, NU>,
        O: for<'s> Observer<T, NX, RadauStep<'s, T, NX>>,
    {
        let mut rhs = Evaluator::new(system, controller);
        let mut stats = Stats::default();
        let result = self.run(&mut rhs, span, x0, jacobian, observer, &mut stats);
        stats.rhs_evaluations = rhs.evaluations;
        (stats, result)
    }

    /// Checks the options.
    pub(crate) fn validate(&self) -> Result<(), IntegrationError> {
        let invalid = |reason| Err(IntegrationError::InvalidArgument { reason });
        if !(self.tolerances.rtol > T::zero() && self.tolerances.rtol.is_finite()) {
            return invalid("the relative tolerance of Radau IIA must be finite and positive");
        }
        self.tolerances.validate()?;
        if self.max_newton_iterations == 0 {
            return invalid("Newton's method needs at least one iteration");
        }
        Ok(())
    }

    /// The step loop: validation, the first evaluation, then attempted steps until the end of the span or until
    /// the observer stops it. The evaluations are counted by `rhs`, the rest in `stats`.
    #[allow(clippy::too_many_lines)]
    pub(crate) fn run<S, C, J, O, const NX: usize, const NU: usize>(
        &self,
        rhs: &mut Evaluator<'_, S, C, NU>,
        (t0, t1): (T, T),
        x0: SVector<T, NX>,
        source: &mut J,
        observer: &mut O,
        stats: &mut Stats,
    ) -> Result<(), IntegrationError>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        J: JacobianSource<S, NX, NU>,
        O: for<'s> Observer<T, NX, RadauStep<'s, T, NX>>,
    {
        self.validate()?;
        check_span((t0, t1))?;
        check_initial_state(t0, &x0)?;
        self.tolerances.check_precision(&x0)?;
        observer.start(t0, &x0);
        if t0 == t1 {
            return Ok(());
        }

        let tableau = &RADAU_IIA_5;
        let k = |v: f64| constant::<T>(v);
        let [c1, c2, _] = tableau.c.map(k);
        let (c1m1, c2m1, c1mc2) = (c1 - T::one(), c2 - T::one(), c1 - c2);
        let dd = tableau.error.map(k);
        let gamma = k(tableau.real_eigenvalue);
        let (alpha, beta) = (k(tableau.complex_eigenvalue.0), k(tableau.complex_eigenvalue.1));
        let tr = tableau.transform.map(|row| row.map(k));
        let ti = tableau.inverse_transform.map(|row| row.map(k));

        let uround = T::default_epsilon();
        let rtol = k(0.1) * self.tolerances.rtol.powf(k(2.0 / 3.0));
        let atol = rtol * (self.tolerances.atol / self.tolerances.rtol);
        let fnewt = (k(10.0) * uround / rtol).max(k(0.03).min(rtol.sqrt()));
        let nit = self.max_newton_iterations;
        let (safe, fac_max, fac_min, thet) = (k(0.9), k(5.0), k(0.125), k(0.001));
        let cfac = safe * k(1.0 + 2.0 * nit as f64);

        let dir = direction(t0, t1);
        let length = (t1 - t0).abs();
        let max_step = self.tolerances.max_step.map_or(length, |h| h.min(length));
        let resolution = k(10.0) * uround;
        let scale_of = |x: &SVector<T, NX>| x.map(|v| atol + rtol * v.abs());
        let rms = |v: &SVector<T, NX>, scale: &SVector<T, NX>| {
            if NX == 0 { T::zero() } else { (v.component_div(scale).norm_squared() / k(NX as f64)).sqrt() }
        };

        let (mut t, mut x) = (t0, x0);
        let mut f0 = rhs.eval(t, &x)?;
        if let Some((index, value)) = first_non_finite(&f0) {
            return Err(IntegrationError::Dynamics {
                t: to_f64(t),
                source: DynamicsError::NonFiniteOutput { index, value },
            });
        }
        let mut h = self.tolerances.initial_step.unwrap_or(k(1e-6)).min(max_step);
        let mut jac = SMatrix::<T, NX, NX>::zeros();
        let mut jac_norm = T::zero();
        let (mut need_jacobian, mut current_jacobian) = (true, false);
        let mut factors: Option<(Lu<T, NX>, Lu<Complex<T>, NX>, T)> = None;
        let (mut first, mut reject) = (true, false);
        let mut cont = [SVector::<T, NX>::zeros(); 3];
        let mut h_old = dir * h;
        let mut faccon = T::one();
        let (mut accepted, mut h_acc, mut err_acc) = (0usize, h, k(1e-2));
        let mut attempts = 0;
        let mut failure: Option<IntegrationError> = None;

        while t != t1 {
            if need_jacobian {
                let u = rhs.input(t, &x);
                let system = rhs.system();
                let mut closed_loop = |y: &SVector<T, NX>| {
                    rhs.eval(t, y).map_err(|error| match error {
                        IntegrationError::Dynamics { source, .. } => source,
                        _ => DynamicsError::NonFiniteOutput { index: 0, value: f64::NAN },
                    })
                };
                jac = source
                    .jacobian(system, t, &x, &u, &mut closed_loop)
                    .map_err(|source| IntegrationError::Dynamics { t: to_f64(t), source })?;
                stats.jacobian_evaluations += 1;
                jac_norm = infinity_norm(&jac);
                (need_jacobian, current_jacobian) = (false, true);
                factors = None;
            }
            if attempts >= self.tolerances.max_steps {
                return Err(IntegrationError::TooManySteps { t: to_f64(t), steps: self.tolerances.max_steps });
            }
            let remaining = (t1 - t).abs();
            let last = h * k(1.0001) >= remaining;
            // NaN is not resolved either.
            let unresolved =
                matches!(h.partial_cmp(&(resolution * t.abs().max(T::one()))), None | Some(Ordering::Less));
            if !last && unresolved {
                return Err(failure.unwrap_or(IntegrationError::StepSizeUnderflow { t: to_f64(t), step: to_f64(h) }));
            }
            let step = if last { remaining } else { h };
            let hs = dir * step;
            attempts += 1;

            // The Newton matrices γ̂/h·I − J and (α + iβ)/h·I − J, factored once per step size.
            let (lu1, lu2) = match factors {
                Some((lu1, lu2, factored)) if factored == hs => (lu1, lu2),
                _ => {
                    stats.factorizations += 1;
                    let real = SMatrix::<T, NX, NX>::identity() * (gamma / hs) - jac;
                    let shift = Complex::new(alpha / hs, beta / hs);
                    let complex = jac.map(|v| Complex::new(-v, T::zero())) + SMatrix::identity() * shift;
                    match (Lu::factor(real), Lu::factor(complex)) {
                        (Some(lu1), Some(lu2)) => {
                            factors = Some((lu1, lu2, hs));
                            (lu1, lu2)
                        }
                        _ => {
                            failure = Some(IntegrationError::SingularNewtonMatrix { t: to_f64(t), iteration: 0 });
                            stats.rejected_steps += 1;
                            h = step * k(0.5);
                            reject = true;
                            factors = None;
                            continue;
                        }
                    }
                }
            };
            let (fac1, alphn, betan) = (gamma / hs, alpha / hs, beta / hs);
            let scale = scale_of(&x);

            // The first iterate: zero at the first step, else the collocation polynomial of the last step.
            let (mut z, mut w) = if first {
                ([SVector::<T, NX>::zeros(); 3], [SVector::<T, NX>::zeros(); 3])
            } else {
                let c3q = hs / h_old;
                let (c1q, c2q) = (c1 * c3q, c2 * c3q);
                let extrapolate = |cq: T| (cont[0] + (cont[1] + cont[2] * (cq - c1m1)) * (cq - c2m1)) * cq;
                let z = [extrapolate(c1q), extrapolate(c2q), extrapolate(c3q)];
                (z, transform(&ti, &z))
            };

            faccon = faccon.max(uround).powf(k(0.8));
            let mut theta = thet;
            let mut newt = 0;
            let (mut dyno_old, mut thq_old) = (T::one(), T::one());
            let outcome = loop {
                if newt >= nit {
                    break Err(AttemptFailure::Shrink(0.5));
                }
                let mut f = [SVector::<T, NX>::zeros(); 3];
                let mut evaluated = Ok(());
                for i in 0..3 {
                    let y = x + z[i];
                    let ti_stage = t + k(tableau.c[i]) * hs;
                    if let Some((index, value)) = first_non_finite(&y) {
                        evaluated = Err(IntegrationError::NonFiniteState { t: to_f64(ti_stage), index, value });
                        break;
                    }
                    match rhs.eval(ti_stage, &y) {
                        Ok(fi) => f[i] = fi,
                        Err(error) => {
                            evaluated = Err(error);
                            break;
                        }
                    }
                }
                if let Err(error) = evaluated {
                    failure = Some(error);
                    break Err(AttemptFailure::Shrink(0.5));
                }
                let a = transform(&ti, &f);
                let r1 = a[0] - w[0] * fac1;
                let r2 = a[1] - w[1] * alphn + w[2] * betan;
                let r3 = a[2] - w[2] * alphn - w[1] * betan;
                let d1 = lu1.solve(&r1);
                let d23 = lu2.solve(&r2.zip_map(&r3, Complex::new));
                let d2 = d23.map(|v| v.re);
                let d3 = d23.map(|v| v.im);
                newt += 1;
                stats.newton_iterations += 1;
                let dyno = if NX == 0 {
                    T::zero()
                } else {
                    ((d1.component_div(&scale).norm_squared()
                        + d2.component_div(&scale).norm_squared()
                        + d3.component_div(&scale).norm_squared())
                        / k(3.0 * NX as f64))
                    .sqrt()
                };
                if !dyno.is_finite() {
                    failure = Some(IntegrationError::NewtonNotConverged {
                        t: to_f64(t),
                        iterations: newt,
                        residual: to_f64(dyno),
                    });
                    break Err(AttemptFailure::Shrink(0.5));
                }
                if newt > 1 && newt < nit {
                    let thq = dyno / dyno_old;
                    theta = if newt == 2 { thq } else { (thq * thq_old).sqrt() };
                    thq_old = thq;
                    if theta < k(0.99) {
                        faccon = theta / (T::one() - theta);
                        let left = (nit - 1 - newt) as i32;
                        let dyth = faccon * dyno * theta.powi(left) / fnewt;
                        if dyth >= T::one() {
                            // Convergence is predicted only after the iterations left: retry smaller at once.
                            let qnewt = to_f64(dyth).clamp(1e-4, 20.0);
                            failure = Some(IntegrationError::NewtonNotConverged {
                                t: to_f64(t),
                                iterations: newt,
                                residual: to_f64(dyno),
                            });
                            break Err(AttemptFailure::Shrink(0.8 * qnewt.powf(-1.0 / (4.0 + f64::from(left)))));
                        }
                    } else {
                        failure = Some(IntegrationError::NewtonNotConverged {
                            t: to_f64(t),
                            iterations: newt,
                            residual: to_f64(dyno),
                        });
                        break Err(AttemptFailure::Shrink(0.5));
                    }
                }
                dyno_old = dyno.max(uround);
                w = [w[0] + d1, w[1] + d2, w[2] + d3];
                z = transform(&tr, &w);
                if faccon * dyno <= fnewt {
                    break Ok(());
                }
            };
            if let Err(AttemptFailure::Shrink(factor)) = outcome {
                stats.rejected_steps += 1;
                h = step * k(factor);
                reject = true;
                if !current_jacobian {
                    need_jacobian = true;
                }
                continue;
            }

            // The error estimate of RADAU5, filtered once more after a rejected or first step.
            let f2 = (z[0] * dd[0] + z[1] * dd[1] + z[2] * dd[2]) / hs;
            let mut err = rms(&lu1.solve(&(f0 + f2)), &scale).max(k(1e-10));
            if err >= T::one() && (first || reject) {
                let estimate = lu1.solve(&(f0 + f2));
                err = match rhs.eval(t, &(x + estimate)) {
                    Ok(f1) => rms(&lu1.solve(&(f1 + f2)), &scale).max(k(1e-10)),
                    Err(_) => T::one() / uround,
                };
                if !err.is_finite() {
                    err = T::one() / uround;
                }
            }
            let fac = safe.min(cfac / k((newt + 2 * nit) as f64));
            let mut quot = fac_min.max(fac_max.min(err.powf(k(0.25)) / fac));
            let mut h_new = step / quot;
            if err < T::one() {
                accepted += 1;
                if accepted > 1 {
                    let gustafsson = (h_acc / step) * (err * err / err_acc).powf(k(0.25)) / safe;
                    quot = quot.max(fac_min.max(fac_max.min(gustafsson)));
                    h_new = step / quot;
                }
                h_acc = step;
                err_acc = err.max(k(1e-2));
                let t_new = if last { t1 } else { t + hs };
                let x_new = x + z[2];
                if let Some((index, value)) = first_non_finite(&x_new) {
                    return Err(IntegrationError::NonFiniteState { t: to_f64(t_new), index, value });
                }
                // The collocation polynomial of the step, for the first iterate of the next.
                let ak = (z[0] - z[1]) / c1mc2;
                let cont1 = (z[1] - z[2]) / c2m1;
                let acont3 = (ak - z[0] / c1) / c2;
                let cont2 = (ak - cont1) / c1m1;
                cont = [cont1, cont2, cont2 - acont3];
                h_old = hs;
                f0 = rhs.eval(t_new, &x_new)?;
                stats.accepted_steps += 1;
                let flow = observer.step(&mut RadauStep {
                    t0: t,
                    t1: t_new,
                    h: hs,
                    x1: &x_new,
                    cont: &cont,
                    stiffness: step * jac_norm,
                })?;
                (t, x) = (t_new, x_new);
                if flow.is_break() {
                    return Ok(());
                }
                h_new = h_new.min(max_step);
                if reject {
                    h_new = h_new.min(step);
                }
                (first, reject, failure, current_jacobian) = (false, false, None, false);
                let ratio = h_new / step;
                if theta <= thet && ratio >= T::one() && ratio <= k(1.2) {
                    // Keep the step and the factored Newton matrices.
                    h = step;
                } else {
                    h = h_new;
                    need_jacobian = theta > thet;
                }
            } else {
                reject = true;
                stats.rejected_steps += 1;
                h = if first { step * k(0.1) } else { h_new };
                if !current_jacobian {
                    need_jacobian = true;
                }
            }
        }
        Ok(())
    }
}

/// (M ⊗ I) v for a 3 × 3 matrix M and three stage vectors.
fn transform<T: Real, const NX: usize>(m: &[[T; 3]; 3], v: &[SVector<T, NX>; 3]) -> [SVector<T, NX>; 3] {
    core::array::from_fn(|i| v[0] * m[i][0] + v[1] * m[i][1] + v[2] * m[i][2])
}

#[cfg(test)]
mod tests {
    use core::ops::ControlFlow;

    use nalgebra::Vector1;

    use super::*;
    use crate::controller::ZeroInput;

    /// ẋ = 3t², so x = t³: a cubic satisfies the collocation conditions of the three stages, so the collocation
    /// polynomial of every step is the solution itself.
    struct Cubic;

    impl FirstOrderSystem<1, 0> for Cubic {
        type Scalar = f64;
        const STATES: [&'static str; 1] = ["x"];
        const INPUTS: [&'static str; 0] = [];
        fn rhs(&self, t: f64, _x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
            Ok(Vector1::new(3.0 * t * t))
        }
    }

    /// Compares the continuous extension of every step with t³ and with the ends of the step.
    #[derive(Default)]
    struct Check {
        steps: usize,
        worst: f64,
    }

    impl<'s> Observer<f64, 1, RadauStep<'s, f64, 1>> for Check {
        fn start(&mut self, _t: f64, _x: &Vector1<f64>) {}

        fn step(&mut self, step: &mut RadauStep<'s, f64, 1>) -> Result<ControlFlow<()>, IntegrationError> {
            let Ends { t0, t1, x1 } = step.ends();
            let x1 = *x1;
            let x_of = step.extension()?;
            assert_eq!(x_of(t1), x1);
            for s in [0.0, 0.2, 0.5, 0.8] {
                let t = t0 + s * (t1 - t0);
                self.worst = self.worst.max((x_of(t)[0] - t.powi(3)).abs());
            }
            self.steps += 1;
            Ok(ControlFlow::Continue(()))
        }
    }

    #[test]
    fn extension_is_the_collocation_polynomial_through_the_step_ends() {
        for span in [(0.5_f64, 2.0), (2.0, -1.0)] {
            let mut check = Check::default();
            let mut rhs = Evaluator::new(&Cubic, ZeroInput);
            let mut stats = Stats::default();
            let x0 = Vector1::new(span.0.powi(3));
            let radau = Radau5::from(Tolerances::default().with_max_step(0.3));
            radau.run(&mut rhs, span, x0, &mut FiniteDifferences, &mut check, &mut stats).unwrap();
            assert!(check.steps >= 5, "{span:?}: {} steps", check.steps);
            assert!(check.worst < 1e-12, "{span:?}: {:e}", check.worst);
        }
    }
}
