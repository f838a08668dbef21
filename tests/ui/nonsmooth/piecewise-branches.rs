use lagrange::lagrangian;

lagrangian! {
    /// Branches a piecewise expression cannot have: no `else`, a semicolon, an empty branch.
    pub struct Branches {
        coordinates: [x],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: 0.0,
        forces: [if x > 0.0 { -x } + if x > 1.0 { -x; } else { x } + if x < -1.0 { } else { x }],
    }
}

fn main() {}
