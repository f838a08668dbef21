//! `robot!` with `base: floating` against Pinocchio 4.1's free flyer: Solo-12 and ANYmal B at the five states of
//! each that `scripts/pinocchio-floating.py` recorded into `tests/data/pinocchio/{solo12,anymal}.json`.
//!
//! M (CRBA), the bias C v + g (`nonLinearEffects`), g, forward dynamics (ABA), inverse dynamics (RNEA), both energies,
//! `integrate` and `difference`, the centre of mass, its Jacobian and the centroidal momentum matrix, and every link
//! frame's placement, world-aligned Jacobian and classical acceleration bias agree to 1e-12 relative. Pinocchio orders the joints by the names of their child links, lagrange by the file
//! (depth first); the data records Pinocchio's order and the comparison maps the two by the joints' names.

use lagrange::controller::ZeroInput;
use lagrange::integrate::LieGroupRk4;
use lagrange::multibody::{ConfigurationSpace, ContactSet, Multibody, PointContacts};
use lagrange::prelude::*;
use nalgebra::{DMatrix, SMatrix, SVector};
use serde_json::Value;

// Solo-12 and the G1 are the examples' own declarations, so that the test binary expands each robot once.
use humanoid::G1;
use quadruped_drop::Solo12;

robot! {
    /// ANYmal B, on a floating base, without the file's joint damping (Pinocchio's algorithms leave it out).
    pub struct Anymal {
        urdf: "robots/anymal/anymal.urdf",
        base: floating,
        damping: false,
        contacts: [LF_FOOT, RF_FOOT, LH_FOOT, RH_FOOT],
    }
}

/// One robot's recorded data.
pub(crate) struct Data {
    pub(crate) root: Value,
    /// For each of lagrange's velocities, Pinocchio's index of it.
    pub(crate) velocity: Vec<usize>,
    /// For each of lagrange's configuration coordinates, Pinocchio's index of it.
    pub(crate) configuration: Vec<usize>,
}

impl Data {
    fn load(robot: &str, joints: &[&str]) -> Data {
        Data::load_file(robot, joints)
    }

    /// The file `tests/data/pinocchio/{stem}.json` of a robot with the scalar joints `joints`, in lagrange's order.
    pub(crate) fn load_file(stem: &str, joints: &[&str]) -> Data {
        let robot = stem.strip_suffix("_derivatives").unwrap_or(stem);
        let file = format!("{}/tests/data/pinocchio/{stem}.json", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&file).unwrap_or_else(|e| panic!("{file}: {e}"));
        let root: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{file}: {e}"));
        let theirs: Vec<&str> =
            root["joints"].as_array().expect("joints").iter().map(|j| j.as_str().expect("a name")).collect();
        let mut velocity: Vec<usize> = (0..6).collect();
        let mut configuration: Vec<usize> = (0..7).collect();
        for joint in joints {
            let k = theirs
                .iter()
                .position(|t| t == joint)
                .unwrap_or_else(|| panic!("{robot}: Pinocchio has no joint `{joint}`"));
            velocity.push(6 + k);
            configuration.push(7 + k);
        }
        assert_eq!(velocity.len(), theirs.len() + 6, "{robot}: the same joints on both sides");
        Data { root, velocity, configuration }
    }

    pub(crate) fn states(&self) -> &[Value] {
        self.root["states"].as_array().expect("states")
    }
}

pub(crate) fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        other => vec![other.as_f64().expect("a number")],
    }
}

/// A vector recorded in Pinocchio's order, in lagrange's.
pub(crate) fn vector<const D: usize>(v: &Value, order: &[usize]) -> SVector<f64, D> {
    let x = numbers(v);
    SVector::from_fn(|i, _| x[order[i]])
}

/// A matrix recorded by rows in Pinocchio's order of rows and columns, in lagrange's.
fn matrix(v: &Value, rows: Option<&[usize]>, columns: &[usize]) -> DMatrix<f64> {
    let all: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(numbers).collect();
    let r = rows.map_or(all.len(), <[usize]>::len);
    DMatrix::from_fn(r, columns.len(), |i, j| all[rows.map_or(i, |o| o[i])][columns[j]])
}

