use lagrange::lagrangian;

// A constant that folds below the normal range of f64 (1e-320 is subnormal) is an error at the product, not an
// unbounded recursion of the compiler.
lagrangian! {
    pub struct Spinner {
        coordinates: [a, b],
        parameters: [ixx = 1.0, iyy = 2.0, izz = 3.0],
        bodies: [Body {
            mass: 1.0,
            position: [0.0, 0.0, 0.0],
            rotation: rot_z(a) * rot_x(b),
            inertia: diag(ixx, iyy, izz) * 1e-320,
        }],
    }
}

fn main() {}
