use lagrange::lagrangian;
use lagrange::nalgebra::{Matrix3, Matrix3x2, Vector2, Vector3};

// Bodies with rotations, gravity and outputs of each kind, used with their types; shadowing names does not matter.
#[allow(dead_code)]
struct SMatrix;

lagrangian! {
    /// A rod on a turntable.
    pub struct Turntable {
        coordinates: [phi, theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, i = 0.1],
        let r = rot_z(phi) * rot_y(theta);
        let centre = r * [0.0, 0.0, l / 2.0];
        bodies: [Body { mass: m, position: centre, rotation: r, inertia: inertia(i, 0.0, 0.0, i, 0.0, i / 10.0) }],
        gravity: [0.0, 0.0, -g],
        outputs: [tip = 2.0 * centre, height = centre.z, attitude = r, spin = body_angular_velocity(r)],
    }
}

fn main() {
    let t = Turntable::new();
    let (q, qd) = (Vector2::new(0.1, 0.2), Vector2::new(0.3, 0.4));
    let tip: Vector3<f64> = t.tip(&q);
    let j: Matrix3x2<f64> = t.tip_jacobian(&q);
    let bias: Vector3<f64> = t.tip_bias(&q, &qd);
    let h: f64 = t.height(&q);
    let r: Matrix3<f64> = t.attitude(&q);
    let jw: Matrix3x2<f64> = t.attitude_jacobian(&q);
    let w: Vector3<f64> = t.spin(&q, &qd);
    let _ = (tip, j, bias, h, r, jw, w, t.height_jacobian(&q), t.spin_jacobian(&q), t.spin_bias(&q, &qd));
}