fn dm<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

/// `|a − b|∞ / max(|a|∞, |b|∞, 1)`: relative to the quantity's size, absolute below 1.
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    assert_eq!(a.shape(), b.shape());
    (a - b).amax() / a.amax().max(b.amax()).max(1.0)
}

fn check<R, const NQ: usize, const NV: usize, const K: usize>(robot: &R, name: &str, joints: &[&str], frames: &[&str])
where
    R: PointContacts<NQ, NV, K, Scalar = f64> + FramePlacement<NQ, NV>,
{
    let data = Data::load(name, joints);
    let tol = 1e-12;
    let mut worst: Vec<(&str, f64)> = Vec::new();
    let mut record = |what: &'static str, e: f64| {
        assert!(e <= tol, "{name}: {what} differs from Pinocchio's by {e:e} (relative)");
        match worst.iter_mut().find(|(w, _)| *w == what) {
            Some((_, x)) => *x = x.max(e),
            None => worst.push((what, e)),
        }
    };
    let (cq, cv) = (&data.configuration, &data.velocity);
    for state in data.states() {
        let q: SVector<f64, NQ> = vector(&state["q"], cq);
        let v: SVector<f64, NV> = vector(&state["v"], cv);
        let a: SVector<f64, NV> = vector(&state["a"], cv);
        let tau: SVector<f64, NV> = vector(&state["tau"], cv);
        let v1: SVector<f64, NV> = vector(&state["v1"], cv);
        let column = |x: SVector<f64, NV>| DMatrix::from_column_slice(NV, 1, x.as_slice());
        let recorded = |key: &str| {
            matrix(
                &Value::Array(numbers(&state[key]).into_iter().map(|x| Value::from(vec![x])).collect()),
                Some(cv),
                &[0],
            )
        };
        let (m, bias) = robot.mass_matrix_and_bias(&q, &v);
        record("M", rel(&dm(&m), &matrix(&state["M"], Some(cv), cv)));
        record("M of mass_matrix", rel(&dm(&robot.mass_matrix(&q)), &dm(&m)));
        record("nle", rel(&column(bias), &recorded("nle")));
        record("g", rel(&column(robot.gravity(&q)), &recorded("g")));
        record("C v + g", rel(&column(robot.coriolis_vector(&q, &v) + robot.gravity(&q)), &recorded("nle")));
        let qdd = robot.forward_dynamics(&q, &v, &tau).expect("forward dynamics");
        record("aba", rel(&column(qdd), &recorded("qdd")));
        record("rnea", rel(&column(robot.inverse_dynamics(&q, &v, &a)), &recorded("rnea")));
        let energy = |x: f64, y: f64| (x - y).abs() / x.abs().max(1.0);
        record("kinetic", energy(robot.kinetic_energy(&q, &v), state["kinetic"].as_f64().expect("T")));
        record("potential", energy(robot.potential_energy(&q), state["potential"].as_f64().expect("V")));
        let moved: SVector<f64, NQ> = vector(&state["integrate"], cq);
        let next = robot.integrate(&q, &v1);
        // Pinocchio normalises its quaternion to first order, lagrange exactly: both are unit to rounding.
        record("integrate", (next - moved).amax() / moved.amax().max(1.0));
        record("difference", (robot.difference(&q, &moved) - v1).amax() / v1.amax().max(1.0));
        let (com, jcom, ag) = robot.centroidal(&q);
        record("com", rel(&dm(&com), &DMatrix::from_column_slice(3, 1, &numbers(&state["com"]))));
        record("Jcom", rel(&dm(&jcom), &matrix(&state["Jcom"], None, cv)));
        record("Ag", rel(&dm(&ag), &matrix(&state["Ag"], None, cv)));
        let hg = DMatrix::from_column_slice(6, 1, &numbers(&state["hg"]));
        record("hg = Ag v", rel(&dm(&(ag * v)), &hg));
        // The four feet as point contacts: Pinocchio's forwardDynamics and impulseDynamics.
        let feet = ContactSet::all(K / 3);
        let contact = robot.contact_dynamics(&q, &v, &tau, feet).expect("contact dynamics");
        record("contact v̇", rel(&column(contact.acceleration), &recorded("contact_qdd")));
        let lambda = DMatrix::from_column_slice(K, 1, &numbers(&state["contact_lambda"]));
        record("contact forces", rel(&DMatrix::from_column_slice(K, 1, contact.forces.as_slice()), &lambda));
        let impact = robot.contact_impulse(&q, &v, feet).expect("impulse");
        record("impulse v⁺", rel(&column(impact.velocity), &recorded("impulse_v")));
        let impulses = DMatrix::from_column_slice(K, 1, &numbers(&state["impulse"]));
        record("impulses", rel(&DMatrix::from_column_slice(K, 1, impact.impulses.as_slice()), &impulses));
        // The contact rows are the feet's frames' linear rows.
        let j = robot.contact_jacobian(&q);
        let p = robot.contact_positions(&q);
        for (c, foot) in R::CONTACTS.iter().enumerate() {
            let f = &state["frames"][foot];
            let rows = matrix(&f["jacobian"], None, cv).rows(0, 3).into_owned();
            record("contact jacobian", rel(&dm(&j).rows(3 * c, 3).into_owned(), &rows));
            let at = DMatrix::from_column_slice(3, 1, &numbers(&f["translation"]));
            record("contact position", rel(&dm(&p).rows(3 * c, 3).into_owned(), &at));
        }
        for (k, frame) in frames.iter().enumerate() {
            let f = &state["frames"][frame];
            let (r, p) = robot.placement(k, &q);
            record("frame rotation", rel(&dm(&r), &matrix(&f["rotation"], None, &[0, 1, 2])));
            record("frame translation", rel(&dm(&p), &DMatrix::from_column_slice(3, 1, &numbers(&f["translation"]))));
            record("frame jacobian", rel(&dm(&robot.jacobian(k, &q)), &matrix(&f["jacobian"], None, cv)));
            let bias = DMatrix::from_column_slice(6, 1, &numbers(&f["bias"]));
            record("frame bias", rel(&dm(&robot.bias(k, &q, &v)), &bias));
        }
    }
    eprintln!("{name}: worst relative differences {worst:?}");
}

