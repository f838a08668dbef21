//! `robot!`'s errors about description files: each names the file, the line and the element, and says what to do;
//! every independent error of a file is reported at once; the expansion never panics.

fn expand(body: &str) -> String {
    let tokens: proc_macro2::TokenStream = format!("pub struct R {{ {body} }}").parse().expect("the input lexes");
    let output = lagrange_compiler::robot(tokens);
    syn::parse2::<syn::File>(output.clone()).expect("the output is valid Rust");
    output.to_string()
}

/// The messages of the `compile_error!`s in an expansion.
fn errors_of(out: &str) -> Vec<String> {
    errors(out)
}

/// The messages of the `compile_error!`s in an expansion.
fn errors(out: &str) -> Vec<String> {
    out.split("compile_error !").skip(1).map(|e| e.split(')').next().unwrap_or_default().to_owned()).collect()
}

#[test]
fn unsupported_elements_are_named_with_their_lines_all_at_once() {
    let out = expand(r#"urdf: "tests/robots/unsupported.urdf""#);
    let errors = errors(&out);
    assert_eq!(errors.len(), 3, "{errors:#?}");
    assert!(errors[0].contains("unsupported.urdf:4: joint `slide` is `planar`"), "{}", errors[0]);
    assert!(errors[1].contains("unsupported.urdf:12: joint `follow` mimics another joint"), "{}", errors[1]);
    assert!(errors[2].contains("unsupported.urdf:14: `<sensor>` is not supported"), "{}", errors[2]);
}

#[test]
fn closed_chains_and_unknown_links_are_errors() {
    let out = expand(r#"urdf: "tests/robots/tree.urdf""#);
    assert!(out.contains("tree.urdf:9: link `b` is the child of joints `ab` and `cb`: closed chains"), "{out}");
    let out = expand(r#"urdf: "tests/robots/unknown_link.urdf""#);
    assert!(out.contains("unknown_link.urdf:3: joint `ab` names the link `missing`, which is not declared"), "{out}");
}

#[test]
fn malformed_numbers_and_xml_are_errors_at_their_lines() {
    let out = expand(r#"urdf: "tests/robots/malformed.urdf""#);
    let errors = errors(&out);
    assert_eq!(errors.len(), 2, "{errors:#?}");
    assert!(errors[0].contains("malformed.urdf:4: `value=\\\"heavy\\\"` is not a finite number"), "{}", errors[0]);
    assert!(errors[1].contains("malformed.urdf:12: `xyz=\\\"0 0\\\"` is not 3 numbers"), "{}", errors[1]);
    let out = expand(r#"urdf: "tests/robots/broken.urdf""#);
    assert!(out.contains("broken.urdf:3: the file is not valid XML"), "{out}");
}

#[test]
fn a_missing_file_a_fixed_robot_and_bad_sections_are_errors() {
    let out = expand(r#"urdf: "tests/robots/none.urdf""#);
    assert!(out.contains("cannot read `tests/robots/none.urdf`"), "{out}");
    assert!(out.contains("relative to the directory of the crate's Cargo.toml"), "{out}");
    let out = expand(r#"urdf: "tests/robots/fixed_only.urdf""#);
    assert!(out.contains("fixed_only.urdf: the robot has no moving joint"), "{out}");
    let out = expand("urdf: robot_file");
    assert!(out.contains("`urdf` is the path of the description file as a string"), "{out}");
    let out = expand(r#"urdf: "tests/robots/friction.urdf", gravity: [0.0, g]"#);
    assert!(out.contains("`gravity` is a vector of three numbers"), "{out}");
    let out = expand(r#"gravity: [0.0, 0.0, -9.81]"#);
    assert!(out.contains("missing section `urdf`"), "{out}");
}

#[test]
fn coulomb_friction_is_a_warning_and_the_robot_is_generated() {
    let out = expand(r#"urdf: "tests/robots/friction.urdf""#);
    assert!(!out.contains("compile_error"), "{out}");
    assert!(out.contains("friction.urdf:10: joint `ab` has Coulomb friction 0.5"), "{out}");
    assert!(out.contains("Lagrangian"), "{out}");
}

#[test]
fn a_tree_written_in_rust_reports_every_bad_field() {
    let out = expand(
        "links: [Link { name: base }, Link { name: arm, mass: 1.0, centre: [0.0, 0.0, 1.0] }], \
         joints: [Joint { name: j, kind: hinge, parent: base, child: arm }, Joint { name: k, parent: base }]",
    );
    let errors = errors(&out);
    assert!(errors.iter().any(|e| e.contains("unknown field `centre` of a link")), "{errors:#?}");
    assert!(errors.iter().any(|e| e.contains("a joint's `kind` is `revolute`")), "{errors:#?}");
    assert!(errors.iter().any(|e| e.contains("this joint has no `kind`, no `child`")), "{errors:#?}");
    let out = expand(
        "links: [Link { name: a }, Link { name: b }], joints: [Joint { name: j, kind: fixed, parent: a, child: c }]",
    );
    assert!(out.contains("joint `j` names the link `c`, which is not declared"), "{out}");
    let out = expand("joints: [Joint { name: j, kind: revolute, parent: a, child: b }]");
    assert!(out.contains("`joints` connect `links`"), "{out}");
    let out = expand(
        r#"urdf: "tests/robots/friction.urdf", links: [Link { name: a }], joints: [Joint { name: j, kind: fixed, parent: a, child: a }]"#,
    );
    assert!(out.contains("use one or the other"), "{out}");
}

#[test]
fn the_pandas_mimic_finger_is_an_error_at_its_line() {
    // example-robot-data's Panda keeps its fingers as two prismatic joints, one mimicking the other.
    let out = expand(r#"urdf: "../robots/panda/panda_with_fingers.urdf""#);
    let errors = errors(&out);
    assert_eq!(errors.len(), 1, "{errors:#?}");
    assert!(errors[0].contains("panda_with_fingers.urdf:"), "{}", errors[0]);
    assert!(out.contains("mimics another joint (`panda_finger_joint1`): mimic joints are not supported yet"), "{out}");
    assert!(out.contains("`locked: [panda_finger_joint2, panda_finger_joint1]`"), "{out}");
    let out = expand(
        r#"urdf: "../robots/panda/panda_with_fingers.urdf", locked: [panda_finger_joint1, panda_finger_joint2]"#,
    );
    assert!(errors_of(&out).is_empty(), "locking the fingers accepts the file: {out}");
    let out = expand(r#"urdf: "../robots/panda/panda_with_fingers.urdf", locked: [panda_finger_joint2, panda_thumb]"#);
    assert!(out.contains("`panda_thumb` is no joint of ../robots/panda/panda_with_fingers.urdf"), "{out}");
}
