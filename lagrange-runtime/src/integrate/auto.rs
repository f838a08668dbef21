//! Automatic stiffness switching in the manner of LSODA: Dormand-Prince while the problem is not stiff, Radau IIA
//! while it is, with the switches counted in [`Stats`].
//!
//! **To the stiff method**: after every accepted Dormand-Prince step, Hairer's stiffness test compares the two
//! stages evaluated at the end of the step, the sixth (at the state X₆) and the seventh (at the new solution x₁):
//! h·‖f(x₁) − f(X₆)‖/‖x₁ − X₆‖ estimates |hλ| for the dominant eigenvalue λ of the Jacobian. When it exceeds 3.25,
//! the step is at the edge of the method's stability region, held there by stability rather than accuracy; 15 such
//! verdicts with fewer than 6 clear ones in between declare the problem stiff (Hairer, Nørsett & Wanner, *Solving
//! Ordinary Differential Equations I*, 2nd ed., Sec. IV.10 and the code `DOPRI5`; L. F. Shampine, "Stiffness and
//! nonstiff differential equation solvers, II", 1977). The integration continues from the last accepted point
//! with [`Radau5`].
//!
//! **Back to the explicit method**: Radau IIA's Jacobian J bounds the spectral radius by ‖J‖∞; when
//! |h|·‖J‖∞ < 3.25 for 15 consecutive accepted steps, Dormand-Prince would be stable at the step Radau takes, and
//! it is cheaper per step, so the integration switches back (the test of LSODA in spirit: L. Petzold, "Automatic
//! selection of methods for solving stiff and nonstiff systems of ordinary differential equations", *SIAM J. Sci.
//! Stat. Comput.* 4 (1983) 136–148, which compares the step sizes both methods would take).

use core::ops::ControlFlow;

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::dopri5::AcceptedStep;
use crate::integrate::explicit::Evaluator;
use crate::integrate::failure::finish;
use crate::integrate::jacobian::{FiniteDifferences, JacobianSource};
use crate::integrate::observer::{Ends, Observer, Step};
use crate::integrate::radau::RadauStep;
use crate::integrate::tableau::DORMAND_PRINCE_54;
use crate::integrate::{
    DormandPrince, IntegrationFailure, Integrator, Radau5, Stats, Tolerances, Trajectory, check_initial_state,
    check_span,
};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant};

/// The bound on |hλ| beyond which a step is limited by stability: Dormand-Prince's stability region reaches about
/// −3.3 on the negative real axis; `DOPRI5` tests against 3.25.
const STABILITY_LIMIT: f64 = 3.25;

/// Dormand-Prince with an automatic switch to Radau IIA on stiffness and back (see the module documentation of `integrate/auto.rs`).
///
/// The trajectory holds the accepted steps of both methods; [`Stats::stiff_steps`] counts those of Radau IIA and
/// [`Stats::method_switches`] the switches, and the other counters add up the work of both.
///
/// ```
/// use lagrange_runtime::integrate::AutoSwitch;
///
/// let auto = AutoSwitch::<f64>::with_tolerances(1e-6, 1e-9);
/// assert_eq!(auto.stiff.tolerances.rtol, 1e-6);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AutoSwitch<T> {
    /// The explicit method and its options.
    pub explicit: DormandPrince<T>,
    /// The stiff method and its options.
    pub stiff: Radau5<T>,
    /// Stiff verdicts of Hairer's test that switch to the stiff method; default 15, as `DOPRI5`.
    pub stiff_verdicts: usize,
    /// Consecutive Radau steps inside Dormand-Prince's stability region that switch back; default 15.
    pub nonstiff_verdicts: usize,
}

impl<T: Real> Default for AutoSwitch<T> {
    fn default() -> Self {
        Self::from(Tolerances::default())
    }
}

impl<T: Real> From<Tolerances<T>> for AutoSwitch<T> {
    /// Both methods with `tolerances` and their other defaults.
    fn from(tolerances: Tolerances<T>) -> Self {
        Self {
            explicit: DormandPrince::from(tolerances),
            stiff: Radau5::from(tolerances),
            stiff_verdicts: 15,
            nonstiff_verdicts: 15,
        }
    }
}

impl<T: Real> AutoSwitch<T> {
    /// Both methods with the tolerances `rtol` and `atol` and their other defaults.
    #[must_use]
    pub fn with_tolerances(rtol: T, atol: T) -> Self {
        Self::from(Tolerances::new(rtol, atol))
    }

