use lagrange::lagrangian;

lagrangian! {
    pub struct Bodies {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        bodies: [Body { mass: m, position: [l * cos(theta), l * sin(theta)] }],
        gravity: [0.0, -g * cos(theta)],
    }
}

lagrangian! {
    pub struct Lengths {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        bodies: [Body { mass: m, position: [l * cos(theta), l * sin(theta)] }],
        gravity: [0.0, 0.0, -g],
    }
}

fn main() {}