/// The frame functions of a generated floating robot, for the generic check.
trait FramePlacement<const NQ: usize, const NV: usize> {
    fn placement(&self, frame: usize, q: &SVector<f64, NQ>) -> (SMatrix<f64, 3, 3>, SVector<f64, 3>);
    fn jacobian(&self, frame: usize, q: &SVector<f64, NQ>) -> SMatrix<f64, 6, NV>;
    fn bias(&self, frame: usize, q: &SVector<f64, NQ>, v: &SVector<f64, NV>) -> SVector<f64, 6>;
    #[allow(clippy::type_complexity)]
    fn centroidal(&self, q: &SVector<f64, NQ>) -> (SVector<f64, 3>, SMatrix<f64, 3, NV>, SMatrix<f64, 6, NV>);
}

macro_rules! frames {
    ($robot:ty, $nq:literal, $nv:literal) => {
        impl FramePlacement<$nq, $nv> for $robot {
            fn placement(&self, frame: usize, q: &SVector<f64, $nq>) -> (SMatrix<f64, 3, 3>, SVector<f64, 3>) {
                self.frame_placement(frame, q).expect("a frame")
            }
            fn jacobian(&self, frame: usize, q: &SVector<f64, $nq>) -> SMatrix<f64, 6, $nv> {
                self.frame_jacobian(frame, q).expect("a frame")
            }
            fn bias(&self, frame: usize, q: &SVector<f64, $nq>, v: &SVector<f64, $nv>) -> SVector<f64, 6> {
                self.frame_bias(frame, q, v).expect("a frame")
            }
            fn centroidal(
                &self,
                q: &SVector<f64, $nq>,
            ) -> (SVector<f64, 3>, SMatrix<f64, 3, $nv>, SMatrix<f64, 6, $nv>) {
                (self.center_of_mass(q), self.center_of_mass_jacobian(q), self.centroidal_momentum_matrix(q))
            }
        }
    };
}

