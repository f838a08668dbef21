//! The one-legged hopper shared by `tests/hybrid/hybrid_hopper.rs` and `examples/hopper.rs`: a point-mass body on a
//! massless spring leg, flight, compression and decompression as the modes of a hybrid automaton, and the thrust
//! controller that holds the apex height.

use lagrange::error::DynamicsError;
use lagrange::hybrid::{HybridSystem, Transition};
use lagrange::integrate::Event;
use lagrange::nalgebra::{SVector, Vector2};
use lagrange::prelude::*;

lagrangian! {
    /// The body in flight: a point mass `m` at (`x`, `y`), the leg massless.
    pub(crate) struct Flight {
        coordinates: [x, y],
        parameters: [m = 1.0, g = 9.81],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
    }
}

lagrangian! {
    /// The body in stance: the leg, a spring of stiffness `k` and rest length `rest`, from the foot at (`foot`, 0).
    pub(crate) struct Stance {
        coordinates: [x, y],
        parameters: [m = 1.0, g = 9.81, k = 2000.0, rest = 1.0, foot = 0.0],
        let r = sqrt((x - foot).powi(2) + y.powi(2));
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y + k / 2.0 * (r - rest).powi(2),
    }
}

/// The modes, in the order of the automaton.
pub(crate) const FLIGHT: usize = 0;
pub(crate) const COMPRESSION: usize = 1;
pub(crate) const DECOMPRESSION: usize = 2;

/// The hopper in one mode. The state is (x, y, ẋ, ẏ, foot, rest): the body, the foot's position on the ground
/// (set at touchdown) and the spring's rest length (changed by the thrust), both constant along every arc.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Hopper {
    /// The mode: [`FLIGHT`], [`COMPRESSION`] or [`DECOMPRESSION`].
    pub(crate) mode: usize,
    /// The body's mass, kg.
    pub(crate) m: f64,
    /// Gravity, m/s².
    pub(crate) g: f64,
    /// The leg's stiffness, N/m.
    pub(crate) k: f64,
}

impl Hopper {
    /// The stance flow about the foot and with the rest length of state `s`.
    pub(crate) fn stance(&self, s: &SVector<f64, 6>) -> Stance {
        Stance { m: self.m, g: self.g, k: self.k, rest: s[5], foot: s[4] }
    }

    /// The flight flow.
    pub(crate) fn flight(&self) -> Flight {
        Flight { m: self.m, g: self.g }
    }

    /// The mechanical energy in this mode: the spring's energy counts in stance only.
    pub(crate) fn energy(&self, s: &SVector<f64, 6>) -> f64 {
        let (q, qd) = (Vector2::new(s[0], s[1]), Vector2::new(s[2], s[3]));
        if self.mode == FLIGHT { self.flight().total_energy(&q, &qd) } else { self.stance(s).total_energy(&q, &qd) }
    }
}

impl FirstOrderSystem<6, 0> for Hopper {
    type Scalar = f64;
    const STATES: [&'static str; 6] = ["x", "y", "xd", "yd", "foot", "rest"];
    const INPUTS: [&'static str; 0] = [];

    fn rhs(&self, t: f64, s: &SVector<f64, 6>, _u: &SVector<f64, 0>) -> Result<SVector<f64, 6>, DynamicsError> {
        let body = s.fixed_rows::<4>(0).into_owned();
        let flow = if self.mode == FLIGHT {
            self.flight().rhs(t, &body, &Vector2::zeros())?
        } else {
            self.stance(s).rhs(t, &body, &Vector2::zeros())?
        };
        let mut ds = SVector::<f64, 6>::zeros();
        ds.fixed_rows_mut::<4>(0).copy_from(&flow);
        Ok(ds)
    }
}

/// The controller: the touchdown angle of the leg from the vertical, the target apex and the thrust gain.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Control {
    /// The leg's angle from the vertical at touchdown, rad (positive ahead, towards +x).
    pub(crate) leg_angle: f64,
    /// The target apex height h*, m.
    pub(crate) target: f64,
    /// The thrust per metre of apex error, K (dimensionless).
    pub(crate) gain: f64,
    /// The largest thrust, m; the thrust is never negative, so the leg is never shorter than L at liftoff.
    pub(crate) max_thrust: f64,
}

/// The hopping machine: its parameters, its rest length L and its controller.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Machine {
    /// The body's mass, kg.
    pub(crate) m: f64,
    /// Gravity, m/s².
    pub(crate) g: f64,
    /// The leg's stiffness, N/m.
    pub(crate) k: f64,
    /// The leg's rest length L, m.
    pub(crate) rest: f64,
    /// The controller.
    pub(crate) control: Control,
}

