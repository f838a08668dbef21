use lagrange::lagrangian;

lagrangian! {
    pub Spring {
        coordinates: [x],
    }
}

fn main() {}
