//! The spatial three-joint arm and the quadrotor in z-y-x angles, declared with `bodies:`, and their hand-written
//! references: a recursive Newton-Euler of the arm with 3D vectors (outward velocities and accelerations, inward
//! forces and torques with ω × I ω) plus a Cholesky solve, and the quadrotor's Newton-Euler equations mapped to
//! Euler-angle accelerations by hand. `benches/rigid_bodies.rs` times them; `tests/bodies/spatial_arm.rs` and
//! `tests/bodies/quadrotor.rs` check the generated code against them.

#![allow(dead_code, unreachable_pub, missing_docs)]

use lagrange::nalgebra::{Matrix3, Rotation3, SVector, Unit, Vector3};
use lagrange::prelude::*;

lagrangian! {
    /// A spatial arm: base yaw `q1` about the vertical, shoulder pitch `q2` and elbow pitch `q3` about the yawed y
    /// axis. Link 1 is a column of height `d1`; links 2 and 3 reach `a2` and `a3` along their x axes. Every link's
    /// centre of mass is offset from its axis and its inertia tensor about the centre of mass has products of
    /// inertia.
    pub struct SpatialArm {
        coordinates: [q1, q2, q3],
        parameters: [
            d1 = 0.4, a2 = 0.5, a3 = 0.4, g = 9.81,
            m1 = 3.0, c1x = 0.02, c1y = -0.01, c1z = 0.2,
            i1xx = 0.06, i1xy = 0.002, i1xz = -0.003, i1yy = 0.055, i1yz = 0.001, i1zz = 0.02,
            m2 = 2.0, c2x = 0.25, c2y = 0.015, c2z = -0.01,
            i2xx = 0.008, i2xy = 0.001, i2xz = 0.0015, i2yy = 0.045, i2yz = -0.0008, i2zz = 0.042,
            m3 = 1.2, c3x = 0.18, c3y = -0.01, c3z = 0.02,
            i3xx = 0.004, i3xy = -0.0006, i3xz = 0.0009, i3yy = 0.02, i3yz = 0.0004, i3zz = 0.018,
        ],
        let r1 = rot_z(q1);
        let r2 = r1 * rot_y(q2);
        let r3 = r2 * rot_y(q3);
        let shoulder = [0.0, 0.0, d1];
        let elbow = shoulder + r2 * [a2, 0.0, 0.0];
        bodies: [
            Body {
                mass: m1,
                position: r1 * [c1x, c1y, c1z],
                rotation: r1,
                inertia: inertia(i1xx, i1xy, i1xz, i1yy, i1yz, i1zz),
            },
            Body {
                mass: m2,
                position: shoulder + r2 * [c2x, c2y, c2z],
                rotation: r2,
                inertia: inertia(i2xx, i2xy, i2xz, i2yy, i2yz, i2zz),
            },
            Body {
                mass: m3,
                position: elbow + r3 * [c3x, c3y, c3z],
                rotation: r3,
                inertia: inertia(i3xx, i3xy, i3xz, i3yy, i3yz, i3zz),
            },
        ],
        gravity: [0.0, 0.0, -g],
        outputs: [tip = elbow + r3 * [a3, 0.0, 0.0]],
    }
}

lagrangian! {
    /// A quadrotor of mass `m` and principal moments (`ixx`, `iyy`, `izz`), its attitude in z-y-x angles (yaw,
    /// pitch, roll). The inputs are the total rotor thrust along the body z axis and the three body torques; their
    /// power is F·ṗ + τ·ω with ω the body-frame angular velocity.
    pub struct QuadrotorEuler {
        coordinates: [x, y, z, yaw, pitch, roll],
        inputs: [thrust, tx, ty, tz],
        parameters: [m = 1.2, ixx = 0.012, iyy = 0.014, izz = 0.022, g = 9.81],
        let r = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        let p = [x, y, z];
        let w = body_angular_velocity(r);
        bodies: [Body { mass: m, position: p, rotation: r, inertia: diag(ixx, iyy, izz) }],
        gravity: [0.0, 0.0, -g],
        power: thrust * (r * [0.0, 0.0, 1.0]).dot(dot(p)) + tx * w.x + ty * w.y + tz * w.z,
        outputs: [omega = w, attitude = r],
    }
}

/// A rotation about a unit axis, from nalgebra.
fn rot(axis: Unit<Vector3<f64>>, angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&axis, angle).matrix()
}

/// The inertia tensor from its six entries in URDF order.
fn tensor([xx, xy, xz, yy, yz, zz]: [f64; 6]) -> Matrix3<f64> {
    Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
}

/// The arm's geometry and inertias, read once from the generated struct's parameters.
#[derive(Clone, Copy, Debug)]
pub struct ArmModel {
    pub d1: f64,
    pub a2: f64,
    pub a3: f64,
    pub g: f64,
    pub mass: [f64; 3],
    /// Centres of mass in the link frames.
    pub com: [Vector3<f64>; 3],
    /// Inertia tensors about the centres of mass, in the link frames.
    pub inertia: [Matrix3<f64>; 3],
}

