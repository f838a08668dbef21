use lagrange::nalgebra::{Vector2, Vector3};
use lagrange::{kinematic::{ControlAffine, ControlSystem, LieBrackets}, prelude::*};

control_system! {
    /// One bad function; every use of the system below compiles against the stub.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        parameters: [l],
        dynamics: [v * cosine(theta), v * sin(theta), omega / l],
        brackets: 2,
    }
}

fn main() {
    let s = Unicycle { l: 1.0 };
    let (x, u) = (Vector3::zeros(), Vector2::zeros());
    let _ = (s.dynamics(&x, &u), s.state_jacobian(&x, &u), s.input_jacobian(&x, &u), s.drift(&x));
    let _ = (s.input_fields(&x), s.brackets(&x), s.lie_algebra_rank(&x), Unicycle::STATES);
    let _ = Rk4::new(0.1).integrate(&s, (0.0, 1.0), x, ConstantInput(u));
}
