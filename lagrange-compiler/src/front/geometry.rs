//! The functions of the expression language that build or take vectors and matrices: diagonal matrices, inertia
//! tensors, rotations, angular velocities, the identity and the unit axis vectors.
//!
//! Invariants: every rotation built here is orthogonal with determinant 1 for every value of its arguments (a unit
//! axis or a unit quaternion where the function says so); an angular velocity is the vector of the skew-symmetric
//! part of Rᵀ Ṙ (body frame) or Ṙ Rᵀ (space frame), which is exactly ω when R is a rotation and stays correct on the
//! constraint manifold when R is built from a unit quaternion.

use super::tensor::{Shape, ShapeError, Tensor};
use crate::symbolic::{Coeff, Pool, Series, SymError};

/// A function of the expression language on vectors and matrices, called as `f(a, ...)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Geometry {
    /// `diag(a, b, c)`: the diagonal matrix.
    Diag,
    /// `inertia(ixx, ixy, ixz, iyy, iyz, izz)`: the symmetric inertia tensor, in URDF's order of entries.
    Inertia,
    /// `rot_x(a)`: the rotation by `a` about the x axis.
    RotX,
    /// `rot_y(a)`: the rotation by `a` about the y axis.
    RotY,
    /// `rot_z(a)`: the rotation by `a` about the z axis.
    RotZ,
    /// `axis_angle(k, a)`: the rotation by `a` about the unit 3-vector `k` (Rodrigues' formula).
    AxisAngle,
    /// `quaternion_rotation(w, x, y, z)`: the rotation of a unit quaternion.
    Quaternion,
    /// `skew(v)`: the matrix [v]× of the cross product.
    Skew,
    /// `body_angular_velocity(R)`: ω with [ω]× = Rᵀ Ṙ, in the body frame.
    BodyAngularVelocity,
    /// `spatial_angular_velocity(R)`: ω with [ω]× = Ṙ Rᵀ, in the space frame.
    SpatialAngularVelocity,
    /// `identity()`: the 3×3 identity matrix.
    Identity,
    /// `x_axis()`: the unit vector [1, 0, 0].
    XAxis,
    /// `y_axis()`: the unit vector [0, 1, 0].
    YAxis,
    /// `z_axis()`: the unit vector [0, 0, 1].
    ZAxis,
}

/// How many arguments a function takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Arity {
    /// Exactly this many.
    Exactly(usize),
    /// At least one.
    AtLeastOne,
}

impl Geometry {
    /// Every function.
    pub(crate) const ALL: [Geometry; 14] = [
        Geometry::Diag,
        Geometry::Inertia,
        Geometry::RotX,
        Geometry::RotY,
        Geometry::RotZ,
        Geometry::AxisAngle,
        Geometry::Quaternion,
        Geometry::Skew,
        Geometry::BodyAngularVelocity,
        Geometry::SpatialAngularVelocity,
        Geometry::Identity,
        Geometry::XAxis,
        Geometry::YAxis,
        Geometry::ZAxis,
    ];

    /// The function's name.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Geometry::Diag => "diag",
            Geometry::Inertia => "inertia",
            Geometry::RotX => "rot_x",
            Geometry::RotY => "rot_y",
            Geometry::RotZ => "rot_z",
            Geometry::AxisAngle => "axis_angle",
            Geometry::Quaternion => "quaternion_rotation",
            Geometry::Skew => "skew",
            Geometry::BodyAngularVelocity => "body_angular_velocity",
            Geometry::SpatialAngularVelocity => "spatial_angular_velocity",
            Geometry::Identity => "identity",
            Geometry::XAxis => "x_axis",
            Geometry::YAxis => "y_axis",
            Geometry::ZAxis => "z_axis",
        }
    }

    /// The function of a name.
    pub(crate) fn from_name(name: &str) -> Option<Geometry> {
        Geometry::ALL.into_iter().find(|g| g.name() == name)
    }

    /// The number of arguments.
    pub(crate) fn arity(self) -> Arity {
        match self {
            Geometry::Diag => Arity::AtLeastOne,
            Geometry::Inertia => Arity::Exactly(6),
            Geometry::AxisAngle => Arity::Exactly(2),
            Geometry::Quaternion => Arity::Exactly(4),
            Geometry::Identity | Geometry::XAxis | Geometry::YAxis | Geometry::ZAxis => Arity::Exactly(0),
            _ => Arity::Exactly(1),
        }
    }

    /// The shapes of the arguments, for the message about a wrong one: "a scalar angle".
    pub(crate) fn expects(self, index: usize) -> Shape {
        match (self, index) {
            (Geometry::AxisAngle, 0) | (Geometry::Skew, _) => Shape::vector(3),
            (Geometry::BodyAngularVelocity | Geometry::SpatialAngularVelocity, _) => Shape { rows: 3, cols: 3 },
            _ => Shape::SCALAR,
        }
    }

    /// Whether the function needs the time derivative of its argument.
    pub(crate) fn differentiates(self) -> bool {
        matches!(self, Geometry::BodyAngularVelocity | Geometry::SpatialAngularVelocity)
    }
}

/// The list of the vector and matrix functions for messages: "`diag`, `inertia`, ...".
pub(crate) fn geometry_list() -> String {
    Geometry::ALL.iter().map(|g| format!("`{}`", g.name())).collect::<Vec<_>>().join(", ")
}

