use lagrange::prelude::*;

lagrangian! {
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * y.powi(2),
    }
}

fn main() {
    let s = Spring::default();
    let q = nalgebra::Vector1::new(0.5);
    let qd = nalgebra::Vector1::zeros();
    let _m = s.mass_matrix(&q);
    let _qdd = s.forward_dynamics(&q, &qd, &nalgebra::Vector1::zeros());
    let _k: f64 = s.k;
    let _copy = s;
    let _same = s.clone() == s;
    println!("{s:?}");
}
