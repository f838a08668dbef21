//! Prints the derivation time and the size of the generated code for planar chains of 1 to 10 links.

use std::time::Instant;

fn main() {
    println!(
        "{:>3} {:>12} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "n", "derive µs", "M", "C", "g", "M,C,g", "M+bias", "forward"
    );
    for n in 1..=10 {
        let name = quote::format_ident!("Chain{}", n);
        let input = lagrange_compiler::chain_declaration(&name, n);
        let start = Instant::now();
        let runs = 5;
        let mut report = None;
        for _ in 0..runs {
            report = Some(lagrange_compiler::report(input.clone()).expect("the chain derives"));
        }
        let micros = start.elapsed().as_secs_f64() * 1e6 / f64::from(runs);
        let report = report.expect("ran at least once");
        let count = |f: &str| report.counts.iter().find(|(g, _)| *g == f).map_or(0, |(_, c)| c.total());
        let (m, c, g) = (count("mass_matrix"), count("coriolis_matrix"), count("gravity"));
        println!(
            "{n:>3} {micros:>12.0} {m:>8} {c:>8} {g:>8} {:>8} {:>8} {:>8}",
            count(lagrange_compiler::JOINT_MASS_CORIOLIS_GRAVITY),
            count("mass_matrix_and_bias"),
            count("forward_dynamics")
        );
    }
}
