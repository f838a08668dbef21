//! Data-driven tests of the symbolic engine: each case is an input and its expected normal form, side by side.

use std::collections::HashSet;

use crate::ctxt::Ctxt;
use crate::front::lower::lower;
use crate::front::scope::Scope;
use crate::symbolic::{Pool, Series, Var};

/// Lowers `text` with coordinates `x`, `y`, `z` and parameters `a`, `b`, `c`.
fn parse(pool: &mut Pool, text: &str) -> Result<Series, String> {
    let scope = Scope::new(
        ["x", "y", "z"].map(String::from).to_vec(),
        ["a", "b", "c"].map(String::from).to_vec(),
        HashSet::new(),
    );
    let expr: syn::Expr = syn::parse_str(text).map_err(|e| e.to_string())?;
    let cx = Ctxt::new();
    let lowered = lower(pool, &scope, &expr, &cx);
    cx.check().map_err(|e| e.to_string())?;
    Ok(lowered.expect("no errors means a value").series)
}

fn names(v: Var) -> String {
    match v {
        Var::Coord(i) => ["x", "y", "z"][i as usize].to_owned(),
        Var::Vel(i) => format!("dot({})", ["x", "y", "z"][i as usize]),
        Var::Param(i) => ["a", "b", "c"][i as usize].to_owned(),
        other => format!("{other:?}"),
    }
}

/// Checks that `input` and `expected` have the same normal form.
#[track_caller]
fn check(input: &str, expected: &str) {
    let mut pool = Pool::new();
    let got = parse(&mut pool, input).unwrap();
    let want = parse(&mut pool, expected).unwrap();
    assert_eq!(
        got,
        want,
        "\n input: {input}\n   got: {}\n  want: {}",
        pool.to_text(&got, &names),
        pool.to_text(&want, &names)
    );
}

/// Checks that `input` has exactly `terms` terms in normal form.
#[track_caller]
fn check_terms(input: &str, terms: usize) {
    let mut pool = Pool::new();
    let got = parse(&mut pool, input).unwrap();
    assert_eq!(got.len(), terms, "{input} became {}", pool.to_text(&got, &names));
}

#[test]
fn polynomial_arithmetic() {
    check("x + x", "2 * x");
    check("x - x", "0");
    check("(x + y) * (x - y)", "x.powi(2) - y.powi(2)");
    check("(a + b).powi(2)", "a*a + 2.0*a*b + b*b");
    check("x / x", "1");
    check("x.powi(-2) * x.powi(3)", "x");
    check("1.0 / 2.0 + 0.5", "1");
    check("-(-x)", "x");
    check("a * 0.0 + b", "b");
    check_terms("(x + y + z).powi(4)", 15);
}

#[test]
fn trigonometric_identities() {
    check("sin(x).powi(2) + cos(x).powi(2)", "1");
    check("cos(x) * cos(y) + sin(x) * sin(y)", "cos(x - y)");
    check("sin(x) * cos(y) - cos(x) * sin(y)", "sin(x - y)");
    check("cos(y - x)", "cos(x - y)");
    check("sin(y - x)", "-sin(x - y)");
    check("2.0 * sin(x) * cos(x)", "sin(2 * x)");
    check("cos(x).powi(2) - sin(x).powi(2)", "cos(2 * x)");
    check("sin(-x)", "-sin(x)");
    check("cos(x + y + z) * 0.0", "0");
    check("sin(0.0)", "0");
    check("cos(0)", "1");
    // The double pendulum's velocity: (l1 cos a ȧ + l2 cos b ḃ)² + (l1 sin a ȧ + l2 sin b ḃ)².
    check(
        "(a * cos(x) * dot(x) + b * cos(y) * dot(y)).powi(2) + (a * sin(x) * dot(x) + b * sin(y) * dot(y)).powi(2)",
        "a*a*dot(x)*dot(x) + b*b*dot(y)*dot(y) + 2.0*a*b*cos(x - y)*dot(x)*dot(y)",
    );
}

#[test]
fn time_derivatives() {
    check("dot(sin(x))", "cos(x) * dot(x)");
    check("dot(x * y)", "dot(x) * y + x * dot(y)");
    check("dot(a * x.powi(3))", "3.0 * a * x.powi(2) * dot(x)");
    check("dot(a)", "0");
    check("dot(sqrt(x))", "dot(x) / (2.0 * sqrt(x))");
    check("dot(ln(x))", "dot(x) / x");
    check("dot(exp(a * x))", "a * exp(a * x) * dot(x)");
}

