//! Configuration spaces whose configurations and velocities differ in size: a free-flyer base (a position and a unit
//! quaternion, moved by a twist), ball joints (a unit quaternion, moved by an angular velocity) and scalar joints,
//! with the exponential map q ⊕ v, its inverse q₁ ⊖ q₀, the time derivative of q and the normalisation of q.
//!
//! Conventions, Pinocchio's: a free flyer's configuration is (x, y, z, qx, qy, qz, qw), its position in the world
//! and its orientation as a unit quaternion with the scalar last; its velocity is (vx, vy, vz, ωx, ωy, ωz), the
//! linear velocity of its origin and its angular velocity, both in its own frame. A ball joint is the quaternion
//! alone with the angular velocity in the child's frame. q ⊕ v is the configuration reached by moving at the
//! constant velocity v for unit time: M₀ exp(v) on SE(3) for a free flyer, R₀ exp(ω) on SO(3) for a ball joint, q + v
//! for a scalar joint; q₁ ⊖ q₀ is the velocity v with q₀ ⊕ v = q₁, the shortest one.
//!
//! Invariants: every function takes any nonzero quaternion and treats it as the rotation of q/|q| (the generated
//! dynamics do the same), so a configuration that drifted off the unit sphere is never silently a different
//! rotation; [`ConfigurationSpace::check_configuration`] rejects one that drifted beyond a tolerance, and
//! [`ConfigurationSpace::integrate`] returns unit quaternions to rounding.

use nalgebra::{SVector, Vector3};

pub use crate::error::ConfigurationError;
use crate::scalar::{Real, constant, to_f64};

/// The space of one joint's configuration, as a slice of q and of v.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointSpace {
    /// One coordinate and one velocity: a revolute or prismatic joint.
    Scalar,
    /// A free-flying body: q = (x, y, z, qx, qy, qz, qw), v = (vx, vy, vz, ωx, ωy, ωz) in the body's frame.
    FreeFlyer,
    /// A ball joint: q = (qx, qy, qz, qw), v = (ωx, ωy, ωz) in the child's frame.
    Spherical,
}

impl JointSpace {
    /// The number of configuration coordinates: 1, 7 or 4.
    #[must_use]
    pub const fn nq(self) -> usize {
        match self {
            JointSpace::Scalar => 1,
            JointSpace::FreeFlyer => 7,
            JointSpace::Spherical => 4,
        }
    }

    /// The number of velocity coordinates: 1, 6 or 3.
    #[must_use]
    pub const fn nv(self) -> usize {
        match self {
            JointSpace::Scalar => 1,
            JointSpace::FreeFlyer => 6,
            JointSpace::Spherical => 3,
        }
    }

    /// The offset of the quaternion in the joint's slice of q, if it has one.
    const fn quaternion(self) -> Option<usize> {
        match self {
            JointSpace::Scalar => None,
            JointSpace::FreeFlyer => Some(3),
            JointSpace::Spherical => Some(0),
        }
    }
}

/// A configuration space of `NQ` coordinates whose velocities have `NV` components, a product of joint spaces.
///
/// Generated systems implement it by listing their [`JointSpace`]s in [`JOINT_SPACES`](Self::JOINT_SPACES); every
/// method is provided from that list. The sum of the joints' `nq` is `NQ` and of their `nv` is `NV` (generated code
/// states both; a hand-written list that breaks it makes every method panic-free but meaningless, so
/// [`check_layout`](Self::check_layout) says whether it holds).
pub trait ConfigurationSpace<const NQ: usize, const NV: usize> {
    /// The joints' spaces, in the order of q and v.
    const JOINT_SPACES: &'static [JointSpace];

    /// Whether the joint spaces add up to `NQ` coordinates and `NV` velocities.
    fn check_layout(&self) -> bool {
        let (nq, nv) = Self::JOINT_SPACES.iter().fold((0, 0), |(a, b), j| (a + j.nq(), b + j.nv()));
        nq == NQ && nv == NV
    }

