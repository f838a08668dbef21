use lagrange::lagrangian;

lagrangian! {
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k * x.floor(),
    }
}

fn main() {}