#[test]
fn roots_and_powers() {
    check("sqrt(x).powi(2)", "x");
    check("sqrt(x + y).powi(3)", "(x + y) * sqrt(x + y)");
    check("sqrt(4.0)", "2");
    check("sqrt(4.0 * (x + y))", "2.0 * sqrt(x + y)");
    check("x.powf(0.5)", "sqrt(x)");
    check("x.powf(2.0)", "x * x");
    check("(x + y).powf(1.5)", "(x + y) * sqrt(x + y)");
    // Sums are not cancelled against reciprocals of sums: rational functions are simplified, not canonical.
    check_terms("1.0 / (x + y) * (x + y)", 2);
    check("ln(exp(x + y))", "x + y");
    check("sqrt(x + y) / (x + y)", "1.0 / sqrt(x + y)");
    check("x.powi(-2) * sqrt(x)", "1.0 / (x * sqrt(x))");
    check("dot(sqrt(x.powi(2) + y.powi(2)))", "(x * dot(x) + y * dot(y)) / sqrt(x.powi(2) + y.powi(2))");
}

#[test]
fn pythagorean_identity_for_every_argument() {
    // Arguments that are not integer combinations of variables are atoms, not Fourier factors.
    check("sin(a * x).powi(2) + cos(a * x).powi(2)", "1");
    check("sin(x * y).powi(2) + cos(x * y).powi(2)", "1");
    check("cos(a * x).powi(3) + cos(a * x) * sin(a * x).powi(2)", "cos(a * x)");
    check("cos(x / 2.0).powi(4) - sin(x / 2.0).powi(4)", "cos(x / 2.0).powi(2) - sin(x / 2.0).powi(2)");
    check("dot(x).powi(2) * (sin(a * y).powi(2) + cos(a * y).powi(2))", "dot(x).powi(2)");
    // The derivative of sin²u + cos²u is zero, so the form is closed under differentiation.
    check("dot(sin(a * x).powi(2)) + dot(cos(a * x).powi(2))", "0");
}

#[test]
fn vectors_and_matrices() {
    check("[x, y, z].dot([a, b, c])", "a * x + b * y + c * z");
    check("[x, y, z].transpose() * [a, b, c]", "a * x + b * y + c * z");
    check("[x, 0.0, 0.0].cross([0.0, y, 0.0]).z", "x * y");
    check("[x, y, z].cross([a, b, c])[0]", "y * c - z * b");
    check("[x, y].norm_squared()", "x.powi(2) + y.powi(2)");
    check("[3.0, 4.0].norm()", "5");
    check("([[a, b], [c, a]] * [x, y]).y", "c * x + a * y");
    check("([[a, b], [c, a]].transpose())[(0, 1)]", "c");
    check("(2.0 * [x, y] - [x, y] / 2.0)[1]", "1.5 * y");
    check("-[x, y].x", "-x");
    check("dot([x * y, z]).x", "dot(x) * y + x * dot(y)");
    check("diag(a, b, c)[(1, 1)] + diag(a, b, c)[(0, 1)]", "b");
    check("inertia(a, b, c, x, y, z)[(2, 1)]", "y");
    check("(skew([x, y, z]) * [a, b, c] - [x, y, z].cross([a, b, c])).norm_squared()", "0");
}

#[test]
fn identity_and_unit_axes() {
    check("(identity() * [x, y, z]).y", "y");
    check("x_axis().dot([x, y, z]) + y_axis().dot([x, y, z])", "x + y");
    // z × x = y, and each axis has norm 1.
    check("z_axis().cross(x_axis()).y", "1");
    check("z_axis().cross(x_axis()).x + z_axis().cross(x_axis()).z", "0");
    check("x_axis().norm() + y_axis().norm_squared() + z_axis().norm()", "3");
    // A rotation of an axis is the rotation's column.
    check("(rot_z(x) * x_axis()).y", "sin(x)");
    check("(identity() - rot_x(x).transpose() * rot_x(x))[(1, 1)]", "0");
}

