use lagrange::lagrangian;

// Gravity of a length no body has is reported once, at `gravity`, not at the bodies.
lagrangian! {
    pub struct Planar {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        bodies: [
            Body { mass: m, position: [l * cos(theta), l * sin(theta)] },
            Body { mass: m, position: [2.0 * l * cos(theta), 2.0 * l * sin(theta)] },
        ],
        gravity: [0.0, 0.0, -g],
    }
}

fn main() {}
