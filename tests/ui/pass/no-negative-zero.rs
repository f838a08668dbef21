//! No `-0` where lagrange prints: the derived equations of the cart-pole, as text and as LaTeX, show none, although
//! C's entry `-mp l sin(θ) θ̇` is −0 in IEEE arithmetic at rest. The generated code returns that −0 as it is (it
//! equals 0, and adding +0 to every entry cost an addition each); a program printing numbers with nalgebra maps it
//! to +0 where it prints, as the README shows.
use lagrange::lagrangian;
use lagrange::nalgebra::Vector2;

lagrangian! {
    /// The cart-pole.
    pub struct CartPole {
        coordinates: [x, theta],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
    }
}

/// Whether `text` has a `-0` that is not the start of a number such as `-0.5`.
fn has_negative_zero(text: &str) -> bool {
    text.match_indices("-0").any(|(k, _)| !text[k + 2..].starts_with(|c: char| c == '.' || c.is_ascii_digit()))
}

fn main() {
    use lagrange::Lagrangian;
    let equations = CartPole::equations();
    let (text, latex) = (equations.to_string(), equations.to_latex());
    assert!(text.contains("C[0][1] = -l*mp*sin(theta)*dot(theta)") && !has_negative_zero(&text), "{text}");
    assert!(!has_negative_zero(&latex), "{latex}");
    let system = CartPole::new();
    let (q, qd) = (Vector2::new(0.0, 0.4), Vector2::zeros());
    let c = system.coriolis_matrix(&q, &qd);
    assert!(c.iter().all(|v| *v == 0.0), "{c:?}");
    // The entry −mp l sin(θ) θ̇ is −0 in IEEE arithmetic; printed after `+ 0.0`, as the README says, it is `0`.
    assert!(c.iter().any(|v| v.is_sign_negative()), "{c:?}");
    let printed = format!("{}", c.map(|v| v + 0.0));
    assert!(!has_negative_zero(&printed), "{printed}");
    let bias = system.coriolis_vector(&q, &qd);
    assert!(bias.iter().all(|v| *v == 0.0), "{bias:?}");
}
