//! `lagrange-expand [--latex] [--no-code] FILE...`: prints, for every lagrange declaration in each Rust file, the
//! derived equations, the generated Rust formatted with prettyplease and the operation counts of every function.
//!
//! Exits with 0 when every declaration compiles, 1 when some declaration has errors (printed as
//! `file:line:column: error: message`), 2 on a usage error or a file that cannot be read or parsed.

use std::process::ExitCode;

use lagrange_expand::{Options, Position, inspect};

const USAGE: &str = "usage: lagrange-expand [--latex] [--no-code] FILE...

For every lagrangian!, planar_chain!, control_system! and robot! declaration in each Rust file, prints the derived
equations (a robot! has none: its functions are the recursive algorithms, evaluated symbolically), the generated
Rust formatted with prettyplease and the operation counts of every generated function.

  --latex     print the equations as a LaTeX align* environment instead of text
  --no-code   leave out the generated code";

fn main() -> ExitCode {
    let mut options = Options::default();
    let mut files = Vec::new();
    for arg in std::env::args().skip(1) {
        match arg.as_str() {
            "--latex" => options.latex = true,
            "--no-code" => options.code = false,
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            flag if flag.starts_with('-') => {
                eprintln!("lagrange-expand: unknown option `{flag}`\n\n{USAGE}");
                return ExitCode::from(2);
            }
            _ => files.push(arg),
        }
    }
    if files.is_empty() {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    }
    let mut failed = false;
    for path in &files {
        let source = match std::fs::read_to_string(path) {
            Ok(source) => source,
            Err(e) => {
                eprintln!("lagrange-expand: cannot read `{path}`: {e}");
                return ExitCode::from(2);
            }
        };
        match inspect(path, &source, options) {
            Ok(inspection) => {
                print!("{}", inspection.output);
                if inspection.declarations == 0 {
                    eprintln!("lagrange-expand: no lagrange declaration in `{path}`");
                }
                failed |= inspection.failed > 0;
            }
            Err(e) => {
                let Position { line, column } = e.position;
                eprintln!("{path}:{line}:{column}: error: the file does not parse as Rust: {}", e.message);
                return ExitCode::from(2);
            }
        }
    }
    if failed { ExitCode::from(1) } else { ExitCode::SUCCESS }
}
