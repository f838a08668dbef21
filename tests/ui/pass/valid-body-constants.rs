//! Valid bodies compile: a thin disc on the triangle inequality's edge (1/4 + 1/4 = 1/2), a rotated full tensor, a
//! quaternion rotation (orthogonal on its constraint only) and parameters without defaults, judged at run time.
use lagrange::lagrangian;

lagrangian! {
    /// Bodies at the edge of validity.
    pub struct Valid {
        coordinates: [a, w, x, y, z],
        parameters: [m, i],
        bodies: [
            Body { mass: 1.0, position: [a, 0.0, 0.0], rotation: rot_z(a), inertia: diag(0.25, 0.25, 0.5) },
            Body { mass: 1.0, position: [0.0, a, 0.0], rotation: rot_x(a), inertia: inertia(2.0, -0.5, 0.1, 2.0, 0.2, 3.0) },
            Body { mass: m, position: [x, y, z], rotation: quaternion_rotation(w, x, y, z), inertia: diag(i, i, i) },
        ],
        constraints: [w.powi(2) + x.powi(2) + y.powi(2) + z.powi(2) - 1.0],
    }
}

fn main() {
    let _ = Valid { m: 1.0, i: 0.1 };
}
