use lagrange::lagrangian;

lagrangian! {
    pub struct Planar {
        coordinates: [x, y],
        parameters: [m = 1.0, k = 1.0],
        let p = [x, y];
        kinetic: m / 2.0 * dot(p).norm_squared(),
        potential: k / 2.0 * p,
    }
}

fn main() {}