frames!(Solo12<f64>, 19, 18);
frames!(Anymal<f64>, 19, 18);
frames!(G1<f64>, 50, 49);

#[allow(dead_code)]
#[path = "../../examples/humanoid.rs"]
mod humanoid;

#[test]
fn the_g1_humanoid_matches_pinocchio() {
    assert_eq!((G1::NQ, G1::NV, G1::JOINTS.len()), (50, 49, 43));
    check(&G1::new(), "g1", &G1::JOINTS, &G1::FRAMES);
}

#[test]
fn solo12_matches_pinocchio() {
    assert_eq!((Solo12::NQ, Solo12::NV), (19, 18));
    check(&Solo12::new(), "solo12", &Solo12::JOINTS, &Solo12::FRAMES);
}

#[test]
fn anymal_matches_pinocchio() {
    check(&Anymal::new(), "anymal", &Anymal::JOINTS, &Anymal::FRAMES);
}

/// The configuration space is Pinocchio's: q = (x, y, z, qx, qy, qz, qw, joints), v = (v, ω, joints), the base's
/// names first.
#[test]
fn the_layout_is_pinocchios() {
    let robot = Solo12::<f64>::new();
    assert!(robot.check_layout());
    assert_eq!(
        &Solo12::CONFIGURATION[..8],
        &["root_x", "root_y", "root_z", "root_qx", "root_qy", "root_qz", "root_qw", "FL_HAA"]
    );
    assert_eq!(&Solo12::VELOCITIES[..7], &["root_vx", "root_vy", "root_vz", "root_wx", "root_wy", "root_wz", "FL_HAA"]);
    assert_eq!(<Solo12<f64> as FirstOrderSystem<37, 12>>::INPUTS.len(), 12);
    let neutral: SVector<f64, 19> = robot.neutral();
    assert_eq!(neutral[6], 1.0);
}

/// A quaternion off the unit sphere is read as the rotation of q/|q|: the mass matrix at 3q's quaternion is the one
/// at q's.
#[test]
fn a_quaternion_is_read_normalised() {
    let robot = Solo12::<f64>::new();
    let mut q: SVector<f64, 19> = robot.neutral();
    q.as_mut_slice()[3..7].copy_from_slice(&[0.3, -0.5, 0.1, 0.8]);
    let unit = robot.normalize(&q);
    let mut scaled = unit;
    for k in 3..7 {
        scaled[k] *= 3.0;
    }
    assert!((robot.mass_matrix(&scaled) - robot.mass_matrix(&unit)).amax() < 1e-12);
}

