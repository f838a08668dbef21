use lagrange::lagrangian;

// A kind of warning lagrange does not have is an error at its name, with the closest kind.
lagrangian! {
    /// A spring.
    #[allow(lagrange::unused_lets)]
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
    }
}

fn main() {}
