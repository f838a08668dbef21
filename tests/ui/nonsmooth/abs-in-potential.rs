use lagrange::lagrangian;

lagrangian! {
    /// A V-shaped potential well: `abs` has a kink at the bottom, so the energy cannot use it.
    pub struct Wedge {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k * abs(x),
    }
}

fn main() {}