    /// q ⊕ v: the configuration reached from `q` moving at the constant velocity `v` for unit time; its
    /// quaternions are unit to rounding. Scale `v` by a step h for q ⊕ h v.
    fn integrate<T: Real>(&self, q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NQ> {
        let mut out = *q;
        for_each_joint(Self::JOINT_SPACES, |space, iq, iv| match space {
            JointSpace::Scalar if iq < NQ && iv < NV => out[iq] = q[iq] + v[iv],
            JointSpace::FreeFlyer if iq + 7 <= NQ && iv + 6 <= NV => {
                let quat = unit(read4(q, iq + 3));
                let (u, w) = (read3(v, iv), read3(v, iv + 3));
                let step = exp_quaternion(&w);
                let next = unit(multiply(&quat, &step));
                let moved = rotate(&quat, &left_jacobian_times(&w, &u));
                for k in 0..3 {
                    out[iq + k] = q[iq + k] + moved[k];
                }
                write4(&mut out, iq + 3, &next);
            }
            JointSpace::Spherical if iq + 4 <= NQ && iv + 3 <= NV => {
                let quat = unit(read4(q, iq));
                let next = unit(multiply(&quat, &exp_quaternion(&read3(v, iv))));
                write4(&mut out, iq, &next);
            }
            _ => {}
        });
        out
    }

    /// q₁ ⊖ q₀: the shortest velocity v with q₀ ⊕ v = q₁ (rotations by at most half a turn).
    fn difference<T: Real>(&self, q0: &SVector<T, NQ>, q1: &SVector<T, NQ>) -> SVector<T, NV> {
        let mut out = SVector::<T, NV>::zeros();
        for_each_joint(Self::JOINT_SPACES, |space, iq, iv| match space {
            JointSpace::Scalar if iq < NQ && iv < NV => out[iv] = q1[iq] - q0[iq],
            JointSpace::FreeFlyer if iq + 7 <= NQ && iv + 6 <= NV => {
                let (a, b) = (unit(read4(q0, iq + 3)), unit(read4(q1, iq + 3)));
                let w = log_quaternion(&multiply(&conjugate(&a), &b));
                let dp = Vector3::new(q1[iq] - q0[iq], q1[iq + 1] - q0[iq + 1], q1[iq + 2] - q0[iq + 2]);
                let u = left_jacobian_inverse_times(&w, &rotate(&conjugate(&a), &dp));
                for k in 0..3 {
                    out[iv + k] = u[k];
                    out[iv + 3 + k] = w[k];
                }
            }
            JointSpace::Spherical if iq + 4 <= NQ && iv + 3 <= NV => {
                let (a, b) = (unit(read4(q0, iq)), unit(read4(q1, iq)));
                let w = log_quaternion(&multiply(&conjugate(&a), &b));
                for k in 0..3 {
                    out[iv + k] = w[k];
                }
            }
            _ => {}
        });
        out
    }

    /// q̇: the time derivative of the configuration moving at velocity `v`, ṗ = R v_lin and q̇uat = ½ quat ⊗ (ω, 0)
    /// for a free flyer, q̇ = v for a scalar joint. The first-order form of a system with quaternions integrates it.
    fn configuration_rate<T: Real>(&self, q: &SVector<T, NQ>, v: &SVector<T, NV>) -> SVector<T, NQ> {
        let mut out = SVector::<T, NQ>::zeros();
        let half = constant::<T>(0.5);
        for_each_joint(Self::JOINT_SPACES, |space, iq, iv| match space {
            JointSpace::Scalar if iq < NQ && iv < NV => out[iq] = v[iv],
            JointSpace::FreeFlyer if iq + 7 <= NQ && iv + 6 <= NV => {
                let quat = read4(q, iq + 3);
                let linear = rotate(&unit(quat), &read3(v, iv));
                let w = read3(v, iv + 3);
                let rate = multiply(&quat, &[w[0], w[1], w[2], T::zero()]).map(|x| x * half);
                for k in 0..3 {
                    out[iq + k] = linear[k];
                }
                write4(&mut out, iq + 3, &rate);
            }
            JointSpace::Spherical if iq + 4 <= NQ && iv + 3 <= NV => {
                let w = read3(v, iv);
                let rate = multiply(&read4(q, iq), &[w[0], w[1], w[2], T::zero()]).map(|x| x * half);
                write4(&mut out, iq, &rate);
            }
            _ => {}
        });
        out
    }

    /// `q` with every quaternion divided by its norm; a zero quaternion becomes the identity rotation.
    fn normalize<T: Real>(&self, q: &SVector<T, NQ>) -> SVector<T, NQ> {
        let mut out = *q;
        for_each_joint(Self::JOINT_SPACES, |space, iq, _| {
            if let Some(offset) = space.quaternion()
                && iq + offset + 4 <= NQ
            {
                write4(&mut out, iq + offset, &unit(read4(q, iq + offset)));
            }
        });
        out
    }

    /// The neutral configuration: every scalar coordinate zero, every quaternion the identity (0, 0, 0, 1).
    fn neutral<T: Real>(&self) -> SVector<T, NQ> {
        let mut out = SVector::<T, NQ>::zeros();
        for_each_joint(Self::JOINT_SPACES, |space, iq, _| {
            if let Some(offset) = space.quaternion()
                && iq + offset + 3 < NQ
            {
                out[iq + offset + 3] = T::one();
            }
        });
        out
    }

    /// Checks that `q` is finite and that every quaternion's norm is within `tolerance` of 1.
    ///
    /// # Errors
    /// [`ConfigurationError::NonFinite`] or [`ConfigurationError::NotUnitQuaternion`] naming the component.
    fn check_configuration<T: Real>(&self, q: &SVector<T, NQ>, tolerance: f64) -> Result<(), ConfigurationError> {
        if let Some((index, x)) = q.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(ConfigurationError::NonFinite { index, value: to_f64(*x) });
        }
        let mut result = Ok(());
        for_each_joint(Self::JOINT_SPACES, |space, iq, _| {
            if let (Some(offset), Ok(())) = (space.quaternion(), &result) {
                let index = iq + offset;
                if index + 4 <= NQ {
                    let norm = to_f64(read4(q, index).iter().fold(T::zero(), |s, x| s + *x * *x).sqrt());
                    if (norm - 1.0).abs() > tolerance || norm.is_nan() {
                        result = Err(ConfigurationError::NotUnitQuaternion { index, norm, tolerance });
                    }
                }
            }
        });
        result
    }
}