impl Machine {
    /// The flow of mode `mode`.
    pub(crate) fn mode(&self, mode: usize) -> Hopper {
        Hopper { mode, m: self.m, g: self.g, k: self.k }
    }

    /// The thrust at the bottom of the stance in state `s`: δ = K (h* − h), with the apex height h = E/(m g) of
    /// the passive hop so far (exact in vertical hopping, where all the energy is potential at the apex).
    pub(crate) fn thrust(&self, s: &SVector<f64, 6>) -> f64 {
        let apex = self.mode(COMPRESSION).energy(s) / (self.m * self.g);
        (self.control.gain * (self.control.target - apex)).clamp(0.0, self.control.max_thrust)
    }

    /// The automaton: flight → compression at touchdown, compression → decompression at the bottom (the thrust),
    /// decompression → flight at liftoff; the apex (ẏ falling through zero) observed.
    pub(crate) fn automaton(&self) -> HybridSystem<'_, Hopper, f64, 6> {
        let (l, angle) = (self.rest, self.control.leg_angle);
        let touchdown = Event::new(move |_t, s: &SVector<f64, 6>| s[1] - l * angle.cos()).falling().named("touchdown");
        let bottom = Event::new(|_t, s: &SVector<f64, 6>| radial_velocity(s)).rising().named("bottom");
        let liftoff = Event::new(|_t, s: &SVector<f64, 6>| leg_length(s) - s[5]).rising().named("liftoff");
        HybridSystem::new([self.mode(FLIGHT), self.mode(COMPRESSION), self.mode(DECOMPRESSION)])
            .transition(Transition::new(FLIGHT, COMPRESSION, touchdown, move |_t, s: &SVector<f64, 6>| {
                let mut s = *s;
                (s[4], s[5]) = (s[0] + l * angle.sin(), l);
                s
            }))
            .transition(Transition::new(COMPRESSION, DECOMPRESSION, bottom, move |_t, s: &SVector<f64, 6>| {
                let mut s = *s;
                s[5] += self.thrust(&s);
                s
            }))
            .transition(Transition::new(DECOMPRESSION, FLIGHT, liftoff, move |_t, s: &SVector<f64, 6>| {
                let mut s = *s;
                s[5] = l;
                s
            }))
            .observe(Event::new(|_t, s: &SVector<f64, 6>| s[3]).falling().named("apex"))
    }
}

/// The leg's length r = |body − foot|.
pub(crate) fn leg_length(s: &SVector<f64, 6>) -> f64 {
    ((s[0] - s[4]).powi(2) + s[1].powi(2)).sqrt()
}

/// The leg's rate of extension ṙ.
pub(crate) fn radial_velocity(s: &SVector<f64, 6>) -> f64 {
    ((s[0] - s[4]) * s[2] + s[1] * s[3]) / leg_length(s)
}

/// The test machine: 1 kg on a 2000 N/m leg of 1 m, aiming at a 1.35 m apex with the gain 0.05, its leg at
/// `leg_angle` at touchdown.
pub(crate) fn machine(leg_angle: f64) -> Machine {
    Machine {
        m: 1.0,
        g: 9.81,
        k: 2000.0,
        rest: 1.0,
        control: Control { leg_angle, target: 1.35, gain: 0.05, max_thrust: 0.05 },
    }
}

/// Dormand-Prince at tolerances of 1e-12.
pub(crate) fn tight() -> DormandPrince<f64> {
    DormandPrince::with_tolerances(1e-12, 1e-12)
}
