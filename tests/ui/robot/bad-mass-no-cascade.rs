use lagrange::prelude::*;

robot! {
    /// A link whose mass is not a number: that is the one error, not also "an inertia but no `mass`".
    pub struct Arm {
        links: [
            Link { name: base },
            Link { name: upper, mass: (2.0), center: [0.0, 0.0, 0.1], inertia: diag(0.1, 0.1, 0.1) },
        ],
        joints: [Joint { name: shoulder, kind: revolute, parent: base, child: upper, axis: [0.0, 0.0, 1.0] }],
    }
}

fn main() {}
