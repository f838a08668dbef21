//! Errors of the runtime: failures of one dynamics evaluation (or of a system's physical validity), of an iterative
//! solve and of an integration.
//!
//! Every error carries its values as `f64`, so that no error type depends on the scalar type, and this module
//! depends on nothing else of the crate: every room reports through it. The failure of an integration that keeps
//! the partial trajectory, [`IntegrationFailure`](crate::integrate::IntegrationFailure), lives next to the trajectory in
//! `integrate`.
//!
//! Without the `std` feature every error here but [`IntegrationError`] (there is no integrator then) is available,
//! none allocates, and each implements `core::error::Error`.

use thiserror::Error;

/// Why one evaluation of the dynamics failed.
///
/// Every variant carries the offending values as `f64` so that the error type does not depend on the scalar type.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// An argument contained NaN or an infinity.
    #[error("non-finite input: `{argument}[{index}]` is {value}")]
    NonFiniteInput {
        /// The argument's name, for example `q`, `qd`, `tau` or `x`.
        argument: &'static str,
        /// The index of the offending component.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The mass matrix is not positive definite at this configuration, so the accelerations are undefined.
    #[error(
        "mass matrix is not positive definite at this configuration: Cholesky pivot {pivot} is {value} (coordinate `{coordinate}`)"
    )]
    MassMatrixNotPositiveDefinite {
        /// The index of the first pivot that is not positive.
        pivot: usize,
        /// The name of the coordinate of that pivot (empty when unknown).
        coordinate: &'static str,
        /// The value of that pivot: zero, negative, NaN, infinite, or positive but lost in rounding.
        value: f64,
    },
    /// The result of an evaluation contained NaN or an infinity although every input was finite.
    #[error("non-finite result: component {index} is {value}")]
    NonFiniteOutput {
        /// The index of the offending component.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The constraints of a constrained system are not independent at this configuration: the constraint Jacobian
    /// J(q) has lost rank, so J M⁻¹ Jᵀ is singular and the multipliers λ are undefined (a four-bar linkage at a
    /// dead point, or the same constraint declared twice).
    #[error("the constraints are not independent at this configuration: pivot {constraint} of J M⁻¹ Jᵀ is {value}")]
    DependentConstraints {
        /// The index of the first constraint whose pivot is not positive.
        constraint: usize,
        /// The value of that pivot.
        value: f64,
    },
    /// A rigid body's parameters are not physically valid, as the `validate()` that `lagrangian!` generates for
    /// bodies whose mass, inertia or rotation depend on parameters reports it.
    #[error("body {body} of `bodies` is not physically valid: {check} (the value is {value})")]
    InvalidBody {
        /// The index of the body in `bodies: [...]`, from 0.
        body: usize,
        /// The check it failed.
        check: BodyCheck,
        /// The offending value, as the check's documentation describes it.
        value: f64,
    },
}

/// Which physical check a rigid body's parameters failed: the checks `lagrangian!` makes of a body's constants at
/// compile time, made by the generated `validate()` for the quantities that depend on parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum BodyCheck {
    /// The mass is negative or not a number; the value is the mass.
    #[error("its mass is negative")]
    NegativeMass,
    /// The inertia tensor has a negative principal moment, or one that is not a number; the value is the smallest
    /// principal moment.
    #[error("its inertia is not positive definite")]
    InertiaNotPositiveDefinite,
    /// The inertia tensor has a principal moment within rounding of zero, so the mass matrix is singular; the value
    /// is that moment.
    #[error("its inertia has a zero principal moment")]
    ZeroPrincipalMoment,
    /// The largest principal moment exceeds the sum of the other two, which no mass distribution has; the value is
    /// the excess, the largest moment minus the sum of the others.
    #[error("its principal moments violate the triangle inequality")]
    TriangleInequality,
    /// The rotation R is not orthogonal; the value is the largest entry of |RᵀR − I|.
    #[error("its rotation is not orthogonal")]
    RotationNotOrthogonal,
    /// The rotation is orthogonal with determinant −1, a reflection; the value is the determinant.
    #[error("its rotation is a reflection")]
    Reflection,
}

