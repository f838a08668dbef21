use lagrange::lagrangian;

// A rotation that fails to lower is the one error: the body is not also said to have an inertia but no rotation.
lagrangian! {
    pub struct Spinner {
        coordinates: [a],
        bodies: [Body { mass: 1.0, position: [0.0, 0.0, 0.0], rotation: rot_z(b), inertia: diag(1.0, 1.0, 2.0) }],
    }
}

fn main() {}