#[test]
fn rotations() {
    // Orthogonality and determinant one, entry by entry.
    for r in ["rot_x(x)", "rot_y(x)", "rot_z(x)", "rot_z(x) * rot_x(y) * rot_z(z)", "rot_z(a * x) * rot_y(x * y)"] {
        check(&format!("(({r}).transpose() * ({r}) - diag(1.0, 1.0, 1.0)).norm_squared()"), "0");
        check(&format!("(({r}) * [1.0, 0.0, 0.0]).cross(({r}) * [0.0, 1.0, 0.0]).dot(({r}) * [0.0, 0.0, 1.0])"), "1");
    }
    check("(rot_z(x) * [1.0, 0.0, 0.0]).y", "sin(x)");
    check("(rot_x(x) * [0.0, 1.0, 0.0]).z", "sin(x)");
    check("(rot_y(x) * [0.0, 0.0, 1.0]).x", "sin(x)");
    check("(axis_angle([0.0, 0.0, 1.0], x) - rot_z(x)).norm_squared()", "0");
    check("(axis_angle([0.6, 0.0, 0.8], x) * [0.6, 0.0, 0.8] - [0.6, 0.0, 0.8]).norm_squared()", "0");
    // A unit quaternion of half angle x about z is the rotation by 2x.
    check("(quaternion_rotation(cos(x), 0.0, 0.0, sin(x)) - rot_z(2.0 * x)).norm_squared()", "0");
}

#[test]
fn angular_velocities() {
    check("(body_angular_velocity(rot_z(x)) - [0.0, 0.0, dot(x)]).norm_squared()", "0");
    // Space frame of R = Rz(x) Rx(y): ẋ e_z plus Rz(x) ẏ e_x.
    check(
        "(spatial_angular_velocity(rot_z(x) * rot_x(y)) - [dot(y) * cos(x), dot(y) * sin(x), dot(x)]).norm_squared()",
        "0",
    );
    // Body frame of the z-x-z Euler angles (φ, θ, ψ) = (x, y, z), as in Goldstein's (4.87).
    check(
        "(body_angular_velocity(rot_z(x) * rot_x(y) * rot_z(z)) - [dot(x) * sin(y) * sin(z) + dot(y) * cos(z), \
         dot(x) * sin(y) * cos(z) - dot(y) * sin(z), dot(x) * cos(y) + dot(z)]).norm_squared()",
        "0",
    );
    // |ω| is frame independent.
    check(
        "body_angular_velocity(rot_y(a * x) * rot_x(y)).norm_squared() - \
         spatial_angular_velocity(rot_y(a * x) * rot_x(y)).norm_squared()",
        "0",
    );
}

#[test]
fn shape_errors_name_both_shapes() {
    let mut pool = Pool::new();
    for (text, needle) in [
        ("[x, y] + x", "cannot add a 2-vector and a scalar"),
        ("x - [x, y]", "cannot subtract a 2-vector from a scalar"),
        ("[x, y] * [a, b]", "cannot multiply a 2-vector by a 2-vector"),
        ("[x, y, z].cross([a, b])", "`cross` takes two 3-vectors, found a 3-vector and a 2-vector"),
        ("sin([x, y])", "`sin` takes a scalar, found a 2-vector"),
        ("x / [a, b]", "cannot divide by a 2-vector"),
        ("rot_x([x, y])", "`rot_x` takes a scalar angle here, found a 2-vector"),
        ("[x, y]", "this expression is a 2-vector, but a scalar is expected"),
        ("[x, y].w", "the components of a vector are `.x`, `.y` and `.z`"),
        ("[x, y][2]", "outside a 2-vector"),
        ("axis_angle([1.0, 1.0, 0.0], x)[(0, 0)]", "must be a unit vector"),
        ("[[x, y], [z]]", "must have one shape"),
    ] {
        let err = parse(&mut pool, text).expect_err(text);
        assert!(err.contains(needle), "{text}: {err}");
    }
}

proptest::proptest! {
    /// Polynomials in sin u and cos u of a random product u = k·v₁·v₂ keep their value through the normal form,
    /// and sin²u + cos²u is 1 whatever the product.
    #[test]
    fn pythagorean_normal_form_of_random_products(
        k in 1i32..5, v1 in 0usize..6, v2 in 0usize..6, powers in proptest::collection::vec((0i32..4, 0i32..4, -3i32..4), 1..5),
        values in proptest::collection::vec(-2.0f64..2.0, 6),
    ) {
        let names = ["x", "y", "z", "a", "b", "c"];
        let u = format!("{k}.0 * {} * {}", names[v1], names[v2]);
        let mut pool = Pool::new();
        let one = parse(&mut pool, &format!("sin({u}).powi(2) + cos({u}).powi(2)")).unwrap();
        proptest::prop_assert_eq!(one.as_constant().map(|c| c.to_f64()), Some(1.0));
        let text = powers
            .iter()
            .map(|(p, q, c)| format!("{c}.0 * sin({u}).powi({p}) * cos({u}).powi({q})"))
            .collect::<Vec<_>>()
            .join(" + ");
        let series = parse(&mut pool, &text).unwrap();
        let env = |v: Var| match v {
            Var::Coord(i) => values[i as usize],
            Var::Param(i) => values[3 + i as usize],
            _ => 0.0,
        };
        let value = |i: usize| values[i];
        let uu = f64::from(k) * value(v1) * value(v2);
        let direct: f64 = powers.iter().map(|(p, q, c)| f64::from(*c) * uu.sin().powi(*p) * uu.cos().powi(*q)).sum();
        let got = pool.eval(&series, &env);
        proptest::prop_assert!((got - direct).abs() <= 1e-12 * (1.0 + direct.abs()), "{text}: {got} vs {direct}");
    }
}

