//! The machinery every explicit Runge-Kutta method shares: counted evaluations, stages and their combination.

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::tableau::ButcherTableau;
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant, to_f64};

/// A Butcher tableau converted to the scalar type of an integration, once, before the first step.
pub(crate) struct Coefficients<T, const S: usize> {
    pub(crate) a: [[T; S]; S],
    pub(crate) b: [T; S],
    pub(crate) c: [T; S],
}

impl<T: Real, const S: usize> Coefficients<T, S> {
    pub(crate) fn new(tableau: &ButcherTableau<S>) -> Self {
        Self { a: tableau.a.map(|row| row.map(constant)), b: tableau.b.map(constant), c: tableau.c.map(constant) }
    }
}

/// The dynamics and the controller, evaluated together and counted.
pub(crate) struct Evaluator<'a, S, C, const NU: usize> {
    system: &'a S,
    controller: C,
    /// The number of evaluations of the right-hand side so far.
    pub(crate) evaluations: usize,
}

impl<'a, S, C, const NU: usize> Evaluator<'a, S, C, NU> {
    pub(crate) fn new(system: &'a S, controller: C) -> Self {
        Self { system, controller, evaluations: 0 }
    }

    /// The system.
    pub(crate) fn system(&self) -> &'a S {
        self.system
    }

    /// The controller's input u = controller(t, x), without evaluating the dynamics.
    pub(crate) fn input<T: Real, const NX: usize>(&mut self, t: T, x: &SVector<T, NX>) -> SVector<T, NU>
    where
        C: Controller<T, NX, NU>,
    {
        self.controller.input(t, x)
    }

    /// Evaluates ẋ = f(t, x, u) with u = controller(t, x), so the input is state feedback at every stage.
    pub(crate) fn eval<T: Real, const NX: usize>(
        &mut self,
        t: T,
        x: &SVector<T, NX>,
    ) -> Result<SVector<T, NX>, IntegrationError>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        let u = self.controller.input(t, x);
        self.evaluations += 1;
        self.system.rhs(t, x, &u).map_err(|source| IntegrationError::Dynamics { t: to_f64(t), source })
    }
}

/// Why the stages of a step could not be completed.
pub(crate) enum StageFailure {
    /// A stage state was NaN or infinite, so the dynamics were not evaluated there.
    NonFinite { t: f64, index: usize, value: f64 },
    /// The dynamics failed.
    Failed(IntegrationError),
}

/// The first non-finite component of `x` and its value.
pub(crate) fn first_non_finite<T: Real, const NX: usize>(x: &SVector<T, NX>) -> Option<(usize, f64)> {
    x.iter().position(|v| !v.is_finite()).map(|i| (i, to_f64(x[i])))
}

/// Computes the stages `k[1..]` of a step of signed size `h` from (t, x), given `k[0]` = f(t, x).
///
/// Returns the state of the last stage, which for an FSAL method is the new solution. Every stage state is checked
/// before the dynamics see it, so a method can tell an overflowing trial step from a failing model.
pub(crate) fn stages<T, S, C, const NX: usize, const NU: usize, const ST: usize>(
    coefficients: &Coefficients<T, ST>,
    rhs: &mut Evaluator<'_, S, C, NU>,
    t: T,
    x: &SVector<T, NX>,
    h: T,
    k: &mut [SVector<T, NX>; ST],
) -> Result<SVector<T, NX>, StageFailure>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    let mut y = *x;
    for i in 1..ST {
        y = *x;
        // Row i of the explicit tableau has i entries; zip stops there.
        for (a, kj) in coefficients.a[i][..i].iter().zip(k.iter()) {
            // Structural zeros of the tableau are skipped rather than multiplied.
            if *a != T::zero() {
                y.axpy(h * *a, kj, T::one());
            }
        }
        let ti = t + coefficients.c[i] * h;
        if let Some((index, value)) = first_non_finite(&y) {
            return Err(StageFailure::NonFinite { t: to_f64(ti), index, value });
        }
        k[i] = rhs.eval(ti, &y).map_err(StageFailure::Failed)?;
    }
    Ok(y)
}

/// The combination x + h·Σⱼ wⱼ·kⱼ.
pub(crate) fn combine<T: Real, const NX: usize, const ST: usize>(
    x: &SVector<T, NX>,
    h: T,
    weights: &[T; ST],
    k: &[SVector<T, NX>; ST],
) -> SVector<T, NX> {
    let mut y = *x;
    for (w, kj) in weights.iter().zip(k) {
        if *w != T::zero() {
            y.axpy(h * *w, kj, T::one());
        }
    }
    y
}