    /// Integrates like [`Integrator::integrate`], with the Jacobian of the stiff phases from `jacobian`.
    ///
    /// # Errors
    /// The first failure of either method, with the trajectory of both up to it. The options of both methods,
    /// their tolerances included, are checked before the first step, not only when a phase begins.
    pub fn integrate_with<S, C, J, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        (t0, t1): (T, T),
        x0: SVector<T, NX>,
        mut controller: C,
        mut jacobian: J,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        J: JacobianSource<S, NX, NU>,
    {
        if let Err(error) = self.check((t0, t1), &x0) {
            return Err(IntegrationFailure { error, partial: Trajectory::default() });
        }
        let mut trajectory = Trajectory::default();
        let mut total = Stats::default();
        let (mut t, mut x) = (t0, x0);
        let mut stiff = false;
        loop {
            let resume = !trajectory.is_empty();
            let (stats, result, switched) = if stiff {
                let mut phase =
                    StiffPhase { trajectory: &mut trajectory, resume, quiet: 0, limit: self.nonstiff_verdicts };
                let mut rhs = Evaluator::new(system, Borrowed(&mut controller));
                let mut stats = Stats::default();
                let result = self.stiff.run(&mut rhs, (t, t1), x, &mut jacobian, &mut phase, &mut stats);
                stats.rhs_evaluations = rhs.evaluations;
                stats.stiff_steps = stats.accepted_steps;
                let switched = phase.quiet >= self.nonstiff_verdicts;
                (stats, result, switched)
            } else {
                let mut phase = ExplicitPhase {
                    trajectory: &mut trajectory,
                    resume,
                    stiff: 0,
                    clear: 0,
                    limit: self.stiff_verdicts,
                    row: DORMAND_PRINCE_54.method.a[5].map(constant),
                };
                let (stats, result) = self.explicit.run(system, (t, t1), x, Borrowed(&mut controller), &mut phase);
                let switched = phase.stiff >= self.stiff_verdicts;
                (stats, result, switched)
            };
            total = total + stats;
            if result.is_err() || !switched {
                return finish(trajectory, total, result);
            }
            match trajectory.last() {
                Some((t_last, x_last)) if t_last != t1 => (t, x) = (t_last, *x_last),
                _ => return finish(trajectory, total, result),
            }
            total.method_switches += 1;
            stiff = !stiff;
        }
    }
}

impl<T: Real> AutoSwitch<T> {
    /// Checks the arguments of both methods, as each would before its first step.
    fn check<const NX: usize>(&self, span: (T, T), x0: &SVector<T, NX>) -> Result<(), IntegrationError> {
        self.explicit.validate()?;
        self.stiff.validate()?;
        check_span(span)?;
        check_initial_state(span.0, x0)?;
        self.explicit.tolerances.check_precision(x0)?;
        self.stiff.tolerances.check_precision(x0)
    }
}

impl<T: Real> Integrator<T> for AutoSwitch<T> {
    fn integrate<S, C, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        self.integrate_with(system, span, x0, controller, FiniteDifferences)
    }
}

/// A controller lent to one phase of the integration.
struct Borrowed<'c, C>(&'c mut C);

impl<T: Real, C: Controller<T, NX, NU>, const NX: usize, const NU: usize> Controller<T, NX, NU> for Borrowed<'_, C> {
    fn input(&mut self, t: T, x: &SVector<T, NX>) -> SVector<T, NU> {
        self.0.input(t, x)
    }
}

/// Records the Dormand-Prince steps and runs Hairer's stiffness test on each.
struct ExplicitPhase<'a, T: Real, const NX: usize> {
    trajectory: &'a mut Trajectory<T, NX>,
    /// Whether the initial point is already recorded (the phase resumes after a switch).
    resume: bool,
    stiff: usize,
    clear: usize,
    limit: usize,
    /// Row 6 of the tableau, for the state of the sixth stage.
    row: [T; 7],
}

impl<'s, T: Real, const NX: usize> Observer<T, NX, AcceptedStep<'s, T, NX>> for ExplicitPhase<'_, T, NX> {
    fn start(&mut self, t: T, x: &SVector<T, NX>) {
        if !self.resume {
            self.trajectory.push(t, *x);
        }
    }

    fn step(&mut self, step: &mut AcceptedStep<'s, T, NX>) -> Result<ControlFlow<()>, IntegrationError> {
        self.trajectory.push(step.t1, *step.x1);
        let mut sixth = *step.x0;
        for (a, k) in self.row.iter().zip(step.k).take(5) {
            sixth.axpy(step.h * *a, k, T::one());
        }
        let numerator = (step.k[6] - step.k[5]).norm_squared();
        let denominator = (step.x1 - sixth).norm_squared();
        if denominator > T::zero() && step.h.abs() * (numerator / denominator).sqrt() > constant(STABILITY_LIMIT) {
            self.clear = 0;
            self.stiff += 1;
            if self.stiff >= self.limit {
                return Ok(ControlFlow::Break(()));
            }
        } else {
            self.clear += 1;
            if self.clear == 6 {
                self.stiff = 0;
            }
        }
        Ok(ControlFlow::Continue(()))
    }
}

/// Records the Radau steps and counts those Dormand-Prince could take stably.
struct StiffPhase<'a, T: Real, const NX: usize> {
    trajectory: &'a mut Trajectory<T, NX>,
    resume: bool,
    quiet: usize,
    limit: usize,
}

impl<'s, T: Real, const NX: usize> Observer<T, NX, RadauStep<'s, T, NX>> for StiffPhase<'_, T, NX> {
    fn start(&mut self, t: T, x: &SVector<T, NX>) {
        if !self.resume {
            self.trajectory.push(t, *x);
        }
    }

    fn step(&mut self, step: &mut RadauStep<'s, T, NX>) -> Result<ControlFlow<()>, IntegrationError> {
        let Ends { t1, x1, .. } = step.ends();
        self.trajectory.push(t1, *x1);
        if step.stiffness < constant(STABILITY_LIMIT) {
            self.quiet += 1;
            if self.quiet >= self.limit {
                return Ok(ControlFlow::Break(()));
            }
        } else {
            self.quiet = 0;
        }
        Ok(ControlFlow::Continue(()))
    }
}
