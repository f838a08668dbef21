//! The two systems the lane and MuJoCo checks share, declared once for the binary: the Panda from its URDF and the
//! double pendulum of MuJoCo's MJCF.

use lagrange::prelude::*;

robot! {
    /// The Franka Emika Panda, seven joints, fingers fixed.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

lagrangian! {
    /// The double pendulum of MuJoCo's MJCF: unit point masses at unit lengths, `th2` relative to link 1.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}
