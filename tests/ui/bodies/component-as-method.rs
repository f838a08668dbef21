use lagrange::lagrangian;

// A component written as a method, `c.z()`, says to drop the parentheses; `identity` takes no arguments.
lagrangian! {
    pub struct Ball {
        coordinates: [x, y, z],
        parameters: [m = 1.0, g = 9.81],
        let c = identity(3) * [x, y, z];
        let p = [x, y, z];
        kinetic: m / 2.0 * dot(p).norm_squared(),
        potential: m * g * p.z(),
    }
}

fn main() {}