/// Why a configuration was rejected.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum ConfigurationError {
    /// A component of q is NaN or infinite.
    #[error("non-finite configuration: `q[{index}]` is {value}")]
    NonFinite {
        /// The component.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A quaternion's norm is off 1 by more than the tolerance.
    #[error("the quaternion at `q[{index}..{}]` has norm {norm}, not 1 (tolerance {tolerance:e})", index + 4)]
    NotUnitQuaternion {
        /// The index of its first component (qx) in q.
        index: usize,
        /// Its norm.
        norm: f64,
        /// The tolerance on |norm − 1|.
        tolerance: f64,
    },
}

/// A contact force outside the friction cone.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum ContactViolation {
    /// The ground pulls the contact: its normal force is negative.
    #[error("contact {contact} (`{name}`) pulls on the ground: its normal force is {normal}")]
    Pulling {
        /// The contact's index.
        contact: usize,
        /// Its name.
        name: &'static str,
        /// Its normal force, negative.
        normal: f64,
    },
    /// The contact slips: its tangential force exceeds μ times the normal force.
    #[error("contact {contact} (`{name}`) slips: its tangential force is {ratio} times its normal force (μ = {mu})")]
    Slipping {
        /// The contact's index.
        contact: usize,
        /// Its name.
        name: &'static str,
        /// |f_t| / f_n.
        ratio: f64,
        /// The friction coefficient.
        mu: f64,
    },
}

/// Why an iterative solve (an equilibrium search, a projection onto the constraints) gave no answer.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum SolveError {
    /// Newton's method did not converge within its iteration limit.
    #[error("no convergence after {iterations} iterations: the residual is still {residual:e}")]
    NotConverged {
        /// The iterations done.
        iterations: usize,
        /// The norm of the last residual.
        residual: f64,
    },
    /// The linear system of a Newton step was singular or not finite.
    #[error("singular Newton step at iteration {iteration}")]
    Singular {
        /// The iteration at which the step failed.
        iteration: usize,
    },
    /// An evaluation of the dynamics failed.
    #[error("the dynamics failed during the solve: {0}")]
    Dynamics(#[from] DynamicsError),
}