impl ArmModel {
    pub fn of(p: &SpatialArm) -> ArmModel {
        ArmModel {
            d1: p.d1,
            a2: p.a2,
            a3: p.a3,
            g: p.g,
            mass: [p.m1, p.m2, p.m3],
            com: [
                Vector3::new(p.c1x, p.c1y, p.c1z),
                Vector3::new(p.c2x, p.c2y, p.c2z),
                Vector3::new(p.c3x, p.c3y, p.c3z),
            ],
            inertia: [
                tensor([p.i1xx, p.i1xy, p.i1xz, p.i1yy, p.i1yz, p.i1zz]),
                tensor([p.i2xx, p.i2xy, p.i2xz, p.i2yy, p.i2yz, p.i2zz]),
                tensor([p.i3xx, p.i3xy, p.i3xz, p.i3yy, p.i3yz, p.i3zz]),
            ],
        }
    }

    /// The pose of every link at q, computed once and shared by the Newton-Euler passes.
    pub fn pose(&self, q: &Vector3<f64>) -> Pose {
        let (s1, c1) = q[0].sin_cos();
        let yaw = Matrix3::new(c1, -s1, 0.0, s1, c1, 0.0, 0.0, 0.0, 1.0);
        let pitch = |a: f64| {
            let (s, c) = a.sin_cos();
            Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
        };
        let r1 = yaw;
        let r2 = r1 * pitch(q[1]);
        let r3 = r2 * pitch(q[2]);
        let rotation = [r1, r2, r3];
        let shoulder = Vector3::new(0.0, 0.0, self.d1);
        let elbow = shoulder + r2.column(0) * self.a2;
        let inertia = [0, 1, 2].map(|i| rotation[i] * self.inertia[i] * rotation[i].transpose());
        let arm = [0, 1, 2].map(|i| rotation[i] * self.com[i]);
        Pose {
            rotation,
            origin: [Vector3::zeros(), shoulder, elbow],
            axis: [Vector3::z(), r1.column(1).into_owned(), r2.column(1).into_owned()],
            inertia,
            arm,
        }
    }

    /// The end effector's position, with nalgebra's rotations.
    pub fn tip(&self, q: &Vector3<f64>) -> Vector3<f64> {
        let r2 = rot(Vector3::z_axis(), q[0]) * rot(Vector3::y_axis(), q[1]);
        let r3 = r2 * rot(Vector3::y_axis(), q[2]);
        Vector3::new(0.0, 0.0, self.d1) + r2 * Vector3::new(self.a2, 0.0, 0.0) + r3 * Vector3::new(self.a3, 0.0, 0.0)
    }

    /// The joint torques τ for (q, q̇, q̈) by the recursive Newton-Euler algorithm.
    pub fn inverse_dynamics(
        &self,
        q: &Vector3<f64>,
        qd: &Vector3<f64>,
        qdd: &Vector3<f64>,
        gravity: f64,
    ) -> Vector3<f64> {
        self.newton_euler(&self.pose(q), qd, qdd, gravity)
    }

    /// The recursive Newton-Euler algorithm in the space frame at a pose, with the gravity scaled by `gravity` (1 for
    /// the arm, 0 for the columns of M).
    pub fn newton_euler(&self, pose: &Pose, qd: &Vector3<f64>, qdd: &Vector3<f64>, gravity: f64) -> Vector3<f64> {
        let (o, k) = (&pose.origin, &pose.axis);
        // Outward: angular velocity ω and acceleration α of each link, the acceleration of its joint origin and of
        // its centre of mass. The base accelerates upward at g, which puts gravity on every link.
        let (mut w, mut alpha) = (Vector3::zeros(), Vector3::zeros());
        let mut a_origin = Vector3::new(0.0, 0.0, gravity * self.g);
        let mut previous_origin = Vector3::zeros();
        let mut a_com = [Vector3::zeros(); 3];
        let mut omegas = [Vector3::zeros(); 3];
        let mut alphas = [Vector3::zeros(); 3];
        for i in 0..3 {
            let lever = o[i] - previous_origin;
            a_origin += alpha.cross(&lever) + w.cross(&w.cross(&lever));
            let spin = k[i] * qd[i];
            alpha += k[i] * qdd[i] + w.cross(&spin);
            w += spin;
            let arm = pose.arm[i];
            a_com[i] = a_origin + alpha.cross(&arm) + w.cross(&w.cross(&arm));
            (omegas[i], alphas[i]) = (w, alpha);
            previous_origin = o[i];
        }
        // Inward: the force f and the moment n about its joint origin that link i − 1 exerts on link i.
        let (mut f, mut n) = (Vector3::zeros(), Vector3::zeros());
        let mut tau = Vector3::zeros();
        for i in (0..3).rev() {
            let inertia = &pose.inertia[i];
            let next_lever = if i < 2 { o[i + 1] - o[i] } else { Vector3::zeros() };
            let force = a_com[i] * self.mass[i];
            n = inertia * alphas[i]
                + omegas[i].cross(&(inertia * omegas[i]))
                + pose.arm[i].cross(&force)
                + n
                + next_lever.cross(&f);
            f += force;
            tau[i] = k[i].dot(&n);
        }
        tau
    }

