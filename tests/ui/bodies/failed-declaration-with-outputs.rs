use lagrange::lagrangian;
use lagrange::nalgebra::Vector1;

// The declaration's one error is reported, and the uses of its outputs below add none.
lagrangian! {
    pub struct Arm {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0],
        let tip = [l * cos(theta), l * sin(theta), 0.0];
        kinetic: m / 2.0 * dot(tip).norm_squared(),
        potential: m * g * tip.y,
        outputs: [hand = tip],
    }
}

fn main() {
    let arm = Arm::new();
    let q = Vector1::new(0.3);
    let p: lagrange::nalgebra::Vector3<f64> = arm.hand(&q);
    let j: lagrange::nalgebra::Matrix3x1<f64> = arm.hand_jacobian(&q);
    println!("{p} {j}");
}