/// Applies a function to arguments whose shapes [`Geometry::expects`] has checked; `rate` is the entrywise time
/// derivative of the argument for the functions that [differentiate](Geometry::differentiates) it.
///
/// # Errors
/// [`ShapeError::Mismatch`] for an axis that is a constant of norm other than 1; [`ShapeError::Symbolic`] on
/// expression swell.
pub(crate) fn apply(
    pool: &mut Pool,
    function: Geometry,
    args: &[Tensor],
    rate: Option<&Tensor>,
) -> Result<Tensor, ShapeError> {
    let scalar = |k: usize| args[k].entries[0].clone();
    Ok(match function {
        Geometry::Diag => Tensor::diagonal(args.iter().map(|a| a.entries[0].clone()).collect()),
        Geometry::Inertia => {
            let [ixx, ixy, ixz, iyy, iyz, izz] = [0, 1, 2, 3, 4, 5].map(scalar);
            Tensor::from_rows(vec![
                vec![ixx, ixy.clone(), ixz.clone()],
                vec![ixy, iyy, iyz.clone()],
                vec![ixz, iyz, izz],
            ])
        }
        Geometry::RotX | Geometry::RotY | Geometry::RotZ => {
            let axis = match function {
                Geometry::RotX => 0,
                Geometry::RotY => 1,
                _ => 2,
            };
            elementary(pool, axis, &scalar(0))?
        }
        Geometry::AxisAngle => axis_angle(pool, &args[0], &scalar(1))?,
        Geometry::Quaternion => quaternion(pool, [0, 1, 2, 3].map(scalar))?,
        Geometry::Skew => args[0].skew(pool),
        Geometry::Identity => Tensor::identity(3),
        Geometry::XAxis | Geometry::YAxis | Geometry::ZAxis => {
            let axis = [Geometry::XAxis, Geometry::YAxis, Geometry::ZAxis].iter().position(|g| *g == function);
            Tensor::vector(
                (0..3).map(|k| if Some(k) == axis { Pool::constant(Coeff::ONE) } else { Series::zero() }).collect(),
            )
        }
        Geometry::BodyAngularVelocity | Geometry::SpatialAngularVelocity => {
            let r = &args[0];
            let r_dot = rate.ok_or(ShapeError::Symbolic(SymError::Domain("internal error: no rate given")))?;
            let w = if function == Geometry::BodyAngularVelocity {
                r.transpose().mul(pool, r_dot)?
            } else {
                r_dot.mul(pool, &r.transpose())?
            };
            w.vee(pool)
        }
    })
}

/// The rotation by `angle` about coordinate axis `axis` (0, 1, 2 for x, y, z).
fn elementary(pool: &mut Pool, axis: usize, angle: &Series) -> Result<Tensor, SymError> {
    let (c, s) = (pool.cos(angle)?, pool.sin(angle)?);
    let one = Pool::constant(Coeff::ONE);
    let z = Series::zero;
    let minus_s = pool.neg(&s);
    Ok(Tensor::from_rows(match axis {
        0 => vec![vec![one, z(), z()], vec![z(), c.clone(), minus_s], vec![z(), s, c]],
        1 => vec![vec![c.clone(), z(), s], vec![z(), one, z()], vec![minus_s, z(), c]],
        _ => vec![vec![c.clone(), minus_s, z()], vec![s, c, z()], vec![z(), z(), one]],
    }))
}

/// Rodrigues' formula R = cos a · I + sin a · [k]× + (1 − cos a) · k kᵀ for a unit axis k.
fn axis_angle(pool: &mut Pool, k: &Tensor, angle: &Series) -> Result<Tensor, ShapeError> {
    let norm = k.norm_squared(pool)?;
    if let Some(c) = norm.as_constant()
        && (c.to_f64() - 1.0).abs() > 1e-12
    {
        return Err(ShapeError::Mismatch(format!(
            "the axis of `axis_angle` must be a unit vector, and its squared norm is {}; divide it by its norm",
            c.to_f64()
        )));
    }
    let (c, s) = (pool.cos(angle)?, pool.sin(angle)?);
    let versine = pool.sub(&Pool::constant(Coeff::ONE), &c);
    let outer = k.mul(pool, &k.transpose())?;
    let parts = [Tensor::identity(3).scale(pool, &c)?, k.skew(pool).scale(pool, &s)?, outer.scale(pool, &versine)?];
    Tensor::sum(pool, &parts)
}

/// The rotation of the quaternion w + x i + y j + z k, in the form that is a rotation when w² + x² + y² + z² = 1.
fn quaternion(pool: &mut Pool, [w, x, y, z]: [Series; 4]) -> Result<Tensor, SymError> {
    let mut p = |a: &Series, b: &Series| pool.mul(a, b).map(|s| pool.scale(&s, Coeff::int(2)));
    let (xx, yy, zz) = (p(&x, &x)?, p(&y, &y)?, p(&z, &z)?);
    let (xy, xz, yz) = (p(&x, &y)?, p(&x, &z)?, p(&y, &z)?);
    let (wx, wy, wz) = (p(&w, &x)?, p(&w, &y)?, p(&w, &z)?);
    let one = Pool::constant(Coeff::ONE);
    let d = |pool: &Pool, a: &Series, b: &Series| pool.sub(&one, &pool.add(a, b));
    Ok(Tensor::from_rows(vec![
        vec![d(pool, &yy, &zz), pool.sub(&xy, &wz), pool.add(&xz, &wy)],
        vec![pool.add(&xy, &wz), d(pool, &xx, &zz), pool.sub(&yz, &wx)],
        vec![pool.sub(&xz, &wy), pool.add(&yz, &wx), d(pool, &xx, &yy)],
    ]))
}
