use lagrange::lagrangian;

lagrangian! {
    /// The non-smooth functions with the wrong number of arguments, as functions and as methods.
    pub struct Arity {
        coordinates: [x],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: 0.0,
        forces: [min(x) + x.clamp(1.0) + atan2(x, 1.0, 2.0) + abs(x, x) + x.max()],
    }
}

fn main() {}