/// Why an integration stopped before it reached the end of its time span.
///
/// Every variant that happens during the integration carries the time `t` (as `f64`) at which it happened. The
/// integrators return it inside an [`IntegrationFailure`](crate::integrate::IntegrationFailure) together with the trajectory
/// computed up to that time.
#[cfg(feature = "std")]
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum IntegrationError {
    /// An evaluation of the dynamics failed, or returned a non-finite derivative at an accepted point.
    #[error("the dynamics failed at t = {t}: {source}")]
    Dynamics {
        /// The time of the failed evaluation (a stage time, which may lie inside the step).
        t: f64,
        /// Why the evaluation failed.
        source: DynamicsError,
    },
    /// A step produced a state with NaN or an infinity, or the initial state was not finite.
    #[error("non-finite state at t = {t}: component {index} is {value}")]
    NonFiniteState {
        /// The time of the non-finite state.
        t: f64,
        /// The index of the first non-finite component.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The adaptive step size fell below the resolution of the time variable, 10·ε·max(|t|, 1), or a fixed step
    /// is so small next to |t| that it does not advance the time at all.
    ///
    /// For an adaptive method this usually means the solution has a singularity (a finite-time blow-up) near `t`,
    /// or the tolerances cannot be met in floating point.
    #[error("step size underflow at t = {t}: the step {step:e} is below the resolution of the time")]
    StepSizeUnderflow {
        /// The time at which the integration got stuck.
        t: f64,
        /// The step size that was too small.
        step: f64,
    },
    /// The integration needed more steps than its `max_steps` option allows.
    #[error("too many steps: the limit of {steps} steps was reached at t = {t}")]
    TooManySteps {
        /// The time reached with the last allowed step.
        t: f64,
        /// The limit that was reached.
        steps: usize,
    },
    /// Newton's method for the implicit equations of a step (a variational or implicit symplectic step, the stages
    /// of Radau IIA) did not bring the residual below its tolerance within its iteration limit.
    ///
    /// A fixed-step method returns it at once; an adaptive one first retries with smaller steps and returns it
    /// only when the step size underflows.
    #[error("Newton's method did not converge at t = {t}: after {iterations} iterations the residual is {residual:e}")]
    NewtonNotConverged {
        /// The time at the start of the step.
        t: f64,
        /// The iterations done.
        iterations: usize,
        /// The norm of the last residual (for the methods in momentum form, in the units of the momenta; for Radau
        /// IIA, the scaled norm of the last Newton correction).
        residual: f64,
    },
    /// The linear system of a Newton iteration was singular or not finite, so no correction could be computed.
    #[error("singular Newton matrix at t = {t} (iteration {iteration})")]
    SingularNewtonMatrix {
        /// The time at the start of the step.
        t: f64,
        /// The iteration at which the factorization failed.
        iteration: usize,
    },
    /// A method that needs a constant mass matrix (Störmer-Verlet) met a configuration where M(q, t) differs from
    /// M(q₀, t₀).
    #[error("the mass matrix is not constant: at t = {t} it differs from its initial value by {change:e} (relative)")]
    MassMatrixNotConstant {
        /// The time of the configuration.
        t: f64,
        /// The largest entry of |M(q, t) − M(q₀, t₀)| relative to the largest entry of M(q₀, t₀).
        change: f64,
    },
    /// The resets of a hybrid integration accumulate in finite time (Zeno behaviour): the intervals between the
    /// latest jumps shrink geometrically towards an accumulation point within the span, or the latest jumps are
    /// denser than [`ZenoDetection`](crate::hybrid::ZenoDetection) allows, so integrating on would take unboundedly many
    /// jumps (a bouncing ball with restitution below 1, a ball settling on a moving paddle).
    #[error("Zeno behaviour in mode {mode}: {jumps} jumps by t = {t}, accumulating at t ≈ {accumulation}")]
    Zeno {
        /// The time of the latest jump.
        t: f64,
        /// The mode entered by the latest jump.
        mode: usize,
        /// The number of jumps made so far.
        jumps: usize,
        /// The estimated accumulation time t∞, from the ratio of the latest jump intervals.
        accumulation: f64,
    },
    /// A hybrid integration needed more jumps than its limit allows.
    #[error("too many jumps: the limit of {jumps} jumps was reached at t = {t} in mode {mode}")]
    TooManyJumps {
        /// The time of the jump that exceeded the limit.
        t: f64,
        /// The mode entered by that jump.
        mode: usize,
        /// The limit that was reached.
        jumps: usize,
    },
    /// The reset map of a hybrid transition failed, or returned a state that is not finite.
    #[error("the reset map of transition {transition} failed at t = {t} in mode {mode}: {source}")]
    Reset {
        /// The time of the jump.
        t: f64,
        /// The mode the jump leaves.
        mode: usize,
        /// The index of the transition.
        transition: usize,
        /// Why the reset failed.
        source: DynamicsError,
    },
    /// The tolerances ask for more accuracy than the scalar type holds: at the largest component of the initial
    /// state, |x| = `scale`, the tolerance atol + rtol·|x| of a step's error is below ε·|x|, the spacing of the
    /// floating-point numbers there, so no step could be shown to meet it (for example rtol = atol = 10⁻¹⁰ with
    /// `f32`, whose ε is 1.2·10⁻⁷). Rejected before the integration starts, by every adaptive method.
    #[error(
        "the tolerances rtol = {rtol:e}, atol = {atol:e} are below the precision of the scalar type (ε = {epsilon:e}) \
         at the initial state's scale {scale:e}: loosen them to at least rtol = ε, or integrate in a wider type"
    )]
    ToleranceBelowPrecision {
        /// The relative tolerance.
        rtol: f64,
        /// The absolute tolerance.
        atol: f64,
        /// The machine epsilon of the scalar type.
        epsilon: f64,
        /// The largest |xᵢ| of the initial state.
        scale: f64,
    },
    /// A unilateral event function (a contact gap, see [`Event::unilateral`](crate::integrate::Event::unilateral)) was below
    /// its tolerance at a checked point of an accepted step, or at the start: the state is inside the obstacle,
    /// because a crossing was missed or the arc started there.
    #[error(
        "the gap of event {event} is {gap:e} at t = {t}{}, below its tolerance of −{tolerance:e}: the state is inside the obstacle",
        in_mode(*.mode)
    )]
    GapViolated {
        /// The time of the checked point.
        t: f64,
        /// The index of the event: in the slice passed to the integration, or for a hybrid integration the index of
        /// the transition whose guard it is.
        event: usize,
        /// The value of the gap there.
        gap: f64,
        /// The event's tolerance.
        tolerance: f64,
        /// The mode of a hybrid integration, `None` outside one.
        mode: Option<usize>,
    },
    /// An event with a rate bound ([`Event::rate_bound`](crate::integrate::Event::rate_bound)) could not be shown to keep its
    /// sign, nor be found to change it, within the evaluation limit of one step: its function stays within reach
    /// of zero by the bound for a long part of the step (a guard grazing its surface, or a bound far too large).
    #[error(
        "event {event} is unresolved in the step from t = {t}: after {evaluations} evaluations its function may \
         still vanish within its rate bound"
    )]
    EventUnresolved {
        /// The time at the start of the step.
        t: f64,
        /// The index of the event in the slice passed to the integration.
        event: usize,
        /// The evaluations spent on that step.
        evaluations: usize,
    },
    /// An event was rejected before the integration started, for example the guard of a contact row that the
    /// contact does not have.
    #[error("invalid event {event}: {reason}")]
    InvalidEvent {
        /// The index of the event in the slice passed to the integration.
        event: usize,
        /// What is wrong with it.
        reason: String,
    },
    /// A hybrid integration was asked to start in, or a transition leads to or from, a mode that does not exist.
    #[error("mode {mode} does not exist: the automaton has {modes} modes ({})", mode_user(*.transition))]
    MissingMode {
        /// The mode that does not exist.
        mode: usize,
        /// The number of modes.
        modes: usize,
        /// The transition that names it, `None` for the initial mode.
        transition: Option<usize>,
    },
    /// An accepted step left a configuration that is not one (a quaternion off the unit sphere): the integrator
    /// checks every accepted step of a system with quaternions.
    #[error("invalid configuration at t = {t}: {source}")]
    Configuration {
        /// The time of the step's end.
        t: f64,
        /// What is wrong with the configuration.
        source: ConfigurationError,
    },
    /// A contact force left the friction cone in a simulation that has no sliding mode: the contact slips (or
    /// pulls where it cannot lift off).
    #[error("contact failure at t = {t}: {violation}")]
    Contact {
        /// The time.
        t: f64,
        /// The contact and its forces.
        violation: ContactViolation,
    },
    /// An argument or option was rejected before the integration started.
    #[error("invalid argument: {reason}")]
    InvalidArgument {
        /// What was wrong, for example `the time span must be finite`.
        reason: &'static str,
    },
}

