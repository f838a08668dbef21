//! Games declared with `control_system!`: inputs grouped by player give the `Game` implementation (names and
//! input ranges) and `play`, which joins one strategy per player into the closed loop in declaration order; a
//! declaration without players is unchanged; generated names cannot be captured by the user's items.
#![deny(missing_docs, warnings)]
#![forbid(unsafe_code)]

use lagrange::controller::ConstantInput;
use lagrange::controller::Controller;
use lagrange::game::{Game, strategy};
use lagrange::game::{Player, Strategy};
use lagrange::kinematic::ControlSystem;
use lagrange::nalgebra::{SVector, Vector1, Vector2, Vector3};
use lagrange::prelude::*;
use lagrange::scalar::Real;

// A lowercase constant named like a player and a type named like a type parameter of `play`: neither may be
// captured.
#[allow(non_upper_case_globals, dead_code)]
const pursuer: f64 = 7.0;
#[allow(dead_code)]
struct P0;

control_system! {
    /// Three players on a line: two pushers with one input each and a third with two.
    pub struct Tug {
        states: [x, y],
        inputs: [pursuer: [a], evader: [b], referee: [c, d]],
        parameters: [k = 2.0],
        dynamics: [a + k * b, c * d],
    }
}

control_system! {
    /// Simple motion in the plane, relative coordinates: the evader's position minus the pursuer's.
    pub struct SimpleMotion {
        states: [x, y],
        inputs: [pursuer: [phi], evader: [psi]],
        parameters: [vp = 1.0, ve = 0.5],
        dynamics: [ve * cos(psi) - vp * cos(phi), ve * sin(psi) - vp * sin(phi)],
    }
}

control_system! {
    /// A system without players.
    pub struct Plain {
        states: [x],
        inputs: [u],
        dynamics: [u],
    }
}

#[test]
fn players_partition_the_inputs_in_declaration_order() {
    assert_eq!(Tug::INPUTS, ["a", "b", "c", "d"]);
    let expected = [
        Player { name: "pursuer", inputs: 0..1 },
        Player { name: "evader", inputs: 1..2 },
        Player { name: "referee", inputs: 2..4 },
    ];
    assert_eq!(Tug::PLAYERS, expected);
    assert_eq!(<Tug as Game<2, 4, 3>>::PLAYERS, expected);
    assert_eq!(<Tug as Game<2, 4, 3>>::player("referee"), Some(2));
    assert_eq!(<Tug as Game<2, 4, 3>>::player("nobody"), None);
    assert_eq!(SimpleMotion::PLAYERS.map(|p| p.name), ["pursuer", "evader"]);
}

#[test]
fn play_joins_the_strategies_into_the_closed_loop() {
    let tug = Tug::new();
    let first = strategy(|t, x: &Vector2<f64>| Vector1::new(t + x[0]));
    let second = strategy(|_t, x: &Vector2<f64>| Vector1::new(10.0 * x[1]));
    let third = strategy(|_t, _x: &Vector2<f64>| Vector2::new(3.0, 4.0));
    let mut joint = tug.play(first, second, third);
    let u = joint.input(0.5, &Vector2::new(1.0, 2.0));
    assert_eq!(u, SVector::<f64, 4>::from([1.5, 20.0, 3.0, 4.0]));
    // The closed loop integrates: ẋ = (t + x) + 2·10y, ẏ = 12 with y(0) = 0, so y = 12t and
    // ẋ = x + 241t: x = 241(eᵗ − 1 − t).
    let first = strategy(|t, x: &Vector2<f64>| Vector1::new(t + x[0]));
    let second = strategy(|_t, x: &Vector2<f64>| Vector1::new(10.0 * x[1]));
    let run = DormandPrince::with_tolerances(1e-11, 1e-11)
        .integrate(&tug, (0.0, 1.0), Vector2::zeros(), tug.play(first, second, third))
        .unwrap();
    let end = run.final_state().unwrap();
    let e = std::f64::consts::E;
    assert!((end[1] - 12.0).abs() < 1e-9 && (end[0] - 241.0 * (e - 2.0)).abs() < 1e-7, "{end}");
}

/// A strategy as a type rather than a closure: head at the evader, for any scalar type.
struct PurePursuit;

impl<T: Real> Strategy<T, 2, 1> for PurePursuit {
    fn control(&mut self, _t: T, x: &SVector<T, 2>) -> SVector<T, 1> {
        Vector1::new(x[1].atan2(x[0]))
    }
}

#[test]
fn strategies_may_be_types_and_the_scalar_comes_from_the_system() {
    let game = SimpleMotion::<f32> { vp: 1.0, ve: 0.0 };
    let mut joint = game.play(PurePursuit, strategy(|_t, _x: &Vector2<f32>| Vector1::new(0.0)));
    let u = joint.input(0.0, &Vector2::new(0.0, 2.0));
    assert!((u[0] - std::f32::consts::FRAC_PI_2).abs() < 1e-6 && u[1] == 0.0);
    let x = game.dynamics(&Vector2::new(0.0, 2.0), &u);
    assert!((x - Vector2::new(0.0, -1.0)).norm() < 1e-6, "the pursuer closes in along the line of sight");
}

#[test]
fn a_declaration_without_players_is_unchanged() {
    let plain = Plain::new();
    assert_eq!(Plain::INPUTS, ["u"]);
    let run = Rk4::new(0.1).integrate(&plain, (0.0, 1.0), Vector1::new(0.0), ConstantInput(Vector1::new(2.0)));
    assert!((run.unwrap().final_state().unwrap()[0] - 2.0).abs() < 1e-12);
    let _ = Vector3::<f64>::zeros();
}
