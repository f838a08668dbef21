use lagrange::lagrangian;

// A power of one factor beyond 2²⁹ cannot be derived: an error at the power, not an overflow of the macro.
lagrangian! {
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2) + dot(x).powi(2147483647).powi(2),
        potential: k / 2.0 * x.powi(300000000) * x.powi(300000000),
    }
}

fn main() {}
