//! Writes the whole expansion of the planar chains of 1 to 10 links as text, one file per size, so that two builds
//! of the compiler can be compared byte for byte: `dump_expansions <directory>`.
//!
//! Each file holds the token stream's `to_string`, then the derived equations (text and LaTeX) that `report`
//! returns, so a change to the generated code or to the documentation shows as a difference.

use std::fmt::Write as _;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let directory = std::env::args().nth(1).unwrap_or_else(|| "/tmp/expansions".to_owned());
    std::fs::create_dir_all(&directory)?;
    for n in 1..=10 {
        let name = quote::format_ident!("Chain{}", n);
        let input = lagrange_compiler::chain_declaration(&name, n);
        // The macro's own entry point, which is what the benchmark times, and the report of the same input.
        let expansion = lagrange_compiler::lagrangian(input.clone()).to_string();
        let report = lagrange_compiler::report(input)?;
        let mut text = expansion;
        text.push('\n');
        text.push_str(&report.tokens.to_string());
        text.push('\n');
        for (function, count) in &report.counts {
            writeln!(text, "{function}: {count:?}")?;
        }
        for equation in &report.equations.equations {
            writeln!(text, "{equation}")?;
            writeln!(text, "{}", equation.latex)?;
        }
        std::fs::write(format!("{directory}/chain{n:02}.txt"), text)?;
    }
    Ok(())
}