/// " in mode m" for a hybrid integration's mode, nothing outside one.
#[cfg(feature = "std")]
fn in_mode(mode: Option<usize>) -> String {
    mode.map(|m| format!(" in mode {m}")).unwrap_or_default()
}

/// Who names a missing mode: the initial mode or a transition.
#[cfg(feature = "std")]
fn mode_user(transition: Option<usize>) -> String {
    match transition {
        Some(k) => format!("named by transition {k}"),
        None => "the initial mode".to_owned(),
    }
}

#[cfg(feature = "std")]
impl IntegrationError {
    /// The time at which the integration failed, or `None` for an argument rejected before it started
    /// ([`InvalidArgument`](IntegrationError::InvalidArgument),
    /// [`ToleranceBelowPrecision`](IntegrationError::ToleranceBelowPrecision),
    /// [`InvalidEvent`](IntegrationError::InvalidEvent), [`MissingMode`](IntegrationError::MissingMode)).
    #[must_use]
    pub fn time(&self) -> Option<f64> {
        match *self {
            Self::Dynamics { t, .. }
            | Self::NonFiniteState { t, .. }
            | Self::StepSizeUnderflow { t, .. }
            | Self::TooManySteps { t, .. }
            | Self::NewtonNotConverged { t, .. }
            | Self::SingularNewtonMatrix { t, .. }
            | Self::MassMatrixNotConstant { t, .. }
            | Self::Zeno { t, .. }
            | Self::TooManyJumps { t, .. }
            | Self::Reset { t, .. }
            | Self::GapViolated { t, .. }
            | Self::EventUnresolved { t, .. }
            | Self::Configuration { t, .. }
            | Self::Contact { t, .. } => Some(t),
            Self::InvalidArgument { .. }
            | Self::ToleranceBelowPrecision { .. }
            | Self::InvalidEvent { .. }
            | Self::MissingMode { .. } => None,
        }
    }
}
