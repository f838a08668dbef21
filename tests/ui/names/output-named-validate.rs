use lagrange::lagrangian;

// `validate` is the method that judges the bodies' parameters at run time, so no output takes its name.
lagrangian! {
    pub struct Spun {
        coordinates: [a],
        parameters: [m = 1.0],
        bodies: [Body { mass: m, position: [a, 0.0, 0.0] }],
        outputs: [validate = a],
    }
}

fn main() {
    let _ = Spun::new().validate();
}
