use lagrange::prelude::*;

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

fn main() {}
