use lagrange::lagrangian;

lagrangian! {
    pub struct Free {
        coordinates: [x],
        kinetic: dot(x).powi(2) / 2.0,
        potential: 0.0,
    }
}

fn main() {
    let _ = Free::<f64>::default();
}