/// Solo-12 thrown with its legs flailing (no torques, no contacts) and integrated by RK4 on the group: its centre
/// of mass falls on the parabola c₀ + ċ₀ t + ½ g⃗ t², its angular momentum about the centre of mass is constant
/// (gravity exerts no moment about it), and so is its energy; laws of mechanics that share no code with the
/// recursive algorithms. The quaternion stays unit.
#[test]
fn a_thrown_quadruped_falls_by_the_laws_of_mechanics() {
    let robot = Solo12::<f64>::new();
    let mut q: SVector<f64, 19> = robot.neutral();
    q.as_mut_slice()[..7].copy_from_slice(&[0.1, -0.2, 1.0, 0.2, -0.1, 0.3, 0.9]);
    let q = robot.normalize(&q);
    let v = SVector::<f64, 18>::from_fn(|i, _| 0.8 * ((i as f64) * 1.7).sin());
    let x0 = Solo12::state(q, v);
    let t = 0.5;
    let trajectory = LieGroupRk4::new(1e-3).integrate(&robot, (0.0, t), x0, ZeroInput).expect("integrates");
    let (c0, dc0) = (robot.center_of_mass(&q), robot.center_of_mass_jacobian(&q) * v);
    let h0 = robot.centroidal_momentum_matrix(&q) * v;
    let e0 = robot.total_energy(&q, &v);
    let g = SVector::<f64, 3>::new(0.0, 0.0, -9.81);
    let mut worst = [0.0f64; 3];
    for (time, x) in &trajectory {
        let (q, v) = Solo12::split_state(x);
        let parabola = c0 + dc0 * time + g * (0.5 * time * time);
        worst[0] = worst[0].max((robot.center_of_mass(&q) - parabola).amax());
        let h = robot.centroidal_momentum_matrix(&q) * v;
        worst[1] = worst[1].max((h.fixed_rows::<3>(3) - h0.fixed_rows::<3>(3)).amax() / h0.amax());
        worst[2] = worst[2].max((robot.total_energy(&q, &v) - e0).abs() / e0.abs());
    }
    assert!(worst[0] < 1e-9, "the centre of mass leaves the parabola by {:e} m", worst[0]);
    assert!(worst[1] < 1e-9, "the angular momentum about the centre of mass drifts by {:e}", worst[1]);
    assert!(worst[2] < 1e-8, "the energy drifts by {:e}", worst[2]);
    let (q, _) = Solo12::split_state(trajectory.final_state().expect("a state"));
    assert!(robot.check_configuration(&q, 1e-14).is_ok());
}

#[allow(dead_code)]
#[path = "../../examples/quadruped_drop.rs"]
mod quadruped_drop;

/// The example's drop, checked by laws that share no code with the simulation: the first foot lands after the free
/// fall of its height, √(2h/g), to within the gap tolerance and the legs' motion in flight (1 %); the robot comes to
/// rest on its four feet; and at rest the ground carries exactly its weight (Newton: Σ f_z = m g).
#[test]
fn a_dropped_quadruped_lands_and_stands() {
    let result = quadruped_drop::drop(0.1, 0.1, 2.0, 1e-3).expect("the simulation runs");
    let first = result.touchdowns.iter().map(|(_, t)| *t).fold(f64::INFINITY, f64::min);
    let fall = (2.0 * 0.1 / 9.81f64).sqrt();
    assert!((first - fall).abs() < 0.01 * fall, "first touchdown at {first}, free fall {fall}");
    let feet: std::collections::BTreeSet<usize> = result.touchdowns.iter().map(|(c, _)| *c).collect();
    assert_eq!(feet.len(), 4, "every foot lands: {:?}", result.touchdowns);
    assert_eq!(result.stance, ContactSet::all(4));
    assert!(result.final_speed < 1e-5, "still moving at {:e}", result.final_speed);
    assert!((result.load_ratio - 1.0).abs() < 1e-6, "the ground carries {} of the weight", result.load_ratio);
    assert!(result.final_height > 0.15, "the base sank to {}", result.final_height);
    // As a hybrid trajectory: arcs and jumps alternate, each arc in the stance set its jumps say, from flight to
    // all four feet; at each touchdown the landing feet came down and every stance foot is at rest after it,
    // the feet's velocities taken by central differences of their positions along the generated integrate.
    let hybrid = &result.hybrid;
    assert_eq!(hybrid.segments.len(), hybrid.jumps.len() + 1);
    assert_eq!(hybrid.segments[0].mode, 0);
    assert_eq!(hybrid.segments.last().map(|s| s.mode), Some(ContactSet::all(4).0 as usize));
    let robot = Solo12::<f64>::new();
    let foot_velocities = |x: &SVector<f64, 37>| {
        let (q, v) = Solo12::split_state(x);
        let h = 1e-6;
        (robot.contact_positions(&robot.integrate(&q, &(v * h)))
            - robot.contact_positions(&robot.integrate(&q, &(-v * h))))
            / (2.0 * h)
    };
    for (k, jump) in hybrid.jumps.iter().enumerate() {
        let (before, after) = (&hybrid.segments[k], &hybrid.segments[k + 1]);
        assert_eq!((before.mode, after.mode), (jump.from, jump.to));
        assert_eq!(before.trajectory.last().map(|(t, x)| (t, *x)), Some((jump.t, jump.before)));
        assert_eq!(after.trajectory.times.first().copied(), Some(jump.t));
        assert_eq!(after.trajectory.states.first(), Some(&jump.after));
        let (down, up) = (foot_velocities(&jump.before), foot_velocities(&jump.after));
        for foot in 0..4 {
            let bit = 1 << foot;
            if jump.to & bit != 0 && jump.from & bit == 0 {
                assert!(down[3 * foot + 2] < -0.1, "foot {foot} lands at {} m/s", down[3 * foot + 2]);
            }
            if jump.to & bit != 0 {
                let speed = up.fixed_rows::<3>(3 * foot).norm();
                assert!(speed < 1e-6, "stance foot {foot} moves at {speed:e} m/s after the jump at {}", jump.t);
            }
        }
    }
    let points: usize = hybrid.segments.iter().map(|s| s.trajectory.len()).sum();
    assert!(points >= 2000, "the arcs keep the simulation's points: {points}");
}