/// The chart of `q0` that [`LieGroupRk4`](crate::integrate::LieGroupRk4) steps in: δ ↦ q₀ ⊞ δ, with
/// q₀ ⊞ δ = (p₀ + δ_p, quat₀ ⊗ exp(δ_θ)) for a free flyer (δ_p in world axes), quat₀ ⊗ exp(δ) for a ball joint and
/// q₀ + δ for a scalar joint. Its quaternions are unit to rounding.
pub(crate) fn chart<T: Real, const NQ: usize, const NV: usize>(
    spaces: &[JointSpace],
    q0: &SVector<T, NQ>,
    delta: &SVector<T, NV>,
) -> SVector<T, NQ> {
    let mut out = *q0;
    for_each_joint(spaces, |space, iq, iv| match space {
        JointSpace::Scalar if iq < NQ && iv < NV => out[iq] = q0[iq] + delta[iv],
        JointSpace::FreeFlyer if iq + 7 <= NQ && iv + 6 <= NV => {
            for k in 0..3 {
                out[iq + k] = q0[iq + k] + delta[iv + k];
            }
            let turn = multiply(&unit(read4(q0, iq + 3)), &exp_quaternion(&read3(delta, iv + 3)));
            write4(&mut out, iq + 3, &unit(turn));
        }
        JointSpace::Spherical if iq + 4 <= NQ && iv + 3 <= NV => {
            let turn = multiply(&unit(read4(q0, iq)), &exp_quaternion(&read3(delta, iv)));
            write4(&mut out, iq, &unit(turn));
        }
        _ => {}
    });
    out
}

