use lagrange::lagrangian;

lagrangian! {
    /// A mass that changes with the side of the origin: the jump hides in a `let`.
    pub struct Jump {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        let side = 2.0 + x.signum();
        kinetic: m * side / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
    }
}

fn main() {}
