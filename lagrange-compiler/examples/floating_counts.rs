//! Prints the operation counts `robot!` reports for the floating robots (Solo-12, ANYmal B, the G1) and the
//! fixed-base arms of the issue-14 comparison (the Panda, the UR5):
//! `cargo run --release -p lagrange-compiler --example floating_counts`.

fn main() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let options = lagrange_compiler::Options { manifest_dir: Some(root), ..Default::default() };
    for (name, path, contacts) in [
        ("solo12", "robots/solo12/solo12.urdf", Some("FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT")),
        ("anymal", "robots/anymal/anymal.urdf", Some("LF_FOOT, RF_FOOT, LH_FOOT, RH_FOOT")),
        ("g1", "robots/g1/g1.urdf", Some("left_ankle_roll_link, right_ankle_roll_link")),
        ("panda", "robots/panda/panda.urdf", None),
        ("ur5", "robots/ur5/ur5.urdf", None),
    ] {
        let base = contacts.map(|c| format!(", base: floating, contacts: [{c}]")).unwrap_or_default();
        let input: proc_macro2::TokenStream =
            format!("pub struct Robot {{ urdf: {path:?}{base} }}").parse().expect("tokens");
        let text = lagrange_compiler::robot_with(input, &options).to_string();
        println!("{name}");
        // The counts are rows of the struct's documentation, `| \`function\` | + − | × | ÷ | negations | calls |`.
        for row in text.split("\\n").filter(|l| l.starts_with("| `")) {
            // The last row ends the literal.
            println!("  {}", row.split('"').next().unwrap_or(row));
        }
    }
}
