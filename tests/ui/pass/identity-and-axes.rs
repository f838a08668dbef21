//! `identity()` and the unit axes `x_axis()`, `y_axis()`, `z_axis()` in a declaration: a ball whose height is
//! read with `z_axis()` and whose rotation about z leaves the z axis in place.
use lagrange::lagrangian;
use lagrange::nalgebra::Vector3;

lagrangian! {
    /// A point mass in gravity.
    pub struct Ball {
        coordinates: [x, y, z],
        parameters: [m = 2.0, g = 9.81],
        let p = identity() * (x * x_axis() + y * y_axis() + z * z_axis());
        kinetic: m / 2.0 * dot(p).norm_squared(),
        potential: m * g * z_axis().dot(rot_z(x) * p),
    }
}

fn main() {
    use lagrange::Lagrangian;
    let ball = Ball::new();
    let q = Vector3::new(0.3, -0.2, 1.5);
    assert!((ball.potential_energy(&q) - 2.0 * 9.81 * 1.5).abs() < 1e-12);
    assert!((ball.mass_matrix(&q) - lagrange::nalgebra::Matrix3::identity() * 2.0).norm() < 1e-12);
}