/// On frictionless ground the rolled landing needs tangential forces the ground cannot give: the simulation says so
/// (a slipping contact, with its index and force ratio) instead of letting the feet slide without a sliding model.
#[test]
fn a_landing_on_ice_is_an_error_not_a_slide() {
    use lagrange::hybrid::GroundContact;
    let robot = Solo12::<f64>::new();
    let mut q: SVector<f64, 19> = robot.neutral();
    q.as_mut_slice()[3..7].copy_from_slice(&[0.05f64.sin(), 0.0, 0.0, 0.05f64.cos()]);
    q.as_mut_slice()[7..].copy_from_slice(&[0.0, 0.8, -1.6, 0.0, 0.8, -1.6, 0.0, -0.8, 1.6, 0.0, -0.8, 1.6]);
    let p = robot.contact_positions(&q);
    q[2] = 0.05 - (0..4).map(|c| p[3 * c + 2]).fold(f64::INFINITY, f64::min);
    let x0 = Solo12::state(q, SVector::zeros());
    let zero = |_: f64, _: &SVector<f64, 19>, _: &SVector<f64, 18>| SVector::<f64, 18>::zeros();
    let failure = GroundContact::new(1e-3, 0.0)
        .simulate(&robot, (0.0, 1.0), x0, ContactSet::NONE, zero)
        .expect_err("frictionless ground cannot hold a rolled landing");
    match &failure.error {
        lagrange::error::IntegrationError::Contact { t, violation } => {
            assert!(*t > 0.09, "the failure comes after the fall, at {t}");
            assert!(matches!(violation, lagrange::multibody::ContactViolation::Slipping { mu, .. } if *mu == 0.0));
        }
        other => panic!("{other}"),
    }
    assert!(!failure.partial.events.is_empty(), "the partial simulation keeps the touchdowns");
}

#[allow(dead_code)]
#[path = "../../examples/quadrotor_hover.rs"]
mod quadrotor_hover;

/// The quadrotor example: its hover thrust is m g / 4 for the file's masses (1.5 kg body, 15 g IMU, four 5 g
/// rotors), its LQR closed loop is stable, and it flies back to the hover from a tilted, displaced start.
#[test]
fn a_quadrotor_hovers_under_lqr() {
    let flight = quadrotor_hover::fly(0.3, [0.5, -0.3, -0.2], 8.0).expect("the flight");
    assert!((flight.hover_thrust - (1.5 + 0.015 + 4.0 * 0.005) * 9.81 / 4.0).abs() < 1e-12);
    assert!(flight.closed_loop_radius < 1.0, "unstable closed loop: {}", flight.closed_loop_radius);
    assert!(
        flight.position_error < 1e-4 && flight.attitude_error < 1e-4,
        "{} m, {} rad",
        flight.position_error,
        flight.attitude_error
    );
}

