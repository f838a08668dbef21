use lagrange::lagrangian;

// The README's top with the inertia `I` not bound: the unknown symbol is the one error, not also a misused `dot`.
lagrangian! {
    pub struct Top {
        coordinates: [phi, theta, psi],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let w = body_angular_velocity(rot_z(phi) * rot_x(theta) * rot_z(psi));
        kinetic: 0.5 * w.dot(I * w),
        potential: m * g * l * cos(theta),
    }
}

fn main() {}
