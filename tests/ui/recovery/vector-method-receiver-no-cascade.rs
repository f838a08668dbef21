use lagrange::lagrangian;

// An error inside the receiver or the argument of a vector method is its one error: the method is not also said
// to be unsupported (with itself as the suggestion), `a.dot(b)` is not said to misuse `dot`, and the unknown
// symbol is not reported twice. Five independent mistakes, five errors.
lagrangian! {
    pub struct Methods {
        coordinates: [x, y],
        let v = [x, y, 0.0];
        kinetic: (v + a).norm_squared() + (v + b).norm() + (v * [1.0, 2.0]).transpose().x
            + (v + c).cross(v).x + (v + d).dot(v) + dot(y).powi(2),
        potential: 0.0,
    }
}

fn main() {}