/// The tangent-space linearisation of Solo-12 at rest: ∂ρ/∂δ = 0 and ∂ρ/∂v = diag(R, I) (the chart's rate at v = 0), and
/// ∂v̇/∂τ is the inverse of the generated mass matrix, inverted here by nalgebra.
#[test]
fn the_tangent_linearisation_at_rest_has_its_closed_form_blocks() {
    use lagrange::multibody::tangent_jacobians;
    let robot = Solo12::<f64>::new();
    let mut q: SVector<f64, 19> = robot.neutral();
    q.as_mut_slice()[3..7].copy_from_slice(&[0.1, -0.2, 0.3, 0.9]);
    let q = robot.normalize(&q);
    let tau = SVector::<f64, 18>::from_fn(|i, _| (i as f64 * 0.7).cos());
    let j = tangent_jacobians(&robot, &q, &SVector::zeros(), &tau).expect("the linearisation");
    assert!(j.rate_position.amax() < 1e-9);
    // The chart's δp is in world axes and the free flyer's linear velocity in the base's: that block is R.
    let mut expected = SMatrix::<f64, 18, 18>::identity();
    expected.fixed_view_mut::<3, 3>(0, 0).copy_from(&robot.frame_placement(0, &q).expect("the base").0);
    assert!((j.rate_velocity - expected).amax() < 1e-9);
    let inverse = robot.mass_matrix(&q).try_inverse().expect("M is invertible");
    assert!(
        (j.acceleration_force - inverse).amax() < 1e-6 * inverse.amax(),
        "{:e}",
        (j.acceleration_force - inverse).amax()
    );
}

/// The generated contact dynamics with any set of feet held still is the dense KKT system [[M, −Jᵀ], [J, 0]]
/// (v̇, λ) = (τ − b, −γ) over the active rows, solved by nalgebra's LU from `mass_matrix_and_bias`, `contact_jacobian`
/// and `contact_bias` (the generated code factors M from the leaves and solves by the Schur complement); the
/// inactive contacts' forces are zero.
#[test]
fn the_contact_dynamics_of_any_stance_is_the_kkt_solution() {
    let robot = Solo12::<f64>::new();
    let data = Data::load("solo12", &Solo12::JOINTS);
    for state in data.states() {
        let q: SVector<f64, 19> = vector(&state["q"], &data.configuration);
        let v: SVector<f64, 18> = vector(&state["v"], &data.velocity);
        let tau: SVector<f64, 18> = vector(&state["tau"], &data.velocity);
        let (m, b) = robot.mass_matrix_and_bias(&q, &v);
        let (j, gamma) = (robot.contact_jacobian(&q), robot.contact_bias(&q, &v));
        for set in [0b0000, 0b0001, 0b0110, 0b1011, 0b1111] {
            let active = ContactSet(set);
            let rows: Vec<usize> = (0..12).filter(|r| active.contains(r / 3)).collect();
            let k = rows.len();
            let mut kkt = DMatrix::<f64>::zeros(18 + k, 18 + k);
            let mut rhs = DMatrix::<f64>::zeros(18 + k, 1);
            kkt.view_mut((0, 0), (18, 18)).copy_from(&m);
            for i in 0..18 {
                rhs[i] = tau[i] - b[i];
            }
            for (a, &r) in rows.iter().enumerate() {
                for i in 0..18 {
                    kkt[(18 + a, i)] = j[(r, i)];
                    kkt[(i, 18 + a)] = -j[(r, i)];
                }
                rhs[18 + a] = -gamma[r];
            }
            let x = kkt.lu().solve(&rhs).expect("a regular KKT system");
            let solved = robot.contact_dynamics(&q, &v, &tau, active).expect("contact dynamics");
            let accel = DMatrix::from_column_slice(18, 1, solved.acceleration.as_slice());
            assert!(rel(&accel, &x.rows(0, 18).into_owned()) < 1e-10, "v̇ for {set:04b}");
            for r in 0..12 {
                let expected = rows.iter().position(|&a| a == r).map_or(0.0, |a| x[18 + a]);
                let scale = x.amax().max(1.0);
                assert!((solved.forces[r] - expected).abs() <= 1e-10 * scale, "λ_{r} for {set:04b}");
            }
        }
    }
}

