//! `robot!` against Pinocchio: the Franka Panda, the UR5 and the Kinova Jaco 2 from their committed URDFs, at the
//! ten states of each robot that `scripts/pinocchio-reference.py` recorded with Pinocchio into
//! `tests/data/pinocchio/*.json` (no Python needed here).
//!
//! M (CRBA), the Christoffel C, g, C q̇ + g, inverse dynamics (RNEA), forward dynamics (ABA, q̈ scaled by cond(M)) and
//! every link frame's placement and world-aligned Jacobian agree to 1e-12 relative. Pinocchio's RNEA and ABA leave
//! out the joints' viscous damping, which `robot!` includes (it is in the file), so it is added back here.
//!
//! The Panda is the one declared without derivatives; the UR5 and the Kinova are the ones with them (declared once
//! for this module and `robot_derivatives`), whose dynamics are those of the plain declaration.

use crate::models::{Kinova, Panda, Ur5};
use crate::pinocchio;

use lagrange::prelude::*;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// `|a − b|∞ / max(|a|∞, |b|∞, floor)`.
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(1e-300)
}

fn dm<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

fn dv<const R: usize>(v: &SVector<f64, R>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, 1, v.as_slice())
}

fn sv<const R: usize>(v: &DVector<f64>) -> SVector<f64, R> {
    SVector::from_column_slice(v.as_slice())
}

/// The worst relative difference of every quantity over the robot's states, checked against `tol`.
fn check<const N: usize, R>(robot: &R, name: &str, coordinates: [&str; N], frames: &[&str], damping: [f64; N])
where
    R: Lagrangian<N, Scalar = f64> + Frames<N>,
{
    let reference = pinocchio::load(name).unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<&str> = reference.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(coordinates.as_slice(), names.as_slice(), "{name}: the coordinates are Pinocchio's joints, in order");
    let tol = 1e-12;
    let mut worst: Vec<(&str, f64)> = Vec::new();
    let mut record = |what: &'static str, e: f64| {
        assert!(e <= tol, "{name}: {what} differs from Pinocchio's by {e:e} (relative)");
        match worst.iter_mut().find(|(w, _)| *w == what) {
            Some((_, x)) => *x = x.max(e),
            None => worst.push((what, e)),
        }
    };
    let d = DVector::from_column_slice(&damping);
    for state in &reference.states {
        let (q, v, a, tau): (SVector<f64, N>, _, _, _) = (sv(&state.q), sv(&state.v), sv(&state.a), sv(&state.tau));
        let m = robot.mass_matrix(&q);
        record("M", rel(&dm(&m), &state.m));
        record("C", rel(&dm(&robot.coriolis_matrix(&q, &v)), &state.c_christoffel));
        record("g", rel(&dv(&robot.gravity(&q)), &DMatrix::from_column_slice(N, 1, state.g.as_slice())));
        let damped = d.component_mul(&state.v);
        let rnea = &state.rnea + &damped;
        record(
            "RNEA",
            rel(&dv(&robot.inverse_dynamics(&q, &v, &a)), &DMatrix::from_column_slice(N, 1, rnea.as_slice())),
        );
        let qdd = robot.forward_dynamics(&q, &v, &(tau + sv::<N>(&damped))).unwrap();
        let cond = {
            let e = dm(&m).symmetric_eigenvalues();
            e.max() / e.min()
        };
        record("ABA / cond(M)", rel(&dv(&qdd), &DMatrix::from_column_slice(N, 1, state.aba.as_slice())) / cond);
        for frame in &state.frames {
            let Some(k) = frames.iter().position(|f| *f == frame.name) else { continue };
            let (r, p) = robot.placement(k, &q).unwrap();
            record("frame rotation", rel(&dm(&r), &dm(&frame.rotation)));
            record("frame translation", rel(&dv(&p), &dv(&frame.translation)));
            record("frame Jacobian", rel(&dm(&robot.jacobian(k, &q).unwrap()), &frame.jacobian));
        }
    }
    let compared: usize = reference.states[0].frames.iter().filter(|f| frames.contains(&f.name.as_str())).count();
    assert!(compared == frames.len(), "{name}: every link frame is in the reference ({compared} of {})", frames.len());
    eprintln!("{name}: worst relative differences {worst:?}");
}

/// The generated frame functions, behind one trait so that `check` is written once.
trait Frames<const N: usize> {
    fn placement(&self, k: usize, q: &SVector<f64, N>) -> Option<(SMatrix<f64, 3, 3>, SVector<f64, 3>)>;
    fn jacobian(&self, k: usize, q: &SVector<f64, N>) -> Option<SMatrix<f64, 6, N>>;
}

macro_rules! frames {
    ($robot:ident, $n:literal) => {
        impl Frames<$n> for $robot {
            fn placement(&self, k: usize, q: &SVector<f64, $n>) -> Option<(SMatrix<f64, 3, 3>, SVector<f64, 3>)> {
                self.frame_placement(k, q)
            }
            fn jacobian(&self, k: usize, q: &SVector<f64, $n>) -> Option<SMatrix<f64, 6, $n>> {
                self.frame_jacobian(k, q)
            }
        }
    };
}
frames!(Panda, 7);
frames!(Ur5, 6);
frames!(Kinova, 6);

#[test]
fn panda_matches_pinocchio() {
    check(&Panda::new(), "panda", Panda::COORDINATES, &Panda::FRAMES, Panda::DAMPING);
}

#[test]
fn ur5_matches_pinocchio() {
    check(&Ur5::new(), "ur5", Ur5::COORDINATES, &Ur5::FRAMES, Ur5::DAMPING);
}

#[test]
fn kinova_matches_pinocchio() {
    check(&Kinova::new(), "kinova", Kinova::COORDINATES, &Kinova::FRAMES, Kinova::DAMPING);
}