#[test]
fn nonsmooth_functions_fold_and_normalise() {
    check("abs(-x)", "abs(x)");
    check("abs(y - x)", "x.abs() - 0.0 + abs(x - y) - abs(x - y) + abs(y - x) - x.abs()");
    check("abs(-2.5)", "2.5");
    check("signum(-3.0) + signum(0.0)", "0");
    check("min(x, y)", "y.min(x)");
    check("max(x, y) - max(y, x)", "0");
    check("min(2.0, 3.0) + max(2.0, 3.0)", "5");
    check("min(x, x)", "x");
    check("clamp(x, a, a)", "a");
    check("clamp(3.0, -1.0, 1.0) + clamp(-3.0, -1.0, 1.0) + clamp(0.5, -1.0, 1.0)", "0.5");
    check("asin(-x)", "-asin(x)");
    check("asin(0.0) + acos(1.0) + atan2(0.0, 1.0)", "0");
    check("if 1.0 > 0.0 { x } else { y }", "x");
    check("if 0.0 > 0.0 { x } else { y }", "y");
    check("if 0.0 >= 0.0 { x } else { y }", "x");
    check("if x > y { a } else { a }", "a");
    check("if x < y { a } else { b }", "if y - x > 0.0 { a } else { b }");
    check("if x <= y { a } else { b }", "if y >= x { a } else { b }");
    check(
        "if x > 0.0 { a } else if x < -1.0 { b } else { c }",
        "if x > 0.0 { a } else { if -1.0 > x { b } else { c } }",
    );
}

#[test]
fn nonsmooth_derivatives_by_branch() {
    check("dot(abs(x))", "signum(x) * dot(x)");
    check("dot(signum(x))", "0");
    check("dot(asin(x))", "dot(x) / sqrt(1.0 - x.powi(2))");
    check("dot(acos(x))", "-dot(x) / sqrt(1.0 - x.powi(2))");
    check("dot(atan2(y, x))", "(x * dot(y) - y * dot(x)) / (x.powi(2) + y.powi(2))");
    check("dot(atan2(y, a))", "a * dot(y) / (a.powi(2) + y.powi(2))");
    // dot(e) = Σ ∂e/∂qᵢ q̇ᵢ, each partial by branch.
    check(
        "dot(min(x, y))",
        "(if y - x > 0.0 { 1.0 } else { 0.0 }) * dot(x) + (if y - x > 0.0 { 0.0 } else { 1.0 }) * dot(y)",
    );
    check("dot(max(x, a))", "(if x - a > 0.0 { 1.0 } else { 0.0 }) * dot(x)");
    check("dot(clamp(x, a, b))", "(if a > x { 0.0 } else { if x > b { 0.0 } else { 1.0 } }) * dot(x)");
    check("dot(if x > 0.0 { x.powi(2) } else { sin(x) })", "(if x > 0.0 { 2.0 * x } else { cos(x) }) * dot(x)");
    check("dot(if x > 0.0 { a } else { b })", "0");
}

/// The expansion of `lagrangian!` on `input`: the generated code, or the text of its errors.
fn expand(input: &str) -> Result<String, String> {
    let tokens: proc_macro2::TokenStream = input.parse().expect("the declaration tokenizes");
    let output = crate::lagrangian(tokens).to_string();
    if output.contains("compile_error") { Err(output) } else { Ok(output) }
}

/// A rigid body whose inertia is scaled by `factor`, a literal.
fn scaled_body(factor: &str) -> String {
    format!(
        "pub struct Spinner {{
            coordinates: [a, b],
            parameters: [ixx = 1.0, iyy = 2.0, izz = 3.0],
            bodies: [Body {{
                mass: 1.0,
                position: [0.0, 0.0, 0.0],
                rotation: rot_z(a) * rot_x(b),
                inertia: diag(ixx, iyy, izz) * {factor},
            }}],
        }}"
    )
}

