use lagrange::lagrangian;

// A misspelt field, a missing position, an inertia without its rotation and a pose that depends on a velocity: all
// four reported at once.
lagrangian! {
    pub struct Bodies {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, i = 0.1],
        let r = rot_z(theta);
        bodies: [
            Body { mas: m, position: r * [l, 0.0, 0.0] },
            Body { mass: m, rotation: r, inertia: diag(i, i, i) },
            Body { mass: m, position: [l, 0.0, 0.0], inertia: diag(i, i, i) },
            Body { mass: m, position: [dot(theta), 0.0, 0.0] },
        ],
    }
}

fn main() {}
