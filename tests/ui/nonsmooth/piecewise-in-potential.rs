use lagrange::lagrangian;

lagrangian! {
    /// A spring that only pushes: a piecewise potential has a kink where its branches meet.
    pub struct OneSided {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: if x < 0.0 { k / 2.0 * x.powi(2) } else { 0.0 },
    }
}

fn main() {}
