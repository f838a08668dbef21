use lagrange::lagrangian;

lagrangian! {
    /// Constants outside the domains: `asin(2)` and a clamp whose bounds are the wrong way round.
    pub struct Domain {
        coordinates: [x],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: 0.0,
        forces: [asin(2.0) + x.clamp(1.0, -1.0)],
    }
}

fn main() {}