/// δ̇ in the chart of [`chart`] at δ, where the configuration is `q` = q₀ ⊞ δ, moving at velocity `v`: R(q) v_lin
/// and J_r(δ_θ)⁻¹ ω for a free flyer, J_r(δ)⁻¹ ω for a ball joint, v for a scalar joint; J_r is SO(3)'s right
/// Jacobian, since R₀ exp(δ) moving at the body rate ω has d/dt δ = J_r(δ)⁻¹ ω.
pub(crate) fn chart_rate<T: Real, const NQ: usize, const NV: usize>(
    spaces: &[JointSpace],
    q: &SVector<T, NQ>,
    delta: &SVector<T, NV>,
    v: &SVector<T, NV>,
) -> SVector<T, NV> {
    let mut out = *v;
    for_each_joint(spaces, |space, iq, iv| match space {
        JointSpace::FreeFlyer if iq + 7 <= NQ && iv + 6 <= NV => {
            let linear = rotate(&unit(read4(q, iq + 3)), &read3(v, iv));
            // J_r(δ)⁻¹ ω = J_l(−δ)⁻¹ ω.
            let angular = left_jacobian_inverse_times(&-read3(delta, iv + 3), &read3(v, iv + 3));
            for k in 0..3 {
                out[iv + k] = linear[k];
                out[iv + 3 + k] = angular[k];
            }
        }
        JointSpace::Spherical if iq + 4 <= NQ && iv + 3 <= NV => {
            let angular = left_jacobian_inverse_times(&-read3(delta, iv), &read3(v, iv));
            for k in 0..3 {
                out[iv + k] = angular[k];
            }
        }
        _ => {}
    });
    out
}

/// Calls `f(space, first index in q, first index in v)` for every joint, in order.
fn for_each_joint(spaces: &[JointSpace], mut f: impl FnMut(JointSpace, usize, usize)) {
    let (mut iq, mut iv) = (0, 0);
    for &space in spaces {
        f(space, iq, iv);
        iq += space.nq();
        iv += space.nv();
    }
}

/// A quaternion (x, y, z, w), scalar last.
type Quaternion<T> = [T; 4];

fn read3<T: Real, const D: usize>(v: &SVector<T, D>, at: usize) -> Vector3<T> {
    Vector3::new(v[at], v[at + 1], v[at + 2])
}

fn read4<T: Real, const D: usize>(v: &SVector<T, D>, at: usize) -> Quaternion<T> {
    [v[at], v[at + 1], v[at + 2], v[at + 3]]
}

fn write4<T: Real, const D: usize>(v: &mut SVector<T, D>, at: usize, q: &Quaternion<T>) {
    for k in 0..4 {
        v[at + k] = q[k];
    }
}

/// q/|q|, the identity for a zero quaternion.
fn unit<T: Real>(q: Quaternion<T>) -> Quaternion<T> {
    let norm = q.iter().fold(T::zero(), |s, x| s + *x * *x).sqrt();
    if norm > T::zero() { q.map(|x| x / norm) } else { [T::zero(), T::zero(), T::zero(), T::one()] }
}

/// The Hamilton product a ⊗ b.
fn multiply<T: Real>(a: &Quaternion<T>, b: &Quaternion<T>) -> Quaternion<T> {
    let (av, bv) = (Vector3::new(a[0], a[1], a[2]), Vector3::new(b[0], b[1], b[2]));
    let v = bv * a[3] + av * b[3] + av.cross(&bv);
    [v[0], v[1], v[2], a[3] * b[3] - av.dot(&bv)]
}

fn conjugate<T: Real>(q: &Quaternion<T>) -> Quaternion<T> {
    [-q[0], -q[1], -q[2], q[3]]
}

