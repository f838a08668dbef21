//! The robots that several modules of this binary check, each declared (and so expanded and compiled) once.
//!
//! A `robot!` expansion is redone at every build of the binary, so a robot declared in two modules cost its
//! expansion twice. Where a module needs the robot without its derivatives it takes the plain one; every other
//! use takes the one with `derivatives: true`, which only adds functions (`the_opt_in_adds_functions_only`).

use lagrange::prelude::*;

robot! {
    /// The Franka Emika Panda, seven joints, as a first program declares it: without the derivatives.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

robot! {
    /// The Franka Emika Panda, seven joints, with the derivatives of its dynamics.
    pub struct PandaWithDerivatives { urdf: "robots/panda/panda.urdf", derivatives: true }
}

robot! {
    /// The Universal Robots UR5, six joints, with the derivatives of its dynamics.
    pub struct Ur5 { urdf: "robots/ur5/ur5.urdf", derivatives: true }
}

robot! {
    /// The Kinova Jaco 2, six joints, three of them continuous, with the derivatives of its dynamics.
    pub struct Kinova { urdf: "robots/kinova/kinova.urdf", derivatives: true }
}

robot! {
    /// The test arm of `tests/robots/test_arm.urdf`: a revolute, a continuous and a prismatic joint, then a fixed
    /// tool, with the derivatives of its dynamics.
    pub struct TestArm { urdf: "tests/robots/test_arm.urdf", derivatives: true }
}
