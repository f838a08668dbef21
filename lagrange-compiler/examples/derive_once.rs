//! Expands one planar chain with `lagrangian`, for profiling the compiler: `derive_once <links>`.

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(8);
    let name = quote::format_ident!("Chain{}", n);
    let input = lagrange_compiler::chain_declaration(&name, n);
    let tokens = lagrange_compiler::lagrangian(input);
    println!("{} tokens", tokens.into_iter().count());
}
