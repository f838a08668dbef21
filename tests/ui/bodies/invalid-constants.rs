use lagrange::lagrangian;

// Constants no rigid body has, each reported at its field: a negative mass (also through a parameter's default),
// an inertia that is not symmetric, not positive definite, with a zero principal moment or against the triangle
// inequality, a scaled rotation, a constant matrix that is not orthogonal and a reflection.
lagrangian! {
    pub struct Invalid {
        coordinates: [a],
        parameters: [m = -2.0, i = 0.1],
        let r = rot_z(a);
        bodies: [
            Body { mass: -1.0, position: [a, 0.0, 0.0] },
            Body { mass: m, position: [a, 0.0, 0.0] },
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: r, inertia: [[1.0, 0.2, 0.0], [0.1, 1.0, 0.0], [0.0, 0.0, 1.0]] },
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: r, inertia: inertia(0.1, 0.2, 0.3, 0.0, 0.0, 0.0) },
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: r, inertia: diag(i, i, 0.0) },
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: r, inertia: diag(1.0, 1.0, 3.0) },
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: 2.0 * r, inertia: diag(i, i, i) },
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: [[1.0, 0.5, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], inertia: diag(i, i, i) },
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: r * diag(1.0, 1.0, -1.0), inertia: diag(i, i, i) },
        ],
    }
}

fn main() {}
