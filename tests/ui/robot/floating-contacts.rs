use lagrange::prelude::*;
#[allow(unused_imports)]
use lagrange::Lagrangian as _;

robot! {
    /// A contact that names no link of the file: the error is at the name and lists the links.
    pub struct Solo {
        urdf: "../../../../robots/solo12/solo12.urdf",
        base: floating,
        contacts: [FL_FOOT, FL_TOE],
    }
}

robot! {
    /// Contacts on a robot bolted to the world.
    pub struct Arm {
        urdf: "../../../../robots/ur5/ur5.urdf",
        contacts: [wrist_3_link],
    }
}

robot! {
    /// A base that is neither `floating` nor `fixed`.
    pub struct Drone {
        urdf: "../../../../robots/solo12/solo12.urdf",
        base: flying,
    }
}

/// Uses of the failed robots add no error of their own.
fn main() {
    use lagrange::multibody::{ConfigurationSpace, ContactSet, Multibody, PointContacts};
    use lagrange::nalgebra::SVector;
    let solo = Solo::new();
    let q: SVector<f64, 19> = solo.neutral();
    let v = SVector::<f64, 18>::zeros();
    let _ = solo.mass_matrix(&q) * v;
    let _ = solo.contact_dynamics(&q, &v, &v, ContactSet::all(2)).map(|c| c.forces);
    let c: SVector<f64, 3> = solo.center_of_mass(&q);
    let _ = c.norm() + Solo::FRAMES.len() as f64;
    let _ = (Drone::FRAMES, Arm::FRAMES);
}
