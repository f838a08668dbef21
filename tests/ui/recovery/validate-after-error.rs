use lagrange::lagrangian;

// A declaration with bodies that depend on parameters fails at one unknown symbol; its stub still has
// `validate()`, so the call below adds no error.
lagrangian! {
    pub struct Spun {
        coordinates: [a],
        parameters: [m = 1.0, i = 0.1],
        bodies: [Body { mass: m, position: [a, 0.0, 0.0], rotation: rot_z(a), inertia: diag(i, i, i) }],
        potential: k * a,
    }
}

fn main() {
    let _ = Spun::new().validate();
}
