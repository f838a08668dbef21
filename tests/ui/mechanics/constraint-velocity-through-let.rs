use lagrange::lagrangian;

lagrangian! {
    pub struct Bead {
        coordinates: [x, y],
        parameters: [m = 1.0],
        let speed = dot(x).powi(2) + dot(y).powi(2);
        kinetic: m / 2.0 * speed,
        potential: 0.0,
        constraints: [y - speed],
    }
}

fn main() {}
