use lagrange::nalgebra::{Vector1, Vector2};
use lagrange::prelude::*;

control_system! {
    /// A game whose dynamics name an unknown symbol: the only error, with no cascade into the uses below.
    pub struct Broken {
        states: [x, y],
        inputs: [pursuer: [phi], evader: [psi]],
        dynamics: [cos(psi) - cos(phi), sin(psi) - sin(phy)],
    }
}

fn main() {
    let game = Broken::new();
    let pursue = strategy(|_t, x: &Vector2<f64>| Vector1::new(x[1].atan2(x[0])));
    let flee = strategy(|_t, x: &Vector2<f64>| Vector1::new(x[1].atan2(x[0])));
    let _ = Rk4::new(0.1).integrate(&game, (0.0, 1.0), Vector2::new(1.0, 0.0), game.play(pursue, flee));
    let _ = <Broken as Game<2, 2, 2>>::PLAYERS;
}
