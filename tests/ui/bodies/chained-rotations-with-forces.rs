// Two boxes on ball joints written as chained z-y-x rotations take the recursive path (their expansion would be too
// large), which does not carry `forces` yet: the error is at that section and says what to write instead.
use lagrange::prelude::*;

lagrangian! {
    pub struct TwoBoxes {
        coordinates: [a1, b1, c1, a2, b2, c2],
        parameters: [m = 1.0, l = 0.5, g = 9.81, k = 0.1],
        let r1 = rot_z(a1) * rot_y(b1) * rot_x(c1);
        let r2 = r1 * rot_z(a2) * rot_y(b2) * rot_x(c2);
        bodies: [
            Body { mass: m, position: r1 * [0.0, 0.0, -l / 2.0], rotation: r1, inertia: diag(0.02, 0.03, 0.02) },
            Body { mass: m, position: r1 * [0.0, 0.0, -l] + r2 * [0.0, 0.0, -l / 2.0], rotation: r2, inertia: diag(0.02, 0.03, 0.02) },
        ],
        gravity: [0.0, 0.0, -g],
        forces: [-k * dot(a1), 0.0, 0.0, 0.0, 0.0, 0.0],
    }
}

fn main() {
    let _ = TwoBoxes::new();
}
