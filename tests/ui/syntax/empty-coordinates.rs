use lagrange::lagrangian;

lagrangian! {
    pub struct Nothing {
        coordinates: [],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0,
        potential: k / 2.0,
    }
}

fn main() {}
