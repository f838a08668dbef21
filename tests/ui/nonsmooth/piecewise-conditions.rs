use lagrange::lagrangian;

lagrangian! {
    /// Conditions a piecewise expression cannot have: a vector, an exact equality, a logical and, no comparison.
    pub struct Conditions {
        coordinates: [x, y],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: 0.0,
        forces: [
            if [x, y] > 0.0 { 1.0 } else { 0.0 },
            if x == y { 1.0 } else { 0.0 } + if x > 0.0 && y > 0.0 { 1.0 } else { 0.0 } + if x { 1.0 } else { 0.0 },
        ],
    }
}

fn main() {}