/// R(q) x for a unit quaternion: x + 2w (v × x) + 2 v × (v × x).
fn rotate<T: Real>(q: &Quaternion<T>, x: &Vector3<T>) -> Vector3<T> {
    let v = Vector3::new(q[0], q[1], q[2]);
    let two = constant::<T>(2.0);
    let t = v.cross(x) * two;
    x + t * q[3] + v.cross(&t)
}

/// Below this angle (radians) the maps use their Taylor series: the closed forms divide by powers of θ and lose
/// every digit near zero, while three terms of each series are exact to rounding here (the next term is below
/// θ⁶/40320 < 1e-21).
const SMALL_ANGLE: f64 = 1e-3;

/// exp(ω) as a unit quaternion: (sin(θ/2) ω/θ, cos(θ/2)), θ = |ω|.
fn exp_quaternion<T: Real>(w: &Vector3<T>) -> Quaternion<T> {
    let theta = w.norm();
    let half = constant::<T>(0.5) * theta;
    // sin(θ/2)/θ, and its series ½ − θ²/48 + θ⁴/3840.
    let sinc = if to_f64(theta) < SMALL_ANGLE {
        let t2 = theta * theta;
        constant::<T>(0.5) - t2 / constant::<T>(48.0) + t2 * t2 / constant::<T>(3840.0)
    } else {
        half.sin() / theta
    };
    [w[0] * sinc, w[1] * sinc, w[2] * sinc, half.cos()]
}

/// log(q) of a unit quaternion: the rotation vector ω with exp(ω) = ±q and |ω| ≤ π.
fn log_quaternion<T: Real>(q: &Quaternion<T>) -> Vector3<T> {
    // q and −q are the same rotation: take the one with w ≥ 0, so that the angle is at most half a turn.
    let q = if q[3] < T::zero() { q.map(|x| -x) } else { *q };
    let v = Vector3::new(q[0], q[1], q[2]);
    let s = v.norm();
    // θ = 2 atan2(s, w); ω = θ v / s, and for small s, θ/s = 2/w (1 − s²/(3w²) + ...), written through atan2's
    // own series: 2 atan2(s, w)/s = 2/w (1 − r²/3 + r⁴/5), r = s/w.
    let factor = if to_f64(s) < SMALL_ANGLE {
        let r = s / q[3];
        let r2 = r * r;
        constant::<T>(2.0) / q[3] * (T::one() - r2 / constant::<T>(3.0) + r2 * r2 / constant::<T>(5.0))
    } else {
        constant::<T>(2.0) * s.atan2(q[3]) / s
    };
    v * factor
}

/// V(ω) u, the left Jacobian of SO(3) applied to u: u + (1 − cos θ)/θ² ω × u + (θ − sin θ)/θ³ ω × (ω × u), the
/// translation part of SE(3)'s exponential.
fn left_jacobian_times<T: Real>(w: &Vector3<T>, u: &Vector3<T>) -> Vector3<T> {
    let theta = w.norm();
    let t2 = theta * theta;
    let (a, b) = if to_f64(theta) < SMALL_ANGLE {
        (
            constant::<T>(0.5) - t2 / constant::<T>(24.0) + t2 * t2 / constant::<T>(720.0),
            constant::<T>(1.0 / 6.0) - t2 / constant::<T>(120.0) + t2 * t2 / constant::<T>(5040.0),
        )
    } else {
        ((T::one() - theta.cos()) / t2, (theta - theta.sin()) / (t2 * theta))
    };
    let wu = w.cross(u);
    u + wu * a + w.cross(&wu) * b
}

/// V(ω)⁻¹ y: y − ½ ω × y + (1/θ²)(1 − θ sin θ / (2(1 − cos θ))) ω × (ω × y).
fn left_jacobian_inverse_times<T: Real>(w: &Vector3<T>, y: &Vector3<T>) -> Vector3<T> {
    let theta = w.norm();
    let t2 = theta * theta;
    let c = if to_f64(theta) < SMALL_ANGLE {
        constant::<T>(1.0 / 12.0) + t2 / constant::<T>(720.0) + t2 * t2 / constant::<T>(30240.0)
    } else {
        (T::one() - theta * theta.sin() / (constant::<T>(2.0) * (T::one() - theta.cos()))) / t2
    };
    let wy = w.cross(y);
    y - wy * constant::<T>(0.5) + w.cross(&wy) * c
}

