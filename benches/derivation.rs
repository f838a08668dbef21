//! The compiler's derivation time for planar chains, n = 1..10: parse, derive, simplify and emit, measured through
//! `lagrange-compiler` directly (the macro's work without rustc around it).
//!
//! `cargo bench --features bench --bench derivation`; BENCHMARKS.md records it with the time the macro takes inside `cargo build`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("derivation");
    group.sample_size(20);
    for n in 1..=10 {
        let name = quote::format_ident!("Chain{}", n);
        let input = lagrange_compiler::chain_declaration(&name, n);
        group.bench_function(format!("n={n:02}"), |b| {
            b.iter(|| lagrange_compiler::lagrangian(black_box(input.clone())))
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