/// The forward and inverse dynamics read a quaternion off the unit sphere as q/|q| too, and a zero quaternion is
/// `NonFiniteOutput`, never a number.
#[test]
fn the_recursive_algorithms_read_the_quaternion_normalised() {
    let robot = Solo12::<f64>::new();
    let data = Data::load("solo12", &Solo12::JOINTS);
    let state = &data.states()[0];
    let unit: SVector<f64, 19> = robot.normalize(&vector(&state["q"], &data.configuration));
    let v: SVector<f64, 18> = vector(&state["v"], &data.velocity);
    let (a, tau): (SVector<f64, 18>, SVector<f64, 18>) =
        (vector(&state["a"], &data.velocity), vector(&state["tau"], &data.velocity));
    let mut scaled = unit;
    for k in 3..7 {
        scaled[k] *= 0.4;
    }
    let (fu, fs) =
        (robot.forward_dynamics(&unit, &v, &tau).unwrap(), robot.forward_dynamics(&scaled, &v, &tau).unwrap());
    assert!((fu - fs).amax() <= 1e-12 * fu.amax(), "forward dynamics");
    let (iu, is) = (robot.inverse_dynamics(&unit, &v, &a), robot.inverse_dynamics(&scaled, &v, &a));
    assert!((iu - is).amax() <= 1e-12 * iu.amax(), "inverse dynamics");
    let mut zero = unit;
    for k in 3..7 {
        zero[k] = 0.0;
    }
    let error = robot.forward_dynamics(&zero, &v, &tau);
    assert!(matches!(error, Err(lagrange::error::DynamicsError::NonFiniteOutput { .. })), "{error:?}");
    let error = robot.contact_dynamics(&zero, &v, &tau, ContactSet::all(4));
    assert!(error.is_err(), "{error:?}");
}

/// Each contact's γ = J̇ v (`contact_bias`, from the bodies' own velocities where that is the cheaper program) is the
/// linear part of Pinocchio's classical acceleration of the foot's frame at v̇ = 0, recorded in world axes, and
/// `mass_matrix` alone is Pinocchio's CRBA, for the three floating robots.
#[test]
fn the_contact_bias_and_the_mass_matrix_alone_are_pinocchios() {
    fn compare<R, const NQ: usize, const NV: usize, const K: usize>(robot: &R, name: &str, joints: &[&str])
    where
        R: PointContacts<NQ, NV, K, Scalar = f64>,
    {
        let data = Data::load(name, joints);
        for state in data.states() {
            let q: SVector<f64, NQ> = vector(&state["q"], &data.configuration);
            let v: SVector<f64, NV> = vector(&state["v"], &data.velocity);
            let m = matrix(&state["M"], Some(&data.velocity), &data.velocity);
            let e = rel(&dm(&robot.mass_matrix(&q)), &m);
            assert!(e <= 1e-12, "{name}: M differs from Pinocchio's CRBA by {e:e}");
            let gamma = robot.contact_bias(&q, &v);
            for (c, foot) in R::CONTACTS.iter().enumerate() {
                let bias = numbers(&state["frames"][foot]["bias"]);
                let recorded = DMatrix::from_column_slice(3, 1, &bias[..3]);
                let e = rel(&dm(&gamma).rows(3 * c, 3).into_owned(), &recorded);
                assert!(e <= 1e-12, "{name}: γ of {foot} differs from Pinocchio's by {e:e}");
            }
        }
    }
    compare(&Solo12::<f64>::new(), "solo12", &Solo12::JOINTS);
    compare(&Anymal::<f64>::new(), "anymal", &Anymal::JOINTS);
    compare(&G1::<f64>::new(), "g1", &G1::JOINTS);
}