#[cfg(test)]
mod tests {
    use nalgebra::SVector;

    use super::{ConfigurationError, ConfigurationSpace, JointSpace};

    /// A free flyer, a ball joint and a scalar joint: q has 12 coordinates, v 10.
    struct Chain;

    impl ConfigurationSpace<12, 10> for Chain {
        const JOINT_SPACES: &'static [JointSpace] = &[JointSpace::FreeFlyer, JointSpace::Spherical, JointSpace::Scalar];
    }

    fn configuration(seed: f64) -> SVector<f64, 12> {
        let mut q = Chain.neutral::<f64>();
        let v = SVector::<f64, 10>::from_fn(|i, _| (seed * (i as f64 + 1.3)).sin() * 1.7);
        q = Chain.integrate(&q, &v);
        q
    }

    #[test]
    fn difference_inverts_integrate() {
        for seed in [0.3, 1.1, 2.9] {
            let q = configuration(seed);
            for scale in [1e-9, 1e-4, 0.01, 1.0, 2.5] {
                let v = SVector::<f64, 10>::from_fn(|i, _| (seed + i as f64).cos() * scale);
                let back = Chain.difference(&q, &Chain.integrate(&q, &v));
                assert!((back - v).amax() < 1e-12 * (1.0 + v.amax()), "scale {scale}: {}", (back - v).amax());
            }
        }
    }

    #[test]
    fn integrate_keeps_quaternions_unit() {
        let q = configuration(0.7);
        assert!(Chain.check_configuration(&q, 1e-14).is_ok());
        let mut off = q;
        off[3] *= 1.1;
        assert!(matches!(
            Chain.check_configuration(&off, 1e-9),
            Err(ConfigurationError::NotUnitQuaternion { index: 3, .. })
        ));
        assert!(Chain.check_configuration(&Chain.normalize(&off), 1e-14).is_ok());
    }

    /// The rate is the derivative of q ⊕ t v at t = 0, by central differences.
    #[test]
    fn rate_is_the_derivative_of_integrate() {
        let q = configuration(1.9);
        let v = SVector::<f64, 10>::from_fn(|i, _| 0.4 - 0.13 * i as f64);
        let h = 1e-6;
        let numeric = (Chain.integrate(&q, &(v * h)) - Chain.integrate(&q, &(v * -h))) / (2.0 * h);
        assert!((numeric - Chain.configuration_rate(&q, &v)).amax() < 1e-8);
    }

    /// exp of a rotation by a quarter turn about z moves (1, 0, 0) in the body frame to (0, 1, 0), and the SE(3)
    /// exponential of a screw (v = (1, 0, 0), ω = (0, 0, π/2)) ends at (2/π, 2/π, 0): the arc of a quarter circle of
    /// radius 2/π.
    #[test]
    fn closed_forms_of_a_quarter_turn() {
        struct Free;
        impl ConfigurationSpace<7, 6> for Free {
            const JOINT_SPACES: &'static [JointSpace] = &[JointSpace::FreeFlyer];
        }
        let q = Free.neutral::<f64>();
        let half_pi = core::f64::consts::FRAC_PI_2;
        let v = SVector::<f64, 6>::from_column_slice(&[1.0, 0.0, 0.0, 0.0, 0.0, half_pi]);
        let q1 = Free.integrate(&q, &v);
        let r = 1.0 / half_pi;
        assert!((q1[0] - r).abs() < 1e-15 && (q1[1] - r).abs() < 1e-15 && q1[2].abs() < 1e-15, "{q1}");
        let s = (0.5f64).sqrt();
        assert!((q1[5] - s).abs() < 1e-15 && (q1[6] - s).abs() < 1e-15, "{q1}");
    }
}
