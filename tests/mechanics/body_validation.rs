//! The run-time half of a rigid body's physical validity: `validate()` judges the mass, inertia and rotation that
//! depend on parameters with the values the struct holds. The oracles are closed forms: the eigenvalues a ± b of
//! [[a, b], [b, a]], RᵀR = c² I of a rotation scaled by c, the determinant of diag(1, 1, k).

use lagrange::error::BodyCheck;
use lagrange::error::DynamicsError;
use lagrange::lagrangian;

lagrangian! {
    /// A point mass, then a spinning body whose mass, inertia and rotation depend on parameters.
    pub struct Spinner {
        coordinates: [x, a],
        parameters: [m0 = 1.0, m = 2.0, ixx = 1.0, ixy = 0.0, iyy = 1.0, izz = 1.5, c = 1.0, s = 0.0, k = 1.0],
        let frame = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        bodies: [
            Body { mass: m0, position: [x, 0.0, 0.0] },
            Body {
                mass: m,
                position: [x, 0.0, 0.0],
                rotation: rot_z(a) * frame * diag(1.0, 1.0, k),
                inertia: inertia(ixx, ixy, 0.0, iyy, 0.0, izz),
            },
        ],
    }
}

lagrangian! {
    /// A body with a parameter without default, which the compiler cannot judge at all.
    pub struct Unjudged {
        coordinates: [a],
        parameters: [m, i],
        bodies: [Body { mass: m, position: [a, 0.0, 0.0], rotation: rot_x(a), inertia: diag(i, i, i) }],
    }
}

/// The body, check and value of a failed validation.
fn failure(result: Result<(), DynamicsError>) -> (usize, BodyCheck, f64) {
    match result {
        Err(DynamicsError::InvalidBody { body, check, value }) => (body, check, value),
        other => panic!("expected an invalid body, got {other:?}"),
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn the_defaults_and_other_valid_parameters_pass() {
    assert_eq!(Spinner::new().validate(), Ok(()));
    // A rotation by 0.3 rad written through its cosine and sine, a full tensor with moments 0.5, 1.5, 1.5, and the
    // edge of the triangle inequality (1 + 1 = 2).
    let (c, s) = (0.3_f64.cos(), 0.3_f64.sin());
    assert_eq!(Spinner { c, s, ..Spinner::new() }.validate(), Ok(()));
    assert_eq!(Spinner { ixy: 0.5, izz: 1.5, ..Spinner::new() }.validate(), Ok(()));
    assert_eq!(Spinner { izz: 2.0, ..Spinner::new() }.validate(), Ok(()));
    assert_eq!(Unjudged { m: 1.0, i: 0.1 }.validate(), Ok(()));
    // In f32, whose rounding of cos and sin is within its own tolerance.
    let spinner = Spinner::<f32> { c: 0.3_f32.cos(), s: 0.3_f32.sin(), ..Default::default() };
    assert_eq!(spinner.validate(), Ok(()));
}

#[test]
fn a_negative_mass_parameter_is_an_error_naming_the_body() {
    assert_eq!(failure(Spinner { m0: -1.0, ..Spinner::new() }.validate()), (0, BodyCheck::NegativeMass, -1.0));
    assert_eq!(failure(Spinner { m: -0.5, ..Spinner::new() }.validate()), (1, BodyCheck::NegativeMass, -0.5));
    assert_eq!(failure(Unjudged { m: -3.0, i: 0.1 }.validate()), (0, BodyCheck::NegativeMass, -3.0));
    let (_, check, value) = failure(Unjudged { m: f64::NAN, i: 0.1 }.validate());
    assert!(check == BodyCheck::NegativeMass && value.is_nan());
}

#[test]
fn an_inertia_parameter_that_is_not_positive_definite_is_an_error() {
    // [[1, 2], [2, 1]] has the moments 1 ± 2: the smallest is −1.
    let (body, check, value) = failure(Spinner { ixy: 2.0, ..Spinner::new() }.validate());
    assert_eq!((body, check), (1, BodyCheck::InertiaNotPositiveDefinite));
    assert!(close(value, -1.0), "{value}");
    // [[1, 1], [1, 1]] has a zero moment.
    let (_, check, value) = failure(Spinner { ixy: 1.0, ..Spinner::new() }.validate());
    assert_eq!(check, BodyCheck::ZeroPrincipalMoment);
    assert!(value.abs() < 1e-12, "{value}");
    // diag(1, 1, 3): 3 exceeds 1 + 1 by 1.
    let (_, check, value) = failure(Spinner { izz: 3.0, ..Spinner::new() }.validate());
    assert_eq!(check, BodyCheck::TriangleInequality);
    assert!(close(value, 1.0), "{value}");
    let (_, check, value) = failure(Unjudged { m: 1.0, i: -0.1 }.validate());
    assert_eq!(check, BodyCheck::InertiaNotPositiveDefinite);
    assert!(close(value, -0.1), "{value}");
}

#[test]
fn a_rotation_parameter_that_is_not_orthogonal_is_an_error() {
    // c = 2, s = 0 scales x and y by 2: RᵀR = diag(4, 4, 1), 3 off the identity.
    let (body, check, value) = failure(Spinner { c: 2.0, ..Spinner::new() }.validate());
    assert_eq!((body, check), (1, BodyCheck::RotationNotOrthogonal));
    assert!(close(value, 3.0), "{value}");
    // A cosine and sine of different angles: RᵀR = diag(c² + s², c² + s², 1), off the identity by |c² + s² − 1|.
    let (c, s) = (0.3_f64.cos(), 0.2_f64.sin());
    let (_, check, value) = failure(Spinner { c, s, ..Spinner::new() }.validate());
    assert_eq!(check, BodyCheck::RotationNotOrthogonal);
    assert!(close(value, (1.0 - (c * c + s * s)).abs()), "{value}");
    // k = −1 mirrors z: orthogonal, with determinant −1.
    assert_eq!(failure(Spinner { k: -1.0, ..Spinner::new() }.validate()), (1, BodyCheck::Reflection, -1.0));
    // The mass is judged before the rotation, the rotation before the inertia.
    let bad = Spinner { m: -1.0, c: 2.0, izz: 3.0, ..Spinner::new() };
    assert_eq!(failure(bad.validate()).1, BodyCheck::NegativeMass);
    assert_eq!(failure(Spinner { m: 1.0, ..bad }.validate()).1, BodyCheck::RotationNotOrthogonal);
}

#[test]
fn the_error_says_which_body_which_check_and_the_value() {
    let text = Spinner { izz: 3.0, ..Spinner::new() }.validate().unwrap_err().to_string();
    assert_eq!(
        text,
        "body 1 of `bodies` is not physically valid: its principal moments violate the triangle inequality (the \
         value is 1)"
    );
}