#[test]
fn subnormal_constants_are_errors_not_a_stack_overflow() {
    // 1e-320 is subnormal: its reciprocal overflows, which sent the emission's common-factor rule into unbounded
    // recursion on the same terms (a stack overflow of rustc). The product that folds to it is an error now.
    let error = expand(&scaled_body("1e-320")).unwrap_err();
    assert!(error.contains("a constant folds to a value outside the range of `f64`"), "{error}");
    // The failed `inertia` is not reported missing as well.
    assert!(!error.contains("no `inertia`"), "{error}");
    // A normal factor factors out as before.
    assert!(expand(&scaled_body("1e-300")).is_ok());
}

#[test]
fn constants_that_fold_out_of_the_range_of_f64_are_errors_at_their_token() {
    let mut pool = Pool::new();
    for (input, operation) in [
        ("x * 1e-200 * 1e-200", "product"),
        ("x * 1e200 * 1e200", "product"),
        ("x / 1e-200 / 1e-200", "product"),
        ("1e200.powi(2) * x", "product"),
        ("exp(1000.0) * x", "exponential"),
    ] {
        let error = parse(&mut pool, input).unwrap_err();
        assert!(error.contains("outside the range of `f64`"), "{input} ({operation}): {error}");
    }
    // Within the range, and the same values reached exactly, are fine.
    check("x * 1e-200 * 1e200", "x");
    check("x * 2.0.powi(-1000) * 2.0.powi(1000)", "x");
}

#[test]
fn exponents_beyond_what_can_be_derived_are_errors() {
    let mut pool = Pool::new();
    for input in [
        "dot(x).powi(2147483647).powi(2)",
        "x.powi(2147483647)",
        "x.powi(1073741823) * x.powi(1073741823)",
        "(x.powi(536870912) * y).powi(4)",
        "x.powi(300000000) * x.powi(300000000)",
    ] {
        let error = parse(&mut pool, input).unwrap_err();
        assert!(error.contains("the power of one factor must stay within"), "{input}: {error}");
    }
    // The largest derivable power, reached by a product and cancelled by a quotient.
    check("x.powi(268435456) * x.powi(268435456) / x.powi(536870912)", "1");
}

#[test]
fn the_names_an_output_must_not_take_are_every_item_the_struct_has() {
    // A declaration with inputs, constraints, contacts and an output implements every mechanical trait and has
    // every inherent item; each of its associated items, but the output's own methods, is a taken name.
    let code = expand(
        "pub struct Arm {
            coordinates: [a, b],
            inputs: [u],
            parameters: [m = 1.0, l = 1.0, g = 9.81],
            let tip = [l * cos(a), l * sin(a), b];
            kinetic: m / 2.0 * dot(tip).norm_squared(),
            potential: m * g * tip.y,
            forces: [u, 0.0],
            constraints: [b - a],
            contacts: [tip.y + 2.0],
            outputs: [hand = tip],
        }",
    )
    .unwrap();
    let file: syn::File = syn::parse_str(&code).expect("the expansion parses");
    let taken: HashSet<&str> = crate::emit::table::taken_names().collect();
    let own = ["hand", "hand_jacobian", "hand_bias"];
    let (mut seen, mut missing) = (0, Vec::new());
    for item in &file.items {
        let syn::Item::Impl(block) = item else { continue };
        for item in &block.items {
            let name = match item {
                syn::ImplItem::Fn(f) => f.sig.ident.to_string(),
                syn::ImplItem::Const(c) => c.ident.to_string(),
                _ => continue,
            };
            seen += 1;
            if !own.contains(&name.as_str()) && !taken.contains(name.as_str()) {
                missing.push(name);
            }
        }
    }
    assert!(missing.is_empty(), "generated items not among the taken names: {missing:?}");
    assert!(seen > 40, "only {seen} associated items in the expansion");
    // Every output method that would shadow one of them is refused at the output's name.
    for name in ["mass_matrix", "total_energy", "clone", "constraint", "split_state", "linearize", "DOF"] {
        let error = expand(&format!(
            "pub struct P {{ coordinates: [a], kinetic: dot(a).powi(2), potential: 0, outputs: [{name} = a] }}"
        ))
        .unwrap_err();
        assert!(error.contains(&format!("the output name `{name}` is taken")), "{name}: {error}");
    }
}
