//! Expands a `lagrangian!` declaration read from a file and prints the expansion time and the operation counts of
//! its functions: `kane_report <file>`, the file holding the macro's input (what goes between the braces).

use std::time::Instant;

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: kane_report <file>");
        std::process::exit(2);
    };
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(2);
        }
    };
    let input: proc_macro2::TokenStream = match text.parse() {
        Ok(input) => input,
        Err(e) => {
            eprintln!("{path}: {e}");
            std::process::exit(2);
        }
    };
    let start = Instant::now();
    let report = lagrange_compiler::report(input);
    let seconds = start.elapsed().as_secs_f64();
    match report {
        Ok(report) => {
            println!("{}: expanded in {seconds:.3} s, {} bytes of code", report.name, report.tokens.to_string().len());
            for (f, c) in &report.counts {
                println!("{f:>32} {:>8} ops ({} calls)", c.total(), c.calls);
            }
        }
        Err(e) => {
            println!("failed after {seconds:.3} s: {e}");
            std::process::exit(1);
        }
    }
}