    /// The forward dynamics by Newton-Euler and Cholesky at one pose: the bias from one pass at q̈ = 0, M column by
    /// column from three passes at q̇ = 0 without gravity, then M q̈ = τ − bias.
    pub fn forward_dynamics(&self, q: &Vector3<f64>, qd: &Vector3<f64>, tau: &Vector3<f64>) -> Option<Vector3<f64>> {
        let pose = self.pose(q);
        let bias = self.newton_euler(&pose, qd, &Vector3::zeros(), 1.0);
        let mut mass = Matrix3::zeros();
        for j in 0..3 {
            mass.set_column(j, &self.newton_euler(&pose, &Vector3::zeros(), &Vector3::ith(j, 1.0), 0.0));
        }
        mass.cholesky().map(|c| c.solve(&(tau - bias)))
    }

    /// The mass matrix, one Newton-Euler pass per column.
    pub fn mass_matrix(&self, q: &Vector3<f64>) -> Matrix3<f64> {
        let pose = self.pose(q);
        Matrix3::from_fn(|i, j| self.newton_euler(&pose, &Vector3::zeros(), &Vector3::ith(j, 1.0), 0.0)[i])
    }
}

/// The arm's links at one configuration, in the space frame.
#[derive(Clone, Copy, Debug)]
pub struct Pose {
    /// The link rotations.
    pub rotation: [Matrix3<f64>; 3],
    /// The joint origins.
    pub origin: [Vector3<f64>; 3],
    /// The joint axes.
    pub axis: [Vector3<f64>; 3],
    /// The inertia tensors about the centres of mass, R I Rᵀ.
    pub inertia: [Matrix3<f64>; 3],
    /// From each joint origin to its link's centre of mass.
    pub arm: [Vector3<f64>; 3],
}

/// The quadrotor's Newton-Euler equations by hand, in the coordinates (x, y, z, ψ, θ, φ) of the generated system:
/// m p̈ = T R e_z − m g e_z and I ω̇ + ω × I ω = τ, with ω = W(η) η̇ and η̈ = W⁻¹ (ω̇ − Ẇ η̇).
#[derive(Clone, Copy, Debug)]
pub struct QuadrotorModel {
    pub m: f64,
    pub inertia: Vector3<f64>,
    pub g: f64,
}

impl QuadrotorModel {
    pub fn of(p: &QuadrotorEuler) -> QuadrotorModel {
        QuadrotorModel { m: p.m, inertia: Vector3::new(p.ixx, p.iyy, p.izz), g: p.g }
    }

    /// ẋ for the state x = (q, q̇) and the input u = (T, τx, τy, τz).
    pub fn rhs(&self, x: &SVector<f64, 12>, u: &SVector<f64, 4>) -> SVector<f64, 12> {
        let (psi_d, theta_d, phi_d) = (x[9], x[10], x[11]);
        let ((spsi, cpsi), (sth, cth), (sphi, cphi)) = (x[3].sin_cos(), x[4].sin_cos(), x[5].sin_cos());
        // ω = W η̇ and Ẇ η̇.
        let w = Vector3::new(
            phi_d - psi_d * sth,
            theta_d * cphi + psi_d * sphi * cth,
            -theta_d * sphi + psi_d * cphi * cth,
        );
        let wdot_etadot = Vector3::new(
            -cth * theta_d * psi_d,
            (cphi * cth * phi_d - sphi * sth * theta_d) * psi_d - sphi * phi_d * theta_d,
            (-sphi * cth * phi_d - cphi * sth * theta_d) * psi_d - cphi * phi_d * theta_d,
        );
        let i = self.inertia;
        let torque = Vector3::new(u[1], u[2], u[3]);
        let w_dot = (torque - w.cross(&i.component_mul(&w))).component_div(&i) - wdot_etadot;
        // η̈ = W⁻¹ (ω̇ − Ẇ η̇), W⁻¹ written out.
        let psi_dd = (sphi * w_dot[1] + cphi * w_dot[2]) / cth;
        let theta_dd = cphi * w_dot[1] - sphi * w_dot[2];
        let phi_dd = w_dot[0] + sth * psi_dd;
        let a = u[0] / self.m;
        let mut xdot = SVector::<f64, 12>::zeros();
        xdot.fixed_rows_mut::<6>(0).copy_from(&x.fixed_rows::<6>(6));
        xdot[6] = a * (cpsi * sth * cphi + spsi * sphi);
        xdot[7] = a * (spsi * sth * cphi - cpsi * sphi);
        xdot[8] = a * cth * cphi - self.g;
        xdot[9] = psi_dd;
        xdot[10] = theta_dd;
        xdot[11] = phi_dd;
        xdot
    }
}
