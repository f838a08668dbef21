use lagrange::lagrangian;

// Outputs whose methods would shadow the system's own functions (an inherent method wins over a trait's, so
// `s.mass_matrix(&q)` would return the rotation), and outputs named like the declaration's own symbols.
lagrangian! {
    pub struct Arm {
        coordinates: [a, b],
        inputs: [u],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let tip = [l * cos(a), l * sin(a), b];
        kinetic: m / 2.0 * dot(tip).norm_squared(),
        potential: m * g * tip.y,
        forces: [u, 0.0],
        outputs: [
            mass_matrix = rot_x(a),
            total_energy = tip.x,
            clone = tip,
            constraint = tip,
            t = tip.z,
            a = tip.x,
            l = tip.y,
            u = tip.z,
            hand = tip,
            hand_jacobian = tip,
            ok = tip,
        ],
    }
}

fn main() {}
