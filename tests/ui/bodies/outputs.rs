use lagrange::lagrangian;

// A name the struct has already, a name given twice, an output quadratic in the velocities and a 2×3 matrix.
lagrangian! {
    pub struct Arm {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let tip = [l * cos(theta), l * sin(theta), 0.0];
        kinetic: m / 2.0 * dot(tip).norm_squared(),
        potential: m * g * tip.y,
        outputs: [
            state = tip,
            hand = tip,
            hand = 2.0 * tip,
            energy = dot(tip).norm_squared(),
            block = [[1.0, 0.0, 0.0], [0.0, 1.0, theta]],
        ],
    }
}

fn main() {}
