use lagrange::lagrangian;

// Three independent shape errors in one declaration, each reported at its operator or argument with both shapes.
lagrangian! {
    pub struct Planar {
        coordinates: [x, y],
        parameters: [m = 1.0, k = 1.0],
        let p = [x, y];
        let q = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] * p;
        kinetic: m / 2.0 * dot(p).norm_squared() + p,
        potential: k / 2.0 * sin(p),
    }
}

fn main() {}
